// Dead ends from the order of permanent goals (planner/pop/goal_order.h, issue 25 section 4):
// the floortile coverage family (bench/planner/coverage/floortile), where a tile painted before
// the one above it leaves a gap in its column that can never be painted, and the relaxed plan,
// which still walks over painted tiles, does not see it.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "planner/pop/compiled_task.h"
#include "planner/pop/goal_order.h"
#include "planner/pop/mutex.h"
#include "planner/pop/planner.h"
#include "planner/pop/relaxed_plan.h"
#include "tests/planner/pop/test_util.h"

namespace sextant::planner::pop {
namespace {

using testing::FindFact;
using testing::LoadExample;
using testing::SolveChecked;

class FloortileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // p02: tiles t0-1 .. t3-2 (rows 1-3 to paint), robots r1 on t0-1 and r2 on t0-2.
    task_ = LoadExample("../bench/planner/coverage/floortile", "p02.pddl");
    ASSERT_NE(task_, nullptr);
    absl::StatusOr<std::shared_ptr<const CompiledTask>> ct = CompiledTask::Create(task_, {});
    ASSERT_TRUE(ct.ok()) << ct.status();
    compiled_ = *ct;
    facts_.assign((compiled_->num_facts() + 63) / 64 + 1, 0);
    for (FactId f : task_->init) Set(f, true);
  }
  FactId Fact(const std::string& name) const {
    const FactId f = FindFact(*task_, name);
    EXPECT_GE(f, 0) << name;
    return f;
  }
  void Set(FactId f, bool value) {
    if (value) {
      facts_[f >> 6] |= uint64_t{1} << (f & 63);
    } else {
      facts_[f >> 6] &= ~(uint64_t{1} << (f & 63));
    }
  }
  void Paint(const std::string& tile, const std::string& colour) {
    Set(Fact("(clear " + tile + ")"), false);
    Set(Fact("(painted " + tile + " " + colour + ")"), true);
  }

  std::shared_ptr<const Task> task_;
  std::shared_ptr<const CompiledTask> compiled_;
  std::vector<uint64_t> facts_;
};

TEST_F(FloortileTest, MutexesSeeThatNobodyStandsOnAPaintedTile) {
  std::optional<SnapMutexes> m = SnapMutexes::Compute(*compiled_);
  ASSERT_TRUE(m.has_value());
  EXPECT_TRUE(m->Mutex(Fact("(at r1 t1-1)"), Fact("(painted t1-1 white)")));
  EXPECT_TRUE(m->Mutex(Fact("(at r1 t1-1)"), Fact("(clear t1-1)")));
  EXPECT_TRUE(m->Mutex(Fact("(at r1 t1-1)"), Fact("(at r2 t1-1)")));
  EXPECT_FALSE(m->Mutex(Fact("(at r1 t1-1)"), Fact("(painted t2-1 black)")));
  EXPECT_FALSE(m->Mutex(Fact("(at r1 t1-1)"), Fact("(at r2 t1-2)")));
}

TEST_F(FloortileTest, AGapInAColumnIsADeadEndTheRelaxedPlanMisses) {
  GoalOrder order(*compiled_);
  ASSERT_TRUE(order.enabled());
  RelaxedPlanner relaxed(compiled_.get());
  EXPECT_FALSE(order.Trapped(facts_.data()));
  // Top down: the column can still be finished from below.
  Paint("t3-1", "white");
  EXPECT_FALSE(order.Trapped(facts_.data()));
  // t1-1 painted under t2-1 (t3-1 painted): t2-1 alone in its gap, the relaxed plan sees it.
  Paint("t1-1", "white");
  EXPECT_TRUE(order.Trapped(facts_.data()));
  EXPECT_EQ(relaxed.Evaluate(facts_, {}, 0).h, kDeadEnd);
  // Without t3-1: t2-1 and t3-1 each need a robot on the other one. The relaxed plan sends
  // r2 up the other column onto t2-1 to paint t3-1, then onto t3-1 to paint t2-1.
  Set(Fact("(painted t3-1 white)"), false);
  Set(Fact("(clear t3-1)"), true);
  EXPECT_TRUE(order.Trapped(facts_.data()));
  EXPECT_NE(relaxed.Evaluate(facts_, {}, 0).h, kDeadEnd);
}

// The first plan of p03 (3 rows of 3, 2 robots) took 4,868 expansions without the test, p04
// (4 rows of 3) 194,964; with it 158 and 1,714.
TEST(GoalOrderTest, FloortilePlansWithoutWanderingIntoGaps) {
  std::shared_ptr<const Task> task = LoadExample("../bench/planner/coverage/floortile", "p03.pddl");
  ASSERT_NE(task, nullptr);
  SolveOptions options;
  options.search.max_expansions = 3000;
  options.search.improve_expansions = 0;
  SolveResult r = SolveChecked(task, options);
  EXPECT_EQ(OutcomeName(r.outcome), "solved") << r.reason;
  EXPECT_LT(r.stats.first_solution_expanded, 1000);
  EXPECT_GT(r.stats.trapped, 0);
}

}  // namespace
}  // namespace sextant::planner::pop
