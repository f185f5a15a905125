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
    // p01: tiles t0-1 .. t4-3 (rows 1-4 to paint), robots r1 on t0-1 and r2 on t0-2; t(r, c)
    // is to be white when r + c is even, else black.
    task_ = LoadExample("../bench/planner/coverage/floortile", "p01.pddl");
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
  void Paint(const std::string& tile, const std::string& colour, bool painted = true) {
    Set(Fact("(clear " + tile + ")"), !painted);
    Set(Fact("(painted " + tile + " " + colour + ")"), painted);
  }
  // The action running in the state (no other), by its printed name.
  std::vector<int32_t> Running(const std::string& name) const {
    for (size_t a = 0; a < task_->actions.size(); ++a) {
      if (ActionToString(task_->actions[a]) == name) return {static_cast<int32_t>(a)};
    }
    ADD_FAILURE() << name;
    return {};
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
  EXPECT_FALSE(order.Trapped(facts_.data(), {}));
  // Top down: the column can still be finished from below.
  Paint("t4-1", "black");
  EXPECT_FALSE(order.Trapped(facts_.data(), {}));
  // t2-1 painted under t3-1 (t4-1 painted): t3-1 alone in its gap, the relaxed plan sees it.
  Paint("t2-1", "black");
  EXPECT_TRUE(order.Trapped(facts_.data(), {}));
  EXPECT_EQ(relaxed.Evaluate(facts_, {}, 0).h, kDeadEnd);
  // Without t4-1: t3-1 and t4-1 each need a robot on the other one. The relaxed plan sends
  // r2 up the next column and onto t3-1 to paint t4-1, then onto t4-1 to paint t3-1.
  Paint("t4-1", "black", /*painted=*/false);
  EXPECT_TRUE(order.Trapped(facts_.data(), {}));
  EXPECT_NE(relaxed.Evaluate(facts_, {}, 0).h, kDeadEnd);
  // The same while t2-1 is still being painted (r1 on t1-1): nobody will stand on it again.
  Paint("t2-1", "black", /*painted=*/false);
  Set(Fact("(clear t2-1)"), false);
  Set(Fact("(at r1 t0-1)"), false);
  Set(Fact("(clear t0-1)"), true);
  Set(Fact("(at r1 t1-1)"), true);
  Set(Fact("(clear t1-1)"), false);
  const std::vector<int32_t> painting = Running("(paint-above r1 t2-1 t1-1 black)");
  EXPECT_TRUE(order.Trapped(facts_.data(), painting));
  // Painting the top tile first is fine (r1 on t3-1).
  Set(Fact("(at r1 t1-1)"), false);
  Set(Fact("(clear t1-1)"), true);
  Set(Fact("(clear t2-1)"), true);
  Set(Fact("(at r1 t3-1)"), true);
  Set(Fact("(clear t3-1)"), false);
  Set(Fact("(clear t4-1)"), false);
  EXPECT_FALSE(order.Trapped(facts_.data(), Running("(paint-above r1 t4-1 t3-1 black)")));
}

// The first plan of a floortile instance, within 5,000 expansions, unimproved.
SolveResult FirstFloortilePlan(const std::string& file) {
  std::shared_ptr<const Task> task = LoadExample("../bench/planner/coverage/floortile", file);
  EXPECT_NE(task, nullptr) << file;
  SolveOptions options;
  options.search.max_expansions = 5000;
  options.search.improve_expansions = 0;
  return SolveChecked(task, options);
}

// The first plan of p03 (6 rows of 4, 3 robots) and p05 (8 rows of 8, 4 robots): none in
// 30 s without the test (over 100,000 expansions); 339 and 1,102 expansions with it.
TEST(GoalOrderTest, FloortilePlansWithoutWanderingIntoGaps) {
  SolveResult r = FirstFloortilePlan("p03.pddl");
  EXPECT_EQ(OutcomeName(r.outcome), "solved") << r.reason;
  EXPECT_LT(r.stats.first_solution_expanded, 1000);
  EXPECT_GT(r.stats.trapped, 0);
}

// Paints are not compressed (search.cc, "Compressed actions": an end that adds a goal nothing
// deletes). Compressed by the object rule, p05's first plan took 163,149 expansions.
TEST(GoalOrderTest, FloortileP05PlansWithPaintsUncompressed) {
  SolveResult r = FirstFloortilePlan("p05.pddl");
  EXPECT_EQ(OutcomeName(r.outcome), "solved") << r.reason;
  EXPECT_LT(r.stats.first_solution_expanded, 2000);
}

}  // namespace
}  // namespace sextant::planner::pop
