// Runs the real `sextant` binary on the examples and checks what a user sees: exit statuses,
// verdicts and error messages.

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

using testing::kExamples;

std::string Ex(const std::string& relative) { return kExamples + "/" + relative; }

ProcessResult Sextant(std::vector<std::string> args) {
  args.insert(args.begin(), SEXTANT_CLI_PATH);
  return RunProcess(args);
}

// Writes `text` to a fresh file under /tmp and returns its path.
std::string TempFile(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(SextantValidateTest, ValidAuvPlanExitsZeroWithStatistics) {
  const ProcessResult r = Sextant({"validate", Ex("auv/domain.pddl"), Ex("auv/mission-12h.pddl"),
                                   Ex("plans/auv/mission-12h.plan")});
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("domain auv ("));
  EXPECT_THAT(r.out, HasSubstr("problem mission-12h ("));
  EXPECT_THAT(r.out, HasSubstr("6 ground actions"));
  EXPECT_THAT(r.out, HasSubstr("5 actions, makespan 261.004"));
  EXPECT_THAT(r.out, HasSubstr("\nvalid\n"));
  EXPECT_EQ(r.err, "");
}

TEST(SextantValidateTest, EveryCommittedGoodPlanIsValid) {
  struct Case {
    std::string domain, problem, plan;
  };
  const std::vector<Case> cases = {
      {"auv/domain.pddl", "auv/mission-12h.pddl", "plans/auv/mission-12h-deferred.plan"},
      {"auv/domain.pddl", "auv/mission-12h-surface1300.pddl",
       "plans/auv/mission-12h-surface1300.plan"},
      {"auv/domain.pddl", "auv/mission-12h-vent1.pddl", "plans/auv/mission-12h-vent1.plan"},
      {"auv/domain.pddl", "auv/experiment-200.pddl", "plans/auv/experiment-200.plan"},
      {"domains/matchlight/domain.pddl", "domains/matchlight/p01.pddl",
       "plans/domains/matchlight-p01.plan"},
      {"domains/deadline/domain.pddl", "domains/deadline/p01.pddl",
       "plans/domains/deadline-p01.plan"},
      {"domains/threat/domain.pddl", "domains/threat/p01.pddl", "plans/domains/threat-p01.plan"},
      {"domains/fractional/domain.pddl", "domains/fractional/p01.pddl",
       "plans/domains/fractional-p01.plan"},
      {"domains/flexible/domain.pddl", "domains/flexible/p01.pddl",
       "plans/domains/flexible-p01.plan"},
  };
  for (const Case& c : cases) {
    const ProcessResult r = Sextant({"validate", "-q", Ex(c.domain), Ex(c.problem), Ex(c.plan)});
    EXPECT_EQ(r.exit_code, 0) << c.plan << ": " << r.out << r.err;
    EXPECT_EQ(r.out, "valid\n") << c.plan;
  }
}

TEST(SextantValidateTest, InvalidPlansExitOneNamingTheFailingHappening) {
  struct Case {
    std::string domain, problem, plan, message;
  };
  const std::vector<Case> cases = {
      {"auv/domain.pddl", "auv/mission-12h.pddl", "plans/auv/mission-12h-too-late.plan",
       "invalid: at 720: (go auv1 vent1 surface) (started at 660.5) over all: condition "
       "(mission-open) does not hold after this happening\n"},
      {"domains/matchlight/domain.pddl", "domains/matchlight/p01.pddl",
       "plans/domains/matchlight-p01-sequential.plan",
       "invalid: at 8.001: (mend-fuse f1) (started at 8.001) over all: condition (light) does "
       "not hold after this happening\n"},
      {"domains/threat/domain.pddl", "domains/threat/p01.pddl",
       "plans/domains/threat-p01-overlap.plan",
       "invalid: at 1: (assemble frame) (started at 0) over all: condition (dry frame) does not "
       "hold after this happening\n"},
      {"domains/flexible/domain.pddl", "domains/flexible/p01.pddl",
       "plans/domains/flexible-p01-bad-duration.plan",
       "invalid: at 0: (charge d2) duration 5 must be in [1.5, 4]\n"},
  };
  for (const Case& c : cases) {
    const ProcessResult r = Sextant({"validate", "-q", Ex(c.domain), Ex(c.problem), Ex(c.plan)});
    EXPECT_EQ(r.exit_code, 1) << c.plan << ": " << r.out << r.err;
    EXPECT_EQ(r.out, c.message) << c.plan;
  }
}

TEST(SextantValidateTest, PlanTimesArePrintedExactly) {
  // 0.333 and sums like 3.627 must survive exactly, also with a finer resolution.
  const ProcessResult r =
      Sextant({"validate", "--resolution", "1000000", "--epsilon", "0.001",
               Ex("domains/fractional/domain.pddl"), Ex("domains/fractional/p01.pddl"),
               Ex("plans/domains/fractional-p01.plan")});
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("makespan 4.211"));
}

TEST(SextantValidateTest, UnknownActionInPlanIsBadInputWithLineAndColumn) {
  const std::string plan = TempFile("unknown.plan",
                                    "0: (go auv1 surface vent1) [60]\n"
                                    "60.001: (dive auv1 vent1) [5]\n");
  const ProcessResult r =
      Sextant({"validate", Ex("auv/domain.pddl"), Ex("auv/mission-12h.pddl"), plan});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "sextant: " + plan +
                       ":2:10: unknown action 'dive': the task has no action of that "
                       "name\n");
}

TEST(SextantValidateTest, BadPddlIsBadInputWithFileLineAndColumn) {
  const std::string problem = TempFile("broken-problem.pddl",
                                       "(define (problem broken)\n"
                                       "  (:domain auv)\n"
                                       "  (:objects auv1 - auv surface - location)\n"
                                       "  (:init (at auv1 nowhere))\n"
                                       "  (:goal (at auv1 surface)))\n");
  const ProcessResult r = Sextant({"validate", Ex("auv/domain.pddl"), problem,
                                   Ex("plans/auv/mission-12h.plan")});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr(problem + ":4:"));
  EXPECT_THAT(r.err, HasSubstr("nowhere"));
  EXPECT_EQ(r.out, "");
}

TEST(SextantValidateTest, MissingFilesAndBadUsageAreBadInput) {
  const ProcessResult missing = Sextant({"validate", Ex("auv/domain.pddl"),
                                         Ex("auv/mission-12h.pddl"), "/nonexistent/p.plan"});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_THAT(missing.err, HasSubstr("/nonexistent/p.plan"));

  const ProcessResult no_domain =
      Sextant({"validate", "/nonexistent/d.pddl", Ex("auv/mission-12h.pddl"),
               Ex("plans/auv/mission-12h.plan")});
  EXPECT_EQ(no_domain.exit_code, 2);
  EXPECT_THAT(no_domain.err, HasSubstr("/nonexistent/d.pddl"));

  const ProcessResult too_few = Sextant({"validate", Ex("auv/domain.pddl")});
  EXPECT_EQ(too_few.exit_code, 2);
  EXPECT_THAT(too_few.err, HasSubstr("PROBLEM"));

  const ProcessResult no_command = Sextant({});
  EXPECT_EQ(no_command.exit_code, 2);

  const ProcessResult bad_epsilon =
      Sextant({"validate", "--epsilon", "0.0001", Ex("auv/domain.pddl"),
               Ex("auv/mission-12h.pddl"), Ex("plans/auv/mission-12h.plan")});
  EXPECT_EQ(bad_epsilon.exit_code, 2);
  EXPECT_THAT(bad_epsilon.err, HasSubstr("--epsilon: time 0.0001 is not a whole number of ticks"));
}

TEST(SextantValidateTest, ACoarserEpsilonRejectsTheTightPlan) {
  const ProcessResult r =
      Sextant({"validate", "-q", "--epsilon", "0.01", Ex("auv/domain.pddl"),
               Ex("auv/mission-12h.pddl"), Ex("plans/auv/mission-12h.plan")});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.out, HasSubstr("invalid: at 60.001: (go auv1 vent1 vent2) start interferes with "
                               "(go auv1 surface vent1) end at 60"));
}

TEST(SextantGroundTest, PrintsStatisticsAndListsOnRequest) {
  const ProcessResult r =
      Sextant({"ground", Ex("auv/domain.pddl"), Ex("auv/experiment-200.pddl")});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("problem experiment-200"));
  EXPECT_THAT(r.out, HasSubstr("23 ground actions"));
  EXPECT_THAT(r.out, HasSubstr("2 timed literals"));
  EXPECT_THAT(r.out, Not(HasSubstr("actions:\n")));

  const ProcessResult listed =
      Sextant({"ground", "--list", "all", Ex("auv/domain.pddl"), Ex("auv/mission-12h.pddl")});
  EXPECT_EQ(listed.exit_code, 0) << listed.err;
  EXPECT_THAT(listed.out, HasSubstr("facts:\n"));
  EXPECT_THAT(listed.out, HasSubstr(" (at auv1 surface)\n"));
  EXPECT_THAT(listed.out, HasSubstr("actions:\n"));
  EXPECT_THAT(listed.out, HasSubstr(" (go auv1 vent1 vent2) [65]\n"));
  EXPECT_THAT(listed.out, HasSubstr(" (sample auv1 vent2) [11]\n"));

  const ProcessResult flexible = Sextant({"ground", "--list", "actions",
                                          Ex("domains/flexible/domain.pddl"),
                                          Ex("domains/flexible/p01.pddl")});
  EXPECT_THAT(flexible.out, HasSubstr(" (charge d2) [1.5, 4]\n"));

  const ProcessResult bad_list =
      Sextant({"ground", "--list", "everything", Ex("auv/domain.pddl"), Ex("auv/mission-12h.pddl")});
  EXPECT_EQ(bad_list.exit_code, 2);
}

TEST(SextantGroundTest, ReportsUnreachableGoals) {
  const ProcessResult r = Sextant(
      {"ground", Ex("domains/unreachable/domain.pddl"), Ex("domains/unreachable/p01.pddl")});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("warning: 1 goal facts are unreachable"));
}

TEST(SextantGroundTest, EveryExampleProblemGrounds) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"auv/domain.pddl", "auv/mission-12h-late.pddl"},
      {"auv/domain.pddl", "auv/generated/auv-w100-g20.pddl"},
      {"domains/constants/domain.pddl", "domains/constants/p01.pddl"},
      {"domains/either/domain.pddl", "domains/either/p01.pddl"},
      {"domains/equality/domain.pddl", "domains/equality/p01.pddl"},
      {"domains/negative/domain.pddl", "domains/negative/p01.pddl"},
      {"domains/tight-deadline/domain.pddl", "domains/tight-deadline/p01.pddl"},
      {"domains/matchlight/domain.pddl", "domains/matchlight/p02.pddl"},
      {"domains/explorer/domain.pddl", "domains/explorer/p01.pddl"},
      {"domains/explorer/domain.pddl", "domains/explorer/p02.pddl"},
      {"domains/explorer/domain.pddl", "domains/explorer/p03.pddl"},
      {"domains/haulage/domain.pddl", "domains/haulage/p01.pddl"},
      {"domains/haulage/domain.pddl", "domains/haulage/p02.pddl"},
  };
  for (const auto& [domain, problem] : cases) {
    const ProcessResult r = Sextant({"ground", Ex(domain), Ex(problem)});
    EXPECT_EQ(r.exit_code, 0) << problem << ": " << r.err;
    EXPECT_THAT(r.out, HasSubstr("ground actions")) << problem;
  }
}

}  // namespace
}  // namespace sextant::cli
