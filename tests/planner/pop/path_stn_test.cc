#include "planner/pop/path_stn.h"

#include "gtest/gtest.h"

namespace sextant::planner::pop {
namespace {

TEST(PathStnTest, EarliestTimesAndUndo) {
  PathStn stn;
  const int32_t a = stn.AddNode(), b = stn.AddNode();
  const PathStn::Mark mark = stn.GetMark();
  ASSERT_TRUE(stn.AddConstraint(0, a, 5, 10));
  ASSERT_TRUE(stn.AddConstraint(a, b, 3, 3));
  EXPECT_EQ(stn.lb(a), 5);
  EXPECT_EQ(stn.lb(b), 8);
  stn.Undo(mark);
  EXPECT_EQ(stn.lb(a), 0);
  EXPECT_EQ(stn.lb(b), 0);
  EXPECT_EQ(stn.num_nodes(), 3);
}

TEST(PathStnTest, RefusesCycles) {
  PathStn stn;
  const int32_t a = stn.AddNode(), b = stn.AddNode();
  ASSERT_TRUE(stn.AddConstraint(0, b, 0, 10));  // b <= 10
  ASSERT_TRUE(stn.AddConstraint(a, b, 4, 4));   // b = a + 4
  PathStn::Mark mark = stn.GetMark();
  EXPECT_FALSE(stn.AddConstraint(0, a, 7, stn::kInfinity));  // a >= 7 -> b >= 11 > 10
  stn.Undo(mark);
  EXPECT_EQ(stn.lb(a), 0);
  EXPECT_EQ(stn.lb(b), 4);
  EXPECT_TRUE(stn.AddConstraint(0, a, 6, stn::kInfinity));
  EXPECT_EQ(stn.lb(b), 10);
  // A positive cycle not through the origin.
  mark = stn.GetMark();
  EXPECT_FALSE(stn.AddEdge(b, a, -3));  // a >= b - 3 and b = a + 4: a >= a + 1
  stn.Undo(mark);
  EXPECT_EQ(stn.lb(a), 6);
}

// An upper bound added after the lower bounds already exceed it (an edge straight into the
// origin): inconsistent, and the origin stays at 0.
TEST(PathStnTest, RefusesAnUpperBoundBelowTheEarliestTime) {
  PathStn stn;
  const int32_t a = stn.AddNode();
  ASSERT_TRUE(stn.AddConstraint(0, a, 10, stn::kInfinity));  // a >= 10
  const PathStn::Mark mark = stn.GetMark();
  EXPECT_FALSE(stn.AddConstraint(0, a, -stn::kInfinity, 9));  // a <= 9
  stn.Undo(mark);
  EXPECT_EQ(stn.lb(0), 0);
  EXPECT_EQ(stn.lb(a), 10);
  EXPECT_TRUE(stn.AddConstraint(0, a, -stn::kInfinity, 10));
}

}  // namespace
}  // namespace sextant::planner::pop
