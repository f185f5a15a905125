#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "planner/pddl/names.h"
#include "tests/planner/pddl/test_util.h"

namespace sextant::planner::pddl {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

class PddlNames : public ::testing::Test {
 protected:
  void SetUp() override {
    absl::StatusOr<Task> t = Load(kTransitDomain, kTransitProblem);
    ASSERT_TRUE(t.ok()) << t.status();
    task_ = std::move(*t);
  }
  Task task_;
};

TEST_F(PddlNames, FindFactAndActionByNameCaseInsensitively) {
  NameIndex names(task_);
  const std::optional<FactId> f = names.FindFact("AT", {"Auv1", "VENT1"});
  ASSERT_TRUE(f.has_value());
  EXPECT_EQ(FactToString(task_.facts[*f]), "(at auv1 vent1)");
  EXPECT_EQ(FindFact(task_, "at", {"auv1", "vent1"}), f);
  EXPECT_FALSE(names.FindFact("at", {"auv1", "island"}).has_value());  // unreachable
  EXPECT_FALSE(names.FindFact("at", {"auv1"}).has_value());
  const std::optional<ActionId> a = names.FindAction("Go", {"auv1", "wp", "vent1"});
  ASSERT_TRUE(a.has_value());
  EXPECT_EQ(ActionToString(task_.actions[*a]), "(go auv1 wp vent1)");
  EXPECT_EQ(FindAction(task_, "go", {"auv1", "wp", "vent1"}), a);
  EXPECT_FALSE(names.FindAction("go", {"auv1", "vent2", "vent1"}).has_value());  // no transit value
}

TEST_F(PddlNames, ParseLiteralGivesTheFactAndPolarity) {
  NameIndex names(task_);
  absl::StatusOr<GroundLiteral> lit = names.ParseLiteral("(sampled vent1)");
  ASSERT_TRUE(lit.ok()) << lit.status();
  EXPECT_EQ(FactToString(task_.facts[lit->fact]), "(sampled vent1)");
  EXPECT_TRUE(lit->positive);
  lit = names.ParseLiteral("  (NOT (at AUV1 surface)) ; comment");
  ASSERT_TRUE(lit.ok()) << lit.status();
  EXPECT_EQ(FactToString(task_.facts[lit->fact]), "(at auv1 surface)");
  EXPECT_FALSE(lit->positive);
}

TEST_F(PddlNames, ParseLiteralNamesWhatIsUnknown) {
  NameIndex names(task_);
  absl::StatusOr<GroundLiteral> lit = names.ParseLiteral("(sampled vent9)");
  ASSERT_FALSE(lit.ok());
  EXPECT_EQ(lit.status().code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(lit.status().message(), "<goal>:1:10: unknown object 'vent9'");
  lit = names.ParseLiteral("(photographed vent1)", "goal text");
  EXPECT_EQ(lit.status().code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(lit.status().message(), "goal text:1:2: unknown predicate 'photographed'");
  lit = names.ParseLiteral("(sampled)");
  EXPECT_EQ(lit.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(lit.status().message(), "<goal>:1:1: wrong number of arguments for predicate 'sampled': expected 1, got 0");
  lit = names.ParseLiteral("(sampled vent1");
  EXPECT_THAT(std::string(lit.status().message()), StartsWith("<goal>:1:1: syntax error"));
  lit = names.ParseLiteral("(sampled ?v)");
  EXPECT_THAT(std::string(lit.status().message()), HasSubstr("variable '?v' in a ground literal"));
}

TEST_F(PddlNames, ParseLiteralExplainsFactsThatAreNotInTheTask) {
  NameIndex names(task_);
  absl::StatusOr<GroundLiteral> lit = names.ParseLiteral("(sampled vent3)");
  EXPECT_EQ(lit.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(std::string(lit.status().message()), HasSubstr("(sampled vent3) can never become true"));
  lit = names.ParseLiteral("(connected wp vent1)");
  EXPECT_EQ(lit.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(std::string(lit.status().message()), HasSubstr("is static"));
}

TEST_F(PddlNames, ParseAction) {
  NameIndex names(task_);
  absl::StatusOr<ActionId> a = names.ParseAction("(go auv1 surface wp)");
  ASSERT_TRUE(a.ok()) << a.status();
  EXPECT_EQ(ActionToString(task_.actions[*a]), "(go auv1 surface wp)");
  EXPECT_EQ(names.ParseAction("(fly auv1)").status().message(), "<action>:1:2: unknown action 'fly'");
  EXPECT_EQ(names.ParseAction("(go auv1)").status().message(),
            "<action>:1:1: wrong number of arguments for action 'go': expected 3, got 1");
  EXPECT_EQ(names.ParseAction("(go auv1 wp vent2)").status().code(), absl::StatusCode::kFailedPrecondition);
}

TEST_F(PddlNames, IndexOutlivesTheTask) {
  auto copy = std::make_unique<Task>(task_);
  NameIndex names(*copy);
  copy.reset();
  EXPECT_TRUE(names.FindFact("sampled", {"vent2"}).has_value());
}

}  // namespace
}  // namespace sextant::planner::pddl
