#include "gtest/gtest.h"
#include "planner/pddl/rational.h"

namespace sextant::planner::pddl {
namespace {

Rational R(const char* text) { return Rational::FromDecimal(text).value(); }

TEST(PddlRational, DecimalsAreExact) {
  EXPECT_EQ(R("2.5"), *Rational::Make(5, 2));
  EXPECT_EQ(R("0.10"), *Rational::Make(1, 10));
  EXPECT_EQ(R("-3"), Rational(-3));
  EXPECT_EQ(R(".5"), *Rational::Make(1, 2));
  EXPECT_EQ(R("7."), Rational(7));
  EXPECT_EQ(*Add(R("0.1"), R("0.2")), R("0.3"));
  EXPECT_EQ(R("1.0000000000000000000000"), Rational(1));  // trailing zeros add no precision
}

TEST(PddlRational, RejectsNonNumbersAndOverflow) {
  EXPECT_FALSE(Rational::FromDecimal("abc").has_value());
  EXPECT_FALSE(Rational::FromDecimal("1e5").has_value());
  EXPECT_FALSE(Rational::FromDecimal("-").has_value());
  EXPECT_FALSE(Rational::FromDecimal("1.2.3").has_value());
  EXPECT_FALSE(Rational::FromDecimal("99999999999999999999").has_value());
  EXPECT_FALSE(Rational::FromDecimal("0.0000000000000000000001").has_value());
  EXPECT_FALSE(Mul(Rational(INT64_MAX / 2), Rational(3)).has_value());
  EXPECT_FALSE(Div(Rational(1), Rational(0)).has_value());
}

TEST(PddlRational, PrintsDecimalsOrFractions) {
  EXPECT_EQ(R("2.50").ToString(), "2.5");
  EXPECT_EQ(R("-0.125").ToString(), "-0.125");
  EXPECT_EQ(Div(Rational(10), Rational(3))->ToString(), "10/3");
  EXPECT_EQ(Rational(42).ToString(), "42");
}

TEST(PddlRational, Rounding) {
  const Rational third = *Rational::Make(1, 3);
  const Rational minus_half = *Rational::Make(-1, 2);
  EXPECT_EQ(Floor(third), 0);
  EXPECT_EQ(Ceil(third), 1);
  EXPECT_EQ(Round(*Rational::Make(2, 3)), 1);
  EXPECT_EQ(Round(minus_half), -1);
  EXPECT_EQ(Floor(minus_half), -1);
  EXPECT_EQ(Ceil(minus_half), 0);
  EXPECT_TRUE(Less(minus_half, third));
}

}  // namespace
}  // namespace sextant::planner::pddl
