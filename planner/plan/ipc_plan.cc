#include "planner/plan/ipc_plan.h"

#include <algorithm>
#include <limits>
#include <numeric>
#include <tuple>

#include "absl/numeric/int128.h"
#include "absl/strings/str_cat.h"

namespace sextant::planner {
namespace {

// Number of decimals that prints every multiple of 1/resolution exactly, or -1 if the
// resolution has a prime factor other than 2 and 5.
int ExactDecimals(Time resolution) {
  int twos = 0;
  int fives = 0;
  while (resolution % 2 == 0) {
    resolution /= 2;
    ++twos;
  }
  while (resolution % 5 == 0) {
    resolution /= 5;
    ++fives;
  }
  if (resolution != 1) return -1;
  return std::max(twos, fives);
}

// Decimals printed for a resolution without a terminating expansion: at least 6, and enough
// that the rounding error is below a tenth of a tick (10^decimals >= 10 * resolution), so that
// ParseTime recovers the tick from the text.
int InexactDecimals(Time resolution) {
  int digits = 0;
  for (Time r = resolution; r > 0; r /= 10) ++digits;
  return std::max(6, digits + 1);
}

}  // namespace

void SortPlan(IpcPlan& plan) {
  std::stable_sort(plan.actions.begin(), plan.actions.end(),
                   [](const TimedAction& a, const TimedAction& b) {
                     return std::tie(a.start, a.action, a.duration) <
                            std::tie(b.start, b.action, b.duration);
                   });
}

Time Makespan(const IpcPlan& plan) {
  Time makespan = 0;
  for (const TimedAction& a : plan.actions) makespan = std::max(makespan, a.end());
  return makespan;
}

std::string FormatTime(Time ticks, Time resolution) {
  if (resolution <= 0) return absl::StrCat(ticks, "/", resolution);
  const bool negative = ticks < 0;
  // Work on the magnitude as unsigned so that the most negative value does not overflow.
  const uint64_t magnitude =
      negative ? uint64_t{0} - static_cast<uint64_t>(ticks) : static_cast<uint64_t>(ticks);
  const uint64_t res = static_cast<uint64_t>(resolution);
  uint64_t whole = magnitude / res;
  int decimals = ExactDecimals(resolution);
  const bool exact = decimals >= 0;
  if (!exact) decimals = InexactDecimals(resolution);
  // Long division of the remainder; remainder < res <= INT64_MAX, so remainder * 10 fits.
  std::string digits;
  uint64_t remainder = magnitude % res;
  for (int i = 0; i < decimals; ++i) {
    remainder *= 10;
    digits += static_cast<char>('0' + remainder / res);
    remainder %= res;
  }
  // Inexact: to the nearest last digit (halves up), carrying into the whole part.
  if (!exact && remainder >= res - remainder) {
    int i = decimals - 1;
    for (; i >= 0 && digits[i] == '9'; --i) digits[i] = '0';
    if (i >= 0) {
      ++digits[i];
    } else {
      ++whole;
    }
  }
  std::string out = negative && (whole != 0 || digits.find_first_not_of('0') != std::string::npos) ? "-" : "";
  absl::StrAppend(&out, whole);
  if (decimals == 0) return out;
  return absl::StrCat(out, ".", digits);
}

std::string FormatTimeCompact(Time ticks, Time resolution) {
  std::string out = FormatTime(ticks, resolution);
  if (out.find('.') == std::string::npos) return out;
  while (out.back() == '0') out.pop_back();
  if (out.back() == '.') out.pop_back();
  return out;
}

absl::StatusOr<Time> ParseTime(std::string_view text, Time resolution) {
  const std::string shown(text);
  if (resolution <= 0) {
    return absl::InvalidArgumentError(absl::StrCat("resolution ", resolution, " is not positive"));
  }
  size_t i = 0;
  bool negative = false;
  if (i < text.size() && (text[i] == '+' || text[i] == '-')) {
    negative = text[i] == '-';
    ++i;
  }
  // Accumulate the value as a fraction whole + frac_num / frac_den, then scale by the
  // resolution; every step is checked against overflow.
  constexpr Time kLimit = stn::kMaxFinite;
  Time whole = 0;
  Time frac_num = 0;
  Time frac_den = 1;
  bool any_digit = false;
  for (; i < text.size() && text[i] >= '0' && text[i] <= '9'; ++i) {
    any_digit = true;
    if (whole > (kLimit - 9) / 10) {
      return absl::InvalidArgumentError(absl::StrCat("number '", shown, "' is too large"));
    }
    whole = whole * 10 + (text[i] - '0');
  }
  if (i < text.size() && text[i] == '.') {
    ++i;
    for (; i < text.size() && text[i] >= '0' && text[i] <= '9'; ++i) {
      any_digit = true;
      const int digit = text[i] - '0';
      // Trailing zeros add nothing; skip them once the denominator would overflow.
      if (frac_den > std::numeric_limits<Time>::max() / 10) {
        if (digit != 0) {
          return absl::InvalidArgumentError(
              absl::StrCat("number '", shown, "' has more decimals than can be represented"));
        }
        continue;
      }
      frac_num = frac_num * 10 + digit;
      frac_den *= 10;
    }
  }
  if (!any_digit || i != text.size()) {
    return absl::InvalidArgumentError(absl::StrCat("'", shown, "' is not a decimal number"));
  }
  if (whole > kLimit / resolution) {
    return absl::InvalidArgumentError(absl::StrCat("number '", shown, "' is too large"));
  }
  // frac_num / frac_den * resolution must be a whole number of ticks: in lowest terms, the
  // denominator has to divide the resolution. The product then stays below the resolution.
  const Time g = std::gcd(frac_num, frac_den);
  const Time num = frac_num / g;
  const Time den = frac_den / g;
  Time ticks = 0;
  if (resolution % den == 0) {
    ticks = whole * resolution + num * (resolution / den);
  } else if (ExactDecimals(resolution) < 0) {
    // No decimal is exact at this resolution (FormatTime rounds): the nearest tick, halves up.
    const absl::int128 scaled = static_cast<absl::int128>(num) * resolution;
    const absl::int128 q = scaled / den;
    const absl::int128 r = scaled % den;
    ticks = whole * resolution + static_cast<Time>(q) + (2 * r >= den ? 1 : 0);
  } else {
    return absl::InvalidArgumentError(absl::StrCat(
        "time ", shown, " is not a whole number of ticks at resolution 1/", resolution));
  }
  return negative ? -ticks : ticks;
}

std::string WritePlan(const Task& task, const IpcPlan& plan) {
  std::string out;
  for (const TimedAction& a : plan.actions) {
    const std::string name =
        a.action >= 0 && static_cast<size_t>(a.action) < task.actions.size()
            ? ActionToString(task.actions[a.action])
            : absl::StrCat("(<invalid action ", a.action, ">)");
    absl::StrAppend(&out, FormatTime(a.start, task.resolution), ": ", name, " [",
                    FormatTime(a.duration, task.resolution), "]\n");
  }
  return out;
}

}  // namespace sextant::planner
