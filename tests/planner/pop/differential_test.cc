// Issue 25, section 1: "unsolvable" is a claim, tested here against an exhaustive search. Small
// random temporal tasks (2-4 durative actions over a few facts, integer durations, sometimes
// timed literals, half of them built around a zero-slack envelope: an action whose duration is
// exactly that of a chain of actions that need its start effects over all) are decided by a
// brute-force search on the tick grid with its own statement of the PDDL 2.1 semantics, and by
// the planner. The planner must never answer kUnsolvable where the brute force finds a plan;
// every plan the planner returns must pass the validator and the brute force's own check; and
// every plan the brute force finds must pass the validator (the two statements of the
// semantics agree).
//
// Why the tick grid decides these tasks. Sextant's times are whole ticks (Task::resolution per
// time unit; here 1, with epsilon 1 tick), so a plan is a set of (action, start tick) and no
// finer timeline exists to search. Whether a plan is valid depends only on the order of its
// happenings and on which of them share a tick: conditions are read just before a happening,
// over-all conditions on the open interval between two happenings, and interference is
// forbidden between happenings at the same tick (closer than epsilon = 1 tick). So any other
// assignment of ticks that keeps that order and grouping is valid too, and the earliest one
// (happenings at the same tick equal, each later tick at least 1 after the one before, every
// duration exact, every timed literal at its time: an STN with integer weights, whose earliest
// solution is integral) starts every happening no later than the last timed literal, plus the
// durations of the plan's actions, plus one tick per happening. With each action used at most
// kMaxUses times, the horizon below therefore holds some valid plan of every task that has one
// with at most kMaxUses uses of each action. The brute force tries every subset of starts at
// every tick up to it (and lets no action start at the tick its previous use ends: fewer plans
// found, never a wrong one), so "no plan" from it is exact for those plans, and "a plan" is a
// proof of solvability.

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <unordered_set>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "gtest/gtest.h"
#include "planner/plan/validator.h"
#include "planner/pop/planner.h"
#include "planner/pop/path_context.h"
#include "planner/pop/schedule.h"
#include "planner/pop/timed_reach.h"
#include "tests/planner/pop/task_builder.h"

namespace sextant::planner::pop {
namespace {

constexpr int kMaxUses = 2;
constexpr int kMaxFacts = 6;
constexpr int kMaxActions = 4;
// What BruteForce's state key holds: facts, 7 bits per action, the tick in what is left.
constexpr int kFactBits = 10;
constexpr int kKeyActions = 6;

using Bits = uint32_t;  // a set of facts

Bits ToBits(const std::vector<FactId>& facts) {
  Bits b = 0;
  for (FactId f : facts) b |= Bits{1} << f;
  return b;
}

// One action's conditions and effects as bit sets.
struct Snaps {
  Bits start_pos, start_neg, over_pos, over_neg, end_pos, end_neg;
  Bits start_add, start_del, end_add, end_del;
  Time duration;
};

// A member of one happening: an action's start or end, or a timed literal.
struct Member {
  Bits pre_pos = 0, pre_neg = 0, add = 0, del = 0;
  int owner = -1;  // plan use (starts and ends of one use are exempt from interference); -1 a literal
  ActionId action = -1;  // -1: a timed literal
  bool start = false;
};

// The brute force's own statement of the semantics (PDDL 2.1 with PDDL 2.2 timed literals).
class Semantics {
 public:
  explicit Semantics(const Task& task) : task_(task) {
    for (const GroundAction& a : task.actions) {
      snaps_.push_back({ToBits(a.start_pos), ToBits(a.start_neg), ToBits(a.over_pos),
                        ToBits(a.over_neg), ToBits(a.end_pos), ToBits(a.end_neg),
                        ToBits(a.start_add), ToBits(a.start_del), ToBits(a.end_add),
                        ToBits(a.end_del), a.min_duration});
    }
    goal_pos_ = ToBits(task.goal_pos);
    goal_neg_ = ToBits(task.goal_neg);
  }

  const Snaps& snap(ActionId a) const { return snaps_[a]; }

  Member Start(ActionId a, int owner) const {
    const Snaps& s = snaps_[a];
    return {s.start_pos, s.start_neg, s.start_add, s.start_del, owner, a, true};
  }
  Member End(ActionId a, int owner) const {
    const Snaps& s = snaps_[a];
    return {s.end_pos, s.end_neg, s.end_add, s.end_del, owner, a, false};
  }
  Member Literal(int i) const {
    const TimedLiteral& l = task_.timed_literals[i];
    Member m;
    (l.positive ? m.add : m.del) = Bits{1} << l.fact;
    return m;
  }

  // Applies one happening to `facts`: every condition holds just before it, no two members
  // interfere (one deletes what the other needs or adds, or adds what the other needs; two
  // literals never interfere, nor the start and end of one use), deletes apply before adds.
  // Over-all conditions are the caller's: they are checked after the happening, on the open
  // interval up to the next tick.
  static bool Happen(const std::vector<Member>& members, Bits* facts) {
    Bits del = 0, add = 0;
    for (size_t i = 0; i < members.size(); ++i) {
      const Member& x = members[i];
      if ((x.pre_pos & ~*facts) != 0 || (x.pre_neg & *facts) != 0) return false;
      for (size_t j = i + 1; j < members.size(); ++j) {
        const Member& y = members[j];
        if (x.owner < 0 && y.owner < 0) continue;
        if (x.owner >= 0 && x.owner == y.owner) continue;
        const auto clash = [](const Member& a, const Member& b) {
          return (a.del & (b.pre_pos | b.pre_neg | b.add)) != 0 ||
                 (a.add & (b.pre_pos | b.pre_neg)) != 0;
        };
        if (clash(x, y) || clash(y, x)) return false;
      }
      del |= x.del;
      add |= x.add;
    }
    *facts = (*facts & ~del) | add;
    return true;
  }

  // Whether one happening (valid by Happen) can also be applied one member at a time, as the
  // planner's search applies happenings: in some order, after each member every action then
  // running (`running` before the happening, started, not yet ended) has its over-all
  // conditions. Not so when members support each other at one instant: two starts that each
  // add what the other needs over all, two ends that each delete what the other needs. The
  // search cannot order those (planner/pop/README.md, known limits).
  bool Sequential(std::vector<Member> members, Bits facts, std::vector<ActionId> running) const {
    std::vector<int> order(members.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
    do {
      Bits state = facts;
      std::vector<ActionId> now = running;
      bool ok = true;
      for (int i : order) {
        const Member& m = members[i];
        state = (state & ~m.del) | m.add;
        if (m.action >= 0 && m.start) now.push_back(m.action);
        if (m.action >= 0 && !m.start) now.erase(std::find(now.begin(), now.end(), m.action));
        for (ActionId a : now) ok = ok && OverAllHolds(a, state);
        if (!ok) break;
      }
      if (ok) return true;
    } while (std::next_permutation(order.begin(), order.end()));
    return false;
  }

  bool OverAllHolds(ActionId a, Bits facts) const {
    const Snaps& s = snaps_[a];
    return (s.over_pos & ~facts) == 0 && (s.over_neg & facts) == 0;
  }

  // The goals, after every timed literal at or after `from` (they all happen, PDDL 2.2).
  bool GoalsHoldAfterLiterals(Bits facts, Time from) const {
    for (size_t i = 0; i < task_.timed_literals.size(); ++i) {
      if (task_.timed_literals[i].time < from) continue;
      Happen({Literal(static_cast<int>(i))}, &facts);
    }
    return (goal_pos_ & ~facts) == 0 && (goal_neg_ & facts) == 0;
  }
  static constexpr Time kAfterAll = stn::kInfinity;

  // Whether a plan (any, e.g. the planner's) is valid under these semantics.
  bool Valid(const IpcPlan& plan) const {
    std::vector<Time> times;
    for (const TimedAction& a : plan.actions) {
      times.push_back(a.start);
      times.push_back(a.end());
      if (a.duration != snaps_[a.action].duration) return false;
    }
    for (const TimedLiteral& l : task_.timed_literals) times.push_back(l.time);
    std::sort(times.begin(), times.end());
    times.erase(std::unique(times.begin(), times.end()), times.end());
    Bits facts = ToBits(task_.init);
    for (Time t : times) {
      std::vector<Member> members;
      for (size_t i = 0; i < plan.actions.size(); ++i) {
        const TimedAction& a = plan.actions[i];
        if (a.start == t) members.push_back(Start(a.action, static_cast<int>(i)));
        if (a.end() == t) members.push_back(End(a.action, static_cast<int>(i)));
      }
      for (size_t i = 0; i < task_.timed_literals.size(); ++i) {
        if (task_.timed_literals[i].time == t) members.push_back(Literal(static_cast<int>(i)));
      }
      if (!Happen(members, &facts)) return false;
      for (const TimedAction& a : plan.actions) {
        if (a.start <= t && t < a.end() && !OverAllHolds(a.action, facts)) return false;
      }
    }
    // Every timed literal has happened: `times` has theirs.
    return GoalsHoldAfterLiterals(facts, kAfterAll);
  }

 private:
  const Task& task_;
  std::vector<Snaps> snaps_;
  Bits goal_pos_ = 0, goal_neg_ = 0;
};

// Depth-first over ticks: at each tick, the ends due, the literals due and any subset of the
// actions not running start; states already explored are not explored again.
class BruteForce {
 public:
  // `sequential`: only happenings that Semantics::Sequential accepts. `max_uses` (at most
  // kMaxUses): of each action, in the plans tried.
  BruteForce(const Task& task, bool sequential, int max_uses = kMaxUses)
      : task_(task), sem_(task), sequential_(sequential), max_uses_(max_uses) {
    Time til = 0;
    for (const TimedLiteral& l : task.timed_literals) til = std::max(til, l.time);
    Time durations = 0;
    for (const GroundAction& a : task.actions) durations += max_uses * a.min_duration;
    const int happenings = 2 * max_uses * static_cast<int>(task.actions.size());
    horizon_ = til + durations + happenings + 1;
    // The state key's layout (Explore).
    EXPECT_LE(task.facts.size(), size_t{kFactBits});
    EXPECT_LE(task.actions.size(), size_t{kKeyActions});
    EXPECT_LT(horizon_, Time{1} << (64 - kFactBits - 7 * kKeyActions));
  }

  // A valid plan, or nullopt when none with at most max_uses uses of each action exists.
  std::optional<IpcPlan> Solve() {
    std::vector<Time> end(task_.actions.size(), -1);
    std::vector<int> uses(task_.actions.size(), 0);
    IpcPlan plan;
    if (Explore(0, ToBits(task_.init), end, uses, plan)) return plan;
    return std::nullopt;
  }

 private:
  bool Explore(Time t, Bits facts, std::vector<Time>& end, std::vector<int>& uses,
               IpcPlan& plan) {
    const int n = static_cast<int>(task_.actions.size());
    bool running = false;
    for (int a = 0; a < n; ++a) running |= end[a] >= t;
    // Stop here: the literals still to come happen, then the goals must hold.
    if (!running && sem_.GoalsHoldAfterLiterals(facts, t)) return true;
    if (t > horizon_) return false;
    // Facts (kFactBits), then per action the ticks left (5 bits) and the uses (2), then t.
    uint64_t key = facts;
    int shift = kFactBits;
    for (int a = 0; a < n; ++a) {
      const uint64_t left = end[a] >= t ? static_cast<uint64_t>(end[a] - t + 1) : 0;
      key |= left << shift | static_cast<uint64_t>(uses[a]) << (shift + 5);
      shift += 7;
    }
    key |= static_cast<uint64_t>(t) << shift;
    if (!seen_.insert(key).second) return false;
    std::vector<Member> base;
    std::vector<int> candidates;
    for (int a = 0; a < n; ++a) {
      if (end[a] == t) base.push_back(sem_.End(a, a));
      if (end[a] < t && uses[a] < max_uses_) candidates.push_back(a);
    }
    for (size_t i = 0; i < task_.timed_literals.size(); ++i) {
      if (task_.timed_literals[i].time == t) base.push_back(sem_.Literal(static_cast<int>(i)));
    }
    const int k = static_cast<int>(candidates.size());
    // Most starts first: the plans found start early, and read more easily.
    for (int subset = (1 << k) - 1; subset >= 0; --subset) {
      std::vector<Member> members = base;
      std::vector<Time> next_end = end;
      std::vector<int> next_uses = uses;
      for (int i = 0; i < k; ++i) {
        if (!(subset >> i & 1)) continue;
        const int a = candidates[i];
        members.push_back(sem_.Start(a, n + a));
        next_end[a] = t + sem_.snap(a).duration;
        ++next_uses[a];
      }
      Bits next = facts;
      if (!Semantics::Happen(members, &next)) continue;
      if (sequential_) {
        std::vector<ActionId> before;
        for (int a = 0; a < n; ++a) {
          if (end[a] >= t) before.push_back(a);
        }
        if (!sem_.Sequential(members, facts, before)) continue;
      }
      bool holds = true;
      for (int a = 0; a < n && holds; ++a) {
        if (next_end[a] > t) holds = sem_.OverAllHolds(a, next);
      }
      if (!holds) continue;
      const size_t before = plan.actions.size();
      for (int i = 0; i < k; ++i) {
        if (subset >> i & 1) {
          const int a = candidates[i];
          plan.actions.push_back({t, a, sem_.snap(a).duration});
        }
      }
      if (Explore(t + 1, next, next_end, next_uses, plan)) return true;
      plan.actions.resize(before);
    }
    return false;
  }

  const Task& task_;
  Semantics sem_;
  const bool sequential_;
  const int max_uses_;
  Time horizon_ = 0;
  std::unordered_set<uint64_t> seen_;
};

// A random task. Facts are bits: at most kMaxFacts; durations 1-4 ticks.
struct Generated {
  std::shared_ptr<const Task> task;
  bool envelope = false;
};

Generated RandomTask(std::mt19937& rng) {
  auto chance = [&](double p) { return std::uniform_real_distribution<double>(0, 1)(rng) < p; };
  auto pick = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  testing::TaskBuilder b;
  const int nf = pick(3, kMaxFacts);
  std::vector<FactId> f;
  for (int i = 0; i < nf; ++i) f.push_back(b.Fact(absl::StrCat("f", i)));
  auto maybe = [&](std::vector<FactId>& v, FactId x, double p) {
    if (chance(p) && std::find(v.begin(), v.end(), x) == v.end()) v.push_back(x);
  };
  Generated g;
  g.envelope = chance(0.5);
  int actions = 0;
  if (g.envelope) {
    // f0 open (the envelope's g), f1 first link (i0), f2 second link (i1), f3 (if any) the
    // goal or more noise. The envelope is as long as the chain, give or take a tick.
    const Time d1 = pick(1, 3), d2 = pick(1, 3);
    const Time slack = chance(0.6) ? 0 : pick(-1, 1);
    const bool literal_window = chance(0.25);
    if (literal_window) {
      const Time from = pick(0, 3);
      b.Til(from, f[0], true);
      b.Til(from, f[1], true);
      b.Til(from + d1 + d2 + slack, f[0], false);
    } else {
      GroundAction& env = b.Action("envelope", std::max<Time>(1, d1 + d2 + slack));
      env.start_add = {f[0], f[1]};
      env.end_del = {f[0]};
      if (chance(0.5)) {
        env.start_pos = {f[nf - 1]};
        env.start_del = {f[nf - 1]};
      }
      ++actions;
    }
    GroundAction& first = b.Action("first", d1);
    first.over_pos = {f[0], f[1]};
    first.end_add = {f[2]};
    if (chance(0.7)) first.end_del = {f[1]};
    GroundAction& second = b.Action("second", d2);
    second.over_pos = {f[0], f[2]};
    second.end_add = {nf > 3 ? f[3] : f[2]};
    if (chance(0.5)) second.end_del = {f[2]};
    actions += 2;
    b.Goal(nf > 3 ? f[3] : f[2]);
    if (!literal_window && chance(0.5)) b.Init(f[nf - 1]);
  }
  const int extra = std::max(0, std::min(kMaxActions - actions, pick(g.envelope ? 0 : 2, 4)));
  for (int i = 0; i < extra; ++i) {
    GroundAction& a = b.Action(absl::StrCat("a", i), pick(1, 4));
    for (FactId x : f) {
      maybe(a.start_pos, x, 0.2);
      maybe(a.over_pos, x, 0.2);
      maybe(a.end_pos, x, 0.1);
      maybe(a.start_neg, x, 0.05);
      maybe(a.over_neg, x, 0.05);
      maybe(a.start_add, x, 0.15);
      maybe(a.start_del, x, 0.1);
      maybe(a.end_add, x, 0.25);
      maybe(a.end_del, x, 0.15);
    }
    if (a.start_add.empty() && a.end_add.empty()) a.end_add = {f[pick(0, nf - 1)]};
  }
  if (!g.envelope) {
    for (FactId x : f) {
      if (chance(0.4)) b.Init(x);
    }
    b.Goal(f[pick(0, nf - 1)]);
    if (chance(0.4)) b.Goal(f[pick(0, nf - 1)]);
    if (chance(0.3)) b.Til(pick(1, 8), f[pick(0, nf - 1)], chance(0.5));
  }
  g.task = b.Build();
  return g;
}

std::string Describe(const Task& task) {
  std::string out;
  auto list = [&](const char* what, const std::vector<FactId>& v) {
    if (v.empty()) return;
    absl::StrAppend(&out, " ", what, ":");
    for (FactId x : v) {
      const Fact& fact = task.facts[x];
      if (fact.args.empty()) {
        absl::StrAppend(&out, " ", fact.predicate);
      } else {
        absl::StrAppend(&out, " (", fact.predicate, " ", absl::StrJoin(fact.args, " "), ")");
      }
    }
  };
  for (const GroundAction& a : task.actions) {
    absl::StrAppend(&out, "\n  ", a.schema, " [", a.min_duration, "]");
    list("start", a.start_pos);
    list("start-not", a.start_neg);
    list("over", a.over_pos);
    list("over-not", a.over_neg);
    list("end", a.end_pos);
    list("end-not", a.end_neg);
    list("+start", a.start_add);
    list("-start", a.start_del);
    list("+end", a.end_add);
    list("-end", a.end_del);
  }
  absl::StrAppend(&out, "\n ");
  list("init", task.init);
  list("goal", task.goal_pos);
  for (const TimedLiteral& l : task.timed_literals) {
    absl::StrAppend(&out, " at ", l.time, (l.positive ? " +" : " -"),
                    task.facts[l.fact].predicate);
  }
  return out;
}

std::string PlanText(const Task& task, const IpcPlan& plan) {
  std::string out;
  for (const TimedAction& a : plan.actions) {
    absl::StrAppend(&out, "\n  ", a.start, ": ", task.actions[a.action].schema, " [", a.duration,
                    "]");
  }
  return out;
}

// What one comparison found, over a batch of tasks.
struct Tally {
  int solvable = 0, solved = 0, unsolvable = 0, exhausted = 0;
  int mutual_support = 0;  // solvable only with happenings that support each other at once
};

// Decides `task` by brute force and by the planner, and checks what each says of the other.
// True when the brute force found a plan (of at most `max_uses` uses of each action). The
// planner searches `expansions` merging states, then 4 x as many without (budget exhausted
// is no claim). `too_late` (may be null): its states pruned as too late for a deadline.
bool Compare(const std::shared_ptr<const Task>& shared, Tally* tally, int max_uses = kMaxUses,
             int64_t expansions = 5000, int64_t* too_late = nullptr,
             SearchStats* stats = nullptr) {
  const Task& task = *shared;
  const std::optional<IpcPlan> brute = BruteForce(task, /*sequential=*/false, max_uses).Solve();
  if (brute.has_value()) {
    ++tally->solvable;
    absl::StatusOr<ValidationReport> report = ValidatePlan(task, *brute);
    EXPECT_TRUE(report.ok()) << report.status();
    if (report.ok()) {
      EXPECT_TRUE(report->valid) << report->message << PlanText(task, *brute);
    }
  }
  SolveOptions options;
  options.search.max_expansions = expansions;
  options.search.complete_expansions = 4 * expansions;
  absl::StatusOr<SolveResult> r = Solve(shared, options);
  EXPECT_TRUE(r.ok()) << r.status();
  if (!r.ok()) return brute.has_value();
  if (too_late != nullptr) *too_late = r->stats.too_late;
  if (stats != nullptr) *stats = r->stats;
  switch (r->outcome) {
    case Outcome::kSolved: {
      ++tally->solved;
      const IpcPlan plan = ToIpcPlan(r->plan);
      absl::StatusOr<ValidationReport> report = ValidatePlan(task, plan);
      EXPECT_TRUE(report.ok()) << report.status();
      if (report.ok()) {
        EXPECT_TRUE(report->valid) << report->message << PlanText(task, plan);
      }
      EXPECT_TRUE(Semantics(task).Valid(plan)) << PlanText(task, plan);
      break;
    }
    case Outcome::kUnsolvable: {
      ++tally->unsolvable;
      if (!brute.has_value()) break;
      // The known limit, or a false claim?
      const std::optional<IpcPlan> sequential =
          BruteForce(task, /*sequential=*/true, max_uses).Solve();
      if (!sequential.has_value()) {
        ++tally->mutual_support;
        break;
      }
      ADD_FAILURE() << "the planner says unsolvable (" << r->reason
                    << "), but this plan is valid:" << PlanText(task, *sequential);
      break;
    }
    default:
      ++tally->exhausted;
      break;
  }
  return brute.has_value();
}

TEST(DifferentialTest, PlannerNeverClaimsUnsolvableWhatBruteForceSolves) {
  std::mt19937 rng(20261224);
  constexpr int kTasks = 5000;
  Tally tally;
  int envelope_solvable = 0;
  for (int i = 0; i < kTasks; ++i) {
    const Generated g = RandomTask(rng);
    SCOPED_TRACE(absl::StrCat("task ", i, ":", Describe(*g.task)));
    if (Compare(g.task, &tally) && g.envelope) ++envelope_solvable;
  }
  // The generator reaches what the test is about.
  EXPECT_GT(envelope_solvable, kTasks / 10);
  EXPECT_LT(tally.solvable, kTasks);
  std::printf("%d tasks: %d solvable by brute force (%d with an envelope); planner: %d solved, "
              "%d unsolvable (%d of them solvable only with mutual support at one instant), "
              "%d budget exhausted\n",
              kTasks, tally.solvable, envelope_solvable, tally.solved, tally.unsolvable,
              tally.mutual_support, tally.exhausted);
}

// A task whose plans (if any) need a happening while a compressed action runs. `move` takes
// an object from `from` to `to` (its start deletes one, its end adds the other): a transition,
// by the predicate rule ((at o a), (at o b)) or by the object rule ((on o floor), (held h o):
// two predicates naming `o`; search.cc "Compressed actions"). It can happen once only. `job`
// can start only after move's start (it needs what that start adds, or `from` gone) and must
// come before move's end: its end deletes `to` (a goal), or it needs `to` false at its start
// or over all. Sometimes move has an over-all condition that only another action's start
// undoes (the starts' exemption), and sometimes a random extra action adds noise. The merging
// search, with move's end at once after its start, cannot place job; the complete search
// (which the merging search's exhaustion starts when something was compressed) must.
struct InsideTask {
  std::shared_ptr<const Task> task;
  bool object_rule = false;  // the transition is one by the object rule
  bool exempt = false;       // move's over-all condition is undone by a start only
};

InsideTask RandomInsideTask(std::mt19937& rng) {
  auto chance = [&](double p) { return std::uniform_real_distribution<double>(0, 1)(rng) < p; };
  auto pick = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  InsideTask g;
  g.object_rule = chance(0.5);
  g.exempt = chance(0.5);
  testing::TaskBuilder b;
  const FactId from = b.Fact("from"), to = b.Fact("to"), ready = b.Fact("ready");
  const FactId done = b.Fact("done"), steady = b.Fact("steady"), spare = b.Fact("spare");
  const FactId calm = b.Fact("calm");
  const std::vector<FactId> all = {from, to, ready, done, steady, spare};
  b.Init(from);
  b.Init(steady);
  b.Init(calm);
  b.Goal(to);
  b.Goal(done);
  const bool adds_ready = chance(0.7);
  {
    GroundAction& move = b.Action("move", pick(2, 5));
    move.start_pos = {from};
    move.start_del = {from};
    if (adds_ready) move.start_add = {ready};
    move.end_add = {to};
    if (g.exempt || chance(0.3)) move.over_pos = {steady};
  }
  const int inside = pick(0, 2);  // job's end deletes `to`, or needs it false at start / over all
  {
    GroundAction& job = b.Action("job", pick(1, 4));
    if (adds_ready) {
      job.start_pos = {ready};
    } else {
      job.start_neg = {from};
    }
    if (inside == 0) job.end_del = {to};
    if (inside == 1) job.start_neg = {to};
    if (inside == 2) job.over_neg = {to};
    job.end_add = {done};
  }
  if (inside != 0 && !g.exempt) {
    // Something may delete `to`, so that the object rule holds (a goal nothing deletes does
    // not make a transition by the object rule: floortile's paints).
    GroundAction& undo = b.Action("undo", pick(1, 3));
    undo.start_pos = {done};
    undo.end_del = {to};
    undo.end_add = {spare};
  }
  if (g.exempt) {
    // Once only, after job (or it would commute with the others, and the states merged as
    // duplicates would start the complete search anyway); it deletes `to` too where undo
    // would.
    GroundAction& shake = b.Action("shake", pick(1, 3));
    shake.start_pos = {steady, done, calm};
    shake.start_del = {steady, calm};
    shake.end_add = {steady, spare};
    if (inside != 0) shake.end_del = {to};
  }
  if (chance(0.3)) {
    GroundAction& a = b.Action("extra", pick(1, 4));
    for (FactId x : all) {
      if (chance(0.2)) a.start_pos.push_back(x);
      if (chance(0.1)) a.over_pos.push_back(x);
      if (chance(0.15)) a.start_add.push_back(x);
      if (chance(0.25)) a.end_add.push_back(x);
      if (chance(0.1) && x != to && x != steady) a.end_del.push_back(x);
    }
    if (a.end_add.empty()) a.end_add = {spare};
  }
  Task task = *b.Build();
  for (Fact& fact : task.facts) fact.args = {};
  if (g.object_rule) {
    task.facts[from] = {"on", {"o", "floor"}};
    task.facts[to] = {"held", {"h", "o"}};
  } else {
    task.facts[from] = {"at", {"o", "a"}};
    task.facts[to] = {"at", {"o", "b"}};
  }
  g.task = std::make_shared<const Task>(std::move(task));
  return g;
}

// The same random tasks with every fact naming one object, as (f3 o): every action whose start
// deletes a fact and whose end adds another is then a transition the merging search applies
// start and end of as one successor (search.cc, "Compressed actions": a crate leaving its
// area for the hoist, bench/planner/coverage/storage), also where another action's start
// undoes its over-all condition (it changes the search on about 75 of these 2000 tasks). The
// complete search must still find what that hides, and the plans found must validate. Then
// RandomInsideTask's tasks, whose plans need a happening inside a compressed action: they
// catch the fallback disabled (no complete search after a merging search that compressed
// something: 288 false "unsolvable" of 600; the 2000 random tasks, none), and so each kind of
// compression left alone with the fallback off: the object rule's (133) and the starts'
// exemption's (165); and the complete search compressing too (308).
TEST(DifferentialTest, CompressedTransitionsNeverHideAPlan) {
  std::mt19937 rng(20261225);
  constexpr int kTasks = 2000;
  Tally tally;
  for (int i = 0; i < kTasks; ++i) {
    Task task = *RandomTask(rng).task;
    for (Fact& fact : task.facts) fact.args = {"o"};
    SCOPED_TRACE(absl::StrCat("task ", i, ":", Describe(task)));
    Compare(std::make_shared<const Task>(std::move(task)), &tally);
  }
  EXPECT_GT(tally.solvable, kTasks / 10);
  std::printf("%d tasks, facts of one object: %d solvable by brute force; planner: %d solved, "
              "%d unsolvable (%d of them solvable only with mutual support at one instant), "
              "%d budget exhausted\n",
              kTasks, tally.solvable, tally.solved, tally.unsolvable, tally.mutual_support,
              tally.exhausted);
  // Those random tasks seldom need a happening inside a compressed action where the merging
  // search dropped no duplicate (which starts the complete search anyway): with the fallback
  // off (search.cc, `compresses()` in the exhaustion test) they still passed. These do. A
  // task counts as hidden where the brute force plans it, the merging search alone plans it
  // without compression, and with compression finds no plan and drops no duplicate (so only
  // the fallback starts the complete search, which plans it). Each kind of compression must
  // hide plans here, so that disabling the fallback for any of them fails this test.
  constexpr int kInside = 600;
  Tally inside;
  int hidden = 0, hidden_object = 0, hidden_predicate = 0, hidden_exempt = 0;
  for (int i = 0; i < kInside; ++i) {
    const InsideTask g = RandomInsideTask(rng);
    SCOPED_TRACE(absl::StrCat("inside task ", i, (g.object_rule ? " (object rule)" : ""),
                              (g.exempt ? " (exempt)" : ""), ":", Describe(*g.task)));
    SearchStats stats;
    if (!Compare(g.task, &inside, kMaxUses, 5000, nullptr, &stats) ||
        stats.complete_expanded == 0) {
      continue;
    }
    // The merging search alone (no complete search after it), with and without compression.
    SolveOptions merging;
    merging.search.complete_expansions = 0;
    absl::StatusOr<SolveResult> compressed = Solve(g.task, merging);
    merging.search.compress_actions = false;
    absl::StatusOr<SolveResult> plain = Solve(g.task, merging);
    ASSERT_TRUE(compressed.ok() && plain.ok());
    if (compressed->outcome == Outcome::kSolved || compressed->stats.duplicates > 0 ||
        plain->outcome != Outcome::kSolved) {
      continue;
    }
    ++hidden;
    ++(g.object_rule ? hidden_object : hidden_predicate);
    if (g.exempt) ++hidden_exempt;
  }
  EXPECT_GT(hidden, kInside / 4);
  EXPECT_GT(hidden_object, kInside / 10);
  EXPECT_GT(hidden_predicate, kInside / 10);
  EXPECT_GT(hidden_exempt, kInside / 10);
  std::printf("%d tasks with a happening inside a compressed action: %d solvable by brute "
              "force, %d of them hidden from the merging search by compression (%d by the "
              "object rule, %d by the predicate rule; %d exempt); planner: %d solved, %d "
              "unsolvable, %d budget exhausted\n",
              kInside, inside.solvable, hidden, hidden_object, hidden_predicate, hidden_exempt,
              inside.solved, inside.unsolvable, inside.exhausted);
}

// Deadlines compiled into actions (planner/pop/envelope.h, issue 25 section 4): a day envelope
// (its start needs (dawn), which nothing gives back), a clock of two ticks inside it, each
// tick's end taking away a fact nothing adds (due-a, due-b: a delivery's deadline), two
// services that read those at start, over all or at end, the goal asking for the last phase.
// The day is as long as the clock give or take a tick, and sometimes starts only after a
// preparation (so the deadlines count from its start, not from 0). The timed pass prunes on
// these deadlines: it must never prune a state a plan goes through.
std::shared_ptr<const Task> RandomClockTask(std::mt19937& rng) {
  auto chance = [&](double p) { return std::uniform_real_distribution<double>(0, 1)(rng) < p; };
  auto pick = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  testing::TaskBuilder b;
  const FactId dawn = b.Fact("dawn"), clock = b.Fact("clock-on");
  const FactId now0 = b.Fact("now0"), now1 = b.Fact("now1"), now2 = b.Fact("now2");
  const FactId due_a = b.Fact("due-a"), due_b = b.Fact("due-b");
  const FactId got_a = b.Fact("got-a"), got_b = b.Fact("got-b"), ready = b.Fact("ready");
  const Time t1 = pick(1, 3), t2 = pick(1, 3);
  const Time slack = chance(0.3) ? 0 : pick(-1, 2);
  GroundAction& day = b.Action("day", std::max<Time>(1, t1 + t2 + slack));
  day.start_pos = {dawn};
  day.start_del = {dawn};
  day.start_add = {clock};
  day.end_del = {clock};
  if (chance(0.3)) {
    day.start_pos.push_back(ready);
    GroundAction& prep = b.Action("prep", pick(1, 3));
    prep.end_add = {ready};
  }
  GroundAction& tick1 = b.Action("tick1", t1);
  tick1.start_pos = {now0};
  tick1.start_del = {now0};
  tick1.over_pos = {clock};
  tick1.end_add = {now1};
  tick1.end_del = {due_a};
  if (chance(0.2)) tick1.end_del.push_back(due_b);
  GroundAction& tick2 = b.Action("tick2", t2);
  tick2.start_pos = {now1};
  tick2.start_del = {now1};
  tick2.over_pos = {clock};
  tick2.end_add = {now2};
  tick2.end_del = {due_b};
  const struct {
    const char* name;
    FactId due, got, other;
  } services[] = {{"serve-a", due_a, got_a, got_b}, {"serve-b", due_b, got_b, got_a}};
  for (const auto& sv : services) {
    GroundAction& a = b.Action(sv.name, pick(1, 3));
    switch (pick(0, 2)) {
      case 0: a.start_pos = {sv.due}; break;
      case 1: a.over_pos = {sv.due}; break;
      default: a.end_pos = {sv.due}; break;
    }
    if (chance(0.3)) a.start_pos.push_back(clock);  // only in the day
    if (chance(0.2)) a.start_pos.push_back(sv.other);  // one after the other
    a.end_add = {sv.got};
  }
  for (FactId f : {dawn, now0, due_a, due_b}) b.Init(f);
  b.Goal(now2);
  b.Goal(got_a);
  if (chance(0.7)) b.Goal(got_b);
  return b.Build();
}

TEST(DifferentialTest, CompiledDeadlinesNeverPruneAPlan) {
  std::mt19937 rng(20261225);
  constexpr int kTasks = 1000;
  Tally tally;
  int pruned = 0;  // tasks where the timed pass cut states as too late
  for (int i = 0; i < kTasks; ++i) {
    const std::shared_ptr<const Task> task = RandomClockTask(rng);
    SCOPED_TRACE(absl::StrCat("task ", i, ":", Describe(*task)));
    int64_t too_late = 0;
    // Each action once: the day and the ticks cannot run twice, a service twice is useless.
    Compare(task, &tally, /*max_uses=*/1, /*expansions=*/300, &too_late);
    if (too_late > 0) ++pruned;
  }
  // The generator reaches what the test is about: solvable and unsolvable tasks, and the
  // deadlines bind.
  EXPECT_GT(tally.solvable, kTasks / 4);
  EXPECT_LT(tally.solvable, kTasks);
  EXPECT_GT(pruned, kTasks / 10);
  std::printf("%d clock tasks: %d solvable by brute force; planner: %d solved, %d unsolvable "
              "(%d only with mutual support at one instant), %d budget exhausted; deadlines "
              "pruned states in %d\n",
              kTasks, tally.solvable, tally.solved, tally.unsolvable, tally.mutual_support,
              tally.exhausted, pruned);
}

// A truck between two or three places (planner/pop/token_groups.h: at most one of at-0,
// at-1, at-2 holds, and only drives move it), one parcel to take from one place to another
// while a window is open (timed literals), read over all or at the unload's end; the truck's
// place is read at start, over all or at end, and sometimes a cab puts the truck somewhere
// without a drive (the places are then no token). The window closes around the time the
// drives need, so the truck's bound (a load at one place, an unload at another no sooner
// than the drive between them after it) decides many tasks: it must never prune a state a
// plan goes through. With `two_loads`, a second parcel waits at the third place and either
// load puts a parcel in the truck: the cargo then has two slots (timed_reach.h), the bound's
// case where the first achiever to fire need not be the one that counts.
std::shared_ptr<const Task> RandomTruckTask(std::mt19937& rng, bool two_loads = false) {
  auto chance = [&](double p) { return std::uniform_real_distribution<double>(0, 1)(rng) < p; };
  auto pick = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  testing::TaskBuilder b;
  const int places = pick(2, 3);
  std::vector<FactId> at;
  for (int i = 0; i < places; ++i) at.push_back(b.Fact(absl::StrCat("at-", i)));
  const FactId waiting = b.Fact("waiting"), in = b.Fact("in"), done = b.Fact("done");
  const FactId open = b.Fact("open");
  const bool cab = !two_loads && chance(0.2);
  std::vector<std::pair<int, int>> roads = {{0, 1}, {1, 0}};
  if (places == 3) {  // two more roads, one with the cab or a second load (six actions at most)
    std::vector<std::pair<int, int>> more = {{0, 2}, {2, 0}, {1, 2}, {2, 1}};
    std::shuffle(more.begin(), more.end(), rng);
    roads.insert(roads.end(), more.begin(), more.begin() + (cab || two_loads ? 1 : 2));
  }
  for (const auto& [from, to] : roads) {
    b.Transit(absl::StrCat("drive-", from, "-", to), pick(1, 4), at[from], at[to]);
  }
  const int from = pick(0, places - 1);
  const int to = (from + pick(1, places - 1)) % places;
  auto place_condition = [&](GroundAction& a, FactId f) {
    switch (pick(0, 3)) {
      case 0: a.start_pos.push_back(f); break;
      case 1: a.end_pos.push_back(f); break;
      default: a.over_pos.push_back(f); break;
    }
  };
  GroundAction& load = b.Action("load", pick(1, 2));
  load.start_pos = {waiting};
  load.start_del = {waiting};
  place_condition(load, at[from]);
  load.end_add = {in};
  if (two_loads) {
    const FactId waiting_b = b.Fact("waiting-b");
    GroundAction& load_b = b.Action("load-b", pick(1, 2));
    load_b.start_pos = {waiting_b};
    load_b.start_del = {waiting_b};
    // The third place (with two, the first load's: one slot, two achievers).
    place_condition(load_b, at[places == 3 ? 3 - from - to : from]);
    load_b.end_add = {in};
    b.Init(waiting_b);
  }
  GroundAction& unload = b.Action("unload", pick(1, 2));
  unload.start_pos = {in};
  unload.start_del = {in};
  place_condition(unload, at[to]);
  (chance(0.7) ? unload.over_pos : unload.end_pos).push_back(open);
  unload.end_add = {done};
  if (cab) {
    GroundAction& ride = b.Action("cab", pick(1, 3));
    ride.end_add = {at[to]};
  }
  b.Init(at[pick(0, places - 1)]);
  b.Init(waiting);
  const Time opens = pick(0, 2);
  b.Til(opens, open, true);
  b.Til(opens + pick(3, 14), open, false);
  b.Goal(done);
  return b.Build();
}

// Whether the timed pass reaches every goal from the task's initial state.
bool ReachableAtFirst(const std::shared_ptr<const Task>& task, bool token_bounds) {
  absl::StatusOr<std::shared_ptr<const CompiledTask>> compiled = CompiledTask::Create(task, {});
  EXPECT_TRUE(compiled.ok()) << compiled.status();
  if (!compiled.ok()) return true;
  TimedReach reach(compiled->get(), token_bounds);
  PathContext context(compiled->get());
  std::vector<uint64_t> facts(1, ToBits(task->init));
  return reach.Reachable(facts.data(), {}, 0, context);
}

// 500 random truck tasks (RandomTruckTask) against the brute force: no false "unsolvable",
// and the truck's bound alone refuses some at once.
void CompareTruckTasks(uint32_t seed, bool two_loads) {
  std::mt19937 rng(seed);
  constexpr int kTasks = 500;
  Tally tally;
  int decided = 0;  // tasks whose first state only the truck's bound proves too late
  for (int i = 0; i < kTasks; ++i) {
    const std::shared_ptr<const Task> task = RandomTruckTask(rng, two_loads);
    SCOPED_TRACE(absl::StrCat("task ", i, ":", Describe(*task)));
    if (ReachableAtFirst(task, true) != ReachableAtFirst(task, false)) ++decided;
    Compare(task, &tally, /*max_uses=*/2, /*expansions=*/500);
  }
  EXPECT_GT(tally.solvable, kTasks / 4);
  EXPECT_LT(tally.solvable, kTasks);
  EXPECT_GT(decided, kTasks / 20);
  std::printf("%d truck tasks%s: %d solvable by brute force; planner: %d solved, %d unsolvable "
              "(%d only with mutual support at one instant), %d budget exhausted; the "
              "truck's bound alone refused %d at once\n",
              kTasks, two_loads ? " with two loads" : "", tally.solvable, tally.solved,
              tally.unsolvable, tally.mutual_support, tally.exhausted, decided);
}

TEST(DifferentialTest, ATrucksBoundsNeverPruneAPlan) { CompareTruckTasks(20261226, false); }

TEST(DifferentialTest, ATrucksBoundsFromSeveralPlacesNeverPruneAPlan) {
  CompareTruckTasks(20261227, true);
}

// Goals nothing deletes reached in an order (planner/pop/goal_order.h, issue 25 section 4): one
// robot in a column of three tiles (t0 at the bottom), moving up or down onto a clear tile and
// painting the tile above or below the one it stands on; a painted tile is never clear again.
// Two of the four moves and three or four of the four paints, at random, so some columns can
// only be painted in one order or not at all; some tiles painted already; the goal paints t1 and t2 (sometimes t0).
// The goal-order test prunes states it proves dead: it must never prune a state a plan goes
// through.
std::shared_ptr<const Task> RandomColumnTask(std::mt19937& rng) {
  auto chance = [&](double p) { return std::uniform_real_distribution<double>(0, 1)(rng) < p; };
  auto pick = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  testing::TaskBuilder b;
  FactId at[3], clear[3], painted[3];
  for (int t = 0; t < 3; ++t) {
    at[t] = b.Fact(absl::StrCat("at", t));
    clear[t] = b.Fact(absl::StrCat("clear", t));
    painted[t] = b.Fact(absl::StrCat("painted", t));
  }
  struct Kind {
    bool paint;
    int from, to;  // a move's tiles; a paint's: where the robot stands, the tile painted
  };
  // Four paints, two of the four moves (at random).
  std::vector<Kind> kinds = {{false, 0, 1}, {false, 1, 2}, {false, 1, 0}, {false, 2, 1}};
  std::shuffle(kinds.begin(), kinds.end(), rng);
  kinds.resize(2);
  for (const Kind& k : {Kind{true, 0, 1}, Kind{true, 1, 2}, Kind{true, 2, 1}, Kind{true, 1, 0}}) {
    if (kinds.size() < 5 || chance(0.5)) kinds.push_back(k);
  }
  for (const Kind& k : kinds) {
    GroundAction& a = b.Action(absl::StrCat(k.paint ? "paint" : "move", k.from, k.to), pick(1, 3));
    if (k.paint) {
      a.start_pos = {at[k.from], clear[k.to]};
      if (chance(0.5)) a.over_pos = {at[k.from]};
      a.start_del = {clear[k.to]};
      a.end_add = {painted[k.to]};
    } else {
      a.start_pos = {at[k.from], clear[k.to]};
      a.start_del = {at[k.from], clear[k.to]};
      a.end_add = {at[k.to], clear[k.from]};
    }
  }
  const int robot = chance(0.5) ? 1 : 2 * pick(0, 1);
  b.Init(at[robot]);
  for (int t = 0; t < 3; ++t) {
    if (t == robot) continue;
    if (chance(0.15)) {
      b.Init(painted[t]);
    } else {
      b.Init(clear[t]);
    }
  }
  b.Goal(painted[1]);
  b.Goal(painted[2]);
  if (chance(0.2)) b.Goal(painted[0]);
  return b.Build();
}

TEST(DifferentialTest, GoalOrderNeverPrunesAPlan) {
  std::mt19937 rng(20261226);
  constexpr int kTasks = 1000;
  Tally tally;
  int pruned = 0, pruned_solvable = 0;  // tasks where the goal-order test cut states
  for (int i = 0; i < kTasks; ++i) {
    const std::shared_ptr<const Task> task = RandomColumnTask(rng);
    SCOPED_TRACE(absl::StrCat("task ", i, ":", Describe(*task)));
    // Compare's planner checks the test only where it is built (50 dead ends, never on tasks
    // this small); so the planner again with it from the first successor, checked the same way.
    const bool solvable = Compare(task, &tally, /*max_uses=*/2, /*expansions=*/300);
    SolveOptions options;
    options.search.max_expansions = 300;
    options.search.complete_expansions = 1200;
    options.search.goal_order_after_dead_ends = 0;
    absl::StatusOr<SolveResult> r = Solve(task, options);
    ASSERT_TRUE(r.ok()) << r.status();
    if (r->outcome == Outcome::kUnsolvable && solvable) {
      // The known limit (Compare), or a false claim?
      const std::optional<IpcPlan> sequential =
          BruteForce(*task, /*sequential=*/true, /*max_uses=*/2).Solve();
      EXPECT_FALSE(sequential.has_value())
          << "the planner says unsolvable (" << r->reason << "), but this plan is valid:"
          << (sequential.has_value() ? PlanText(*task, *sequential) : "");
    } else if (r->outcome == Outcome::kSolved) {
      const IpcPlan plan = ToIpcPlan(r->plan);
      absl::StatusOr<ValidationReport> report = ValidatePlan(*task, plan);
      ASSERT_TRUE(report.ok()) << report.status();
      EXPECT_TRUE(report->valid) << report->message << PlanText(*task, plan);
      EXPECT_TRUE(Semantics(*task).Valid(plan)) << PlanText(*task, plan);
    }
    if (r->stats.trapped > 0) {
      ++pruned;
      if (solvable) ++pruned_solvable;
    }
  }
  // The generator reaches what the test is about: solvable and unsolvable tasks, and the test
  // prunes states of solvable ones (which must still be solved, Compare) too.
  EXPECT_GT(tally.solvable, kTasks / 5);
  EXPECT_LT(tally.solvable, kTasks);
  EXPECT_GT(pruned, kTasks / 10);
  EXPECT_GT(pruned_solvable, kTasks / 200);
  std::printf("%d column tasks: %d solvable by brute force; planner: %d solved, %d unsolvable "
              "(%d only with mutual support at one instant), %d budget exhausted; goal order "
              "pruned states in %d (%d solvable)\n",
              kTasks, tally.solvable, tally.solved, tally.unsolvable, tally.mutual_support,
              tally.exhausted, pruned, pruned_solvable);
}

}  // namespace
}  // namespace sextant::planner::pop
