// The API's Durations <-> a mission's ticks (server/time_codec.h): exact at the resolution,
// finer times rounded as asked, malformed and negative Durations refused naming the field.

#include "server/time_codec.h"

#include <google/protobuf/duration.pb.h>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace sextant::server {
namespace {

using ::testing::HasSubstr;

google::protobuf::Duration D(int64_t seconds, int32_t nanos) {
  google::protobuf::Duration d;
  d.set_seconds(seconds);
  d.set_nanos(nanos);
  return d;
}

TEST(TimeCodec, MinutesAtTheDefaultResolution) {
  const TimeCodec minutes(1000, 60);  // one tick is 60 ms
  google::protobuf::Duration d;
  minutes.Put(210'000, &d);  // 210 minutes
  EXPECT_EQ(d.seconds(), 12'600);
  EXPECT_EQ(d.nanos(), 0);
  minutes.Put(1, &d);
  EXPECT_EQ(d.seconds(), 0);
  EXPECT_EQ(d.nanos(), 60'000'000);
  EXPECT_EQ(*minutes.Get(D(12'600, 0), "t"), 210'000);
  // Round trip of every tick in a range.
  for (stn::Time t = 0; t < 5000; t += 7) {
    minutes.Put(t, &d);
    EXPECT_EQ(*minutes.Get(d, "t"), t);
  }
}

TEST(TimeCodec, FinerTimesAreRoundedAsAsked) {
  const TimeCodec minutes(1000, 60);
  const google::protobuf::Duration between = D(1, 0);  // 16.67 ticks
  EXPECT_EQ(*minutes.Get(between, "t"), 17);
  EXPECT_EQ(*minutes.Get(between, "t", TimeCodec::Round::kUp), 17);
  EXPECT_EQ(*minutes.Get(between, "t", TimeCodec::Round::kDown), 16);
  EXPECT_EQ(*minutes.Get(D(0, 29'000'000), "t"), 0);  // under half a tick
}

TEST(TimeCodec, NegativeMalformedAndHugeDurationsAreRefusedNamingTheField) {
  const TimeCodec seconds(1000, 1);
  absl::StatusOr<stn::Time> t = seconds.Get(D(-1, 0), "window.earliest");
  EXPECT_EQ(t.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(t.status().message(), HasSubstr("window.earliest: must not be negative"));
  t = seconds.Get(D(1, -5), "observations[0].at");
  EXPECT_EQ(t.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(t.status().message(), HasSubstr("observations[0].at: not a valid"));
  t = seconds.Get(D(0, 1'000'000'000), "duration");
  EXPECT_EQ(t.status().code(), absl::StatusCode::kInvalidArgument);
  t = seconds.Get(D(std::numeric_limits<int64_t>::max(), 0), "window.latest");
  EXPECT_EQ(t.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(t.status().message(), HasSubstr("window.latest"));
}

}  // namespace
}  // namespace sextant::server
