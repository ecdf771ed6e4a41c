// Admission decisions alone, without gRPC: what is admitted, what is refused and why, and when a place frees.
#include "admission.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

namespace quadify::server {
namespace {

AdmissionLimits limits(size_t workers, size_t max_queue, uint64_t budget = 0) {
  AdmissionLimits l;
  l.workers = workers;
  l.max_queue = max_queue;
  l.max_triangles = 1000;
  l.max_inflight_triangles = budget;
  return l;
}

bool contains(const std::optional<Refusal>& refusal, const std::string& text) {
  return refusal && refusal->message.find(text) != std::string::npos;
}

std::string text(const std::optional<Refusal>& refusal) { return refusal ? refusal->message : "admitted"; }

TEST(Admission, AdmitsTheWorkersAndTheQueueThenRefusesAsBusy) {
  Admission admission(limits(2, 3));
  for (int i = 0; i < 5; ++i) EXPECT_FALSE(admission.admit(10)) << i;  // 2 running, 3 waiting
  EXPECT_EQ(admission.in_flight(), 5u);
  const auto refusal = admission.admit(10);
  EXPECT_TRUE(contains(refusal, "server busy")) << text(refusal);
  EXPECT_EQ(refusal->reason, Refusal::Reason::kBusy);
  EXPECT_TRUE(contains(refusal, "--max-queue 3")) << text(refusal);
  admission.answered(true);
  EXPECT_FALSE(admission.admit(10));  // the freed place is taken again
}

// A call's place is free once it is answered, though gRPC still holds the call (its client may not have read the
// answer yet); its triangles stay in the budget until it is released.
TEST(Admission, AnsweredCallFreesItsPlaceAndReleasedCallItsTriangles) {
  Admission admission(limits(1, 0, 100));
  ASSERT_FALSE(admission.admit(60));
  EXPECT_TRUE(contains(admission.admit_call(), "server busy"));
  admission.answered(true);
  EXPECT_EQ(admission.in_flight(), 0u);
  ASSERT_FALSE(admission.admit_call()) << "the answered call still holds its place";
  const auto over = admission.admit_triangles(41);  // 60 + 41 > 100: the answered call's 60 still count
  EXPECT_TRUE(contains(over, "--max-inflight-triangles 100")) << text(over);
  admission.release(60);
  EXPECT_FALSE(admission.admit_triangles(41)) << "the released call's triangles still count";
}

TEST(Admission, ZeroQueueAdmitsOnlyWhatCanRunAtOnce) {
  Admission admission(limits(1, 0));
  EXPECT_FALSE(admission.admit(1));
  EXPECT_TRUE(contains(admission.admit(1), "server busy"));
}

TEST(Admission, TriangleBudgetCountsRunningAndWaitingTogether) {
  Admission admission(limits(4, 4, 100));
  EXPECT_FALSE(admission.admit(60));
  const auto over = admission.admit(41);  // 60 + 41 > 100
  EXPECT_TRUE(contains(over, "server busy")) << text(over);
  EXPECT_EQ(over->reason, Refusal::Reason::kBusy);
  EXPECT_TRUE(contains(over, "--max-inflight-triangles 100")) << text(over);
  EXPECT_FALSE(admission.admit(40));  // 60 + 40 = 100 fits
  admission.answered(true);
  admission.release(60);
  EXPECT_FALSE(admission.admit(60));
  EXPECT_EQ(admission.in_flight(), 2u);
}

TEST(Admission, RequestsThatCanNeverFitNameTheirLimitNotBusy) {
  Admission admission(limits(1, 1, 500));
  const auto too_large = admission.admit(1001);
  EXPECT_TRUE(contains(too_large, "at most 1000 per request (--max-triangles)")) << text(too_large);
  const auto over_budget = admission.admit(501);
  EXPECT_TRUE(contains(over_budget, "--max-inflight-triangles")) << text(over_budget);
  EXPECT_FALSE(contains(over_budget, "busy")) << text(over_budget);
  EXPECT_EQ(over_budget->reason, Refusal::Reason::kTooLarge);
  EXPECT_EQ(admission.in_flight(), 0u);
}

TEST(Admission, DrainRefusesNewCallsAndWaitsForTheAdmittedOnes) {
  Admission admission(limits(1, 0));
  ASSERT_FALSE(admission.admit(5));
  std::atomic<bool> drained{false};
  std::thread drainer([&] {
    EXPECT_EQ(admission.drain(std::chrono::minutes(10)), 0u);  // answered long before the grace ends
    drained = true;
  });
  // Once draining has begun every new call is refused; until the admitted one is answered, drain() waits.
  while (!contains(admission.admit(1), "shutting down")) std::this_thread::yield();
  EXPECT_FALSE(drained.load());
  admission.answered(true);
  drainer.join();
  EXPECT_TRUE(drained.load());
}

// A conversion holds the drain however long it takes; the grace counts only once none runs.
TEST(Admission, DrainWaitsForAConversionLongerThanTheGrace) {
  Admission admission(limits(1, 0));
  ASSERT_FALSE(admission.admit(5));
  std::atomic<bool> drained{false};
  std::thread drainer([&] {
    EXPECT_EQ(admission.drain(std::chrono::milliseconds(1)), 0u);
    drained = true;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // 200 graces
  EXPECT_FALSE(drained.load());
  admission.answered(true);
  drainer.join();
  EXPECT_TRUE(drained.load());
}

// A call that never sends its request holds the drain only for the grace; a request it sends after that is refused,
// not converted, since gRPC is closing the connections by then.
TEST(Admission, DrainGivesACallWaitingOnItsPeerOnlyTheGrace) {
  Admission admission(limits(1, 1));
  ASSERT_FALSE(admission.admit_call());  // admitted, its request not read yet
  EXPECT_EQ(admission.drain(std::chrono::milliseconds(20)), 1u);
  const auto late = admission.admit_triangles(5);
  EXPECT_TRUE(contains(late, "shutting down")) << text(late);
  EXPECT_EQ(late->reason, Refusal::Reason::kShuttingDown);
  admission.answered(false);
  EXPECT_EQ(admission.in_flight(), 0u);
}

// While draining, a call admitted before it began still converts when its request arrives.
TEST(Admission, DrainStillConvertsARequestThatArrivesWithinTheGrace) {
  Admission admission(limits(1, 0));
  ASSERT_FALSE(admission.admit_call());
  std::atomic<bool> drained{false};
  std::thread drainer([&] {
    EXPECT_EQ(admission.drain(std::chrono::minutes(10)), 0u);
    drained = true;
  });
  // Full (one place, taken): a new call is refused as busy until draining begins, then as shutting down.
  while (!contains(admission.admit_call(), "shutting down")) std::this_thread::yield();
  EXPECT_FALSE(admission.admit_triangles(5));  // its request arrived: it converts
  EXPECT_FALSE(drained.load());
  admission.answered(true);
  drainer.join();
  EXPECT_TRUE(drained.load());
}

}  // namespace
}  // namespace quadify::server
