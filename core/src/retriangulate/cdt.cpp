// The constrained Delaunay triangulation (cdt.hpp). Triangles live in flat arrays with a ghost vertex (index n)
// closing the hull: each hull side carries a ghost triangle, so that a point outside the hull is inserted as any
// other (its conflict region takes in the ghosts whose hull side it sees) and every vertex's triangles form a full
// cycle. Ghosts are dropped at the end.
#include "retriangulate/cdt.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <string>

#include "radix_sort.hpp"
#include "retriangulate/predicates.hpp"

namespace quadify::detail {
namespace {

inline int next(int k) { return k == 2 ? 0 : k + 1; }
inline int prev(int k) { return k == 0 ? 2 : k - 1; }

// A coordinate in messages: 9 significant digits, so that 1e-320 does not read as 0.
std::string number_text(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", x);
  return text;
}

// What messages call point i: the caller's number for it (cdt.hpp's `names`), else i.
std::string point_name(std::span<const Index> names, Index i) { return std::to_string(names.empty() ? i : names[i]); }

Status segment_fault(size_t segment, std::string message) {
  return Status::invalid({{FaultKind::kBadConstrainedEdge, static_cast<int64_t>(segment), std::move(message)}}, 1);
}

constexpr int kLeastCoordinateExponent = 150;  // a nonzero coordinate is at least 2^-150 of the largest
constexpr int kHilbertLevels = 12;             // a 4096 × 4096 grid: more cells than points up to 16M points

// The index along a Hilbert curve of the cell (x, y) of the grid. Each level's quadrant is read in the frame the
// levels above turned it into: coordinates swapped, and both flipped (the two commute, so a frame is two bits).
uint32_t hilbert_index(uint32_t x, uint32_t y) {
  uint32_t d = 0, swap = 0, flip = 0;
  for (int level = kHilbertLevels - 1; level >= 0; --level) {
    const uint32_t bx = (x >> level) & 1, by = (y >> level) & 1;
    const uint32_t rx = (swap ? by : bx) ^ flip, ry = (swap ? bx : by) ^ flip;
    d = (d << 2) | ((3 * rx) ^ ry);
    if (ry == 0) flip ^= rx, swap ^= 1;
  }
  return d;
}

// Point indices in Hilbert order of their positions (ties in index order).
std::vector<Index> hilbert_order(std::span<const Point2> points) {
  double x0 = points[0].x(), x1 = x0, y0 = points[0].y(), y1 = y0;
  for (const Point2& p : points) {
    x0 = std::min(x0, p.x()), x1 = std::max(x1, p.x());
    y0 = std::min(y0, p.y()), y1 = std::max(y1, p.y());
  }
  const double extent = std::max(x1 - x0, y1 - y0);
  constexpr double kLast = (1 << kHilbertLevels) - 1;
  const double scale = extent > 0 ? kLast / extent : 0.0;
  std::vector<uint64_t> keyed(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    const auto x = static_cast<uint32_t>(std::clamp((points[i].x() - x0) * scale, 0.0, kLast));
    const auto y = static_cast<uint32_t>(std::clamp((points[i].y() - y0) * scale, 0.0, kLast));
    keyed[i] = (uint64_t{hilbert_index(x, y)} << 32) | i;
  }
  stable_radix_sort(
      keyed, [](uint64_t k) { return k >> 32; }, 2 * kHilbertLevels, 1);
  std::vector<Index> order(points.size());
  for (size_t i = 0; i < points.size(); ++i) order[i] = static_cast<Index>(keyed[i] & 0xffffffffu);
  return order;
}

// Whether q, on the line through a and b, lies strictly between them (exact: coordinates compared, not computed).
bool strictly_between(const Point2& a, const Point2& b, const Point2& q) {
  if (a.x() != b.x()) return (a.x() < q.x() && q.x() < b.x()) || (b.x() < q.x() && q.x() < a.x());
  return (a.y() < q.y() && q.y() < b.y()) || (b.y() < q.y() && q.y() < a.y());
}

class Builder {
 public:
  Builder(std::span<const Point2> points, std::span<const Index> names, const RunControl* control)
      : input_(points), names_(names), p_(points), ghost_(static_cast<Index>(points.size())), control_(control) {}

  Status triangulate();
  Status insert_segments(std::span<const std::array<Index, 2>> segments);
  // Takes over `cdt`, a triangulation of the points before `first` (its ghosts made again round the hull), and
  // inserts the points from `first` on (insert_points, cdt.hpp).
  Status insert_after(Triangulation& cdt, size_t first);
  void emit(Triangulation& out);  // moves the triangles out
  const std::optional<SegmentConflict>& conflict() const { return conflict_; }

 private:
  bool is_ghost(int32_t t) const { return v_[t][0] == ghost_ || v_[t][1] == ghost_ || v_[t][2] == ghost_; }
  bool cancelled() const { return control_ && control_->cancelled && control_->cancelled(); }
  int side_to(int32_t t, int32_t neighbor) const { return n_[t][0] == neighbor ? 0 : n_[t][1] == neighbor ? 1 : 2; }
  int corner_of(int32_t t, Index v) const { return v_[t][0] == v ? 0 : v_[t][1] == v ? 1 : 2; }
  int32_t add_triangle(Index a, Index b, Index c) {
    v_.push_back({a, b, c});
    n_.push_back({kNone, kNone, kNone});
    mark_.push_back(0);
    if (!segment_.empty()) segment_.push_back({kNone, kNone, kNone});
    return static_cast<int32_t>(v_.size() - 1);
  }
  void link(int32_t t, int k, int32_t u, int j) { n_[t][k] = u, n_[u][j] = t; }

  Status scale_into_range();
  // The first point from `first` on that is not finite, as the fault, if any.
  Status finite_from(size_t first) const {
    for (size_t i = first; i < p_.size(); ++i)
      if (!std::isfinite(p_[i].x()) || !std::isfinite(p_[i].y()))
        return Status::invalid({{FaultKind::kNonFiniteCoordinate, static_cast<int64_t>(i),
                                 "point " + point_text(Index(i)) + " is not finite"}},
                               1);
    return Status::ok();
  }
  bool in_conflict(int32_t t, const Point2& q) const;
  int32_t locate(const Point2& q, int32_t start) const;
  Status insert_point(Index i);
  // Point i into the finished triangulation: the triangle holding it split in three, or the two beside the side it
  // lies on in four, then Lawson flips (restore_delaunay).
  Status split_at_point(Index i);
  Status same_point(Index v, Index i) const {
    return Status(StatusCode::kInvalidArgument, "points " + point_name(names_, std::min(v, i)) + " and " +
                                                    point_name(names_, std::max(v, i)) + " are the same point " +
                                                    point_text(i));
  }
  // The triangle and side of directed edge a → b, or {kNone, 0}.
  std::pair<int32_t, int> find_edge(Index a, Index b) const;
  void flip(int32_t t, int k);
  void restore_delaunay(std::vector<std::array<Index, 2>>& stack);
  Status insert_segment(size_t s, Index a, Index b);
  // "12 (x, y)": a point as messages name it, at its coordinates as given.
  std::string point_text(Index i) const {
    return point_name(names_, i) + " (" + number_text(input_[i].x()) + ", " + number_text(input_[i].y()) + ")";
  }
  // "segment 3 (12, 40)": a segment by its index here and its ends as messages name them.
  // The fault of segment s through point z, or across the earlier segment `crossed`.
  Status through_point(size_t s, Index z) {
    conflict_ = SegmentConflict{s, -1, static_cast<int64_t>(z)};
    return segment_fault(s, segment_text(s) + " passes through point " + point_text(z));
  }
  Status crossing(size_t s, size_t crossed) {
    conflict_ = SegmentConflict{s, static_cast<int64_t>(crossed), -1};
    return segment_fault(s, segment_text(crossed) + " and " + segment_text(s) + " cross");
  }
  std::string segment_text(size_t s) const {
    return "segment " + std::to_string(s) + " (" + point_name(names_, segments_[s][0]) + ", " +
           point_name(names_, segments_[s][1]) + ")";
  }

  std::optional<SegmentConflict> conflict_;
  std::span<const Point2> input_;  // as given: named in messages
  std::span<const Index> names_;   // the caller's numbers of the points, for messages (empty: their indices)
  std::span<const std::array<Index, 2>> segments_;
  std::span<const Point2> p_;  // the input, or scaled_: what the predicates read
  std::vector<Point2> scaled_;
  Index ghost_;
  const RunControl* control_;
  std::vector<std::array<Index, 3>> v_;          // corners, counter-clockwise; a ghost has ghost_ as one
  std::vector<std::array<int32_t, 3>> n_;        // the triangle across side (k, k+1)
  std::vector<std::array<int32_t, 3>> segment_;  // the segment a side lies on, or kNone (once segments come)
  std::vector<uint32_t> mark_;                   // cavity stamps
  uint32_t stamp_ = 0;
  int32_t last_ = 0;
  std::vector<int32_t> vertex_triangle_;  // one triangle of each vertex (segment recovery)
  std::vector<int32_t> start_at_;         // new triangle whose cavity side starts at a vertex (insertion)
  std::vector<int32_t> cavity_, stack_;
  struct CavitySide {
    Index a, b;
    int32_t outside;
  };
  std::vector<CavitySide> sides_;
};

bool Builder::in_conflict(int32_t t, const Point2& q) const {
  const auto& v = v_[t];
  for (int k = 0; k < 3; ++k) {
    if (v[k] != ghost_) continue;
    // Ghost (a, b, ghost): q sees hull side a → b from outside, or lies inside it.
    const Point2& a = p_[v[next(k)]];
    const Point2& b = p_[v[prev(k)]];
    const double o = orient2d(a, b, q);
    return o > 0 || (o == 0 && strictly_between(a, b, q));
  }
  return incircle(p_[v[0]], p_[v[1]], p_[v[2]], q) > 0;
}

// Visibility walk from `start` (a real triangle) to the real triangle holding q, or to a ghost whose hull side q
// sees. Terminates in a Delaunay triangulation whatever the sides' order; in a constrained one it may circle, so after
// as many steps as there are triangles every triangle is tried in turn.
int32_t Builder::locate(const Point2& q, int32_t start) const {
  int32_t t = start, from = kNone;
  int offset = 0;
  for (size_t steps = 0;; ++steps) {
    if (steps > v_.size()) {
      for (size_t u = 0; u < v_.size(); ++u) {
        const auto& v = v_[u];
        if (!is_ghost(static_cast<int32_t>(u)) && orient2d(p_[v[0]], p_[v[1]], q) >= 0 &&
            orient2d(p_[v[1]], p_[v[2]], q) >= 0 && orient2d(p_[v[2]], p_[v[0]], q) >= 0)
          return static_cast<int32_t>(u);
      }
      for (size_t u = 0; u < v_.size(); ++u)
        if (is_ghost(static_cast<int32_t>(u)) && in_conflict(static_cast<int32_t>(u), q))
          return static_cast<int32_t>(u);
      return start;
    }
    const auto& v = v_[t];
    int k = 0;
    for (; k < 3; ++k) {
      const int side = (k + offset) % 3;
      if (n_[t][side] == from) continue;  // q is on t's side of the side just crossed
      if (orient2d(p_[v[side]], p_[v[next(side)]], q) < 0) {
        from = t;
        t = n_[t][side];
        break;
      }
    }
    if (k == 3) return t;
    if (is_ghost(t)) return t;
    offset = offset == 2 ? 0 : offset + 1;
  }
}

Status Builder::insert_point(Index i) {
  const Point2& q = p_[i];
  const int32_t found = locate(q, last_);
  if (!is_ghost(found)) {
    for (Index v : v_[found])
      if (p_[v] == q) return same_point(v, i);
  }
  // The cavity: the triangles whose circumcircle holds q strictly (a connected star around q).
  ++stamp_;
  const uint32_t in = 2 * stamp_, out = 2 * stamp_ + 1;
  cavity_.clear(), sides_.clear(), stack_.clear();
  stack_.push_back(found);
  mark_[found] = in;
  while (!stack_.empty()) {
    const int32_t t = stack_.back();
    stack_.pop_back();
    cavity_.push_back(t);
    for (int k = 0; k < 3; ++k) {
      const int32_t u = n_[t][k];
      if (mark_[u] == in) continue;
      if (mark_[u] != out && in_conflict(u, q)) {
        mark_[u] = in;
        stack_.push_back(u);
      } else {
        mark_[u] = out;
        sides_.push_back({v_[t][k], v_[t][next(k)], u});
      }
    }
  }
  // One new triangle (a, b, q) per side of the cavity, in the cavity's slots first.
  for (size_t s = 0; s < sides_.size(); ++s) {
    const auto& side = sides_[s];
    int32_t t;
    if (s < cavity_.size()) {
      t = cavity_[s];
      v_[t] = {side.a, side.b, i};
      mark_[t] = 0;
    } else {
      t = add_triangle(side.a, side.b, i);
    }
    n_[t][0] = side.outside;
    n_[side.outside][corner_of(side.outside, side.b)] = t;  // the outside's side b → a
    start_at_[side.a] = t;
    if (side.a != ghost_ && side.b != ghost_) last_ = t;
  }
  for (size_t s = 0; s < sides_.size(); ++s) {
    const int32_t t = s < cavity_.size() ? cavity_[s] : static_cast<int32_t>(v_.size() - sides_.size() + s);
    link(t, 1, start_at_[sides_[s].b], 2);
  }
  return Status::ok();
}

Status Builder::split_at_point(Index i) {
  const Point2& q = p_[i];
  const int32_t t = locate(q, last_);
  if (is_ghost(t))
    return Status(StatusCode::kInvalidArgument, "point " + point_text(i) + " lies outside the triangulation");
  int on = -1;  // the side of t that q lies on, if any
  for (int k = 0; k < 3; ++k) {
    if (p_[v_[t][k]] == q) return same_point(v_[t][k], i);
    if (orient2d(p_[v_[t][k]], p_[v_[t][next(k)]], q) == 0) on = k;
  }
  std::vector<std::array<Index, 2>> stack;
  if (on < 0) {  // (a, b, c) → (a, b, q), (b, c, q), (c, a, q)
    const Index a = v_[t][0], b = v_[t][1], c = v_[t][2];
    const auto [n_ab, n_bc, n_ca] = n_[t];
    const auto [s_ab, s_bc, s_ca] = segment_[t];
    const int32_t t1 = add_triangle(b, c, i), t2 = add_triangle(c, a, i);
    v_[t] = {a, b, i};
    n_[t] = {n_ab, t1, t2}, n_[t1] = {n_bc, t2, t}, n_[t2] = {n_ca, t, t1};
    segment_[t] = {s_ab, kNone, kNone}, segment_[t1] = {s_bc, kNone, kNone}, segment_[t2] = {s_ca, kNone, kNone};
    n_[n_bc][side_to(n_bc, t)] = t1, n_[n_ca][side_to(n_ca, t)] = t2;
    vertex_triangle_[a] = t, vertex_triangle_[b] = t, vertex_triangle_[c] = t1, vertex_triangle_[i] = t;
    stack = {{a, b}, {b, c}, {c, a}};
  } else {  // q inside side (a, b) of t = (a, b, c) and u = (b, a, d) → (a, q, c), (q, b, c), (b, q, d), (q, a, d)
    const int32_t u = n_[t][on];
    if (segment_[t][on] != kNone)
      return Status(StatusCode::kInvalidArgument, "point " + point_text(i) + " lies on a segment");
    if (is_ghost(u))
      return Status(StatusCode::kInvalidArgument, "point " + point_text(i) + " lies on the triangulation's hull");
    const int j = side_to(u, t);
    const Index a = v_[t][on], b = v_[t][next(on)], c = v_[t][prev(on)], d = v_[u][prev(j)];
    const int32_t n_bc = n_[t][next(on)], n_ca = n_[t][prev(on)], n_ad = n_[u][next(j)], n_db = n_[u][prev(j)];
    const int32_t s_bc = segment_[t][next(on)], s_ca = segment_[t][prev(on)];
    const int32_t s_ad = segment_[u][next(j)], s_db = segment_[u][prev(j)];
    const int32_t t1 = add_triangle(i, b, c), u1 = add_triangle(i, a, d);
    v_[t] = {a, i, c}, v_[u] = {b, i, d};
    n_[t] = {u1, t1, n_ca}, n_[t1] = {u, n_bc, t}, n_[u] = {t1, u1, n_db}, n_[u1] = {t, n_ad, u};
    segment_[t] = {kNone, kNone, s_ca}, segment_[t1] = {kNone, s_bc, kNone};
    segment_[u] = {kNone, kNone, s_db}, segment_[u1] = {kNone, s_ad, kNone};
    n_[n_bc][side_to(n_bc, t)] = t1, n_[n_ad][side_to(n_ad, u)] = u1;
    vertex_triangle_[a] = t, vertex_triangle_[c] = t, vertex_triangle_[i] = t, vertex_triangle_[b] = t1;
    vertex_triangle_[d] = u;
    stack = {{c, a}, {b, c}, {a, d}, {d, b}};
  }
  last_ = t;
  restore_delaunay(stack);
  return Status::ok();
}

Status Builder::insert_after(Triangulation& cdt, size_t first) {
  const size_t n = p_.size();
  if (Status status = finite_from(first); !status.is_ok()) return status;
  if (Status status = scale_into_range(); !status.is_ok()) return status;
  const size_t real = cdt.triangles.size();
  for (const auto& tri : cdt.triangles)
    for (Index v : tri)
      if (v >= first) return Status(StatusCode::kInternal, "insert_points: a triangle has a point not yet inserted");
  v_ = std::move(cdt.triangles), n_ = std::move(cdt.neighbor);
  segment_.resize(real);  // a constrained side's segment is not known, only that it is one: 0 stands for it
  for (size_t t = 0; t < real; ++t)
    for (int k = 0; k < 3; ++k) segment_[t][k] = cdt.constrained[t][k] ? 0 : kNone;
  cdt = {};
  mark_.assign(real, 0);
  // A ghost (b, a, ghost) across each hull side a → b; ghost (b, a, ·)'s side (a, ghost) meets the ghost from a.
  std::vector<int32_t> ghost_from(n + 1, kNone);
  for (size_t t = 0; t < real; ++t)
    for (int k = 0; k < 3; ++k) {
      if (n_[t][k] != kNone) continue;
      const Index a = v_[t][k], b = v_[t][next(k)];
      const int32_t g = add_triangle(b, a, ghost_);
      link(static_cast<int32_t>(t), k, g, 0);
      ghost_from[b] = g;
    }
  for (size_t g = real; g < v_.size(); ++g) link(static_cast<int32_t>(g), 1, ghost_from[v_[g][1]], 2);
  vertex_triangle_.assign(n + 1, kNone);
  for (size_t t = 0; t < v_.size(); ++t)
    for (Index v : v_[t]) vertex_triangle_[v] = static_cast<int32_t>(t);
  last_ = 0;
  for (size_t i = first; i < n; ++i) {
    if (i % RunControl::kPollInterval == 0 && cancelled()) return Status::cancelled("triangulation cancelled");
    if (Status status = split_at_point(static_cast<Index>(i)); !status.is_ok()) return status;
  }
  return Status::ok();
}

// The predicates' products are of degree 4 in the coordinates: beyond about 2^255 they overflow, and below about
// 2^-220 their error terms underflow. Points that large or that small (validation lets a mesh's edges range from
// 1e-100 to 1e100) are scaled by a power of two so that the largest coordinate is about 1: exact, and the same
// sign for every predicate. (Coordinates 2^-800 times smaller than the largest may then round to subnormals: a
// move of 2^-1074 at most, the only inexact step.)
Status Builder::scale_into_range() {
  double largest = 0;
  for (const Point2& q : p_) largest = std::max({largest, std::abs(q.x()), std::abs(q.y())});
  if (largest == 0) return Status::ok();
  // The predicates are exact while no product of differences underflows: incircle multiplies four, whose
  // expansions carry parts some 2^-106 below them. With the largest coordinate in [1, 2) and every other either 0
  // or at least 2^-150, a difference of two distinct coordinates is at least 2^-202, and those products stay
  // above 2^-1022 with bits to spare. A coordinate nearer 0 than that is the input's to round.
  const double least = std::ldexp(largest, -kLeastCoordinateExponent);
  for (size_t i = 0; i < p_.size(); ++i) {
    for (const double c : {p_[i].x(), p_[i].y()})
      if (c != 0 && std::abs(c) < least)
        return Status::invalid({{FaultKind::kCoordinateRange, static_cast<int64_t>(i),
                                 "point " + point_text(Index(i)) + " has a coordinate " + number_text(c) +
                                     " nearer 0 than 2^-" + std::to_string(kLeastCoordinateExponent) +
                                     " of the largest, which exact predicates cannot resolve: round it to 0"}},
                               1);
  }
  const int exponent = std::ilogb(largest);
  if (exponent == 0) return Status::ok();
  // Exact: no scaled coordinate overflows (the largest lands in [1, 2)) or leaves the normal range (the least
  // lands at 2^-150 or above).
  scaled_.resize(p_.size());
  for (size_t i = 0; i < p_.size(); ++i)
    scaled_[i] = Point2(std::ldexp(p_[i].x(), -exponent), std::ldexp(p_[i].y(), -exponent));
  p_ = scaled_;
  return Status::ok();
}

Status Builder::triangulate() {
  const size_t n = p_.size();
  if (Status status = finite_from(0); !status.is_ok()) return status;
  if (n < 3) return Status(StatusCode::kInvalidArgument, "fewer than 3 points: nothing to triangulate");
  if (Status status = scale_into_range(); !status.is_ok()) return status;
  const std::vector<Index> order = hilbert_order(p_);
  // The first triangle: the first two points and the first point after them off their line.
  const Index a = order[0], b = order[1];
  if (p_[a] == p_[b]) return same_point(std::min(a, b), std::max(a, b));
  size_t third = 2;
  double o = 0;
  for (; third < n; ++third)
    if ((o = orient2d(p_[a], p_[b], p_[order[third]])) != 0) break;
  if (third == n) return Status(StatusCode::kInvalidArgument, "all points lie on one line: no triangle");
  const Index c = order[third];
  const Index first[3] = {a, o > 0 ? b : c, o > 0 ? c : b};
  v_.reserve(2 * n + 8), n_.reserve(2 * n + 8), mark_.reserve(2 * n + 8);  // 2n − 2 with the ghosts
  const int32_t t = add_triangle(first[0], first[1], first[2]);
  for (int k = 0; k < 3; ++k) {  // the ghost on side k: (second, first, ghost)
    const int32_t g = add_triangle(first[next(k)], first[k], ghost_);
    link(t, k, g, 0);
  }
  for (int k = 0; k < 3; ++k) link(1 + k, 1, 1 + prev(k), 2);  // ghost k's side (first[k], ghost) meets ghost k-1's
  last_ = t;
  start_at_.assign(n + 1, kNone);
  for (size_t r = 2; r < n; ++r) {
    if (r == third) continue;
    if (r % RunControl::kPollInterval == 0 && cancelled()) return Status::cancelled("triangulation cancelled");
    Status status = insert_point(order[r]);
    if (!status.is_ok()) return status;
  }
  return Status::ok();
}

std::pair<int32_t, int> Builder::find_edge(Index a, Index b) const {
  const int32_t start = vertex_triangle_[a];
  int32_t t = start;
  do {
    const int k = corner_of(t, a);
    if (v_[t][next(k)] == b) return {t, k};
    t = n_[t][prev(k)];  // across side (prev, a): the next triangle around a
  } while (t != start);
  return {kNone, 0};
}

// Flips the side k of t, (a, b), shared with u = (b, a, d), to (c, d): t becomes (a, d, c) and u (d, b, c).
void Builder::flip(int32_t t, int k) {
  const int32_t u = n_[t][k];
  const int j = side_to(u, t);
  const Index a = v_[t][k], b = v_[t][next(k)], c = v_[t][prev(k)], d = v_[u][prev(j)];
  const int32_t t_bc = n_[t][next(k)], t_ca = n_[t][prev(k)], u_ad = n_[u][next(j)], u_db = n_[u][prev(j)];
  const int32_t s_bc = segment_[t][next(k)], s_ca = segment_[t][prev(k)];
  const int32_t s_ad = segment_[u][next(j)], s_db = segment_[u][prev(j)];
  v_[t] = {a, d, c};
  n_[t] = {u_ad, u, t_ca};
  segment_[t] = {s_ad, kNone, s_ca};
  v_[u] = {d, b, c};
  n_[u] = {u_db, t_bc, t};
  segment_[u] = {s_db, s_bc, kNone};
  n_[u_ad][side_to(u_ad, u)] = t;
  n_[t_bc][side_to(t_bc, t)] = u;
  vertex_triangle_[a] = t, vertex_triangle_[c] = t, vertex_triangle_[d] = t, vertex_triangle_[b] = u;
}

// Lawson flips from the edges on `stack` until every side between two real triangles that lies on no segment is
// locally Delaunay.
void Builder::restore_delaunay(std::vector<std::array<Index, 2>>& stack) {
  while (!stack.empty()) {
    const auto [a, b] = stack.back();
    stack.pop_back();
    const auto [t, k] = find_edge(a, b);
    if (t == kNone || segment_[t][k] != kNone) continue;
    const int32_t u = n_[t][k];
    if (is_ghost(t) || is_ghost(u)) continue;
    const Index c = v_[t][prev(k)], d = v_[u][prev(side_to(u, t))];
    if (incircle(p_[a], p_[b], p_[c], p_[d]) <= 0) continue;
    flip(t, k);
    stack.push_back({a, d}), stack.push_back({d, b}), stack.push_back({b, c}), stack.push_back({c, a});
  }
}

Status Builder::insert_segment(size_t s, Index a, Index b) {
  const Point2 &pa = p_[a], &pb = p_[b];
  // The triangle around a that the segment leaves a through, or the segment as a side.
  std::vector<std::array<Index, 2>> crossed;  // sides the segment crosses, right end first
  {
    const int32_t start = vertex_triangle_[a];
    int32_t t = start;
    Index x = 0, y = 0;
    bool leaves = false;
    do {
      const int k = corner_of(t, a);
      if (!is_ghost(t)) {
        x = v_[t][next(k)], y = v_[t][prev(k)];
        if (x == b || y == b) break;  // already a side
        const double ox = orient2d(pa, pb, p_[x]), oy = orient2d(pa, pb, p_[y]);
        for (Index z : {x, y}) {
          if ((z == x ? ox : oy) == 0 && strictly_between(pa, pb, p_[z])) return through_point(s, z);
        }
        if (ox < 0 && oy > 0) {
          leaves = true;
          break;
        }
      }
      t = n_[t][prev(k)];
    } while (t != start);
    if (leaves) {
      // Walk across the sides the segment crosses to b.
      for (;;) {
        const int k = corner_of(t, x);  // side x → y
        if (segment_[t][k] != kNone) return crossing(s, static_cast<size_t>(segment_[t][k]));
        crossed.push_back({x, y});
        const int32_t u = n_[t][k];
        const Index z = v_[u][prev(side_to(u, t))];
        if (z == b) break;
        const double oz = orient2d(pa, pb, p_[z]);
        if (oz == 0) return through_point(s, z);
        (oz < 0 ? x : y) = z;
        t = u;
      }
    }
  }
  // Sloan's recovery: flip each crossing side whose quadrilateral is strictly convex, until none crosses.
  std::deque<std::array<Index, 2>> queue(crossed.begin(), crossed.end());
  std::vector<std::array<Index, 2>> touched;
  size_t budget = 64 * (crossed.size() + 1) * (crossed.size() + 1);
  while (!queue.empty()) {
    if (budget-- == 0) return Status(StatusCode::kInternal, "segment " + std::to_string(s) + " not recovered");
    const auto [x, y] = queue.front();
    queue.pop_front();
    const auto [t, k] = find_edge(x, y);
    if (t == kNone) return Status(StatusCode::kInternal, "segment " + std::to_string(s) + ": a crossed side vanished");
    const int32_t u = n_[t][k];
    const Index c = v_[t][prev(k)], d = v_[u][prev(side_to(u, t))];
    const double ox = orient2d(p_[c], p_[d], p_[x]), oy = orient2d(p_[c], p_[d], p_[y]);
    if (!((ox > 0 && oy < 0) || (ox < 0 && oy > 0))) {
      queue.push_back({x, y});
      continue;
    }
    flip(t, k);
    touched.push_back({x, d}), touched.push_back({d, y}), touched.push_back({y, c}), touched.push_back({c, x});
    const double oc = c == a || c == b ? 0.0 : orient2d(pa, pb, p_[c]);
    const double od = d == a || d == b ? 0.0 : orient2d(pa, pb, p_[d]);
    const bool crosses = (oc > 0 && od < 0) || (oc < 0 && od > 0);
    if (crosses)
      queue.push_back({c, d});
    else
      touched.push_back({c, d});
  }
  const auto [t, k] = find_edge(a, b);
  if (t == kNone) return Status(StatusCode::kInternal, "segment " + std::to_string(s) + " not recovered");
  segment_[t][k] = static_cast<int32_t>(s);
  const int32_t u = n_[t][k];
  segment_[u][side_to(u, t)] = static_cast<int32_t>(s);
  restore_delaunay(touched);
  return Status::ok();
}

Status Builder::insert_segments(std::span<const std::array<Index, 2>> segments) {
  const size_t n = p_.size();
  for (size_t s = 0; s < segments.size(); ++s) {
    const auto [a, b] = segments[s];
    if (a >= n || b >= n)
      return segment_fault(s, "segment " + std::to_string(s) + " (" + std::to_string(a) + ", " + std::to_string(b) +
                                  ") names a point out of range (" + std::to_string(n) + " points)");
    if (a == b)
      return segment_fault(s, "segment " + std::to_string(s) + " joins point " + std::to_string(a) + " to itself");
  }
  if (segments.empty()) return Status::ok();
  segments_ = segments;
  segment_.assign(v_.size(), {kNone, kNone, kNone});
  vertex_triangle_.assign(n + 1, kNone);
  for (size_t t = 0; t < v_.size(); ++t)
    for (Index v : v_[t]) vertex_triangle_[v] = static_cast<int32_t>(t);
  for (size_t s = 0; s < segments.size(); ++s) {
    if (s % 4096 == 0 && cancelled()) return Status::cancelled("triangulation cancelled");
    Status status = insert_segment(s, segments[s][0], segments[s][1]);
    if (!status.is_ok()) return status;
  }
  return Status::ok();
}

void Builder::emit(Triangulation& out) {
  std::vector<int32_t> id(v_.size(), kNone);
  int32_t count = 0;
  for (size_t t = 0; t < v_.size(); ++t)
    if (!is_ghost(static_cast<int32_t>(t))) id[t] = count++;
  // In place: id[t] <= t, so each triangle moves down onto one already read.
  out.constrained.assign(count, {0, 0, 0});
  for (size_t t = 0; t < v_.size(); ++t) {
    const int32_t o = id[t];
    if (o == kNone) continue;
    v_[o] = v_[t];
    for (int k = 0; k < 3; ++k) {
      n_[o][k] = id[n_[t][k]];
      if (!segment_.empty()) out.constrained[o][k] = segment_[t][k] != kNone ? 1 : 0;
    }
  }
  v_.resize(count), n_.resize(count);
  out.triangles = std::move(v_);
  out.neighbor = std::move(n_);
}

}  // namespace

Status insert_points(std::span<const Point2> points, size_t first, const RunControl* control, Triangulation& cdt) {
  Builder builder(points, {}, control);
  Status status = builder.insert_after(cdt, first);
  if (status.is_ok())
    builder.emit(cdt);
  else
    cdt = {};  // (a fault found before the builder took it over would leave it as it was)
  return status;
}

Status insert_or_triangulate(std::span<const Point2> points, size_t first,
                             std::span<const std::array<Index, 2>> segments, const RunControl* control,
                             Triangulation& cdt) {
  Status status = insert_points(points, first, control, cdt);
  if (status.is_ok() || status.code() == StatusCode::kCancelled) return status;
  return constrained_delaunay(points, segments, control, cdt);
}

Status constrained_delaunay(std::span<const Point2> points, std::span<const std::array<Index, 2>> segments,
                            const RunControl* control, Triangulation& out, std::span<const Index> names) {
  out = {};
  if (!names.empty() && names.size() != points.size())
    return Status(StatusCode::kInternal, "constrained_delaunay: " + std::to_string(names.size()) + " names for " +
                                             std::to_string(points.size()) + " points");
  Builder builder(points, names, control);
  Status status = builder.triangulate();
  if (status.is_ok()) status = builder.insert_segments(segments);
  if (status.is_ok())
    builder.emit(out);
  else
    out.conflict = builder.conflict();
  return status;
}

}  // namespace quadify::detail
