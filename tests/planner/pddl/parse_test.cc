// Features of the supported subset, on a messy real-style domain and on small inline ones.

#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "planner/pddl/load.h"
#include "planner/pddl/names.h"
#include "tests/planner/pddl/test_util.h"

namespace sextant::planner::pddl {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;


std::vector<std::string> Names(const Task& task, const std::vector<FactId>& ids) {
  std::vector<std::string> out;
  for (FactId id : ids) out.push_back(FactToString(task.facts[id]));
  return out;
}

class MessyDomain : public ::testing::Test {
 protected:
  void SetUp() override {
    absl::StatusOr<Task> t =
        LoadTaskFromFiles(kData + "/messy-domain.pddl", kData + "/messy-problem.pddl", {}, &stats_);
    ASSERT_TRUE(t.ok()) << t.status();
    task_ = std::move(*t);
  }
  const GroundAction& Action(const std::string& schema, const std::vector<std::string>& args) {
    const std::optional<ActionId> id = FindAction(task_, schema, args);
    EXPECT_TRUE(id.has_value()) << schema;
    return task_.actions[id.value_or(0)];
  }
  Task task_;
  GroundStats stats_;
};

TEST_F(MessyDomain, NamesAreLowerCasedAndConstantsMergeWithObjects) {
  EXPECT_EQ(task_.domain_name, "messy-rovers");
  EXPECT_EQ(task_.problem_name, "messy-1");
  // Constants first, problem objects after; the repeated Base1 and Cam0 appear once.
  EXPECT_THAT(task_.objects, ElementsAre("base1", "cam0", "r1", "wp1", "wp2"));
  ASSERT_EQ(task_.schemas.size(), 3u);
  EXPECT_EQ(task_.schemas[0].name, "navigate");
  EXPECT_EQ(task_.schemas[1].name, "calibrate");  // same name as the predicate: both work
  EXPECT_EQ(task_.schemas[2].name, "take-image");
}

TEST_F(MessyDomain, GroundsEveryApplicableAction) {
  std::vector<std::string> all;
  for (const GroundAction& a : task_.actions) all.push_back(ActionToString(a));
  EXPECT_THAT(all, ElementsAre("(navigate r1 base1 wp1)", "(navigate r1 wp1 base1)", "(navigate r1 wp1 wp2)",
                               "(navigate r1 wp2 wp1)", "(calibrate r1 cam0)", "(take-image r1 cam0 base1)",
                               "(take-image r1 cam0 wp1)", "(take-image r1 cam0 wp2)"));
  EXPECT_EQ(stats_.lifted_actions, 3);
  EXPECT_EQ(stats_.static_predicates, 1);  // visible; daylight changes by timed literals
}

TEST_F(MessyDomain, DurationsFromStaticFunctionsAreExactTicks) {
  EXPECT_EQ(Action("navigate", {"r1", "base1", "wp1"}).min_duration, 2500);  // 10 / 4
  EXPECT_EQ(Action("navigate", {"r1", "wp1", "wp2"}).max_duration, 625);     // 2.5 / 4
  const GroundAction& cal = Action("calibrate", {"r1", "cam0"});
  EXPECT_EQ(cal.min_duration, 1250);  // >= 1.25
  EXPECT_EQ(cal.max_duration, 2500);  // <= 2 * 1.25
  EXPECT_EQ(Action("take-image", {"r1", "cam0", "wp2"}).min_duration, 500);
}

TEST_F(MessyDomain, ConditionsAndEffectsLandInTheirHappenings) {
  const GroundAction& cal = Action("calibrate", {"r1", "cam0"});
  EXPECT_THAT(Names(task_, cal.start_pos), ElementsAre("(daylight)"));
  EXPECT_THAT(Names(task_, cal.over_pos), ElementsAre("(daylight)"));
  EXPECT_THAT(Names(task_, cal.start_add), ElementsAre("(busy r1)"));
  EXPECT_THAT(Names(task_, cal.end_del), ElementsAre("(busy r1)"));
  EXPECT_THAT(Names(task_, cal.end_add), ElementsAre("(calibrate cam0)", "(calibrated cam0)"));
  const GroundAction& nav = Action("navigate", {"r1", "base1", "wp1"});
  EXPECT_THAT(Names(task_, nav.start_pos), ElementsAre("(at r1 base1)"));
  EXPECT_THAT(Names(task_, nav.start_neg), ElementsAre("(busy r1)"));
  EXPECT_TRUE(nav.over_pos.empty());  // (visible ...) is static
  const GroundAction& img = Action("take-image", {"r1", "cam0", "wp2"});
  EXPECT_THAT(Names(task_, img.end_pos), ElementsAre("(daylight)"));
  EXPECT_THAT(Names(task_, img.end_del), ElementsAre("(calibrated cam0)"));
}

TEST_F(MessyDomain, TimedLiteralsGoalsAndMetric) {
  ASSERT_EQ(task_.timed_literals.size(), 2u);
  EXPECT_EQ(task_.timed_literals[0].time, 12500);
  EXPECT_FALSE(task_.timed_literals[0].positive);
  EXPECT_EQ(FactToString(task_.facts[task_.timed_literals[0].fact]), "(daylight)");
  EXPECT_EQ(task_.timed_literals[1].time, 20000);
  EXPECT_TRUE(task_.timed_literals[1].positive);
  EXPECT_THAT(Names(task_, task_.init), ElementsAre("(at r1 base1)", "(daylight)"));
  EXPECT_THAT(Names(task_, task_.goal_pos), ElementsAre("(at r1 base1)", "(has-image wp2)"));
  EXPECT_THAT(Names(task_, task_.goal_neg), ElementsAre("(busy r1)"));
  EXPECT_TRUE(task_.minimize_total_time);
}

constexpr std::string_view kOneAction = R"(
(define (domain d) (:requirements :durative-actions)
  (:predicates (p) (q))
  (:durative-action a :parameters () :duration DURATION
    :condition (at start (p)) :effect (at end (q))))
)";
constexpr std::string_view kOneProblem = "(define (problem p) (:domain d) (:init (p)) (:goal (q)))";

std::string WithDuration(std::string_view duration) {
  std::string s(kOneAction);
  s.replace(s.find("DURATION"), 8, duration);
  return s;
}

absl::StatusOr<GroundAction> OnlyAction(std::string_view duration, const LoadOptions& options = {},
                                        GroundStats* stats = nullptr) {
  absl::StatusOr<Task> task = Load(WithDuration(duration), kOneProblem, options, stats);
  if (!task.ok()) return task.status();
  if (task->actions.size() != 1) return absl::InternalError("expected one action");
  return task->actions[0];
}

TEST(PddlDuration, DecimalsAreExactAtTheResolution) {
  absl::StatusOr<GroundAction> a = OnlyAction("(= ?duration 2.5)");
  ASSERT_TRUE(a.ok()) << a.status();
  EXPECT_EQ(a->min_duration, 2500);
  EXPECT_EQ(a->max_duration, 2500);
  // 0.1 + 0.2 is exactly 0.3: 300 ticks (binary floating point would not be).
  a = OnlyAction("(= ?duration (+ 0.1 0.2))");
  ASSERT_TRUE(a.ok()) << a.status();
  EXPECT_EQ(a->min_duration, 300);
  LoadOptions fine;
  fine.resolution = 1'000'000;
  a = OnlyAction("(= ?duration 0.000001)", fine);
  ASSERT_TRUE(a.ok()) << a.status();
  EXPECT_EQ(a->min_duration, 1);
}

TEST(PddlDuration, OneThirdAtAFixedResolutionIsRefusedUnlessRoundingOrAFitResolution) {
  // (With no resolution given the front end chooses 3000: resolution_test.cc.)
  LoadOptions fixed;
  fixed.resolution = 1000;
  absl::StatusOr<GroundAction> a = OnlyAction("(= ?duration (/ 1 3))", fixed);
  ASSERT_FALSE(a.ok());
  EXPECT_THAT(std::string(a.status().message()),
              HasSubstr("domain.pddl:4:48: duration of (a) is 1/3 time units, not a whole number of ticks at "
                        "1000 ticks per time unit"));
  LoadOptions round;
  round.resolution = 1000;
  round.inexact_durations = InexactDuration::kRound;
  GroundStats stats;
  a = OnlyAction("(= ?duration (/ 2 3))", round, &stats);
  ASSERT_TRUE(a.ok()) << a.status();
  EXPECT_EQ(a->min_duration, 667);  // nearest tick
  EXPECT_EQ(a->max_duration, 667);
  EXPECT_EQ(stats.rounded_durations, 1);
  // Bounds round inwards, so that any duration inside them satisfies the PDDL constraint.
  a = OnlyAction("(and (>= ?duration (/ 1 3)) (<= ?duration (/ 2 3)))", round);
  ASSERT_TRUE(a.ok()) << a.status();
  EXPECT_EQ(a->min_duration, 334);
  EXPECT_EQ(a->max_duration, 666);
  LoadOptions thirds;
  thirds.resolution = 3;
  a = OnlyAction("(= ?duration (/ 1 3))", thirds);
  ASSERT_TRUE(a.ok()) << a.status();
  EXPECT_EQ(a->min_duration, 1);
}

TEST(PddlDuration, InequalitiesAndOpenBounds) {
  absl::StatusOr<GroundAction> a = OnlyAction("(<= ?duration 4)");
  ASSERT_TRUE(a.ok()) << a.status();
  EXPECT_EQ(a->min_duration, 0);
  EXPECT_EQ(a->max_duration, 4000);
  a = OnlyAction("(>= ?duration 4)");
  ASSERT_TRUE(a.ok()) << a.status();
  EXPECT_EQ(a->min_duration, 4000);
  EXPECT_EQ(a->max_duration, stn::kInfinity);
  a = OnlyAction("()");
  ASSERT_TRUE(a.ok()) << a.status();
  EXPECT_EQ(a->min_duration, 0);
  EXPECT_EQ(a->max_duration, stn::kInfinity);
  a = OnlyAction("(and (>= ?duration -1) (<= ?duration 2))");  // a negative lower bound is vacuous
  ASSERT_TRUE(a.ok()) << a.status();
  EXPECT_EQ(a->min_duration, 0);
  EXPECT_EQ(a->max_duration, 2000);
  a = OnlyAction("(= ?duration 0)");
  ASSERT_TRUE(a.ok()) << a.status();
  EXPECT_EQ(a->max_duration, 0);
}

TEST(PddlDuration, ContradictoryConstantBoundsMakeTheActionInapplicable) {
  GroundStats stats;
  absl::StatusOr<Task> task =
      Load(WithDuration("(and (>= ?duration 5) (<= ?duration 3))"), kOneProblem, {}, &stats);
  ASSERT_TRUE(task.ok()) << task.status();
  EXPECT_TRUE(task->actions.empty());
  EXPECT_EQ(stats.dropped_invalid_duration, 1);
}

TEST(PddlDuration, BadResolutionIsRefused) {
  LoadOptions bad;
  bad.resolution = 0;
  absl::StatusOr<GroundAction> a = OnlyAction("(= ?duration 1)", bad);
  ASSERT_FALSE(a.ok());
  EXPECT_THAT(std::string(a.status().message()), HasSubstr("time resolution must be in [1, 1e9]"));
}

TEST(PddlDuration, ResolutionOneRefusesHalfUnits) {
  LoadOptions coarse;
  coarse.resolution = 1;
  absl::StatusOr<GroundAction> a = OnlyAction("(= ?duration 2.5)", coarse);
  ASSERT_FALSE(a.ok());
  EXPECT_THAT(std::string(a.status().message()), HasSubstr("is 2.5 time units, not a whole number of ticks at 1 "));
}

TEST(PddlParse, CommentsAnywhereAndUpperCase) {
  const std::string domain =
      "(DEFINE;c\n(DOMAIN D);c\n(:REQUIREMENTS :DURATIVE-ACTIONS);c\n(:PREDICATES (P);c\n(Q));c\n"
      "(:DURATIVE-ACTION A :PARAMETERS ( ) :DURATION (= ?DURATION 1);c\n"
      ":CONDITION (AT START (P)) :EFFECT (AT END (Q))));trailing";
  absl::StatusOr<Task> task = Load(domain, "(define (problem x);\n(:domain d) (:init (P)) (:goal (Q)))");
  ASSERT_TRUE(task.ok()) << task.status();
  ASSERT_EQ(task->actions.size(), 1u);
  EXPECT_EQ(ActionToString(task->actions[0]), "(a)");
}

TEST(PddlParse, EitherTypesAndSubtypesInParameterDomains) {
  const std::string domain = R"(
(define (domain z) (:requirements :typing :durative-actions)
  (:types car truck - vehicle boat plane)
  (:predicates (ready ?v - (either vehicle boat)) (done ?v - object))
  (:durative-action go :parameters (?v - (either vehicle boat)) :duration (= ?duration 1)
    :condition (at start (ready ?v)) :effect (at end (done ?v))))
)";
  const std::string problem = R"(
(define (problem z1) (:domain z) (:objects c - car t - truck b - boat p - plane)
  (:init (ready c) (ready t) (ready b)) (:goal (done b)))
)";
  absl::StatusOr<Task> task = Load(domain, problem);
  ASSERT_TRUE(task.ok()) << task.status();
  std::vector<std::string> names;
  for (const GroundAction& a : task->actions) names.push_back(ActionToString(a));
  EXPECT_THAT(names, ElementsAre("(go c)", "(go t)", "(go b)"));
}

TEST(PddlParse, UntypedDomainWithoutTypingRequirement) {
  const std::string domain = R"(
(define (domain u) (:requirements :durative-actions)
  (:predicates (at ?x ?y) (road ?x ?y))
  (:durative-action drive :parameters (?t ?a ?b) :duration (= ?duration 3)
    :condition (and (at start (at ?t ?a)) (over all (road ?a ?b)))
    :effect (and (at start (not (at ?t ?a))) (at end (at ?t ?b)))))
)";
  const std::string problem = R"(
(define (problem u1) (:domain u) (:objects t1 x y z)
  (:init (at t1 x) (road x y) (road y z)) (:goal (at t1 z)))
)";
  absl::StatusOr<Task> task = Load(domain, problem);
  ASSERT_TRUE(task.ok()) << task.status();
  std::vector<std::string> names;
  for (const GroundAction& a : task->actions) names.push_back(ActionToString(a));
  EXPECT_THAT(names, ElementsAre("(drive t1 x y)", "(drive t1 y z)"));
}

TEST(PddlParse, FunctionDeclarationsWithAndWithoutNumberType) {
  const std::string domain = R"(
(define (domain f) (:requirements :durative-actions :numeric-fluents)
  (:predicates (p) (q))
  (:functions (a) (b) - number (c))
  (:durative-action x :parameters () :duration (= ?duration (+ (a) (* b (c))))
    :condition (at start (p)) :effect (at end (q))))
)";
  const std::string problem =
      "(define (problem f1) (:domain f) (:init (p) (= (a) 1) (= (b) 2) (= (c) 0.25)) (:goal (q)))";
  absl::StatusOr<Task> task = Load(domain, problem);
  ASSERT_TRUE(task.ok()) << task.status();
  ASSERT_EQ(task->actions.size(), 1u);
  EXPECT_EQ(task->actions[0].min_duration, 1500);
}

TEST(PddlParse, MetricIsOptional) {
  absl::StatusOr<Task> task = Load(kTransitDomain, R"(
(define (problem t) (:domain transit) (:objects auv1 - auv) (:init (at auv1 surface) (= (transit surface surface) 1)) (:goal (at auv1 surface))))");
  ASSERT_TRUE(task.ok()) << task.status();
  EXPECT_FALSE(task->minimize_total_time);
}

}  // namespace
}  // namespace sextant::planner::pddl
