// Unit tests: removing constraints.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "stn/network.h"

namespace sextant::stn {
namespace {

using ::testing::HasSubstr;

TEST(StnRemovalTest, BoundsLoosenWhereTheyDependedOnTheConstraint) {
  Network net;
  const TimepointId a = net.AddTimepoint("a");
  const TimepointId b = net.AddTimepoint("b");
  const TimepointId c = net.AddTimepoint("c");
  const TimepointId d = net.AddTimepoint("d");
  ASSERT_TRUE(net.AddConstraint(kOrigin, a, 10, 20, "a window").ok());
  const ConstraintId ab = *net.AddConstraint(a, b, 5, 6, "ab");
  ASSERT_TRUE(net.AddConstraint(b, c, 3, 3, "bc").ok());
  ASSERT_TRUE(net.AddConstraint(kOrigin, c, 12, kInfinity, "c release").ok());
  ASSERT_TRUE(net.AddConstraint(kOrigin, d, 1, 2, "d window").ok());
  EXPECT_EQ(net.bounds(c), (Bounds{18, 29}));
  ASSERT_TRUE(net.RemoveConstraint(ab).ok());
  EXPECT_FALSE(net.IsActive(ab));
  EXPECT_EQ(net.bounds(a), (Bounds{10, 20}));
  EXPECT_EQ(net.bounds(b), (Bounds{9, kInfinity}));   // b = c - 3, c >= 12
  EXPECT_EQ(net.bounds(c), (Bounds{12, kInfinity}));
  EXPECT_EQ(net.bounds(d), (Bounds{1, 2}));
}

TEST(StnRemovalTest, RemovingTheConflictingConstraintLetsTheOtherIn) {
  Network net;
  const TimepointId a = net.AddTimepoint("a");
  const ConstraintId early = *net.AddConstraint(kOrigin, a, 0, 10, "early");
  ASSERT_FALSE(net.AddConstraint(kOrigin, a, 20, 30, "late").ok());
  ASSERT_TRUE(net.RemoveConstraint(early).ok());
  ASSERT_TRUE(net.AddConstraint(kOrigin, a, 20, 30, "late").ok());
  EXPECT_EQ(net.bounds(a), (Bounds{20, 30}));
}

TEST(StnRemovalTest, RemovingTwiceOrUnknownIsNotFound) {
  Network net;
  const TimepointId a = net.AddTimepoint("a");
  const ConstraintId id = *net.AddConstraint(kOrigin, a, 0, 10, "w");
  ASSERT_TRUE(net.RemoveConstraint(id).ok());
  const absl::Status twice = net.RemoveConstraint(id);
  EXPECT_EQ(twice.code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(twice.message(), HasSubstr("constraint 0 was already removed"));
  const absl::Status unknown = net.RemoveConstraint(9);
  EXPECT_EQ(unknown.code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(unknown.message(), HasSubstr("constraint 9 does not exist"));
  // The removed constraint is still described.
  EXPECT_EQ(net.constraint(id).label, "w");
}

TEST(StnRemovalTest, RemovalUnderACheckpointIsUndone) {
  Network net;
  const TimepointId a = net.AddTimepoint("a");
  const TimepointId b = net.AddTimepoint("b");
  const ConstraintId w = *net.AddConstraint(kOrigin, a, 4, 8, "w");
  ASSERT_TRUE(net.AddConstraint(a, b, 1, 1, "ab").ok());
  const Network::Checkpoint c = net.MakeCheckpoint();
  ASSERT_TRUE(net.RemoveConstraint(w).ok());
  EXPECT_EQ(net.bounds(b), (Bounds{-kInfinity, kInfinity}));
  ASSERT_TRUE(net.Undo(c).ok());
  EXPECT_TRUE(net.IsActive(w));
  EXPECT_EQ(net.bounds(b), (Bounds{5, 9}));
  // And the restored constraint is fully back: removing it again loosens again.
  ASSERT_TRUE(net.RemoveConstraint(w).ok());
  EXPECT_EQ(net.bounds(b), (Bounds{-kInfinity, kInfinity}));
}

}  // namespace
}  // namespace sextant::stn
