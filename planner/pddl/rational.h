#ifndef SEXTANT_PLANNER_PDDL_RATIONAL_H_
#define SEXTANT_PLANNER_PDDL_RATIONAL_H_

// Exact rational numbers for PDDL numbers and duration expressions. PDDL decimal literals are
// exact decimals ("2.5" is 5/2, "0.1" is 1/10): converting them to binary floating point would
// make durations like 0.1 + 0.2 miss their tick. Every operation is checked: on overflow or
// division by zero it returns nullopt, and the caller reports it.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace sextant::planner::pddl {

class Rational {
 public:
  Rational() = default;
  explicit Rational(int64_t value) : num_(value) {}

  // num/den reduced, den > 0; nullopt if den == 0 or on overflow.
  static std::optional<Rational> Make(int64_t num, int64_t den);
  // "12", "-3", "2.50", ".5", "5."; nullopt if not a decimal number or too large/too precise.
  static std::optional<Rational> FromDecimal(std::string_view text);
  // True if `text` has the shape of a PDDL number (whether or not it fits).
  static bool LooksNumeric(std::string_view text);

  int64_t num() const { return num_; }
  int64_t den() const { return den_; }
  bool IsInteger() const { return den_ == 1; }
  bool IsZero() const { return num_ == 0; }
  bool IsNegative() const { return num_ < 0; }

  // "2.5", "-3", or "10/3" when the value is not a finite decimal.
  std::string ToString() const;

  friend bool operator==(const Rational& a, const Rational& b) {
    return a.num_ == b.num_ && a.den_ == b.den_;
  }

 private:
  int64_t num_ = 0;
  int64_t den_ = 1;
};

std::optional<Rational> Add(const Rational& a, const Rational& b);
std::optional<Rational> Sub(const Rational& a, const Rational& b);
std::optional<Rational> Mul(const Rational& a, const Rational& b);
std::optional<Rational> Div(const Rational& a, const Rational& b);  // nullopt if b == 0
std::optional<Rational> Neg(const Rational& a);
// a < b (exact; never overflows).
bool Less(const Rational& a, const Rational& b);

// floor(a) and ceil(a), and the nearest integer (halves away from zero).
int64_t Floor(const Rational& a);
int64_t Ceil(const Rational& a);
int64_t Round(const Rational& a);

}  // namespace sextant::planner::pddl

#endif  // SEXTANT_PLANNER_PDDL_RATIONAL_H_
