#ifndef SEXTANT_TESTS_SUPPORT_PROTO_TIME_H_
#define SEXTANT_TESTS_SUPPORT_PROTO_TIME_H_

// The API's times are google.protobuf.Durations since the mission origin. The tests' missions
// mostly run in SECOND time units at the default resolution (1000 ticks per unit), so one tick
// is one millisecond: these helpers write and read times in those ticks.

#include <google/protobuf/duration.pb.h>
#include <google/protobuf/util/time_util.h>

#include <cstdint>

#include "sextant/v1/sextant.pb.h"

namespace sextant {

// Any mission: nanoseconds, and nanoseconds per PDDL time unit (MissionConfig.time_unit).
inline int64_t Ns(const google::protobuf::Duration& d) {
  return google::protobuf::util::TimeUtil::DurationToNanoseconds(d);
}
inline google::protobuf::Duration Nanos(int64_t ns) {
  return google::protobuf::util::TimeUtil::NanosecondsToDuration(ns);
}
inline int64_t NsPerUnit(const v1::MissionInfo& m) {
  switch (m.config().time_unit()) {
    case v1::MINUTE: return int64_t{60'000'000'000};
    case v1::HOUR: return int64_t{3'600'000'000'000};
    default: return int64_t{1'000'000'000};
  }
}

inline google::protobuf::Duration Ms(int64_t ms) {
  return google::protobuf::util::TimeUtil::MillisecondsToDuration(ms);
}
inline int64_t Ms(const google::protobuf::Duration& d) {
  return google::protobuf::util::TimeUtil::DurationToMilliseconds(d);
}

}  // namespace sextant

#endif  // SEXTANT_TESTS_SUPPORT_PROTO_TIME_H_
