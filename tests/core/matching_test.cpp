#include "quadify/matching.hpp"

#include <gtest/gtest.h>

#include "fixtures.hpp"
#include "max_cardinality.hpp"
#include "pairing_checks.hpp"
#include "quadify/repair.hpp"

namespace quadify {
namespace {

using testing::expect_valid;
using testing::scored;

// Independent reference for small graphs: every matching by exhaustive search; the largest cardinality and,
// among matchings of that cardinality, the least total score.
struct Best {
  size_t pairs = 0;
  double score = 0;
};

void enumerate(size_t t, const std::vector<std::vector<std::pair<Index, double>>>& up, std::vector<uint8_t>& used,
               size_t pairs, double score, Best& best) {
  if (t == up.size()) {
    if (pairs > best.pairs || (pairs == best.pairs && score < best.score)) best = {pairs, score};
    return;
  }
  if (pairs + (up.size() - t) / 2 + 1 < best.pairs) return;  // cannot reach the best cardinality any more
  if (!used[t]) {
    for (const auto& [u, s] : up[t]) {
      if (used[u]) continue;
      used[t] = used[u] = 1;
      enumerate(t + 1, up, used, pairs + 1, score + s, best);
      used[t] = used[u] = 0;
    }
  }
  enumerate(t + 1, up, used, pairs, score, best);  // t stays unpaired (or is already paired)
}

Best brute_force(size_t n, const std::vector<Candidate>& candidates) {
  std::vector<std::vector<std::pair<Index, double>>> up(n);  // candidates of t with a larger triangle
  for (const Candidate& c : candidates) up[c.t0].push_back({c.t1, c.score});
  std::vector<uint8_t> used(n, 0);
  Best best;
  enumerate(0, up, used, 0, 0, best);
  return best;
}

TEST(Optimal, PairsTheStripIntoItsTwoSquares) {
  const auto s = scored(testing::four_triangle_strip(), testing::uniform_field(45), 1.0);
  const Pairing p = optimal_pairing(4, s.sorted);
  EXPECT_EQ(p.mate, (std::vector<int32_t>{1, 0, 3, 2}));
  EXPECT_EQ(p.pairs, 2u);
}

TEST(Optimal, MatchesExhaustiveSearchOnSmallMeshes) {
  // Quantisation of the score to 2^-20 can cost at most n/2 · 2^-20 in total.
  for (uint32_t seed = 1; seed <= 12; ++seed) {
    for (double weight : {0.0, 0.5, 1.0}) {
      const int nx = 3 + static_cast<int>(seed % 2);
      TriMesh mesh = testing::perturbed_grid(nx, 3, 0.24, seed);
      if (seed % 3 == 0) mesh.triangles.pop_back();  // odd counts too
      const auto s = scored(mesh, testing::uniform_field(10.0 * seed), weight);
      const size_t n = s.mesh.triangles.size();
      const Best best = brute_force(n, s.sorted);
      const Pairing p = optimal_pairing(n, s.sorted);
      const std::string name = "seed " + std::to_string(seed) + " a=" + std::to_string(weight);
      const double total = expect_valid(p, s.sorted, name);
      EXPECT_EQ(p.pairs, best.pairs) << name;
      EXPECT_NEAR(total, best.score, 1e-5) << name;
    }
  }
}

TEST(Optimal, AsManyPairsAsLemonsUnweightedMaximumMatching) {
  // So a triangle optimal leaves in an even region is one no convex pairing can take.
  for (const auto& named : testing::irregular_meshes()) {
    const auto s = scored(named.mesh);
    const Pairing optimal = optimal_pairing(s.mesh.triangles.size(), s.sorted);
    expect_valid(optimal, s.sorted, named.name);
    std::vector<std::pair<uint32_t, uint32_t>> edges;
    for (const Candidate& c : s.sorted) edges.emplace_back(c.t0, c.t1);
    EXPECT_EQ(optimal.pairs, testing::maximum_matching_size(s.mesh.triangles.size(), edges)) << named.name;
  }
}

TEST(Optimal, AtLeastAsManyPairsAsRepairAndNoMoreScoreAtEqualCardinality) {
  for (const auto& named : testing::irregular_meshes()) {
    const auto s = scored(named.mesh);
    const size_t n = s.mesh.triangles.size();
    const Pairing greedy = pair_greedy(n, s.sorted);
    const Pairing repaired = repair_pairing(s.mesh, s.adjacency, s.sorted, greedy);
    const Pairing optimal = optimal_pairing(n, s.sorted);
    const double g = expect_valid(greedy, s.sorted, named.name);
    const double r = expect_valid(repaired, s.sorted, named.name);
    const double o = expect_valid(optimal, s.sorted, named.name);
    EXPECT_GE(optimal.pairs, repaired.pairs) << named.name;
    const double slack = 1e-6 * static_cast<double>(n);
    if (optimal.pairs == greedy.pairs) {
      EXPECT_LE(o, g + slack) << named.name;
    }
    if (optimal.pairs == repaired.pairs) {
      EXPECT_LE(o, r + slack) << named.name;
    }
    if (testing::odd_regions(s.mesh) == 0 && repaired.pairs * 2 == n) {
      EXPECT_EQ(optimal.pairs * 2, n) << named.name;
    }
  }
}

TEST(Optimal, EvenPerturbedGridsHaveAPerfectMatchingAndItIsFound) {
  // Every square of a perturbed grid stays convex below amplitude 0.25, so the squares are a perfect matching.
  for (uint32_t seed = 1; seed <= 4; ++seed) {
    const auto s = scored(testing::perturbed_grid(20, 15, 0.2, seed));
    const Pairing p = optimal_pairing(s.mesh.triangles.size(), s.sorted);
    expect_valid(p, s.sorted, "grid");
    EXPECT_EQ(2 * p.pairs, s.mesh.triangles.size()) << "seed " << seed;
  }
}

}  // namespace
}  // namespace quadify
