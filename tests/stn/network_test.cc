// Unit tests: building the network, consistency, conflicts, checkpoints.

#include "stn/network.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

namespace sextant::stn {
namespace {

using ::testing::HasSubstr;

std::vector<Bounds> AllBounds(const Network& net) {
  std::vector<Bounds> all;
  for (TimepointId t = 0; t < net.num_timepoints(); ++t) all.push_back(net.bounds(t));
  return all;
}

TEST(StnNetworkTest, StartsWithTheOriginFixedAtZero) {
  Network net;
  EXPECT_EQ(net.num_timepoints(), 1);
  EXPECT_EQ(net.bounds(kOrigin), (Bounds{0, 0}));
  EXPECT_EQ(net.name(kOrigin), "origin");
  EXPECT_EQ(net.num_constraint_ids(), 0);
  EXPECT_EQ(net.now(), -kInfinity);
}

TEST(StnNetworkTest, NewTimepointIsUnbounded) {
  Network net;
  const TimepointId a = net.AddTimepoint("a");
  EXPECT_EQ(a, 1);
  EXPECT_EQ(net.name(a), "a");
  EXPECT_EQ(net.bounds(a), (Bounds{-kInfinity, kInfinity}));
}

TEST(StnNetworkTest, BoundsPropagateAlongChains) {
  Network net;
  const TimepointId a = net.AddTimepoint("a");
  const TimepointId b = net.AddTimepoint("b");
  const TimepointId c = net.AddTimepoint("c");
  ASSERT_TRUE(net.AddConstraint(b, c, 1, 2, "b to c").ok());
  ASSERT_TRUE(net.AddConstraint(a, b, 5, 5, "duration").ok());
  EXPECT_EQ(net.bounds(c), (Bounds{-kInfinity, kInfinity}));  // not tied to the origin yet
  ASSERT_TRUE(net.AddConstraint(kOrigin, a, 10, 20, "window").ok());
  EXPECT_EQ(net.bounds(a), (Bounds{10, 20}));
  EXPECT_EQ(net.bounds(b), (Bounds{15, 25}));
  EXPECT_EQ(net.bounds(c), (Bounds{16, 27}));
  // A deadline on c tightens everything before it.
  ASSERT_TRUE(net.AddConstraint(kOrigin, c, -kInfinity, 18, "deadline").ok());
  EXPECT_EQ(net.bounds(c), (Bounds{16, 18}));
  EXPECT_EQ(net.bounds(b), (Bounds{15, 17}));
  EXPECT_EQ(net.bounds(a), (Bounds{10, 12}));
}

TEST(StnNetworkTest, InvalidConstraintsAreRefusedWithTheReason) {
  Network net;
  const TimepointId a = net.AddTimepoint("a");
  auto unknown = net.AddConstraint(a, 7, 0, 1, "x");
  EXPECT_EQ(unknown.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(unknown.status().message(), HasSubstr("unknown timepoint 7"));
  auto negative = net.AddConstraint(-1, a, 0, 1, "x");
  EXPECT_EQ(negative.status().code(), absl::StatusCode::kInvalidArgument);
  auto reversed = net.AddConstraint(kOrigin, a, 5, 3, "window");
  EXPECT_EQ(reversed.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(reversed.status().message(), HasSubstr("'window'"));
  EXPECT_THAT(reversed.status().message(), HasSubstr("a in [5, 3] has min > max"));
  auto never = net.AddConstraint(kOrigin, a, kInfinity, kInfinity, "never");
  EXPECT_EQ(never.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(never.status().message(), HasSubstr("infinite minimum"));
  EXPECT_EQ(net.num_constraint_ids(), 0);
  EXPECT_EQ(net.bounds(a), (Bounds{-kInfinity, kInfinity}));
}

TEST(StnNetworkTest, InconsistentConstraintIsRefusedAndExplained) {
  Network net;
  const TimepointId a = net.AddTimepoint("start");
  const TimepointId b = net.AddTimepoint("end");
  const ConstraintId window = *net.AddConstraint(kOrigin, a, 10, 20, "window");
  const ConstraintId duration = *net.AddConstraint(a, b, 5, 5, "duration");
  const std::vector<Bounds> before = AllBounds(net);
  Conflict conflict;
  auto result = net.AddConstraint(kOrigin, b, 0, 12, "deadline", &conflict);
  ASSERT_EQ(result.status().code(), absl::StatusCode::kFailedPrecondition);
  // The cycle: the deadline's max, the duration's min, the window's min.
  ASSERT_EQ(conflict.cycle.size(), 3u);
  EXPECT_EQ(conflict.cycle[0], (ConstraintSide{kCandidate, Side::kMax}));
  EXPECT_EQ(conflict.cycle[1], (ConstraintSide{duration, Side::kMin}));
  EXPECT_EQ(conflict.cycle[2], (ConstraintSide{window, Side::kMin}));
  Time sum = 0;
  for (const CycleEdge& e : conflict.edges) sum += e.weight;
  EXPECT_EQ(sum, 12 - 5 - 10);
  EXPECT_EQ(conflict.message, result.status().message());
  EXPECT_THAT(conflict.message, HasSubstr("constraint 'deadline' (end in [0, 12])"));
  EXPECT_THAT(conflict.message, HasSubstr("'duration' (end - start >= 5)"));
  EXPECT_THAT(conflict.message, HasSubstr("'window' (start >= 10)"));
  EXPECT_THAT(conflict.message, HasSubstr("sums to -3"));
  // Nothing changed.
  EXPECT_EQ(AllBounds(net), before);
  EXPECT_EQ(net.num_constraint_ids(), 2);
  // The next id is the one the refused constraint would have had.
  EXPECT_EQ(*net.AddConstraint(kOrigin, b, 0, 30, "deadline"), 2);
}

TEST(StnNetworkTest, CyclesAwayFromTheOriginAreDetectedExactly) {
  Network net;
  const TimepointId a = net.AddTimepoint("a");
  const TimepointId b = net.AddTimepoint("b");
  const TimepointId c = net.AddTimepoint("c");
  ASSERT_TRUE(net.AddConstraint(a, b, 1000000, kInfinity, "ab").ok());
  ASSERT_TRUE(net.AddConstraint(b, c, 1000000, kInfinity, "bc").ok());
  // c - a >= 2000000, so c - a <= 1999999 closes a cycle of weight -1 among unbounded points.
  Conflict conflict;
  auto refused = net.AddConstraint(a, c, -kInfinity, 1999999, "ca", &conflict);
  ASSERT_EQ(refused.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_EQ(conflict.cycle.size(), 3u);
  EXPECT_THAT(conflict.message, HasSubstr("sums to -1"));
  EXPECT_TRUE(net.AddConstraint(a, c, -kInfinity, 2000000, "ca").ok());
  EXPECT_EQ(net.bounds(c), (Bounds{-kInfinity, kInfinity}));
}

TEST(StnNetworkTest, SelfLoopsHoldOnlyWhenTheyContainZero) {
  Network net;
  const TimepointId a = net.AddTimepoint("a");
  EXPECT_TRUE(net.AddConstraint(a, a, -1, 5, "fine").ok());
  Conflict conflict;
  EXPECT_EQ(net.AddConstraint(a, a, 1, 2, "impossible", &conflict).status().code(),
            absl::StatusCode::kFailedPrecondition);
  EXPECT_EQ(conflict.cycle, (std::vector<ConstraintSide>{{kCandidate, Side::kMin}}));
}

TEST(StnNetworkTest, HugeFiniteTimesNeverOverflow) {
  Network net;
  TimepointId prev = kOrigin;
  for (int i = 0; i < 6; ++i) {
    const TimepointId t = net.AddTimepoint();
    ASSERT_TRUE(net.AddConstraint(prev, t, kMaxFinite, kMaxFinite, "big").ok());
    prev = t;
  }
  EXPECT_EQ(net.bounds(1), (Bounds{kMaxFinite, kMaxFinite}));
  EXPECT_EQ(net.bounds(3), (Bounds{3 * kMaxFinite, 3 * kMaxFinite}));
  // Beyond kInfinity a bound reads as infinite (documented), but stays exact inside: a
  // deadline that contradicts it is still refused.
  EXPECT_EQ(net.bounds(6).lb, kInfinity);
  EXPECT_EQ(net.AddConstraint(kOrigin, prev, -kInfinity, kMaxFinite, "short").status().code(),
            absl::StatusCode::kFailedPrecondition);
  EXPECT_EQ(net.Distance(1, 3), 2 * kMaxFinite);
  EXPECT_EQ(net.Distance(3, 1), -2 * kMaxFinite);
}

TEST(StnNetworkTest, UndoRestoresEverything) {
  Network net;
  const TimepointId a = net.AddTimepoint("a");
  ASSERT_TRUE(net.AddConstraint(kOrigin, a, 0, 100, "a window").ok());
  const std::vector<Bounds> base = AllBounds(net);
  const Network::Checkpoint c1 = net.MakeCheckpoint();
  const TimepointId b = net.AddTimepoint("b");
  ASSERT_TRUE(net.AddConstraint(a, b, 10, 20, "ab").ok());
  ASSERT_TRUE(net.AddConstraint(kOrigin, b, 0, 50, "b deadline").ok());
  const std::vector<Bounds> middle = AllBounds(net);
  const Network::Checkpoint c2 = net.MakeCheckpoint();
  ASSERT_TRUE(net.AddConstraint(kOrigin, a, 30, 35, "late").ok());
  ASSERT_TRUE(net.RemoveConstraint(0).ok());
  ASSERT_TRUE(net.Undo(c2).ok());
  EXPECT_EQ(AllBounds(net), middle);
  EXPECT_TRUE(net.IsActive(0));
  EXPECT_EQ(net.num_constraint_ids(), 3);
  // Undo to the same checkpoint again is fine (a search tries the next alternative).
  ASSERT_TRUE(net.AddConstraint(kOrigin, a, 1, 2, "early").ok());
  ASSERT_TRUE(net.Undo(c2).ok());
  EXPECT_EQ(AllBounds(net), middle);
  ASSERT_TRUE(net.Undo(c1).ok());
  EXPECT_EQ(AllBounds(net), base);
  EXPECT_EQ(net.num_timepoints(), 2);
  EXPECT_EQ(net.num_constraint_ids(), 1);
  EXPECT_FALSE(net.IsActive(1));
  // c2 was taken after c1, which was undone: it is gone.
  const absl::Status stale = net.Undo(c2);
  EXPECT_EQ(stale.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(stale.message(), HasSubstr("unknown checkpoint"));
  EXPECT_EQ(net.Undo(-5).code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(AllBounds(net), base);
}

TEST(StnNetworkTest, ReleasedCheckpointsKeepTheChangesAndFreeTheTrail) {
  Network net;
  std::vector<TimepointId> chain = {kOrigin};
  for (int i = 0; i < 200; ++i) chain.push_back(net.AddTimepoint("t"));
  const size_t before = net.MemoryBytes();
  const Network::Checkpoint outer = net.MakeCheckpoint();
  for (size_t i = 1; i < chain.size(); ++i) {
    ASSERT_TRUE(net.AddConstraint(chain[i - 1], chain[i], 1, 5, "step").ok());
  }
  // Every bound of the chain moves again when its deadline arrives: a long trail.
  const Network::Checkpoint inner = net.MakeCheckpoint();
  ASSERT_TRUE(net.AddConstraint(kOrigin, chain.back(), 0, 300, "deadline").ok());
  const std::vector<Bounds> done = AllBounds(net);
  const size_t with_trail = net.MemoryBytes();
  EXPECT_EQ(net.num_checkpoints(), 2);
  // Releasing the outer one keeps the inner one valid.
  ASSERT_TRUE(net.Release(outer).ok());
  EXPECT_EQ(net.num_checkpoints(), 1);
  EXPECT_EQ(AllBounds(net), done);
  ASSERT_TRUE(net.Undo(inner).ok());
  EXPECT_EQ(net.ub(chain.back()), 1000);
  EXPECT_EQ(net.num_constraint_ids(), 200);
  // Released, nothing can be undone any more: the trail is gone, the network stays.
  ASSERT_TRUE(net.Release(inner).ok());
  EXPECT_EQ(net.num_checkpoints(), 0);
  EXPECT_EQ(net.ub(chain.back()), 1000);
  EXPECT_LT(net.MemoryBytes(), with_trail);
  EXPECT_GT(net.MemoryBytes(), before);
  const absl::Status again = net.Release(inner);
  EXPECT_EQ(again.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(again.message(), HasSubstr("unknown checkpoint"));
  EXPECT_EQ(net.Undo(inner).code(), absl::StatusCode::kInvalidArgument);
}

TEST(StnNetworkTest, ExpectedTimesAreHintsOnly) {
  // The same chain entered with and without (even wrong) expected times: the same bounds, the
  // same refusals; only the work inside differs.
  for (const Time skew : {Time{0}, Time{-7}, Time{1000}}) {
    Network plain, hinted;
    ASSERT_TRUE(hinted.AdvanceNow(3).ok());
    ASSERT_TRUE(plain.AdvanceNow(3).ok());
    std::vector<TimepointId> p = {kOrigin}, h = {kOrigin};
    for (int i = 1; i <= 50; ++i) {
      p.push_back(plain.AddTimepoint("t"));
      h.push_back(hinted.AddTimepoint("t", 4 * i + skew));
      ASSERT_TRUE(plain.AddConstraint(p[i - 1], p[i], 2, 6, "step").ok());
      ASSERT_TRUE(hinted.AddConstraint(h[i - 1], h[i], 2, 6, "step").ok());
    }
    ASSERT_TRUE(plain.AddConstraint(kOrigin, p.back(), 0, 150, "deadline").ok());
    ASSERT_TRUE(hinted.AddConstraint(kOrigin, h.back(), 0, 150, "deadline").ok());
    EXPECT_EQ(AllBounds(hinted), AllBounds(plain)) << "skew " << skew;
    EXPECT_EQ(plain.AddConstraint(kOrigin, p.back(), 0, 100, "too early").status().code(),
              absl::StatusCode::kFailedPrecondition);
    EXPECT_EQ(hinted.AddConstraint(kOrigin, h.back(), 0, 100, "too early").status().code(),
              absl::StatusCode::kFailedPrecondition);
    EXPECT_EQ(AllBounds(hinted), AllBounds(plain));
  }
}

TEST(StnNetworkTest, CopiesAreIndependent) {
  Network net;
  const TimepointId a = net.AddTimepoint("a");
  ASSERT_TRUE(net.AddConstraint(kOrigin, a, 0, 10, "w").ok());
  Network copy = net;
  ASSERT_TRUE(copy.AddConstraint(kOrigin, a, 5, 10, "later").ok());
  EXPECT_EQ(net.bounds(a), (Bounds{0, 10}));
  EXPECT_EQ(copy.bounds(a), (Bounds{5, 10}));
  Network moved = std::move(copy);
  EXPECT_EQ(moved.bounds(a), (Bounds{5, 10}));
}

TEST(StnNetworkTest, UnknownIdsAnswerSafely) {
  Network net;
  EXPECT_EQ(net.bounds(42), Bounds{});
  EXPECT_EQ(net.name(42), "");
  EXPECT_FALSE(net.IsActive(42));
  EXPECT_EQ(net.constraint(42).label, "");
  EXPECT_FALSE(net.IsExecuted(-1));
}

// The owner's words for times (a mission's clock): explanations print no raw ticks. A bound
// from the origin is a time, a bound between two timepoints a duration; copies keep the format.
TEST(StnNetworkTest, ExplanationsWriteTimesWithTheOwnersFormat) {
  Network net;
  auto format = std::make_shared<TimeFormat>();
  format->time = [](Time t) { return "T" + std::to_string(t); };
  format->duration = [](Time d) { return "D" + std::to_string(d); };
  net.SetTimeFormat(format);
  const TimepointId a = net.AddTimepoint("start");
  const TimepointId b = net.AddTimepoint("end");
  ASSERT_TRUE(net.AddConstraint(kOrigin, a, 10, 20, "window").ok());
  ASSERT_TRUE(net.AddConstraint(a, b, 5, 5, "duration").ok());
  const Network copy = net;
  Conflict conflict;
  ASSERT_FALSE(copy.time_format().time == nullptr);
  Network other = copy;
  auto refused = other.AddConstraint(kOrigin, b, 0, 12, "deadline", &conflict);
  ASSERT_FALSE(refused.ok());
  EXPECT_THAT(conflict.message, HasSubstr("constraint 'deadline' (end in [T0, T12])"));
  EXPECT_THAT(conflict.message, HasSubstr("'duration' (end - start >= D5)"));
  EXPECT_THAT(conflict.message, HasSubstr("'window' (start >= T10)"));
  EXPECT_THAT(conflict.message, HasSubstr("sums to D-3"));
  ASSERT_TRUE(other.Execute(a, 15).ok());
  const absl::Status late = other.Execute(b, 40);
  EXPECT_THAT(late.message(), HasSubstr("executing end at T40"));
  EXPECT_THAT(late.message(), HasSubstr("the execution of start at T15"));
  // Without a format: ticks, as before.
  Network plain;
  const TimepointId p = plain.AddTimepoint("p");
  ASSERT_TRUE(plain.AddConstraint(kOrigin, p, 0, 3, "by 3").ok());
  EXPECT_THAT(plain.Execute(p, 4).message(), HasSubstr("executing p at 4"));
}

}  // namespace
}  // namespace sextant::stn
