#include "planner/plan/ipc_plan.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "planner/plan/plan_reader.h"
#include "tests/planner/plan/auv_task.h"

namespace sextant::planner {
namespace {

using ::testing::HasSubstr;
using testing::AuvTask;

TEST(FormatTimeTest, PrintsExactDecimalsForTheResolution) {
  EXPECT_EQ(FormatTime(12001, 1000), "12.001");
  EXPECT_EQ(FormatTime(60000, 1000), "60.000");
  EXPECT_EQ(FormatTime(0, 1000), "0.000");
  EXPECT_EQ(FormatTime(-1500, 1000), "-1.500");
  EXPECT_EQ(FormatTime(60, 1), "60");
  EXPECT_EQ(FormatTime(1, 8), "0.125");
  EXPECT_EQ(FormatTime(123456789012345, 1000000), "123456789.012345");
}

TEST(FormatTimeTest, ResolutionsWithoutExactDecimalsRoundToEnoughDigits) {
  // max(6, digits of the resolution + 1) decimals, to the nearest: below a tenth of a tick.
  EXPECT_EQ(FormatTime(1, 3), "0.333333");
  EXPECT_EQ(FormatTime(2, 3), "0.666667");
  EXPECT_EQ(FormatTime(1000, 3000), "0.333333");
  EXPECT_EQ(FormatTime(2999, 3000), "0.999667");
  EXPECT_EQ(FormatTime(3000, 3000), "1.000000");
  EXPECT_EQ(FormatTime(-2000, 3000), "-0.666667");
  EXPECT_EQ(FormatTime(1800000, 630000), "2.8571429");  // 20/7: 7 decimals at 630000
  EXPECT_EQ(FormatTime(6020000 + 630, 630000), "9.5565556");  // 86/9 + 0.001
  EXPECT_EQ(FormatTime(1, 999999937), "0.0000000010");
  EXPECT_EQ(FormatTime(599, 999), "0.599600");  // 0.5995995996: carries through the nines
  EXPECT_EQ(FormatTimeCompact(3000, 3000), "1");
  EXPECT_EQ(FormatTimeCompact(1000, 3000), "0.333333");
}

TEST(ParseTimeTest, ReadsBackEveryTickPrintedAtResolutionsWithoutExactDecimals) {
  for (Time resolution : {3, 7, 3000, 7000, 63000, 630000, 999999937}) {
    for (Time ticks : {Time{0}, Time{1}, Time{2}, resolution - 1, resolution, resolution + 1, 12345 * resolution + 7,
                       Time{86} * resolution / 9}) {
      const std::string text = FormatTime(ticks, resolution);
      absl::StatusOr<Time> back = ParseTime(text, resolution);
      ASSERT_TRUE(back.ok()) << text << " " << back.status();
      EXPECT_EQ(*back, ticks) << text << " at " << resolution;
      EXPECT_EQ(ParseTime(FormatTimeCompact(ticks, resolution), resolution).value(), ticks);
    }
  }
  // Any decimal is taken to the nearest tick there (none is exact): also other planners' texts.
  EXPECT_EQ(ParseTime("0.3333", 3000).value(), 1000);
  EXPECT_EQ(ParseTime("0.333", 3000).value(), 999);
  EXPECT_EQ(ParseTime("-0.333333", 3000).value(), -1000);
}

TEST(FormatTimeTest, CompactDropsTrailingZeros) {
  EXPECT_EQ(FormatTimeCompact(12500, 1000), "12.5");
  EXPECT_EQ(FormatTimeCompact(60000, 1000), "60");
  EXPECT_EQ(FormatTimeCompact(261004, 1000), "261.004");
  EXPECT_EQ(FormatTimeCompact(7, 1), "7");
}

TEST(ParseTimeTest, ParsesDecimalsExactly) {
  EXPECT_EQ(ParseTime("12.001", 1000).value(), 12001);
  EXPECT_EQ(ParseTime("60", 1000).value(), 60000);
  EXPECT_EQ(ParseTime(".5", 1000).value(), 500);
  EXPECT_EQ(ParseTime("+3.25", 1000).value(), 3250);
  EXPECT_EQ(ParseTime("-2", 1000).value(), -2000);
  EXPECT_EQ(ParseTime("0.125", 8).value(), 1);
  EXPECT_EQ(ParseTime("1.0000000000000000000000", 1000).value(), 1000);
}

TEST(ParseTimeTest, RefusesWhatIsNotAWholeNumberOfTicks) {
  const auto r = ParseTime("0.0005", 1000);
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(std::string(r.status().message()),
              HasSubstr("0.0005 is not a whole number of ticks at resolution 1/1000"));
}

TEST(ParseTimeTest, RefusesGarbageAndOverflow) {
  for (const char* bad : {"", "abc", "1e3", "1.2.3", "-", ".", "12a"}) {
    const auto r = ParseTime(bad, 1000);
    ASSERT_FALSE(r.ok()) << bad;
    EXPECT_THAT(std::string(r.status().message()), HasSubstr("is not a decimal number")) << bad;
  }
  const auto big = ParseTime("99999999999999999999999", 1000);
  ASSERT_FALSE(big.ok());
  EXPECT_THAT(std::string(big.status().message()), HasSubstr("too large"));
}

TEST(WritePlanTest, WritesIpcLines) {
  const Task task = AuvTask();
  IpcPlan plan;
  plan.actions = {{0, testing::kGoSV1, 60000}, {60001, testing::kGoV1V2, 65000}};
  EXPECT_EQ(WritePlan(task, plan),
            "0.000: (go auv1 surface vent1) [60.000]\n"
            "60.001: (go auv1 vent1 vent2) [65.000]\n");
}

TEST(WritePlanTest, RoundTripsThroughText) {
  const Task task = AuvTask();
  IpcPlan plan;
  plan.actions = {{0, testing::kGoSV1, 60000},
                  {60001, testing::kGoV1V2, 65000},
                  {125002, testing::kSampleV2, 11000},
                  {136003, testing::kGoV2V1, 65000},
                  {201004, testing::kGoV1S, 60000},
                  {333333, testing::kSampleV1, 1}};
  const std::string text = WritePlan(task, plan);
  const auto back = ReadPlan(task, text, "round.plan");
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(*back, plan);
  EXPECT_EQ(WritePlan(task, *back), text);
}

TEST(SortPlanTest, OrdersByStartThenAction) {
  IpcPlan plan;
  plan.actions = {{5, 2, 1}, {0, 3, 1}, {5, 1, 1}};
  SortPlan(plan);
  EXPECT_EQ(plan.actions[0].action, 3);
  EXPECT_EQ(plan.actions[1].action, 1);
  EXPECT_EQ(plan.actions[2].action, 2);
  EXPECT_EQ(Makespan(plan), 6);
}

}  // namespace
}  // namespace sextant::planner
