// How Sextant's texts write times (planner/time_text.h): one way, the mission's clock when it
// has one, the time since the origin otherwise, PDDL units only when the world's unit is unknown.

#include "planner/time_text.h"

#include "gtest/gtest.h"

namespace sextant::planner {
namespace {

// The AUV missions: minutes, 1000 ticks a minute, origin 08:00.
constexpr TimeText kAuv{1000, 60, 8 * 60};

TEST(TimeText, ClockTimesWhenTheMissionHasAnOrigin) {
  EXPECT_EQ(kAuv.Time(0), "08:00");
  EXPECT_EQ(kAuv.Time(210'000), "11:30");
  EXPECT_EQ(kAuv.Time(210'001), "11:30:00.06");  // one tick after: the epsilon shows
  EXPECT_EQ(kAuv.Time(720'000), "20:00");
  EXPECT_EQ(kAuv.Time(960'000), "24:00");  // the next day is not folded back to 00:00
  EXPECT_EQ(kAuv.Time(stn::kInfinity), "never");
}

TEST(TimeText, TimeSinceTheOriginWithoutOne) {
  const TimeText seconds{1000, 1, -1};
  EXPECT_EQ(seconds.Time(0), "+0:00:00");
  EXPECT_EQ(seconds.Time(15'000), "+0:00:15");
  EXPECT_EQ(seconds.Time(1'001), "+0:00:01.001");
  EXPECT_EQ(seconds.Time(3'600'000 * 25), "+25:00:00");
  EXPECT_EQ(seconds.Time(-500), "-0:00:00.5");
}

TEST(TimeText, Durations) {
  const TimeText seconds{1000, 1, -1};
  EXPECT_EQ(seconds.Duration(1000), "1s");
  EXPECT_EQ(seconds.Duration(22'500), "22.5s");
  EXPECT_EQ(seconds.Duration(0), "0s");
  EXPECT_EQ(kAuv.Duration(65'000), "1h05m");
  EXPECT_EQ(kAuv.Duration(60'001), "1h00m00.06s");
  EXPECT_EQ(kAuv.Duration(stn::kInfinity), "unbounded");
}

TEST(TimeText, PddlUnitsWhenTheWorldsUnitIsUnknown) {
  const TimeText offline{1000, 0, -1};
  EXPECT_EQ(offline.Time(210'000), "210");
  EXPECT_EQ(offline.Time(12'500), "12.5");
  EXPECT_EQ(offline.Duration(1), "0.001");
  const TimeText thirds{3, 0, -1};
  EXPECT_EQ(thirds.Time(1), "0.333333333333333333");  // digits stop at 18
}

}  // namespace
}  // namespace sextant::planner
