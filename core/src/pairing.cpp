#include "quadify/pairing.hpp"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <numbers>
#include <type_traits>
#include <utility>

#include "parallel.hpp"
#include "planar_scoring.hpp"
#include "prefetch.hpp"
#include "quadify/pairing_strategy.hpp"
#include "radix_sort.hpp"
#include "release.hpp"
#include "surface_scoring.hpp"

namespace quadify {
namespace {

// Per edge, whether pairing must keep it (a tagged edge); empty where no edge is tagged.
std::vector<uint8_t> locked_edges(const TriMesh& mesh, const TriAdjacency& adjacency) {
  if (mesh.tagged_edges.empty()) return {};
  std::vector<uint8_t> locked(adjacency.topology.edges.size(), 0);
  for (const auto& te : mesh.tagged_edges) {
    const int32_t e = find_edge(adjacency.topology, te.v0, te.v1);
    if (e != kNone) locked[static_cast<size_t>(e)] = 1;
  }
  return locked;
}

// Eq. 8 rounded to kSurfaceScoreQuantum, so that a surface's ties stay ties under rigid motions (pairing.hpp).
double surface_score(double e_g, double e_d, double weight) {
  return std::round(eq8_score(e_g, e_d, weight) / kSurfaceScoreQuantum) * kSurfaceScoreQuantum;
}

}  // namespace

std::optional<QuadScore> quad_score(const std::array<Point3, 4>& q3, const FieldView& field, double weight, int32_t t0,
                                    int32_t t1, double cos_max_warp) {
  if (field.is_planar()) {
    const Quad q = {xy(q3[0]), xy(q3[1]), xy(q3[2]), xy(q3[3])};
    const QuadSidesOf<Point2> sides = quad_sides(q);  // eqs. 6 and 7 read the same sides and lengths
    return planar_quad_score(q, sides, geometric_irregularity(q, sides), field, weight, t0, t1);
  }
  // One quad's steps, one after the other (score_candidates takes them for many quads at once, with the same bits).
  const QuadSplits splits = quad_splits(q3);
  if (warp_exceeds(splits, cos_max_warp)) return std::nullopt;  // the other diagonal's split folds more than a feature
  const SurfaceQuad q = surface_quad(q3, splits);
  const double e_g = geometric_irregularity(q.in_plane);
  if (e_g >= 1.0 && !is_strictly_convex(q.in_plane)) return std::nullopt;
  const double e_d = weight > 0 ? directionality_error(q, field, t0, t1) : 0.0;
  return QuadScore{surface_score(e_g, e_d, weight), e_g, e_d};
}

std::optional<QuadScore> planar_quad_score(const Quad& q, const QuadSidesOf<Point2>& sides, double e_g,
                                           const FieldView& field, double weight, int32_t t0, int32_t t1) {
  if (e_g >= 1.0 && !is_strictly_convex(q)) return std::nullopt;  // a non-convex quad is never formed
  const double e_d = weight > 0 ? directionality_error(sides, field.in_plane(q, t0, t1)) : 0.0;
  return QuadScore{eq8_score(e_g, e_d, weight), e_g, e_d};
}

bool score_candidates(const TriMesh& mesh, const TriAdjacency& adjacency, const FieldView& field, double weight,
                      std::vector<Candidate>& out, const RunControl& control, int threads, double max_warp_deg,
                      std::span<const Index> input_triangle, std::vector<QuadFigures>* figures,
                      const ScoredSides* scored, std::span<const uint8_t> touching) {
  const auto id = [&](int32_t t) { return input_triangle.empty() ? static_cast<Index>(t) : input_triangle[t]; };
  const auto locked = locked_edges(mesh, adjacency);
  const bool has_regions = !mesh.regions.empty();
  const double cos_max_warp = max_warp_deg >= 180 ? -2.0 : std::cos(max_warp_deg * std::numbers::pi / 180);
  const size_t n = mesh.triangles.size();
  if (scored != nullptr && scored->size() != n) scored = nullptr;  // not of this mesh: everything scored here
  if (figures) {  // every interior edge is written below (by its first triangle); a boundary edge never read
    figures->clear();
    figures->resize(adjacency.topology.edges.size());
  }
  constexpr QuadFigures kNoCandidate = {std::numeric_limits<double>::quiet_NaN(), 0.0};
  std::vector<std::vector<Candidate>> per_block(detail::block_count(n));
  std::atomic<bool> stop{false};
  std::atomic<size_t> blocks_done{0};
  const detail::BlockControl block_control(control);
  detail::for_each_block(n, threads, [&](size_t block, size_t begin, size_t end) {
    if (stop.load(std::memory_order_relaxed)) return;
    if (!block_control.keep_going(Stage::kScoring, blocks_done.load(), per_block.size())) {
      stop = true;
      return;
    }
    std::vector<Candidate>& local = per_block[block];
    local.reserve((end - begin) * 3 / 2 + 4);
    // Candidates are scored a few dozen at a time (score_planar_quads, score_surface_quads), in order, with their
    // edges; up to 2 more than the chunk: a triangle's candidates are scored together.
    constexpr size_t kChunk = 48;
    static_assert(kChunk + 2 <= detail::kMaxSurfaceQuads && kChunk + 2 <= detail::kMaxPlanarQuads);
    std::vector<detail::SurfaceCandidate> surface;
    std::vector<detail::PlanarCandidate> planar;
    // The chunk's quads in order, those of `scored` among them: each one's edge, and where its figures are.
    struct Pending {
      size_t edge;
      int32_t t0, t1;
      int scored_at;      // its index in planar or surface; -1: taken from `scored`
      QuadFigures taken;  // e_g +inf: no candidate
    };
    std::vector<Pending> pending;
    const auto score_chunk = [&](auto planar_mesh) {
      constexpr bool kPlanar = decltype(planar_mesh)::value;
      const auto& chunk = [&]() -> const auto& {
        if constexpr (kPlanar) {
          detail::score_planar_quads(planar, field, weight);
          return planar;
        } else {
          detail::score_surface_quads(surface, field, weight, cos_max_warp);
          return surface;
        }
      }
      ();
      for (const Pending& p : pending) {
        bool is_candidate;
        QuadFigures figure;
        if (p.scored_at < 0) {  // taken: e_g +inf marks no candidate
          is_candidate = p.taken.e_g != std::numeric_limits<double>::infinity();
          figure = is_candidate ? p.taken : kNoCandidate;
        } else {
          const auto& c = chunk[static_cast<size_t>(p.scored_at)];
          is_candidate = c.is_candidate;
          figure = is_candidate ? QuadFigures{c.e_g, c.e_d} : kNoCandidate;
        }
        if (is_candidate) {
          const double score =
              kPlanar ? eq8_score(figure.e_g, figure.e_d, weight) : surface_score(figure.e_g, figure.e_d, weight);
          local.push_back({score, static_cast<Index>(p.t0), static_cast<Index>(p.t1)});
        }
        if (figures) (*figures)[p.edge] = figure;
      }
      planar.clear();
      surface.clear();
      pending.clear();
    };
    if (field.is_planar()) {
      planar.reserve(kChunk + 3);
    } else {
      surface.reserve(kChunk + 3);
    }
    pending.reserve(kChunk + 3);
    // One loop per kind of mesh, each with its own chunk.
    const auto score_triangles = [&](auto planar_mesh) {
      constexpr bool kPlanar = decltype(planar_mesh)::value;
      for (size_t t = begin; t < end; ++t) {
        // The sides across which t scores a candidate (a neighbour, t first in the input's numbering), by the
        // neighbour's input id: t's candidates in (t0, t1) order, which sort_candidates keeps among equal scores.
        std::array<std::pair<Index, int>, 3> sides;  // (id of the neighbour, side)
        int count = 0;
        for (int k = 0; k < 3; ++k) {
          const int32_t nb = adjacency.neighbor[t][k];
          if (nb != kNone && id(nb) > id(static_cast<int32_t>(t)) &&
              (touching.empty() || touching[t] || touching[static_cast<size_t>(nb)]))
            sides[count++] = {id(nb), k};
        }
        if (count > 1 && sides[1].first < sides[0].first) std::swap(sides[0], sides[1]);
        if (count > 2 && sides[2].first < sides[1].first) {
          std::swap(sides[1], sides[2]);
          if (sides[1].first < sides[0].first) std::swap(sides[0], sides[1]);
        }
        for (int i = 0; i < count; ++i) {
          const int k = sides[i].second;
          const int32_t nb = adjacency.neighbor[t][k];
          const auto edge = [&] { return static_cast<size_t>(adjacency.topology.edge_of(t, k)); };
          if ((!locked.empty() && locked[edge()]) || (has_regions && mesh.regions[t] != mesh.regions[nb])) {
            if (figures) (*figures)[edge()] = kNoCandidate;
            continue;
          }
          Pending p{figures ? edge() : 0, static_cast<int32_t>(t), nb, -1, kNotScored};
          if (kPlanar && scored != nullptr) p.taken = (*scored)[t][k];
          if (std::isnan(p.taken.e_g)) {  // not scored before: scored here
            const auto idx = quad_of(mesh, static_cast<Index>(t), k, static_cast<Index>(nb));
            const auto corners = corners3(mesh.vertices, idx);
            if constexpr (kPlanar) {
              p.scored_at = static_cast<int>(planar.size());
              planar.push_back(
                  {{xy(corners[0]), xy(corners[1]), xy(corners[2]), xy(corners[3])}, static_cast<int32_t>(t), nb});
            } else {
              p.scored_at = static_cast<int>(surface.size());
              surface.emplace_back(corners, static_cast<int32_t>(t), nb);
            }
          }
          pending.push_back(p);
        }
        if (pending.size() >= kChunk || (t + 1 == end && !pending.empty())) score_chunk(planar_mesh);
      }
    };
    if (field.is_planar()) {
      score_triangles(std::true_type{});
    } else {
      score_triangles(std::false_type{});
    }
    ++blocks_done;
  });
  if (stop) return false;
  size_t total = 0;
  for (const auto& b : per_block) total += b.size();
  out.clear();
  out.reserve(total);
  for (auto& b : per_block) {
    out.insert(out.end(), b.begin(), b.end());
    detail::release(b);
  }
  return true;
}

namespace {

// The radix sort's key: the score's bits, ordered as the scores are (negative ones flipped). A lambda, so that the
// sort inlines it (a function pointer would be called for every item and pass).
constexpr auto score_key = [](const Candidate& c) {
  const uint64_t bits = std::bit_cast<uint64_t>(c.score);
  return (bits >> 63) ? ~bits : bits | (uint64_t{1} << 63);
};

// Candidates sorted by score, each run of equal scores put in (input id of t0, of t1) order. A run's candidates of one
// triangle t0 are already in their t1 order (score_candidates' order, kept by the stable sort), so a stable sort of
// the run on the input id of t0 alone gives it: std::stable_sort for short runs, the radix sort for long ones (a grid's
// equal quads). Runs are found in fixed blocks (each run by the block it starts in), then sorted each on its own.
void order_ties_by_input(std::vector<Candidate>& sorted, std::span<const Index> input_triangle, int threads) {
  const size_t n = sorted.size();
  std::vector<std::vector<std::array<size_t, 2>>> runs(detail::block_count(n));
  detail::for_each_block(n, threads, [&](size_t b, size_t begin, size_t end) {
    size_t i = begin;
    while (i > 0 && i < end && score_key(sorted[i]) == score_key(sorted[i - 1])) ++i;  // the block before's run
    while (i < end) {
      const uint64_t key = score_key(sorted[i]);
      size_t j = i + 1;
      while (j < n && score_key(sorted[j]) == key) ++j;
      if (j - i > 1) runs[b].push_back({i, j});
      i = j;
    }
  });
  const auto input_t0 = [&](const Candidate& c) { return uint64_t{input_triangle[c.t0]}; };
  constexpr size_t kLongRun = size_t{1} << 12;
  std::vector<std::array<size_t, 2>> short_runs;
  std::vector<Candidate> run;
  for (const auto& block : runs) {
    for (const auto& [begin, end] : block) {
      if (end - begin < kLongRun) {
        short_runs.push_back({begin, end});
        continue;
      }
      run.assign(sorted.begin() + static_cast<std::ptrdiff_t>(begin),
                 sorted.begin() + static_cast<std::ptrdiff_t>(end));
      detail::stable_radix_sort(run, input_t0, 32, threads);
      std::copy(run.begin(), run.end(), sorted.begin() + static_cast<std::ptrdiff_t>(begin));
    }
  }
  detail::for_each_block(
      short_runs.size(), threads,
      [&](size_t, size_t begin, size_t end) {
        for (size_t r = begin; r < end; ++r) {
          std::stable_sort(sorted.begin() + static_cast<std::ptrdiff_t>(short_runs[r][0]),
                           sorted.begin() + static_cast<std::ptrdiff_t>(short_runs[r][1]),
                           [&](const Candidate& x, const Candidate& y) { return input_t0(x) < input_t0(y); });
        }
      },
      256);
}

}  // namespace

void sort_candidates(std::vector<Candidate>& candidates, int threads, std::span<const Index> input_triangle) {
  // On the score's order-preserving bit pattern; stability keeps the (t0, t1) order among equal scores.
  detail::stable_radix_sort(candidates, score_key, 64, threads);
  if (!input_triangle.empty()) order_ties_by_input(candidates, input_triangle, threads);
}

Pairing pair_greedy(size_t triangle_count, const std::vector<Candidate>& sorted) {
  Pairing pairing;
  pairing.mate.assign(triangle_count, kNone);
  for (size_t i = 0; i < sorted.size(); ++i) {         // Figure 6: both triangles must still be unpaired
    if (i + detail::kPrefetchAhead < sorted.size()) {  // in score order, the triangles are reached out of order
      detail::prefetch(&pairing.mate[sorted[i + detail::kPrefetchAhead].t0]);
      detail::prefetch(&pairing.mate[sorted[i + detail::kPrefetchAhead].t1]);
    }
    // Both unpaired: both mates kNone (−1), the one pattern whose AND is −1. Written without a branch (whether a
    // candidate is taken is a coin toss to a branch predictor); an unchanged mate is written back as it was.
    const Candidate& c = sorted[i];
    const int32_t m0 = pairing.mate[c.t0], m1 = pairing.mate[c.t1];
    const bool take = (m0 & m1) == kNone;
    pairing.mate[c.t0] = take ? static_cast<int32_t>(c.t1) : m0;
    pairing.mate[c.t1] = take ? static_cast<int32_t>(c.t0) : m1;
    pairing.pairs += take;
  }
  return pairing;
}

PairingResult greedy_strategy(const PairingInput& input) {
  return {pair_greedy(input.mesh.triangles.size(), input.sorted), true};  // only candidates, by construction
}

QuadMesh assemble(const TriMesh& mesh, const TriAdjacency& adjacency, const Pairing& pairing,
                  std::span<const Index> input_triangle, int threads) {
  const auto id = [&](int32_t t) { return input_triangle.empty() ? static_cast<Index>(t) : input_triangle[t]; };
  const size_t n = mesh.triangles.size();
  // Triangle t makes a quad (it is its pair's first in the input's numbering), a leftover, or nothing.
  const auto makes_quad = [&](size_t t) {
    const int32_t m = pairing.mate[t];
    return m != kNone && id(static_cast<int32_t>(t)) < id(m);
  };
  // Where each fixed block of triangles writes its quads and leftovers: as a serial pass would place them.
  std::vector<std::array<size_t, 2>> start(detail::block_count(n) + 1, {0, 0});
  detail::for_each_block(n, threads, [&](size_t b, size_t begin, size_t end) {
    size_t quads = 0, leftovers = 0;
    for (size_t t = begin; t < end; ++t) {
      quads += makes_quad(t);
      leftovers += pairing.mate[t] == kNone;
    }
    start[b + 1] = {quads, leftovers};
  });
  for (size_t b = 1; b < start.size(); ++b) start[b] = {start[b][0] + start[b - 1][0], start[b][1] + start[b - 1][1]};

  QuadMesh out;
  out.vertices = mesh.vertices;
  out.tagged_edges = mesh.tagged_edges;
  const bool has_regions = !mesh.regions.empty();
  const auto [nq, nt] = start.back();
  out.quads.resize(nq);
  out.quad_sources.resize(nq);
  out.triangles.resize(nt);
  out.triangle_sources.resize(nt);
  if (has_regions) {
    out.quad_regions.resize(nq);
    out.triangle_regions.resize(nt);
  }
  detail::for_each_block(n, threads, [&](size_t b, size_t begin, size_t end) {
    auto [q, r] = start[b];
    for (size_t t = begin; t < end; ++t) {
      const int32_t m = pairing.mate[t];
      if (m == kNone) {
        out.triangles[r] = mesh.triangles[t];
        out.triangle_sources[r] = static_cast<int32_t>(t);
        if (has_regions) out.triangle_regions[r] = mesh.regions[t];
        ++r;
      } else if (makes_quad(t)) {
        int side = 0;
        while (side < 3 && adjacency.neighbor[t][side] != m) ++side;
        out.quads[q] = quad_of(mesh, static_cast<Index>(t), side, static_cast<Index>(m));
        out.quad_sources[q] = {static_cast<int32_t>(t), m};
        if (has_regions) out.quad_regions[q] = mesh.regions[t];
        ++q;
      }
    }
  });
  return out;
}

std::vector<QuadFigures> quad_figures(const QuadMesh& assembled, const TriAdjacency& adjacency,
                                      const std::vector<QuadFigures>& by_edge, int threads) {
  std::vector<QuadFigures> out(assembled.quads.size());
  detail::for_each_block(out.size(), threads, [&](size_t, size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i) {
      const auto [t, m] = assembled.quad_sources[i];  // t: the triangle the quad was formed (and scored) from
      int side = 0;
      while (side < 3 && adjacency.neighbor[t][side] != m) ++side;  // assemble's side
      out[i] = side < 3 ? by_edge[static_cast<size_t>(adjacency.topology.edge_of(static_cast<size_t>(t), side))]
                        : QuadFigures{std::numeric_limits<double>::quiet_NaN(), 0.0};
    }
  });
  return out;
}

}  // namespace quadify
