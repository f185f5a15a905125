// Unit tests: distances, precedence and lower-bound supports.

#include <gtest/gtest.h>

#include <vector>

#include "stn/network.h"

namespace sextant::stn {
namespace {

TEST(StnQueriesTest, DistanceIsTheTightestSeparation) {
  Network net;
  const TimepointId a = net.AddTimepoint("a");
  const TimepointId b = net.AddTimepoint("b");
  const TimepointId c = net.AddTimepoint("c");
  const TimepointId lonely = net.AddTimepoint("lonely");
  ASSERT_TRUE(net.AddConstraint(a, b, 5, 10, "ab").ok());
  ASSERT_TRUE(net.AddConstraint(b, c, 1, 2, "bc").ok());
  // Without the origin involved at all.
  EXPECT_EQ(net.Distance(a, c), 12);
  EXPECT_EQ(net.Distance(c, a), -6);
  EXPECT_EQ(net.Distance(a, a), 0);
  EXPECT_EQ(net.Distance(a, lonely), kInfinity);
  EXPECT_EQ(net.Distance(kOrigin, a), kInfinity);
  // Through the origin.
  ASSERT_TRUE(net.AddConstraint(kOrigin, a, 0, 3, "a window").ok());
  ASSERT_TRUE(net.AddConstraint(kOrigin, lonely, 20, 30, "lonely window").ok());
  EXPECT_EQ(net.Distance(a, lonely), 30);
  EXPECT_EQ(net.Distance(lonely, c), 15 - 20);
  EXPECT_EQ(net.Distance(kOrigin, c), 15);
  EXPECT_EQ(net.Distance(c, kOrigin), -6);
  EXPECT_EQ(net.Distance(99, a), kInfinity);
}

TEST(StnQueriesTest, MayPrecedeFollowsDistance) {
  Network net;
  const TimepointId a = net.AddTimepoint("a");
  const TimepointId b = net.AddTimepoint("b");
  ASSERT_TRUE(net.AddConstraint(a, b, -5, 10, "ab").ok());
  EXPECT_TRUE(net.MayPrecede(a, b));
  EXPECT_TRUE(net.MayPrecede(a, b, 10));
  EXPECT_FALSE(net.MayPrecede(a, b, 11));
  EXPECT_TRUE(net.MayPrecede(b, a, 5));
  EXPECT_FALSE(net.MayPrecede(b, a, 6));
  EXPECT_TRUE(net.MayPrecede(b, a, -kInfinity));
}

TEST(StnQueriesTest, LowerBoundSupportNamesEveryTightConstraint) {
  Network net;
  const TimepointId a = net.AddTimepoint("a");
  const TimepointId b = net.AddTimepoint("b");
  const TimepointId g = net.AddTimepoint("goal");
  const ConstraintId ra = *net.AddConstraint(kOrigin, a, 10, kInfinity, "a release");
  const ConstraintId rb = *net.AddConstraint(kOrigin, b, 3, kInfinity, "b release");
  const ConstraintId ag = *net.AddConstraint(a, g, 5, kInfinity, "a before goal");
  const ConstraintId bg = *net.AddConstraint(b, g, 12, kInfinity, "b before goal");
  ASSERT_TRUE(net.AddConstraint(g, b, -100, kInfinity, "loose").ok());
  // lb(goal) = 15 through both a and b.
  const std::vector<Support> goal = net.LowerBoundSupport(g);
  ASSERT_EQ(goal.size(), 2u);
  EXPECT_EQ(goal[0].via, (ConstraintSide{ag, Side::kMin}));
  EXPECT_EQ(goal[0].other, a);
  EXPECT_EQ(goal[1].via, (ConstraintSide{bg, Side::kMin}));
  EXPECT_EQ(goal[1].other, b);
  ASSERT_EQ(net.LowerBoundSupport(a).size(), 1u);
  EXPECT_EQ(net.LowerBoundSupport(a)[0].via, (ConstraintSide{ra, Side::kMin}));
  EXPECT_EQ(net.LowerBoundSupport(a)[0].other, kOrigin);
  ASSERT_EQ(net.LowerBoundSupport(b).size(), 1u);
  EXPECT_EQ(net.LowerBoundSupport(b)[0].via, (ConstraintSide{rb, Side::kMin}));
  EXPECT_TRUE(net.LowerBoundSupport(kOrigin).empty());
  // A max side supports a lower bound too: x may be at most 4 before y, so y's release holds
  // x up.
  const TimepointId y = net.AddTimepoint("y");
  const TimepointId x = net.AddTimepoint("x");
  const ConstraintId xy = *net.AddConstraint(x, y, -kInfinity, 4, "x at most 4 before y");
  ASSERT_TRUE(net.AddConstraint(kOrigin, y, 30, kInfinity, "y release").ok());
  ASSERT_EQ(net.LowerBoundSupport(x).size(), 1u);
  EXPECT_EQ(net.LowerBoundSupport(x)[0].via, (ConstraintSide{xy, Side::kMax}));
  EXPECT_EQ(net.lb(x), 26);
  const TimepointId free = net.AddTimepoint("free");
  EXPECT_TRUE(net.LowerBoundSupport(free).empty());
}

TEST(StnQueriesTest, MemoryGrowsWithTheNetwork) {
  Network net;
  const size_t empty = net.MemoryBytes();
  EXPECT_GT(empty, 0u);
  TimepointId prev = kOrigin;
  for (int i = 0; i < 1000; ++i) {
    const TimepointId t = net.AddTimepoint();
    ASSERT_TRUE(net.AddConstraint(prev, t, 1, 5).ok());
    prev = t;
  }
  EXPECT_GT(net.MemoryBytes(), empty + 1000 * sizeof(Constraint));
}

}  // namespace
}  // namespace sextant::stn
