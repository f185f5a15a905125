// `sextant solve` and `sextant validate` on PDDL3 problems (issue 25 §3), as a user runs them:
// the plan's comment lines name the violated preferences, validate reads them back, prints each
// violated preference, and calls a plan that breaks a hard constraint invalid with its place.

#include <fstream>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/clients/cli/run_process.h"

namespace sextant::cli {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;
using testing::ProcessResult;
using testing::RunProcess;

const std::string kDir = testing::kExamples + "/features/pddl3-patrol/";

ProcessResult Sextant(std::vector<std::string> args) {
  args.insert(args.begin(), SEXTANT_CLI_PATH);
  return RunProcess(args);
}

std::string WritePlan(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/pddl3-" + name + ".plan";
  std::ofstream(path) << text;
  return path;
}

TEST(SextantPddl3, SolveNamesTheViolatedPreferenceAndValidateAgrees) {
  const ProcessResult solved = Sextant({"solve", kDir + "domain.pddl", kDir + "prefs-z.pddl"});
  ASSERT_EQ(solved.exit_code, 0) << solved.err;
  EXPECT_THAT(solved.out, StartsWith("; preferences: 1 of 2 violated, weight 5 of 15\n"
                                     "; violated: py (weight 5) (photo y) at "));
  EXPECT_THAT(solved.out, HasSubstr("(shoot z)"));
  EXPECT_THAT(solved.err, HasSubstr("pddl3: with preference pz (weight 10): solved"));
  const ProcessResult validated =
      Sextant({"validate", kDir + "domain.pddl", kDir + "prefs-z.pddl", WritePlan("prefs-z", solved.out)});
  EXPECT_EQ(validated.exit_code, 0) << validated.out << validated.err;
  EXPECT_THAT(validated.out, HasSubstr("preference py (weight 5) violated: (photo y) at "));
  EXPECT_THAT(validated.out, ::testing::Not(HasSubstr("preference pz")));
  EXPECT_THAT(validated.out, HasSubstr("\nvalid\n"));
}

TEST(SextantPddl3, AHardConstraintBrokenIsInvalidWithItsPlace) {
  const std::string plan = WritePlan("direct", "0.000: (move base hub) [1.000]\n1.001: (move hub x) [2.000]\n"
                                               "3.001: (shoot x) [1.000]\n");
  const ProcessResult validated = Sextant({"validate", kDir + "domain.pddl", kDir + "sometime.pddl", plan});
  EXPECT_EQ(validated.exit_code, 1) << validated.out << validated.err;
  EXPECT_THAT(validated.out, HasSubstr("invalid: " + kDir + "sometime.pddl:9:17: constraint (sometime (at z)) is violated"));
  // The planner's plan passes by z.
  const ProcessResult solved = Sextant({"solve", kDir + "domain.pddl", kDir + "sometime.pddl"});
  ASSERT_EQ(solved.exit_code, 0) << solved.err;
  EXPECT_THAT(solved.out, HasSubstr("(move base z)"));
  const ProcessResult ok =
      Sextant({"validate", "-q", kDir + "domain.pddl", kDir + "sometime.pddl", WritePlan("via-z", solved.out)});
  EXPECT_EQ(ok.exit_code, 0) << ok.out;
}

TEST(SextantPddl3, AlwaysWithinIsRefusedAtItsPlace) {
  const ProcessResult solved = Sextant({"solve", kDir + "domain.pddl", kDir + "refuse-always-within.pddl"});
  EXPECT_EQ(solved.exit_code, 2);
  EXPECT_THAT(solved.err, HasSubstr("refuse-always-within.pddl:6:17: unsupported feature: (always-within t a b)"));
}

}  // namespace
}  // namespace sextant::cli
