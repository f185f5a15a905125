// The planner on the small feature domains and the IPC-style domains of examples/domains/.

#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "planner/pop/plan_builder.h"
#include "planner/pop/planner.h"
#include "planner/pop/schedule.h"
#include "tests/planner/pop/test_util.h"

namespace sextant::planner::pop {
namespace {

using testing::FindFact;
using testing::FindStep;
using testing::LoadExample;
using testing::SolveChecked;

struct Example {
  std::string dir;
  std::string problem;
  Outcome expected;
};

class ExampleTest : public ::testing::TestWithParam<Example> {};

TEST_P(ExampleTest, OutcomeAndValidPlan) {
  const Example& e = GetParam();
  std::shared_ptr<const Task> task = LoadExample(e.dir, e.problem);
  ASSERT_NE(task, nullptr);
  SolveResult r = SolveChecked(task);
  EXPECT_EQ(OutcomeName(r.outcome), OutcomeName(e.expected)) << r.reason;
  if (r.outcome == Outcome::kSolved) {
    EXPECT_GT(r.makespan, 0);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Domains, ExampleTest,
    ::testing::Values(Example{"domains/matchlight", "p01.pddl", Outcome::kSolved},
                      Example{"domains/matchlight", "p02.pddl", Outcome::kSolved},
                      Example{"domains/deadline", "p01.pddl", Outcome::kSolved},
                      Example{"domains/tight-deadline", "p01.pddl", Outcome::kUnsolvable},
                      Example{"domains/threat", "p01.pddl", Outcome::kSolved},
                      Example{"domains/fractional", "p01.pddl", Outcome::kSolved},
                      Example{"domains/flexible", "p01.pddl", Outcome::kSolved},
                      Example{"domains/negative", "p01.pddl", Outcome::kSolved},
                      Example{"domains/equality", "p01.pddl", Outcome::kSolved},
                      Example{"domains/either", "p01.pddl", Outcome::kSolved},
                      Example{"domains/constants", "p01.pddl", Outcome::kSolved},
                      Example{"domains/unreachable", "p01.pddl", Outcome::kUnsolvable},
                      Example{"domains/explorer", "p01.pddl", Outcome::kSolved},
                      Example{"domains/explorer", "p02.pddl", Outcome::kSolved},
                      Example{"domains/explorer", "p03.pddl", Outcome::kSolved},
                      Example{"domains/haulage", "p01.pddl", Outcome::kSolved},
                      Example{"domains/haulage", "p02.pddl", Outcome::kSolved}),
    [](const ::testing::TestParamInfo<Example>& param) {
      std::string name = param.param.dir.substr(param.param.dir.find('/') + 1) + "_" +
                         param.param.problem.substr(0, param.param.problem.find('.'));
      for (char& c : name) {
        if (c == '-') c = '_';
      }
      return name;
    });

}  // namespace
}  // namespace sextant::planner::pop
