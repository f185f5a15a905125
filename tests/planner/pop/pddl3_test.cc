// PDDL3 end to end (issue 25 §3) on examples/features/pddl3-patrol: for each trajectory
// constraint, the plan of the task without it violates it (so the test fails if the constraint
// is ignored), and the plan of the compiled task meets it on the plan's own trajectory and is
// valid for the original task (planner/plan's validator) and for the compiled one. Preferences:
// which goals are met follows the weights.

#include <memory>
#include <random>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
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
using pddl::Pddl3Literal;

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
                                           "sometime-after", "within", "hold-during", "hold-during-later", "sometime-conjunction",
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

// Soundness on random constraints: on the patrol map with daylight ending at 12 (a timed
// literal), 1-2 random hard constraints of every kind over random literals and times; every plan
// the compiled task yields must meet them on its own trajectory (the evaluator, which knows
// nothing of the compilation) and be valid for the original task and the compiled one.
TEST(Constraint, RandomConstraintsPlansMeetThem) {
  const Loaded base = LoadExample("prefs-z");
  std::vector<Pddl3Literal> lits;
  for (size_t f = 0; f < base.task.facts.size(); ++f) {
    lits.push_back({static_cast<FactId>(f), true, false});
    lits.push_back({static_cast<FactId>(f), false, false});
  }
  const pddl::Pddl3Kind kinds[] = {pddl::Pddl3Kind::kGoal,          pddl::Pddl3Kind::kAlways,
                                   pddl::Pddl3Kind::kSometime,      pddl::Pddl3Kind::kAtMostOnce,
                                   pddl::Pddl3Kind::kSometimeBefore, pddl::Pddl3Kind::kSometimeAfter,
                                   pddl::Pddl3Kind::kWithin,        pddl::Pddl3Kind::kHoldDuring,
                                   pddl::Pddl3Kind::kHoldAfter};
  // A plan of the task without constraints: where it meets them, "unsolvable" would be false.
  absl::StatusOr<pop::SolveResult> plain = pop::Solve(std::make_shared<const Task>(base.task), Options());
  ASSERT_TRUE(plain.ok() && plain->outcome == pop::Outcome::kSolved);
  const IpcPlan plain_plan = pop::ToIpcPlan(plain->plan);
  std::mt19937 rng(25);
  auto pick = [&](size_t n) { return std::uniform_int_distribution<size_t>(0, n - 1)(rng); };
  int solved = 0, unsolvable = 0, refused = 0, other = 0;
  for (int round = 0; round < 1000; ++round) {
    pddl::Pddl3Spec spec;
    const size_t n = 1 + pick(2);
    for (size_t k = 0; k < n; ++k) {
      pddl::Pddl3Constraint c;
      c.kind = kinds[pick(std::size(kinds))];
      // Conjunctions of 1-2 literals, but one literal on each side of sometime-after.
      const bool single = c.kind == pddl::Pddl3Kind::kSometimeAfter;
      for (size_t m = single ? 1 : 1 + pick(2); m > 0; --m) c.a.push_back(lits[pick(lits.size())]);
      for (size_t m = single ? 1 : 1 + pick(2); m > 0; --m) c.b.push_back(lits[pick(lits.size())]);
      if (c.kind != pddl::Pddl3Kind::kSometimeBefore && c.kind != pddl::Pddl3Kind::kSometimeAfter) c.b.clear();
      c.t1 = static_cast<Time>(pick(30)) * base.task.resolution / 2;
      c.t2 = c.t1 + static_cast<Time>(1 + pick(12)) * base.task.resolution / 2;
      c.text = absl::StrCat("random ", round, ".", k);
      c.where = "random";
      spec.constraints.push_back(c);
    }
    std::string what;
    for (const auto& c : spec.constraints) {
      absl::StrAppend(&what, " kind ", static_cast<int>(c.kind), " a");
      for (const Pddl3Literal& x : c.a) absl::StrAppend(&what, " ", x.fact, x.positive ? "+" : "-");
      if (!c.b.empty()) absl::StrAppend(&what, " b");
      for (const Pddl3Literal& x : c.b) absl::StrAppend(&what, " ", x.fact, x.positive ? "+" : "-");
      absl::StrAppend(&what, " t ", c.t1, "-", c.t2, ";");
    }
    pop::SolveOptions o;
    o.search.time_limit_seconds = 2;
    o.search.max_expansions = 5000;
    absl::StatusOr<SoftSolveResult> r = SolveWithPreferences(base.task, spec, o);
    if (!r.ok()) {
      ASSERT_EQ(r.status().code(), absl::StatusCode::kUnimplemented) << r.status();
      ++refused;
      continue;
    }
    if (r->result.outcome == pop::Outcome::kUnsolvable) {
      EXPECT_FALSE(ViolatedConstraints(base.task, spec, plain_plan).empty())
          << "round " << round << what << ": called unsolvable, but the unconstrained plan meets the constraints: "
          << r->result.reason;
      ++unsolvable;
      continue;
    }
    if (r->result.outcome != pop::Outcome::kSolved) {
      ++other;
      continue;
    }
    ++solved;
    EXPECT_TRUE(ViolatedConstraints(base.task, spec, r->plan).empty())
        << "round " << round << what << "\n" << pop::FormatIpcPlan(r->result.plan);
    ExpectValid(base.task, r->plan);
    ExpectValid(*r->compiled, pop::ToIpcPlan(r->result.plan));
  }
  std::cout << "random constraints: " << solved << " solved, " << unsolvable << " unsolvable, " << refused
            << " refused (a timed literal changes a monitored literal), " << other << " budget\n";
  EXPECT_GT(solved, 100);
}

}  // namespace
}  // namespace sextant::planner::pddl3
