// The relaxed-plan heuristic against a plain reference implementation of the same definition
// (FF over snaps, layer by layer, the first snap to reach a fact its achiever, extraction
// highest level first): the optimized planner keeps per-evaluation state across calls (cells
// stamped by epoch, running facts without levels of their own), so a stale value shows as a
// different estimate or different helpful actions on some later state.

#include "planner/pop/relaxed_plan.h"

#include <algorithm>
#include <cstdint>
#include <memory>
#include <queue>
#include <random>
#include <utility>
#include <vector>

#include "gtest/gtest.h"
#include "planner/pop/compiled_task.h"
#include "tests/planner/pop/task_builder.h"

namespace sextant::planner::pop {
namespace {

using testing::TaskBuilder;

RelaxedPlanner::Result Reference(const CompiledTask& t, const std::vector<uint64_t>& facts,
                                 const std::vector<int32_t>& running, int32_t next_til) {
  constexpr int32_t kInf = INT32_MAX;
  const int32_t na = t.num_actions();
  const int32_t nwf = t.num_facts();
  const int32_t nr = nwf + t.num_runnables();
  const int32_t n = t.num_ops();
  auto start_of = [&](int32_t r) {
    return r < na ? t.OpId({OpKind::kStart, r}) : t.OpId({OpKind::kGoalStart, r - na});
  };
  auto end_of = [&](int32_t r) {
    return r < na ? t.OpId({OpKind::kEnd, r}) : t.OpId({OpKind::kGoalEnd, r - na});
  };
  std::vector<std::vector<int32_t>> pre(n), eff(n), users(nr);
  for (int32_t id = 0; id < n; ++id) {
    const Op op = t.OpAt(id);
    const Snap& s = t.snap(id);
    pre[id] = s.read_pos;
    eff[id] = s.add;
    if (op.kind == OpKind::kStart) eff[id].push_back(nwf + op.index);
    if (op.kind == OpKind::kGoalStart) eff[id].push_back(nwf + na + op.index);
    if (op.kind == OpKind::kEnd) pre[id].push_back(nwf + op.index);
    if (op.kind == OpKind::kGoalEnd) pre[id].push_back(nwf + na + op.index);
    std::sort(pre[id].begin(), pre[id].end());
    pre[id].erase(std::unique(pre[id].begin(), pre[id].end()), pre[id].end());
    for (int32_t f : pre[id]) users[f].push_back(id);
  }
  std::vector<int32_t> level(nr, kInf), achiever(nr, -1), snap_level(n, kInf), counter(n);
  for (int32_t id = 0; id < n; ++id) counter[id] = static_cast<int32_t>(pre[id].size());
  std::vector<int32_t> layer, next;
  for (int32_t f = 0; f < nwf; ++f) {
    if (facts[f >> 6] >> (f & 63) & 1) {
      level[f] = 0;
      layer.push_back(f);
    }
  }
  for (int32_t r : running) {
    level[nwf + r] = 0;
    layer.push_back(nwf + r);
  }
  auto fire = [&](int32_t id, int32_t lvl) {
    snap_level[id] = lvl;
    for (int32_t f : eff[id]) {
      if (level[f] != kInf) continue;
      level[f] = lvl + 1;
      achiever[f] = id;
      next.push_back(f);
    }
  };
  for (int32_t id = 0; id < n; ++id) {
    const Op op = t.OpAt(id);
    if (!pre[id].empty() || (op.kind == OpKind::kTimedLiteral && op.index < next_til)) continue;
    fire(id, 0);
  }
  std::vector<int32_t> goals = t.task().goal_pos;
  for (int32_t g = 0; g < t.num_window_goals(); ++g) goals.push_back(t.done_fact(g));
  auto reached = [&] {
    for (int32_t g : goals) {
      if (level[g] == kInf) return false;
    }
    for (int32_t r : running) {
      if (snap_level[end_of(r)] == kInf) return false;
    }
    return true;
  };
  for (int32_t lvl = 0; !reached(); ++lvl) {
    for (int32_t f : layer) {
      for (int32_t id : users[f]) {
        if (--counter[id] == 0) fire(id, lvl);
      }
    }
    if (reached() || next.empty()) break;
    layer = std::move(next);
    next.clear();
  }
  RelaxedPlanner::Result result;
  if (!reached()) {
    for (int32_t g : goals) {
      if (level[g] == kInf && g < t.num_task_facts()) {
        result.unreachable = g;
        break;
      }
    }
    return result;
  }
  std::vector<bool> wanted(nr), selected(n);
  std::priority_queue<std::pair<int32_t, int32_t>> agenda;
  int32_t count = 0;
  auto want = [&](int32_t f) {
    if (wanted[f] || level[f] == 0) return;
    wanted[f] = true;
    agenda.push({level[f], f});
  };
  auto select = [&](int32_t id) {
    if (selected[id]) return;
    selected[id] = true;
    ++count;
    for (int32_t f : pre[id]) want(f);
  };
  for (int32_t g : goals) want(g);
  for (int32_t r : running) select(end_of(r));
  while (!agenda.empty()) {
    const int32_t f = agenda.top().second;
    agenda.pop();
    select(f >= nwf ? start_of(f - nwf) : achiever[f]);
  }
  result.h = count;
  for (int32_t id = 0; id < n; ++id) {
    if (selected[id] && snap_level[id] == 0) result.helpful.push_back(t.OpAt(id));
  }
  return result;
}

std::vector<FactId> Pick(std::mt19937& rng, int32_t num_facts, int32_t most) {
  std::vector<FactId> out;
  const int32_t k = std::uniform_int_distribution<int32_t>(0, most)(rng);
  for (int32_t i = 0; i < k; ++i) {
    out.push_back(std::uniform_int_distribution<int32_t>(0, num_facts - 1)(rng));
  }
  return out;
}

// A random task: actions with random conditions and effects (over-all conditions and at-end
// conditions included, so that ends have conditions of their own), timed literals and goals
// with windows.
std::shared_ptr<const CompiledTask> RandomTask(std::mt19937& rng) {
  TaskBuilder b;
  const int32_t nf = std::uniform_int_distribution<int32_t>(4, 16)(rng);
  for (int32_t f = 0; f < nf; ++f) b.Fact("f" + std::to_string(f));
  const int32_t na = std::uniform_int_distribution<int32_t>(1, 24)(rng);
  for (int32_t a = 0; a < na; ++a) {
    GroundAction& x = b.Action("a" + std::to_string(a), 1 + a % 3);
    x.start_pos = Pick(rng, nf, 2);
    x.over_pos = Pick(rng, nf, 1);
    x.end_pos = Pick(rng, nf, 1);
    x.start_add = Pick(rng, nf, 1);
    x.start_del = Pick(rng, nf, 1);
    x.end_add = Pick(rng, nf, 2);
    x.end_del = Pick(rng, nf, 1);
  }
  for (int32_t f : Pick(rng, nf, 4)) b.Init(f);
  for (int32_t f : Pick(rng, nf, 3)) b.Goal(f);
  const int32_t tils = std::uniform_int_distribution<int32_t>(0, 3)(rng);
  for (int32_t i = 0; i < tils; ++i) {
    b.Til(10 * (i + 1), std::uniform_int_distribution<int32_t>(0, nf - 1)(rng), i % 2 == 0);
  }
  std::vector<WindowGoal> windows;
  const int32_t nw = std::uniform_int_distribution<int32_t>(0, 2)(rng);
  for (int32_t g = 0; g < nw; ++g) {
    WindowGoal w;
    w.name = "w" + std::to_string(g);
    w.fact = std::uniform_int_distribution<int32_t>(0, nf - 1)(rng);
    w.window.min_duration = 2;
    windows.push_back(w);
  }
  auto compiled = CompiledTask::Create(b.Build(), std::move(windows));
  EXPECT_TRUE(compiled.ok()) << compiled.status();
  return compiled.ok() ? *compiled : nullptr;
}

TEST(RelaxedPlanTest, MatchesTheReferenceOnRandomTasksAndStates) {
  std::mt19937 rng(20261220);
  int32_t solvable = 0, dead_ends = 0, with_running = 0;
  for (int32_t task_index = 0; task_index < 300; ++task_index) {
    std::shared_ptr<const CompiledTask> t = RandomTask(rng);
    ASSERT_NE(t, nullptr);
    RelaxedPlanner planner(t.get());
    const size_t words = (t->num_facts() + 63) / 64 + 1;
    // Many states on one planner: what one evaluation leaves behind must not leak into the next.
    for (int32_t state = 0; state < 40; ++state) {
      std::vector<uint64_t> facts(words, 0);
      for (FactId f : Pick(rng, t->num_facts(), 8)) facts[f >> 6] |= uint64_t{1} << (f & 63);
      std::vector<int32_t> running;
      for (int32_t r = 0; r < t->num_runnables(); ++r) {
        if (std::uniform_int_distribution<int32_t>(0, 5)(rng) == 0) running.push_back(r);
      }
      const int32_t next_til = std::uniform_int_distribution<int32_t>(0, t->num_tils())(rng);
      const RelaxedPlanner::Result got = planner.Evaluate(facts, running, next_til);
      const RelaxedPlanner::Result want = Reference(*t, facts, running, next_til);
      ASSERT_EQ(got.h, want.h) << "task " << task_index << " state " << state;
      ASSERT_EQ(got.unreachable, want.unreachable) << "task " << task_index << " state " << state;
      ASSERT_EQ(got.helpful, want.helpful) << "task " << task_index << " state " << state;
      (got.h == kDeadEnd ? dead_ends : solvable)++;
      with_running += !running.empty() && got.h != kDeadEnd;
    }
  }
  // The random tasks cover both outcomes, and running items.
  EXPECT_GT(solvable, 1000);
  EXPECT_GT(dead_ends, 1000);
  EXPECT_GT(with_running, 500);
}

TEST(RelaxedPlanTest, CountsStartsAndEndsOfAChain) {
  // a gives p at its end, b needs p over all and gives the goal at its end: the relaxed plan is
  // start a, end a, start b, end b; only start a applies now.
  TaskBuilder b;
  const FactId p = b.Fact("p"), g = b.Fact("g");
  b.Action("a", 2).end_add = {p};
  GroundAction& second = b.Action("b", 3);
  second.over_pos = {p};
  second.end_add = {g};
  b.Goal(g);
  auto t = CompiledTask::Create(b.Build(), {});
  ASSERT_TRUE(t.ok());
  RelaxedPlanner planner(t->get());
  const std::vector<uint64_t> empty(2, 0);
  RelaxedPlanner::Result r = planner.Evaluate(empty, {}, 0);
  EXPECT_EQ(r.h, 4);
  EXPECT_EQ(r.helpful, (std::vector<Op>{Op{OpKind::kStart, 0}}));
  // With a running: its end, then b.
  r = planner.Evaluate(empty, {0}, 0);
  EXPECT_EQ(r.h, 3);
  EXPECT_EQ(r.helpful, (std::vector<Op>{Op{OpKind::kEnd, 0}}));
  // With p: b alone.
  r = planner.Evaluate({uint64_t{1} << p, 0}, {}, 0);
  EXPECT_EQ(r.h, 2);
  EXPECT_EQ(r.helpful, (std::vector<Op>{Op{OpKind::kStart, 1}}));
}

}  // namespace
}  // namespace sextant::planner::pop
