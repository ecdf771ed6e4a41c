// Scoring the quads two adjacent triangles can form (eq. 8) and pairing triangles (Figure 6).
#pragma once

#include <array>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "quadify/control.hpp"
#include "quadify/field/direction_field.hpp"
#include "quadify/mesh.hpp"
#include "quadify/quality.hpp"

namespace quadify {

enum class PairingStrategy { kGreedy, kRepair, kOptimal };

// What a conversion uses unless told: repair (greedy, then alternating paths through the leftovers; issue 13's
// targets in docs/QUALITY.md). kGreedy is the paper's method.
constexpr PairingStrategy kDefaultPairing = PairingStrategy::kRepair;

// A quad that triangles t0 and t1 can form (t0 first in the input's numbering), with its score
// e = (1 − a)·e_g + a·e_d.
struct Candidate {
  double score;
  Index t0, t1;
};

// The quad of triangles t and its neighbour across side k of t, counter-clockwise, starting at the
// vertex of t opposite the shared side. (Inline: scoring forms one for every candidate.)
inline std::array<Index, 4> quad_of(const TriMesh& mesh, Index t, int side, Index neighbour) {
  const auto& a = mesh.triangles[t];
  const Index from = a[side], to = a[(side + 1) % 3], apex = a[(side + 2) % 3];
  const auto& b = mesh.triangles[neighbour];
  Index other = b[0];
  for (Index v : b)
    if (v != from && v != to) other = v;
  return {apex, from, other, to};
}

// Eq. 8's score of a quad and the two figures it is made of: e_g (eq. 6) and e_d (eq. 7), as the metrics compute
// them for the same quad (e_d is computed only for a > 0: with a = 0 it is 0 here).
struct QuadScore {
  double score;  // e = (1 − a)·e_g + a·e_d (a surface's rounded to kSurfaceScoreQuantum)
  double e_g, e_d;
};

// Eq. 8 itself, a planar quad's score: e = (1 − a)·e_g + a·e_d.
inline double eq8_score(double e_g, double e_d, double weight) { return (1 - weight) * e_g + weight * e_d; }

// Eq. 8's score e = (1 − a)·e_g + a·e_d of the quad with corners `q` (counter-clockwise) made of the triangles
// t0 = (q0, q1, q3) and t1 = (q1, q2, q3) of the field's mesh (t1 kNone: a quad of t0 alone), which the field is read
// on; nullopt where it is no candidate: not strictly convex, or (on a surface) warped beyond the angle whose cosine
// is `cos_max_warp` (warp_exceeds). A planar field reads q's (x, y); a surface field, q in its best-fit plane, the
// score rounded to kSurfaceScoreQuantum. What score_candidates gives each pair.
std::optional<QuadScore> quad_score(const std::array<Point3, 4>& q, const FieldView& field, double weight, int32_t t0,
                                    int32_t t1, double cos_max_warp);
// quad_score's planar branch (field.is_planar()) for a quad with sides quad_sides(q) whose eq. 6 irregularity e_g
// (geometric_irregularity's bits) is known already.
std::optional<QuadScore> planar_quad_score(const Quad& q, const QuadSidesOf<Point2>& sides, double e_g,
                                           const FieldView& field, double weight, int32_t t0, int32_t t1);

// Quads scored before score_candidates (the flips' first scores, flip.cpp), for it to take instead of scoring them
// again: at [t][k], the figures of the quad across side k of triangle t, where t is the pair's triangle first in the
// input's numbering, with the bits score_candidates' planar path gives that pair (the field read by point, so that a
// flip does not change what it reads); e_g +inf where that quad is no candidate, kNotScored where it is not known.
// Allocated unfilled (its maker writes every entry, side by side on its threads: a million triangles' 48 MB).
struct ScoredSides {
  std::unique_ptr<std::array<QuadFigures, 3>[]> sides;
  size_t count = 0;  // triangles

  void allocate(size_t triangles) {
    sides = std::make_unique_for_overwrite<std::array<QuadFigures, 3>[]>(triangles);
    count = triangles;
  }
  size_t size() const { return count; }
  bool empty() const { return count == 0; }
  std::array<QuadFigures, 3>& operator[](size_t t) { return sides[t]; }
  const std::array<QuadFigures, 3>& operator[](size_t t) const { return sides[t]; }
};
inline constexpr QuadFigures kNotScored = {std::numeric_limits<double>::quiet_NaN(), 0.0};

// Every adjacent pair whose quad is strictly convex, scored once (the field is read at the quad's
// area centroid), in (t0, t1) order. Pairs across a region border or a tagged edge are left out.
// A planar field scores the quad in the plane; a surface field, in the quad's best-fit plane (quality.hpp's
// SurfaceQuad), with scores rounded to kSurfaceScoreQuantum so that ties stay ties under rigid motions.
// On a surface a quad warped more than max_warp_deg (warp_deg: either diagonal's split) is no candidate either.
// Runs on up to `threads` threads (0: all cores); the result does not depend on it. False if cancelled.
// `input_triangle` (empty: the mesh is numbered as the input) gives a renumbered mesh's input triangle ids: t0 is then
// the input's first, and each quad is formed from t0, so that the candidates and their scores are the ones the input
// itself would give (renumbered); they come in the mesh's triangle order, each triangle's by the input id of t1, and
// sort_candidates given the same ids puts their ties in the input's order.
// `figures` (null: not kept) gets each candidate's QuadScore figures by the edge its triangles share
// (adjacency.topology's numbering), e_g NaN on an interior edge that is no candidate (a boundary edge's: zeros, no quad
// has it). Read only through quad_figures.
// `scored` (null: none; planar meshes only): quads scored already (ScoredSides, of this mesh with these ids and
// weight), taken as they are; the rest are scored here. The same candidates and figures either way.
// `touching` (empty: every pair) keeps only the pairs with a triangle t whose touching[t] is nonzero: the full list's
// candidates of those pairs, in its order (what a triangulation changed in a few places needs scored again).
bool score_candidates(const TriMesh& mesh, const TriAdjacency& adjacency, const FieldView& field, double weight,
                      std::vector<Candidate>& out, const RunControl& control = {}, int threads = 0,
                      double max_warp_deg = std::numeric_limits<double>::infinity(),
                      std::span<const Index> input_triangle = {}, std::vector<QuadFigures>* figures = nullptr,
                      const ScoredSides* scored = nullptr, std::span<const uint8_t> touching = {});

// A surface's scores are multiples of this (2^-40): scores that differ only by rounding (a rigidly moved copy of
// a mesh) stay equal, and their order is (t0, t1) as for equal planar scores.
constexpr double kSurfaceScoreQuantum = 0x1p-40;

// Sorts by score ascending, ties by (t0, t1): the same order on every machine. Expects the (t0, t1) order
// score_candidates makes (a stable radix sort on the score's bits keeps it for ties). With `input_triangle`, the
// candidates of a renumbered mesh as score_candidates gives them with the same ids: ties by the input ids of
// (t0, t1), the order the input itself would give. Runs on up to `threads` threads (0: all cores); the order does not
// depend on it.
void sort_candidates(std::vector<Candidate>& candidates, int threads = 1, std::span<const Index> input_triangle = {});

// mate[t] is the triangle t is paired with, or kNone.
struct Pairing {
  std::vector<int32_t> mate;
  size_t pairs = 0;
};

// Figure 6: take candidates in order, keep one whenever both triangles are still unpaired.
Pairing pair_greedy(size_t triangle_count, const std::vector<Candidate>& sorted);

// The quad-dominant mesh of a pairing: quads formed from their triangle first in the input's numbering
// (`input_triangle` as for score_candidates), in the order of that triangle in `mesh`, then the leftovers.
// Runs on up to `threads` threads (0: all cores); the result does not depend on it.
QuadMesh assemble(const TriMesh& mesh, const TriAdjacency& adjacency, const Pairing& pairing,
                  std::span<const Index> input_triangle = {}, int threads = 0);

// The figures scoring kept (score_candidates' `figures`, on the same mesh and adjacency) of each quad of `assembled`
// (assemble's), in its order: the bits compute_metrics would compute, since assembly forms each quad with quad_of
// from the triangle and side scoring formed it from (with a > 0: scoring computes no e_d at a = 0). e_g is NaN for a
// quad that was no candidate (a strategy's pair drop_invalid_pairs keeps); the metrics compute its figures.
// Runs on up to `threads` threads (0: all cores).
std::vector<QuadFigures> quad_figures(const QuadMesh& assembled, const TriAdjacency& adjacency,
                                      const std::vector<QuadFigures>& by_edge, int threads = 0);

}  // namespace quadify
