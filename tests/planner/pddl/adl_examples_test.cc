// End to end (issue 15, part 2): each examples/features/adl-* problem loads, plans, and its
// plan validates against the ground Task (planner/plan/validator.h), variant by variant: the
// plan names the compiled variant it uses, so every condition the ADL compilation put on it
// (the chosen disjunct, the conditional effects assumed to apply or not) is checked; and
// against the lifted ADL semantics by an independent simulator (adl_simulator.h), which reads
// the actions by name only, so that a wrong compilation cannot validate its own plans.

#include <memory>
#include <string>

#include "gtest/gtest.h"
#include "planner/pddl/domain_parser.h"
#include "planner/pddl/load.h"
#include "planner/pddl/problem_parser.h"
#include "planner/pddl/variants.h"
#include "planner/plan/plan_reader.h"
#include "planner/plan/validator.h"
#include "planner/pop/planner.h"
#include "planner/pop/schedule.h"
#include "tests/planner/pddl/adl_simulator.h"

namespace sextant::planner {
namespace {

struct Example {
  std::string dir;
  int min_actions;  // a valid plan needs at least this many actions
};

class AdlExamples : public ::testing::TestWithParam<Example> {};

TEST_P(AdlExamples, PlansAndThePlanValidates) {
  const std::string dir = std::string(SEXTANT_EXAMPLES_DIR) + "/features/" + GetParam().dir;
  pddl::GroundStats stats;
  absl::StatusOr<Task> task = pddl::LoadTaskFromFiles(dir + "/domain.pddl", dir + "/p01.pddl", {}, &stats);
  ASSERT_TRUE(task.ok()) << task.status();
  auto shared = std::make_shared<const Task>(std::move(*task));
  pop::SolveOptions options;
  absl::StatusOr<pop::SolveResult> result = pop::Solve(shared, options);
  ASSERT_TRUE(result.ok()) << result.status();
  ASSERT_EQ(result->outcome, pop::Outcome::kSolved) << result->reason;
  const IpcPlan plan = pop::ToIpcPlan(result->plan);
  EXPECT_GE(static_cast<int>(plan.actions.size()), GetParam().min_actions) << pop::FormatIpcPlan(result->plan);
  absl::StatusOr<ValidationReport> report = ValidatePlan(*shared, plan);
  ASSERT_TRUE(report.ok()) << report.status();
  EXPECT_TRUE(report->valid) << report->message << "\n" << pop::FormatIpcPlan(result->plan);

  // Read back as text (by name: the first variant of each action), then the variants chosen
  // by execution: valid again, with the planner's own variants.
  const std::string text = pop::FormatIpcPlan(result->plan);
  absl::StatusOr<IpcPlan> back = ReadPlan(*shared, text, "plan");
  ASSERT_TRUE(back.ok()) << back.status();
  std::vector<pddl::PlannedAction> named;
  for (const TimedAction& a : back->actions) named.push_back({a.start, a.duration, a.action});
  const std::vector<ActionId> chosen = pddl::ChooseVariants(*shared, named);
  ASSERT_EQ(chosen.size(), back->actions.size());
  for (size_t i = 0; i < chosen.size(); ++i) back->actions[i].action = chosen[i];
  absl::StatusOr<ValidationReport> reread = ValidatePlan(*shared, *back);
  ASSERT_TRUE(reread.ok()) << reread.status();
  EXPECT_TRUE(reread->valid) << reread->message << "\n" << text;

  absl::StatusOr<std::string> domain_text = pddl::ReadTextFile(dir + "/domain.pddl");
  absl::StatusOr<std::string> problem_text = pddl::ReadTextFile(dir + "/p01.pddl");
  ASSERT_TRUE(domain_text.ok() && problem_text.ok());
  absl::StatusOr<pddl::Domain> domain = pddl::ParseDomain(*domain_text, "domain.pddl");
  ASSERT_TRUE(domain.ok()) << domain.status();
  absl::StatusOr<pddl::Problem> problem = pddl::ParseProblem(*domain, *problem_text, "p01.pddl");
  ASSERT_TRUE(problem.ok()) << problem.status();
  std::vector<pddl::testing::NamedStep> steps;
  for (const TimedAction& a : plan.actions) {
    const GroundAction& g = shared->actions[a.action];
    steps.push_back(pddl::testing::NamedStep{a.start, a.duration, g.schema, g.args});
  }
  EXPECT_EQ(pddl::testing::SimulateAdlPlan(*domain, *problem, steps), "") << pop::FormatIpcPlan(result->plan);
  // The simulator does reject: without its first action, the plan fails.
  steps.erase(steps.begin());
  EXPECT_NE(pddl::testing::SimulateAdlPlan(*domain, *problem, steps), "");
}

INSTANTIATE_TEST_SUITE_P(Examples, AdlExamples,
                         ::testing::Values(Example{"adl-ground-traffic", 7}, Example{"adl-order-stacks", 10},
                                           Example{"adl-kilns", 4}),
                         [](const ::testing::TestParamInfo<Example>& param) {
                           std::string name;
                           for (char c : param.param.dir) name += c == '-' ? '_' : c;
                           return name;
                         });

}  // namespace
}  // namespace sextant::planner
