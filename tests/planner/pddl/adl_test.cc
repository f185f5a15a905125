// ADL inside durative actions and multi-typed objects (issue 15, part 2): each construct is
// parsed and compiled away in grounding; the ground actions (their variants, conditions and
// effects, by name) are what the compilation in planner/pddl/README.md says.

#include <string>
#include <string_view>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_replace.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "planner/pddl/variants.h"
#include "tests/planner/pddl/test_util.h"

namespace sextant::planner::pddl {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::StartsWith;

// "(act a b) start: (p) (not (q)) | over: ... | end: ... | +start: ... | -start: ... | ..."
// listing only the non-empty parts.
std::string DescribeAdl(const Task& task, const GroundAction& a) {
  std::string out = ActionToString(a);
  auto part = [&](std::string_view label, const std::vector<FactId>& pos, const std::vector<FactId>& neg) {
    if (pos.empty() && neg.empty()) return;
    std::vector<std::string> items;
    for (FactId f : pos) items.push_back(FactToString(task.facts[f]));
    for (FactId f : neg) items.push_back(absl::StrCat("(not ", FactToString(task.facts[f]), ")"));
    absl::StrAppend(&out, " | ", std::string(label), ": ", absl::StrJoin(items, " "));
  };
  part("start", a.start_pos, a.start_neg);
  part("over", a.over_pos, a.over_neg);
  part("end", a.end_pos, a.end_neg);
  part("at-start", a.start_add, a.start_del);
  part("at-end", a.end_add, a.end_del);
  return out;
}

std::vector<std::string> DescribeAll(const Task& task, std::string_view schema) {
  std::vector<std::string> out;
  for (const GroundAction& a : task.actions) {
    if (a.schema == schema) out.push_back(DescribeAdl(task, a));
  }
  return out;
}

// A domain over locations with one action `act`; CONDITION and EFFECT are filled in per test.
// (link ?x ?y) and (mark ?x) are static; (at ?x), (p), (q), (r), (done ?x) are fluents, made
// true or false by `set-*` / `clear-*` actions so that every fact is reachable.
constexpr std::string_view kAdlDomain = R"((define (domain adl)
  (:requirements :typing :durative-actions :adl)
  (:types loc node)
  (:predicates (at ?x - loc) (link ?x ?y - loc) (mark ?x - loc) (p) (q) (r) (done ?x - loc) (reached ?n - node))
  (:durative-action set-at :parameters (?x - loc) :duration (= ?duration 1)
    :condition () :effect (at end (at ?x)))
  (:durative-action set-p :parameters () :duration (= ?duration 1) :condition () :effect (at end (p)))
  (:durative-action set-q :parameters () :duration (= ?duration 1) :condition () :effect (at end (q)))
  (:durative-action act
    :parameters (?a - loc)
    :duration (= ?duration 2)
    :condition CONDITION
    :effect EFFECT))
)";

constexpr std::string_view kAdlProblem = R"((define (problem adl-1)
  (:domain adl)
  (:objects l1 l2 l3 - loc)
  (:init (link l1 l2) (link l1 l3) (mark l2))
  (:goal (done l1)))
)";

std::string AdlDomain(std::string_view condition, std::string_view effect) {
  return absl::StrReplaceAll(std::string(kAdlDomain), {{"CONDITION", std::string(condition)}, {"EFFECT", std::string(effect)}});
}

absl::StatusOr<Task> LoadAct(std::string_view condition, std::string_view effect = "(at end (done ?a))",
                             const LoadOptions& options = {}, GroundStats* stats = nullptr) {
  return Load(AdlDomain(condition, effect), kAdlProblem, options, stats);
}

TEST(Adl, ForallWithImplyOnAStaticFactBecomesAConjunction) {
  absl::StatusOr<Task> task = LoadAct("(at start (forall (?x - loc) (imply (link ?a ?x) (at ?x))))");
  ASSERT_TRUE(task.ok()) << task.status();
  EXPECT_THAT(DescribeAll(*task, "act"),
              ElementsAre("(act l1) | start: (at l2) (at l3) | at-end: (done l1)", "(act l2) | at-end: (done l2)",
                          "(act l3) | at-end: (done l3)"));
}

TEST(Adl, ForallOverATypeWithNoObjectsHolds) {
  absl::StatusOr<Task> task = LoadAct("(over all (forall (?n - node) (reached ?n)))");
  ASSERT_TRUE(task.ok()) << task.status();
  EXPECT_EQ(DescribeAll(*task, "act").size(), 3u);
  EXPECT_EQ(DescribeAll(*task, "act")[0], "(act l1) | at-end: (done l1)");
}

TEST(Adl, ExistsSplitsIntoOneVariantPerWitness) {
  GroundStats stats;
  absl::StatusOr<Task> task =
      LoadAct("(at start (exists (?x - loc) (and (link ?a ?x) (at ?x))))", "(at end (done ?a))", {}, &stats);
  ASSERT_TRUE(task.ok()) << task.status();
  // Only l1 links anywhere: two variants, one per linked location; l2 and l3 never apply.
  EXPECT_THAT(DescribeAll(*task, "act"), ElementsAre("(act l1) | start: (at l2) | at-end: (done l1)",
                                                     "(act l1) | start: (at l3) | at-end: (done l1)"));
  EXPECT_EQ(stats.adl_variants, 1);
}

TEST(Adl, NegationIsPushedInwardsAndDisjunctionSplits) {
  absl::StatusOr<Task> task = LoadAct("(and (at start (mark ?a)) (over all (not (and (p) (q)))))");
  ASSERT_TRUE(task.ok()) << task.status();
  EXPECT_THAT(DescribeAll(*task, "act"), ElementsAre("(act l2) | over: (not (p)) | at-end: (done l2)",
                                                     "(act l2) | over: (not (q)) | at-end: (done l2)"));
}

TEST(Adl, ImplyOnFluentsIsADisjunction) {
  absl::StatusOr<Task> task = LoadAct("(and (at start (mark ?a)) (at end (imply (p) (q))))");
  ASSERT_TRUE(task.ok()) << task.status();
  EXPECT_THAT(DescribeAll(*task, "act"), ElementsAre("(act l2) | end: (not (p)) | at-end: (done l2)",
                                                     "(act l2) | end: (q) | at-end: (done l2)"));
}

TEST(Adl, NotExistsIsAConjunctionOfNegations) {
  absl::StatusOr<Task> task =
      LoadAct("(and (at start (mark ?a)) (at start (not (exists (?x - loc) (and (at ?x) (not (= ?x ?a)))))))");
  ASSERT_TRUE(task.ok()) << task.status();
  EXPECT_THAT(DescribeAll(*task, "act"),
              ElementsAre("(act l2) | start: (not (at l1)) (not (at l3)) | at-end: (done l2)"));
}

TEST(Adl, DisjunctsContradictingPlainConditionsAreDropped) {
  absl::StatusOr<Task> task = LoadAct("(and (at start (mark ?a)) (at start (p)) (at start (or (not (p)) (q))))");
  ASSERT_TRUE(task.ok()) << task.status();
  EXPECT_THAT(DescribeAll(*task, "act"), ElementsAre("(act l2) | start: (p) (q) | at-end: (done l2)"));
}

TEST(Adl, AnActionWhoseConditionCanNeverHoldIsNotGrounded) {
  // (r) is never made true by any action.
  absl::StatusOr<Task> task = LoadAct("(at start (or (r) (and (p) (not (p)))))");
  ASSERT_TRUE(task.ok()) << task.status();
  EXPECT_TRUE(DescribeAll(*task, "act").empty());
}

TEST(Adl, ConditionalEffectOnStaticFactsIsDecidedWhileGrounding) {
  absl::StatusOr<Task> task =
      LoadAct("(at start (mark ?a))", "(and (at end (done ?a)) (at end (forall (?x - loc) (when (link ?x ?a) (at ?x)))))");
  ASSERT_TRUE(task.ok()) << task.status();
  EXPECT_THAT(DescribeAll(*task, "act"), ElementsAre("(act l2) | at-end: (at l1) (done l2)"));
}

TEST(Adl, ConditionalEffectOnAFluentSplitsIntoTwoVariants) {
  absl::StatusOr<Task> task = LoadAct("(at start (mark ?a))", "(and (at end (done ?a)) (at start (when (p) (not (q)))))");
  ASSERT_TRUE(task.ok()) << task.status();
  EXPECT_THAT(DescribeAll(*task, "act"), ElementsAre("(act l2) | start: (p) | at-start: (not (q)) | at-end: (done l2)",
                                                     "(act l2) | start: (not (p)) | at-end: (done l2)"));
}

TEST(Adl, ChooseVariantsPicksTheVariantThatHoldsWhereTheActionRuns) {
  absl::StatusOr<Task> task = LoadAct("(at start (mark ?a))", "(and (at end (done ?a)) (at start (when (p) (not (q)))))");
  ASSERT_TRUE(task.ok()) << task.status();
  std::vector<ActionId> act, set_p;
  for (size_t i = 0; i < task->actions.size(); ++i) {
    if (task->actions[i].schema == "act") act.push_back(static_cast<ActionId>(i));
    if (task->actions[i].schema == "set-p") set_p.push_back(static_cast<ActionId>(i));
  }
  ASSERT_EQ(act.size(), 2u);  // [0]: requires (p), deletes (q); [1]: requires (not (p))
  ASSERT_EQ(set_p.size(), 1u);
  // (p) made true before (act l2) starts: the first variant, whichever the plan named.
  EXPECT_THAT(ChooseVariants(*task, {{0, 1000, set_p[0]}, {1001, 2000, act[1]}}), ElementsAre(set_p[0], act[0]));
  // Without it, the second.
  EXPECT_THAT(ChooseVariants(*task, {{0, 2000, act[0]}}), ElementsAre(act[1]));
  // Started at the same time as set-p ends: the condition is read before that happening.
  EXPECT_THAT(ChooseVariants(*task, {{0, 1000, set_p[0]}, {1000, 2000, act[0]}}), ElementsAre(set_p[0], act[1]));
}

TEST(Adl, DeletingTheConditionItselfNeedsNoSplit) {
  // (when (p) (not (p))) at one happening is (not (p)); with the condition at start and the
  // delete at end it is not (p may become true meanwhile), and the action splits.
  absl::StatusOr<Task> task = LoadAct("(at start (mark ?a))", "(and (at end (done ?a)) (at end (when (p) (not (p)))))");
  ASSERT_TRUE(task.ok()) << task.status();
  EXPECT_THAT(DescribeAll(*task, "act"), ElementsAre("(act l2) | at-end: (done l2) (not (p))"));
  task = LoadAct("(at start (mark ?a))", "(and (at end (done ?a)) (when (at start (p)) (at end (not (p)))))");
  ASSERT_TRUE(task.ok()) << task.status();
  EXPECT_EQ(DescribeAll(*task, "act").size(), 2u);
}

TEST(Adl, DurativeWhenChecksItsConditionAtItsTime) {
  // PDDL 2.1: (when (at start c) (at end e)): c is a condition of the start, e happens at the end.
  absl::StatusOr<Task> task =
      LoadAct("(at start (mark ?a))", "(and (at end (done ?a)) (when (and (at start (p)) (at end (q))) (at end (r))))");
  ASSERT_TRUE(task.ok()) << task.status();
  EXPECT_THAT(DescribeAll(*task, "act"),
              ElementsAre("(act l2) | start: (p) | end: (q) | at-end: (r) (done l2)",
                          "(act l2) | start: (not (p)) | at-end: (done l2)",
                          "(act l2) | end: (not (q)) | at-end: (done l2)"));
}

TEST(Adl, ForallWithWhenOnFluentsSplitsPerCondition) {
  absl::StatusOr<Task> task = LoadAct(
      "(at start (mark ?a))",
      "(and (at end (done ?a)) (at end (forall (?x - loc) (when (and (not (= ?x ?a)) (at ?x)) (done ?x)))))");
  ASSERT_TRUE(task.ok()) << task.status();
  // One group per other location (l1, l3): 2 x 2 combinations, in that order.
  EXPECT_THAT(DescribeAll(*task, "act"),
              ElementsAre("(act l2) | end: (at l1) (at l3) | at-end: (done l1) (done l2) (done l3)",
                          "(act l2) | end: (at l1) (not (at l3)) | at-end: (done l1) (done l2)",
                          "(act l2) | end: (at l3) (not (at l1)) | at-end: (done l2) (done l3)",
                          "(act l2) | end: (not (at l1)) (not (at l3)) | at-end: (done l2)"));
}

TEST(Adl, QuantifiedAtStartAdditionsCountForReachability) {
  // `use` needs (r), which only the quantified at-start effect of `act` adds.
  std::string domain = AdlDomain("(at start (mark ?a))", "(and (at end (done ?a)) (at start (forall (?x - loc) (r))))");
  domain = absl::StrReplaceAll(domain, {{"(:durative-action act",
                                         "(:durative-action use :parameters () :duration (= ?duration 1)\n"
                                         "    :condition (over all (r)) :effect (at end (q)))\n"
                                         "  (:durative-action act"}});
  absl::StatusOr<Task> task = Load(domain, kAdlProblem);
  ASSERT_TRUE(task.ok()) << task.status();
  EXPECT_EQ(DescribeAll(*task, "use").size(), 1u);
  EXPECT_THAT(DescribeAll(*task, "act"), ElementsAre("(act l2) | at-start: (r) | at-end: (done l2)"));
}

TEST(Adl, ConditionsOnlyReachableLaterAreRetried) {
  // (act ?a) needs (done ?x) for some ?x linked from ?a; only (act l2) / (act l3) make those
  // true, in a later round of the reachability fixpoint.
  absl::StatusOr<Task> task = LoadAct("(at start (exists (?x - loc) (and (link ?a ?x) (done ?x))))");
  ASSERT_TRUE(task.ok()) << task.status();
  EXPECT_TRUE(DescribeAll(*task, "act").empty());  // nothing makes (done l2) true first
  absl::StatusOr<Task> chained = LoadAct("(at start (or (not (mark ?a)) (exists (?x - loc) (and (link ?a ?x) (done ?x)))))");
  ASSERT_TRUE(chained.ok()) << chained.status();
  // (act l1) and (act l3) apply at once (not marked); (act l1) also through (done l2) once
  // (act l2) could apply... (act l2) needs (done l_) linked from l2: none, so it stays out.
  EXPECT_THAT(DescribeAll(*chained, "act"),
              ElementsAre("(act l1) | at-end: (done l1)", "(act l3) | at-end: (done l3)"));
}

TEST(Adl, QuantifiedVariableShadowsAParameter) {
  // Inside the forall, ?a is the quantified variable: (mark ?a) holds for l2 only, whatever
  // the parameter (which is never marked here).
  absl::StatusOr<Task> task =
      LoadAct("(and (at start (not (mark ?a))) (at start (forall (?a - loc) (imply (mark ?a) (at ?a)))))");
  ASSERT_TRUE(task.ok()) << task.status();
  EXPECT_THAT(DescribeAll(*task, "act"), ElementsAre("(act l1) | start: (at l2) | at-end: (done l1)",
                                                     "(act l3) | start: (at l2) | at-end: (done l3)"));
}

TEST(Adl, TooManyVariantsIsAClearError) {
  LoadOptions options;
  options.max_adl_alternatives = 2;
  absl::StatusOr<Task> task = LoadAct("(at start (exists (?x - loc) (at ?x)))", "(at end (done ?a))", options);
  ASSERT_FALSE(task.ok());
  EXPECT_EQ(task.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(std::string(task.status().message()),
              StartsWith("domain.pddl:9:3: compiling the ADL of (act l1): more than 2 alternatives"));
  EXPECT_THAT(std::string(task.status().message()), HasSubstr("max_adl_alternatives"));
  // Three witnesses fit in the default bound.
  EXPECT_TRUE(LoadAct("(at start (exists (?x - loc) (at ?x)))").ok());
}

TEST(Adl, NestedQuantifiersCountAgainstTheBindingBudget) {
  LoadOptions options;
  options.max_binding_steps = 200;
  absl::StatusOr<Task> task =
      LoadAct("(at start (forall (?w ?x ?y ?z - loc) (or (at ?w) (at ?x) (at ?y) (at ?z))))", "(at end (done ?a))",
              options);
  ASSERT_FALSE(task.ok());
  EXPECT_EQ(task.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(std::string(task.status().message()), HasSubstr("candidate bindings"));
}

TEST(Adl, RequirementsOfAdlAreAccepted) {
  std::string domain = AdlDomain("(at start (mark ?a))", "(at end (done ?a))");
  domain = absl::StrReplaceAll(
      domain, {{":adl", ":adl :quantified-preconditions :conditional-effects :disjunctive-preconditions "
                        ":existential-preconditions :universal-preconditions :negative-preconditions"}});
  EXPECT_TRUE(Load(domain, kAdlProblem).ok());
}

TEST(Adl, UniversalGoalExpandsOverTheObjects) {
  std::string problem = absl::StrReplaceAll(std::string(kAdlProblem),
                                            {{"(:goal (done l1))", "(:goal (forall (?x - loc) (imply (link l1 ?x) (done ?x))))"}});
  // imply is a disjunction: refused in goals; a plain forall is expanded.
  EXPECT_THAT(LoadError(AdlDomain("(at start (mark ?a))", "(at end (done ?a))"), problem),
              HasSubstr("unsupported feature: disjunctive goal"));
  problem = absl::StrReplaceAll(std::string(kAdlProblem), {{"(:goal (done l1))", "(:goal (and (p) (forall (?x - loc) (not (at ?x)))))"}});
  absl::StatusOr<Task> task = Load(AdlDomain("(at start (mark ?a))", "(at end (done ?a))"), problem);
  ASSERT_TRUE(task.ok()) << task.status();
  std::vector<std::string> goals;
  for (FactId f : task->goal_pos) goals.push_back(FactToString(task->facts[f]));
  for (FactId f : task->goal_neg) goals.push_back(absl::StrCat("(not ", FactToString(task->facts[f]), ")"));
  EXPECT_THAT(goals, ElementsAre("(p)", "(not (at l1))", "(not (at l2))", "(not (at l3))"));
}

constexpr std::string_view kKilnDomain = R"((define (domain kilns)
  (:requirements :typing :durative-actions)
  (:types kiln8 kiln20 piece)
  (:constants shared - kiln8 shared - kiln20)
  (:predicates (ready ?k - (either kiln8 kiln20)) (big ?k - kiln20) (baked ?p - piece))
  (:functions (heat ?k - kiln20) - number)
  (:durative-action fire8 :parameters (?k - kiln8) :duration (= ?duration 8)
    :condition () :effect (at end (ready ?k)))
  (:durative-action fire20 :parameters (?k - kiln20) :duration (= ?duration (heat ?k))
    :condition () :effect (at end (ready ?k)))
  (:durative-action bake :parameters (?p - piece ?k - kiln8) :duration (= ?duration 1)
    :condition (at start (ready ?k)) :effect (at end (baked ?p))))
)";

TEST(MultiTypedObjects, BelongToEachDeclaredType) {
  constexpr std::string_view problem = R"((define (problem kilns-1)
  (:domain kilns)
  (:objects kiln0 - kiln8 kiln0 - kiln20 kiln1 - kiln20 kiln0 - kiln8 pa - piece)
  (:init (big kiln0) (= (heat kiln0) 20) (= (heat kiln1) 20) (= (heat shared) 20))
  (:goal (baked pa))))";
  absl::StatusOr<Task> task = Load(kKilnDomain, problem);
  ASSERT_TRUE(task.ok()) << task.status();
  std::vector<std::string> names;
  for (const GroundAction& a : task->actions) names.push_back(ActionToString(a));
  EXPECT_THAT(names, ElementsAre("(fire8 shared)", "(fire8 kiln0)", "(fire20 shared)", "(fire20 kiln0)",
                                 "(fire20 kiln1)", "(bake pa shared)", "(bake pa kiln0)"));
  EXPECT_EQ(task->objects.size(), 4u);  // declared once each in Task::objects
}

TEST(MultiTypedObjects, StillMustBelongToTheTypeUsed) {
  constexpr std::string_view problem = R"((define (problem kilns-1)
  (:domain kilns)
  (:objects kiln0 - kiln8 pa - piece)
  (:init (big kiln0))
  (:goal (baked pa))))";
  EXPECT_THAT(LoadError(kKilnDomain, problem),
              StartsWith("problem.pddl:4:15: type mismatch: argument 1 of 'big' must be of type kiln20"));
}

}  // namespace
}  // namespace sextant::planner::pddl
