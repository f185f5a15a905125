#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "planner/pddl/names.h"
#include "planner/task.h"
#include "tests/planner/pddl/test_util.h"

namespace sextant::planner::pddl {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::UnorderedElementsAre;

std::vector<std::string> ActionNames(const Task& task) {
  std::vector<std::string> out;
  for (const GroundAction& a : task.actions) out.push_back(ActionToString(a));
  return out;
}

std::vector<std::string> FactNames(const Task& task, const std::vector<FactId>& ids) {
  std::vector<std::string> out;
  for (FactId id : ids) out.push_back(FactToString(task.facts[id]));
  return out;
}

TEST(PddlGround, TransitDomainGroundsReachableApplicableActionsOnly) {
  GroundStats stats;
  absl::StatusOr<Task> task = Load(kTransitDomain, kTransitProblem, {}, &stats);
  ASSERT_TRUE(task.ok()) << task.status();
  // go vent2 -> vent1 has no transit value: not applicable. island is unreachable, vent3 too.
  EXPECT_THAT(ActionNames(*task),
              ElementsAre("(go auv1 surface wp)", "(go auv1 wp surface)", "(go auv1 wp vent1)",
                          "(go auv1 vent1 wp)", "(go auv1 vent1 vent2)", "(sample auv1 vent1)",
                          "(sample auv1 vent2)"));
  EXPECT_EQ(stats.lifted_actions, 2);
  EXPECT_EQ(stats.ground_actions, 7);
  EXPECT_EQ(stats.dropped_missing_function, 1);
  EXPECT_EQ(stats.static_predicates, 1);  // connected
  EXPECT_EQ(stats.static_facts, 7);
  EXPECT_THAT(FactNames(*task, [&] {
                std::vector<FactId> all(task->facts.size());
                for (size_t i = 0; i < all.size(); ++i) all[i] = static_cast<FactId>(i);
                return all;
              }()),
              ElementsAre("(at auv1 surface)", "(at auv1 wp)", "(at auv1 vent1)", "(at auv1 vent2)",
                          "(sampled vent1)", "(sampled vent2)"));
  EXPECT_EQ(stats.facts, 6);
  EXPECT_THAT(FactNames(*task, task->init), ElementsAre("(at auv1 surface)"));
  EXPECT_THAT(FactNames(*task, task->goal_pos), UnorderedElementsAre("(sampled vent2)", "(at auv1 surface)"));
  EXPECT_TRUE(task->goal_neg.empty());
  EXPECT_TRUE(task->minimize_total_time);
  EXPECT_EQ(task->domain_name, "transit");
  EXPECT_EQ(task->problem_name, "transit-1");
  EXPECT_EQ(task->resolution, 1000);
  EXPECT_EQ(task->epsilon, 1);
}

TEST(PddlGround, ConditionsEffectsAndDurationsOfAGroundAction) {
  absl::StatusOr<Task> task = Load(kTransitDomain, kTransitProblem);
  ASSERT_TRUE(task.ok()) << task.status();
  NameIndex names(*task);
  const std::optional<ActionId> go = names.FindAction("go", {"auv1", "surface", "wp"});
  ASSERT_TRUE(go.has_value());
  const GroundAction& a = task->actions[*go];
  EXPECT_EQ(a.min_duration, 1500);
  EXPECT_EQ(a.max_duration, 1500);
  // Static (connected ...) and the equality are compiled away.
  EXPECT_THAT(FactNames(*task, a.start_pos), ElementsAre("(at auv1 surface)"));
  EXPECT_TRUE(a.over_pos.empty());
  EXPECT_TRUE(a.start_neg.empty());
  EXPECT_THAT(FactNames(*task, a.start_del), ElementsAre("(at auv1 surface)"));
  EXPECT_THAT(FactNames(*task, a.end_add), ElementsAre("(at auv1 wp)"));
  const std::optional<ActionId> short_hop = names.FindAction("go", {"auv1", "vent1", "vent2"});
  ASSERT_TRUE(short_hop.has_value());
  EXPECT_EQ(task->actions[*short_hop].min_duration, 250);
  const std::optional<ActionId> sample = names.FindAction("sample", {"auv1", "vent2"});
  ASSERT_TRUE(sample.has_value());
  EXPECT_EQ(task->actions[*sample].min_duration, 2500);
  EXPECT_THAT(FactNames(*task, task->actions[*sample].over_pos), ElementsAre("(at auv1 vent2)"));
  EXPECT_THAT(FactNames(*task, task->actions[*sample].end_add), ElementsAre("(sampled vent2)"));
}

TEST(PddlGround, SameInputGivesIdenticalTask) {
  absl::StatusOr<Task> a = Load(kTransitDomain, kTransitProblem);
  absl::StatusOr<Task> b = Load(kTransitDomain, kTransitProblem);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(ActionNames(*a), ActionNames(*b));
  ASSERT_EQ(a->facts.size(), b->facts.size());
  for (size_t i = 0; i < a->facts.size(); ++i) EXPECT_EQ(FactToString(a->facts[i]), FactToString(b->facts[i]));
}

}  // namespace
}  // namespace sextant::planner::pddl

namespace sextant::planner::pddl {
namespace {

// A caller's time limit covers grounding: a large task (the coverage benchmark's fleet p20,
// 169,200 ground actions) whose deadline has passed stops with DEADLINE_EXCEEDED, saying how
// far it got; a small one within its deadline grounds as without one.
TEST(PddlGround, GroundingStopsAtTheDeadline) {
  const std::string fleet = SEXTANT_EXAMPLES_DIR "/../bench/planner/coverage/fleet/";
  LoadOptions options;
  options.deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(20);
  absl::StatusOr<Task> big =
      LoadTaskFromFiles(fleet + "domain.pddl", fleet + "p20.pddl", options);
  ASSERT_FALSE(big.ok());
  EXPECT_TRUE(absl::IsDeadlineExceeded(big.status())) << big.status();
  EXPECT_THAT(std::string(big.status().message()),
              ::testing::HasSubstr("time limit reached while grounding"));

  options.deadline = std::chrono::steady_clock::now() + std::chrono::hours(1);
  absl::StatusOr<Task> small =
      LoadTaskFromFiles(fleet + "domain.pddl", fleet + "p03.pddl", options);
  ASSERT_TRUE(small.ok()) << small.status();
  absl::StatusOr<Task> unlimited = LoadTaskFromFiles(fleet + "domain.pddl", fleet + "p03.pddl");
  ASSERT_TRUE(unlimited.ok());
  EXPECT_EQ(small->actions.size(), unlimited->actions.size());
}

}  // namespace
}  // namespace sextant::planner::pddl
