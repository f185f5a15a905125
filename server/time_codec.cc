#include "server/time_codec.h"

#include <google/protobuf/duration.pb.h>

#include <algorithm>
#include <string>

#include "absl/numeric/int128.h"
#include "absl/strings/str_cat.h"

namespace sextant::server {
namespace {

constexpr int64_t kNanosPerSecond = 1'000'000'000;

}  // namespace

void TimeCodec::Put(stn::Time ticks, google::protobuf::Duration* out) const {
  ticks = std::clamp<stn::Time>(ticks, -stn::kMaxFinite, stn::kMaxFinite);
  // ns = ticks * unit_seconds * 1e9 / resolution, to the nearest nanosecond.
  const absl::int128 num = static_cast<absl::int128>(ticks) * unit_seconds_ * kNanosPerSecond;
  const absl::int128 den = resolution_;
  absl::int128 ns = (num >= 0 ? num + den / 2 : num - den / 2) / den;
  // Duration's own limit (about 10,000 years) is far beyond any mission; clamp regardless.
  const absl::int128 kMaxNanos = static_cast<absl::int128>(315'576'000'000) * kNanosPerSecond;
  ns = std::clamp(ns, -kMaxNanos, kMaxNanos);
  out->set_seconds(static_cast<int64_t>(ns / kNanosPerSecond));
  out->set_nanos(static_cast<int32_t>(ns % kNanosPerSecond));
}

absl::StatusOr<stn::Time> TimeCodec::Get(const google::protobuf::Duration& d,
                                         std::string_view field, Round round) const {
  const std::string f(field);
  if (d.nanos() <= -kNanosPerSecond || d.nanos() >= kNanosPerSecond ||
      (d.seconds() > 0 && d.nanos() < 0) || (d.seconds() < 0 && d.nanos() > 0)) {
    return absl::InvalidArgumentError(
        absl::StrCat(f, ": not a valid google.protobuf.Duration (seconds ", d.seconds(),
                     ", nanos ", d.nanos(), ")"));
  }
  if (d.seconds() < 0 || d.nanos() < 0) {
    return absl::InvalidArgumentError(absl::StrCat(f, ": must not be negative"));
  }
  const absl::int128 ns = static_cast<absl::int128>(d.seconds()) * kNanosPerSecond + d.nanos();
  // ticks = ns * resolution / (unit_seconds * 1e9)
  const absl::int128 num = ns * resolution_;
  const absl::int128 den = static_cast<absl::int128>(unit_seconds_) * kNanosPerSecond;
  absl::int128 ticks = num / den;
  const absl::int128 rest = num % den;
  if (round == Round::kUp && rest != 0) ++ticks;
  if (round == Round::kNearest && 2 * rest >= den) ++ticks;
  if (ticks > stn::kMaxFinite) {
    return absl::InvalidArgumentError(
        absl::StrCat(f, ": ", d.seconds(), " s is beyond the longest mission time"));
  }
  return static_cast<stn::Time>(ticks);
}

}  // namespace sextant::server
