#ifndef SEXTANT_STN_TIME_H_
#define SEXTANT_STN_TIME_H_

#include <cstdint>
#include <functional>
#include <limits>
#include <string>

namespace sextant::stn {

// Integer time in ticks of the mission's resolution. Infinity is a sentinel well inside int64 so
// that sums of two finite times never overflow; every arithmetic on Time that may meet infinity
// goes through the saturating helpers below.
using Time = int64_t;

inline constexpr Time kInfinity = std::numeric_limits<int64_t>::max() / 4;
// Largest magnitude a finite time may have. Adding two finite times stays below kInfinity.
inline constexpr Time kMaxFinite = kInfinity / 4;

inline constexpr bool IsFinite(Time t) { return t > -kInfinity && t < kInfinity; }

// a + b, saturating at +-kInfinity. +inf + -inf is not meaningful and is never asked for by the
// network (callers only add a finite weight to a bound).
inline constexpr Time AddTime(Time a, Time b) {
  if (a >= kInfinity || b >= kInfinity) return kInfinity;
  if (a <= -kInfinity || b <= -kInfinity) return -kInfinity;
  const Time s = a + b;
  if (s >= kInfinity) return kInfinity;
  if (s <= -kInfinity) return -kInfinity;
  return s;
}

inline constexpr Time NegateTime(Time t) { return -t; }  // symmetric range: never overflows

// "12", "inf", "-inf".
std::string TimeToString(Time t);

// How explanations (conflicts, dynamic-controllability failures) write times and durations. The
// STN knows nothing of mission clocks: the layer above gives its words (planner/time_text.h
// prints "20:05" and "5m"), and without them they are plain ticks (TimeToString).
struct TimeFormat {
  std::function<std::string(Time)> time;      // a time since the origin: "20:05"
  std::function<std::string(Time)> duration;  // a length or a difference, maybe negative: "-5m"

  std::string TimeText(Time t) const {
    return time && IsFinite(t) ? time(t) : TimeToString(t);
  }
  std::string DurationText(Time d) const {
    return duration && IsFinite(d) ? duration(d) : TimeToString(d);
  }
  // One bound of `to - from`, as explanations write it: "b - a <= 5m" between two timepoints,
  // "b >= 20:00" (a time) when `from` is the origin, "a >= 20:00" when `to` is.
  std::string BoundText(const std::string& to_name, const std::string& from_name, bool to_origin,
                        bool from_origin, bool is_max, Time value) const;
  // `to - from in [min, max]`, the same way.
  std::string RangeText(const std::string& to_name, const std::string& from_name, bool to_origin,
                        bool from_origin, Time min, Time max) const;
};

}  // namespace sextant::stn

#endif  // SEXTANT_STN_TIME_H_
