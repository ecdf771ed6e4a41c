#include "retriangulate/point_placement.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <deque>
#include <limits>
#include <numbers>
#include <numeric>
#include <optional>

#include "parallel.hpp"
#include "quad_descent.hpp"
#include "quadify/geometry.hpp"
#include "quadify/pairing.hpp"
#include "quadify/quality.hpp"
#include "radix_sort.hpp"
#include "spatial_order.hpp"
#include "vertex_rows.hpp"

namespace quadify::detail {
namespace {

constexpr double kSpacing = 0.7;           // no two points nearer than this·h in the field's L∞ metric
constexpr double kSegmentClearance = 0.5;  // no new point nearer than this·h to a kept segment along the field, …
// … and to one 45° across it, this (linear in the angle beyond kAlignedDegrees). Where the field crosses a wall, the
// lattice's points lie at every distance from it, and the clearance of a wall along it cut the last points before it
// too: a strip up to 1.5 h wide that the boundary's vertices and the lattice triangulate unevenly. With 0.3, over
// remesh_strip.py's 18 meshes at 1k and 10k, repair's mean e_g under uniform:30 0.1369 → 0.1273 (better on 13, worse
// on 3), under circular 0.1440 → 0.1394 (better on 7, worse on 2); no row under the boundary field changes. Held out,
// better on all 16 meshes under uniform:30; under circular 13 unchanged, a square with a hole at 1k 33 % worse
// (docs/QUALITY.md, session 23). relax() moves a point at most half kSegmentClearance·h, less than this: none crosses
// a segment.
constexpr double kObliqueClearance = 0.3;
static_assert(0.5 * kSegmentClearance < kObliqueClearance);
constexpr double kAlignedDegrees = 10;  // a kept edge within this of the field's cross runs along it
constexpr int kSizeSmoothing = 3;       // passes of neighbour averaging of the target length (a smooth lattice)
constexpr int kRelaxPasses = 8;         // of relax(): each moves a point kRelaxStep of the way to its target
constexpr double kRelaxStep = 0.8;
constexpr double kRelaxStill = 1e-4;  // a point that moves less than this·h in a pass is still (relax())
// relax() moves a quadtree's corner only within this many edges of the triangulation from a point the tree did not
// place (a kept vertex, a front's point), where the length is near-uniform: farther in, the tree is the field's
// lattice already, and relaxing it only carried the boundary strip's distortion inward, a ring a pass
// (plate_hole_delaunay 10k under uniform:30: repair's e_g 0.0860 → 0.0599; docs/QUALITY.md, session 20). Where the
// length varies, the tree's 2:1 steps in the interior need the relaxation.
constexpr int kTreeRelaxReach = 2;
constexpr double kKeptWeight = 10;       // a kept vertex's say in relax(), against 1 of a new point: the boundary layer
constexpr double kRelaxedSpacing = 0.5;  // relax() drops a point nearer than this·h (L∞) to one before it
constexpr double kPreliminarySpacing = 0.95;  // candidates this near a point (in its frame) are not located
constexpr double kInsideTolerance = 1e-12;    // barycentric slack of "inside a triangle of the input"
constexpr int kMaxWalk = 1024;                // triangles a walk to a point visits at most
constexpr double kUniformDegrees = 0.5;       // a field that turns less than this across the domain is one direction
// A field is circular about a centre where an arm of it is within this of the radius at every vertex: the boundary
// field of an annulus, circular in the continuum, is within 2–5° of it on gmsh's 10k mesh, 5–8° on its 1k one.
constexpr double kCircularDegrees = 8;
constexpr double kCircularCore = 3;  // … but within this many target lengths of the centre, where none is read
// The kept vertices nearest a circular field's centre lie on a circle about it where their radii are within this
// fraction of the nearest's (gmsh's annuli: 0.15 % off their box's centre) and the angles between consecutive ones
// within kConcentricGap of 2π/n, n ≥ kConcentricCount of them (concentric_circle).
constexpr double kConcentricRadius = 0.01;
constexpr double kConcentricGap = 0.25;
constexpr uint32_t kConcentricCount = 8;
constexpr double kMaxRootsPerVertex = 2;  // the circle's roots (place_polar_tree): at most this many per input vertex
constexpr double kTreeFit = std::numbers::sqrt2;  // a quadtree leaf is split while its side exceeds this·h
constexpr double kNudge = 1e-7;                   // nudge()'s largest offset, of the lattice's spacing

constexpr double kLevel = std::numbers::sqrt2;  // the ratio of two neighbouring patches' target lengths
// The fronts from the boundary make the lattice where at least this share of the kept vertices on kept edges seed them
// (and the length does not grade in any part of the domain).
constexpr double kFrontShare = 0.5;
// front_step's window: a step doubles where the target is at least kStepGrowth times it and halves where it is at least
// kStepShrink times the target; their product must exceed 2. kStepShrink 1.15, 1.18, 1.2, 1.25, 1.3 gave
// airfoil_frontal 100k's repair e_g 0.0656, 0.0420, 0.0457, 0.0532, 0.0649 (boundary field); held out, a box with a
// hole graded from its top side 0.058–0.060 at 100k with each, graded from the hole 0.095–0.100 at 10k against 0.094
// without the rule (docs/QUALITY.md, session 22).
constexpr double kStepGrowth = 1.7;
constexpr double kStepShrink = 1.2;
static_assert(kStepGrowth * kStepShrink > 2);
// … where at least this share of the kept vertices on kept edges seed fronts (the field follows nearly all the
// boundary). With kFrontShare instead, the airfoils under the circular field (163 of 292 seeds at 10k) lost 8–14 % of
// their repair e_g at 10k; at 0.9 only the boundary field's rows change (docs/QUALITY.md, session 22).
constexpr double kCarryShare = 0.9;

// The L∞ norm of d in the field's frame (u, turn_left(u)), u unit: for a unit d, the cosine of its angle from the
// nearer arm of the cross.
inline double frame_norm(const Point2& d, const Point2& u) {
  return std::max(std::abs(d.dot(u)), std::abs(d.dot(turn_left(u))));
}

// Whether the target length changes across the domain: the 90th percentile of h above kLevel times its 10th.
bool graded(std::vector<double> h) {
  if (h.size() < 2) return false;
  auto nth = [&](size_t i) {
    std::nth_element(h.begin(), h.begin() + static_cast<std::ptrdiff_t>(i), h.end());
    return h[i];
  };
  const double low = nth(h.size() / 10), high = nth(h.size() * 9 / 10);
  return high > kLevel * low;
}

double median(std::vector<double> x) {
  std::nth_element(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(x.size() / 2), x.end());
  return x[x.size() / 2];
}

// x rounded to the nearest whole number (halves up), clamped to [−1, 1]: clamp(floor(x + 0.5), −1, 1) for finite x,
// without floor's rounding (below 0, −1; from 1 on, 1).
inline double lattice_step(double x) {
  const double y = x + 0.5;
  return y < 0 ? -1.0 : y >= 1 ? 1.0 : 0.0;
}

// A uniform grid of square cells over a box: which points and segments lie near a point.
class CellGrid {
 public:
  CellGrid(const BoundingBox<Point2>& box, double cell, size_t max_cells) : origin_(box.lo) {
    const Point2 size = box.size().cwiseMax(Point2::Constant(1e-300));
    cell = std::max(cell, std::sqrt(size.x() * size.y() / static_cast<double>(std::max<size_t>(max_cells, 1))));
    nx_ = static_cast<int>(std::clamp(std::ceil(size.x() / cell), 1.0, 65536.0));
    ny_ = static_cast<int>(std::clamp(std::ceil(size.y() / cell), 1.0, 65536.0));
    inverse_ = Point2(nx_ / size.x(), ny_ / size.y());
  }
  size_t cells() const { return static_cast<size_t>(nx_) * ny_; }
  size_t cell_of(const Point2& p) const { return static_cast<size_t>(row(p.y())) * nx_ + column(p.x()); }
  // fn(cell) for every cell that the box [lo, hi] overlaps.
  template <typename Fn>
  void for_cells(const Point2& lo, const Point2& hi, Fn&& fn) const {
    const int i0 = column(lo.x()), i1 = column(hi.x()), j0 = row(lo.y()), j1 = row(hi.y());
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) fn(static_cast<size_t>(j) * nx_ + i);
  }

 private:
  static int clamp_cell(double u, int count) {
    return static_cast<int>(std::clamp(u == u ? std::floor(u) : 0.0, 0.0, static_cast<double>(count - 1)));
  }
  int column(double x) const { return clamp_cell((x - origin_.x()) * inverse_.x(), nx_); }
  int row(double y) const { return clamp_cell((y - origin_.y()) * inverse_.y(), ny_); }

  Point2 origin_;
  Point2 inverse_;
  int nx_ = 1, ny_ = 1;
};

// The field's frame and the target edge length at a point of the domain.
struct Site {
  Point2 u = Point2::UnitX();  // the field's direction (one arm of its cross); v = turn_left(u)
  double h = 0;
  int32_t triangle = kNone;  // the input triangle it lies in: where the walk to a point stepped from it starts
};

// A deterministic offset of at most kNudge·size along each axis, drawn from `key` (splitmix64): a lattice's points
// moved so are no four on a circle, and the triangulation's incircle tests are decided by their floating-point filter.
// On the lattice itself nearly every test is a tie, decided in exact arithmetic (graded_square_delaunay 100k: about
// 100,000 such tests, none after the nudge).
inline Point2 nudge(uint64_t key, double size) {
  uint64_t z = key + 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  const Point2 unit(static_cast<double>(z & 0xffffffffULL) * 0x1p-32 - 0.5,
                    static_cast<double>(z >> 32) * 0x1p-32 - 0.5);
  return (2 * kNudge * size) * unit;
}

// A quadtree over a box of nx × ny root cells of size ca × cb (frame coordinates from `origin`), its leaves split where
// points ask for smaller ones, then 2:1 balanced across sides; its leaves' corners (and the hanging ones) are the
// points of a square lattice that halves its spacing level by level. Each leaf carries a tag (the caller's: a triangle
// near it), which a split hands to the four children.
class QuadTree {
 public:
  static constexpr int kMaxLevel = 24;

  QuadTree(const Point2& origin, double ca, double cb, uint32_t nx, uint32_t ny, size_t expected_leaves)
      : origin_(origin), nx_(nx), ny_(ny), levels_(1) {
    // A corner's place at the finest level, (i + 1)·2^(depth − level) for i < nx·2^level, fits the 32 bits
    // morton_code() interleaves.
    while (max_level_ > 0 && (uint64_t{std::max(nx, ny)} << max_level_) >= (uint64_t{1} << 31)) --max_level_;
    nodes_.reserve(nx * ny + 2 * expected_leaves);
    for (int level = 0; level <= kMaxLevel; ++level) size_[level] = {std::ldexp(ca, -level), std::ldexp(cb, -level)};
    for (uint32_t j = 0; j < ny; ++j)
      for (uint32_t i = 0; i < nx; ++i) add({-1, -1, 0, i, j, kNone});
  }

  // Splits the leaf at p (inside the box) until its longer side is at most `longest`; tags it with `tag`. Looked for
  // from the leaf the last call split to (points in Z-order find it near).
  void refine(const Point2& p, double longest, int32_t tag) {
    int32_t n = descend(climb(last_, p), p, [&](const Node& node) {
      return std::max(size_[node.level][0], size_[node.level][1]) > longest;
    });
    nodes_[n].tag = tag;
    last_ = n;
  }

  // No leaf beside a side of another more than one level coarser. Equivalently, beside every node that has children,
  // on each side, a node of its level: the deepest first (a split makes nodes with children one level up).
  void balance() {
    for (int level = static_cast<int>(levels_.size()) - 2; level >= 1; --level) {
      for (size_t k = 0; k < levels_[level].size(); ++k) {
        const int32_t n = levels_[level][k];
        if (nodes_[n].child < 0) continue;
        const auto& size = size_[level];
        const Point2 centre = middle(nodes_[n]);
        for (const Point2& step : {Point2(size[0], 0), Point2(-size[0], 0), Point2(0, size[1]), Point2(0, -size[1])}) {
          const Point2 q = centre + step;
          if (q.x() > origin_.x() && q.y() > origin_.y() && q.x() < origin_.x() + nx_ * size_[0][0] &&
              q.y() < origin_.y() + ny_ * size_[0][1])
            descend(climb(n, q), q, [&](const Node& node) { return node.level < level; });
        }
      }
    }
  }

  // The corners of the tagged leaves, each once, in Z-order, with the tag of the first leaf (in node order) that has
  // it, the side of the smallest (the lattice's spacing there) and its Z-order key.
  struct Corner {
    Point2 at;
    int32_t tag;
    double size;
    uint64_t key;
  };
  std::vector<Corner> corners(int threads) const {
    const int depth = static_cast<int>(levels_.size()) - 1;
    struct Keyed {
      uint64_t key;
      int32_t tag;
      int level;
    };
    std::vector<Keyed> keyed;
    for (const Node& n : nodes_) {
      if (n.child >= 0 || n.tag == kNone) continue;
      const uint64_t scale = uint64_t{1} << (depth - n.level);
      for (uint64_t k = 0; k < 4; ++k)
        keyed.push_back({morton_code((n.i + (k & 1)) * scale, (n.j + (k >> 1)) * scale), n.tag, n.level});
    }
    stable_radix_sort(
        keyed, [](const Keyed& k) { return k.key; }, 64, threads);
    std::vector<Corner> out;
    const auto& unit = size_[depth];
    for (size_t k = 0, next; k < keyed.size(); k = next) {
      int level = keyed[k].level;
      for (next = k + 1; next < keyed.size() && keyed[next].key == keyed[k].key; ++next)
        level = std::max(level, keyed[next].level);
      uint64_t x = 0, y = 0;  // the key's bits taken apart again
      for (int bit = 0; bit < 32; ++bit)
        x |= ((keyed[k].key >> (2 * bit)) & 1) << bit, y |= ((keyed[k].key >> (2 * bit + 1)) & 1) << bit;
      out.push_back({origin_ + Point2(x * unit[0], y * unit[1]), keyed[k].tag,
                     0.5 * (size_[level][0] + size_[level][1]), keyed[k].key});
    }
    return out;
  }

 private:
  struct Node {
    int32_t child;   // the first of four (+1 right, +2 up), or -1 for a leaf
    int32_t parent;  // -1 for a root
    int level;
    uint32_t i, j;  // the cell's place among its level's cells
    int32_t tag;
  };
  Point2 middle(const Node& n) const {
    return origin_ + Point2((n.i + 0.5) * size_[n.level][0], (n.j + 0.5) * size_[n.level][1]);
  }
  bool contains(const Node& n, const Point2& p) const {
    const Point2 lo = origin_ + Point2(n.i * size_[n.level][0], n.j * size_[n.level][1]);
    return p.x() >= lo.x() && p.y() >= lo.y() && p.x() < lo.x() + size_[n.level][0] &&
           p.y() < lo.y() + size_[n.level][1];
  }
  // From node n (or none) up to the first node whose cell holds p, or p's root.
  int32_t climb(int32_t n, const Point2& p) const {
    while (n >= 0 && !contains(nodes_[n], p)) n = nodes_[n].parent;
    if (n >= 0) return n;
    const uint32_t i = std::min(nx_ - 1, static_cast<uint32_t>(std::max(0.0, (p.x() - origin_.x()) / size_[0][0])));
    const uint32_t j = std::min(ny_ - 1, static_cast<uint32_t>(std::max(0.0, (p.y() - origin_.y()) / size_[0][1])));
    return static_cast<int32_t>(j * nx_ + i);
  }
  // From node n (whose cell holds p) down to the leaf at p, splitting each leaf on the way while deeper(leaf).
  template <typename Deeper>
  int32_t descend(int32_t n, const Point2& p, Deeper deeper) {
    for (;;) {
      if (nodes_[n].child < 0) {
        if (nodes_[n].level >= max_level_ || !deeper(nodes_[n])) return n;
        split(n);
      }
      const Point2 centre = middle(nodes_[n]);
      n = nodes_[n].child + (p.x() >= centre.x() ? 1 : 0) + (p.y() >= centre.y() ? 2 : 0);
    }
  }
  void add(const Node& node) {
    if (levels_.size() <= static_cast<size_t>(node.level)) levels_.resize(node.level + 1);
    levels_[node.level].push_back(static_cast<int32_t>(nodes_.size()));
    nodes_.push_back(node);
  }
  void split(int32_t n) {
    const Node parent = nodes_[n];
    nodes_[n].child = static_cast<int32_t>(nodes_.size());
    for (uint32_t k = 0; k < 4; ++k)
      add({-1, n, parent.level + 1, 2 * parent.i + (k & 1), 2 * parent.j + (k >> 1), parent.tag});
  }

  Point2 origin_;
  uint32_t nx_, ny_;
  std::array<std::array<double, 2>, kMaxLevel + 1> size_;
  std::vector<Node> nodes_;
  std::vector<std::vector<int32_t>> levels_;  // the nodes of each level
  int32_t last_ = -1;
  int max_level_ = kMaxLevel;
};

}  // namespace

class PointPlacement::Impl {
 public:
  explicit Impl(const PlacementInput& input)
      : in_(input),
        h_at_vertex_(vertex_target_lengths(input.mesh)),
        z_(input.mesh.vertices.empty() ? 0.0 : input.mesh.vertices.front().z()),
        grid_(domain_box(input.mesh), cell_size(h_at_vertex_), 4 * input.mesh.vertices.size() + 16) {
    point_head_.assign(grid_.cells(), kNone);
    index_segments();
    vertex_triangle_.assign(input.mesh.vertices.size(), kNone);
    for (size_t t = 0; t < input.mesh.triangles.size(); ++t)
      for (Index v : input.mesh.triangles[t]) vertex_triangle_[v] = static_cast<int32_t>(t);
    for (int pass = 0; pass < kSizeSmoothing; ++pass) {  // each vertex: the mean of it and its neighbours
      std::vector<double> sum(h_at_vertex_), count(h_at_vertex_.size(), 1.0);
      for (const auto& e : input.adjacency.topology.edges) {
        sum[e[0]] += h_at_vertex_[e[1]], sum[e[1]] += h_at_vertex_[e[0]];
        count[e[0]] += 1, count[e[1]] += 1;
      }
      for (size_t v = 0; v < sum.size(); ++v) h_at_vertex_[v] = sum[v] / count[v];
    }
    is_kept_.assign(input.mesh.vertices.size(), 0);
    for (Index k : input.kept) is_kept_[k] = 1;
    kept_edges_ = vertex_rows(input.mesh.vertices.size(), [&](auto&& emit) {
      for (const auto& s : input.segments) emit(s[0], s[1]), emit(s[1], s[0]);
    });
    // Where the field runs along most of the boundary and no part of the domain grades its length, the fronts from
    // the boundary make the lattice; elsewhere a field of one direction has the quadtree make it.
    const BoundarySeeds found = seeds_along_the_boundary();
    const bool fronts = found.along_a_share(kFrontShare) && !graded_in_a_part(h_at_vertex_);
    length_varies_ = graded(h_at_vertex_);
    steps_carry_on_ = length_varies_ && found.along_a_share(kCarryShare);
    if (!fronts) lattice_direction_ = uniform_direction();
    if (!lattice_direction_) polar_centre_ = circular_centre();
    if (lattice_direction_ || polar_centre_) tree_h_ = h_at_vertex_;
    if (length_varies_)
      h_at_vertex_ = quantized_target_lengths(std::move(h_at_vertex_), input.kept);
    else if (fronts)
      take_the_seeds_spacing(found.seeds);
  }

  // The walks of the placement read the input's triangles and vertices from a copy in spatial order (triangle_order,
  // the vertices in the order those triangles first use them: a walk's next triangle and its corners are near in
  // memory, where gmsh's numbering puts them anywhere), made for it and freed after it (the seam templates' few walks
  // read the mesh). While it exists a triangle is named by its slot in it: the sites' triangles are made input ids
  // again at the end.
  bool run() {
    const std::vector<Index> order = triangle_order(in_.mesh, in_.threads);
    {
      std::vector<int32_t> slot(order.size());
      for (size_t s = 0; s < order.size(); ++s) slot[order[s]] = static_cast<int32_t>(s);
      std::vector<uint32_t> vertex_slot(in_.mesh.vertices.size(), kUnplaced);
      walk_vertices_.clear();
      walk_vertices_.reserve(in_.mesh.vertices.size());
      walk_triangles_.resize(order.size());
      for (size_t s = 0; s < order.size(); ++s) {
        const auto& tri = in_.mesh.triangles[order[s]];
        WalkTriangle& triangle = walk_triangles_[s];
        for (int k = 0; k < 3; ++k) {
          uint32_t& v = vertex_slot[tri[k]];
          if (v == kUnplaced) {
            v = static_cast<uint32_t>(walk_vertices_.size());
            walk_vertices_.push_back({xy(in_.mesh.vertices[tri[k]]), h_at_vertex_[tri[k]]});
          }
          triangle.corner[k] = v;
          const int32_t across = in_.adjacency.neighbor[order[s]][k];
          triangle.neighbor[k] = across == kNone ? kNone : slot[static_cast<size_t>(across)];
        }
        triangle.id = static_cast<int32_t>(order[s]);
      }
      for (int32_t& t : vertex_triangle_) t = t == kNone ? kNone : slot[static_cast<size_t>(t)];
    }
    const bool placed = place_all();
    for (Site& site : sites_) site.triangle = input_triangle(site.triangle);
    for (int32_t& t : vertex_triangle_) t = input_triangle(t);
    walk_triangles_ = {};
    walk_vertices_ = {};
    return placed;
  }

  // Whether the kept edges from p to `others` (at least one) all run along the field's cross at p (u, one arm of
  // it, unit), within kAlignedDegrees: p seeds a front.
  bool runs_along(const Point2& p, const Point2& u, std::span<const uint32_t> others) const {
    const double aligned = std::cos(kAlignedDegrees * std::numbers::pi / 180);
    for (Index other : others)
      if (frame_norm((xy(in_.mesh.vertices[other]) - p).normalized(), u) < aligned) return false;
    return !others.empty();
  }

  // The seeds (the kept vertices whose kept edges run along the field) and the mean length of each one's kept edges,
  // and how many kept vertices are on kept edges.
  struct BoundarySeeds {
    std::vector<std::pair<Index, double>> seeds;
    size_t on_edges = 0;
    bool along_a_share(double share) const {
      return !seeds.empty() && static_cast<double>(seeds.size()) >= share * static_cast<double>(on_edges);
    }
  };
  BoundarySeeds seeds_along_the_boundary() const {
    const auto& V = in_.mesh.vertices;
    BoundarySeeds out;
    for (Index k : in_.kept) {
      const auto others = kept_edges_.row(k);
      if (others.empty() || vertex_triangle_[k] == kNone) continue;
      ++out.on_edges;
      const Point2 p = xy(V[k]), u = xy(in_.field.direction(static_cast<size_t>(vertex_triangle_[k]), V[k]));
      if (!(u.norm() > 0) || !runs_along(p, u.normalized(), others)) continue;
      double sum = 0;
      for (Index other : others) sum += (xy(V[other]) - p).norm();
      out.seeds.emplace_back(k, sum / static_cast<double>(others.size()));
    }
    return out;
  }

  // Whether the target length changes across some connected part of the domain (graded() of its vertices' lengths).
  bool graded_in_a_part(const std::vector<double>& h) const {
    std::vector<uint32_t> part(h.size());
    std::iota(part.begin(), part.end(), 0u);
    auto root = [&](uint32_t v) {
      while (part[v] != v) v = part[v] = part[part[v]];
      return v;
    };
    for (const auto& e : in_.adjacency.topology.edges) {
      const uint32_t a = root(e[0]), b = root(e[1]);
      if (a != b) part[std::max(a, b)] = std::min(a, b);
    }
    const VertexRows members = vertex_rows(h.size(), [&](auto&& emit) {
      for (size_t v = 0; v < h.size(); ++v) emit(root(static_cast<uint32_t>(v)), static_cast<uint32_t>(v));
    });
    std::vector<double> lengths;
    for (size_t r = 0; r < h.size(); ++r) {
      lengths.clear();
      for (uint32_t v : members.row(r)) lengths.push_back(h[v]);
      if (graded(lengths)) return true;
    }
    return false;
  }

  // A near-uniform target length made the seeds' spacing: each seed's length the mean of its kept edges', every other
  // vertex's but the kept ones' the median of the seeds'. The legs of the input's triangles (vertex_target_lengths)
  // run shorter than the spacing of its boundary, by about 3 % on gmsh's frontal meshes and 11 % on its Delaunay
  // ones, and a front stepped from the boundary with them falls out of step with it (docs/QUALITY.md).
  void take_the_seeds_spacing(const std::vector<std::pair<Index, double>>& seeds) {
    std::vector<double> lengths;
    for (const auto& seed : seeds) lengths.push_back(seed.second);
    const double spacing = median(std::move(lengths));
    for (size_t v = 0; v < h_at_vertex_.size(); ++v)
      if (!is_kept_[v]) h_at_vertex_[v] = spacing;
    for (const auto& [k, length] : seeds) h_at_vertex_[k] = length;
  }

  // The field's arm (unit) at input vertex v, read in the triangle it was found in; none for a vertex in no triangle
  // or a zero direction.
  std::optional<Point2> arm_at(size_t v) const {
    if (vertex_triangle_[v] == kNone) return std::nullopt;
    const Point3& p = in_.mesh.vertices[v];
    const Point2 d = xy(in_.field.direction(static_cast<size_t>(vertex_triangle_[v]), p));
    return d.norm() > 0 ? std::optional<Point2>(d.normalized()) : std::nullopt;
  }

  // Whether the field follows `reference` within `degrees` (modulo 90°) at every input vertex in a triangle:
  // reference(v) is the unit direction one of the field's arms should have there, or none where v is not read. Read
  // side by side, until the first vertex that does not.
  template <typename Reference>
  bool field_follows(double degrees, Reference reference) const {
    const double tolerance = std::cos(degrees * std::numbers::pi / 180);
    std::atomic<bool> follows{true};
    for_each_block(in_.mesh.vertices.size(), in_.threads, [&](size_t, size_t begin, size_t end) {
      for (size_t v = begin; v < end && follows.load(std::memory_order_relaxed); ++v) {
        if (vertex_triangle_[v] == kNone) continue;  // in no triangle
        const std::optional<Point2> r = reference(v);
        if (!r) continue;
        const std::optional<Point2> d = arm_at(v);
        if (!d || std::max(std::abs(d->dot(*r)), std::abs(d->dot(turn_left(*r)))) < tolerance) follows = false;
      }
    });
    return follows;
  }

  // The field's direction (one arm of its cross, unit) if it is the same throughout: read at every input vertex, within
  // kUniformDegrees of the first, modulo 90°.
  std::optional<Point2> uniform_direction() const {
    std::optional<Point2> first;
    for (size_t v = 0; v < in_.mesh.vertices.size() && !first; ++v) first = arm_at(v);
    if (!first) return std::nullopt;
    const Point2 u = *first;
    return field_follows(kUniformDegrees, [&](size_t) { return std::optional<Point2>(u); }) ? first : std::nullopt;
  }

  // Points at the corners of a quadtree in the field's frame (u, v = turn_left(u)) whose leaves are about the target
  // length: each input vertex splits the leaf it lies in until the leaf's side is at most kTreeFit times its target
  // length (before quantized_target_lengths: the tree has levels of its own), then the leaves are 2:1 balanced. Where
  // the length varies, the root is one square over the input's box in that frame (every level then meets the box's
  // sides); where it does not, a grid of root cells of the kept vertices' median length times a power of 2 (the
  // leaves then have the input's length). A corner, nudged, is kept if it lies in the domain (walked to from a triangle
  // at a vertex of its leaf) and clear of the kept segments: the tree itself keeps the corners apart.
  bool place_tree(const Point2& u) {
    const Point2 v = turn_left(u);
    const auto& V = in_.mesh.vertices;
    auto frame = [&](const Point2& p) { return Point2(p.dot(u), p.dot(v)); };
    Point2 lo = Point2::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (const Point3& p : V) lo = lo.cwiseMin(frame(xy(p))), hi = hi.cwiseMax(frame(xy(p)));
    const Point2 extent = (hi - lo) * (1 + 1e-9) + Point2::Constant(1e-300);
    uint32_t nx = 1, ny = 1;
    Point2 cell = Point2::Constant(extent.maxCoeff());
    if (!length_varies_) {
      std::vector<double> of_kept;
      for (Index k : in_.kept) of_kept.push_back(tree_h_[k]);
      const double reference = median(of_kept.empty() ? tree_h_ : std::move(of_kept));
      const double largest = *std::max_element(tree_h_.begin(), tree_h_.end());
      const double root = reference * std::exp2(std::max(0.0, std::ceil(std::log2(largest / reference))));
      nx = static_cast<uint32_t>(std::clamp(std::ceil(extent.x() / root), 1.0, 65536.0));
      ny = static_cast<uint32_t>(std::clamp(std::ceil(extent.y() / root), 1.0, 65536.0));
      cell = Point2::Constant(root);
    }
    QuadTree tree(lo, cell.x(), cell.y(), nx, ny, V.size());
    return place_tree_corners(
        tree, frame, lo, extent, [&](Index k) { return tree_h_[k]; },
        [&](const QuadTree::Corner& corner, const Point2& at) {
          // The lattice's spacing there, which relax() steps its neighbours by.
          return std::optional<TreePoint>({at.x() * u + at.y() * v, u, corner.size});
        });
  }

  // A point of a quadtree's, mapped back from the tree's coordinates: where, the field's arm there, the lattice's
  // spacing there.
  struct TreePoint {
    Point2 at, u;
    double h;
  };

  // The points of `tree` (place_tree, place_polar_tree), over the box from `lo` of `extent` in the coordinates that
  // `frame` maps a point of the plane to: each input vertex k, in the Z-order of its place in the box (consecutive
  // splits walk down near the same nodes), splits its leaf until the leaf's side is at most kTreeFit·length(k) (none
  // where that is not positive), then the tree is 2:1 balanced. Each corner, nudged (nudge()), is mapped back by
  // back(corner, at) (nullopt: no point) and kept if it lies in the domain (walked to from a triangle at a vertex of
  // its leaf) and clear of the kept segments: the tree keeps the corners apart, and the segments' clearance keeps
  // them from the kept vertices. False: cancelled.
  template <typename Frame, typename Length, typename Back>
  bool place_tree_corners(QuadTree& tree, Frame frame, const Point2& lo, const Point2& extent, Length length,
                          Back back) {
    const auto& V = in_.mesh.vertices;
    std::vector<std::pair<uint64_t, Index>> order(V.size());
    const Point2 to_grid = Point2::Constant(65535.0).cwiseQuotient(extent);
    for (size_t k = 0; k < V.size(); ++k) {
      const Point2 g = (frame(xy(V[k])) - lo).cwiseProduct(to_grid).cwiseMax(Point2::Zero());
      order[k] = {morton_code(static_cast<uint64_t>(g.x()), static_cast<uint64_t>(g.y())), static_cast<Index>(k)};
    }
    stable_radix_sort(
        order, [](const auto& x) { return x.first; }, 32, in_.threads);
    for (const auto& [key, k] : order) {
      const double l = length(k);
      if (l > 0 && vertex_triangle_[k] != kNone) tree.refine(frame(xy(V[k])), kTreeFit * l, vertex_triangle_[k]);
    }
    tree.balance();
    const std::vector<QuadTree::Corner> corners = tree.corners(in_.threads);
    // Progress as advance() counts it (the points placed of about as many as the input has vertices), so that the
    // fronts after the tree carry on from it.
    const size_t about = in_.mesh.vertices.size();
    for (size_t c = 0; c < corners.size(); ++c) {
      if (c % RunControl::kPollInterval == 0 && in_.control != nullptr &&
          !in_.control->keep_going(Stage::kRetriangulate, std::min(points_.size(), about), about))
        return false;
      const QuadTree::Corner& corner = corners[c];
      const std::optional<TreePoint> point = back(corner, Point2(corner.at + nudge(corner.key, corner.size)));
      Site site;
      if (!point || !site_at(point->at, corner.tag, point->u, site) || !clear_of_segments(point->at, site.h, &site.u))
        continue;
      site.h = point->h;
      add_point(point->at, site);
    }
    return true;
  }

  // Whether p lies within kCircularCore target lengths h of a circular field's centre c.
  static bool in_core(const Point2& p, const Point2& c, double h) { return (p - c).norm() < kCircularCore * h; }

  // The centre of the input's box, if the field is circular about it: an arm within kCircularDegrees of the radial
  // direction at every vertex in a triangle but those within kCircularCore times their target length of it (in_core),
  // where the field turns too fast to be read. Where the length varies, only a centre in a hole of the domain (in no
  // triangle): about a centre inside a graded domain the tree's 2:1 balance refines across the grading, and on the
  // graded square at 1M the tree made 12 % more quads than the fronts and took about ×1.08 of their time, past the
  // 3 s the remesh has there.
  std::optional<Point2> circular_centre() const {
    const auto& V = in_.mesh.vertices;
    const BoundingBox<Point2> box = domain_box(in_.mesh);
    const Point2 c = 0.5 * (box.lo + box.hi);
    auto radial = [&](size_t v) -> std::optional<Point2> {
      if (in_core(xy(V[v]), c, h_at_vertex_[v])) return std::nullopt;
      return (xy(V[v]) - c).normalized();
    };
    if (length_varies_)  // before the field is read: the cheaper test
      for (const auto& t : in_.mesh.triangles) {
        const Point2 a = xy(V[t[0]]), b = xy(V[t[1]]), q = xy(V[t[2]]);
        const double s0 = cross(b - a, c - a), s1 = cross(q - b, c - b), s2 = cross(a - q, c - q);
        if ((s0 >= 0 && s1 >= 0 && s2 >= 0) || (s0 <= 0 && s1 <= 0 && s2 <= 0)) return std::nullopt;
      }
    return field_follows(kCircularDegrees, radial) ? std::optional<Point2>(c) : std::nullopt;
  }

  // A circle of kept vertices about c (concentric_circle): how many, the angle of the first (in [−π, π]), and its
  // spacing over the median target length of its vertices.
  struct ConcentricCircle {
    uint32_t count = 0;
    double phase = 0, scale = 1;
  };

  // The kept vertices nearest c, if they lie on a circle about it spaced evenly all around (kConcentricRadius,
  // kConcentricGap, kConcentricCount): a hole's boundary about the centre of a circular field.
  std::optional<ConcentricCircle> concentric_circle(const Point2& c) const {
    const auto& V = in_.mesh.vertices;
    double nearest = std::numeric_limits<double>::infinity();
    for (Index k : in_.kept) nearest = std::min(nearest, (xy(V[k]) - c).norm());
    std::vector<double> angles, lengths;
    for (Index k : in_.kept) {
      const Point2 d = xy(V[k]) - c;
      if (d.norm() > nearest * (1 + kConcentricRadius)) continue;
      angles.push_back(std::atan2(d.y(), d.x()));
      lengths.push_back(tree_h_[k]);
    }
    if (angles.size() < kConcentricCount || !(nearest > 0)) return std::nullopt;
    std::sort(angles.begin(), angles.end());
    const double gap = 2 * std::numbers::pi / static_cast<double>(angles.size());
    for (size_t i = 0; i < angles.size(); ++i) {
      const double next = i + 1 < angles.size() ? angles[i + 1] : angles.front() + 2 * std::numbers::pi;
      if (std::abs(next - angles[i] - gap) > kConcentricGap * gap) return std::nullopt;
    }
    const double h = median(std::move(lengths));
    if (!(h > 0)) return std::nullopt;
    return ConcentricCircle{static_cast<uint32_t>(angles.size()), angles.front(), nearest * gap / h};
  }

  // place_tree in the coordinates (log r, θ) about the centre c of a circular field, where it is one direction and
  // a square stays a square (the map is conformal): each vertex splits its leaf to kTreeFit·h/r, the root one
  // square over the box (θ's 2π), the corners mapped back; a corner on the box's far side in θ is its near side's and
  // is dropped. Where the kept vertices nearest c are a circle about it (concentric_circle: an annulus, a hole about
  // the centre), the roots are instead a row of n squares around, of side 2π/n from the angle of its first vertex, and
  // each h is scaled by the circle's spacing over its median h: the tree's corners on the circle are its vertices, and
  // the cells between it and the first row of corners are the tree's own (annulus_frontal 1k under its boundary
  // field, 41 vertices on the inner circle: repair's e_g 0.135 with the fronts or the single root, 0.084 with the
  // circle's roots; docs/QUALITY.md, session 21). Vertices in the core about c (in_core: a centre inside the domain)
  // neither bound the box nor split a leaf: the tree has no corner there, and the fronts fill the core.
  bool place_polar_tree(const Point2& c) {
    const auto& V = in_.mesh.vertices;
    std::optional<ConcentricCircle> circle = concentric_circle(c);
    double from = -std::numbers::pi;  // θ's least, where the box starts
    auto frame = [&](const Point2& p) {
      const Point2 d = p - c;
      const double a = std::atan2(d.y(), d.x());
      return Point2(std::log(d.norm()), a < from ? a + 2 * std::numbers::pi : a);
    };
    auto outside = [&](Index k) { return !in_core(xy(V[k]), c, tree_h_[k]); };
    Point2 lo = Point2::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (size_t k = 0; k < V.size(); ++k)
      if (outside(static_cast<Index>(k))) lo = lo.cwiseMin(frame(xy(V[k]))), hi = hi.cwiseMax(frame(xy(V[k])));
    if (!lo.allFinite()) return true;  // all of the domain in the core: the fronts place every point
    const double radial = (hi.x() - lo.x()) * (1 + 1e-9);  // log r's extent (θ's is 2π)
    // The circle's roots, unless there would be more of them than kMaxRootsPerVertex per input vertex (a fine circle
    // in a wide domain whose length grows outward: the roots would be finer than its leaves).
    if (circle && std::ceil(radial * circle->count / (2 * std::numbers::pi)) * circle->count >
                      kMaxRootsPerVertex * static_cast<double>(V.size()))
      circle.reset();
    double side = std::max(radial, 2 * std::numbers::pi), scale = 1;
    uint32_t across = 1, around = 1;
    if (circle) {
      around = circle->count;
      side = 2 * std::numbers::pi / around;
      across = static_cast<uint32_t>(std::max(1.0, std::ceil(radial / side)));
      from = circle->phase;  // frame() maps θ into [from, from + 2π) from here on
      scale = circle->scale;
    }
    lo.y() = from;
    QuadTree tree(lo, side, side, across, around, V.size());
    return place_tree_corners(
        tree, frame, lo, Point2(across * side, around * side),
        [&](Index k) { return outside(k) ? scale * tree_h_[k] / (xy(V[k]) - c).norm() : 0.0; },
        [&](const QuadTree::Corner& corner, const Point2& at) -> std::optional<TreePoint> {
          if (corner.at.y() - lo.y() > 2 * std::numbers::pi - 0.25 * corner.size) return std::nullopt;  // θ's far side
          const double r = std::exp(at.x());
          const Point2 radial(std::cos(at.y()), std::sin(at.y()));
          return TreePoint{c + r * radial, radial, corner.size * r};
        });
  }

  bool place_all() {
    for (Index k : in_.kept) {
      const Point2 p = xy(in_.mesh.vertices[k]);
      Site site;
      if (!site_at(p, vertex_triangle_[k], Point2::UnitX(), site)) site = {Point2::UnitX(), h_at_vertex_[k]};
      add_point(p, site);
    }
    if (lattice_direction_ && !place_tree(*lattice_direction_)) return false;
    if (polar_centre_ && !place_polar_tree(*polar_centre_)) return false;
    tree_end_ = points_.size();
    // Seeds: the kept vertices whose kept edges run along the field, their lattice that of the boundary.
    for (size_t k = 0; k < in_.kept.size(); ++k)
      if (runs_along(points_[k], sites_[k].u, kept_edges_.row(in_.kept[k]))) front_.push_back(static_cast<uint32_t>(k));
    if (!advance()) return false;
    // Every input vertex no front reached (another part of the domain, a gap between fronts) seeds a front.
    for (size_t i = 0; i < in_.mesh.vertices.size(); ++i) {
      if (is_kept_[i]) continue;
      const Point2 p = xy(in_.mesh.vertices[i]);
      Site site;  // a point nearer than the spacing in any frame: seen before locating
      if (near_a_point(p, kPreliminarySpacing * kSpacing * h_at_vertex_[i]) ||
          !accept(p, vertex_triangle_[i], Point2::UnitX(), site))
        continue;
      front_.push_back(add_point(p, site));
      if (!advance()) return false;
    }
    return true;
  }

  bool on_a_quadtree() const { return lattice_direction_.has_value() || polar_centre_.has_value(); }

  std::span<const Point2> placed() const { return std::span<const Point2>(points_).subspan(in_.kept.size()); }

  Point2 direction_of(Index point) const { return sites_[point].u; }

  bool insert_points(std::span<const Point2> p, std::span<const Index> near, double clearance, double spacing) {
    std::array<Site, 4> site;
    if (p.size() > site.size() || near.size() != p.size()) return false;
    for (size_t i = 0; i < p.size(); ++i) {
      if (!fits(p[i], near[i], clearance, spacing, site[i])) return false;
      for (size_t j = 0; j < i; ++j)
        if (frame_norm(p[j] - p[i], site[i].u) < spacing * site[i].h) return false;
    }
    for (size_t i = 0; i < p.size(); ++i) add_point(p[i], site[i]);
    return true;
  }

  // Per point (the kept ones, then points_), whether relax() holds it: a quadtree's corner more than kTreeRelaxReach
  // edges (`neighbour` from `start` to `end`, per point) from every point the tree did not place, where the length is
  // near-uniform.
  std::vector<uint8_t> held_tree_corners(std::span<const uint32_t> start, std::span<const uint32_t> end,
                                         std::span<const uint32_t> neighbour) const {
    const size_t kept = in_.kept.size(), n = points_.size();
    std::vector<uint8_t> held(n, 0);
    if (length_varies_ || tree_end_ <= kept) return held;
    std::vector<int> reach(n, -1);  // edges from the nearest point not the tree's, up to kTreeRelaxReach
    std::vector<uint32_t> queue;
    for (size_t p = 0; p < n; ++p)
      if (p < kept || p >= tree_end_) reach[p] = 0, queue.push_back(static_cast<uint32_t>(p));
    for (size_t i = 0; i < queue.size(); ++i) {
      const uint32_t p = queue[i];
      if (reach[p] == kTreeRelaxReach) continue;
      for (uint32_t k = start[p]; k < end[p]; ++k)
        if (reach[neighbour[k]] < 0) reach[neighbour[k]] = reach[p] + 1, queue.push_back(neighbour[k]);
    }
    for (size_t p = kept; p < n; ++p) held[p] = reach[p] < 0;
    return held;
  }

  // Moves each new point toward where its neighbours in `triangles` (of the kept points then `placed_`) put it on
  // the field's lattice: neighbour q at lattice offset (i, j) ∈ {−1, 0, 1}² from p (rounded in p's frame) says
  // p = q − h·(i·u + j·v), weighted 1/(i² + j²) (a kept q: kKeptWeight/(i² + j²)); a quadtree's corner far from the
  // other points stays (held_tree_corners). A move that leaves the domain or nears a segment is not made. Then keeps
  // the moved points that are kRelaxedSpacing·h apart (in their order).
  bool relax(std::span<const std::array<Index, 3>> triangles) {
    const size_t kept = in_.kept.size(), n = points_.size();
    std::vector<Point2> at(points_);
    const std::vector<Site> site(sites_);
    // Each new point's neighbours, once each.
    std::vector<uint32_t> start(n + 1, 0), neighbour(6 * triangles.size()), end(n);
    for (const auto& t : triangles)
      for (Index v : t) start[v + 1] += 2;
    for (size_t v = 0; v < n; ++v) start[v + 1] += start[v];
    std::copy(start.begin(), start.end() - 1, end.begin());
    for (const auto& t : triangles)
      for (int k = 0; k < 3; ++k) {
        neighbour[end[t[k]]++] = t[(k + 1) % 3];
        neighbour[end[t[k]]++] = t[(k + 2) % 3];
      }
    for_each_block(n - kept, in_.threads, [&](size_t, size_t begin, size_t stop) {
      for (size_t p = kept + begin; p < kept + stop; ++p) {
        std::sort(neighbour.begin() + start[p], neighbour.begin() + end[p]);
        end[p] = static_cast<uint32_t>(std::unique(neighbour.begin() + start[p], neighbour.begin() + end[p]) -
                                       neighbour.begin());
      }
    });
    // The frame and length stay those where each point was placed (and its triangle, no longer read): a move is
    // short (at most half the segment clearance, so that no point crosses a segment: each stays at least the
    // clearance from all).
    std::vector<Point2> next(at);
    // A pass moves only the active points: every point in the first, then those that moved or have a neighbour that
    // moved more than kRelaxStill·h in the pass before (the others' targets are where they were). Never the tree's
    // corners beyond kTreeRelaxReach of the other points, where the length is near-uniform (held).
    const std::vector<uint8_t> held = held_tree_corners(start, end, neighbour);
    std::vector<uint8_t> active(n, 1), moved(n, 0);
    for (size_t p = 0; p < n; ++p) active[p] = !held[p];
    for (int pass = 0; pass < kRelaxPasses; ++pass) {
      if (cancelled()) return false;
      for_each_block(n - kept, in_.threads, [&](size_t, size_t begin, size_t stop) {
        for (size_t p = kept + begin; p < kept + stop; ++p) {
          moved[p] = 0;
          if (!active[p]) continue;
          const Point2 u = site[p].u, v = turn_left(u);
          const double h = site[p].h;
          Point2 sum = Point2::Zero();
          double weight = 0;
          for (uint32_t k = start[p]; k < end[p]; ++k) {
            const Point2 q = at[neighbour[k]], d = q - at[p];
            const double hq = 0.5 * (h + site[neighbour[k]].h);  // the side's length: the mean of its ends'
            const double i = lattice_step(d.dot(u) / hq), j = lattice_step(d.dot(v) / hq);
            if (i == 0 && j == 0) continue;
            const double w =
                (neighbour[k] < kept ? kKeptWeight : 1.0) * (i == 0 || j == 0 ? 1.0 : 0.5);  // · 1/(i² + j²)
            sum += w * (q - hq * (i * u + j * v));
            weight += w;
          }
          if (weight == 0) continue;
          Point2 move = kRelaxStep * (sum / weight - at[p]);
          const double longest = 0.5 * kSegmentClearance * h, length = move.norm();
          if (length > longest) move *= longest / length;
          const Point2 moved_to = at[p] + move;
          if (length > kRelaxStill * h && clear_of_segments(moved_to, h, &u)) next[p] = moved_to, moved[p] = 1;
        }
      });
      if (pass + 1 < kRelaxPasses)
        for_each_block(n - kept, in_.threads, [&](size_t, size_t begin, size_t stop) {
          for (size_t p = kept + begin; p < kept + stop; ++p) {
            uint8_t a = moved[p];
            for (uint32_t k = start[p]; !a && k < end[p]; ++k) a = moved[neighbour[k]];
            active[p] = a && !held[p];
          }
        });
      at.swap(next);
      std::copy(at.begin() + static_cast<std::ptrdiff_t>(kept), at.end(),
                next.begin() + static_cast<std::ptrdiff_t>(kept));
    }
    points_.clear();
    tree_end_ = 0;  // renumbered below: a second relax() holds no corner
    sites_.clear();
    point_next_.clear();
    std::fill(point_head_.begin(), point_head_.end(), kNone);
    for (size_t p = 0; p < n; ++p)
      if (p < kept || clear_of_points(at[p], site[p], kRelaxedSpacing)) add_point(at[p], site[p]);
    return true;
  }

 private:
  static BoundingBox<Point2> domain_box(const TriMesh& mesh) {
    BoundingBox<Point2> box;
    for (const auto& t : mesh.triangles)
      for (Index v : t) box.add(xy(mesh.vertices[v]));
    return box;
  }
  // A tenth of the vertices have a target length below this; cells of kSpacing times it hold a few points each.
  static double cell_size(std::vector<double> h) {
    if (h.empty()) return 1;
    auto low = h.begin() + static_cast<std::ptrdiff_t>(h.size() / 10);
    std::nth_element(h.begin(), low, h.end());
    return kSpacing * *low;
  }

  // Whether p may be added (insert_points), its site in `site`.
  bool fits(const Point2& p, Index near, double clearance, double spacing, Site& site) const {
    const int32_t t = sites_[near].triangle;
    const int32_t start = t != kNone || near >= in_.kept.size() ? t : vertex_triangle_[in_.kept[near]];
    return site_at(p, start, Point2::UnitX(), site) && clear_of_points(p, site, spacing) &&
           clear_of_segments(p, site.h * clearance / kSegmentClearance);
  }

  void index_segments() {
    const auto& V = in_.mesh.vertices;
    auto for_segment_cells = [&](const std::array<Index, 2>& s, auto&& fn) {
      const Point2 a = xy(V[s[0]]), b = xy(V[s[1]]);
      grid_.for_cells(a.cwiseMin(b), a.cwiseMax(b), fn);
    };
    segment_start_.assign(grid_.cells() + 1, 0);
    for (const auto& s : in_.segments) for_segment_cells(s, [&](size_t c) { ++segment_start_[c + 1]; });
    for (size_t c = 0; c < grid_.cells(); ++c) segment_start_[c + 1] += segment_start_[c];
    segment_in_cell_.resize(segment_start_.back());
    std::vector<uint32_t> fill(segment_start_.begin(), segment_start_.end() - 1);
    for (size_t k = 0; k < in_.segments.size(); ++k)
      for_segment_cells(in_.segments[k], [&](size_t c) { segment_in_cell_[fill[c]++] = static_cast<uint32_t>(k); });
  }

  // The input triangle containing p (its barycentrics in `l`), walked to from triangle `t` across the side opposite
  // the most negative barycentric; kNone where the walk leaves the mesh (p outside it, or past a concave boundary
  // between: no candidate of a step of h that the clearance would keep) or takes too long.
  int32_t walk(const Point2& p, int32_t t, std::array<double, 3>& l) const {
    for (int step = 0; step < kMaxWalk && t != kNone; ++step) {
      const TriangleView triangle = walk_triangle(static_cast<size_t>(t));
      const auto& [a, b, c] = triangle.corner;
      l = barycentric(p, a, b, c, cross(b - a, c - a));
      const int worst = l[0] <= l[1] ? (l[0] <= l[2] ? 0 : 2) : (l[1] <= l[2] ? 1 : 2);
      if (l[worst] >= -kInsideTolerance) return t;
      t = triangle.neighbor[(worst + 1) % 3];  // the side opposite corner `worst`
    }
    return kNone;
  }

  // The field and the target length at p, if p lies in a triangle of the input (walked to from `start`); `fallback`
  // where the field is zero.
  bool site_at(const Point2& p, int32_t start, const Point2& fallback, Site& site) const {
    std::array<double, 3> l{};
    const int32_t t = p.allFinite() ? walk(p, start, l) : kNone;
    if (t == kNone) return false;
    const TriangleView triangle = walk_triangle(static_cast<size_t>(t));
    site.h = 0;
    for (int k = 0; k < 3; ++k) site.h += std::max(l[k], 0.0) * triangle.h[k];
    const Point2 d = xy(in_.field.direction(static_cast<size_t>(triangle.id), Point3(p.x(), p.y(), z_)));
    const double length = d.norm();
    site.u = length > 0 ? Point2(d / length) : fallback;
    site.triangle = t;
    return site.h > 0;
  }

  // Whether p may be a new point: inside the domain, clear of the kept segments and of every point (L∞ spacing·h).
  bool accept(const Point2& p, int32_t start, const Point2& fallback, Site& site, double spacing = kSpacing) const {
    return site_at(p, start, fallback, site) && clear_of_segments(p, site.h, &site.u) &&
           clear_of_points(p, site, spacing);
  }

  // Whether p lies at least kSegmentClearance·h from every kept segment; with the field's arm u at p, only
  // segment_clearance(…, u)·h from each.
  bool clear_of_segments(const Point2& p, double h, const Point2* u = nullptr) const {
    const auto& V = in_.mesh.vertices;
    const double clearance = kSegmentClearance * h;
    const Point2 reach = Point2::Constant(clearance);
    bool clear = true;
    grid_.for_cells(p - reach, p + reach, [&](size_t c) {
      for (uint32_t k = segment_start_[c]; clear && k < segment_start_[c + 1]; ++k) {
        const auto& s = in_.segments[segment_in_cell_[k]];
        const Point2 a = xy(V[s[0]]), b = xy(V[s[1]]);
        const double d2 = segment_distance2(p, a, b).first;
        if (d2 >= clearance * clearance) continue;
        const double oblique = u != nullptr ? segment_clearance(b - a, *u) * h : clearance;
        clear = d2 >= oblique * oblique;
      }
    });
    return clear;
  }

  // Whether a point lies within `radius` of p (Euclidean: inside the L∞ ball of that radius in every frame).
  bool near_a_point(const Point2& p, double radius) const {
    const Point2 box = Point2::Constant(radius);
    bool near = false;
    grid_.for_cells(p - box, p + box, [&](size_t c) {
      for (int32_t q = point_head_[c]; !near && q != kNone; q = point_next_[static_cast<size_t>(q)])
        near = (points_[static_cast<size_t>(q)] - p).squaredNorm() < radius * radius;
    });
    return near;
  }

  bool clear_of_points(const Point2& p, const Site& site, double spacing) const {
    const double r = spacing * site.h;
    const Point2 u = site.u;
    const Point2 box = Point2::Constant(r * (std::abs(u.x()) + std::abs(u.y())));  // the turned square's box
    bool clear = true;
    grid_.for_cells(p - box, p + box, [&](size_t c) {
      for (int32_t q = point_head_[c]; clear && q != kNone; q = point_next_[static_cast<size_t>(q)])
        clear = frame_norm(points_[static_cast<size_t>(q)] - p, u) >= r;
    });
    return clear;
  }

  uint32_t add_point(const Point2& p, const Site& site) {
    const auto id = static_cast<uint32_t>(points_.size());
    points_.push_back(p);
    sites_.push_back(site);
    const size_t c = grid_.cell_of(p);
    point_next_.push_back(point_head_[c]);
    point_head_[c] = static_cast<int32_t>(id);
    return id;
  }

  bool cancelled() const { return in_.control != nullptr && in_.control->cancelled && in_.control->cancelled(); }

  // Steps the front until it is empty: from each point, h along ±u and ±v.
  bool advance() {
    while (!front_.empty()) {
      // Progress: the points placed of about as many as the input has vertices (the target length keeps the count).
      const size_t about = in_.mesh.vertices.size();
      if (++steps_ % RunControl::kPollInterval == 0 && in_.control != nullptr &&
          !in_.control->keep_going(Stage::kRetriangulate, std::min(points_.size(), about), about))
        return false;
      const uint32_t from = front_.front();
      front_.pop_front();
      const Point2 p = points_[from];
      const Site here = sites_[from];
      const Point2 u = here.u, v = turn_left(u);
      for (const Point2& step : {u, v, Point2(-u), Point2(-v)}) {
        const Point2 candidate = p + here.h * step;
        Site site;
        // Most candidates fall near a point already placed: that is seen in this point's frame without locating.
        if (clear_of_points(candidate, here, kPreliminarySpacing * kSpacing) &&
            accept(candidate, here.triangle, u, site)) {
          if (steps_carry_on_) site.h = front_step(here.h, site.h);
          front_.push_back(add_point(candidate, site));
        }
      }
    }
    return true;
  }

  // The walks' copy of the input (run()): a triangle's corners' slots in walk_vertices_, its neighbours' slots, and
  // its input id; a vertex's position and target length.
  struct WalkTriangle {
    std::array<uint32_t, 3> corner;
    std::array<int32_t, 3> neighbor;
    int32_t id;
  };
  struct WalkVertex {
    Point2 at;
    double h;
  };
  static constexpr uint32_t kUnplaced = ~uint32_t{0};
  // What a walk reads of triangle t (a slot while the copy exists, else an input triangle): its corners, the target
  // length at each, its neighbours across sides (k, k + 1) and its input id.
  struct TriangleView {
    std::array<Point2, 3> corner;
    std::array<double, 3> h;
    std::array<int32_t, 3> neighbor;
    int32_t id;
  };
  TriangleView walk_triangle(size_t t) const {
    TriangleView view;
    if (walk_triangles_.empty()) {
      const auto& tri = in_.mesh.triangles[t];
      for (int k = 0; k < 3; ++k) view.corner[k] = xy(in_.mesh.vertices[tri[k]]), view.h[k] = h_at_vertex_[tri[k]];
      view.neighbor = in_.adjacency.neighbor[t];
      view.id = static_cast<int32_t>(t);
      return view;
    }
    const WalkTriangle& triangle = walk_triangles_[t];
    for (int k = 0; k < 3; ++k) {
      const WalkVertex& corner = walk_vertices_[triangle.corner[k]];
      view.corner[k] = corner.at, view.h[k] = corner.h;
    }
    view.neighbor = triangle.neighbor;
    view.id = triangle.id;
    return view;
  }
  int32_t input_triangle(int32_t t) const { return t == kNone ? kNone : walk_triangle(static_cast<size_t>(t)).id; }

  const PlacementInput& in_;
  std::vector<double> h_at_vertex_;
  std::vector<double> tree_h_;                // before quantized_target_lengths, if the quadtree places the points
  bool length_varies_ = false;                // graded(): the length before quantized_target_lengths changes
  bool steps_carry_on_ = false;               // a front's new point steps front_step of its parent's length
  std::vector<uint8_t> is_kept_;              // per input vertex: one of input.kept
  std::optional<Point2> lattice_direction_;   // the field's one direction, where the quadtree places the points
  std::optional<Point2> polar_centre_;        // the centre of a circular field, where a log-polar quadtree does
  size_t tree_end_ = 0;                       // points_ from the kept ones to this: the quadtree's corners (place())
  std::vector<WalkTriangle> walk_triangles_;  // the input's triangles in spatial order, while placing
  std::vector<WalkVertex> walk_vertices_;     // their corners, in the order they first use them
  VertexRows kept_edges_;                     // the other ends of the kept edges at each input vertex
  std::vector<int32_t> vertex_triangle_;      // a triangle of each input vertex (a slot while placing)
  double z_;
  CellGrid grid_;
  std::vector<uint32_t> segment_start_, segment_in_cell_;
  std::vector<Point2> points_;  // the kept vertices (in_.kept's order), then the new points
  std::vector<Site> sites_;
  std::vector<int32_t> point_head_, point_next_;  // points per cell, as linked lists
  std::deque<uint32_t> front_;
  size_t steps_ = 0;
};

std::vector<double> quantized_target_lengths(std::vector<double> h, std::span<const Index> kept) {
  if (!graded(h)) return h;
  std::vector<uint8_t> is_kept(h.size(), 0);
  std::vector<double> of_kept;
  for (Index k : kept) {
    is_kept[k] = 1;
    of_kept.push_back(h[k]);
  }
  if (of_kept.empty()) of_kept = h;
  const double reference = median(std::move(of_kept));
  if (!(reference > 0)) return h;
  const double log_level = std::log(kLevel);
  for (size_t v = 0; v < h.size(); ++v)
    if (!is_kept[v] && h[v] > 0)
      h[v] = reference * std::pow(kLevel, std::round(std::log(h[v] / reference) / log_level));
  return h;
}

double segment_clearance(const Point2& along, const Point2& u) {
  const double length = along.norm();
  if (!(length > 0)) return kSegmentClearance;
  const double cosine = frame_norm(along, u) / length;
  const double degrees = std::acos(std::min(1.0, cosine)) * 180 / std::numbers::pi;  // 0 to 45
  const double t = std::clamp((degrees - kAlignedDegrees) / (45 - kAlignedDegrees), 0.0, 1.0);
  return kSegmentClearance + t * (kObliqueClearance - kSegmentClearance);
}

double front_step(double from, double target) {
  double step = from;
  while (target >= kStepGrowth * step) step *= 2;
  while (step >= kStepShrink * target) step *= 0.5;
  return step;
}

std::vector<double> vertex_target_lengths(const TriMesh& mesh) {
  std::vector<double> sum(mesh.vertices.size(), 0.0);
  std::vector<uint32_t> count(mesh.vertices.size(), 0);
  for (const auto& t : mesh.triangles) {
    const auto [a, b, c] = corners(mesh.vertices, t);
    std::array<double, 3> side = {(b - a).norm(), (c - b).norm(), (a - c).norm()};
    std::sort(side.begin(), side.end());
    const double leg = 0.5 * (side[0] + side[1]);
    for (Index v : t) {
      sum[v] += leg;
      ++count[v];
    }
  }
  for (size_t v = 0; v < sum.size(); ++v) sum[v] = count[v] > 0 ? sum[v] / count[v] : 0.0;
  return sum;
}

std::array<Point2, 2> one_to_three_points(const Quad& q) {
  const Point2 centre = 0.25 * (q[0] + q[1] + q[2] + q[3]);
  return {0.5 * (0.5 * (q[0] + q[1]) + centre), 0.5 * (0.5 * (q[2] + q[3]) + centre)};
}

std::optional<Point2> two_to_four_point(const std::array<Point2, 5>& p, double hanging_degrees) {
  const double straightest = std::cos(hanging_degrees * std::numbers::pi / 180);
  std::optional<Point2> point;
  double best = straightest;
  for (int i : {2, 4}) {
    const Point2 before = (p[(i + 4) % 5] - p[i]).normalized(), after = (p[(i + 1) % 5] - p[i]).normalized();
    const double turn = before.dot(after);  // −1 for a straight side (a little reflex is as good as convex)
    if (turn > best) continue;
    best = turn;
    point = 0.5 * (p[i] + 0.5 * (p[(i + 2) % 5] + p[(i + 3) % 5]));
  }
  return point;
}

// ---------------------------------------------------------------------------------------------------------------
// Relaxing the points on their quads

namespace {

constexpr double kShapeWeight = 0.5;  // of the Laplacian target against the field's square (relax_on_quads)
constexpr int kHalvings = 3;          // a move that breaks an element is halved this often, then not made

// Where quad q's corners other than k put corner k for a square along the field's cross there (unit direction u):
// the arm e of the cross that best follows q's sides from corner k (the largest (a − p)·e + (c − p)·e⊥, a and c the
// corners after and before p = q[k]), and the square (corners 0, e, e + e⊥, e⊥ from corner k, scaled by s) whose
// least-squares fit to the three other corners (the scale s and the offset) is best.
Point2 field_square_corner(const Quad& q, size_t k, const Point2& u) {
  const Point2 p = q[k], a = q[(k + 1) % 4], b = q[(k + 2) % 4], c = q[(k + 3) % 4];
  const Point2 g = (a - p) - turn_left(c - p);  // (c − p)·e⊥ = −turn_left(c − p)·e
  const Point2 v = turn_left(u);
  const double along_u = g.dot(u), along_v = g.dot(v);
  const Point2 e =
      std::abs(along_u) >= std::abs(along_v) ? (along_u >= 0 ? u : Point2(-u)) : (along_v >= 0 ? v : Point2(-v));
  const Point2 f = turn_left(e);
  const Point2 mean = (a + b + c) / 3, d_mean = (2.0 / 3) * (e + f);
  // s = Σ (x_i − mean)·(d_i − d_mean) / Σ |d_i − d_mean|², d = e, e + f, f (the last sum is 4/3).
  const double s = ((a - mean).dot(e - d_mean) + (b - mean).dot(e + f - d_mean) + (c - mean).dot(f - d_mean)) * 0.75;
  return mean - s * d_mean;
}

}  // namespace

size_t relax_on_quads(TriMesh& mesh, size_t first_free, const QuadMesh& paired, std::span<const Point2> direction,
                      int passes, int threads) {
  const size_t nv = mesh.vertices.size();
  if (passes <= 0 || first_free >= nv) return 0;
  const auto& quads = paired.quads;
  const auto& triangles = mesh.triangles;
  const VertexRows quad_corners = corner_rows(nv, quads), triangle_corners = corner_rows(nv, triangles);
  const VertexRows leftover_corners = corner_rows(nv, paired.triangles);
  const size_t free_count = nv - first_free;
  std::vector<Point2> old(nv), next(nv);
  for (size_t v = 0; v < nv; ++v) old[v] = xy(mesh.vertices[v]);
  next = old;
  std::vector<Point2> target(free_count);
  std::vector<uint8_t> bad_triangle(triangles.size()), bad_quad(quads.size()), step_of(free_count);
  // The halving rounds: which a vertex was last halved in, which an element was last checked in.
  uint32_t round = 0;
  std::vector<uint32_t> halved_in(free_count, 0), checked_triangle(triangles.size(), 0), checked_quad(quads.size(), 0);
  std::vector<uint32_t> broken_triangles, broken_quads, halved;
  // Whether an element is valid at `next`, or has not moved (an element the triangulation made poor stays allowed).
  auto triangle_ok = [&](size_t t) {
    const auto& tri = triangles[t];
    if (tri[0] < first_free && tri[1] < first_free && tri[2] < first_free) return true;
    if (relaxed_triangle_ok(next[tri[0]], next[tri[1]], next[tri[2]])) return true;
    return next[tri[0]] == old[tri[0]] && next[tri[1]] == old[tri[1]] && next[tri[2]] == old[tri[2]];
  };
  auto quad_ok = [&](size_t f) {
    const auto& q = quads[f];
    const Quad at = {next[q[0]], next[q[1]], next[q[2]], next[q[3]]};
    if (scaled_jacobian(at) > kRelaxedConvexity) return true;
    return std::all_of(q.begin(), q.end(), [&](Index v) { return next[v] == old[v]; });
  };

  size_t moves = 0;
  for (int pass = 0; pass < passes; ++pass) {
    // Each free vertex's target, from where all were after the last pass (Jacobi): the mean of the Laplacian one (its
    // neighbours across the quads' and leftovers' sides; each side is counted by both faces on it) and the field's
    // square (field_square_corner, over its quads).
    for_each_block(free_count, threads, [&](size_t, size_t begin, size_t end) {
      for (size_t i = begin; i < end; ++i) {
        const size_t v = first_free + i;
        Point2 around = Point2::Zero(), square = Point2::Zero();
        double sides = 0, squares = 0;
        for (uint32_t code : quad_corners.row(v)) {
          const auto& q = quads[code / 4];
          const size_t k = code % 4;
          around += old[q[(k + 1) % 4]] + old[q[(k + 3) % 4]];
          sides += 2;
          square += field_square_corner({old[q[0]], old[q[1]], old[q[2]], old[q[3]]}, k, direction[v]);
          squares += 1;
        }
        for (uint32_t code : leftover_corners.row(v)) {
          const auto& t = paired.triangles[code / 3];
          const size_t k = code % 3;
          around += old[t[(k + 1) % 3]] + old[t[(k + 2) % 3]];
          sides += 2;
        }
        if (sides == 0) {
          target[i] = old[v];
        } else if (squares == 0) {
          target[i] = around / sides;
        } else {
          target[i] = kShapeWeight * (around / sides) + (1 - kShapeWeight) * (square / squares);
        }
        step_of[i] = 0;
      }
    });
    // Every vertex moves to its target at once; where that breaks an element, its free corners' moves are halved,
    // then given up (an element whose corners all stay is as valid as before), until none is broken. The first check
    // reads every element (side by side), the next ones those around the vertices just halved (few: in turn).
    auto place_at_step = [&](size_t v) {
      const size_t i = v - first_free;
      next[v] = step_of[i] >= kHalvings ? old[v] : Point2(old[v] + std::ldexp(1.0, -step_of[i]) * (target[i] - old[v]));
    };
    for_each_block(free_count, threads, [&](size_t, size_t begin, size_t end) {
      for (size_t i = begin; i < end; ++i) place_at_step(first_free + i);
    });
    for_each_block(triangles.size(), threads, [&](size_t, size_t begin, size_t end) {
      for (size_t t = begin; t < end; ++t) bad_triangle[t] = !triangle_ok(t);
    });
    for_each_block(quads.size(), threads, [&](size_t, size_t begin, size_t end) {
      for (size_t f = begin; f < end; ++f) bad_quad[f] = !quad_ok(f);
    });
    broken_triangles.clear();
    broken_quads.clear();
    for (size_t t = 0; t < triangles.size(); ++t)
      if (bad_triangle[t]) broken_triangles.push_back(static_cast<uint32_t>(t));
    for (size_t f = 0; f < quads.size(); ++f)
      if (bad_quad[f]) broken_quads.push_back(static_cast<uint32_t>(f));
    while (!broken_triangles.empty() || !broken_quads.empty()) {
      ++round;
      halved.clear();
      auto halve = [&](Index v) {
        if (v < first_free || halved_in[v - first_free] == round || step_of[v - first_free] >= kHalvings) return;
        halved_in[v - first_free] = round;
        ++step_of[v - first_free];
        halved.push_back(v);
      };
      for (uint32_t t : broken_triangles)
        for (Index v : triangles[t]) halve(v);
      for (uint32_t f : broken_quads)
        for (Index v : quads[f]) halve(v);
      for (Index v : halved) place_at_step(v);
      broken_triangles.clear();
      broken_quads.clear();
      for (Index v : halved) {
        for (uint32_t code : triangle_corners.row(v))
          if (checked_triangle[code / 3] != round && (checked_triangle[code / 3] = round, !triangle_ok(code / 3)))
            broken_triangles.push_back(code / 3);
        for (uint32_t code : quad_corners.row(v))
          if (checked_quad[code / 4] != round && (checked_quad[code / 4] = round, !quad_ok(code / 4)))
            broken_quads.push_back(code / 4);
      }
    }
    for (size_t i = 0; i < free_count; ++i)
      moves += step_of[i] < kHalvings && next[first_free + i] != old[first_free + i];
    old.swap(next);
  }
  const double z = mesh.vertices[first_free].z();
  for (size_t v = first_free; v < nv; ++v) mesh.vertices[v] = Point3(old[v].x(), old[v].y(), z);
  return moves;
}

PointPlacement::PointPlacement(const PlacementInput& input) : impl_(std::make_unique<Impl>(input)) {}
PointPlacement::~PointPlacement() = default;
bool PointPlacement::place() { return impl_->run(); }
bool PointPlacement::relax(std::span<const std::array<Index, 3>> triangles) { return impl_->relax(triangles); }
bool PointPlacement::on_a_quadtree() const { return impl_->on_a_quadtree(); }
std::span<const Point2> PointPlacement::points() const { return impl_->placed(); }
Point2 PointPlacement::direction_of(Index point) const { return impl_->direction_of(point); }
bool PointPlacement::insert_points(std::span<const Point2> points, std::span<const Index> near, double clearance,
                                   double spacing) {
  return impl_->insert_points(points, near, clearance, spacing);
}

}  // namespace quadify::detail
