#include "svg.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "quadify/quality.hpp"

namespace quadify::client {
namespace {

// Viridis at five stops, linearly interpolated: dark purple (0) to yellow (1).
std::string color_for(double t) {
  static constexpr std::array<std::array<double, 3>, 5> kStops = {
      {{68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}}};
  t = std::clamp(std::isfinite(t) ? t : 1.0, 0.0, 1.0) * (kStops.size() - 1);
  const size_t i = std::min(static_cast<size_t>(t), kStops.size() - 2);
  const double f = t - static_cast<double>(i);
  char hex[8];
  std::snprintf(hex, sizeof hex, "#%02x%02x%02x",
                static_cast<int>(std::lround(kStops[i][0] * (1 - f) + kStops[i + 1][0] * f)),
                static_cast<int>(std::lround(kStops[i][1] * (1 - f) + kStops[i + 1][1] * f)),
                static_cast<int>(std::lround(kStops[i][2] * (1 - f) + kStops[i + 1][2] * f)));
  return hex;
}

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f", v);
  return text;
}

std::string escape(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// An orthographic view: screen right, screen up, and the direction toward the viewer (right × up).
struct ViewFrame {
  Point3 right, up, toward;
};

// The area-weighted normal of the faces (0 when they cancel out).
Point3 mean_normal(const QuadMesh& mesh) {
  const auto& V = mesh.vertices;
  Point3 sum = Point3::Zero();
  for (const auto& q : mesh.quads) sum += (V[q[2]] - V[q[0]]).cross(V[q[3]] - V[q[1]]) / 2;
  for (const auto& t : mesh.triangles) sum += (V[t[1]] - V[t[0]]).cross(V[t[2]] - V[t[0]]) / 2;
  return sum;
}

ViewFrame view_frame(const QuadMesh& mesh, SvgView view) {
  Point3 toward = Point3::UnitZ();
  switch (view) {
    case SvgView::kNormal: {
      const bool planar = std::all_of(mesh.vertices.begin(), mesh.vertices.end(),
                                      [&](const Point3& p) { return p.z() == mesh.vertices.front().z(); });
      const Point3 n = mean_normal(mesh);
      if (!planar && n.norm() > 0) toward = n.normalized();  // a planar mesh keeps +z, whichever way it turns
      break;
    }
    case SvgView::kX:
      toward = Point3::UnitX();
      break;
    case SvgView::kY:
      toward = Point3::UnitY();
      break;
    case SvgView::kZ:
      break;
    case SvgView::kIso:
      toward = Point3(1, 1, 1).normalized();
      break;
  }
  // Up is world z seen from the side, world y seen from (nearly) above or below.
  const Point3 reference = std::abs(toward.z()) > 0.9 ? Point3::UnitY() : Point3::UnitZ();
  const Point3 up = (reference - reference.dot(toward) * toward).normalized();
  return {up.cross(toward), up, toward};
}

}  // namespace

std::optional<SvgView> parse_view(const std::string& name) {
  if (name == "normal") return SvgView::kNormal;
  if (name == "x") return SvgView::kX;
  if (name == "y") return SvgView::kY;
  if (name == "z") return SvgView::kZ;
  if (name == "iso") return SvgView::kIso;
  return std::nullopt;
}

std::string render_svg(const QuadMesh& mesh, const DirectionField& field, const Metrics& metrics,
                       const SvgOptions& options) {
  constexpr double kLegendWidth = 260, kMargin = 20;
  constexpr double kLegendHeight = 520;  // the legend's own height: the picture is never shorter
  const double plot_width = options.width - kLegendWidth - 2 * kMargin;

  const ViewFrame frame = view_frame(mesh, options.view);
  auto on_screen = [&](const Point3& p) { return Point2(p.dot(frame.right), p.dot(frame.up)); };
  Point2 lo = Point2::Constant(INFINITY), hi = Point2::Constant(-INFINITY);
  for (const Point3& p : mesh.vertices) {
    lo = lo.cwiseMin(on_screen(p));
    hi = hi.cwiseMax(on_screen(p));
  }
  if (mesh.vertices.empty()) lo = hi = Point2::Zero();
  const Point2 extent = (hi - lo).cwiseMax(Point2::Constant(1e-300));
  // As tall as the mesh needs at full width, between the legend's height and options.height.
  const int height = static_cast<int>(std::clamp(plot_width * extent.y() / extent.x() + 2 * kMargin, kLegendHeight,
                                                 static_cast<double>(std::max(options.height, 1))));
  const double plot_height = height - 2 * kMargin;
  const double scale = std::min(plot_width / extent.x(), plot_height / extent.y());
  const Point2 offset(kMargin + (plot_width - scale * extent.x()) / 2,
                      kMargin + (plot_height - scale * extent.y()) / 2);
  auto px = [&](const Point2& p) {
    return Point2(offset.x() + (p.x() - lo.x()) * scale, offset.y() + (hi.y() - p.y()) * scale);
  };
  auto xy = [&](const Point3& p) {  // a vertex or a corner
    const Point2 q = px(on_screen(p));
    return number(q.x()) + "," + number(q.y());
  };

  // e_g is shaded over [0, top]: the worst quad rounded up to a tenth, so small differences stay visible.
  const double top = std::clamp(std::ceil(std::max(metrics.max_e_g, 1e-9) * 10) / 10, 0.1, 1.0);
  const size_t elements = mesh.quads.size() + mesh.triangles.size();
  const double edge_width = elements > 20000 ? 0.15 : elements > 3000 ? 0.35 : 0.7;

  std::string svg;
  svg.reserve(elements * 90 + 4096);
  svg += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  svg += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(options.width) + "\" height=\"" +
         std::to_string(height) + "\" viewBox=\"0 0 " + std::to_string(options.width) + " " + std::to_string(height) +
         "\" font-family=\"sans-serif\" font-size=\"13\">\n";
  svg += "<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n";

  auto quad_polygon = [&](const std::array<Index, 4>& q) {
    const Quad corners = quadify::corners(mesh.vertices, q);
    const double e_g = geometric_irregularity(corners);
    return "<polygon points=\"" + xy(mesh.vertices[q[0]]) + " " + xy(mesh.vertices[q[1]]) + " " +
           xy(mesh.vertices[q[2]]) + " " + xy(mesh.vertices[q[3]]) + "\" fill=\"" + color_for(e_g / top) + "\"";
  };
  auto triangle_polygon = [&](const std::array<Index, 3>& t) {
    return "<polygon points=\"" + xy(mesh.vertices[t[0]]) + " " + xy(mesh.vertices[t[1]]) + " " +
           xy(mesh.vertices[t[2]]) + "\"";
  };
  const std::string triangle_style =
      "fill=\"#ff3b30\" stroke=\"#7a0000\" stroke-width=\"" + number(2 * edge_width) + "\"";
  // Faces in depth order, farthest first (a stable sort: faces at one depth keep quads-then-triangles order).
  std::vector<double> depth(elements);
  for (size_t e = 0; e < elements; ++e) {
    Point3 centre = Point3::Zero();
    if (e < mesh.quads.size()) {
      for (const Index v : mesh.quads[e]) centre += mesh.vertices[v] / 4;
    } else {
      for (const Index v : mesh.triangles[e - mesh.quads.size()]) centre += mesh.vertices[v] / 3;
    }
    depth[e] = centre.dot(frame.toward);
  }
  if (std::all_of(depth.begin(), depth.end(), [&](double d) { return d == depth.front(); })) {  // flat, as seen
    svg +=
        "<g id=\"quads\" stroke=\"#202020\" stroke-width=\"" + number(edge_width) + "\" stroke-linejoin=\"round\">\n";
    for (const auto& q : mesh.quads) svg += quad_polygon(q) + "/>\n";
    svg += "</g>\n";
    svg += "<g id=\"triangles\" " + triangle_style + " stroke-linejoin=\"round\">\n";
    for (const auto& t : mesh.triangles) svg += triangle_polygon(t) + "/>\n";
    svg += "</g>\n";
  } else {  // one group, back to front: a leftover triangle may lie behind a quad
    std::vector<size_t> order(elements);
    for (size_t e = 0; e < elements; ++e) order[e] = e;
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return depth[a] < depth[b]; });
    svg +=
        "<g id=\"faces\" stroke=\"#202020\" stroke-width=\"" + number(edge_width) + "\" stroke-linejoin=\"round\">\n";
    for (const size_t e : order) {
      svg += e < mesh.quads.size()
                 ? quad_polygon(mesh.quads[e]) + "/>\n"
                 : triangle_polygon(mesh.triangles[e - mesh.quads.size()]) + " " + triangle_style + "/>\n";
    }
    svg += "</g>\n";
  }

  // Field strokes at element centres, every stride-th element; length about half an element.
  const size_t stride =
      std::max<size_t>(1, (elements + options.max_field_strokes - 1) / std::max<size_t>(options.max_field_strokes, 1));
  const double element_size = elements > 0 ? std::sqrt(extent.x() * extent.y() / static_cast<double>(elements)) : 1;
  const double half = std::max(0.3 * element_size * std::sqrt(static_cast<double>(stride)) * scale, 3.0);
  const bool cross_field = field.averaging() == Averaging::kCross;
  const bool top_view = frame.right == Point3::UnitX() && frame.up == Point3::UnitY();
  std::string strokes;
  for (size_t e = 0; e < elements; e += stride) {
    Point2 centre = Point2::Zero();
    if (e < mesh.quads.size()) {
      for (const Index v : mesh.quads[e]) centre += quadify::xy(mesh.vertices[v]) / 4;
    } else {
      for (const Index v : mesh.triangles[e - mesh.quads.size()]) centre += quadify::xy(mesh.vertices[v]) / 3;
    }
    const Point2 planar_d = field.direction_at(centre);
    // The field's direction (in the xy plane) as seen in the view; none where it points at the viewer.
    const Point3 d3(planar_d.x(), planar_d.y(), 0);
    Point2 d = top_view ? planar_d : Point2(d3.dot(frame.right), d3.dot(frame.up));
    if (d.squaredNorm() == 0 || d.squaredNorm() < 1e-12 * planar_d.squaredNorm()) continue;
    if (!top_view) d = d.normalized() * planar_d.norm();  // strokes keep their length in any view
    Point3 centre3 = Point3::Zero();
    if (e < mesh.quads.size()) {
      for (const Index v : mesh.quads[e]) centre3 += mesh.vertices[v] / 4;
    } else {
      for (const Index v : mesh.triangles[e - mesh.quads.size()]) centre3 += mesh.vertices[v] / 3;
    }
    const Point2 c = px(on_screen(centre3));
    auto stroke = [&](const Point2& u, double length) {
      const Point2 s(u.x() * length, -u.y() * length);  // y grows downward on screen
      strokes += "<line x1=\"" + number(c.x() - s.x()) + "\" y1=\"" + number(c.y() - s.y()) + "\" x2=\"" +
                 number(c.x() + s.x()) + "\" y2=\"" + number(c.y() + s.y()) + "\"/>\n";
    };
    stroke(d, half);
    // A cross field has no preferred arm: both d and d turned 90° are drawn.
    if (cross_field) stroke(Point2(-d.y(), d.x()), half);
  }
  // A dark halo under a white stroke reads on every shade.
  svg +=
      "<g id=\"field-halo\" stroke=\"#000000\" stroke-opacity=\"0.55\" stroke-width=\"3\" stroke-linecap=\"round\">\n" +
      strokes + "</g>\n";
  svg += "<g id=\"field\" stroke=\"#ffffff\" stroke-width=\"1.4\" stroke-linecap=\"round\">\n" + strokes + "</g>\n";

  // Legend.
  const double lx = options.width - kLegendWidth + 10;
  double ly = kMargin + 10;
  svg += "<g id=\"legend\">\n";
  for (size_t start = 0; start < options.title.size();) {  // the title, in lines that fit the legend
    constexpr size_t kChars = 28;
    size_t end = options.title.find('\n', start);
    if (end == std::string::npos) end = options.title.size();
    end = std::min(end, start + kChars);
    svg += "<text x=\"" + number(lx) + "\" y=\"" + number(ly) + "\" font-weight=\"bold\">" +
           escape(options.title.substr(start, end - start)) + "</text>\n";
    ly += 18;
    start = end < options.title.size() && options.title[end] == '\n' ? end + 1 : end;
  }
  if (!options.title.empty()) ly += 8;
  svg += "<text x=\"" + number(lx) + "\" y=\"" + number(ly) + "\">quad shape error e_g (eq. 6)</text>\n";
  ly += 10;
  svg += "<defs><linearGradient id=\"eg\" x1=\"0\" y1=\"1\" x2=\"0\" y2=\"0\">";
  for (int i = 0; i <= 8; ++i) {
    svg += "<stop offset=\"" + number(i / 8.0) + "\" stop-color=\"" + color_for(i / 8.0) + "\"/>";
  }
  svg += "</linearGradient></defs>\n";
  const double bar_height = 200;
  svg += "<rect x=\"" + number(lx) + "\" y=\"" + number(ly) + "\" width=\"24\" height=\"" + number(bar_height) +
         "\" fill=\"url(#eg)\" stroke=\"#202020\" stroke-width=\"0.7\"/>\n";
  for (int i = 0; i <= 4; ++i) {
    const double y = ly + bar_height * (1 - i / 4.0);
    svg += "<line x1=\"" + number(lx + 24) + "\" y1=\"" + number(y) + "\" x2=\"" + number(lx + 30) + "\" y2=\"" +
           number(y) + "\" stroke=\"#202020\"/>";
    svg += "<text x=\"" + number(lx + 34) + "\" y=\"" + number(y + 4) + "\">" + number(top * i / 4.0) +
           (i == 0 ? " (square)" : "") + "</text>\n";
  }
  ly += bar_height + 30;
  svg += "<polygon points=\"" + number(lx) + "," + number(ly + 6) + " " + number(lx + 24) + "," + number(ly + 6) + " " +
         number(lx + 12) + "," + number(ly - 12) + "\" fill=\"#ff3b30\" stroke=\"#7a0000\" stroke-width=\"1.4\"/>\n";
  svg += "<text x=\"" + number(lx + 34) + "\" y=\"" + number(ly + 2) + "\">leftover triangle (" +
         std::to_string(mesh.triangles.size()) + ")</text>\n";
  ly += 30;
  svg += "<rect x=\"" + number(lx) + "\" y=\"" + number(ly - 12) + "\" width=\"24\" height=\"16\" fill=\"" +
         color_for(0.35) + "\"/>";
  std::string swatch = "<line x1=\"" + number(lx + 4) + "\" y1=\"" + number(ly - 4) + "\" x2=\"" + number(lx + 20) +
                       "\" y2=\"" + number(ly - 4) + "\"/>";
  if (cross_field) {
    swatch += "<line x1=\"" + number(lx + 12) + "\" y1=\"" + number(ly - 11) + "\" x2=\"" + number(lx + 12) +
              "\" y2=\"" + number(ly + 3) + "\"/>";
  }
  svg += "<g stroke=\"#000000\" stroke-opacity=\"0.55\" stroke-width=\"3\" stroke-linecap=\"round\">" + swatch + "</g>";
  svg += "<g stroke=\"#ffffff\" stroke-width=\"1.4\" stroke-linecap=\"round\">" + swatch + "</g>\n";
  svg += "<text x=\"" + number(lx + 34) + "\" y=\"" + number(ly) + "\">" +
         std::string(cross_field ? "field, cross (d and d + 90°)" : "field direction") + "</text>\n";
  ly += 34;
  const std::array<std::string, 6> lines = {
      "quads " + std::to_string(metrics.quads) + ", triangles " + std::to_string(metrics.triangles),
      "mean e_g " + number(metrics.mean_e_g) + ", max " + number(metrics.max_e_g),
      "mean e_d " + number(metrics.mean_e_d),
      "e_t " + number(metrics.e_t),
      "min scaled Jacobian " + number(metrics.min_scaled_jacobian),
      "vertices " + std::to_string(metrics.vertices)};
  for (const std::string& line : lines) {
    svg += "<text x=\"" + number(lx) + "\" y=\"" + number(ly) + "\">" + escape(line) + "</text>\n";
    ly += 18;
  }
  svg += "</g>\n</svg>\n";
  return svg;
}

std::string write_svg(const std::filesystem::path& path, const QuadMesh& mesh, const DirectionField& field,
                      const Metrics& metrics, const SvgOptions& options) {
  std::ofstream out(path);
  if (!out) return path.string() + ": cannot open for writing";
  out << render_svg(mesh, field, metrics, options);
  out.close();
  if (!out) return path.string() + ": write failed";
  return {};
}

}  // namespace quadify::client
