// Internal: moving vertices one by one to make the quads around them squarer (a pattern search on their summed score,
// the worst of them worse only up to a ceiling), and the validity rule every such move keeps. Remesh runs it on the
// points it placed (descend_on_quads' TriMesh form), guarded smoothing after its passes on remesh's all-quad split.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>

#include "quadify/control.hpp"
#include "quadify/geometry.hpp"
#include "quadify/mesh.hpp"

namespace quadify::detail {

constexpr double kRelaxedArea = 1e-6;       // a moved point's triangles keep |2·area| above this·(longest side)²
constexpr double kRelaxedConvexity = 1e-3;  // … and its quads every corner's sine above this

// Whether the triangle is counter-clockwise with |2·area| above kRelaxedArea·(its longest side)².
inline bool relaxed_triangle_ok(const Point2& a, const Point2& b, const Point2& c) {
  const double longest2 = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
  return cross(b - a, c - a) > kRelaxedArea * longest2;
}

struct DescentSettings {
  double shape_above = 0.3;   // a vertex is searched where one of its quads has e_g above this
  double field_weight = 0.5;  // the summed score's weight of e_d against e_g (eq. 8's a)
  int sweeps = 1;             // over the vertices searched; after the first, only those whose elements have moved
  double step = 0.1;          // the first step, of the mean length of the vertex's quads' sides at it
  int rounds = 4;             // steps tried, each taken or halved
  double shape_ceiling = 0;   // a step may raise the worst e_g of the vertex's quads up to this (0: never raise it)
  double quality_floor = 0;   // … and may not lower their least scaled Jacobian below min(this, as it was) (0: > 0)
  // At most this many searches in all sweeps together: where a sweep would exceed it, only the vertices whose worst
  // quad is worst are searched (ties: the lower index first), as many as are left. It bounds the time on large meshes
  // (a search costs about 3.5 µs of one core: 50,000 about 0.09 s on two) and leaves small ones their sweeps.
  size_t max_searches = std::numeric_limits<size_t>::max();
};

// Remesh's search: from the quads above 0.05 e_g, the score 0.7·e_g + 0.3·e_d, ten sweeps, a step free to raise the
// worst e_g of the vertex's quads up to 0.3, at most 50,000 searches (about 0.1 s at 1M triangles,
// docs/PERFORMANCE.md). Against one sweep from 0.3 at (e_g + e_d)/2, remesh_strip.py's means over the 18 meshes at 1k
// and 10k: repair's e_g 15–18 % lower with each field, e_d 13–16 % higher (docs/QUALITY.md, session 20).
inline constexpr DescentSettings kRemeshDescent{
    .shape_above = 0.05, .field_weight = 0.3, .sweeps = 10, .shape_ceiling = 0.3, .max_searches = 50'000};

// The pattern search over `movable` (vertices of `at`, in the order their classes are formed): a vertex with a quad
// of e_g above settings.shape_above takes steps along ±x and ±y, the first that helps, the step halved when none
// does. A step helps where it lowers the summed score (1 − a)·e_g + a·e_d of the vertex's quads (e_d of the quad whose
// corner k is the vertex against corner_direction[4·quad + k]: unit, or zero for no preference), leaves their worst
// e_g at most max(as it was, shape_ceiling), their least scaled Jacobian at least min(as it was, quality_floor), every
// triangle around the vertex counter-clockwise (relaxed_triangle_ok) and every quad around it strictly convex (each
// corner's sine above kRelaxedConvexity). A vertex whose elements are not all so already is not searched. Each sweep
// searches again only the vertices an element of which has moved since their last search (from the same star a
// search takes the same steps). In classes no two of whose vertices share an element, one class after the other, the
// searches of a class side by side on up to `threads` threads (0: all cores): the same result on any number. At most
// settings.max_searches searches in all, the vertices of the worst quads first where a sweep would exceed it. Only
// `at[movable]` changes; with `control`, no sweep starts once it is cancelled. How many searches moved their vertex.
size_t descend_on_quads(std::span<Point2> at, std::span<const uint32_t> movable,
                        std::span<const std::array<Index, 4>> quads, std::span<const std::array<Index, 3>> triangles,
                        std::span<const Point2> corner_direction, const DescentSettings& settings, int threads,
                        const RunControl* control = nullptr);

// Remesh's form, after relax_on_quads: the vertices of `mesh` from `first_free` on (the ones before never move, not a
// bit), judged on the quads of `paired` (a pairing of `mesh` in its vertex numbers; only their corners are read) and
// the triangles of `mesh`, e_d against each vertex's arm of the field's cross (`direction`: unit, per vertex) in the
// quads at it, with kRemeshDescent. Each step taken lowers the summed score of all the quads.
size_t descend_on_quads(TriMesh& mesh, size_t first_free, const QuadMesh& paired, std::span<const Point2> direction,
                        int threads);

}  // namespace quadify::detail
