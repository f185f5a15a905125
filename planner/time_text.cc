#include "planner/time_text.h"

#include <cstdlib>

#include "absl/numeric/int128.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace sextant::planner {
namespace {

// Ticks as PDDL time units, exact decimals without trailing zeros ("12.5", "210").
std::string Units(stn::Time ticks, stn::Time resolution) {
  const bool negative = ticks < 0;
  const uint64_t a = negative ? 0 - static_cast<uint64_t>(ticks) : static_cast<uint64_t>(ticks);
  const uint64_t r = resolution > 0 ? static_cast<uint64_t>(resolution) : 1;
  std::string out = absl::StrCat(negative ? "-" : "", a / r);
  uint64_t rest = a % r;
  if (rest != 0) {
    out += '.';
    // Digits of rest / r until it ends (at most 18: beyond, the resolution is not decimal).
    for (int i = 0; rest != 0 && i < 18; ++i) {
      rest *= 10;
      out += static_cast<char>('0' + rest / r);
      rest %= r;
    }
  }
  return out;
}

// Nanoseconds in the world for `ticks`, rounded to the nearest.
absl::int128 Nanos(const TimeText& t, stn::Time ticks) {
  const absl::int128 num = static_cast<absl::int128>(ticks) * t.NanosPerUnit();
  const absl::int128 den = t.resolution > 0 ? t.resolution : 1;
  return (num >= 0 ? num + den / 2 : num - den / 2) / den;
}

// ".25" for a fraction of a second given in nanoseconds (trailing zeros dropped), "" for none.
std::string Fraction(int64_t nanos) {
  if (nanos == 0) return "";
  std::string f = absl::StrFormat("%09d", nanos);
  while (!f.empty() && f.back() == '0') f.pop_back();
  return absl::StrCat(".", f);
}

}  // namespace

std::string TimeText::Time(stn::Time ticks) const {
  if (ticks >= stn::kInfinity) return "never";
  if (ticks <= -stn::kInfinity) return "-inf";
  ticks = stn::AddTime(ticks, offset);
  if (unit_seconds <= 0) return Units(ticks, resolution);
  const absl::int128 ns = Nanos(*this, ticks);
  const bool negative = ns < 0;
  const absl::int128 a = negative ? -ns : ns;
  int64_t seconds = static_cast<int64_t>(a / 1'000'000'000);
  const int64_t frac = static_cast<int64_t>(a % 1'000'000'000);
  if (start_minutes >= 0 && !negative) {
    seconds += static_cast<int64_t>(start_minutes) * 60;
    const int64_t h = seconds / 3600, m = (seconds / 60) % 60, s = seconds % 60;
    if (s == 0 && frac == 0) return absl::StrFormat("%02d:%02d", h, m);
    return absl::StrFormat("%02d:%02d:%02d%s", h, m, s, Fraction(frac));
  }
  const int64_t h = seconds / 3600, m = (seconds / 60) % 60, s = seconds % 60;
  return absl::StrFormat("%s%d:%02d:%02d%s", negative ? "-" : "+", h, m, s, Fraction(frac));
}

std::string TimeText::Duration(stn::Time ticks) const {
  if (ticks >= stn::kInfinity) return "unbounded";
  if (unit_seconds <= 0) return Units(ticks, resolution);
  const absl::int128 ns = Nanos(*this, ticks);
  const bool negative = ns < 0;
  const absl::int128 a = negative ? -ns : ns;
  const int64_t seconds = static_cast<int64_t>(a / 1'000'000'000);
  const int64_t frac = static_cast<int64_t>(a % 1'000'000'000);
  const int64_t h = seconds / 3600, m = (seconds / 60) % 60, s = seconds % 60;
  std::string out = negative ? "-" : "";
  if (h > 0) absl::StrAppend(&out, h, "h");
  if (m > 0 || (h > 0 && (s > 0 || frac > 0))) {
    absl::StrAppend(&out, h > 0 ? absl::StrFormat("%02dm", m) : absl::StrCat(m, "m"));
  }
  if (s > 0 || frac > 0 || (h == 0 && m == 0)) {
    absl::StrAppend(&out, (h > 0 || m > 0) ? absl::StrFormat("%02d", s) : absl::StrCat(s),
                    Fraction(frac), "s");
  }
  return out;
}

std::shared_ptr<const stn::TimeFormat> TimeText::Format() const {
  auto f = std::make_shared<stn::TimeFormat>();
  const TimeText text = *this;
  f->time = [text](stn::Time t) { return text.Time(t); };
  f->duration = [text](stn::Time d) { return text.Duration(d); };
  return f;
}

}  // namespace sextant::planner
