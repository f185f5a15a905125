#ifndef SEXTANT_STN_TIME_H_
#define SEXTANT_STN_TIME_H_

#include <cstdint>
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

}  // namespace sextant::stn

#endif  // SEXTANT_STN_TIME_H_
