#include "quadify/repair.hpp"

#include <gtest/gtest.h>

#include "fixtures.hpp"
#include "pairing_checks.hpp"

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
