// Flipping interior edges so that the triangles can form better quads (issue 13 item 2; retriangulate.hpp).
//
// A triangle's value is the least eq. 8 score of the quads it can form with its neighbours (kNoQuad without one):
// what the pairing could give it at best. A flip of edge a–b, shared by t = (a, b, c) and m = (b, a, d), keeps the
// quad of t and m (cut along c–d instead) but changes the four quads across the quad's sides, so it changes the
// values of t, m and their four outer neighbours, and reads nothing further: its gain is the fall of those six
// values. An edge is flipped where that gain exceeds kMinGain, so the sum over the mesh falls with every flip and the
// flips end (no triangulation is met twice). Criteria by the field's frame alone (each triangle toward half of an
// aligned square) did worse on gmsh's meshes: docs/QUALITY.md, "Flipping toward the field".
//
// Passes: each scores every edge whose gain may have changed (both triangles within two steps of a flip of the last
// pass) on a few threads, then makes the best of those flips, best first, skipping any whose six triangles a flip
// of this pass already touched (its gain would be stale). Most edges of a good mesh cannot gain: a flip gains only if
// one of its four new quads scores below a value of the triangles beside it, and eq. 6 alone, a lower bound of eq. 8
// computed for the four quads at once on vector lanes (side_quads), shows that none does for nearly all of them
// (docs/PERFORMANCE.md), so they are never scored in full. Ties by (triangle, side): the result does not depend on the
// thread count. The mesh is written once at the end, so a cancelled run leaves it as it was.
//
// Never flipped: boundary edges, tagged edges, region borders, feature edges (on a surface: the input's edges
// whose triangles' normals differ by more than max_dihedral_deg), and any edge whose quad is not strictly convex
// (exact orient2d, predicates.hpp) or whose new triangles would have a corner sine below kMinSine. On a surface, only
// a nearly flat quad (warped at most kMaxSurfaceWarpDeg) is flipped, in its best-fit plane. No flip makes an edge
// that exists already: on a surface it can, and in the plane on an input that overlaps itself away from its shared
// edges (which validation does not look for), where it would make an edge of three triangles. The field is read on the
// input triangle each triangle replaced, the one in its slot (the field may be a view of the input's triangles, which
// stay as they were until the end).
#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <span>
#include <vector>

#include "parallel.hpp"
#include "planar_scoring.hpp"
#include "predicates.hpp"
#include "quadify/pairing.hpp"
#include "quadify/retriangulate.hpp"
#include "quadify/surface.hpp"

namespace quadify {
namespace {

constexpr double kMinGain = 1e-9;         // a flip lowers its two triangles' cost by more than this
constexpr double kMinSine = 1e-3;         // every corner of a new triangle is wider than about 0.06°
constexpr double kMaxSurfaceWarpDeg = 5;  // a surface's quad folds at most this much along either diagonal
constexpr size_t kMaxPasses = 1000;       // a guard only: the cost falls with every flip
constexpr double kBoundMargin = 1e-12;    // side_quads', below eq. 8's score
constexpr double kCornerMargin = 1e-9;    // corner_bounds', below eq. 8's score
constexpr double kNoQuad = 2.0;  // the score of a side no quad can form across: worse than any quad (eq. 8: ≤ 1)

uint64_t edge_key(Index u, Index v) { return u < v ? (uint64_t{u} << 32 | v) : (uint64_t{v} << 32 | u); }

int side_of(const std::array<int32_t, 3>& neighbor, int32_t t) {
  for (int s = 0; s < 3; ++s)
    if (neighbor[s] == t) return s;
  return -1;
}

// Whether evaluate tries corner_bounds before side_quads: worth it where it ends most edges (near-lattice frontal
// meshes: 97 % of the first pass's on plate_hole_frontal 1M), not where it ends few (8 % on graded_square_delaunay 1M,
// whose Delaunay triangles are less regular). Each block of a pass tries it on its first kCornerTrial edges and goes on
// only while it ends at least a quarter of those it tries. Either way the same flips: both only skip flips that
// cannot gain.
constexpr size_t kCornerTrial = 256;
struct CornerTrial {
  size_t tried = 0, ended = 0;
  bool worth_it() const { return tried < kCornerTrial || 4 * ended >= tried; }
};

// A flip of side `side` of triangle t (its neighbour across it numbered higher), with what it gains and the scores
// of the five quads it makes possible: across the new edge c–d, and across the four sides of its quad, in the order
// (c, a), (a, d), (d, b), (b, c).
struct Flip {
  double gain;
  Index t;
  int side;
  std::array<double, 5> scores;
};

class Flipper {
 public:
  Flipper(const TriMesh& mesh, const TriAdjacency& adjacency, const FieldView& field,
          const RetriangulationContext& context, ScoredSides* scored)
      : vertices_(mesh.vertices),
        regions_(mesh.regions),
        input_triangle_(context.input_triangle),
        field_(field),
        weight_(context.weight),
        planar_(field.is_planar()),
        bounded_(planar_ && context.bound_flips),
        cos_max_warp_(std::cos(std::min(kMaxSurfaceWarpDeg, context.max_dihedral_deg) * std::numbers::pi / 180)),
        cos_candidate_warp_(
            context.max_dihedral_deg >= 180 ? -2.0 : std::cos(context.max_dihedral_deg * std::numbers::pi / 180)),
        triangles_(mesh.triangles),
        neighbor_(adjacency.neighbor),
        score_(mesh.triangles.size()),
        count_(mesh.vertices.size(), 0) {
    for (const TaggedEdge& e : mesh.tagged_edges) locked_.push_back(edge_key(e.v0, e.v1));
    if (!planar_) {
      for (const TaggedEdge& e :
           feature_edges(adjacency, triangle_normals(mesh, context.threads), context.max_dihedral_deg, context.threads))
        locked_.push_back(edge_key(e.v0, e.v1));
    }
    std::sort(locked_.begin(), locked_.end());
    for (const auto& tri : triangles_)
      for (Index v : tri) ++count_[v];
    if (scored != nullptr && planar_) {
      scored->allocate(triangles_.size());  // every entry written by score_all
      scored_ = scored;
    }
  }

  std::vector<std::array<Index, 3>>& triangles() { return triangles_; }
  // The slots whose triangle a flip replaced (ascending, once each; a slot flipped back to where it was too).
  std::vector<Index> flipped_slots() {
    std::sort(flipped_.begin(), flipped_.end());
    flipped_.erase(std::unique(flipped_.begin(), flipped_.end()), flipped_.end());
    return flipped_;
  }
  const std::vector<std::array<int32_t, 3>>& neighbors() const { return neighbor_; }
  size_t size() const { return triangles_.size(); }

  // Every side's score, each scored once from its pair's triangle first in the input's numbering, as
  // score_candidates forms it (so that the scores do not depend on the mesh's numbering, and score_candidates can
  // take them: ScoredSides); in the plane, many quads at a time.
  // Each score is written to both sides of its edge at once (by the one block that scores it).
  void score_all(int threads, bool in_lanes) {
    detail::for_each_block(size(), threads, [&](size_t, size_t begin, size_t end) {
      if (planar_ && in_lanes) return score_in_lanes(begin, end);
      for (size_t t = begin; t < end; ++t) {
        if (scored_ != nullptr) (*scored_)[t] = {kNotScored, kNotScored, kNotScored};  // none handed over
        for (unsigned sides = sides_scored_from(static_cast<Index>(t)); sides != 0; sides &= sides - 1) {
          const int s = std::countr_zero(sides);
          const int32_t m = neighbor_[t][s];
          set_score(static_cast<Index>(t), s, m, score_across(triangles_[t], s, static_cast<Index>(t), m));
        }
      }
    });
  }

  // The flip of side k of t, if it is allowed and gains more than kMinGain.
  std::optional<Flip> evaluate(Index t, int k, CornerTrial& trial) const {
    const int32_t m = neighbor_[t][k];
    const auto& T = triangles_[t];
    const Index a = T[k], b = T[(k + 1) % 3], c = T[(k + 2) % 3];
    if (is_locked(t, m, a, b)) return std::nullopt;
    const int j = side_of(neighbor_[m], static_cast<int32_t>(t));
    if (j < 0) return std::nullopt;
    const Index d = triangles_[m][(j + 2) % 3];
    if (d == c) return std::nullopt;
    const std::array<int32_t, 4> outer = {neighbor_[t][(k + 2) % 3], neighbor_[m][(j + 1) % 3],
                                          neighbor_[m][(j + 2) % 3], neighbor_[t][(k + 1) % 3]};
    for (int i = 0; i < 4; ++i)  // distinct (always so in the plane)
      for (int i2 = 0; i2 < i; ++i2)
        if (outer[i] != kNone && outer[i] == outer[i2]) return std::nullopt;
    // The new triangles, with sides (c, a), (a, d), (d, c) and (d, b), (b, c), (c, d).
    const std::array<Index, 3> new_t = {c, a, d}, new_m = {d, b, c};
    Flip f{0, t, k, {}};
    f.scores[0] = score_[t][k];  // the same quad, cut the other way
    // The quads across the four other sides, new_t's two and new_m's: scored where side_quads cannot show that the
    // quad scores at least `below` (no_gain_from), and then only if one of them scores less.
    std::array<bool, 4> scored{};
    const auto score_side = [&](int i) {
      f.scores[i + 1] = score_across(i < 2 ? new_t : new_m, i % 2, i < 2 ? t : static_cast<Index>(m), outer[i]);
      scored[i] = true;
    };
    if (bounded_) {
      // A boundary side has no quad across it, before or after; nor has a side that a quad of its new triangle
      // cannot make gain by its corner angle alone (corner_bounds).
      std::array<double, 4> below;
      for (int i = 0; i < 4; ++i)
        below[i] = outer[i] == kNone ? -kNoQuad
                                     : no_gain_from(i < 2 ? t : static_cast<Index>(m), static_cast<Index>(outer[i]));
      std::array<double, 4> corner;
      corner.fill(-kNoQuad);
      if (trial.worth_it()) {
        corner = corner_bounds(new_t, new_m);
        bool open = false;
        for (int i = 0; i < 4; ++i) open = open || corner[i] < below[i];
        ++trial.tried;
        if (!open) {
          ++trial.ended;
          return std::nullopt;
        }
      }
      const SideQuads sides = side_quads(new_t, new_m, t, static_cast<Index>(m), outer);
      bool may_gain = false;
      for (int i = 0; i < 4; ++i) {
        if (corner[i] >= below[i] || sides.bound[i] >= below[i]) continue;
        // in full, e_g known (a lane's bits are the scalar function's)
        const auto score = planar_quad_score(sides.quad[i], quad_sides(sides.quad[i]), sides.e_g[i], field_, weight_,
                                             static_cast<int32_t>(i < 2 ? t : static_cast<Index>(m)), outer[i]);
        f.scores[i + 1] = score ? score->score : kNoQuad;
        scored[i] = true;
        may_gain = may_gain || f.scores[i + 1] < below[i];
      }
      if (!may_gain) return std::nullopt;
    }
    if (!flippable(a, b, c, d)) return std::nullopt;
    for (int i = 0; i < 4; ++i)
      if (!scored[i]) score_side(i);
    double before = value(t) + value(static_cast<Index>(m)), after = 0;
    after += std::min({f.scores[0], f.scores[1], f.scores[2]});
    after += std::min({f.scores[0], f.scores[3], f.scores[4]});
    const std::array<Index, 4> facing = {t, static_cast<Index>(m), static_cast<Index>(m), t};
    for (int i = 0; i < 4; ++i) {
      if (outer[i] == kNone) continue;
      const auto o = static_cast<Index>(outer[i]);
      before += value(o);
      const int s = side_of(neighbor_[o], static_cast<int32_t>(facing[i]));
      double v = f.scores[i + 1];
      for (int s2 = 0; s2 < 3; ++s2)
        if (s2 != s) v = std::min(v, score_[o][s2]);
      after += v;
    }
    f.gain = before - after;
    if (!(f.gain > kMinGain)) return std::nullopt;
    return f;
  }

  // The triangles whose scores a flip reads and changes: t, its neighbour across the edge, and theirs.
  std::array<int32_t, 6> reach(const Flip& f) const {
    const auto m = static_cast<Index>(neighbor_[f.t][f.side]);
    const int j = side_of(neighbor_[m], static_cast<int32_t>(f.t));
    return {static_cast<int32_t>(f.t),        static_cast<int32_t>(m),   neighbor_[f.t][(f.side + 1) % 3],
            neighbor_[f.t][(f.side + 2) % 3], neighbor_[m][(j + 1) % 3], neighbor_[m][(j + 2) % 3]};
  }

  // Makes the flip unless its new edge exists already; false then.
  bool apply(const Flip& f) {
    const Index t = f.t;
    const int k = f.side;
    const auto m = static_cast<Index>(neighbor_[t][k]);
    const int j = side_of(neighbor_[m], static_cast<int32_t>(t));
    const auto T = triangles_[t], M = triangles_[m];
    const Index a = T[k], b = T[(k + 1) % 3], c = T[(k + 2) % 3], d = M[(j + 2) % 3];
    // A walk around c (or d) meets every edge it has only if its triangles form one fan.
    if (one_fan(t, c) ? edge_exists(t, c, d) : !one_fan(m, d) || edge_exists(m, d, c)) return false;
    const int32_t n_bc = neighbor_[t][(k + 1) % 3], n_ca = neighbor_[t][(k + 2) % 3];
    const int32_t n_ad = neighbor_[m][(j + 1) % 3], n_db = neighbor_[m][(j + 2) % 3];
    triangles_[t] = {c, a, d};  // sides (c, a), (a, d), (d, c)
    triangles_[m] = {d, b, c};  // sides (d, b), (b, c), (c, d)
    neighbor_[t] = {n_ca, n_ad, static_cast<int32_t>(m)};
    neighbor_[m] = {n_db, n_bc, static_cast<int32_t>(t)};
    score_[t] = {f.scores[1], f.scores[2], f.scores[0]};
    score_[m] = {f.scores[3], f.scores[4], f.scores[0]};
    repoint(n_ca, t, t, f.scores[1]);
    repoint(n_ad, m, t, f.scores[2]);
    repoint(n_db, m, m, f.scores[3]);
    repoint(n_bc, t, m, f.scores[4]);
    ++count_[c], ++count_[d], --count_[a], --count_[b];
    if (scored_ != nullptr) {  // their quads are new, or (across c–d) formed from other corners; repoint's too
      (*scored_)[t].fill(kNotScored);
      (*scored_)[m].fill(kNotScored);
    }
    flipped_.push_back(t);
    flipped_.push_back(m);
    return true;
  }

 private:
  // The sides of t whose quads score_all scores from t, as bits: where t comes first in the input's numbering, and
  // boundary sides. (Without branches: which it is, is as good as random in the mesh's spatial order.)
  unsigned sides_scored_from(Index t) const {
    unsigned sides = 0;
    for (int s = 0; s < 3; ++s) {
      const int32_t m = neighbor_[t][s];
      const Index other = m == kNone ? t : static_cast<Index>(m);
      const bool first = input_triangle_.empty() ? t < other : input_triangle_[t] < input_triangle_[other];
      sides |= static_cast<unsigned>((m == kNone) | first) << s;
    }
    return sides;
  }

  // The score of side s of t, and of the same side of its neighbour m across it.
  void set_score(Index t, int s, int32_t m, double score) {
    score_[t][s] = score;
    if (m != kNone) score_[m][side_of(neighbor_[m], static_cast<int32_t>(t))] = score;
  }

  // The best quad a triangle can form: the least of its sides' scores.
  double value(Index t) const { return std::min({score_[t][0], score_[t][1], score_[t][2]}); }

  // The quad of triangle `tri` (t's corners, now or after a flip) and t's neighbour m across side s, counter-clockwise
  // from tri's corner facing that side: (apex, from, other, to). Empty where no quad can form there.
  std::optional<std::array<Point3, 4>> quad_across(const std::array<Index, 3>& tri, int s, Index t, int32_t m) const {
    const Index from = tri[s], to = tri[(s + 1) % 3], apex = tri[(s + 2) % 3];
    if (is_locked(t, m, from, to)) return std::nullopt;
    Index other = triangles_[m][0];
    for (Index v : triangles_[m])
      if (v != from && v != to) other = v;
    return std::array<Point3, 4>{vertices_[apex], vertices_[from], vertices_[other], vertices_[to]};
  }

  // score_all's sides of triangles [begin, end) of a planar mesh: score_across's quads, scored by
  // score_planar_quads a chunk at a time (quad_score's planar branch, bit for bit).
  void score_in_lanes(size_t begin, size_t end) {
    std::vector<detail::PlanarCandidate> chunk;
    std::vector<std::pair<size_t, int>> side;  // (triangle, side) of each quad of the chunk
    chunk.reserve(detail::kMaxPlanarQuads);
    side.reserve(detail::kMaxPlanarQuads);
    const auto score_chunk = [&] {
      detail::score_planar_quads(chunk, field_, weight_);
      for (size_t i = 0; i < chunk.size(); ++i) {
        const auto& c = chunk[i];
        set_score(static_cast<Index>(side[i].first), side[i].second, c.t1,
                  c.is_candidate ? eq8_score(c.e_g, c.e_d, weight_) : kNoQuad);
        if (scored_ != nullptr) (*scored_)[side[i].first][side[i].second] = detail::scored_figures(c);
      }
      chunk.clear();
      side.clear();
    };
    for (size_t t = begin; t < end; ++t) {
      if (scored_ != nullptr) (*scored_)[t] = {kNotScored, kNotScored, kNotScored};  // score_chunk's where it scores
      for (unsigned sides = sides_scored_from(static_cast<Index>(t)); sides != 0; sides &= sides - 1) {
        const int s = std::countr_zero(sides);
        const int32_t m = neighbor_[t][s];
        const auto q = quad_across(triangles_[t], s, static_cast<Index>(t), m);
        if (!q) {
          set_score(static_cast<Index>(t), s, m, kNoQuad);
          continue;
        }
        chunk.push_back({{xy((*q)[0]), xy((*q)[1]), xy((*q)[2]), xy((*q)[3])}, static_cast<int32_t>(t), m});
        side.emplace_back(t, s);
        if (chunk.size() == detail::kMaxPlanarQuads) score_chunk();
      }
    }
    if (!chunk.empty()) score_chunk();
  }

  // Eq. 8's score of that quad (kNoQuad: none can form there).
  double score_across(const std::array<Index, 3>& tri, int s, Index t, int32_t m) const {
    const auto q = quad_across(tri, s, t, m);
    if (!q) return kNoQuad;
    const auto score = quad_score(*q, field_, weight_, static_cast<int32_t>(t), m, cos_candidate_warp_);
    return score ? score->score : kNoQuad;
  }

  // Lower bounds of side_quads' four scores, cheaper still, from the new triangles alone: the side quad across side s
  // of a new triangle (from, to, apex) has that triangle as its corner triangle at the apex, whose corner there is the
  // triangle's own, of angle θ; so eq. 6's R is at least |from − to| / (2 sin θ), and its r at most the circle
  // tangent to the side from the apex to `from` (or to `to`) and to the sides beside it, |apex − from| / (cot θ/2 +
  // cot φ/2) < |apex − from|·tan θ/2 (φ < π the quad's corner at `from`). Hence e_g ≥ 1 − √2·2(1 − cos θ)·min(|apex −
  // from|, |apex − to|) / |from − to|, less kCornerMargin for the rounding of this formula, which is not eq. 6's own
  // arithmetic (eq. 6's degenerate cases, where it skips a tangent circle, are quads with a corner of nearly 180°,
  // whose R and so e_g are then near 1). A flip of a rhombus's short diagonal makes 30-30-120° triangles, whose side
  // quads this shows are at least 0.62 irregular: most edges end here.
  std::array<double, 4> corner_bounds(const std::array<Index, 3>& new_t, const std::array<Index, 3>& new_m) const {
    std::array<double, 4> bound;
    for (int n = 0; n < 2; ++n) {
      const auto& tri = n == 0 ? new_t : new_m;
      Point2 p[3];
      for (int k = 0; k < 3; ++k) p[k] = xy(vertices_[tri[k]]);
      const double side[3] = {(p[1] - p[0]).norm(), (p[2] - p[1]).norm(), (p[0] - p[2]).norm()};  // side k: p_k p_k+1
      for (int s = 0; s < 2; ++s) {  // the quad across side s (p_s, p_s+1), apex p_s+2
        const int from = s, to = (s + 1) % 3, apex = (s + 2) % 3;
        const double to_apex = side[to], apex_from = side[apex];  // |p_to − p_apex|, |p_apex − p_from|
        const double cos_apex = (p[from] - p[apex]).dot(p[to] - p[apex]) / (to_apex * apex_from);
        const double e_g = 1 - 2 * std::numbers::sqrt2 * (1 - cos_apex) * std::min(to_apex, apex_from) / side[from];
        bound[2 * n + s] = std::isfinite(e_g) ? (1 - weight_) * e_g - kCornerMargin : -kNoQuad;
      }
    }
    return bound;
  }

  // A flip's four side quads (planar only; evaluate's order: new_t's two sides, then new_m's) and a lower bound of
  // score_across's value of each: kNoQuad where no quad forms, else (1 − a) times its eq. 6 irregularity, all four
  // computed at once on vector lanes with the scalar function's bits (four_irregularities), less kBoundMargin. Eq. 8
  // adds a·e_d ≥ 0 to that product, and rounding is monotone, so the bound holds in floating point too (the margin
  // covers a compiler that fuses eq. 8's multiply-add). flip_test.cpp checks that it never skips a flip the full
  // evaluation makes.
  struct SideQuads {
    std::array<Quad, 4> quad{};
    std::array<double, 4> e_g{}, bound{};
  };
  SideQuads side_quads(const std::array<Index, 3>& new_t, const std::array<Index, 3>& new_m, Index t, Index m,
                       const std::array<int32_t, 4>& outer) const {
    SideQuads sides;
    std::array<bool, 4> formed{};
    int any = -1;
    for (int i = 0; i < 4; ++i) {
      if (outer[i] == kNone) continue;
      const auto q3 = quad_across(i < 2 ? new_t : new_m, i % 2, i < 2 ? t : m, outer[i]);
      if (!q3) continue;
      for (int k = 0; k < 4; ++k) sides.quad[i][k] = xy((*q3)[k]);
      formed[i] = true;
      any = i;
    }
    sides.bound.fill(kNoQuad);
    if (any < 0) return sides;
    for (int i = 0; i < 4; ++i)
      if (!formed[i]) sides.quad[i] = sides.quad[any];  // a lane of its own, never read
    sides.e_g = detail::four_irregularities(sides.quad);
    for (int i = 0; i < 4; ++i)
      if (formed[i]) sides.bound[i] = (1 - weight_) * sides.e_g[i] - kBoundMargin;
    return sides;
  }

  // A flip gains only if one of the four quads across its sides scores below the value of the triangle on either side
  // of it: the new triangle's old one (t or m, whose quad across the flipped edge the new one keeps) or the outer one.
  // Where none does, each of the six values after it is at least what it was, and so is their sum (rounded as
  // evaluate rounds it).
  double no_gain_from(Index old_triangle, Index outer) const { return std::max(value(old_triangle), value(outer)); }

  bool is_locked(Index t, int32_t m, Index a, Index b) const {
    if (m == kNone) return true;
    if (!regions_.empty() && regions_[t] != regions_[m]) return true;
    return std::binary_search(locked_.begin(), locked_.end(), edge_key(a, b));
  }

  // Whether the quad (c, a, d, b) of t = (a, b, c) and its neighbour (b, a, d) may be cut along c–d instead: strictly
  // convex for sure (the four corner triangles turn left beyond doubt), its new triangles' every corner sine at least
  // kMinSine; on a surface, read in its best-fit plane, nearly flat, and the new triangles facing the old ones' way.
  bool flippable(Index a, Index b, Index c, Index d) const {
    const std::array<Point3, 4> q3 = {vertices_[c], vertices_[a], vertices_[d], vertices_[b]};
    Quad q;
    if (planar_) {
      for (int i = 0; i < 4; ++i) q[i] = xy(q3[i]);
    } else {
      if (warp_exceeds(q3, cos_max_warp_)) return false;
      q = in_frame(quad_frame(q3), q3);
    }
    for (int i = 0; i < 4; ++i)
      if (detail::orient2d(q[i], q[(i + 1) % 4], q[(i + 2) % 4]) <= 0) return false;
    // New triangles (c, a, d) = (q0, q1, q2) and (d, b, c) = (q2, q3, q0).
    for (int base : {0, 2}) {
      const Point2 &u = q[base], &v = q[base + 1], &w = q[(base + 2) % 4];
      const Point2 corner[3] = {u, v, w};
      for (int i = 0; i < 3; ++i) {
        const Point2 next = corner[(i + 1) % 3] - corner[i], prev = corner[(i + 2) % 3] - corner[i];
        if (!(cross(next, prev) >= kMinSine * next.norm() * prev.norm())) return false;
      }
    }
    if (!planar_) {
      const Point3 n_old = triangle_normal(q3[1], q3[3], q3[0]) + triangle_normal(q3[3], q3[1], q3[2]);
      if (!(triangle_normal(q3[0], q3[1], q3[2]).dot(n_old) > 0) ||
          !(triangle_normal(q3[2], q3[3], q3[0]).dot(n_old) > 0))
        return false;
    }
    return true;
  }

  // Whether v's triangles form one fan, joined across shared sides (what the walks of edge_exists see); t holds v.
  // Validation does not ask it of a planar mesh: an input that overlaps itself away from its shared edges can join
  // two fans at one vertex. A flip keeps it (its new edge is new, so each corner's fan stays one), so it is asked
  // only of the corners of the flips made, when they are made.
  bool one_fan(Index t, Index v) const { return fan_size(static_cast<int32_t>(t), v) == count_[v]; }

  // How many triangles a walk around v from t (which holds v) visits, both ways.
  size_t fan_size(int32_t t, Index v) const {
    size_t visited = 1;
    for (int direction = 0; direction < 2; ++direction) {
      int32_t at = t;
      for (size_t steps = 0; steps < triangles_.size(); ++steps) {
        const auto& tri = triangles_[at];
        const int i = tri[0] == v ? 0 : tri[1] == v ? 1 : 2;
        at = neighbor_[at][direction == 0 ? (i + 2) % 3 : i];
        if (at == kNone) break;
        if (at == t) return visited;  // all the way round: a closed fan
        ++visited;
      }
    }
    return visited;
  }

  // Whether edge c–d exists: a walk around c's triangles from t (which holds c) both ways.
  bool edge_exists(Index t, Index c, Index d) const {
    for (int direction = 0; direction < 2; ++direction) {
      int32_t at = static_cast<int32_t>(t);
      for (size_t steps = 0; at != kNone && steps < triangles_.size(); ++steps) {
        const auto& tri = triangles_[at];
        int i = 0;
        while (tri[i] != c) ++i;
        if (tri[(i + 1) % 3] == d || tri[(i + 2) % 3] == d) return true;
        // Counter-clockwise about c: across side (i + 2) = (prev, c); clockwise: across side i = (c, next).
        at = neighbor_[at][direction == 0 ? (i + 2) % 3 : i];
        if (at == static_cast<int32_t>(t)) return false;  // all the way round
      }
    }
    return false;
  }

  // Neighbour `neighbour` of `from` now faces `to` across that side, whose quad (a new one) scores `score`.
  void repoint(int32_t neighbour, Index from, Index to, double score) {
    if (neighbour == kNone) return;
    const int s = side_of(neighbor_[neighbour], static_cast<int32_t>(from));
    neighbor_[neighbour][s] = static_cast<int32_t>(to);
    score_[neighbour][s] = score;
    if (scored_ != nullptr) (*scored_)[neighbour][s] = kNotScored;
  }

  const std::vector<Point3>& vertices_;
  const std::vector<int32_t>& regions_;
  const std::span<const Index> input_triangle_;  // empty: the mesh is numbered as the input
  const FieldView& field_;
  const double weight_;
  const bool planar_;
  const bool bounded_;                           // side_quads first (planar only)
  const double cos_max_warp_;                    // a flip's quad folds less than this
  const double cos_candidate_warp_;              // a quad folding more is no candidate (score_candidates' max_warp_deg)
  std::vector<std::array<Index, 3>> triangles_;  // a copy: the field may be a view of the input's triangles
  std::vector<std::array<int32_t, 3>> neighbor_;
  std::vector<std::array<double, 3>> score_;  // of the quad across each side
  std::vector<uint32_t> count_;               // per vertex: how many triangles it has
  std::vector<Index> flipped_;                // t and m of every flip made
  std::vector<uint64_t> locked_;              // sorted edge keys never flipped
  ScoredSides* scored_ = nullptr;             // planar, if asked: the first scores' figures, as long as they hold
};

}  // namespace

Status flip_toward_field(TriMesh& mesh, TriAdjacency& adjacency, const FieldView& field,
                         const RetriangulationContext& context, RetriangulationStats& stats, ScoredSides* scored) {
  stats.edges_flipped = 0;
  const RunControl no_control;
  const RunControl& control = context.control != nullptr ? *context.control : no_control;
  const auto cancelled = [&] { return control.cancelled && control.cancelled(); };
  const size_t n = mesh.triangles.size();
  if (scored != nullptr) *scored = {};
  Flipper flipper(mesh, adjacency, field, context, scored);
  flipper.score_all(context.threads, context.score_in_lanes);
  // Scored in a pass: every edge in the first; then the edges of the triangles in `dirty` (listed, ascending, in
  // dirty_list), each once, from its triangle numbered lower (Flip's t).
  std::vector<uint8_t> dirty(n, 1);
  std::vector<Index> dirty_list;
  std::vector<uint32_t> taken(n, 0);  // the pass that last flipped a triangle (+1)
  std::vector<std::vector<Flip>> per_block(detail::block_count(n));
  std::vector<Flip> flips;
  const auto& neighbor = flipper.neighbors();
  const auto evaluate_sides = [&](Index t, std::vector<Flip>& out, CornerTrial& trial) {
    for (int k = 0; k < 3; ++k) {
      const int32_t m = neighbor[t][k];
      if (m == kNone || (dirty[m] && static_cast<Index>(m) < t)) continue;  // a boundary side, or m's to score
      const auto lower = std::min(t, static_cast<Index>(m));
      const int side = lower == t ? k : side_of(neighbor[m], static_cast<int32_t>(t));
      if (const auto f = flipper.evaluate(lower, side, trial)) out.push_back(*f);
    }
  };
  for (size_t pass = 0; pass < kMaxPasses; ++pass) {
    if (cancelled()) return Status::cancelled("cancelled while flipping edges");
    std::atomic<bool> stop{false};
    const size_t count = pass == 0 ? n : dirty_list.size();
    detail::for_each_block(count, context.threads, [&](size_t block, size_t begin, size_t end) {
      auto& local = per_block[block];
      local.clear();
      if (stop.load(std::memory_order_relaxed)) return;
      if (cancelled()) {
        stop = true;
        return;
      }
      CornerTrial trial;
      for (size_t i = begin; i < end; ++i)
        evaluate_sides(pass == 0 ? static_cast<Index>(i) : dirty_list[i], local, trial);
    });
    if (stop) return Status::cancelled("cancelled while flipping edges");
    flips.clear();
    for (size_t block = 0; block < detail::block_count(count); ++block)
      flips.insert(flips.end(), per_block[block].begin(), per_block[block].end());
    if (flips.empty()) break;
    std::sort(flips.begin(), flips.end(), [](const Flip& x, const Flip& y) {
      if (x.gain != y.gain) return x.gain > y.gain;
      return x.t != y.t ? x.t < y.t : x.side < y.side;
    });
    if (pass == 0) {
      std::fill(dirty.begin(), dirty.end(), 0);
    } else {
      for (Index t : dirty_list) dirty[t] = 0;
    }
    dirty_list.clear();
    const auto mark_dirty = [&](int32_t x) {
      if (x == kNone || dirty[x]) return;
      dirty[x] = 1;
      dirty_list.push_back(static_cast<Index>(x));
    };
    const auto stamp = static_cast<uint32_t>(pass + 1);
    size_t made = 0;
    for (const Flip& f : flips) {
      // Its triangles as they were when it was scored, unless a flip of this pass changed one of them.
      if (taken[f.t] == stamp || taken[neighbor[f.t][f.side]] == stamp) continue;
      const auto reach = flipper.reach(f);
      // A better flip changed one of the triangles this one reads (and so its gain).
      if (std::any_of(reach.begin(), reach.end(), [&](int32_t x) { return x != kNone && taken[x] == stamp; })) continue;
      for (const int32_t x : reach)
        if (x != kNone) taken[x] = stamp;
      if (!flipper.apply(f)) continue;
      for (const int32_t x : reach) {  // the edges whose gain it changed: those of these triangles and their neighbours
        if (x == kNone) continue;
        mark_dirty(x);
        for (const int32_t y : neighbor[x]) mark_dirty(y);
      }
      ++made;
    }
    std::sort(dirty_list.begin(), dirty_list.end());
    stats.edges_flipped += made;
    if (made == 0) break;
  }
  // The slots whose triangle changed, then the mesh and its adjacency (what build_adjacency gives).
  std::vector<Index> changed = flipper.flipped_slots();
  std::erase_if(changed, [&](Index t) { return flipper.triangles()[t] == mesh.triangles[t]; });
  mesh.triangles = std::move(flipper.triangles());
  if (!changed.empty()) adjacency = patch_adjacency(mesh, std::move(adjacency), changed, context.threads);
  return Status::ok();
}

}  // namespace quadify
