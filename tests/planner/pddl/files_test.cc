#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "planner/pddl/load.h"
#include "tests/planner/pddl/test_util.h"

namespace sextant::planner::pddl {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;


TEST(PddlFiles, MissingFileIsNotFoundNamingThePath) {
  absl::StatusOr<Task> task = LoadTaskFromFiles(kData + "/no-such-domain.pddl", kData + "/messy-problem.pddl");
  ASSERT_FALSE(task.ok());
  EXPECT_EQ(task.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(std::string(task.status().message()), HasSubstr("no-such-domain.pddl"));
}

TEST(PddlFiles, ErrorsNameTheFilePath) {
  // The problem given as the domain: the message points into that file.
  absl::StatusOr<Task> task = LoadTaskFromFiles(kData + "/messy-problem.pddl", kData + "/messy-domain.pddl");
  ASSERT_FALSE(task.ok());
  EXPECT_THAT(std::string(task.status().message()),
              StartsWith(kData + "/messy-problem.pddl:1:9: expected a domain, found a problem"));
}

TEST(PddlFiles, StatsAreFilled) {
  GroundStats stats;
  absl::StatusOr<Task> task =
      LoadTaskFromFiles(kData + "/messy-domain.pddl", kData + "/messy-problem.pddl", {}, &stats);
  ASSERT_TRUE(task.ok()) << task.status();
  EXPECT_EQ(stats.ground_actions, static_cast<int64_t>(task->actions.size()));
  EXPECT_EQ(stats.facts, static_cast<int64_t>(task->facts.size()));
  EXPECT_GE(stats.parse_seconds, 0.0);
  EXPECT_GE(stats.ground_seconds, 0.0);
  EXPECT_GT(stats.relaxed_rounds, 0);
}

}  // namespace
}  // namespace sextant::planner::pddl
