// The smallest instances of the coverage benchmark (bench/planner/coverage/, tools/coverage.py)
// as a smoke check, deferred evaluation on large tasks, and a time limit that holds inside one
// expansion.

#include <chrono>
#include <memory>
#include <string>

#include "absl/strings/str_cat.h"
#include "gtest/gtest.h"
#include "planner/pop/planner.h"
#include "tests/planner/pop/task_builder.h"
#include "tests/planner/pop/test_util.h"

namespace sextant::planner::pop {
namespace {

using testing::LoadExample;
using testing::SolveChecked;

struct Instance {
  std::string domain;
  std::string problem;
};

class CoverageSmokeTest : public ::testing::TestWithParam<Instance> {};

// One instance of each class the search used to lose: solved, and the plan validates.
TEST_P(CoverageSmokeTest, SolvedWithAValidPlan) {
  const Instance& i = GetParam();
  std::shared_ptr<const Task> task =
      LoadExample("../bench/planner/coverage/" + i.domain, i.problem);
  ASSERT_NE(task, nullptr);
  SolveOptions options;
  options.search.time_limit_seconds = 20;
  SolveResult r = SolveChecked(task, options);
  EXPECT_EQ(OutcomeName(r.outcome), "solved") << r.reason;
}

INSTANTIATE_TEST_SUITE_P(Classes, CoverageSmokeTest,
                         ::testing::Values(Instance{"skywatch", "p04.pddl"},
                                           Instance{"skywatch-compiled", "p02.pddl"},
                                           Instance{"fusebox", "p04.pddl"},
                                           Instance{"doorway", "p01.pddl"},
                                           Instance{"cellar", "p05.pddl"},
                                           Instance{"latch", "p01.pddl"},
                                           Instance{"kilnworks", "p04.pddl"},
                                           Instance{"fleet", "p03.pddl"},
                                           Instance{"depots", "p01.pddl"},
                                           Instance{"rovers", "p01.pddl"}),
                         [](const ::testing::TestParamInfo<Instance>& param) {
                           std::string name = param.param.domain + "_" +
                                              param.param.problem.substr(0, 3);
                           for (char& c : name) {
                             if (c == '-') c = '_';
                           }
                           return name;
                         });

// Deferred evaluation (forced on a small task): still finds a valid plan.
TEST(DeferredEvaluationTest, FindsAValidPlan) {
  std::shared_ptr<const Task> task = LoadExample("../bench/planner/coverage/fleet", "p03.pddl");
  ASSERT_NE(task, nullptr);
  SolveOptions options;
  options.search.deferred_evaluation_actions = 0;
  SolveResult r = SolveChecked(task, options);
  ASSERT_EQ(OutcomeName(r.outcome), "solved") << r.reason;
  // Each expansion evaluates one state: far fewer evaluations than generated successors.
  EXPECT_LE(r.stats.evaluated, r.stats.expanded + 1);
  EXPECT_GT(r.stats.generated, r.stats.evaluated);
}

// 20000 independent actions all applicable at the start: the root's expansion alone evaluates
// 20000 successors, each a relaxed exploration of 40000 snaps (seconds in all). The time limit
// must stop it within the expansion, not after it.
TEST(TimeLimitTest, HoldsInsideOneExpansion) {
  testing::TaskBuilder b;
  const FactId ready = b.Fact("ready");
  b.Init(ready);
  constexpr int kActions = 20000;
  for (int i = 0; i < kActions; ++i) {
    const FactId done = b.Fact(absl::StrCat("done", i));
    GroundAction& a = b.Action(absl::StrCat("work", i), 1);
    a.start_pos = {ready};
    a.end_add = {done};
    b.Goal(done);
  }
  SolveOptions options;
  options.search.time_limit_seconds = 0.2;
  options.search.deferred_evaluation_actions = -1;  // every successor evaluated
  absl::StatusOr<SolveResult> r = Solve(b.Build(), options);
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_EQ(OutcomeName(r->outcome), "budget exhausted");
  EXPECT_NE(r->reason.find("time limit"), std::string::npos) << r->reason;
  // Stopped inside the root's expansion (or, on a slow machine, before it began), not after
  // evaluating all of its successors as a check between expansions would. Counted, not timed.
  EXPECT_LE(r->stats.expanded, 1);
  EXPECT_LT(r->stats.evaluated, kActions);
}

}  // namespace
}  // namespace sextant::planner::pop
