#include "planner/plan/plan_reader.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/planner/plan/auv_task.h"

namespace sextant::planner {
namespace {

using ::testing::HasSubstr;
using testing::AuvTask;

std::string ErrorOf(const Task& task, const std::string& text) {
  const auto r = ReadPlan(task, text, "p.plan");
  if (r.ok()) return "(no error)";
  EXPECT_EQ(r.status().code(), absl::StatusCode::kInvalidArgument);
  return std::string(r.status().message());
}

TEST(ReadPlanTest, ReadsCaseInsensitivelyWithCommentsAndBlankLines) {
  const Task task = AuvTask();
  const auto plan = ReadPlan(task,
                             "; a comment\n"
                             "\n"
                             "  0.000 : ( GO Auv1 SURFACE vent1 )  [60.000] ; trailing comment\r\n"
                             "60.001:(go auv1 vent1 vent2)[65]\n"
                             "125.002: (sample auv1 vent2)\n",
                             "p.plan");
  ASSERT_TRUE(plan.ok()) << plan.status();
  ASSERT_EQ(plan->actions.size(), 3u);
  EXPECT_EQ(plan->actions[0], (TimedAction{0, testing::kGoSV1, 60000}));
  EXPECT_EQ(plan->actions[1], (TimedAction{60001, testing::kGoV1V2, 65000}));
  // A fixed duration may be left out.
  EXPECT_EQ(plan->actions[2], (TimedAction{125002, testing::kSampleV2, 11000}));
}

TEST(ReadPlanTest, EmptyTextIsTheEmptyPlan) {
  const auto plan = ReadPlan(AuvTask(), "", "p.plan");
  ASSERT_TRUE(plan.ok());
  EXPECT_TRUE(plan->actions.empty());
}

TEST(ReadPlanTest, UnknownActionNameIsNamedWithLineAndColumn) {
  EXPECT_EQ(ErrorOf(AuvTask(), "0: (go auv1 surface vent1) [60]\n1: (fly auv1) [2]\n"),
            "p.plan:2:5: unknown action 'fly': the task has no action of that name");
}

TEST(ReadPlanTest, UnknownArgumentsAreNamed) {
  EXPECT_THAT(ErrorOf(AuvTask(), "0: (go auv1 surface vent2) [60]\n"),
              HasSubstr("p.plan:1:4: (go auv1 surface vent2) is not a ground action of the task"));
}

TEST(ReadPlanTest, UnknownObjectsAndUngroundedSchemasAreNamed) {
  Task task = AuvTask();
  task.objects = {"auv1", "surface", "vent1", "vent2"};
  task.schemas = {{"go", 3}, {"sample", 2}, {"recover", 2}};
  EXPECT_EQ(ErrorOf(task, "0: (go auv1 surface vent9) [60]\n"),
            "p.plan:1:21: unknown object 'vent9' in (go auv1 surface vent9)");
  EXPECT_EQ(ErrorOf(task, "0: (recover auv1 surface) [1]\n"),
            "p.plan:1:4: (recover auv1 surface) is not a ground action of the task (wrong types, "
            "false static conditions, no duration, or unreachable from the initial state); "
            "'recover' has no ground action at all");
  EXPECT_EQ(ErrorOf(task, "0: (recover auv1) [1]\n"),
            "p.plan:1:5: action (recover auv1) has 1 arguments; 'recover' takes 2");
}

TEST(ReadPlanTest, WrongArityIsNamed) {
  EXPECT_EQ(ErrorOf(AuvTask(), "0: (go auv1 surface) [60]\n"),
            "p.plan:1:5: action (go auv1 surface) has 2 arguments; 'go' takes 3");
}

TEST(ReadPlanTest, BadNumbersAreNamed) {
  EXPECT_EQ(ErrorOf(AuvTask(), "x: (go auv1 surface vent1) [60]\n"),
            "p.plan:1:1: expected a start time, as in '0.000: (action args) [duration]'");
  EXPECT_EQ(ErrorOf(AuvTask(), "0.0001: (go auv1 surface vent1) [60]\n"),
            "p.plan:1:1: time 0.0001 is not a whole number of ticks at resolution 1/1000");
  EXPECT_EQ(ErrorOf(AuvTask(), "0: (go auv1 surface vent1) [-60]\n"),
            "p.plan:1:29: duration -60 is negative");
  EXPECT_EQ(ErrorOf(AuvTask(), "-1: (go auv1 surface vent1) [60]\n"),
            "p.plan:1:1: start time -1 is negative");
  EXPECT_EQ(ErrorOf(AuvTask(), "0: (go auv1 surface vent1) [6x]\n"),
            "p.plan:1:30: expected ']' after the duration");
}

TEST(ReadPlanTest, SyntaxErrorsAreNamed) {
  EXPECT_EQ(ErrorOf(AuvTask(), "0 (go auv1 surface vent1) [60]\n"),
            "p.plan:1:3: expected ':' after the start time");
  EXPECT_EQ(ErrorOf(AuvTask(), "0: go auv1 surface vent1 [60]\n"),
            "p.plan:1:4: expected '(' before the action name");
  EXPECT_EQ(ErrorOf(AuvTask(), "0: (go auv1 surface vent1 [60]\n"),
            "p.plan:1:27: unexpected '[' in the arguments of go");
  EXPECT_EQ(ErrorOf(AuvTask(), "0: (go auv1 surface vent1\n"),
            "p.plan:1:26: missing ')' after action (go");
  EXPECT_EQ(ErrorOf(AuvTask(), "0: (go auv1 surface vent1) [60] 5: (x)\n"),
            "p.plan:1:33: unexpected text after the action; one action per line");
}

TEST(ReadPlanTest, FlexibleDurationMustBeGiven) {
  Task task = AuvTask();
  task.actions[testing::kSampleV2].max_duration = 20000;
  EXPECT_EQ(ErrorOf(task, "0: (sample auv1 vent2)\n"),
            "p.plan:1:23: missing [duration] for (sample auv1 vent2), whose duration is not fixed");
}

TEST(ReadPlanFileTest, MissingFileIsNotFound) {
  const auto r = ReadPlanFile(AuvTask(), "/nonexistent/x.plan");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(std::string(r.status().message()), HasSubstr("/nonexistent/x.plan"));
}

}  // namespace
}  // namespace sextant::planner
