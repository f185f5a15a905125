// The resolution the front end chooses when none is given (issue 15, part 1): integer and
// millisecond domains keep 1000 ticks per time unit exactly as before; durations such as 1/3,
// 20/7, 86/9 or 0.5297 and timed-literal times make it the smallest multiple of 1000 at which
// every one is a whole number of ticks; when that would not fit, values are rounded to 1e6
// ticks per unit with a note. A load never refuses a duration for not being a whole tick
// unless the caller fixed the resolution.

#include <string>
#include <string_view>
#include <vector>

#include "absl/strings/str_cat.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "planner/pddl/load.h"
#include "planner/pddl/names.h"
#include "tests/planner/pddl/test_util.h"

namespace sextant::planner::pddl {
namespace {

using ::testing::HasSubstr;
using ::testing::IsEmpty;

// One action per listed duration expression, `(a0)`, `(a1)`, ...; `til` is an optional timed
// literal time.
std::string RationalDomain(const std::vector<std::string>& durations) {
  std::string out = R"((define (domain r) (:requirements :durative-actions :timed-initial-literals)
  (:predicates (p) (q) (done)))";
  for (size_t i = 0; i < durations.size(); ++i) {
    absl::StrAppend(&out, "\n  (:durative-action a", i, " :parameters () :duration ", durations[i],
                    "\n    :condition (at start (p)) :effect (at end (q)))");
  }
  return out + ")\n";
}

std::string RationalProblem(std::string_view til = "") {
  std::string init = "(p)";
  if (!til.empty()) absl::StrAppend(&init, " (at ", std::string(til), " (done))");
  return absl::StrCat("(define (problem r1) (:domain r) (:init ", init, ") (:goal (q)))");
}

struct Loaded {
  Task task;
  GroundStats stats;
};

Loaded LoadRational(const std::vector<std::string>& durations, std::string_view til = "",
                    const LoadOptions& options = {}) {
  Loaded out;
  absl::StatusOr<Task> task = Load(RationalDomain(durations), RationalProblem(til), options, &out.stats);
  EXPECT_TRUE(task.ok()) << task.status();
  if (task.ok()) out.task = std::move(*task);
  return out;
}

TEST(PddlResolution, IntegerAndMillisecondDomainsKeepTheUsualResolution) {
  GroundStats stats;
  absl::StatusOr<Task> task = Load(kTransitDomain, kTransitProblem, {}, &stats);
  ASSERT_TRUE(task.ok()) << task.status();
  EXPECT_EQ(task->resolution, 1000);
  EXPECT_EQ(task->epsilon, 1);
  EXPECT_EQ(stats.resolution, 1000);
  EXPECT_TRUE(stats.resolution_chosen);
  EXPECT_THAT(stats.resolution_note, IsEmpty());
  const Loaded ms = LoadRational({"(= ?duration 2.125)", "(= ?duration 7)", "(<= ?duration 0.001)"}, "12.5");
  EXPECT_EQ(ms.task.resolution, 1000);
  EXPECT_EQ(ms.task.actions[0].min_duration, 2125);
  EXPECT_EQ(ms.task.timed_literals[0].time, 12500);
  EXPECT_EQ(ms.stats.rounded_durations, 0);
}

TEST(PddlResolution, OneThirdGivesThreeThousandTicksPerUnit) {
  const Loaded l = LoadRational({"(= ?duration (/ 1 3))", "(= ?duration 2)"});
  EXPECT_EQ(l.task.resolution, 3000);
  EXPECT_EQ(l.task.epsilon, 3);  // still 0.001 time units
  ASSERT_EQ(l.task.actions.size(), 2u);
  EXPECT_EQ(l.task.actions[0].min_duration, 1000);
  EXPECT_EQ(l.task.actions[0].max_duration, 1000);
  EXPECT_EQ(l.task.actions[1].min_duration, 6000);
  EXPECT_EQ(l.stats.rounded_durations, 0);
  EXPECT_THAT(l.stats.resolution_note, HasSubstr("resolution 3000 ticks per time unit"));
}

TEST(PddlResolution, TheLeastCommonMultipleOfEveryDenominator) {
  const Loaded l = LoadRational(
      {"(= ?duration (/ 20 7))", "(= ?duration (/ 86 9))", "(= ?duration 0.5297)", "(>= ?duration (/ 1 3))",
       "(and (>= ?duration (/ 1 6)) (<= ?duration 2.5))"});
  EXPECT_EQ(l.task.resolution, 630000);  // lcm(1000, 7, 9, 10000, 3, 6)
  EXPECT_EQ(l.task.epsilon, 630);
  ASSERT_EQ(l.task.actions.size(), 5u);
  EXPECT_EQ(l.task.actions[0].min_duration, 1800000);
  EXPECT_EQ(l.task.actions[1].min_duration, 6020000);
  EXPECT_EQ(l.task.actions[2].min_duration, 333711);
  EXPECT_EQ(l.task.actions[3].min_duration, 210000);
  EXPECT_EQ(l.task.actions[3].max_duration, stn::kInfinity);
  EXPECT_EQ(l.task.actions[4].min_duration, 105000);
  EXPECT_EQ(l.task.actions[4].max_duration, 1575000);
  EXPECT_EQ(l.stats.rounded_durations, 0);
}

TEST(PddlResolution, DecimalsFinerThanAMillisecondAndTimedLiteralsCount) {
  EXPECT_EQ(LoadRational({"(= ?duration 0.0005)"}).task.resolution, 2000);
  const Loaded til = LoadRational({"(= ?duration 1)"}, "0.0005");
  EXPECT_EQ(til.task.resolution, 2000);
  ASSERT_EQ(til.task.timed_literals.size(), 1u);
  EXPECT_EQ(til.task.timed_literals[0].time, 1);
  EXPECT_EQ(til.task.actions[0].min_duration, 2000);
  // Durations through static functions: the values of the ground actions count.
  std::string problem(kTransitProblem);
  problem.replace(problem.find("(= (transit vent1 vent2) 0.25)"), 30, "(= (transit vent1 vent2) 0.3333)");
  GroundStats stats;
  absl::StatusOr<Task> task = Load(kTransitDomain, problem, {}, &stats);
  ASSERT_TRUE(task.ok()) << task.status();
  EXPECT_EQ(task->resolution, 10000);
  const std::optional<ActionId> go = FindAction(*task, "go", {"auv1", "vent1", "vent2"});
  ASSERT_TRUE(go.has_value());
  EXPECT_EQ(task->actions[*go].min_duration, 3333);
}

TEST(PddlResolution, BeyondTheSafeRangeDurationsAreRoundedWithANote) {
  // lcm(1000, 7, 11, ..., 31) is about 6.7e12 ticks per unit: rounded to 1e6.
  std::vector<std::string> durations;
  for (int p : {7, 11, 13, 17, 19, 23, 29, 31}) durations.push_back(absl::StrCat("(= ?duration (/ 10 ", p, "))"));
  durations.push_back("(and (>= ?duration (/ 1 7)) (<= ?duration (/ 2 7)))");
  const Loaded l = LoadRational(durations, "0.5");
  EXPECT_EQ(l.task.resolution, 1'000'000);
  EXPECT_EQ(l.task.epsilon, 1000);
  EXPECT_EQ(l.task.actions[0].min_duration, 1428571);  // 10/7 = 1.4285714...: nearest tick
  EXPECT_EQ(l.task.actions[0].max_duration, 1428571);
  EXPECT_EQ(l.task.actions[1].min_duration, 909091);  // 10/11 = 0.9090909...
  EXPECT_EQ(l.task.actions[8].min_duration, 142858);  // bounds round inwards
  EXPECT_EQ(l.task.actions[8].max_duration, 285714);
  EXPECT_EQ(l.task.timed_literals[0].time, 500000);
  EXPECT_EQ(l.stats.rounded_durations, 10);
  EXPECT_EQ(l.stats.rounded_timed_literals, 0);
  EXPECT_THAT(l.stats.resolution_note, HasSubstr("rounded to 1000000 ticks per time unit: 10 duration bounds"));
  EXPECT_THAT(l.stats.resolution_note, HasSubstr("by at most 0.0000005 time units"));
}

TEST(PddlResolution, LongValuesKeepTheRangeByACoarserRounding) {
  // 1/3 with a timed literal at 1e9: 3000 ticks per unit would need 3e12 ticks, beyond the safe
  // range; every power of ten down to 1000 is too fine as well, so 1000 it is, 1/3 rounded.
  const Loaded l = LoadRational({"(= ?duration (/ 1 3))"}, "1000000000");
  EXPECT_EQ(l.task.resolution, 1000);
  EXPECT_EQ(l.task.actions[0].min_duration, 333);
  EXPECT_EQ(l.task.timed_literals[0].time, 1'000'000'000'000);
  EXPECT_EQ(l.stats.rounded_durations, 1);
  EXPECT_THAT(l.stats.resolution_note, HasSubstr("at the 3000 ticks per time unit that would make them exact"));
  EXPECT_THAT(l.stats.resolution_note, HasSubstr("would leave the safe time range; rounded to 1000 ticks"));
  // 1/3 with a timed literal at 1e5: 3000 fits (3e8 ticks).
  EXPECT_EQ(LoadRational({"(= ?duration (/ 1 3))"}, "100000").task.resolution, 3000);
  // 10/7 and a literal at 1e6: 7000 ticks per unit is 7e9 ticks: fits.
  EXPECT_EQ(LoadRational({"(= ?duration (/ 10 7))"}, "1000000").task.resolution, 7000);
}

TEST(PddlResolution, BoundsThatRoundPastEachOtherDropTheAction) {
  std::vector<std::string> durations;
  for (int p : {7, 11, 13, 17, 19, 23, 29, 31}) durations.push_back(absl::StrCat("(= ?duration (/ 1 ", p, "))"));
  // Between 1/3000001 and 1/3000000 there is no tick at 1e6 per unit.
  durations.push_back("(and (>= ?duration (/ 1 3000001)) (<= ?duration (/ 1 3000000)))");
  const Loaded l = LoadRational(durations);
  EXPECT_EQ(l.task.resolution, 1'000'000);
  EXPECT_EQ(l.task.actions.size(), 8u);
  EXPECT_EQ(l.stats.dropped_invalid_duration, 1);
  // Exact contradictions are dropped before any rounding.
  const Loaded c = LoadRational({"(and (>= ?duration (/ 2 3)) (<= ?duration (/ 1 3)))", "(= ?duration 1)"});
  EXPECT_EQ(c.task.actions.size(), 1u);
  EXPECT_EQ(c.stats.dropped_invalid_duration, 1);
  EXPECT_EQ(c.task.resolution, 1000);  // the dropped action's values do not count
}

TEST(PddlResolution, AFixedResolutionStillRefusesOrRounds) {
  LoadOptions fixed;
  fixed.resolution = 1000;
  EXPECT_THAT(LoadError(RationalDomain({"(= ?duration (/ 1 3))"}), RationalProblem(), fixed),
              HasSubstr("duration of (a0) is 1/3 time units, not a whole number of ticks at 1000 ticks per "
                        "time unit"));
  EXPECT_THAT(LoadError(RationalDomain({"(= ?duration 1)"}), RationalProblem("0.0005"), fixed),
              HasSubstr("time of timed initial literal 0.0005 is not a whole number of ticks at 1000"));
  fixed.inexact_durations = InexactDuration::kRound;
  const Loaded l = LoadRational({"(= ?duration (/ 1 3))"}, "", fixed);
  EXPECT_EQ(l.task.resolution, 1000);
  EXPECT_EQ(l.task.actions[0].min_duration, 333);
  EXPECT_FALSE(l.stats.resolution_chosen);
  EXPECT_THAT(l.stats.resolution_note, IsEmpty());
}

TEST(PddlResolution, TooLargeAtAnyResolutionIsDroppedOrRefusedAsBefore) {
  GroundStats stats;
  absl::StatusOr<Task> task =
      Load(RationalDomain({"(= ?duration 1000000000000000)", "(= ?duration (/ 1 3))"}), RationalProblem(), {}, &stats);
  ASSERT_TRUE(task.ok()) << task.status();
  EXPECT_EQ(task->actions.size(), 1u);
  EXPECT_EQ(stats.dropped_invalid_duration, 1);
  EXPECT_EQ(task->resolution, 3000);
  EXPECT_THAT(LoadError(RationalDomain({"(= ?duration 1)"}), RationalProblem("1000000000000000")),
              HasSubstr("time of timed initial literal 1000000000000000 is too large"));
}

TEST(PddlResolution, TheExampleDomainsLoadExactly) {
  const std::string dir = std::string(SEXTANT_EXAMPLES_DIR) + "/features/";
  GroundStats stats;
  absl::StatusOr<Task> task = LoadTaskFromFiles(dir + "rational-durations/domain.pddl",
                                                dir + "rational-durations/p01.pddl", {}, &stats);
  ASSERT_TRUE(task.ok()) << task.status();
  EXPECT_EQ(task->resolution, 630000);
  EXPECT_EQ(stats.rounded_durations, 0);
  const std::optional<ActionId> fill_b = FindAction(*task, "fill", {"b"});
  ASSERT_TRUE(fill_b.has_value());
  EXPECT_EQ(task->actions[*fill_b].min_duration, 86 * 70000);  // 86/9
  task = LoadTaskFromFiles(dir + "rational-durations/domain.pddl", dir + "rational-durations/p02.pddl", {}, &stats);
  ASSERT_TRUE(task.ok()) << task.status();
  EXPECT_EQ(task->resolution, 1'000'000);
  EXPECT_EQ(stats.rounded_durations, 16);  // 8 fills and 8 checks of 1/3
  EXPECT_THAT(stats.resolution_note, HasSubstr("rounded"));
  task = LoadTaskFromFiles(dir + "depot-durations/domain.pddl", dir + "depot-durations/p01.pddl", {}, &stats);
  ASSERT_TRUE(task.ok()) << task.status();
  EXPECT_EQ(task->resolution, 63000);
  EXPECT_EQ(stats.rounded_durations, 0);
}

}  // namespace
}  // namespace sextant::planner::pddl
