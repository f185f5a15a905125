// Grounding rules: static compilation, relaxed reachability, goals on static facts, and the
// counting of ground actions dropped for undefined durations.

#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "planner/pddl/names.h"
#include "tests/planner/pddl/test_util.h"

namespace sextant::planner::pddl {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;

std::vector<std::string> Actions(const Task& task) {
  std::vector<std::string> out;
  for (const GroundAction& a : task.actions) out.push_back(ActionToString(a));
  return out;
}

std::vector<std::string> Facts(const Task& task, const std::vector<FactId>& ids) {
  std::vector<std::string> out;
  for (FactId id : ids) out.push_back(FactToString(task.facts[id]));
  return out;
}

// Chain of locks: open k needs key k, got by opening k-1. Each round of the fixpoint reaches one
// more; blocked doors (static, negative) are never opened.
constexpr std::string_view kLocks = R"(
(define (domain locks) (:requirements :typing :durative-actions :negative-preconditions)
  (:types door)
  (:predicates (key ?d - door) (open ?d - door) (next ?d ?e - door) (blocked ?d - door) (spare))
  (:durative-action unlock :parameters (?d ?e - door) :duration (= ?duration 1)
    :condition (and (at start (key ?d)) (over all (next ?d ?e)) (at start (not (blocked ?e)))
                    (at start (not (spare))))
    :effect (and (at end (open ?e)) (at end (key ?e)) (at end (not (spare))))))
)";

TEST(PddlGroundRules, ReachabilityRunsToAFixpointAndStaticNegativesPrune) {
  const std::string problem = R"(
(define (problem l) (:domain locks) (:objects d0 d1 d2 d3 d4 x - door)
  (:init (key d0) (next d0 d1) (next d1 d2) (next d2 d3) (next d3 d4) (next x d1) (blocked d4))
  (:goal (open d3)))
)";
  GroundStats stats;
  absl::StatusOr<Task> task = Load(kLocks, problem, {}, &stats);
  ASSERT_TRUE(task.ok()) << task.status();
  // d3 -> d4 is blocked (static negative); x -> d1 is unreachable (no key for x).
  EXPECT_THAT(Actions(*task), ElementsAre("(unlock d0 d1)", "(unlock d1 d2)", "(unlock d2 d3)"));
  EXPECT_GE(stats.relaxed_rounds, 2);
  EXPECT_EQ(stats.static_predicates, 2);  // next, blocked
  // (spare) is never true: the negative condition and the delete on it are dropped.
  for (const GroundAction& a : task->actions) {
    EXPECT_THAT(a.start_neg, IsEmpty());
    EXPECT_THAT(a.end_del, IsEmpty());
  }
  EXPECT_THAT(Facts(*task, task->goal_pos), ElementsAre("(open d3)"));
  EXPECT_EQ(stats.unreachable_goals, 0);
}

TEST(PddlGroundRules, GoalsOnStaticFacts) {
  const std::string problem = R"(
(define (problem l) (:domain locks) (:objects d0 d1 - door)
  (:init (key d0) (next d0 d1) (blocked d0))
  (:goal (and (next d0 d1) (not (blocked d1)) (next d1 d0) (not (blocked d0)))))
)";
  GroundStats stats;
  absl::StatusOr<Task> task = Load(kLocks, problem, {}, &stats);
  ASSERT_TRUE(task.ok()) << task.status();
  // (next d0 d1) and (not (blocked d1)) always hold: nothing to do. (next d1 d0) never holds and
  // (blocked d0) always holds: they stay as goals no action can meet, so the task is unsolvable.
  EXPECT_THAT(Facts(*task, task->goal_pos), ElementsAre("(next d1 d0)"));
  EXPECT_THAT(Facts(*task, task->goal_neg), ElementsAre("(blocked d0)"));
  EXPECT_THAT(Facts(*task, task->init), ElementsAre("(key d0)", "(blocked d0)"));
  EXPECT_EQ(stats.unreachable_goals, 1);
  for (const GroundAction& a : task->actions) {
    EXPECT_THAT(a.start_del, IsEmpty());
    EXPECT_THAT(a.end_del, IsEmpty());
  }
}

TEST(PddlGroundRules, EqualityGoals) {
  const std::string always = R"(
(define (problem l) (:domain locks) (:objects d0 d1 - door) (:init (key d0)) (:goal (and (= d0 d0) (not (= d0 d1)) (key d0)))))";
  absl::StatusOr<Task> task = Load(kLocks, always);
  ASSERT_TRUE(task.ok()) << task.status();
  EXPECT_THAT(Facts(*task, task->goal_pos), ElementsAre("(key d0)"));
  const std::string never = R"(
(define (problem l) (:domain locks) (:objects d0 d1 - door) (:init (key d0)) (:goal (= d0 d1))))";
  EXPECT_THAT(LoadError(kLocks, never), HasSubstr("problem.pddl:2:85: goal (= d0 d1) can never hold"));
}

// The sampler needs (powered ?s) over all; only its own at-start effect gives it.
constexpr std::string_view kSelfSupport = R"(
(define (domain self) (:requirements :typing :durative-actions)
  (:types s)
  (:predicates (ready ?x - s) (powered ?x - s) (done ?x - s) (log ?x - s))
  (:durative-action work :parameters (?x - s) :duration (= ?duration 2)
    :condition (and (at start (ready ?x)) (over all (powered ?x)) (at end (log ?x)))
    :effect (and (at start (powered ?x)) (at end (not (powered ?x))) (at end (done ?x))))
  (:durative-action note :parameters (?x - s) :duration (= ?duration 1)
    :condition (over all (powered ?x))
    :effect (at end (log ?x))))
)";

TEST(PddlGroundRules, ConditionsMetByTheActionsOwnStartEffectOrAConcurrentAction) {
  const std::string problem = R"(
(define (problem p) (:domain self) (:objects a b - s) (:init (ready a)) (:goal (done a))))";
  absl::StatusOr<Task> task = Load(kSelfSupport, problem);
  ASSERT_TRUE(task.ok()) << task.status();
  // work a: its over-all (powered a) comes from its own start; its at-end (log a) from note a,
  // which can only run while work a runs (required concurrency). Nothing is possible for b.
  EXPECT_THAT(Actions(*task), ElementsAre("(work a)", "(note a)"));
  NameIndex names(*task);
  const GroundAction& work = task->actions[*names.FindAction("work", {"a"})];
  EXPECT_THAT(Facts(*task, work.over_pos), ElementsAre("(powered a)"));
  EXPECT_THAT(Facts(*task, work.end_pos), ElementsAre("(log a)"));
  EXPECT_THAT(Facts(*task, work.start_add), ElementsAre("(powered a)"));
  EXPECT_THAT(Facts(*task, work.end_del), ElementsAre("(powered a)"));
}

TEST(PddlGroundRules, TimedLiteralsMakeFactsReachable) {
  const std::string problem = R"(
(define (problem p) (:domain self) (:objects a b - s) (:init (at 5 (ready b)) (at 9 (not (ready b))))
  (:goal (done b))))";
  absl::StatusOr<Task> task = Load(kSelfSupport, problem);
  ASSERT_TRUE(task.ok()) << task.status();
  EXPECT_THAT(Actions(*task), ElementsAre("(work b)", "(note b)"));
  EXPECT_THAT(task->init, IsEmpty());
  ASSERT_EQ(task->timed_literals.size(), 2u);
  EXPECT_EQ(task->timed_literals[0].time, 5000);
  EXPECT_EQ(task->timed_literals[1].time, 9000);
}

constexpr std::string_view kComputed = R"(
(define (domain c) (:requirements :typing :durative-actions)
  (:types t)
  (:predicates (at ?x - t) (went ?x ?y - t))
  (:functions (cost ?x ?y - t) (rate))
  (:durative-action go :parameters (?x ?y - t) :duration (= ?duration (/ (cost ?x ?y) (rate)))
    :condition (at start (at ?x)) :effect (at end (went ?x ?y))))
)";

TEST(PddlGroundRules, GroundActionsWithUndefinedDurationsAreDroppedAndCounted) {
  const std::string problem = R"(
(define (problem p) (:domain c) (:objects a b c - t) (:init (at a) (= (rate) 2)
  (= (cost a a) 0) (= (cost a b) -4) (= (cost a c) 3))
  (:goal (went a c))))";
  GroundStats stats;
  absl::StatusOr<Task> task = Load(kComputed, problem, {}, &stats);
  ASSERT_TRUE(task.ok()) << task.status();
  EXPECT_THAT(Actions(*task), ElementsAre("(go a a)", "(go a c)"));
  EXPECT_EQ(task->actions[1].min_duration, 1500);
  EXPECT_EQ(stats.dropped_negative_duration, 1);  // go a b: -2
  EXPECT_EQ(stats.dropped_missing_function, 0);
  const std::string zero_rate = R"(
(define (problem p) (:domain c) (:objects a b - t) (:init (at a) (= (rate) 0) (= (cost a b) 1))
  (:goal (went a b))))";
  task = Load(kComputed, zero_rate, {}, &stats);
  ASSERT_TRUE(task.ok()) << task.status();
  EXPECT_THAT(task->actions, IsEmpty());
  EXPECT_EQ(stats.dropped_invalid_duration, 1);  // division by zero
  EXPECT_EQ(stats.dropped_missing_function, 1);  // go a a: no cost
  EXPECT_EQ(stats.unreachable_goals, 1);
}

TEST(PddlGroundRules, ComputedDurationThatIsNotAWholeTickAtAFixedResolutionIsRefusedWithItsPlace) {
  const std::string problem = R"(
(define (problem p) (:domain c) (:objects a b - t) (:init (at a) (= (rate) 3) (= (cost a b) 1))
  (:goal (went a b))))";
  LoadOptions fixed;  // with no resolution given, 3000 ticks per unit are chosen instead
  fixed.resolution = 1000;
  EXPECT_THAT(LoadError(kComputed, problem, fixed),
              HasSubstr("domain.pddl:6:58: duration of (go a b) is 1/3 time units, not a whole number of ticks"));
}

// Transport on a complete graph: exact counts from the static graph and equality.
std::string CompleteGraphProblem(int n, bool complete) {
  std::string objects, init = "(at t l0)";
  for (int i = 0; i < n; ++i) {
    absl::StrAppend(&objects, " l", i);
    for (int j = 0; j < n; ++j) {
      if (complete || j == i + 1) absl::StrAppend(&init, " (road l", i, " l", j, ")");
    }
  }
  return absl::StrCat("(define (problem g) (:domain g) (:objects t - truck", objects, " - loc) (:init ", init,
                      ") (:goal (at t l", n - 1, ")))");
}

constexpr std::string_view kGraph = R"(
(define (domain g) (:requirements :typing :durative-actions :equality :negative-preconditions)
  (:types truck loc)
  (:predicates (at ?t - truck ?l - loc) (road ?a ?b - loc))
  (:durative-action drive :parameters (?t - truck ?a ?b - loc) :duration (= ?duration 1)
    :condition (and (at start (at ?t ?a)) (at start (road ?a ?b)) (at start (not (= ?a ?b))))
    :effect (and (at start (not (at ?t ?a))) (at end (at ?t ?b)))))
)";

TEST(PddlGroundRules, ExactCountsOnLargerGraphs) {
  GroundStats stats;
  absl::StatusOr<Task> task = Load(kGraph, CompleteGraphProblem(60, true), {}, &stats);
  ASSERT_TRUE(task.ok()) << task.status();
  EXPECT_EQ(task->actions.size(), 60u * 59u);  // self-loops fail (not (= ?a ?b))
  EXPECT_EQ(task->facts.size(), 60u);
  EXPECT_EQ(stats.static_facts, 3600);
  task = Load(kGraph, CompleteGraphProblem(60, false), {}, &stats);
  ASSERT_TRUE(task.ok()) << task.status();
  EXPECT_EQ(task->actions.size(), 59u);  // a chain
}

TEST(PddlGroundRules, LimitsStopBlowUps) {
  LoadOptions small;
  small.max_ground_actions = 100;
  absl::StatusOr<Task> task = Load(kGraph, CompleteGraphProblem(60, true), small);
  ASSERT_FALSE(task.ok());
  EXPECT_EQ(task.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(std::string(task.status().message()), HasSubstr("limit of 100 ground actions"));
  LoadOptions steps;
  steps.max_binding_steps = 1000;
  task = Load(kGraph, CompleteGraphProblem(60, true), steps);
  ASSERT_FALSE(task.ok());
  EXPECT_EQ(task.status().code(), absl::StatusCode::kResourceExhausted);
}

TEST(PddlGroundRules, ConstantsAndRepeatedVariablesInAtoms) {
  const std::string domain = R"(
(define (domain k) (:requirements :durative-actions)
  (:constants home)
  (:predicates (link ?a ?b) (at ?a) (loop-seen ?a))
  (:durative-action back :parameters (?x) :duration (= ?duration 1)
    :condition (and (at start (at ?x)) (at start (link ?x home))) :effect (at end (at home)))
  (:durative-action loop :parameters (?x) :duration (= ?duration 1)
    :condition (at start (link ?x ?x)) :effect (at end (loop-seen ?x))))
)";
  const std::string problem = R"(
(define (problem k1) (:domain k) (:objects a b c)
  (:init (at a) (at b) (link a home) (link c home) (link b b) (link a b)) (:goal (at home))))";
  absl::StatusOr<Task> task = Load(domain, problem);
  ASSERT_TRUE(task.ok()) << task.status();
  EXPECT_THAT(Actions(*task), ElementsAre("(back a)", "(loop b)"));
}

}  // namespace
}  // namespace sextant::planner::pddl
