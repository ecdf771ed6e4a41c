#include "field_spec.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <numbers>
#include <sstream>

#include "quadify/cross_field.hpp"
#include "quadify/validation.hpp"

namespace quadify::client {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

std::optional<double> parse_number(std::string_view s) {
  s = trim(s);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  double value = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::vector<std::string_view> split(std::string_view s, char separator) {
  std::vector<std::string_view> parts;
  size_t start = 0;
  for (;;) {
    const size_t at = s.find(separator, start);
    parts.push_back(s.substr(start, at == std::string_view::npos ? std::string_view::npos : at - start));
    if (at == std::string_view::npos) return parts;
    start = at + 1;
  }
}

struct Box {
  Point2 min = Point2::Constant(INFINITY), max = Point2::Constant(-INFINITY);
  void add(const Point2& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  bool empty() const { return !(min.x() <= max.x() && min.y() <= max.y()); }
};

// Grid of spacing h over the box, with the centre in the middle of a cell (no grid point on the singularity).
GridSpec grid_about(const Box& box, const Point2& center, double h) {
  GridSpec spec;
  spec.spacing = Point2(h, h);
  for (int axis = 0; axis < 2; ++axis) {
    const double c = center[axis];
    const double k = std::floor((box.min[axis] - c) / h - 0.5);
    spec.origin[axis] = c + (k + 0.5) * h;
    // A centre so far away that c + (k + 0.5)·h lost the box (in rounding) cannot put a grid point on the
    // singularity either: start at the box.
    if (!(spec.origin[axis] <= box.min[axis] && spec.origin[axis] >= box.min[axis] - 2 * h)) {
      spec.origin[axis] = box.min[axis];
    }
    const int n = static_cast<int>(std::ceil((box.max[axis] - spec.origin[axis]) / h)) + 1;
    (axis == 0 ? spec.nx : spec.ny) = std::max(n, 2);
  }
  return spec;
}

DirectionGrid sample_grid(const FieldSpec& spec, const GridSpec& grid_spec) {
  DirectionGrid grid;
  grid.spec = grid_spec;
  grid.directions.resize(static_cast<size_t>(grid_spec.nx) * static_cast<size_t>(grid_spec.ny));
  for (int j = 0; j < grid_spec.ny; ++j) {
    for (int i = 0; i < grid_spec.nx; ++i) {
      const Point2 p = grid_spec.origin + Point2(i * grid_spec.spacing.x(), j * grid_spec.spacing.y());
      grid.directions[static_cast<size_t>(j) * grid_spec.nx + i] = analytic_direction(spec, p);
    }
  }
  return grid;
}

}  // namespace

std::optional<FieldSpec> parse_field_spec(std::string_view text, std::string& error) {
  const std::string usage =
      "expected uniform:DEG, direction:DX,DY,DZ, circular:CX,CY, radial:CX,CY, samples:FILE.csv, point-data:NAME, "
      "cell-data:NAME or boundary; got '" +
      std::string(text) + "'";
  FieldSpec spec;
  const size_t colon = text.find(':');
  const std::string_view name = text.substr(0, colon);
  const std::string_view args = colon == std::string_view::npos ? std::string_view() : text.substr(colon + 1);
  if (name == "boundary") {
    if (colon == std::string_view::npos) return spec;
    if (args == "idw" || args == "laplace") {
      spec.boundary = args == "idw" ? FieldSource::kBoundaryIdw : FieldSource::kBoundaryLaplace;
      return spec;
    }
    error = "field 'boundary' takes no argument, or 'idw' or 'laplace'; " + usage;
    return std::nullopt;
  }
  if (colon == std::string_view::npos) {
    error = usage;
    return std::nullopt;
  }
  if (name == "uniform") {
    const auto degrees = parse_number(args);
    if (!degrees) {
      error = "field 'uniform:DEG' needs an angle in degrees, got '" + std::string(args) + "'";
      return std::nullopt;
    }
    spec.kind = FieldKind::kUniform;
    spec.degrees = *degrees;
    return spec;
  }
  if (name == "direction") {
    const auto parts = split(args, ',');
    std::vector<double> d;
    for (const std::string_view part : parts)
      if (const auto value = parse_number(part)) d.push_back(*value);
    if (parts.size() != 3 || d.size() != 3) {
      error = "field 'direction:DX,DY,DZ' needs three numbers, got '" + std::string(args) + "'";
      return std::nullopt;
    }
    if (d[0] == 0 && d[1] == 0 && d[2] == 0) {
      error = "field 'direction:DX,DY,DZ': the direction is zero";
      return std::nullopt;
    }
    spec.kind = FieldKind::kDirection;
    spec.direction = Point3(d[0], d[1], d[2]);
    return spec;
  }
  if (name == "circular" || name == "radial") {
    const auto parts = split(args, ',');
    const auto cx = parts.size() == 2 ? parse_number(parts[0]) : std::nullopt;
    const auto cy = parts.size() == 2 ? parse_number(parts[1]) : std::nullopt;
    if (!cx || !cy) {
      error = "field '" + std::string(name) + ":CX,CY' needs two numbers, got '" + std::string(args) + "'";
      return std::nullopt;
    }
    spec.kind = name == "circular" ? FieldKind::kCircular : FieldKind::kRadial;
    spec.center = Point2(*cx, *cy);
    return spec;
  }
  if (name == "point-data" || name == "cell-data") {
    spec.kind = FieldKind::kAttached;
    spec.attached.location = name == "point-data" ? io::DataLocation::kVertex : io::DataLocation::kTriangle;
    std::string_view array = args;
    if (const size_t last = array.rfind(':'); last != std::string_view::npos) {
      const std::string_view suffix = array.substr(last + 1);
      if (suffix == "vector" || suffix == "tensor") {
        spec.attached.kind = suffix == "vector" ? AttachedField::Kind::kVector : AttachedField::Kind::kTensor;
        array = array.substr(0, last);
      }
    }
    if (array.empty()) {
      error = "field '" + std::string(name) + ":NAME[:vector|:tensor]' needs the name of a data array";
      return std::nullopt;
    }
    spec.attached.name = std::string(array);
    return spec;
  }
  if (name == "samples") {
    if (trim(args).empty()) {
      error = "field 'samples:FILE.csv' needs a file name";
      return std::nullopt;
    }
    spec.kind = FieldKind::kSamples;
    spec.samples = std::filesystem::path(std::string(args));
    return spec;
  }
  error = "unknown field '" + std::string(name) + "'; " + usage;
  return std::nullopt;
}

bool read_samples_csv(const std::filesystem::path& path, FieldSamples& out, std::string& error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = path.string() + ": cannot open the samples file";
    return false;
  }
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) {
    error = path.string() + ": read error";
    return false;
  }
  return parse_samples_csv(text, path.string(), out, error);
}

bool parse_samples_csv(std::string_view text, const std::string& name, FieldSamples& out, std::string& error) {
  out = {};
  size_t line_number = 0;
  size_t columns = 0;  // 4 or 6, from the first sample line
  bool seen_data = false;
  for (const std::string_view raw_line : split(text, '\n')) {
    ++line_number;
    const std::string_view line = trim(raw_line);
    if (line.empty() || line.front() == '#') continue;
    const auto fields = split(line, ',');
    std::vector<double> values;
    for (const std::string_view field : fields) {
      if (const auto value = parse_number(field)) values.push_back(*value);
    }
    if (!seen_data && values.empty()) {
      seen_data = true;  // a header line such as "x,y,dx,dy"
      continue;
    }
    seen_data = true;
    // The first sample line says whether the file is planar (x,y,dx,dy) or in space (x,y,z,dx,dy,dz).
    if (columns == 0 && fields.size() == values.size() && (values.size() == 4 || values.size() == 6))
      columns = values.size();
    if (columns == 0 || fields.size() != columns || values.size() != columns) {
      error = name + ":" + std::to_string(line_number) + ": expected " +
              (columns == 6   ? "six finite numbers x,y,z,dx,dy,dz"
               : columns == 4 ? "four finite numbers x,y,dx,dy"
                              : "four finite numbers x,y,dx,dy or six x,y,z,dx,dy,dz") +
              " separated by commas" + (columns != 0 ? " (as the file's first sample line)" : "") + ", got '" +
              std::string(line) + "'";
      return false;
    }
    const bool space = columns == 6;
    const double dx = values[space ? 3 : 2], dy = values[space ? 4 : 3], dz = space ? values[5] : 0.0;
    if (dx == 0 && dy == 0 && dz == 0) {
      error = name + ":" + std::to_string(line_number) + ": the direction " + (space ? "(dx, dy, dz)" : "(dx, dy)") +
              " is zero";
      return false;
    }
    out.points.emplace_back(values[0], values[1]);
    out.directions.emplace_back(dx, dy);
    if (space) out.z.push_back({values[2], dz});
  }
  if (out.points.empty()) {
    error = name + ": no samples (expected lines x,y,dx,dy or x,y,z,dx,dy,dz)";
    return false;
  }
  return true;
}

Point2 analytic_direction(const FieldSpec& spec, const Point2& p) {
  switch (spec.kind) {
    case FieldKind::kUniform: {
      const double radians = std::fmod(spec.degrees, 360.0) * std::numbers::pi / 180.0;  // finite for any angle
      return Point2(std::cos(radians), std::sin(radians));
    }
    case FieldKind::kCircular: {
      const Point2 r = p - spec.center;
      const double length = std::hypot(r.x(), r.y());  // r.norm() overflows beyond 1e154
      return length > 0 ? Point2(-r.y() / length, r.x() / length) : Point2::Zero();
    }
    case FieldKind::kRadial: {
      const Point2 r = p - spec.center;
      const double length = std::hypot(r.x(), r.y());
      return length > 0 ? Point2(r / length) : Point2::Zero();
    }
    case FieldKind::kBoundary:
    case FieldKind::kSamples:
    case FieldKind::kAttached:
    case FieldKind::kDirection:
      break;
  }
  return Point2::Zero();
}

double direction_error_degrees(const Point2& a, const Point2& b, Averaging averaging) {
  if (a.squaredNorm() == 0 || b.squaredNorm() == 0) return 90;
  const double period = averaging == Averaging::kCross ? 90.0 : 180.0;
  double angle = std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b)) * 180.0 / std::numbers::pi;
  angle = std::fmod(std::fabs(angle), period);
  return std::min(angle, period - angle);
}

namespace {

std::vector<Point2> finite_vertices(const TriMesh& mesh, size_t reserve) {
  std::vector<Point2> points;
  points.reserve(reserve);
  for (const Point3& v : mesh.vertices) {
    if (v.allFinite()) points.push_back(xy(v));
  }
  return points;
}

}  // namespace

std::vector<Point2> field_check_points(const TriMesh& mesh) {
  std::vector<Point2> points = finite_vertices(mesh, mesh.vertices.size() + 4 * mesh.triangles.size());
  const size_t n = mesh.vertices.size();
  for (const auto& t : mesh.triangles) {
    if (t[0] >= n || t[1] >= n || t[2] >= n) continue;
    const Point2 a = xy(mesh.vertices[t[0]]), b = xy(mesh.vertices[t[1]]), c = xy(mesh.vertices[t[2]]);
    if (!a.allFinite() || !b.allFinite() || !c.allFinite()) continue;
    points.push_back((a + b + c) / 3);
    points.push_back((a + b) / 2);
    points.push_back((b + c) / 2);
    points.push_back((c + a) / 2);
  }
  return points;
}

AnalyticGrid analytic_grid(const FieldSpec& spec, const std::vector<Point2>& check_points, Averaging averaging,
                           double tolerance_degrees, int max_points_per_axis) {
  // Beyond this the box's size or its grid's points would overflow; the core refuses such meshes anyway
  // (COORDINATE_RANGE). Points outside the clamped box read the grid's nearest cell.
  constexpr double kMaxCoordinate = 1e300;
  Box box;
  for (const Point2& p : check_points) {
    if (p.allFinite()) box.add(p);  // a non-finite point has no place on a grid
  }
  if (box.empty()) box.add(Point2::Zero());
  const bool clamped = box.min.minCoeff() < -kMaxCoordinate || box.max.maxCoeff() > kMaxCoordinate;
  box.min = box.min.cwiseMax(-kMaxCoordinate).cwiseMin(kMaxCoordinate);
  box.max = box.max.cwiseMax(-kMaxCoordinate).cwiseMin(kMaxCoordinate);
  const Point2 size = box.max - box.min;
  const double diagonal = std::max(std::hypot(size.x(), size.y()), 1e-9 * std::max(1.0, box.max.cwiseAbs().maxCoeff()));
  const double margin = 0.01 * diagonal + 1e-12;
  box.min -= Point2::Constant(margin);
  box.max += Point2::Constant(margin);

  AnalyticGrid result;
  if (clamped) {
    std::ostringstream warning;
    warning << "coordinates beyond +-" << kMaxCoordinate << " lie outside the field's grid";
    result.warning = warning.str();
  }
  if (spec.kind == FieldKind::kUniform) {  // constant: two points per axis are exact
    GridSpec grid_spec;
    grid_spec.origin = box.min;
    grid_spec.spacing = box.max - box.min;
    grid_spec.nx = grid_spec.ny = 2;
    result.grid = sample_grid(spec, grid_spec);
    return result;
  }

  double h = (box.max - box.min).maxCoeff() / 8;
  for (;;) {
    result.grid = sample_grid(spec, grid_about(box, spec.center, h));
    const DirectionField field = DirectionField::from_grid(result.grid, averaging);
    result.max_error_degrees = 0;
    double failing_radius = 0;
    for (const Point2& p : check_points) {
      if (!p.allFinite()) continue;
      const Point2 exact = analytic_direction(spec, p);
      if (exact.squaredNorm() == 0) continue;  // the centre itself has no direction
      const double error = direction_error_degrees(field.direction_at(p), exact, averaging);
      result.max_error_degrees = std::max(result.max_error_degrees, error);
      if (error > tolerance_degrees) failing_radius = std::max(failing_radius, (p - spec.center).norm());
    }
    if (result.max_error_degrees <= tolerance_degrees) return result;
    const GridSpec& s = result.grid.spec;
    if (2 * std::max(s.nx, s.ny) > max_points_per_axis) {
      std::ostringstream warning;
      if (result.warning) warning << *result.warning << "; ";
      warning << "the field turns too fast near its centre (" << spec.center.x() << ", " << spec.center.y()
              << ") for a " << s.nx << "x" << s.ny << " grid: within " << failing_radius
              << " of it the interpolated direction is off by up to " << result.max_error_degrees
              << " degrees (elsewhere within " << tolerance_degrees << ")";
      result.warning = warning.str();
      return result;
    }
    h /= 2;
    ++result.refinements;
  }
}

bool make_field_options(const FieldSpec& spec, const TriMesh& mesh, Averaging averaging, FieldOptions& out,
                        std::vector<std::string>& notes, std::string& error) {
  out = {};
  out.averaging = averaging;
  switch (spec.kind) {
    case FieldKind::kBoundary:
      out.source = spec.boundary;
      return true;
    case FieldKind::kSamples:
      out.source = FieldSource::kSamples;
      return read_samples_csv(spec.samples, out.samples, error);
    case FieldKind::kDirection:
      out.source = FieldSource::kDirection;
      out.direction = spec.direction;
      return true;
    case FieldKind::kAttached:  // needs the file's data arrays: make_options (conversion.hpp) reads them
      error = "field '" + spec.attached.name + "': a data array field needs the file it comes from";
      return false;
    case FieldKind::kUniform:
    case FieldKind::kCircular:
    case FieldKind::kRadial: {
      // A uniform field's grid needs only the box of the check points, which the finite vertices span (the others
      // are means of them): not four points a triangle gathered (72 MB and about 40 ms for 1M triangles).
      AnalyticGrid grid = analytic_grid(
          spec,
          spec.kind == FieldKind::kUniform ? finite_vertices(mesh, mesh.vertices.size()) : field_check_points(mesh),
          averaging);
      if (grid.warning) notes.push_back(*grid.warning);
      out.source = FieldSource::kGrid;
      out.grid = std::move(grid.grid);
      return true;
    }
  }
  return true;
}

DirectionField build_field(const TriMesh& mesh, const FieldOptions& options) {
  TriMesh oriented = mesh;  // as the core does it: boundary tangents follow counter-clockwise triangles
  const MeshCheck check = validate_and_orient(oriented);
  DirectionField field;  // no direction anywhere, for a mesh the core would reject
  if (check.status.is_ok())
    quadify::build_field(oriented, check.adjacency, options, {}, 0, field);  // the pipeline's own field stage
  return field;
}

namespace {

// The first fault of validating cut_into_triangles' mesh, at the element of the file it falls in: the cut triangles
// are the mesh's `triangles` triangles, then two per quad.
std::string first_cut_fault(const Status& status, size_t triangles) {
  if (status.faults().empty()) return status.message();
  const Fault& fault = status.faults().front();
  const size_t t = static_cast<size_t>(std::max<int64_t>(fault.index, 0));
  return std::string(fault_kind_name(fault.kind)) + (fault.index < 0 ? std::string()
                                                     : t < triangles
                                                         ? " at triangle " + std::to_string(t)
                                                         : " at quad " + std::to_string((t - triangles) / 2));
}

}  // namespace

TriMesh cut_into_triangles(const QuadMesh& mesh) {
  TriMesh triangles;
  triangles.vertices = mesh.vertices;
  triangles.triangles = mesh.triangles;
  triangles.triangles.reserve(mesh.triangles.size() + 2 * mesh.quads.size());
  for (const auto& q : mesh.quads) {
    triangles.triangles.push_back({q[0], q[1], q[3]});
    triangles.triangles.push_back({q[1], q[2], q[3]});
  }
  return triangles;
}

void set_cut_sources(QuadMesh& mesh) {
  const auto nt = static_cast<int32_t>(mesh.triangles.size());
  mesh.triangle_sources.resize(mesh.triangles.size());
  for (int32_t t = 0; t < nt; ++t) mesh.triangle_sources[t] = t;
  mesh.quad_sources.resize(mesh.quads.size());
  for (size_t q = 0; q < mesh.quads.size(); ++q) {
    const auto first = static_cast<int32_t>(nt + 2 * q);
    mesh.quad_sources[q] = {first, first + 1};
  }
}

Status build_field_on_cut(const TriMesh& cut, size_t triangle_count, const FieldOptions& options,
                          double max_dihedral_deg, MeshField& out, std::vector<std::string>& warnings) {
  const bool needs_edges = options.source == FieldSource::kBoundary || options.source == FieldSource::kBoundaryIdw ||
                           options.source == FieldSource::kBoundaryLaplace;
  if (!needs_edges)
    return quadify::build_field(cut, TriAdjacency{}, options, {}, 0, out, {max_dihedral_deg, &warnings});
  TriMesh oriented = cut;  // boundary and feature edges come from the adjacency validation builds
  MeshCheck check = validate_and_orient(oriented);
  if (!check.status.is_ok()) {
    return {StatusCode::kInvalidArgument,
            "the boundary field is built from the boundary and feature edges of the mesh's triangles (each quad cut "
            "along a diagonal), which do not form a valid mesh here (" +
                first_cut_fault(check.status, triangle_count) +
                "); give a field that needs none (direction:, samples:, point-data:)"};
  }
  return quadify::build_field(oriented, check.adjacency, options, {}, 0, out, {max_dihedral_deg, &warnings});
}

bool build_field_for_mesh(const QuadMesh& mesh, const FieldSpec& spec, Averaging averaging, DirectionField& out,
                          std::string& error, std::vector<std::string>* notes) {
  // The triangles of the mesh give grids their extent and cell size (two mean edge lengths, choose_grid). Each
  // quad is cut along q1–q3, the side its two source triangles shared (QuadMesh), so that for a converted mesh
  // without split or smoothing these are the input's triangles and the grid is the one the conversion used; the
  // other diagonal is longer, and the wider cells it gave made e_d differ by a few percent.
  const TriMesh triangles = cut_into_triangles(mesh);
  FieldOptions options;
  std::vector<std::string> field_notes;
  if (!make_field_options(spec, triangles, averaging, options, field_notes, error)) return false;
  if (notes) notes->insert(notes->end(), field_notes.begin(), field_notes.end());
  // A grid or a sample set is a field of its own, as in the pipeline's field stage: it needs no valid
  // triangulation, so a collapsed or inverted quad (the elements this command exists to find) cannot take it
  // away. Only the harmonic field solves on the triangles, and says so when they do not form a valid mesh.
  switch (options.source) {
    case FieldSource::kGrid:
      out = DirectionField::from_grid(options.grid, averaging);
      return true;
    case FieldSource::kSamples:
      out = DirectionField::from_samples(options.samples, choose_grid(triangles, options.max_grid_points_per_axis),
                                         averaging, options.max_samples_per_cell);
      return true;
    case FieldSource::kBoundaryLaplace: {
      TriMesh oriented = triangles;
      const MeshCheck check = validate_and_orient(oriented);
      if (!check.status.is_ok()) {
        error =
            "boundary:laplace solves on the mesh's triangles (each quad cut along a diagonal), which do not form "
            "a valid mesh here (" +
            first_cut_fault(check.status, mesh.triangles.size()) + "); --field boundary needs no valid triangulation";
        return false;
      }
      const Status status = quadify::build_field(oriented, check.adjacency, options, {}, 0, out);
      if (!status.is_ok()) {
        error = "boundary:laplace: " + status.message();
        return false;
      }
      return true;
    }
    case FieldSource::kDirection: {
      const Status status = quadify::build_field(triangles, {}, options, {}, 0, out);
      if (!status.is_ok()) {
        error = "direction: " + status.message();
        return false;
      }
      return true;
    }
    case FieldSource::kBoundary:
    case FieldSource::kBoundaryIdw:
    case FieldSource::kAttached:  // not made from a FieldSpec
      break;
  }
  // §4.4 on the mesh's own boundary: one sample per boundary side, along the side as its face runs.
  const EdgeTopology topology = build_edge_topology(mesh.vertices.size(), mesh.quads, mesh.triangles);
  FieldSamples samples;
  auto add_sides = [&](size_t face, const auto& corners) {
    const int n = static_cast<int>(corners.size());
    for (int k = 0; k < n; ++k) {
      const int32_t edge = topology.edge_of(face, k);
      if (edge == kNone || topology.edge_face_count[static_cast<size_t>(edge)] != 1) continue;
      const Point2 a = xy(mesh.vertices[corners[k]]);
      const Point2 b = xy(mesh.vertices[corners[(k + 1) % n]]);
      if (a == b) continue;
      samples.points.push_back((a + b) / 2);
      samples.directions.push_back(b - a);
    }
  };
  for (size_t q = 0; q < mesh.quads.size(); ++q) add_sides(q, mesh.quads[q]);
  for (size_t t = 0; t < mesh.triangles.size(); ++t) add_sides(mesh.quads.size() + t, mesh.triangles[t]);
  if (samples.points.empty()) {
    error = "the mesh has no boundary edges to build a boundary field from";
    return false;
  }
  out = DirectionField::from_samples(samples, choose_grid(triangles, options.max_grid_points_per_axis), averaging,
                                     options.max_samples_per_cell);
  return true;
}

}  // namespace quadify::client
