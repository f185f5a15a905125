// `sextant solve` and `sextant validate` on domains with real-valued durations (issue 15,
// part 1), as a user runs them: no flag, a note saying which resolution was chosen and why,
// times printed with enough decimals, and the printed plan valid when read back.

#include <fstream>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/clients/cli/run_process.h"

namespace sextant::cli {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using testing::ProcessResult;
using testing::RunProcess;

ProcessResult RunRationalCli(std::vector<std::string> args) {
  args.insert(args.begin(), SEXTANT_CLI_PATH);
  return RunProcess(args);
}

std::string Feature(const std::string& relative) { return testing::kExamples + "/features/" + relative; }

// Solves, writes the plan to a file, validates it; returns solve's result.
ProcessResult SolveThenValidate(const std::string& dir, const std::string& problem, ProcessResult* validated) {
  const ProcessResult solved =
      RunRationalCli({"solve", Feature(dir + "/domain.pddl"), Feature(dir + "/" + problem)});
  const std::string path = ::testing::TempDir() + "/" + dir + "-" + problem + ".plan";
  std::ofstream(path) << solved.out;
  *validated = RunRationalCli({"validate", Feature(dir + "/domain.pddl"), Feature(dir + "/" + problem), path});
  return solved;
}

TEST(SextantRationalDurations, ThirdsAndSeventhsPlanWithNoFlag) {
  ProcessResult validated;
  const ProcessResult solved = SolveThenValidate("rational-durations", "p01.pddl", &validated);
  ASSERT_EQ(solved.exit_code, 0) << solved.err;
  EXPECT_THAT(solved.err, HasSubstr("note: resolution 630000 ticks per time unit"));
  EXPECT_THAT(solved.out, HasSubstr("[2.8571429]"));  // 20/7, 7 decimals at 630000
  EXPECT_THAT(solved.out, HasSubstr("[9.5555556]"));  // 86/9
  EXPECT_THAT(solved.out, HasSubstr("[0.5297000]"));
  EXPECT_THAT(solved.out, HasSubstr("0.5010000: (fill d) [0.3333333]\n"));  // the pump is free from 0.5
  EXPECT_THAT(solved.out, HasSubstr("0.8353333: (fill c) [0.5297000]\n"));  // 0.501 + 1/3 + 0.001
  EXPECT_EQ(validated.exit_code, 0) << validated.out << validated.err;
  EXPECT_THAT(validated.out, HasSubstr("\nvalid\n"));
}

TEST(SextantRationalDurations, DerivedDepotDurations) {
  ProcessResult validated;
  const ProcessResult solved = SolveThenValidate("depot-durations", "p01.pddl", &validated);
  ASSERT_EQ(solved.exit_code, 0) << solved.err;
  EXPECT_THAT(solved.err, HasSubstr("note: resolution 63000 ticks per time unit"));
  EXPECT_EQ(validated.exit_code, 0) << validated.out << validated.err;
}

TEST(SextantRationalDurations, BeyondTheRangeTheyAreRoundedWithANote) {
  ProcessResult validated;
  const ProcessResult solved = SolveThenValidate("rational-durations", "p02.pddl", &validated);
  ASSERT_EQ(solved.exit_code, 0) << solved.err;
  EXPECT_THAT(solved.err, HasSubstr("rounded to 1000000 ticks per time unit"));
  EXPECT_THAT(solved.out, HasSubstr("[1.428571]"));  // 10/7 to the microsecond: exact decimals
  EXPECT_EQ(validated.exit_code, 0) << validated.out << validated.err;
}

TEST(SextantRationalDurations, AFixedResolutionStillRefusesUnlessRounding) {
  const std::string domain = Feature("rational-durations/domain.pddl");
  const std::string problem = Feature("rational-durations/p01.pddl");
  const ProcessResult refused = RunRationalCli({"solve", "--resolution", "1000", domain, problem});
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_THAT(refused.err, HasSubstr("not a whole number of ticks at 1000 ticks per time unit"));
  const ProcessResult rounded =
      RunRationalCli({"solve", "--resolution", "1000", "--round-durations", domain, problem});
  EXPECT_EQ(rounded.exit_code, 0) << rounded.err;
  EXPECT_THAT(rounded.err, Not(HasSubstr("note:")));
  const ProcessResult bad = RunRationalCli({"solve", "--resolution", "fine", domain, problem});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("--resolution fine is not a positive whole number (or auto)"));
}

TEST(SextantRationalDurations, AnEpsilonMustBeWholeTicksAtTheChosenResolution) {
  const std::string domain = Feature("rational-durations/domain.pddl");
  const std::string problem = Feature("rational-durations/p01.pddl");
  // 0.0005 is 315 ticks at 630000 per unit; 0.00001 is 6.3.
  const ProcessResult fine = RunRationalCli({"solve", "--quiet", "--epsilon", "0.0005", domain, problem});
  EXPECT_EQ(fine.exit_code, 0) << fine.err;
  EXPECT_THAT(fine.out, HasSubstr("0.5005000: (fill d)"));
  const ProcessResult bad = RunRationalCli({"solve", "--epsilon", "0.00001", domain, problem});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("--epsilon: time 0.00001 is not a whole number of ticks at resolution 1/630000 "
                                 "(the resolution chosen for this task; give --resolution)"));
}

}  // namespace
}  // namespace sextant::cli
