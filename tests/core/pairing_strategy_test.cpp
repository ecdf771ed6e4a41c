#include "quadify/pairing_strategy.hpp"

#include <gtest/gtest.h>

#include <set>

#include "fixtures.hpp"
#include "pairing_checks.hpp"
#include "quadify/pipeline.hpp"

namespace quadify {
namespace {

TEST(PairingStrategies, TheTableHasEveryStrategyOnceWithItsOwnName) {
  std::set<PairingStrategy> strategies;
  std::set<std::string_view> names;
  for (const PairingStrategyInfo& info : pairing_strategies()) {
    EXPECT_TRUE(strategies.insert(info.strategy).second) << info.name;
    EXPECT_TRUE(names.insert(info.name).second) << info.name;
    EXPECT_NE(info.run, nullptr) << info.name;
    EXPECT_FALSE(info.summary.empty()) << info.name;
    EXPECT_EQ(find_pairing_strategy(info.strategy), &info);
  }
  for (PairingStrategy s : {PairingStrategy::kGreedy, PairingStrategy::kRepair, PairingStrategy::kOptimal})
    EXPECT_TRUE(strategies.count(s)) << static_cast<int>(s);
  EXPECT_EQ(find_pairing_strategy(static_cast<PairingStrategy>(99)), nullptr);
}

// Every entry, run through the one signature on every irregular fixture, gives a valid pairing (mutual, pairs
// counted, only candidates: what a strategy that says all_candidates promises).
TEST(PairingStrategies, EveryEntryGivesAValidPairingThroughTheOneSignature) {
  for (const auto& [name, input] : testing::irregular_meshes()) {
    const testing::Scored s = testing::scored(input);
    size_t greedy_pairs = 0;
    for (const PairingStrategyInfo& info : pairing_strategies()) {
      const PairingResult r = info.run({s.mesh, s.adjacency, s.sorted, 2.0, {}, 1});
      const std::string what = name + " " + std::string(info.name);
      ASSERT_EQ(r.pairing.mate.size(), s.mesh.triangles.size()) << what;
      testing::expect_valid(r.pairing, s.sorted, what);
      if (info.strategy == PairingStrategy::kGreedy) greedy_pairs = r.pairing.pairs;
      if (info.strategy != PairingStrategy::kGreedy) {
        EXPECT_GE(r.pairing.pairs, greedy_pairs) << what;
      }
    }
  }
}

TEST(PairingStrategies, AValueThatNamesNoStrategyIsAnOptionFault) {
  ConvertOptions options;
  options.pairing = static_cast<PairingStrategy>(7);
  const ConvertResult r = convert(testing::structured_grid(2, 2), options);
  ASSERT_EQ(r.status.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(r.status.message().find("pairing"), std::string::npos) << r.status.message();
}

}  // namespace
}  // namespace quadify
