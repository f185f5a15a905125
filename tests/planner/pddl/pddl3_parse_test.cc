// PDDL3 in the front end (issue 25 §3): goal preferences, :constraints (also as preferences),
// is-violated metrics read into a Pddl3Spec resolved against the ground task; what is not
// compiled refused at file:line:col; LoadTask (missions) refuses PDDL3 at its place.

#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "absl/strings/str_cat.h"
#include "planner/pddl/load.h"
#include "planner/pddl/names.h"
#include "tests/planner/pddl/test_util.h"

namespace sextant::planner::pddl {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

constexpr std::string_view kDomain = R"(
(define (domain d)
  (:requirements :durative-actions :typing :constraints :preferences)
  (:types loc)
  (:predicates (at ?l - loc) (link ?a ?b - loc) (seen ?l - loc))
  (:durative-action move
    :parameters (?a ?b - loc)
    :duration (= ?duration 2)
    :condition (and (at start (at ?a)) (over all (link ?a ?b)))
    :effect (and (at start (not (at ?a))) (at end (at ?b)) (at end (seen ?b)))))
)";

std::string Problem(const std::string& goal, const std::string& rest) {
  return absl::StrCat("(define (problem p) (:domain d)\n  (:objects a b c - loc)\n",
                      "  (:init (at a) (link a b) (link b c))\n  (:goal ", goal, ")\n  ", rest, ")\n");
}

absl::StatusOr<Task> Load3(const std::string& problem, Pddl3Spec* spec) {
  return LoadTaskWithPddl3(kDomain, "domain.pddl", problem, "problem.pddl", spec);
}

// problem.pddl:line:col of the first occurrence of `needle`.
std::string Where(const std::string& text, const std::string& needle) {
  return absl::StrCat("problem.pddl:", LineColOf(text, needle));
}

TEST(Pddl3Parse, EveryKindWithWeights) {
  const std::string p = Problem(
      "(and (at c) (preference pc (seen c)) (preference (not (seen b))))",
      "(:constraints (and (always (not (at b))) (sometime (seen b)) (at-most-once (at b))\n"
      "    (sometime-before (at c) (seen b)) (sometime-after (at b) (at c)) (within 10 (at c))\n"
      "    (hold-during 1 2.5 (link a b)) (hold-after 3 (not (at a)))\n"
      "    (preference late (within 4 (at c))) (at end (seen c))))\n"
      "  (:metric minimize (+ (* 10 (is-violated pc)) (* (is-violated late) 2.5) (is-violated late) (total-time)))");
  Pddl3Spec spec;
  absl::StatusOr<Task> task = Load3(p, &spec);
  ASSERT_TRUE(task.ok()) << task.status();
  ASSERT_EQ(spec.constraints.size(), 12u);
  EXPECT_TRUE(task->minimize_total_time);
  const Pddl3Constraint& pc = spec.constraints[0];
  EXPECT_EQ(pc.kind, Pddl3Kind::kGoal);
  EXPECT_EQ(pc.preference, "pc");
  EXPECT_EQ(pc.weight, 10);
  EXPECT_EQ(pc.where, Where(p, "(preference pc"));
  ASSERT_EQ(pc.a.size(), 1u);
  EXPECT_EQ(pc.a[0].fact, FindFact(*task, "seen", {"c"}).value());
  const Pddl3Constraint& anon = spec.constraints[1];
  EXPECT_THAT(anon.preference, StartsWith("anon-"));
  EXPECT_EQ(anon.weight, 1);  // not in the metric
  EXPECT_FALSE(anon.a[0].positive);
  std::vector<Pddl3Kind> kinds;
  for (const Pddl3Constraint& c : spec.constraints) kinds.push_back(c.kind);
  EXPECT_THAT(kinds, ::testing::ElementsAre(Pddl3Kind::kGoal, Pddl3Kind::kGoal, Pddl3Kind::kAlways,
                                            Pddl3Kind::kSometime, Pddl3Kind::kAtMostOnce,
                                            Pddl3Kind::kSometimeBefore, Pddl3Kind::kSometimeAfter,
                                            Pddl3Kind::kWithin, Pddl3Kind::kHoldDuring, Pddl3Kind::kHoldAfter,
                                            Pddl3Kind::kWithin, Pddl3Kind::kGoal));
  for (size_t i = 2; i < 10; ++i) EXPECT_TRUE(spec.constraints[i].hard()) << i;
  EXPECT_EQ(spec.constraints[7].t1, 10 * task->resolution);
  // A static fact is decided: (link a b) holds throughout.
  const Pddl3Constraint& hold = spec.constraints[8];
  EXPECT_EQ(hold.t1, task->resolution);
  EXPECT_EQ(hold.t2, 5 * task->resolution / 2);
  ASSERT_EQ(hold.a.size(), 1u);
  EXPECT_LT(hold.a[0].fact, 0);
  EXPECT_TRUE(hold.a[0].value);
  const Pddl3Constraint& late = spec.constraints[10];
  EXPECT_EQ(late.preference, "late");
  EXPECT_EQ(late.weight, 3.5);  // (* (is-violated late) 2.5) + (is-violated late)
  EXPECT_EQ(late.text, "(within 4 (at c))");
  // The task itself is the problem without PDDL3: one hard goal.
  EXPECT_EQ(task->goal_pos.size(), 1u);
}

// forall over constraints, goal preferences and inside a condition: one instance per object of
// the type, the variable written out; a preference name shared by its instances.
TEST(Pddl3Parse, ForallIsExpanded) {
  const std::string p = Problem(
      "(and (at c) (forall (?l - loc) (preference visit (seen ?l))))",
      "(:constraints (and (forall (?l - loc) (preference once (at-most-once (at ?l))))\n"
      "    (always (forall (?x ?y - loc) (not (link ?y ?x))))))\n"
      "  (:metric minimize (* 3 (is-violated visit)))");
  Pddl3Spec spec;
  absl::StatusOr<Task> task = Load3(p, &spec);
  ASSERT_TRUE(task.ok()) << task.status();
  ASSERT_EQ(spec.constraints.size(), 7u);  // 3 goal preferences, 3 at-most-once, 1 always
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(spec.constraints[i].kind, Pddl3Kind::kGoal);
    EXPECT_EQ(spec.constraints[i].preference, "visit");
    EXPECT_EQ(spec.constraints[i].weight, 3);
    EXPECT_EQ(spec.constraints[i + 3].kind, Pddl3Kind::kAtMostOnce);
    EXPECT_EQ(spec.constraints[i + 3].preference, "once");
    EXPECT_EQ(spec.constraints[i + 3].weight, 1);
  }
  EXPECT_EQ(spec.constraints[0].text, "(seen a)");
  EXPECT_EQ(spec.constraints[2].text, "(seen c)");
  EXPECT_EQ(spec.constraints[4].text, "(at-most-once (at b))");
  const Pddl3Constraint& always = spec.constraints[6];
  EXPECT_TRUE(always.hard());
  ASSERT_EQ(always.a.size(), 9u);  // static (link ?y ?x): decided per pair
  int false_ones = 0;
  for (const Pddl3Literal& l : always.a) false_ones += l.fact < 0 && !l.value ? 1 : 0;
  EXPECT_EQ(false_ones, 2);  // (not (link a b)) and (not (link b c)): the init has both links
}

TEST(Pddl3Parse, LoadTaskRefusesAtThePlace) {
  const std::string p = Problem("(at c)", "(:constraints (sometime (at b)))");
  absl::StatusOr<Task> task = LoadTask(kDomain, "domain.pddl", p, "problem.pddl");
  ASSERT_FALSE(task.ok());
  EXPECT_EQ(task.status().code(), absl::StatusCode::kUnimplemented);
  EXPECT_THAT(std::string(task.status().message()),
              StartsWith(absl::StrCat(Where(p, "(sometime"), ": unsupported feature: PDDL3 preferences and constraints")));
}

struct Refusal {
  const char* name;
  std::string goal, rest;
  std::string at;       // where the error points
  std::string message;  // after "file:line:col: "
  absl::StatusCode code = absl::StatusCode::kUnimplemented;
};

class Pddl3Refusals : public ::testing::TestWithParam<Refusal> {};

TEST_P(Pddl3Refusals, AtFileLineCol) {
  const Refusal& r = GetParam();
  const std::string p = Problem(r.goal, r.rest);
  Pddl3Spec spec;
  absl::StatusOr<Task> task = Load3(p, &spec);
  ASSERT_FALSE(task.ok()) << r.name;
  EXPECT_EQ(task.status().code(), r.code) << task.status();
  EXPECT_THAT(std::string(task.status().message()), StartsWith(absl::StrCat(Where(p, r.at), ": ", r.message)))
      << r.name;
}

INSTANTIATE_TEST_SUITE_P(
    All, Pddl3Refusals,
    ::testing::Values(
        Refusal{"AlwaysWithin", "(at c)", "(:constraints (always-within 3 (at b) (at c)))", "(always-within",
                "unsupported feature: (always-within t a b): it needs a clock"},
        Refusal{"Exists", "(at c)", "(:constraints (always (exists (?l - loc) (at ?l))))", "(exists",
                "unsupported feature: existential PDDL3 condition"},
        Refusal{"ForallBadVariable", "(at c)", "(:constraints (forall (l - loc) (sometime (at l))))", "l - loc",
                "expected a variable like ?x, found 'l'", absl::StatusCode::kInvalidArgument},
        Refusal{"SometimeAfterOfConjunction", "(at c)",
                "(:constraints (sometime-after (and (at b) (seen b)) (at c)))", "(sometime-after",
                "unsupported feature: (sometime-after ...) of a conjunction"},
        Refusal{"Disjunction", "(at c)", "(:constraints (always (or (at b) (at c))))", "(or",
                "unsupported feature: disjunctive PDDL3 condition"},
        Refusal{"NestedModal", "(at c)", "(:constraints (always (sometime (at b))))", "(sometime",
                "unsupported feature: nested modal operator (sometime ...)"},
        Refusal{"NestedPreference", "(at c)", "(:constraints (preference p (preference q (sometime (at b)))))",
                "(preference q", "unsupported feature: nested preference"},
        Refusal{"ForallOfConjunctionInSometimeAfter", "(at c)",
                "(:constraints (sometime-after (at b) (forall (?l - loc) (seen ?l))))", "(sometime-after",
                "unsupported feature: (sometime-after ...) of a conjunction"},
        Refusal{"UnknownPreferenceInMetric", "(and (at c) (preference p (seen c)))",
                "(:metric minimize (is-violated q))", "q))", "unknown preference 'q'",
                absl::StatusCode::kInvalidArgument},
        Refusal{"NegativeWeight", "(and (at c) (preference p (seen c)))",
                "(:metric minimize (* -2 (is-violated p)))", "-2", "unsupported feature: a negative preference weight"},
        Refusal{"Maximize", "(and (at c) (preference p (seen c)))", "(:metric maximize (is-violated p))",
                "(:metric", "unsupported feature: metric"},
        Refusal{"UnknownConstraint", "(at c)", "(:constraints (eventually (at b)))", "(eventually",
                "unknown constraint 'eventually'", absl::StatusCode::kInvalidArgument},
        Refusal{"HoldDuringBackwards", "(at c)", "(:constraints (hold-during 5 2 (at b)))", "2 (at",
                "hold-during: the end time is before the start time", absl::StatusCode::kInvalidArgument},
        Refusal{"WithinNoTime", "(at c)", "(:constraints (within soon (at b)))", "soon",
                "expected a time (a number), found soon", absl::StatusCode::kInvalidArgument}),
    [](const ::testing::TestParamInfo<Refusal>& p) { return std::string(p.param.name); });

}  // namespace
}  // namespace sextant::planner::pddl
