// Unit tests: executing timepoints and advancing now.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "stn/network.h"

namespace sextant::stn {
namespace {

using ::testing::HasSubstr;

class StnExecutionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    start_ = net_.AddTimepoint("dive start");
    end_ = net_.AddTimepoint("dive end");
    surface_ = net_.AddTimepoint("surface");
    ASSERT_TRUE(net_.AddConstraint(kOrigin, start_, 10, 100, "release").ok());
    duration_ = *net_.AddConstraint(start_, end_, 30, 40, "dive duration");
    ASSERT_TRUE(net_.AddConstraint(end_, surface_, 5, kInfinity, "ascent").ok());
  }
  Network net_;
  TimepointId start_, end_, surface_;
  ConstraintId duration_;
};

TEST_F(StnExecutionTest, ExecuteFixesTheTimepointAndPropagates) {
  ASSERT_TRUE(net_.Execute(start_, 20).ok());
  EXPECT_TRUE(net_.IsExecuted(start_));
  EXPECT_EQ(net_.bounds(start_), (Bounds{20, 20}));
  EXPECT_EQ(net_.bounds(end_), (Bounds{50, 60}));
  EXPECT_EQ(net_.bounds(surface_), (Bounds{55, kInfinity}));
  // An execution is not a constraint: it supports nothing in LowerBoundSupport.
  EXPECT_TRUE(net_.LowerBoundSupport(start_).empty());
  ASSERT_EQ(net_.LowerBoundSupport(end_).size(), 1u);
  EXPECT_EQ(net_.LowerBoundSupport(end_)[0].via, (ConstraintSide{duration_, Side::kMin}));
}

TEST_F(StnExecutionTest, ExecutionThatContradictsTheNetworkIsRefused) {
  ASSERT_TRUE(net_.Execute(start_, 20).ok());
  Conflict conflict;
  const absl::Status status = net_.Execute(end_, 45, &conflict);
  ASSERT_EQ(status.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(status.message(), HasSubstr("executing dive end at 45"));
  EXPECT_THAT(status.message(), HasSubstr("'dive duration' (dive end - dive start >= 30)"));
  EXPECT_THAT(status.message(), HasSubstr("the execution of dive start at 20"));
  ASSERT_EQ(conflict.cycle.size(), 3u);
  EXPECT_EQ(conflict.cycle[0], (ConstraintSide{kExecution, Side::kMax}));  // end <= 45
  EXPECT_FALSE(net_.IsExecuted(end_));
  EXPECT_EQ(net_.bounds(end_), (Bounds{50, 60}));
  // The caller repairs and executes again.
  ASSERT_TRUE(net_.RemoveConstraint(duration_).ok());
  ASSERT_TRUE(net_.Execute(end_, 45).ok());
  EXPECT_EQ(net_.bounds(surface_), (Bounds{50, kInfinity}));
}

TEST_F(StnExecutionTest, BadExecutionsAreRefused) {
  EXPECT_EQ(net_.Execute(kOrigin, 0).code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(net_.Execute(17, 0).code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(net_.Execute(start_, kInfinity).code(), absl::StatusCode::kInvalidArgument);
  ASSERT_TRUE(net_.Execute(start_, 15).ok());
  const absl::Status twice = net_.Execute(start_, 15);
  EXPECT_EQ(twice.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(twice.message(), HasSubstr("dive start was already executed at 15"));
}

TEST_F(StnExecutionTest, AdvanceNowRaisesLowerBoundsOfWhatIsNotExecuted) {
  ASSERT_TRUE(net_.AdvanceNow(5).ok());
  EXPECT_EQ(net_.now(), 5);
  EXPECT_EQ(net_.bounds(start_), (Bounds{10, 100}));  // already later than now
  EXPECT_FALSE(net_.LowerBoundFromNow(start_));
  auto overdue = net_.AdvanceNow(25);
  ASSERT_TRUE(overdue.ok());
  EXPECT_TRUE(overdue->empty());
  EXPECT_EQ(net_.bounds(start_), (Bounds{25, 100}));
  EXPECT_TRUE(net_.LowerBoundFromNow(start_));
  EXPECT_EQ(net_.bounds(end_), (Bounds{55, 140}));
  EXPECT_FALSE(net_.LowerBoundFromNow(end_));
  EXPECT_FALSE(net_.LowerBoundFromNow(kOrigin));
  // A timepoint added now cannot be in the past.
  const TimepointId later = net_.AddTimepoint("new goal");
  EXPECT_EQ(net_.bounds(later), (Bounds{25, kInfinity}));
  // now never goes back.
  const auto back = net_.AdvanceNow(24);
  EXPECT_EQ(back.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(back.status().message(), HasSubstr("now is 25 and cannot go back to 24"));
  EXPECT_EQ(net_.AdvanceNow(kInfinity).status().code(), absl::StatusCode::kInvalidArgument);
}

// The fixture's dive waiting past its release (10): its start follows now, and so do the end
// and the surfacing after it. A window on the surfacing (not before 80) holds it until the
// waiting dive overtakes it: start + 30 + 5 > 80 once now passes 45.
TEST_F(StnExecutionTest, BoundsBehindAWaitingStepFollowNowUntilExecuted) {
  ASSERT_TRUE(net_.AddConstraint(kOrigin, surface_, 80, kInfinity, "surfacing window").ok());
  ASSERT_TRUE(net_.AdvanceNow(20).ok());
  EXPECT_EQ(net_.lb(start_), 20);
  EXPECT_EQ(net_.lb(end_), 50);
  EXPECT_EQ(net_.lb(surface_), 80);
  EXPECT_TRUE(net_.LowerBoundFollowsNow(start_));
  EXPECT_TRUE(net_.LowerBoundFollowsNow(end_));
  EXPECT_FALSE(net_.LowerBoundFollowsNow(surface_));  // the window holds it
  for (Time now = 21; now <= 60; ++now) {
    const uint64_t epoch = net_.LowerBoundEpoch();
    ASSERT_TRUE(net_.AdvanceNow(now).ok());
    EXPECT_NE(net_.LowerBoundEpoch(), epoch) << "lower bounds moved at " << now;
    EXPECT_EQ(net_.lb(start_), now);
    EXPECT_EQ(net_.lb(end_), now + 30);
    EXPECT_EQ(net_.lb(surface_), std::max<Time>(80, now + 35)) << now;
    EXPECT_EQ(net_.LowerBoundFollowsNow(surface_), now > 45) << now;
  }
  // Executed: nothing follows now any more, and a clock step moves no bound.
  ASSERT_TRUE(net_.Execute(start_, 60).ok());
  EXPECT_FALSE(net_.LowerBoundFollowsNow(end_));
  EXPECT_FALSE(net_.LowerBoundFollowsNow(surface_));
  const uint64_t epoch = net_.LowerBoundEpoch();
  ASSERT_TRUE(net_.AdvanceNow(70).ok());
  EXPECT_EQ(net_.LowerBoundEpoch(), epoch);
  EXPECT_EQ(net_.bounds(end_), (Bounds{90, 100}));
  EXPECT_EQ(net_.lb(surface_), 95);
}

TEST_F(StnExecutionTest, OverdueTimepointsAreReportedNotMoved) {
  ASSERT_TRUE(net_.Execute(start_, 20).ok());
  auto overdue = net_.AdvanceNow(70);
  ASSERT_TRUE(overdue.ok());
  ASSERT_EQ(overdue->size(), 1u);
  const Network::Overdue& o = (*overdue)[0];
  EXPECT_EQ(o.timepoint, end_);
  EXPECT_EQ(o.ub, 60);
  EXPECT_EQ(o.bounded_by, (std::vector<ConstraintSide>{{kExecution, Side::kMax},
                                                        {duration_, Side::kMax}}));
  EXPECT_EQ(net_.bounds(end_), (Bounds{50, 60}));     // not moved
  EXPECT_EQ(net_.bounds(surface_), (Bounds{70, kInfinity}));  // moved
  // Late observation of the overdue end: accepted when it fits its bounds.
  ASSERT_TRUE(net_.Execute(end_, 58).ok());
  auto again = net_.AdvanceNow(71);
  ASSERT_TRUE(again.ok());
  EXPECT_TRUE(again->empty());
}

TEST_F(StnExecutionTest, LateObservationLoosensWhatNowHeldUp) {
  ASSERT_TRUE(net_.AdvanceNow(50).ok());
  EXPECT_EQ(net_.bounds(end_), (Bounds{80, 140}));
  // The start actually happened at 12, reported late.
  ASSERT_TRUE(net_.Execute(start_, 12).ok());
  EXPECT_EQ(net_.bounds(start_), (Bounds{12, 12}));
  EXPECT_EQ(net_.bounds(end_), (Bounds{50, 52}));
  EXPECT_TRUE(net_.LowerBoundFromNow(end_));
}

TEST_F(StnExecutionTest, UndoRestoresExecutionsAndNow) {
  const Network::Checkpoint c = net_.MakeCheckpoint();
  ASSERT_TRUE(net_.AdvanceNow(30).ok());
  ASSERT_TRUE(net_.Execute(start_, 30).ok());
  ASSERT_TRUE(net_.Undo(c).ok());
  EXPECT_EQ(net_.now(), -kInfinity);
  EXPECT_FALSE(net_.IsExecuted(start_));
  EXPECT_EQ(net_.bounds(start_), (Bounds{10, 100}));
  EXPECT_EQ(net_.bounds(end_), (Bounds{40, 140}));
}

}  // namespace
}  // namespace sextant::stn
