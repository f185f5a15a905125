#include "planner/plan/ipc_plan.h"

#include <algorithm>
#include <limits>
#include <numeric>
#include <tuple>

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

constexpr int kInexactDecimals = 18;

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
  std::string out = negative ? "-" : "";
  absl::StrAppend(&out, magnitude / res);
  int decimals = ExactDecimals(resolution);
  if (decimals < 0) decimals = kInexactDecimals;
  if (decimals == 0) return out;
  out += '.';
  // Long division of the remainder; remainder < res <= INT64_MAX, so remainder * 10 fits.
  uint64_t remainder = magnitude % res;
  for (int i = 0; i < decimals; ++i) {
    remainder *= 10;
    out += static_cast<char>('0' + remainder / res);
    remainder %= res;
  }
  return out;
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
  if (resolution % den != 0) {
    return absl::InvalidArgumentError(absl::StrCat(
        "time ", shown, " is not a whole number of ticks at resolution 1/", resolution));
  }
  const Time ticks = whole * resolution + num * (resolution / den);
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
