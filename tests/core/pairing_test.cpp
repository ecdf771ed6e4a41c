#include "quadify/pairing.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <set>
#include <string>
#include <tuple>

#include "fixtures.hpp"
#include "quadify/field/field_options.hpp"
#include "quadify/metrics.hpp"
#include "quadify/surface.hpp"
#include "quadify/validation.hpp"
#include "surface_meshes.hpp"

namespace quadify {
namespace {

struct Paired {
  TriMesh mesh;
  TriAdjacency adjacency;
  std::vector<Candidate> candidates;
  Pairing pairing;
  QuadMesh quads;
};

Paired pair(TriMesh mesh, const DirectionField& field, double weight) {
  Paired p;
  MeshCheck check = validate_and_orient(mesh);
  EXPECT_TRUE(check.status.is_ok()) << check.status.message();
  p.mesh = std::move(mesh);
  p.adjacency = std::move(check.adjacency);
  EXPECT_TRUE(score_candidates(p.mesh, p.adjacency, field, weight, p.candidates));
  sort_candidates(p.candidates);
  p.pairing = pair_greedy(p.mesh.triangles.size(), p.candidates);
  p.quads = assemble(p.mesh, p.adjacency, p.pairing);
  return p;
}

// In structured_grid every square is cut along its diagonal: triangles 2k and 2k + 1 share it.
bool shares_diagonal(const std::array<int32_t, 2>& source) { return source[0] / 2 == source[1] / 2; }

// QuadMesh's promise, which lets a reader of an output file recover the triangles of every quad: the two source
// triangles are (q0, q1, q3) and (q1, q2, q3), so q1–q3 is the side they shared.
TEST(Pairing, AQuadsSourceTrianglesShareItsDiagonalFromCornerOneToThree) {
  for (const auto& [name, mesh] : testing::irregular_meshes()) {
    const Paired p = pair(mesh, testing::uniform_field(30), 0.5);
    ASSERT_FALSE(p.quads.quads.empty()) << name;
    for (size_t i = 0; i < p.quads.quads.size(); ++i) {
      const auto& q = p.quads.quads[i];
      const std::set<std::set<Index>> halves = {{q[0], q[1], q[3]}, {q[1], q[2], q[3]}};
      std::set<std::set<Index>> sources;
      for (const int32_t t : p.quads.quad_sources[i]) {
        const auto& tri = p.mesh.triangles[static_cast<size_t>(t)];
        sources.insert({tri[0], tri[1], tri[2]});
      }
      EXPECT_EQ(halves, sources) << name << " quad " << i;
    }
  }
}

TEST(Pairing, StructuredGridWithAxisFieldPairsIntoTheSquares) {
  for (double degrees : {0.0, 90.0}) {
    for (double weight : {0.0, 0.5, 1.0}) {
      const Paired p = pair(testing::structured_grid(9, 6), testing::uniform_field(degrees), weight);
      EXPECT_TRUE(p.quads.triangles.empty()) << degrees << "° a=" << weight;
      ASSERT_EQ(p.quads.quads.size(), 54u);
      for (const auto& source : p.quads.quad_sources) EXPECT_TRUE(shares_diagonal(source));
      const Metrics m = compute_metrics(p.quads, testing::uniform_field(degrees));
      EXPECT_NEAR(m.mean_e_d, 0.0, 1e-12);
      EXPECT_NEAR(m.mean_e_g, 0.0, 1e-12);
    }
  }
}

TEST(Pairing, FortyFiveDegreeFieldAtWeightOneChoosesTheOtherDiagonal) {
  // At 45° a square scores e_d = 1 and the parallelogram across a leg scores 1/2 (quality_test works both
  // out by hand). With a = 1 every parallelogram candidate is taken before any square: a square can only
  // pair up at the end, from two triangles whose leg neighbours are all taken. With a = 0 all are squares.
  const Paired shape = pair(testing::structured_grid(8, 8), testing::uniform_field(45), 0.0);
  for (const auto& source : shape.quads.quad_sources) EXPECT_TRUE(shares_diagonal(source));

  const Paired p = pair(testing::structured_grid(8, 8), testing::uniform_field(45), 1.0);
  size_t across_legs = 0;
  for (size_t q = 0; q < p.quads.quads.size(); ++q) {
    const auto& source = p.quads.quad_sources[q];
    if (!shares_diagonal(source)) {
      ++across_legs;
      continue;
    }
    for (int32_t t : source) {
      for (int32_t nb : p.adjacency.neighbor[t]) {
        const bool leg_neighbour = nb != kNone && nb / 2 != t / 2;
        EXPECT_TRUE(!leg_neighbour || p.pairing.mate[nb] != kNone);  // it was taken by another pair
      }
    }
  }
  EXPECT_GE(across_legs, 9 * p.quads.quads.size() / 10);
  const Metrics m = compute_metrics(p.quads, testing::uniform_field(45));
  const double squares = static_cast<double>(p.quads.quads.size() - across_legs);
  EXPECT_NEAR(m.mean_e_d, (0.5 * across_legs + 1.0 * squares) / p.quads.quads.size(), 1e-12);
}

TEST(Pairing, NonConvexQuadsAreNeverCandidates) {
  // Two triangles whose union is a dart: (0,0) (2,1) (0.5,1) and (0.5,1) (2,1) (0,2).
  TriMesh mesh;
  mesh.vertices = {Point3(0, 0, 0), Point3(2, 1, 0), Point3(0.5, 1, 0), Point3(0, 2, 0)};
  mesh.triangles = {{0, 1, 2}, {2, 1, 3}};
  const Paired p = pair(mesh, testing::uniform_field(0), 0.5);
  EXPECT_TRUE(p.candidates.empty());
  EXPECT_EQ(p.quads.triangles.size(), 2u);
}

TEST(Pairing, CandidatesAreSortedWithDeterministicTies) {
  const Paired p = pair(testing::structured_grid(6, 6), testing::uniform_field(0), 0.5);  // many equal scores
  for (size_t k = 1; k < p.candidates.size(); ++k) {
    const Candidate &x = p.candidates[k - 1], &y = p.candidates[k];
    ASSERT_TRUE(x.score < y.score || (x.score == y.score && (x.t0 < y.t0 || (x.t0 == y.t0 && x.t1 < y.t1))));
    ASSERT_LT(y.t0, y.t1);
  }
}

// sort_candidates against std::stable_sort on the score, below and above 2^16 candidates (the radix sort's digits
// are 8 bits below, 16 above), on 1 to 3 threads (200k and 500k are sorted in 3 and 7 slices' worth, cut where the
// thread count says): few distinct scores (many ties, kept in the given order), negative and positive ones.
TEST(Pairing, SortCandidatesIsAStableSortByScoreAtAnySizeOnAnyThreadCount) {
  std::mt19937 rng(3);
  for (const auto& [n, threads] : std::vector<std::pair<size_t, int>>{
           {2, 1}, {300, 2}, {65535, 1}, {65536, 1}, {200000, 1}, {200000, 2}, {500000, 3}}) {
    std::uniform_int_distribution<int> level(-40, 40);
    std::vector<Candidate> candidates(n);
    for (size_t i = 0; i < n; ++i) {
      const int l = level(rng);
      candidates[i] = {l == 0 ? 0.0 : std::ldexp(1.0 + std::abs(l) / 64.0, l % 9) * (l < 0 ? -1 : 1),
                       static_cast<Index>(i), static_cast<Index>(i + 1)};
    }
    std::vector<Candidate> expected = candidates;
    std::stable_sort(expected.begin(), expected.end(),
                     [](const Candidate& x, const Candidate& y) { return x.score < y.score; });
    sort_candidates(candidates, threads);
    ASSERT_EQ(candidates.size(), expected.size());
    for (size_t i = 0; i < n; ++i) {
      ASSERT_EQ(candidates[i].score, expected[i].score) << n << " candidates on " << threads << " threads, at " << i;
      ASSERT_EQ(candidates[i].t0, expected[i].t0) << n << " candidates on " << threads << " threads, at " << i;
    }
  }
}

// The radix sort's passes run from the items to a buffer and back; with an odd number of passes (here one: scores
// 2^k for k a multiple of 16, whose keys differ in the top digit only, of 8 or of 16 bits) the sorted items are copied
// back from the buffer. Against std::stable_sort, below and above 2^16 candidates, on 1 and 3 threads.
TEST(Pairing, SortCandidatesInAnOddNumberOfPassesEndsInTheVector) {
  std::mt19937 rng(4);
  for (const auto& [n, threads] : std::vector<std::pair<size_t, int>>{{300, 1}, {300, 3}, {200000, 1}, {200000, 3}}) {
    std::uniform_int_distribution<int> power(-2, 2);
    std::vector<Candidate> candidates(n);
    for (size_t i = 0; i < n; ++i)
      candidates[i] = {std::ldexp(1.0, 16 * power(rng)), static_cast<Index>(i), static_cast<Index>(i + 1)};
    std::vector<Candidate> expected = candidates;
    std::stable_sort(expected.begin(), expected.end(),
                     [](const Candidate& x, const Candidate& y) { return x.score < y.score; });
    sort_candidates(candidates, threads);
    for (size_t i = 0; i < n; ++i) {
      ASSERT_EQ(candidates[i].score, expected[i].score) << n << " candidates on " << threads << " threads, at " << i;
      ASSERT_EQ(candidates[i].t0, expected[i].t0) << n << " candidates on " << threads << " threads, at " << i;
    }
  }
}

// sort_candidates given input ids (a renumbered mesh's candidates, each triangle's by the input id of t1 as
// score_candidates makes them): ties in the order of the input ids of (t0, t1), against std::sort on (score, input id
// of t0, input id of t1). Few distinct scores, so that the ties are most of the candidates: runs shorter and longer
// than the 4096 at which the ties are radix-sorted, below and above 2^16 candidates, on 1 to 3 threads.
TEST(Pairing, SortCandidatesWithInputIdsOrdersTiesByTheInputIds) {
  std::mt19937 rng(5);
  for (const auto& [triangles, levels, threads] : std::vector<std::tuple<size_t, int, int>>{
           {40, 3, 1}, {3000, 5, 2}, {30000, 2, 1}, {30000, 2, 3}, {120000, 40, 2}, {120000, 3, 3}}) {
    std::vector<Index> input(triangles);  // input[t]: the input id of triangle t
    std::iota(input.begin(), input.end(), Index{0});
    std::shuffle(input.begin(), input.end(), rng);
    std::uniform_int_distribution<int> level(0, levels - 1), count(0, 3);
    std::uniform_int_distribution<size_t> other(0, triangles - 1);
    std::vector<Candidate> candidates;
    for (size_t t = 0; t < triangles; ++t) {
      std::vector<Index> mates;  // up to three other triangles, each once, by input id
      for (int c = count(rng); c > 0; --c) {
        const auto m = static_cast<Index>(other(rng));
        if (m != t && std::find(mates.begin(), mates.end(), m) == mates.end()) mates.push_back(m);
      }
      std::sort(mates.begin(), mates.end(), [&](Index a, Index b) { return input[a] < input[b]; });
      for (const Index m : mates) candidates.push_back({0.25 * level(rng), static_cast<Index>(t), m});
    }
    std::vector<Candidate> expected = candidates;
    std::sort(expected.begin(), expected.end(), [&](const Candidate& x, const Candidate& y) {
      return std::tuple(x.score, input[x.t0], input[x.t1]) < std::tuple(y.score, input[y.t0], input[y.t1]);
    });
    sort_candidates(candidates, threads, input);
    const std::string what = std::to_string(triangles) + " triangles, " + std::to_string(levels) + " scores, " +
                             std::to_string(threads) + " threads";
    ASSERT_EQ(candidates.size(), expected.size()) << what;
    for (size_t i = 0; i < candidates.size(); ++i) {
      ASSERT_EQ(candidates[i].score, expected[i].score) << what << ", at " << i;
      ASSERT_EQ(candidates[i].t0, expected[i].t0) << what << ", at " << i;
      ASSERT_EQ(candidates[i].t1, expected[i].t1) << what << ", at " << i;
    }
  }
}

TEST(Pairing, GreedyResultIsMaximalAndEachCandidateScoredOnce) {
  for (const auto& [name, mesh] : testing::irregular_meshes()) {
    const Paired p = pair(mesh, testing::uniform_field(20), 0.5);
    std::set<std::pair<Index, Index>> seen;
    for (const Candidate& c : p.candidates) EXPECT_TRUE(seen.insert({c.t0, c.t1}).second) << name;
    // Maximal: no candidate has both triangles unpaired (Figure 6 would have taken it).
    for (const Candidate& c : p.candidates) {
      EXPECT_FALSE(p.pairing.mate[c.t0] == kNone && p.pairing.mate[c.t1] == kNone) << name;
    }
    // Mates are mutual and adjacent.
    for (size_t t = 0; t < p.pairing.mate.size(); ++t) {
      const int32_t m = p.pairing.mate[t];
      if (m == kNone) continue;
      EXPECT_EQ(p.pairing.mate[m], static_cast<int32_t>(t)) << name;
      const auto& nb = p.adjacency.neighbor[t];
      EXPECT_TRUE(nb[0] == m || nb[1] == m || nb[2] == m) << name;
    }
  }
}

TEST(Pairing, QuadOfStartsAtTheApexAndRunsCounterClockwise) {
  TriMesh mesh;
  mesh.vertices = {Point3(0, 0, 0), Point3(1, 0, 0), Point3(1, 1, 0), Point3(0, 1, 0)};
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  // Side 2 of triangle 0 runs 2 → 0; its apex is 1; the neighbour's other vertex is 3.
  const auto q = quad_of(mesh, 0, 2, 1);
  EXPECT_EQ(q, (std::array<Index, 4>{1, 2, 3, 0}));
}

// quad_score's e_g and e_d are eq. 6 and eq. 7 of the quad as quality.hpp computes them (a grid field read at the
// centroid, a surface in its best-fit plane), and its score eq. 8 of them; e_d is not computed at a = 0.
TEST(Pairing, QuadScoreGivesTheEquationSixAndSevenTermsOfItsScore) {
  const std::array<Point3, 4> flat = {Point3(0, 0, 0), Point3(2, 0.1, 0), Point3(2.2, 1.3, 0), Point3(-0.1, 1, 0)};
  const DirectionField field = testing::uniform_field(20);
  const Quad q = {xy(flat[0]), xy(flat[1]), xy(flat[2]), xy(flat[3])};
  const double e_g = geometric_irregularity(q), e_d = directionality_error(q, field.direction_at(quad_centroid(q)));
  ASSERT_GT(e_g, 0.01);
  ASSERT_GT(e_d, 0.01);
  for (const double a : {0.25, 1.0}) {
    const auto s = quad_score(flat, field, a, 0, 1, -2.0);
    ASSERT_TRUE(s.has_value());
    EXPECT_EQ(s->e_g, e_g);
    EXPECT_EQ(s->e_d, e_d);
    EXPECT_EQ(s->score, (1 - a) * e_g + a * e_d);
  }
  const auto geometric = quad_score(flat, field, 0.0, 0, 1, -2.0);
  ASSERT_TRUE(geometric.has_value());
  EXPECT_EQ(geometric->e_g, e_g);
  EXPECT_EQ(geometric->e_d, 0.0);
  // Off the plane: the same quad tilted about the x axis, read in its best-fit plane.
  TriMesh sheet;
  sheet.vertices = {Point3(0, 0, 0), Point3(2, 0.1, 0.05), Point3(2.2, 1.3, 1), Point3(-0.1, 1, 0.7)};
  sheet.triangles = {{0, 1, 3}, {1, 2, 3}};
  MeshCheck check = validate_and_orient(sheet);
  ASSERT_TRUE(check.status.is_ok()) << check.status.message();
  MeshField surface_field;
  FieldOptions options;
  options.source = FieldSource::kDirection;
  options.direction = Point3(1, 0.2, 0.1);
  ASSERT_TRUE(build_field(sheet, check.adjacency, options, {}, 1, surface_field).is_ok());
  const FieldView view(surface_field, sheet);
  const std::array<Point3, 4> tilted = corners3(sheet.vertices, std::array<Index, 4>{0, 1, 2, 3});
  const SurfaceQuad sq = surface_quad(tilted);
  const auto s = quad_score(tilted, view, 0.5, 0, 1, -2.0);
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->e_g, geometric_irregularity(sq.in_plane));
  EXPECT_EQ(s->e_d, directionality_error(sq, view, 0, 1));
  EXPECT_GT(s->e_d, 0.0);
  EXPECT_EQ(s->score, std::round((0.5 * s->e_g + 0.5 * s->e_d) / kSurfaceScoreQuantum) * kSurfaceScoreQuantum);
}

// A surface's candidates are scored a chunk at a time, each step for the whole chunk before the next: every one must
// get the score and figures quad_score gives its quad alone, in (t0, t1) order, and the pairs left out must be those
// quad_score refuses (warped or not strictly convex) or that cross a feature edge. On surfaces of many chunks with a
// field per vertex (the boundary field) and per triangle (a direction), at a warp limit that refuses some quads.
TEST(Pairing, ASurfacesCandidatesScoredInChunksScoreAsEachAlone) {
  const auto surfaces = testing::curved_surfaces();
  FieldOptions boundary, direction;
  direction.source = FieldSource::kDirection;
  direction.direction = Point3(std::cos(0.5), std::sin(0.5), 0.2);
  size_t refused = 0, scored = 0;
  for (const auto& [name, surface] : surfaces) {
    TriMesh mesh = surface;
    MeshCheck check = validate_and_orient(mesh);
    ASSERT_TRUE(check.status.is_ok()) << name << ": " << check.status.message();
    const auto features = feature_edges(check.adjacency, triangle_normals(mesh), 30);
    mesh.tagged_edges.insert(mesh.tagged_edges.end(), features.begin(), features.end());
    std::set<std::pair<Index, Index>> kept;
    for (const TaggedEdge& e : mesh.tagged_edges) kept.insert(std::minmax(e.v0, e.v1));
    for (const FieldOptions& options : {boundary, direction}) {
      MeshField field;
      ASSERT_TRUE(build_field(mesh, check.adjacency, options, {}, 1, field).is_ok()) << name;
      const FieldView view(field, mesh);
      for (const double max_warp : {30.0, 8.0}) {
        std::vector<Candidate> candidates;
        std::vector<QuadFigures> figures;
        ASSERT_TRUE(score_candidates(mesh, check.adjacency, view, 0.5, candidates, {}, 2, max_warp, {}, &figures));
        const double cos_max_warp = std::cos(max_warp * M_PI / 180);
        size_t next = 0;
        for (size_t t = 0; t < mesh.triangles.size(); ++t) {
          std::vector<std::pair<int32_t, int>> sides;  // (neighbour, side), neighbours after t in order
          for (int k = 0; k < 3; ++k) {
            const int32_t nb = check.adjacency.neighbor[t][k];
            if (nb != kNone && nb > static_cast<int32_t>(t)) sides.push_back({nb, k});
          }
          std::sort(sides.begin(), sides.end());
          for (const auto& [nb, k] : sides) {
            const auto& tri = mesh.triangles[t];
            const size_t edge = static_cast<size_t>(check.adjacency.topology.edge_of(t, k));
            const auto alone =
                kept.count(std::minmax(tri[k], tri[(k + 1) % 3]))
                    ? std::nullopt
                    : quad_score(
                          corners3(mesh.vertices, quad_of(mesh, static_cast<Index>(t), k, static_cast<Index>(nb))),
                          view, 0.5, static_cast<int32_t>(t), nb, cos_max_warp);
            if (!alone) {
              EXPECT_TRUE(std::isnan(figures[edge].e_g)) << name << ", triangle " << t << ", side " << k;
              ++refused;
              continue;
            }
            ASSERT_LT(next, candidates.size()) << name;
            const Candidate& c = candidates[next++];
            ASSERT_EQ(c.t0, t) << name;
            ASSERT_EQ(c.t1, static_cast<Index>(nb)) << name;
            EXPECT_EQ(std::bit_cast<uint64_t>(c.score), std::bit_cast<uint64_t>(alone->score)) << name << ", " << t;
            EXPECT_EQ(std::bit_cast<uint64_t>(figures[edge].e_g), std::bit_cast<uint64_t>(alone->e_g)) << name;
            EXPECT_EQ(std::bit_cast<uint64_t>(figures[edge].e_d), std::bit_cast<uint64_t>(alone->e_d)) << name;
            ++scored;
          }
        }
        EXPECT_EQ(next, candidates.size()) << name;
      }
    }
  }
  EXPECT_GT(scored, 10000u);
  EXPECT_GT(refused, 100u);
}

TEST(Pairing, TrianglesOfDifferentRegionsOrAcrossTaggedEdgesAreNotPaired) {
  // Nodes 0 1 2 / 3 4 5. Square 0 is cut into triangles 0 = (0,1,4) and 1 = (0,4,3), square 1 into
  // 2 = (1,2,5) and 3 = (1,5,4). Triangles 0 and 1 lie in different regions; the diagonal 1–5 of square 1
  // is tagged. Only triangles 0 and 3 (same region, across the untagged edge 1–4) may pair.
  TriMesh mesh = testing::structured_grid(2, 1);
  mesh.regions = {1, 2, 1, 1};
  mesh.tagged_edges = {{1, 5, 7}};
  const Paired p = pair(mesh, testing::uniform_field(0), 0.5);
  ASSERT_EQ(p.candidates.size(), 1u);
  EXPECT_EQ(p.candidates[0].t0, 0u);
  EXPECT_EQ(p.candidates[0].t1, 3u);
  ASSERT_EQ(p.quads.quads.size(), 1u);
  EXPECT_EQ(p.quads.quad_regions, std::vector<int32_t>{1});
  EXPECT_EQ(p.quads.triangle_regions, (std::vector<int32_t>{2, 1}));
}

TEST(Pairing, ScoringOnlyThePairsTouchingMarkedTrianglesGivesTheFullListsCandidatesOfThosePairs) {
  // Remesh scores again only around the triangles it changed: `touching` must keep exactly the full list's candidates
  // with a marked triangle, in its order and with its scores (bit for bit), on any thread count; none with no mark.
  TriMesh mesh = testing::perturbed_grid(40, 30, 0.25, 3);
  const MeshCheck check = validate_and_orient(mesh);
  ASSERT_TRUE(check.status.is_ok());
  const DirectionField field = testing::uniform_field(0.4);
  std::vector<Candidate> full;
  ASSERT_TRUE(score_candidates(mesh, check.adjacency, field, 0.5, full));
  std::mt19937 random(11);
  std::vector<uint8_t> touching(mesh.triangles.size(), 0);
  for (size_t t = 0; t < touching.size(); ++t) touching[t] = random() % 9 == 0;
  std::vector<Candidate> expected;
  for (const Candidate& c : full)
    if (touching[c.t0] || touching[c.t1]) expected.push_back(c);
  ASSERT_GT(expected.size(), 100u);
  ASSERT_LT(expected.size(), full.size() / 2);
  for (const int threads : {1, 2}) {
    std::vector<Candidate> some;
    ASSERT_TRUE(score_candidates(mesh, check.adjacency, field, 0.5, some, {}, threads,
                                 std::numeric_limits<double>::infinity(), {}, nullptr, nullptr, touching));
    ASSERT_EQ(some.size(), expected.size());
    for (size_t i = 0; i < some.size(); ++i) {
      EXPECT_EQ(std::bit_cast<uint64_t>(some[i].score), std::bit_cast<uint64_t>(expected[i].score)) << i;
      EXPECT_EQ(some[i].t0, expected[i].t0) << i;
      EXPECT_EQ(some[i].t1, expected[i].t1) << i;
    }
  }
  std::vector<Candidate> none;
  ASSERT_TRUE(score_candidates(mesh, check.adjacency, field, 0.5, none, {}, 2, std::numeric_limits<double>::infinity(),
                               {}, nullptr, nullptr, std::vector<uint8_t>(mesh.triangles.size(), 0)));
  EXPECT_TRUE(none.empty());
}

bool same_bits(double x, double y) { return std::bit_cast<uint64_t>(x) == std::bit_cast<uint64_t>(y); }

// The side of triangle t across which m lies, or -1.
int side_toward(const TriAdjacency& adjacency, size_t t, int32_t m) {
  for (int k = 0; k < 3; ++k)
    if (adjacency.neighbor[t][k] == m) return k;
  return -1;
}

TEST(Pairing, QuadsScoredAlreadyAreTakenAsHandedAndOnlyTheOthersAreScored) {
  // The flips hand scoring the quads they scored (ScoredSides): score_candidates must take every quad it knows as it
  // is handed (altered here, so that a quad scored again shows), no candidate where it says so, and score the others
  // as the full list does, bit for bit, in the full list's order, on any thread count; and score none when it knows
  // them all. (flip_test checks that the flips' figures are the ones scoring computes, which holds as well when they
  // are scored again.)
  TriMesh mesh = testing::perturbed_grid(40, 30, 0.25, 3);
  const MeshCheck check = validate_and_orient(mesh);
  ASSERT_TRUE(check.status.is_ok());
  const TriAdjacency& adjacency = check.adjacency;
  const DirectionField field = testing::uniform_field(0.4);
  const double weight = 0.5;
  std::vector<Candidate> full;
  std::vector<QuadFigures> full_figures;
  ASSERT_TRUE(score_candidates(mesh, adjacency, field, weight, full, {}, 1, std::numeric_limits<double>::infinity(), {},
                               &full_figures));
  const size_t n = mesh.triangles.size();
  std::mt19937 random(11);
  std::vector<uint8_t> marked(n, 0);  // not known: its pairs scored
  for (size_t t = 0; t < n; ++t) marked[t] = random() % 9 == 0;
  const QuadFigures kNoCandidate = {std::numeric_limits<double>::infinity(), 0.0};
  ScoredSides handed;
  handed.allocate(n);
  for (size_t t = 0; t < n; ++t) {
    for (int k = 0; k < 3; ++k) {
      const int32_t m = adjacency.neighbor[t][k];
      handed[t][k] = kNotScored;
      if (m == kNone || marked[t] || marked[static_cast<size_t>(m)]) continue;
      const QuadFigures& f = full_figures[static_cast<size_t>(adjacency.topology.edge_of(t, k))];
      if (std::isnan(f.e_g) || random() % 10 == 0) {
        handed[t][k] = kNoCandidate;
      } else {
        handed[t][k] = {f.e_g * 0.5, f.e_d * 0.25};
      }
    }
  }
  std::vector<Candidate> expected;
  size_t scored_here = 0, taken = 0;
  for (const Candidate& c : full) {
    if (marked[c.t0] || marked[c.t1]) {
      expected.push_back(c), ++scored_here;
      continue;
    }
    const QuadFigures& h = handed[c.t0][side_toward(adjacency, c.t0, static_cast<int32_t>(c.t1))];
    if (std::isinf(h.e_g)) continue;
    expected.push_back({(1 - weight) * h.e_g + weight * h.e_d, c.t0, c.t1}), ++taken;
  }
  ASSERT_GT(scored_here, 100u);
  ASSERT_GT(taken, full.size() / 2);
  ASSERT_LT(expected.size(), full.size());  // some handed as no candidate
  for (const int threads : {1, 2}) {
    std::vector<Candidate> some;
    std::vector<QuadFigures> some_figures;
    ASSERT_TRUE(score_candidates(mesh, adjacency, field, weight, some, {}, threads,
                                 std::numeric_limits<double>::infinity(), {}, &some_figures, &handed));
    ASSERT_EQ(some.size(), expected.size()) << threads << " threads";
    for (size_t i = 0; i < some.size(); ++i) {
      EXPECT_TRUE(same_bits(some[i].score, expected[i].score)) << i;
      EXPECT_EQ(some[i].t0, expected[i].t0) << i;
      EXPECT_EQ(some[i].t1, expected[i].t1) << i;
    }
  }
  ScoredSides all_known;  // every pair no candidate
  all_known.allocate(n);
  for (size_t t = 0; t < n; ++t) all_known[t].fill(kNoCandidate);
  std::vector<Candidate> none;
  ASSERT_TRUE(score_candidates(mesh, adjacency, field, weight, none, {}, 2, std::numeric_limits<double>::infinity(), {},
                               nullptr, &all_known));
  EXPECT_TRUE(none.empty());
}

}  // namespace
}  // namespace quadify
