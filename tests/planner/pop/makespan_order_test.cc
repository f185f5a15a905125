// The improvement phase's makespan order (SearchOptions::makespan_order, issue 25 §5): once
// the default improvement budget is spent, where it found a better plan than the first, as
// many expansions again with every other one the open state of least makespan so far plus its
// estimate. No time limit: the figures are expansions, the same on any machine.

#include <memory>
#include <string>

#include "gtest/gtest.h"
#include "planner/pop/planner.h"
#include "tests/planner/pop/test_util.h"

namespace sextant::planner::pop {
namespace {

using testing::LoadExample;
using testing::SolveChecked;

// The makespan, in time units, of a coverage instance's plan (-1: none).
double CoverageMakespan(const std::string& family, const std::string& file, bool order) {
  std::shared_ptr<const Task> task = LoadExample("../bench/planner/coverage/" + family, file);
  EXPECT_NE(task, nullptr);
  if (task == nullptr) return -1;
  SolveOptions options;
  options.search.makespan_order = order;
  SolveResult r = SolveChecked(task, options);
  EXPECT_EQ(OutcomeName(r.outcome), "solved") << r.reason;
  return r.outcome == Outcome::kSolved
             ? static_cast<double>(r.makespan) / static_cast<double>(task->resolution)
             : -1;
}

// What a user sees: doorway (bench/planner/coverage/, required concurrency) p02 planned to
// 30.005 with the heuristic's order alone; 23.004 with the makespan order after it.
TEST(MakespanOrderTest, DoorwayP02EndsSooner) {
  const double makespan = CoverageMakespan("doorway", "p02.pddl", true);
  EXPECT_GT(makespan, 0);
  EXPECT_LT(makespan, 24);
}

// Kilnworks p04: 26.005 before, 22.003 with it.
TEST(MakespanOrderTest, KilnworksP04EndsSooner) {
  const double makespan = CoverageMakespan("kilnworks", "p04.pddl", true);
  EXPECT_GT(makespan, 0);
  EXPECT_LT(makespan, 23);
}

// Where the heuristic's order spent its budget without improving the first plan (an AUV
// mission of 100 waypoints and 20 goals, as pop_bench's), the search ends as before: the same
// expansions, the same plan.
TEST(MakespanOrderTest, AnUnimprovedFirstPlanCostsNothingMore) {
  std::shared_ptr<const Task> task = LoadExample("auv", "generated/auv-w100-g20.pddl");
  ASSERT_NE(task, nullptr);
  SolveOptions off;
  off.search.makespan_order = false;
  SolveResult with = SolveChecked(task);
  SolveResult without = SolveChecked(task, off);
  ASSERT_EQ(OutcomeName(with.outcome), "solved") << with.reason;
  EXPECT_EQ(with.stats.solutions, 1);
  EXPECT_EQ(with.stats.expanded, without.stats.expanded);
  EXPECT_EQ(with.makespan, without.makespan);
}

}  // namespace
}  // namespace sextant::planner::pop
