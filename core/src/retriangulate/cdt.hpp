// Internal: the constrained Delaunay triangulation of points in the plane with segments that must be sides of it
// (issue 13: remesh triangulates its new points inside the input's kept boundary). Our own code: CGAL's 2D
// triangulations are GPL-3.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "quadify/control.hpp"
#include "quadify/geometry.hpp"
#include "quadify/mesh.hpp"
#include "quadify/status.hpp"

namespace quadify::detail {

// Why a segment could not be made a side: it passes through a point, or it crosses an earlier segment.
struct SegmentConflict {
  size_t segment = 0;
  int64_t crosses = -1;  // the earlier segment it crosses, or -1
  int64_t through = -1;  // the point strictly inside it, or -1
};

struct Triangulation {
  std::vector<std::array<Index, 3>> triangles;      // counter-clockwise, indices into the input points
  std::vector<std::array<int32_t, 3>> neighbor;     // across side (k, k+1); kNone on the hull
  std::vector<std::array<uint8_t, 3>> constrained;  // side (k, k+1) lies on a segment (1) or not (0)
  std::optional<SegmentConflict> conflict;          // set, and nothing else, when a segment through a point or
                                                    // two that cross were the fault
};

// The constrained Delaunay triangulation of the convex hull of `points` (all distinct, finite, not all on one line)
// with every segment (a pair of point indices) a union of triangle sides: each triangle's circumcircle holds no
// point strictly inside that the triangle sees past no segment. Points inserted in Hilbert order (Bowyer–Watson,
// walking from the last triangle made, exact predicates), then each segment recovered by flipping the edges it
// crosses (Sloan 1993) and the Delaunay property restored around it by Lawson flips that never cross a segment.
// Exact for coordinates of any magnitude (scaled by a power of two so that the largest is in [1, 2)); a nonzero
// coordinate nearer 0 than 2^-150 of the largest (kCoordinateRange, naming the point) is refused, since exact
// arithmetic on doubles cannot resolve it beside the largest.
// Segments may share endpoints and repeat. Returns kInvalidArgument naming the fault (a point: its index; a segment:
// its index and its ends) for a non-finite or repeated point, all points on one line, a segment out of range or of
// one point, a segment through a third point, or two segments that cross; kCancelled when `control` asks (polled).
// `names`, when given (one per point), are the caller's numbers of the points: the messages name points by them,
// so that a caller triangulating a subset of its vertices reports its own vertex ids.
Status constrained_delaunay(std::span<const Point2> points, std::span<const std::array<Index, 2>> segments,
                            const RunControl* control, Triangulation& out, std::span<const Index> names = {});

// `cdt`, constrained_delaunay's triangulation of points[0, first) and some segments, with the points from `first` on
// inserted one at a time: the triangle that holds each split in three (or the two beside the side it lies on, in
// four), then Lawson flips that never cross a segment until every side off the segments is locally Delaunay again.
// So the constrained Delaunay triangulation of all the points with those segments: where four points are cocircular
// it may be another than constrained_delaunay's of them all. Each new point must lie inside the hull of the points
// before it, on no segment and at no point: kInvalidArgument naming it (by its index) otherwise; kCancelled when
// `control` asks. On any fault `cdt` is left empty.
Status insert_points(std::span<const Point2> points, size_t first, const RunControl* control, Triangulation& cdt);

// insert_points, or where it refuses a point (outside the hull of those before it, on its hull, on a segment or at a
// point), constrained_delaunay of all the points with `segments` (those `cdt` was made with) again: so the
// constrained Delaunay triangulation of all the points with those segments either way, unless constrained_delaunay
// refuses them too (its fault); kCancelled when `control` asks.
Status insert_or_triangulate(std::span<const Point2> points, size_t first,
                             std::span<const std::array<Index, 2>> segments, const RunControl* control,
                             Triangulation& cdt);

}  // namespace quadify::detail
