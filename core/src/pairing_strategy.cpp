#include "quadify/pairing_strategy.hpp"

#include <array>

#include "quadify/option_names.hpp"

namespace quadify {
namespace {

constexpr std::array kStrategies{
    PairingStrategyInfo{"greedy", PairingStrategy::kGreedy, &greedy_strategy,
                        "Figure 6: candidates in order of score, each kept while both triangles are free"},
    PairingStrategyInfo{"repair", PairingStrategy::kRepair, &repair_strategy,
                        "greedy, then leftover triangles paired along bounded alternating paths"},
    PairingStrategyInfo{"optimal", PairingStrategy::kOptimal, &optimal_strategy,
                        "the most pairs, and among those the least total score (weighted blossom)"},
};

// The names of the table above, for option_names<PairingStrategy>() (so that a strategy is named in one place).
constexpr auto kNames = [] {
  std::array<OptionName<PairingStrategy>, kStrategies.size()> names{};
  for (size_t k = 0; k < kStrategies.size(); ++k) names[k] = {kStrategies[k].name, kStrategies[k].strategy};
  return names;
}();

}  // namespace

template <>
std::span<const OptionName<PairingStrategy>> option_names() {
  return kNames;
}

std::span<const PairingStrategyInfo> pairing_strategies() { return kStrategies; }

const PairingStrategyInfo* find_pairing_strategy(PairingStrategy strategy) {
  for (const PairingStrategyInfo& info : kStrategies)
    if (info.strategy == strategy) return &info;
  return nullptr;
}

}  // namespace quadify
