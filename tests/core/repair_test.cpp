#include "quadify/repair.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <numeric>
#include <random>

#include "fixtures.hpp"
#include "max_cardinality.hpp"
#include "pairing_checks.hpp"
#include "quadify/field.hpp"

namespace quadify {
namespace {

using testing::expect_valid;
using testing::scored;

TEST(Repair, OneAlternatingPathPairsTheTwoTrianglesGreedyLeaves) {
  // At 45° with a = 1 a square scores e_d = 1 and the parallelogram t1 + t2 scores 1/2 (pairing_test), so the
  // greedy pairing takes t1–t2 and leaves t0 and t3, which are not adjacent. The path t0 – t1 = t2 – t3 turns
  // the pairs: t0–t1 and t2–t3, the two squares. The parallelogram's diagonal (1,0)–(1,1) comes back as a
  // quad side and the squares' diagonals (1,0)–(0,1) and (2,0)–(1,1) go: cost 1 + 1 − 1/2 = 3/2 for one pair.
  const auto s = scored(testing::four_triangle_strip(), testing::uniform_field(45), 1.0);
  ASSERT_EQ(s.sorted.size(), 3u);
  const Pairing greedy = pair_greedy(4, s.sorted);
  ASSERT_EQ(greedy.pairs, 1u);
  EXPECT_EQ(greedy.mate[1], 2);
  EXPECT_EQ(greedy.mate[0], kNone);
  EXPECT_EQ(greedy.mate[3], kNone);

  const Pairing repaired = repair_pairing(s.mesh, s.adjacency, s.sorted, greedy);
  EXPECT_EQ(repaired.pairs, 2u);
  EXPECT_EQ(repaired.mate, (std::vector<int32_t>{1, 0, 3, 2}));
  EXPECT_NEAR(expect_valid(repaired, s.sorted, "strip"), 2.0, 1e-9);
}

TEST(Repair, ValidNeverFewerPairsAndFewLeftoversOnTheFixtures) {
  for (const auto& named : testing::irregular_meshes()) {
    const auto s = scored(named.mesh);
    const size_t n = s.mesh.triangles.size();
    const Pairing greedy = pair_greedy(n, s.sorted);
    const Pairing repaired = repair_pairing(s.mesh, s.adjacency, s.sorted, greedy);
    expect_valid(repaired, s.sorted, named.name);
    EXPECT_GE(repaired.pairs, greedy.pairs) << named.name;
    const size_t left = n - 2 * repaired.pairs;
    const size_t allowed = std::max(static_cast<size_t>(0.005 * static_cast<double>(n)), testing::odd_regions(s.mesh));
    EXPECT_LE(left, allowed) << named.name << ": " << n << " triangles, greedy left " << n - 2 * greedy.pairs;
  }
}

TEST(Repair, DeterministicAndIndependentOfScoringThreads) {
  const TriMesh mesh = testing::perturbed_grid(40, 30, 0.2, 7);
  const auto one = scored(mesh);
  const Pairing a = repair_pairing(one.mesh, one.adjacency, one.sorted, pair_greedy(mesh.triangles.size(), one.sorted));
  const Pairing b = repair_pairing(one.mesh, one.adjacency, one.sorted, pair_greedy(mesh.triangles.size(), one.sorted));
  EXPECT_EQ(a.mate, b.mate);

  std::vector<Candidate> threaded;
  const DirectionField field =
      DirectionField::from_samples(boundary_samples(one.mesh, one.adjacency), choose_grid(one.mesh), Averaging::kCross);
  ASSERT_TRUE(score_candidates(one.mesh, one.adjacency, field, 0.5, threaded, {}, 2));
  sort_candidates(threaded);
  const Pairing c = repair_pairing(one.mesh, one.adjacency, threaded, pair_greedy(mesh.triangles.size(), threaded));
  EXPECT_EQ(a.mate, c.mate);
  for (int threads : {1, 2, 3}) {
    const Pairing d = repair_pairing(one.mesh, one.adjacency, one.sorted,
                                     pair_greedy(mesh.triangles.size(), one.sorted), {}, {}, threads);
    EXPECT_EQ(a.mate, d.mate) << threads << " threads";
  }
}

TEST(Repair, LoneTriangleOfAnOddMeshEndsOnTheBoundary) {
  // 2·8·8 − 1 triangles: one must stay, and it is moved to a triangle with a boundary side.
  TriMesh mesh = testing::perturbed_grid(8, 8, 0.2, 3);
  mesh.triangles.erase(mesh.triangles.begin());
  const auto s = scored(mesh);
  const Pairing repaired =
      repair_pairing(s.mesh, s.adjacency, s.sorted, pair_greedy(s.mesh.triangles.size(), s.sorted));
  expect_valid(repaired, s.sorted, "odd grid");
  ASSERT_EQ(repaired.pairs, (s.mesh.triangles.size() - 1) / 2);
  for (size_t t = 0; t < s.mesh.triangles.size(); ++t) {
    if (repaired.mate[t] != kNone) continue;
    const auto& nb = s.adjacency.neighbor[t];
    EXPECT_TRUE(nb[0] == kNone || nb[1] == kNone || nb[2] == kNone) << "leftover " << t << " is interior";
  }
}

size_t maximum_pairs(const testing::Scored& s) {
  std::vector<std::pair<uint32_t, uint32_t>> edges;
  for (const Candidate& c : s.sorted) edges.emplace_back(c.t0, c.t1);
  return testing::maximum_matching_size(s.mesh.triangles.size(), edges);
}

// Meshes with holes punched in (odd cycles of candidates around them, and regions the greedy pairing splits
// badly), on top of the fixtures: gmsh's Delaunay meshes are where a search that skips blossoms falls short.
std::vector<testing::NamedMesh> meshes_with_blossoms() {
  auto meshes = testing::irregular_meshes();
  for (uint32_t seed = 11; seed < 15; ++seed) {
    TriMesh mesh = testing::perturbed_grid(24, 18, 0.25, seed);
    std::vector<std::array<Index, 3>> kept;
    for (size_t t = 0; t < mesh.triangles.size(); ++t)
      if ((t * 2654435761u + seed) % 23 != 0) kept.push_back(mesh.triangles[t]);  // about 1 in 23 removed
    mesh.triangles = kept;
    meshes.push_back({"holed_grid_" + std::to_string(seed), std::move(mesh)});
  }
  return meshes;
}

// A tight bound leaves leftovers inside; moving them shears the pairs on the way. Only a region's lone triangle (here:
// none, the regions are even) moves whatever it costs; every other move costs at most max_move_cost, so the moves
// together raise the total score by at most that much each: by nothing at the default 0. With the bound lifted (the
// old rule: every leftover moved) the total rises on some mesh, so this test sees the difference.
TEST(Repair, MovesOfAnEvenRegionsLeftoversNeverRaiseTheTotalScore) {
  RepairLimits limits;
  limits.max_path_cost = 1e-3;
  limits.leftover_target = 1;
  RepairLimits unmoved = limits, any_cost = limits;
  unmoved.max_settled_per_move = 0;
  any_cost.max_move_cost = std::numeric_limits<double>::infinity();
  size_t even = 0, dear = 0;
  for (const auto& named : meshes_with_blossoms()) {
    const auto s = scored(named.mesh);
    const size_t n = s.mesh.triangles.size();
    if (n % 2 == 1) continue;
    ++even;
    const Pairing greedy = pair_greedy(n, s.sorted);
    const Pairing still = repair_pairing(s.mesh, s.adjacency, s.sorted, greedy, {}, unmoved);
    const Pairing moved = repair_pairing(s.mesh, s.adjacency, s.sorted, greedy, {}, limits);
    const Pairing all = repair_pairing(s.mesh, s.adjacency, s.sorted, greedy, {}, any_cost);
    const double base = expect_valid(still, s.sorted, named.name);
    EXPECT_EQ(moved.pairs, still.pairs) << named.name;
    EXPECT_LE(expect_valid(moved, s.sorted, named.name), base + 1e-6) << named.name;
    if (expect_valid(all, s.sorted, named.name) > base + 1e-6) ++dear;
  }
  ASSERT_GT(even, 0u);
  EXPECT_GT(dear, 0u) << "no mesh where moving every leftover costs: the test cannot tell the rules apart";
}

TEST(Repair, UnboundedReachesMaximumCardinalityThroughBlossoms) {
  const RepairLimits unbounded = RepairLimits::unbounded();
  for (const auto& named : meshes_with_blossoms()) {
    for (double weight : {0.0, 0.5, 1.0}) {
      const auto s = scored(named.mesh, weight);
      const size_t n = s.mesh.triangles.size();
      const Pairing repaired = repair_pairing(s.mesh, s.adjacency, s.sorted, pair_greedy(n, s.sorted), {}, unbounded);
      expect_valid(repaired, s.sorted, named.name);
      EXPECT_EQ(repaired.pairs, maximum_pairs(s)) << named.name << " at a = " << weight << ", " << n << " triangles";
    }
  }
}

// The search budgets bind (here made tiny, as they bind at default size on 1M-triangle frontal meshes), and
// RepairLimits::unbounded() lifts them all: the cost bound alone being infinite does not reach the maximum.
TEST(Repair, UnboundedLiftsTheSearchBudgetsToo) {
  RepairLimits starved;
  starved.max_path_cost = std::numeric_limits<double>::infinity();
  starved.augment_budget = 0;
  starved.budget_floor = 8;
  starved.first_tree = 4;
  size_t checked = 0;
  for (const auto& named : meshes_with_blossoms()) {
    const auto s = scored(named.mesh, 0.5);
    const size_t n = s.mesh.triangles.size();
    const Pairing greedy = pair_greedy(n, s.sorted);
    if (2 * (maximum_pairs(s) - greedy.pairs) < 8) continue;  // too few to starve
    const Pairing starved_result = repair_pairing(s.mesh, s.adjacency, s.sorted, greedy, {}, starved);
    const Pairing full = repair_pairing(s.mesh, s.adjacency, s.sorted, greedy, {}, RepairLimits::unbounded());
    EXPECT_LT(starved_result.pairs, maximum_pairs(s)) << named.name;
    EXPECT_EQ(full.pairs, maximum_pairs(s)) << named.name;
    ++checked;
  }
  EXPECT_GT(checked, 0u);
}

TEST(Repair, NoAugmentingPathCostsMoreThanTheBound) {
  // Without the moves to the boundary (which keep the pair count) and the round of dearer paths (leftover_target
  // 1: never), every pair repair adds comes from one augmenting path whose cost is at most max_path_cost, so the
  // total rises by at most that much per pair.
  for (double bound : {0.25, 1.0}) {
    RepairLimits limits;
    limits.max_path_cost = bound;
    limits.max_settled_per_move = 0;
    limits.leftover_target = 1.0;
    for (const auto& named : meshes_with_blossoms()) {
      const auto s = scored(named.mesh);
      const Pairing greedy = pair_greedy(s.mesh.triangles.size(), s.sorted);
      const double before = expect_valid(greedy, s.sorted, named.name);
      const Pairing repaired = repair_pairing(s.mesh, s.adjacency, s.sorted, greedy, {}, limits);
      const double after = expect_valid(repaired, s.sorted, named.name);
      ASSERT_GE(repaired.pairs, greedy.pairs);
      EXPECT_LE(after - before, static_cast<double>(repaired.pairs - greedy.pairs) * bound + 1e-9) << named.name;
    }
  }
}

TEST(Repair, DearerPathsUntilAtMostTheLeftoverTargetStays) {
  // A bound so tight that hardly any path passes it: the second round takes dearer ones until at most
  // leftover_target of the triangles stay, or as few as any pairing can leave (LEMON's maximum matching).
  RepairLimits limits;
  limits.max_path_cost = 1e-3;
  limits.leftover_target = 0.02;
  for (const auto& named : meshes_with_blossoms()) {
    const auto s = scored(named.mesh);
    const size_t n = s.mesh.triangles.size();
    const Pairing greedy = pair_greedy(n, s.sorted);
    const Pairing repaired = repair_pairing(s.mesh, s.adjacency, s.sorted, greedy, {}, limits);
    expect_valid(repaired, s.sorted, named.name);
    const size_t target = static_cast<size_t>(limits.leftover_target * static_cast<double>(n));
    const size_t fewest = n - 2 * maximum_pairs(s);
    EXPECT_LE(n - 2 * repaired.pairs, std::max({target, fewest, size_t{1}}))
        << named.name << ", greedy left " << n - 2 * greedy.pairs;
  }
}

// The poor-yield end of the bounded round (RepairLimits::yield_sample, scans_per_path), made to fire on small meshes:
// any phase after the first ends after its first chunk of roots, once it has found fewer paths than it scanned. Trees
// of 2 scans in the first phase leave work for the later ones.
RepairLimits ending_on_poor_yield() {
  RepairLimits limits;
  limits.yield_sample = 0;
  limits.scans_per_path = 1;
  limits.first_tree = 2;
  return limits;
}

TEST(Repair, APoorYieldEndsTheRoundOnlyOnceAtMostTheLeftoverTargetStays) {
  size_t ended_early = 0;
  for (const auto& named : meshes_with_blossoms()) {
    const auto s = scored(named.mesh);
    const size_t n = s.mesh.triangles.size();
    const Pairing greedy = pair_greedy(n, s.sorted);
    RepairLimits limits = ending_on_poor_yield();
    const Pairing ended = repair_pairing(s.mesh, s.adjacency, s.sorted, greedy, {}, limits);
    expect_valid(ended, s.sorted, named.name);
    const size_t target = static_cast<size_t>(limits.leftover_target * static_cast<double>(n));
    const size_t fewest = n - 2 * maximum_pairs(s);
    EXPECT_LE(n - 2 * ended.pairs, std::max({target, fewest, testing::odd_regions(s.mesh)})) << named.name;
    // Where more than the target would stay, it never ends a phase: the pairs are those without it.
    limits.leftover_target = 0;
    RepairLimits without = limits;
    without.scans_per_path = 0;
    EXPECT_EQ(repair_pairing(s.mesh, s.adjacency, s.sorted, greedy, {}, limits).mate,
              repair_pairing(s.mesh, s.adjacency, s.sorted, greedy, {}, without).mate)
        << named.name;
    RepairLimits full = ending_on_poor_yield();
    full.scans_per_path = 0;
    ended_early += ended.pairs < repair_pairing(s.mesh, s.adjacency, s.sorted, greedy, {}, full).pairs;
  }
  EXPECT_GT(ended_early, 0u);  // it ended some rounds before their last paths
}

TEST(Repair, APoorYieldEndPairsAsARoundCutAfterThatPhase) {
  // Where greedy leaves at most one chunk of roots (256), a phase that ends after its first chunk has run whole: the
  // round then ends where a round of two phases would (max_phases 2, no end for the yield), with the same pairs.
  // leftover_target 1: no round of dearer paths in either.
  size_t compared = 0, cut_short = 0;
  for (const auto& named : meshes_with_blossoms()) {
    const auto s = scored(named.mesh);
    const size_t n = s.mesh.triangles.size();
    const Pairing greedy = pair_greedy(n, s.sorted);
    if (n - 2 * greedy.pairs > 256) continue;
    RepairLimits ended = ending_on_poor_yield();
    ended.leftover_target = 1;
    RepairLimits two_phases = ended;
    two_phases.scans_per_path = 0;
    two_phases.max_phases = 2;
    RepairLimits all_phases = two_phases;
    all_phases.max_phases = RepairLimits{}.max_phases;
    const Pairing result = repair_pairing(s.mesh, s.adjacency, s.sorted, greedy, {}, ended);
    EXPECT_EQ(result.mate, repair_pairing(s.mesh, s.adjacency, s.sorted, greedy, {}, two_phases).mate) << named.name;
    cut_short += result.mate != repair_pairing(s.mesh, s.adjacency, s.sorted, greedy, {}, all_phases).mate;
    ++compared;
  }
  EXPECT_GT(compared, 3u);
  EXPECT_GT(cut_short, 0u);  // the end changed something
}

// How many candidate sides each triangle is from one with a boundary side (breadth first; SIZE_MAX: unreachable).
std::vector<size_t> candidate_steps_to_boundary(const testing::Scored& s) {
  const size_t n = s.mesh.triangles.size();
  std::vector<std::vector<Index>> across(n);
  for (const Candidate& c : s.sorted) {
    across[c.t0].push_back(c.t1);
    across[c.t1].push_back(c.t0);
  }
  std::vector<size_t> steps(n, SIZE_MAX);
  std::vector<Index> queue;
  for (size_t t = 0; t < n; ++t) {
    const auto& nb = s.adjacency.neighbor[t];
    if (nb[0] == kNone || nb[1] == kNone || nb[2] == kNone) {
      steps[t] = 0;
      queue.push_back(static_cast<Index>(t));
    }
  }
  for (size_t head = 0; head < queue.size(); ++head)
    for (const Index y : across[queue[head]])
      if (steps[y] == SIZE_MAX) {
        steps[y] = steps[queue[head]] + 1;
        queue.push_back(y);
      }
  return steps;
}

TEST(Repair, ALeftoverFartherThanMoveReachFromTheBoundaryStaysWhereItIs) {
  // An odd grid's lone leftover, as the searches leave it (no moves): moved to the boundary when move_reach reaches
  // it, left alone when it is one side farther.
  // The first of a few odd grids whose leftover the searches leave inside.
  testing::Scored s;
  Pairing greedy, before;
  size_t steps = 0;
  RepairLimits unmoved;
  unmoved.max_settled_per_move = 0;
  for (size_t removed = 0; removed < 40 && steps < 2; ++removed) {
    TriMesh mesh = testing::perturbed_grid(24, 24, 0.2, 3);
    mesh.triangles.erase(mesh.triangles.begin() + static_cast<std::ptrdiff_t>(2 * (12 * 24 + 4) + removed));
    s = scored(mesh);
    greedy = pair_greedy(s.mesh.triangles.size(), s.sorted);
    before = repair_pairing(s.mesh, s.adjacency, s.sorted, greedy, {}, unmoved);
    const auto lone = std::find(before.mate.begin(), before.mate.end(), kNone) - before.mate.begin();
    steps = candidate_steps_to_boundary(s)[static_cast<size_t>(lone)];
  }
  ASSERT_EQ(before.pairs, (s.mesh.triangles.size() - 1) / 2);
  ASSERT_GE(steps, 2u) << "no leftover left inside";
  ASSERT_LE(steps, RepairLimits{}.move_reach);
  RepairLimits limits;
  limits.move_reach = steps - 1;
  EXPECT_EQ(repair_pairing(s.mesh, s.adjacency, s.sorted, greedy, {}, limits).mate, before.mate);
  limits.move_reach = steps;
  const Pairing moved = repair_pairing(s.mesh, s.adjacency, s.sorted, greedy, {}, limits);
  expect_valid(moved, s.sorted, "odd grid");
  ASSERT_EQ(moved.pairs, before.pairs);
  const auto now = static_cast<size_t>(std::find(moved.mate.begin(), moved.mate.end(), kNone) - moved.mate.begin());
  EXPECT_EQ(candidate_steps_to_boundary(s)[now], 0u) << "leftover " << now << " is interior";
}

TEST(Repair, TheMovesPassBesideTheSearchesOnALargeMeshGivesTheSamePairs) {
  // From 2^16 triangles, with a second thread, the breadth-first pass of move_reach runs beside the searches; on one
  // thread it runs after them. A tight bound leaves many triangles for the moves, some of them near the boundary.
  TriMesh mesh = testing::perturbed_grid(190, 190, 0.2, 4);
  std::vector<std::array<Index, 3>> kept;
  for (size_t t = 0; t < mesh.triangles.size(); ++t)
    if ((t * 2654435761u) % 23 != 0) kept.push_back(mesh.triangles[t]);  // holes, as meshes_with_blossoms punches
  mesh.triangles = kept;
  const auto s = scored(mesh);
  ASSERT_GT(s.mesh.triangles.size(), size_t{1} << 16);
  const Pairing greedy = pair_greedy(s.mesh.triangles.size(), s.sorted);
  RepairLimits limits;
  limits.max_path_cost = 1e-3;
  limits.leftover_target = 1;
  limits.move_reach = 4;
  const Pairing one = repair_pairing(s.mesh, s.adjacency, s.sorted, greedy, {}, limits, 1);
  expect_valid(one, s.sorted, "190 x 190");
  for (const int threads : {2, 0})
    EXPECT_EQ(repair_pairing(s.mesh, s.adjacency, s.sorted, greedy, {}, limits, threads).mate, one.mate) << threads;
  RepairLimits unmoved = limits;
  unmoved.max_settled_per_move = 0;
  EXPECT_NE(repair_pairing(s.mesh, s.adjacency, s.sorted, greedy, {}, unmoved, 2).mate, one.mate);  // moves were made
}

// `mesh` with its triangles in a random order (a mesh as gmsh numbers it: no spatial order).
TriMesh shuffled_triangles(const TriMesh& mesh, uint32_t seed) {
  std::vector<Index> order(mesh.triangles.size());
  std::iota(order.begin(), order.end(), Index{0});
  std::mt19937 rng(seed);
  std::shuffle(order.begin(), order.end(), rng);
  TriMesh out = mesh;
  for (size_t i = 0; i < order.size(); ++i) {
    out.triangles[i] = mesh.triangles[order[i]];
    if (!mesh.regions.empty()) out.regions[i] = mesh.regions[order[i]];
  }
  return out;
}

TEST(Repair, TheSamePairsSearchedInTheMeshsOwnNumberingAsSortedIntoZOrder) {
  // A mesh not in spatial order is searched in its own numbering when greedy leaves few triangles, else renumbered
  // into Z order (RepairLimits::sort_leftovers, sort_from_triangles): two ways to one result, compared here on shuffled
  // meshes with each kind of bound (the default; no bound, through blossoms; a tight one, whose second round and moves
  // to the boundary run). An odd grid keeps a triangle to move.
  std::vector<testing::NamedMesh> meshes = testing::irregular_meshes();
  TriMesh odd = testing::perturbed_grid(40, 30, 0.25, 9);
  odd.triangles.erase(odd.triangles.begin() + 700);
  meshes.push_back({"perturbed_40x30_odd", odd});
  RepairLimits tight;
  tight.max_path_cost = 1e-3;
  size_t differs_from_greedy = 0;
  for (const auto& named : meshes) {
    const auto s = scored(shuffled_triangles(named.mesh, 17));
    const size_t n = s.mesh.triangles.size();
    const Pairing greedy = pair_greedy(n, s.sorted);
    for (RepairLimits limits : {RepairLimits{}, RepairLimits::unbounded(), tight}) {
      limits.sort_leftovers = 0;  // always sorted, whatever the mesh's size
      limits.sort_from_triangles = 0;
      const Pairing sorted = repair_pairing(s.mesh, s.adjacency, s.sorted, greedy, {}, limits);
      limits.sort_leftovers = 1;  // never
      const Pairing own = repair_pairing(s.mesh, s.adjacency, s.sorted, greedy, {}, limits);
      expect_valid(own, s.sorted, named.name);
      EXPECT_EQ(own.pairs, sorted.pairs) << named.name;
      EXPECT_EQ(own.mate, sorted.mate) << named.name << ", max path cost " << limits.max_path_cost;
      differs_from_greedy += own.mate != greedy.mate;
      for (const int threads : {1, 3}) {  // the graph, the search's records and the write-back are built in blocks
        const Pairing threaded = repair_pairing(s.mesh, s.adjacency, s.sorted, greedy, {}, limits, threads);
        EXPECT_EQ(threaded.mate, own.mate) << named.name << ", " << threads << " threads";
      }
    }
  }
  EXPECT_GT(differs_from_greedy, meshes.size());  // the searches had work to do
}

TEST(Repair, AStopRequestReturnsAValidPairing) {
  const auto s = scored(testing::perturbed_grid(30, 30, 0.2, 5));
  RunControl control;
  control.cancelled = [] { return true; };
  const Pairing greedy = pair_greedy(s.mesh.triangles.size(), s.sorted);
  const Pairing repaired = repair_pairing(s.mesh, s.adjacency, s.sorted, greedy, control);
  expect_valid(repaired, s.sorted, "cancelled");
  EXPECT_GE(repaired.pairs, greedy.pairs);
}

}  // namespace
}  // namespace quadify
