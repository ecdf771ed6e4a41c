#include "quad_descent.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <vector>

#include "parallel.hpp"
#include "planar_scoring.hpp"
#include "quadify/pairing.hpp"
#include "quadify/quality.hpp"
#include "vertex_rows.hpp"

namespace quadify::detail {
namespace {

// How many searches make one block of a thread's work.
constexpr size_t kSearchesPerBlock = 512;

}  // namespace

size_t descend_on_quads(std::span<Point2> at, std::span<const uint32_t> movable,
                        std::span<const std::array<Index, 4>> quads, std::span<const std::array<Index, 3>> triangles,
                        std::span<const Point2> corner_direction, const DescentSettings& settings, int threads,
                        const RunControl* control) {
  const size_t nv = at.size();
  if (movable.empty()) return 0;
  const VertexRows quad_corners = corner_rows(nv, quads), triangle_corners = corner_rows(nv, triangles);
  auto quad_at = [&](uint32_t f) {
    const auto& q = quads[f];
    return Quad{at[q[0]], at[q[1]], at[q[2]], at[q[3]]};
  };
  // Each quad's e_g, kept current as its corners move.
  std::vector<double> shape(quads.size());
  for_each_block(quads.size(), threads, [&](size_t, size_t begin, size_t end) {
    for (size_t f = begin; f < end; ++f) shape[f] = geometric_irregularity(quad_at(static_cast<uint32_t>(f)));
  });
  // The summed score of v's quads with v at `at[v]`, their e_g in `star_shape` (in quad_corners.row(v)'s order).
  // eqs. 6 and 7 four quads at a time on lanes (four_figures: the scalar functions' bits).
  auto star_score = [&](size_t v, std::vector<double>& star_shape) {
    const auto row = quad_corners.row(v);
    star_shape.resize(row.size());
    double sum = 0;
    for (size_t first = 0; first < row.size(); first += 4) {
      std::array<Quad, 4> four;
      std::array<Point2, 4> directions;
      for (size_t i = 0; i < 4; ++i) {
        const uint32_t code = row[std::min(first + i, row.size() - 1)];
        four[i] = quad_at(code / 4), directions[i] = corner_direction[code];
      }
      const FourFigures figures = four_figures(four, directions);
      for (size_t i = 0; i < 4 && first + i < row.size(); ++i) {
        star_shape[first + i] = figures.e_g[i];
        sum += eq8_score(figures.e_g[i], figures.e_d[i], settings.field_weight);
      }
    }
    return sum;
  };
  // The smallest scaled Jacobian of v's quads (1 without any), or 0 where one of its triangles is not counter-clockwise
  // enough (relaxed_triangle_ok) or one of its quads not strictly convex (kRelaxedConvexity).
  auto star_quality = [&](size_t v) {
    for (uint32_t code : triangle_corners.row(v)) {
      const auto& t = triangles[code / 3];
      if (!relaxed_triangle_ok(at[t[0]], at[t[1]], at[t[2]])) return 0.0;
    }
    double least = 1;
    for (uint32_t code : quad_corners.row(v)) least = std::min(least, scaled_jacobian(quad_at(code / 4)));
    return least > kRelaxedConvexity ? least : 0.0;
  };
  // The pattern search from v; reads the corners of v's triangles and quads, writes at[v] and shape[] of v's quads.
  // Whether v moved.
  auto search = [&](size_t v, std::vector<double>& star_shape, std::vector<double>& best_shape) {
    const double quality = star_quality(v);
    if (quality == 0) return false;
    const double least_quality = std::min(quality, settings.quality_floor);
    const auto row = quad_corners.row(v);
    const Point2 start = at[v];
    double best = star_score(v, best_shape);
    const double worst = std::max(settings.shape_ceiling, *std::max_element(best_shape.begin(), best_shape.end()));
    double step = 0;
    for (uint32_t code : row) step += (at[quads[code / 4][(code % 4 + 1) % 4]] - start).norm();
    step *= settings.step / static_cast<double>(row.size());
    for (int round = 0; round < settings.rounds; ++round) {
      const Point2 here = at[v];
      bool better = false;
      for (const Point2& d : {Point2(step, 0), Point2(-step, 0), Point2(0, step), Point2(0, -step)}) {
        at[v] = here + d;
        const double score = star_score(v, star_shape);
        if (score < best && *std::max_element(star_shape.begin(), star_shape.end()) <= worst) {
          const double after = star_quality(v);
          if (after > 0 && after >= least_quality) {
            best = score;
            best_shape.swap(star_shape);
            better = true;
            break;
          }
        }
      }
      if (!better) {
        at[v] = here;
        step /= 2;
      }
    }
    if (at[v] == start) return false;
    for (size_t i = 0; i < row.size(); ++i) shape[row[i] / 4] = best_shape[i];
    return true;
  };
  auto for_each_sharing = [&](uint32_t v, auto&& visit) {
    for (uint32_t code : triangle_corners.row(v))
      for (Index u : triangles[code / 3]) visit(u);
    for (uint32_t code : quad_corners.row(v))
      for (Index u : quads[code / 4]) visit(u);
  };
  // Each sweep: the movable vertices with a quad far from square whose elements changed since they were last searched
  // (all, the first time: a search from the same star takes the same steps), in classes no two of whose vertices
  // share a triangle or a quad (independent_classes), one class after the other, the searches of a class side by side.
  std::vector<uint8_t> moved(nv, 0), changed(nv, 1);
  std::atomic<size_t> moves{0};
  size_t searches = 0;
  for (int sweep = 0; sweep < settings.sweeps; ++sweep) {
    if (control && control->cancelled && control->cancelled()) break;
    std::vector<uint32_t> searched;
    for (uint32_t v : movable) {
      const auto row = quad_corners.row(v);
      if (changed[v] &&
          std::any_of(row.begin(), row.end(), [&](uint32_t code) { return shape[code / 4] > settings.shape_above; }))
        searched.push_back(v);
    }
    if (searched.empty() || searches == settings.max_searches) break;
    if (searched.size() > settings.max_searches - searches) {  // the vertices of the worst quads, as many as are left
      std::vector<std::pair<double, uint32_t>> worst(searched.size());
      for (size_t i = 0; i < searched.size(); ++i) {
        double w = 0;
        for (uint32_t code : quad_corners.row(searched[i])) w = std::max(w, shape[code / 4]);
        worst[i] = {-w, searched[i]};
      }
      const auto keep = static_cast<std::ptrdiff_t>(settings.max_searches - searches);
      std::nth_element(worst.begin(), worst.begin() + keep, worst.end());
      searched.resize(static_cast<size_t>(keep));
      for (size_t i = 0; i < searched.size(); ++i) searched[i] = worst[i].second;
      std::sort(searched.begin(), searched.end());
    }
    searches += searched.size();
    const auto classes = independent_classes(nv, searched, for_each_sharing);
    for (const auto& members : classes)
      for_each_block(
          members.size(), threads,
          [&](size_t, size_t begin, size_t end) {
            std::vector<double> star_shape, best_shape;
            size_t count = 0;
            for (size_t i = begin; i < end; ++i)
              count += moved[members[i]] = search(members[i], star_shape, best_shape);
            moves += count;
          },
          kSearchesPerBlock);
    if (sweep + 1 == settings.sweeps) break;
    for_each_block(movable.size(), threads, [&](size_t, size_t begin, size_t end) {
      for (size_t i = begin; i < end; ++i) {
        bool any = false;
        for_each_sharing(movable[i], [&](uint32_t u) { any = any || moved[u]; });
        changed[movable[i]] = any;
      }
    });
    for (uint32_t v : searched) moved[v] = 0;
  }
  return moves;
}

size_t descend_on_quads(TriMesh& mesh, size_t first_free, const QuadMesh& paired, std::span<const Point2> direction,
                        int threads) {
  const size_t nv = mesh.vertices.size();
  if (first_free >= nv) return 0;
  std::vector<Point2> at(nv);
  for (size_t v = 0; v < nv; ++v) at[v] = xy(mesh.vertices[v]);
  std::vector<uint32_t> movable(nv - first_free);
  for (size_t i = 0; i < movable.size(); ++i) movable[i] = static_cast<uint32_t>(first_free + i);
  std::vector<Point2> corner_direction(4 * paired.quads.size());
  for (size_t f = 0; f < paired.quads.size(); ++f)
    for (size_t k = 0; k < 4; ++k) corner_direction[4 * f + k] = direction[paired.quads[f][k]];
  const size_t moves =
      descend_on_quads(at, movable, paired.quads, mesh.triangles, corner_direction, kRemeshDescent, threads);
  const double z = mesh.vertices[first_free].z();
  for (size_t v = first_free; v < nv; ++v) mesh.vertices[v] = Point3(at[v].x(), at[v].y(), z);
  return moves;
}

}  // namespace quadify::detail
