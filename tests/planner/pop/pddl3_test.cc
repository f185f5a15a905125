// PDDL3 end to end (issue 25 §3) on examples/features/pddl3-patrol: for each trajectory
// constraint, the plan of the task without it violates it (so the test fails if the constraint
// is ignored), and the plan of the compiled task meets it on the plan's own trajectory and is
// valid for the original task (planner/plan's validator) and for the compiled one. Preferences:
// which goals are met follows the weights.

#include <memory>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "planner/pddl/load.h"
#include "planner/pddl/variants.h"
#include "planner/pddl3/pddl3.h"
#include "planner/plan/validator.h"
#include "planner/pop/planner.h"
#include "planner/pop/schedule.h"

namespace sextant::planner::pddl3 {
namespace {

using ::testing::HasSubstr;

const std::string kDir = std::string(SEXTANT_EXAMPLES_DIR) + "/features/pddl3-patrol/";

struct Loaded {
  Task task;
  pddl::Pddl3Spec spec;
};

Loaded LoadExample(const std::string& problem) {
  Loaded out;
  absl::StatusOr<Task> task =
      pddl::LoadTaskFromFilesWithPddl3(kDir + "domain.pddl", kDir + problem + ".pddl", &out.spec);
  EXPECT_TRUE(task.ok()) << task.status();
  if (task.ok()) out.task = std::move(*task);
  return out;
}

pop::SolveOptions Options() {
  pop::SolveOptions o;
  o.search.time_limit_seconds = 20;
  return o;
}

// The plan's actions as variants of `task` that apply, validated.
void ExpectValid(const Task& task, IpcPlan plan) {
  std::vector<pddl::PlannedAction> named;
  for (const TimedAction& a : plan.actions) named.push_back({a.start, a.duration, a.action});
  const std::vector<ActionId> chosen = pddl::ChooseVariants(task, named);
  for (size_t i = 0; i < chosen.size(); ++i) plan.actions[i].action = chosen[i];
  absl::StatusOr<ValidationReport> report = ValidatePlan(task, plan);
  ASSERT_TRUE(report.ok()) << report.status();
  EXPECT_TRUE(report->valid) << report->message;
}

class Constraint : public ::testing::TestWithParam<const char*> {};

TEST_P(Constraint, ChangesThePlanAndIsMet) {
  const Loaded l = LoadExample(GetParam());
  ASSERT_EQ(l.spec.constraints.size(), 1u);
  ASSERT_TRUE(l.spec.constraints[0].hard());

  // Ignored: the planner's plan for the task alone breaks it.
  absl::StatusOr<pop::SolveResult> plain = pop::Solve(std::make_shared<const Task>(l.task), Options());
  ASSERT_TRUE(plain.ok()) << plain.status();
  ASSERT_EQ(plain->outcome, pop::Outcome::kSolved) << plain->reason;
  EXPECT_THAT(ViolatedConstraints(l.task, l.spec, pop::ToIpcPlan(plain->plan)), ::testing::ElementsAre(0))
      << "the example does not need its constraint: " << l.spec.constraints[0].text;

  // Compiled: met, and valid for the original task and for the compiled one.
  absl::StatusOr<SoftSolveResult> r = SolveWithPreferences(l.task, l.spec, Options());
  ASSERT_TRUE(r.ok()) << r.status();
  ASSERT_EQ(r->result.outcome, pop::Outcome::kSolved) << r->result.reason;
  EXPECT_EQ(r->attempts, 1);
  EXPECT_TRUE(ViolatedConstraints(l.task, l.spec, r->plan).empty()) << pop::FormatIpcPlan(r->result.plan);
  ExpectValid(l.task, r->plan);
  ExpectValid(*r->compiled, pop::ToIpcPlan(r->result.plan));
}

INSTANTIATE_TEST_SUITE_P(Patrol, Constraint,
                         ::testing::Values("sometime", "always", "at-most-once", "sometime-before",
                                           "sometime-after", "within", "hold-during", "hold-during-later",
                                           "hold-after"),
                         [](const ::testing::TestParamInfo<const char*>& p) {
                           std::string name = p.param;
                           for (char& c : name) c = c == '-' ? '_' : c;
                           return name;
                         });

// Daylight until 12 leaves time for x and one of y, z: the heavier preference is the one met.
TEST(Preferences, TheHeavierIsMet) {
  for (const auto& [problem, met, violated] :
       {std::tuple<std::string, std::string, std::string>{"prefs-z", "pz", "py"}, {"prefs-y", "py", "pz"}}) {
    const Loaded l = LoadExample(problem);
    ASSERT_EQ(l.spec.constraints.size(), 2u);
    absl::StatusOr<SoftSolveResult> r = SolveWithPreferences(l.task, l.spec, Options());
    ASSERT_TRUE(r.ok()) << r.status();
    ASSERT_EQ(r->result.outcome, pop::Outcome::kSolved) << r->result.reason;
    ASSERT_EQ(r->violated.size(), 1u) << problem;
    EXPECT_EQ(l.spec.constraints[r->violated[0]].preference, violated) << problem;
    EXPECT_EQ(r->violated_weight, 5) << problem;
    ExpectValid(l.task, r->plan);
    // The evaluator agrees: exactly the lighter one is violated.
    const std::vector<int> v = ViolatedConstraints(l.task, l.spec, r->plan);
    ASSERT_EQ(v.size(), 1u);
    EXPECT_EQ(l.spec.constraints[v[0]].preference, violated);
    EXPECT_NE(l.spec.constraints[v[0]].preference, met);
  }
}

TEST(Preferences, InsideConstraintsAreMetWhenPossible) {
  const Loaded l = LoadExample("prefs-constraints");
  ASSERT_EQ(l.spec.constraints.size(), 2u);
  EXPECT_EQ(l.spec.constraints[0].weight, 2);
  EXPECT_EQ(l.spec.constraints[1].weight, 1);
  absl::StatusOr<SoftSolveResult> r = SolveWithPreferences(l.task, l.spec, Options());
  ASSERT_TRUE(r.ok()) << r.status();
  ASSERT_EQ(r->result.outcome, pop::Outcome::kSolved) << r->result.reason;
  EXPECT_TRUE(r->violated.empty());
  EXPECT_EQ(r->attempts, 1);
  ExpectValid(l.task, r->plan);
}

// A hard constraint that can never hold is reported with its place, without a search.
TEST(Constraint, ImpossibleIsUnsolvableWithItsPlace) {
  Loaded l = LoadExample("always");
  l.spec.constraints[0].a[0].positive = true;  // (always (at hub)): false at the start
  absl::StatusOr<SoftSolveResult> r = SolveWithPreferences(l.task, l.spec, Options());
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_EQ(r->result.outcome, pop::Outcome::kUnsolvable);
  EXPECT_THAT(r->result.reason, HasSubstr("always.pddl:9:17: (always (not (at hub))) can never hold: (at hub) does "
                                          "not hold at the start"));
}

// The evaluator on hand-made trajectories of the sometime-before example.
TEST(Evaluator, SometimeBeforeOnHandMadePlans) {
  const Loaded l = LoadExample("sometime-before");
  auto action = [&](const std::string& schema, std::vector<std::string> args) {
    for (size_t i = 0; i < l.task.actions.size(); ++i) {
      if (l.task.actions[i].schema == schema && l.task.actions[i].args == args) return static_cast<ActionId>(i);
    }
    ADD_FAILURE() << schema;
    return ActionId{0};
  };
  const Time s = l.task.resolution;
  // x photographed first: violated. y first: met.
  IpcPlan x_first{{{0, action("move", {"base", "hub"}), 1 * s},
                   {1 * s + 1, action("move", {"hub", "x"}), 2 * s},
                   {3 * s + 1, action("shoot", {"x"}), 1 * s},
                   {4 * s + 1, action("move", {"x", "y"}), 6 * s},
                   {10 * s + 1, action("shoot", {"y"}), 1 * s}}};
  EXPECT_THAT(ViolatedConstraints(l.task, l.spec, x_first), ::testing::ElementsAre(0));
  IpcPlan y_first{{{0, action("move", {"base", "hub"}), 1 * s},
                   {1 * s + 1, action("move", {"hub", "y"}), 2 * s},
                   {3 * s + 1, action("shoot", {"y"}), 1 * s},
                   {4 * s + 1, action("move", {"y", "x"}), 6 * s},
                   {10 * s + 1, action("shoot", {"x"}), 1 * s}}};
  EXPECT_TRUE(ViolatedConstraints(l.task, l.spec, y_first).empty());
}

}  // namespace
}  // namespace sextant::planner::pddl3
