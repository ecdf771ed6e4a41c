// Internal: a planar mesh's candidates scored many at a time (score_candidates' planar path): eqs. 6 and 7 on SIMD
// lanes (quad_lanes.hpp), the field read one quad at a time. Each quad gets the figures quad_score gives it alone,
// bit for bit.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>

#include "quadify/field/surface_field.hpp"
#include "quadify/pairing.hpp"
#include "quadify/quality.hpp"

namespace quadify::detail {

struct PlanarCandidate {
  Quad quad;
  int32_t t0, t1;
  bool is_candidate = false;  // out: convex (eq. 6 below 1, or strictly convex)
  double e_g = 0, e_d = 0;    // out
};

// A scored quad's figures as ScoredSides keeps them (pairing.hpp): kNotScored where e_g is not finite, so that no
// figure of a candidate is taken for the mark of one that is not.
inline QuadFigures scored_figures(const PlanarCandidate& c) {
  if (!c.is_candidate) return {std::numeric_limits<double>::infinity(), 0.0};
  return std::isfinite(c.e_g) ? QuadFigures{c.e_g, c.e_d} : kNotScored;
}

// quad_score's planar branch for every quad of `quads` (at most kMaxPlanarQuads), on lanes of `width` doubles (4 or
// 2; 0: 4 where the CPU runs AVX2).
constexpr size_t kMaxPlanarQuads = 64;
void score_planar_quads(std::span<PlanarCandidate> quads, const FieldView& field, double weight, int width = 0);

// geometric_irregularity (eq. 6) of four quads in the plane at once, on lanes as above: each the scalar function's
// bits (1 for a quad it rejects early).
std::array<double, 4> four_irregularities(const std::array<Quad, 4>& quads, int width = 0);

// The same with directionality_error (eq. 7) of each quad along directions[i] (unit, or zero for no preference: e_d
// 0): both the scalar functions' bits.
struct FourFigures {
  std::array<double, 4> e_g, e_d;
};
FourFigures four_figures(const std::array<Quad, 4>& quads, const std::array<Point2, 4>& directions, int width = 0);

}  // namespace quadify::detail
