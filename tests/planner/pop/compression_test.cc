// Compressed actions (SearchOptions::compress_actions, search.cc): the merging search starts
// and ends an action whose end deletes nothing in one successor. The robots' moves, picks and
// drops of bench/planner/coverage/latch (turn-and-open's shape) no longer raise the estimate
// between start and end; the ends keep their own happenings in the plan; and a task that
// needs a happening between an action's start and end is still planned, not called
// unsolvable.

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "gtest/gtest.h"
#include "planner/pop/planner.h"
#include "planner/pop/schedule.h"
#include "tests/planner/pop/task_builder.h"
#include "tests/planner/pop/test_util.h"

namespace sextant::planner::pop {
namespace {

using testing::LoadExample;
using testing::SolveChecked;

// `b`'s task with fact `f` printed as (predicate args...): compression needs a transition, a
// start deleting a fact whose predicate its end adds with other arguments.
void Rename(Task& task, FactId f, const std::string& predicate,
            std::vector<std::string> args) {
  task.facts[f].predicate = predicate;
  task.facts[f].args = std::move(args);
}

// latch p02 (7 rooms, 8 balls, 2 robots): 6,935 expansions to the first plan without
// compression, 978 with it (p03: 51,165 and 1,132).
TEST(CompressionTest, LatchPlansWithoutWanderingItsPlateaus) {
  std::shared_ptr<const Task> task = LoadExample("../bench/planner/coverage/latch", "p02.pddl");
  ASSERT_NE(task, nullptr);
  SolveOptions options;
  options.search.max_expansions = 2000;
  options.search.improve_expansions = 0;
  SolveResult r = SolveChecked(task, options);
  ASSERT_EQ(OutcomeName(r.outcome), "solved") << r.reason;
  EXPECT_LT(r.stats.first_solution_expanded, 2000);
  options.search.compress_actions = false;
  SolveResult plain = SolveChecked(task, options);
  EXPECT_EQ(OutcomeName(plain.outcome), "budget exhausted") << plain.reason;
}

// Compression brings the first plan sooner, but improving it on the compressed search space
// ended longer (doorway p03: 65.02 against 56.023 without compression); Solve improves it
// with the plain search instead (planner.cc), so the plan is as short as without compression
// and the first plan as soon as with it.
TEST(CompressionTest, ImprovedPlanIsNoLongerThanWithoutCompression) {
  std::shared_ptr<const Task> task = LoadExample("../bench/planner/coverage/doorway", "p03.pddl");
  ASSERT_NE(task, nullptr);
  SolveOptions options;
  SolveResult r = SolveChecked(task, options);
  ASSERT_EQ(OutcomeName(r.outcome), "solved") << r.reason;
  options.search.compress_actions = false;
  SolveResult plain = SolveChecked(task, options);
  ASSERT_EQ(OutcomeName(plain.outcome), "solved") << plain.reason;
  EXPECT_LE(r.makespan, plain.makespan);
  EXPECT_LT(r.stats.first_solution_expanded, plain.stats.first_solution_expanded);
}

// Two robots' moves, each compressed in the search: the plan still runs them side by side.
TEST(CompressionTest, CompressedActionsStillOverlapInThePlan) {
  testing::TaskBuilder b;
  const FactId a0 = b.Fact("a-at-0"), a1 = b.Fact("a-at-1");
  const FactId b0 = b.Fact("b-at-0"), b1 = b.Fact("b-at-1");
  b.Init(a0);
  b.Init(b0);
  b.Goal(a1);
  b.Goal(b1);
  b.Transit("move-a", 10, a0, a1);
  b.Transit("move-b", 10, b0, b1);
  Task task = *b.Build();
  Rename(task, a0, "at", {"a", "0"});
  Rename(task, a1, "at", {"a", "1"});
  Rename(task, b0, "at", {"b", "0"});
  Rename(task, b1, "at", {"b", "1"});
  SolveResult r = SolveChecked(std::make_shared<const Task>(task));
  ASSERT_EQ(OutcomeName(r.outcome), "solved") << r.reason;
  EXPECT_EQ(r.makespan, 10);
  EXPECT_EQ(r.stats.first_solution_expanded, 2);  // each move one successor: start and end
}

// storage p04 (bench/planner/coverage/storage: 2 depots of 2x3 store areas, 3 hoists, 6
// crates): a lift's start takes the crate off its area and its end puts it in the hoist, a
// drop the other way round, other predicates, so they were not compressed, and their over-all
// condition (the hoist stays where it is) is undone by the hoist's moves. The lifts and drops
// of the hoist at the load area then made the plateau (7,285 expansions to the first plan with
// moves compressed only; 2,337 with lifts and drops too).
TEST(CompressionTest, StorageLiftsAndDropsAreCompressed) {
  std::shared_ptr<const Task> task = LoadExample("../bench/planner/coverage/storage", "p04.pddl");
  ASSERT_NE(task, nullptr);
  SolveOptions options;
  options.search.max_expansions = 3000;
  options.search.improve_expansions = 0;
  SolveResult r = SolveChecked(task, options);
  ASSERT_EQ(OutcomeName(r.outcome), "solved") << r.reason;
  EXPECT_LT(r.stats.first_solution_expanded, 3000);
}

// A crate lifted (on the floor, then held: two predicates naming the crate) and dropped onto
// a shelf while the hoist stays put (over all), which only another action's start undoes:
// each is one successor, and the plan still has both ends at their times.
TEST(CompressionTest, AnObjectMovedFromOneRelationToAnotherIsATransition) {
  testing::TaskBuilder b;
  const FactId floor = b.Fact("on-floor"), held = b.Fact("held"), shelf = b.Fact("on-shelf");
  const FactId here = b.Fact("hoist-here"), away = b.Fact("hoist-away");
  b.Init(floor);
  b.Init(here);
  b.Goal(shelf);
  GroundAction& lift = b.Action("lift", 2);
  lift.start_pos = {floor};
  lift.over_pos = {here};
  lift.start_del = {floor};
  lift.end_add = {held};
  GroundAction& drop = b.Action("drop", 3);
  drop.start_pos = {held};
  drop.over_pos = {here};
  drop.start_del = {held};
  drop.end_add = {shelf};
  // The crate can come off the shelf again: `(on crate shelf)` is no goal nothing deletes,
  // which search.cc leaves uncompressed (floortile's paints).
  GroundAction& take = b.Action("take", 1);
  take.start_pos = {shelf};
  take.start_del = {shelf};
  take.end_add = {floor};
  b.Transit("leave", 1, here, away);
  Task task = *b.Build();
  Rename(task, floor, "on", {"crate", "floor"});
  Rename(task, held, "lifting", {"hoist", "crate"});
  Rename(task, shelf, "on", {"crate", "shelf"});
  SolveResult r = SolveChecked(std::make_shared<const Task>(task));
  ASSERT_EQ(OutcomeName(r.outcome), "solved") << r.reason;
  EXPECT_EQ(r.makespan, 6);  // drop starts one epsilon (1 tick) after the lift ends
  EXPECT_EQ(r.stats.first_solution_expanded, 2);  // lift, drop: start and end each
}

// The only plan needs `spoil` to happen while `brew` runs: spoil's end deletes what brew's end
// adds, so it must end first, and brew can happen once only. The merging search, with brew's
// end at once after its start, finds no plan; the complete search, starts alone, does.
// `fresh` and `tea` printed as one predicate with two arguments, or as two predicates naming
// one object (both make brew a transition).
void ExpectHappeningInsideCompressedActionFound(std::pair<std::string, std::string> fresh_as,
                                                std::pair<std::string, std::string> tea_as) {
  testing::TaskBuilder b;
  const FactId fresh = b.Fact("fresh"), ready = b.Fact("ready"), tea = b.Fact("tea");
  const FactId spoiled = b.Fact("spoiled");
  b.Init(fresh);
  b.Goal(tea);
  b.Goal(spoiled);
  GroundAction& brew = b.Action("brew", 10);
  brew.start_pos = {fresh};
  brew.start_del = {fresh};
  brew.start_add = {ready};
  brew.end_add = {tea};
  GroundAction& spoil = b.Action("spoil", 2);
  spoil.start_pos = {ready};
  spoil.end_del = {tea};
  spoil.end_add = {spoiled};
  Task task = *b.Build();
  Rename(task, fresh, fresh_as.first, {fresh_as.second});
  Rename(task, tea, tea_as.first, {tea_as.second});
  SolveResult r = SolveChecked(std::make_shared<const Task>(task));
  ASSERT_EQ(OutcomeName(r.outcome), "solved") << r.reason;
  EXPECT_GT(r.stats.complete_expanded, 0);
}

TEST(CompressionTest, AHappeningNeededInsideACompressedActionIsStillFound) {
  ExpectHappeningInsideCompressedActionFound({"water", "fresh"}, {"water", "tea"});
  ExpectHappeningInsideCompressedActionFound({"fresh", "water"}, {"brewed", "water"});
}

}  // namespace
}  // namespace sextant::planner::pop
