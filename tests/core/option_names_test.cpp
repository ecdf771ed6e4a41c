#include "quadify/option_names.hpp"

#include <gtest/gtest.h>

#include <set>

#include "quadify/pairing_strategy.hpp"

namespace quadify {
namespace {

// Each table: names unique and non-empty, values unique, and name → value → name the identity.
template <typename Enum>
void expect_consistent_table(size_t expected_size) {
  const auto table = option_names<Enum>();
  EXPECT_EQ(table.size(), expected_size) << option_title<Enum>();
  std::set<std::string_view> names;
  std::set<Enum> values;
  for (const OptionName<Enum>& entry : table) {
    EXPECT_FALSE(entry.name.empty());
    EXPECT_TRUE(names.insert(entry.name).second) << entry.name;
    EXPECT_TRUE(values.insert(entry.value).second) << entry.name;
    EXPECT_EQ(parse_option<Enum>(entry.name), entry.value) << entry.name;
    EXPECT_EQ(option_name(entry.value), entry.name);
  }
  EXPECT_EQ(parse_option<Enum>("no-such-value"), std::nullopt);
  EXPECT_FALSE(option_title<Enum>().empty());
}

TEST(OptionNames, EveryTableIsConsistent) {
  expect_consistent_table<PairingStrategy>(3);
  expect_consistent_table<SmoothingMethod>(2);
  expect_consistent_table<Averaging>(2);
  expect_consistent_table<FieldSource>(7);
  expect_consistent_table<numerical::LinearSolver>(4);
}

TEST(OptionNames, TheNamesTheClientAndTheDocumentationUse) {
  EXPECT_EQ(parse_option<PairingStrategy>("greedy"), PairingStrategy::kGreedy);
  EXPECT_EQ(parse_option<PairingStrategy>("repair"), PairingStrategy::kRepair);
  EXPECT_EQ(parse_option<PairingStrategy>("optimal"), PairingStrategy::kOptimal);
  EXPECT_EQ(parse_option<SmoothingMethod>("guarded"), SmoothingMethod::kGuarded);
  EXPECT_EQ(parse_option<SmoothingMethod>("laplacian"), SmoothingMethod::kLaplacian);
  EXPECT_EQ(parse_option<Averaging>("cross"), Averaging::kCross);
  EXPECT_EQ(parse_option<Averaging>("paper"), Averaging::kPaper);
  EXPECT_EQ(parse_option<FieldSource>("boundary-laplace"), FieldSource::kBoundaryLaplace);
  EXPECT_EQ(parse_option<FieldSource>("attached"), FieldSource::kAttached);
  EXPECT_EQ(parse_option<FieldSource>("direction"), FieldSource::kDirection);
  EXPECT_EQ(parse_option<PairingStrategy>("Greedy"), std::nullopt);  // exact names only
}

TEST(OptionNames, PairingNamesComeFromTheStrategyTable) {
  const auto strategies = pairing_strategies();
  const auto names = option_names<PairingStrategy>();
  ASSERT_EQ(names.size(), strategies.size());
  for (size_t k = 0; k < names.size(); ++k) {
    EXPECT_EQ(names[k].name, strategies[k].name);
    EXPECT_EQ(names[k].value, strategies[k].strategy);
  }
}

TEST(OptionNames, AnUnknownNameIsAFaultThatListsTheValidOnes) {
  SmoothingMethod method = SmoothingMethod::kGuarded;
  const Status bad = parse_option<SmoothingMethod>("jacobi", method);
  EXPECT_EQ(bad.code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(bad.message(), "smoothing: 'jacobi' is not one of guarded or laplacian");
  EXPECT_EQ(option_names_text<PairingStrategy>(), "greedy, repair or optimal");
  EXPECT_EQ(method, SmoothingMethod::kGuarded);  // untouched
  ASSERT_TRUE(parse_option<SmoothingMethod>("laplacian", method).is_ok());
  EXPECT_EQ(method, SmoothingMethod::kLaplacian);
  EXPECT_EQ(option_name_list<Averaging>(), (std::vector<std::string>{"cross", "paper"}));
  EXPECT_EQ(option_name(static_cast<Averaging>(9)), "?");
}

}  // namespace
}  // namespace quadify
