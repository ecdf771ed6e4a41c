// Internal: a surface's candidates scored many at a time (score_candidates' surface path). Each quad gets the figures
// quad_score gives it alone, bit for bit.
#pragma once

#include <cstdint>
#include <span>

#include "quadify/field/surface_field.hpp"
#include "quadify/quality.hpp"

namespace quadify::detail {

// A quad on a surface being scored: its corners and triangles given, the rest once scored. (Constructed from them
// alone: a value-initialised one would be zeroed whole first, as long as scoring its corners' frame.)
struct SurfaceCandidate {
  SurfaceCandidate(const std::array<Point3, 4>& corners, int32_t t0, int32_t t1) : t0(t0), t1(t1) {
    quad.corners = corners;
  }
  SurfaceQuad quad;
  int32_t t0, t1;
  bool is_candidate = false;
  double e_g = 0, e_d = 0;
  FieldPoint point;  // where eq. 7 reads the field (directionality_point)
};

// quad_score's surface branch for every quad of `quads` (at most kMaxSurfaceQuads), in steps each taken for all of them
// before the next: a quad's scoring is one long chain of dependent divisions and square roots (its frame, the source
// triangle's, the field's decode, eq. 7), and the CPU overlaps the chains of many quads only where their steps are
// short and side by side; and each step in SIMD lanes (score_quads_in_lanes, read_directionality) where it can be.
constexpr size_t kMaxSurfaceQuads = 56;
void score_surface_quads(std::span<SurfaceCandidate> quads, const FieldView& field, double weight, double cos_max_warp);

// The first steps of score_surface_quads: each quad's warp test (warp_exceeds of quad_splits: is_candidate) and, for a
// candidate, its frame and corners in it (surface_quad), eq. 6 (geometric_irregularity) and where eq. 7 reads the field
// (directionality_point), in lanes of `width` as read_directionality below; a quad that leaves the common case (at one
// z, not finite, a degenerate normal or first side) by those functions themselves.
void score_quads_in_lanes(std::span<SurfaceCandidate> quads, double cos_max_warp, int width = 0);

// Eq. 7 (e_d) for each of `count` (≤ kMaxSurfaceQuads) quads, as directionality_error(*quad[i], field, …) gives it: the
// field read at point[i] (FieldView::begin_read, blend, decode), carried onto the quad's plane (direction_onto) and
// expressed in it, unit (directionality_tangent: into `tangent`, if given), eq. 7 of the quad along it. In lanes of
// `width` doubles (4 or 2; 0: 4 where the CPU runs AVX2), the bits of those steps one read at a time; a read that
// leaves the common case (a triangle or quad at one z, a value with no tangent part, a blend that cancels, not finite,
// …) is taken by those steps themselves. False (nothing written) for a field the lanes do not read: a grid, tensors,
// or vectors averaged as vectors (kPaper). `in_steps` (if given) counts the reads taken by the steps.
bool read_directionality(const FieldView& field, const SurfaceQuad* const* quad, const FieldPoint* point, size_t count,
                         double* e_d, Point2* tangent = nullptr, int width = 0, size_t* in_steps = nullptr);

}  // namespace quadify::detail
