// The AUV mission generator (examples/auv/generate.py) as a user runs it: it reproduces the
// committed instances, and the plans it writes are valid for the problems it writes.

#include <unistd.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/clients/cli/run_process.h"

namespace sextant::cli {
namespace {

using ::testing::HasSubstr;
using testing::ProcessResult;
using testing::RunProcess;

using testing::kExamples;
constexpr char kPython[] = "/usr/bin/python3";

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

ProcessResult Generate(std::vector<std::string> args) {
  args.insert(args.begin(), {kPython, kExamples + "/auv/generate.py"});
  return RunProcess(args);
}

class GeneratorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (access(kPython, X_OK) != 0) GTEST_SKIP() << kPython << " is not installed";
  }
};

TEST_F(GeneratorTest, ReproducesTheCommittedInstances) {
  const ProcessResult experiment =
      Generate({"--waypoints", "10", "--goals", "1", "--vents", "8,10", "--horizon", "200",
                "--name", "experiment-200"});
  ASSERT_EQ(experiment.exit_code, 0) << experiment.err;
  // The first line records the command, which names the script by its path: compare the rest.
  const auto body = [](const std::string& s) { return s.substr(s.find('\n')); };
  EXPECT_EQ(body(experiment.out), body(Slurp(kExamples + "/auv/experiment-200.pddl")));

  const ProcessResult w100 = Generate({"--waypoints", "100", "--goals", "20", "--seed", "1"});
  ASSERT_EQ(w100.exit_code, 0) << w100.err;
  EXPECT_EQ(body(w100.out), body(Slurp(kExamples + "/auv/generated/auv-w100-g20.pddl")));
}

TEST_F(GeneratorTest, GeneratedPlansAreValidForGeneratedProblems) {
  const std::string dir = ::testing::TempDir();
  const std::string plan = dir + "/gen.plan";
  const std::string problem = dir + "/gen.pddl";
  const ProcessResult gen = Generate({"--waypoints", "40", "--goals", "6", "--extra-vents", "3",
                                      "--seed", "7", "--plan", plan});
  ASSERT_EQ(gen.exit_code, 0) << gen.err;
  std::ofstream(problem) << gen.out;
  EXPECT_THAT(gen.out, HasSubstr("(recovered auv1)"));

  const ProcessResult v = RunProcess(
      {SEXTANT_CLI_PATH, "validate", kExamples + "/auv/domain.pddl", problem, plan});
  EXPECT_EQ(v.exit_code, 0) << v.out << v.err;
  EXPECT_THAT(v.out, HasSubstr("\nvalid\n"));
  // 40 waypoints: 80 transits, 9 vents to sample, 1 recovery.
  EXPECT_THAT(v.out, HasSubstr("90 ground actions"));
}

TEST_F(GeneratorTest, CommittedLargePlanIsValid) {
  const ProcessResult v = RunProcess(
      {SEXTANT_CLI_PATH, "validate", "-q", kExamples + "/auv/domain.pddl",
       kExamples + "/auv/generated/auv-w1000-g50.pddl",
       kExamples + "/plans/auv/generated/auv-w1000-g50.plan"});
  EXPECT_EQ(v.exit_code, 0) << v.out << v.err;
  EXPECT_EQ(v.out, "valid\n");
}

TEST_F(GeneratorTest, RefusesImpossibleArguments) {
  const ProcessResult r = Generate({"--waypoints", "3", "--goals", "5"});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.err, HasSubstr("--goals must be between 0 and --waypoints"));
  const ProcessResult v = Generate({"--waypoints", "3", "--goals", "1", "--vents", "9"});
  EXPECT_NE(v.exit_code, 0);
  EXPECT_THAT(v.err, HasSubstr("vent waypoint 9 is not in 1..3"));
}

}  // namespace
}  // namespace sextant::cli
