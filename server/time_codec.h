#ifndef SEXTANT_SERVER_TIME_CODEC_H_
#define SEXTANT_SERVER_TIME_CODEC_H_

// The one way the API writes time (proto/sextant/v1/sextant.proto, "Time"): a mission time is
// a google.protobuf.Duration since the origin in the world's time, a duration is a Duration,
// and unbounded is the field absent. The core works in integer ticks of the task's resolution;
// this codec translates between the two for one mission (its resolution and the seconds of
// one PDDL time unit), so that no other file multiplies by a unit.

#include <cstdint>
#include <string_view>

#include "absl/status/statusor.h"
#include "stn/time.h"

namespace google::protobuf {
class Duration;
}  // namespace google::protobuf

namespace sextant::server {

class TimeCodec {
 public:
  // How a finer time than a tick is taken: to the nearest tick, or towards the inside of a
  // window (earliest up, latest down: a window never widens).
  enum class Round { kNearest, kUp, kDown };

  TimeCodec() = default;
  TimeCodec(stn::Time resolution, int64_t unit_seconds)
      : resolution_(resolution), unit_seconds_(unit_seconds) {}

  // `ticks` as a Duration (rounded to the nanosecond). Infinite ticks are the caller's to leave
  // absent; here they saturate at the largest finite time.
  void Put(stn::Time ticks, google::protobuf::Duration* out) const;
  // Ticks of a Duration from a request. INVALID_ARGUMENT naming `field` when it is negative,
  // malformed (seconds and nanos of different signs, nanos out of range) or beyond the
  // largest time a mission holds.
  absl::StatusOr<stn::Time> Get(const google::protobuf::Duration& d, std::string_view field,
                                Round round = Round::kNearest) const;

  stn::Time resolution() const { return resolution_; }
  int64_t unit_seconds() const { return unit_seconds_; }

 private:
  stn::Time resolution_ = 1000;  // ticks per PDDL time unit
  int64_t unit_seconds_ = 1;     // seconds per PDDL time unit
};

}  // namespace sextant::server

#endif  // SEXTANT_SERVER_TIME_CODEC_H_
