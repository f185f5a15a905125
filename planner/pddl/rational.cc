#include "planner/pddl/rational.h"

#include <numeric>

#include "absl/strings/str_cat.h"

namespace sextant::planner::pddl {
namespace {

// GCC and clang both provide 128-bit integers; __extension__ keeps -Wpedantic quiet.
__extension__ typedef __int128 Int128;

int64_t Abs(int64_t v) { return v < 0 ? -v : v; }  // callers never pass INT64_MIN

}  // namespace

std::optional<Rational> Rational::Make(int64_t num, int64_t den) {
  if (den == 0) return std::nullopt;
  // INT64_MIN has no positive counterpart: refuse it so that negation is always safe.
  if (num == INT64_MIN || den == INT64_MIN) return std::nullopt;
  if (den < 0) {
    num = -num;
    den = -den;
  }
  const int64_t g = std::gcd(Abs(num), den);
  Rational r;
  r.num_ = num / (g == 0 ? 1 : g);
  r.den_ = den / (g == 0 ? 1 : g);
  return r;
}

bool Rational::LooksNumeric(std::string_view text) {
  size_t i = 0;
  if (i < text.size() && (text[i] == '-' || text[i] == '+')) ++i;
  bool digits = false, dot = false;
  for (; i < text.size(); ++i) {
    const char c = text[i];
    if (c >= '0' && c <= '9') {
      digits = true;
    } else if (c == '.' && !dot) {
      dot = true;
    } else {
      return false;
    }
  }
  return digits;
}

std::optional<Rational> Rational::FromDecimal(std::string_view text) {
  if (!LooksNumeric(text)) return std::nullopt;
  size_t i = 0;
  bool negative = false;
  if (text[i] == '-' || text[i] == '+') {
    negative = text[i] == '-';
    ++i;
  }
  // Trailing zeros after the point add precision, not value: stop before them.
  size_t end = text.size();
  if (text.find('.') != std::string_view::npos) {
    while (end > i && text[end - 1] == '0') --end;
  }
  int64_t num = 0, den = 1;
  bool after_dot = false;
  for (; i < end; ++i) {
    const char c = text[i];
    if (c == '.') {
      after_dot = true;
      continue;
    }
    if (__builtin_mul_overflow(num, int64_t{10}, &num)) return std::nullopt;
    if (__builtin_add_overflow(num, int64_t{c - '0'}, &num)) return std::nullopt;
    if (after_dot && __builtin_mul_overflow(den, int64_t{10}, &den)) return std::nullopt;
  }
  return Make(negative ? -num : num, den);
}

std::string Rational::ToString() const {
  if (den_ == 1) return absl::StrCat(num_);
  // A finite decimal iff den has no prime factors but 2 and 5.
  int64_t d = den_;
  int twos = 0, fives = 0;
  while (d % 2 == 0) d /= 2, ++twos;
  while (d % 5 == 0) d /= 5, ++fives;
  const int digits = twos > fives ? twos : fives;
  if (d != 1 || digits > 18) return absl::StrCat(num_, "/", den_);
  int64_t scale = 1;
  for (int k = 0; k < digits; ++k) scale *= 10;
  // num/den == num * (scale/den) / scale; scale/den is exact.
  Int128 scaled = static_cast<Int128>(num_) * (scale / den_);
  const bool negative = scaled < 0;
  if (negative) scaled = -scaled;
  const auto int_part = static_cast<int64_t>(scaled / scale);
  auto frac = static_cast<int64_t>(scaled % scale);
  std::string frac_text(static_cast<size_t>(digits), '0');
  for (int k = digits - 1; k >= 0; --k) {
    frac_text[static_cast<size_t>(k)] = static_cast<char>('0' + frac % 10);
    frac /= 10;
  }
  return absl::StrCat(negative ? "-" : "", int_part, ".", frac_text);
}

std::optional<Rational> Add(const Rational& a, const Rational& b) {
  int64_t x, y, num, den;
  if (__builtin_mul_overflow(a.num(), b.den(), &x)) return std::nullopt;
  if (__builtin_mul_overflow(b.num(), a.den(), &y)) return std::nullopt;
  if (__builtin_add_overflow(x, y, &num)) return std::nullopt;
  if (__builtin_mul_overflow(a.den(), b.den(), &den)) return std::nullopt;
  return Rational::Make(num, den);
}

std::optional<Rational> Neg(const Rational& a) { return Rational::Make(-a.num(), a.den()); }

std::optional<Rational> Sub(const Rational& a, const Rational& b) {
  std::optional<Rational> nb = Neg(b);
  if (!nb) return std::nullopt;
  return Add(a, *nb);
}

std::optional<Rational> Mul(const Rational& a, const Rational& b) {
  int64_t num, den;
  if (__builtin_mul_overflow(a.num(), b.num(), &num)) return std::nullopt;
  if (__builtin_mul_overflow(a.den(), b.den(), &den)) return std::nullopt;
  return Rational::Make(num, den);
}

std::optional<Rational> Div(const Rational& a, const Rational& b) {
  if (b.IsZero()) return std::nullopt;
  int64_t num, den;
  if (__builtin_mul_overflow(a.num(), b.den(), &num)) return std::nullopt;
  if (__builtin_mul_overflow(a.den(), b.num(), &den)) return std::nullopt;
  return Rational::Make(num, den);
}

bool Less(const Rational& a, const Rational& b) {
  return static_cast<Int128>(a.num()) * b.den() < static_cast<Int128>(b.num()) * a.den();
}

int64_t Floor(const Rational& a) {
  int64_t q = a.num() / a.den();
  if (a.num() % a.den() != 0 && a.num() < 0) --q;
  return q;
}

int64_t Ceil(const Rational& a) {
  int64_t q = a.num() / a.den();
  if (a.num() % a.den() != 0 && a.num() > 0) ++q;
  return q;
}

int64_t Round(const Rational& a) {
  // floor(|a| + 1/2) with the sign restored: halves go away from zero.
  const Int128 n = a.num() < 0 ? -static_cast<Int128>(a.num()) : a.num();
  const Int128 r = (2 * n + a.den()) / (2 * static_cast<Int128>(a.den()));
  return static_cast<int64_t>(a.num() < 0 ? -r : r);
}

}  // namespace sextant::planner::pddl
