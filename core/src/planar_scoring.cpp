#include "planar_scoring.hpp"

#include <array>
#include <cstring>

#include "quad_lanes.hpp"

namespace quadify::detail {
namespace {

using namespace quad_lanes;  // NOLINT(google-build-using-namespace): the lanes' own vocabulary

// The SoA copy of a chunk: the corners and the field's direction at each quad in, eqs. 6 and 7 out.
struct PlanarLanes {
  using Array = std::array<double, kMaxPlanarQuads>;
  Array u[4], v[4], dx, dy, e_g, e_d;
};

struct PlanarKernel {
  template <size_t W>
  [[gnu::always_inline]] static void run(PlanarLanes* lanes, size_t count) {
    static_assert(kMaxPlanarQuads % W == 0);
    using V = typename Lanes<W>::V;
    using M = typename Lanes<W>::M;
    PlanarLanes& r = *lanes;
    const auto load = [&](const PlanarLanes::Array& a, size_t first) {
      V x;
      std::memcpy(&x, &a[first], sizeof x);
      return x;
    };
    for (size_t first = 0; first < count; first += W) {
      std::array<V, 4> u, v;
      for (int k = 0; k < 4; ++k) u[k] = load(r.u[k], first), v[k] = load(r.v[k], first);
      const V e_g = geometric_irregularity<V, M>(u, v);
      const V e_d = directionality_error<V, M>(u, v, load(r.dx, first), load(r.dy, first));
      std::memcpy(&r.e_g[first], &e_g, sizeof e_g);
      std::memcpy(&r.e_d[first], &e_d, sizeof e_d);
    }
  }
};

// The corners of quads[first + lane], W lanes from `first`, in lanes: u the x of each corner, v its y.
template <size_t W, typename V>
[[gnu::always_inline]] inline void load_corners(const std::array<Quad, 4>& quads, size_t first, std::array<V, 4>& u,
                                                std::array<V, 4>& v) {
  for (size_t lane = 0; lane < W; ++lane)
    for (int k = 0; k < 4; ++k) u[k][lane] = quads[first + lane][k].x(), v[k][lane] = quads[first + lane][k].y();
}

struct ShapeKernel {
  template <size_t W>
  [[gnu::always_inline]] static void run(const std::array<Quad, 4>* quads, std::array<double, 4>* e_g) {
    using V = typename Lanes<W>::V;
    using M = typename Lanes<W>::M;
    for (size_t first = 0; first < 4; first += W) {
      std::array<V, 4> u, v;
      load_corners<W>(*quads, first, u, v);
      const V lanes = geometric_irregularity<V, M>(u, v);
      for (size_t lane = 0; lane < W; ++lane) (*e_g)[first + lane] = lanes[lane];
    }
  }
};

struct FiguresKernel {
  template <size_t W>
  [[gnu::always_inline]] static void run(const std::array<Quad, 4>* quads, const std::array<Point2, 4>* directions,
                                         FourFigures* out) {
    using V = typename Lanes<W>::V;
    using M = typename Lanes<W>::M;
    for (size_t first = 0; first < 4; first += W) {
      std::array<V, 4> u, v;
      V du, dv;
      load_corners<W>(*quads, first, u, v);
      for (size_t lane = 0; lane < W; ++lane)
        du[lane] = (*directions)[first + lane].x(), dv[lane] = (*directions)[first + lane].y();
      const V e_g = geometric_irregularity<V, M>(u, v), e_d = directionality_error<V, M>(u, v, du, dv);
      for (size_t lane = 0; lane < W; ++lane) out->e_g[first + lane] = e_g[lane], out->e_d[first + lane] = e_d[lane];
    }
  }
};

}  // namespace

FourFigures four_figures(const std::array<Quad, 4>& quads, const std::array<Point2, 4>& directions, int width) {
  FourFigures figures;
  in_lanes<FiguresKernel>(width, &quads, &directions, &figures);
  return figures;
}

std::array<double, 4> four_irregularities(const std::array<Quad, 4>& quads, int width) {
  std::array<double, 4> e_g;
  in_lanes<ShapeKernel>(width, &quads, &e_g);
  return e_g;
}

void score_planar_quads(std::span<PlanarCandidate> quads, const FieldView& field, double weight, int width) {
  const size_t n = quads.size();
  if (n == 0) return;
  PlanarLanes r;
  for (size_t i = 0; i < n; ++i) {
    const PlanarCandidate& c = quads[i];
    for (int k = 0; k < 4; ++k) r.u[k][i] = c.quad[k].x(), r.v[k][i] = c.quad[k].y();
    // eq. 7 reads the field only with a weight (quad_score): without, no direction, and eq. 7 is 0.
    const Point2 d = weight > 0 ? field.in_plane(c.quad, c.t0, c.t1) : Point2::Zero();
    r.dx[i] = d.x(), r.dy[i] = d.y();
  }
  for (size_t i = n; i % 4 != 0; ++i) {  // the spare lanes of the last step repeat the last quad
    for (int k = 0; k < 4; ++k) r.u[k][i] = r.u[k][n - 1], r.v[k][i] = r.v[k][n - 1];
    r.dx[i] = r.dx[n - 1], r.dy[i] = r.dy[n - 1];
  }
  in_lanes<PlanarKernel>(width, &r, n);
  for (size_t i = 0; i < n; ++i) {
    PlanarCandidate& c = quads[i];
    c.e_g = r.e_g[i];
    c.is_candidate = !(c.e_g >= 1.0 && !is_strictly_convex(c.quad));  // a non-convex quad is never formed
    c.e_d = weight > 0 ? r.e_d[i] : 0.0;
  }
}

}  // namespace quadify::detail
