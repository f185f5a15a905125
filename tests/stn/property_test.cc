// Randomized property tests: random networks and random sequences of add / checkpoint / undo /
// remove / execute / advance-now, checked after every operation against the Bellman-Ford
// oracle: every bound, every verdict, every conflict cycle, supports and distances.

#include <algorithm>
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "stn/network.h"
#include "stn/network_state.h"
#include "tests/stn/oracle.h"

namespace sextant::stn {
namespace {

using testing::OracleEdge;
using testing::OracleModel;

// What the random sequences exercised, so that a reader can see the interesting cases happen.
struct Stats {
  int added = 0, refused = 0, invalid = 0, removed = 0, undone = 0, executed = 0,
      execute_refused = 0, overdue = 0, now_bounds = 0, now_compared = 0, followed = 0,
      crossed = 0, epoch_kept = 0;
};
Stats stats;

class Runner {
 public:
  // Time values are multiplied by `scale`: with 10^15 the sums run far beyond 32 bits and close
  // to the int64 range the oracle works in.
  Runner(uint64_t seed, Time scale = 1, int max_initial = 30)
      : rng_(seed), scale_(scale), max_initial_(max_initial) {}

  // Clock-heavy sequences (see Run) on networks shaped like plans (Chain).
  Runner& ClockHeavy() {
    clock_ = true;
    return *this;
  }

  void Run(int ops) {
    const int initial = Uniform(2, max_initial_);
    for (int i = 1; i < initial; ++i) AddTimepoint();
    for (int i = 0; i < ops && !::testing::Test::HasFatalFailure(); ++i) {
      const int dice = Uniform(0, 99);
      if (clock_) {
        // Mostly the clock in small steps, executions, undo: bounds that follow a waiting
        // timepoint, windows they overtake, and exemptions that cut them off.
        if (dice < 40) {
          AdvanceNow(3);
        } else if (dice < 55) {
          Execute();
        } else if (dice < 62) {
          Checkpoint();
        } else if (dice < 70) {
          Undo();
        } else if (dice < 80) {
          AddConstraint();
        } else if (dice < 85) {
          Remove();
        } else if (dice < 90) {
          AddTimepoint();
        } else {
          Chain(Uniform(2, 6));
        }
        CheckAll();
        continue;
      }
      if (dice < 45) {
        AddConstraint();
      } else if (dice < 53) {
        Checkpoint();
      } else if (dice < 61) {
        Undo();
      } else if (dice < 71) {
        Remove();
      } else if (dice < 80) {
        Execute();
      } else if (dice < 88) {
        AdvanceNow(15);
      } else if (dice < 92) {
        AddTimepoint();
      } else {
        CheckDistances(Uniform(0, model_.n - 1));
      }
      CheckAll();
    }
  }

 private:
  int Uniform(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
  bool Chance(int percent) { return Uniform(0, 99) < percent; }
  Time Scaled(int lo, int hi) { return scale_ * Uniform(lo, hi); }

  void AddTimepoint() {
    ASSERT_EQ(net_.AddTimepoint(absl::StrCat("p", model_.n)), model_.AddTimepoint());
  }

  // A plan-like chain of new timepoints: each after the previous one by a duration with some
  // slack, some of them in a window from the origin (a step before its window waits for it).
  void Chain(int length) {
    TimepointId prev = Uniform(0, model_.n - 1);
    for (int i = 0; i < length && !::testing::Test::HasFatalFailure(); ++i) {
      AddTimepoint();
      const TimepointId t = model_.n - 1;
      const Time d = Scaled(0, 6);
      Add(prev, t, d, Chance(30) ? kInfinity : d + Scaled(0, 4));
      if (Chance(25)) {
        const Time open = model_.now.value_or(0) + Scaled(0, 20);
        Add(kOrigin, t, open, Chance(50) ? kInfinity : open + Scaled(0, 10));
      }
      prev = t;
    }
  }

  void AddConstraint() {
    const TimepointId from = Uniform(0, model_.n - 1);
    const TimepointId to = Chance(5) ? from : Uniform(0, model_.n - 1);
    Time min = Chance(20) ? -kInfinity : Scaled(-30, 30);
    Time max = Chance(20) ? kInfinity : (min > -kInfinity ? min : 0) + Scaled(0, 30);
    if (Chance(4)) std::swap(min, max);  // mostly min > max: invalid
    if (min == -kInfinity && max == kInfinity && Chance(50)) max = Scaled(-10, 10);
    Add(from, to, min, max);
  }

  void Add(TimepointId from, TimepointId to, Time min, Time max) {
    Conflict conflict;
    const auto result = net_.AddConstraint(from, to, min, max, "c", &conflict);
    if (min > max || min >= kInfinity || max <= -kInfinity) {
      ASSERT_EQ(result.status().code(), absl::StatusCode::kInvalidArgument);
      ++stats.invalid;
      return;
    }
    OracleModel trial = model_;
    trial.constraints.push_back({from, to, min, max, true});
    if (trial.Consistent()) {
      ASSERT_TRUE(result.ok()) << result.status();
      ASSERT_EQ(*result, static_cast<ConstraintId>(model_.constraints.size()));
      model_ = trial;
      ++stats.added;
    } else {
      ASSERT_EQ(result.status().code(), absl::StatusCode::kFailedPrecondition);
      CheckConflict(conflict, &trial.constraints.back(), std::nullopt);
      ++stats.refused;
    }
  }

  void Checkpoint() { stack_.push_back({net_.MakeCheckpoint(), model_}); }

  void Undo() {
    if (stack_.empty()) {
      ASSERT_EQ(net_.Undo(12345678).code(), absl::StatusCode::kInvalidArgument);
      return;
    }
    const size_t i = Uniform(0, static_cast<int>(stack_.size()) - 1);
    if (Chance(20)) {
      // Released: the changes stay, the other checkpoints stay valid, this one is gone.
      const Network::Checkpoint c = stack_[i].checkpoint;
      ASSERT_TRUE(net_.Release(c).ok());
      stack_.erase(stack_.begin() + static_cast<std::ptrdiff_t>(i));
      ASSERT_EQ(net_.Release(c).code(), absl::StatusCode::kInvalidArgument);
      ASSERT_EQ(net_.num_checkpoints(), static_cast<int32_t>(stack_.size()));
      return;
    }
    const Network::Checkpoint stale = stack_.back().checkpoint;
    ASSERT_TRUE(net_.Undo(stack_[i].checkpoint).ok());
    model_ = stack_[i].model;
    stack_.resize(i + 1);
    ++stats.undone;
    if (stale != stack_[i].checkpoint) {
      ASSERT_EQ(net_.Undo(stale).code(), absl::StatusCode::kInvalidArgument);
    }
  }

  void Remove() {
    std::vector<ConstraintId> active;
    for (size_t i = 0; i < model_.constraints.size(); ++i) {
      if (model_.constraints[i].active) active.push_back(static_cast<ConstraintId>(i));
    }
    if (active.empty() || Chance(5)) {
      ASSERT_EQ(net_.RemoveConstraint(static_cast<ConstraintId>(model_.constraints.size()) + 3)
                    .code(),
                absl::StatusCode::kNotFound);
      return;
    }
    if (Chance(30)) {
      // Several at once (as a replanner removes a plan's rest); a list naming one twice is
      // refused whole.
      std::vector<ConstraintId> batch;
      for (int k = Uniform(1, 4); k > 0 && !active.empty(); --k) {
        const size_t j = Uniform(0, static_cast<int>(active.size()) - 1);
        batch.push_back(active[j]);
        active.erase(active.begin() + static_cast<std::ptrdiff_t>(j));
      }
      if (Chance(10)) {
        std::vector<ConstraintId> twice = batch;
        twice.push_back(batch.front());
        ASSERT_EQ(net_.RemoveConstraints(twice).code(), absl::StatusCode::kInvalidArgument);
        return;
      }
      ASSERT_TRUE(net_.RemoveConstraints(batch).ok());
      for (ConstraintId id : batch) model_.constraints[id].active = false;
      stats.removed += static_cast<int>(batch.size());
      ASSERT_EQ(net_.RemoveConstraints(batch).code(), absl::StatusCode::kNotFound);
      return;
    }
    const ConstraintId id = active[Uniform(0, static_cast<int>(active.size()) - 1)];
    ASSERT_TRUE(net_.RemoveConstraint(id).ok());
    model_.constraints[id].active = false;
    ++stats.removed;
    ASSERT_EQ(net_.RemoveConstraint(id).code(), absl::StatusCode::kNotFound);
  }

  void Execute() {
    if (model_.n < 2) return;
    const TimepointId t = Uniform(1, model_.n - 1);
    const Bounds b = net_.bounds(t);
    Time at;
    if (Chance(70) && IsFinite(b.lb) && IsFinite(b.ub)) {
      at = b.lb + std::uniform_int_distribution<Time>(0, b.ub - b.lb)(rng_);
    } else if (Chance(50) && IsFinite(b.lb)) {
      at = b.lb + Scaled(-5, 10);
    } else {
      at = Scaled(-10, 60);
    }
    Conflict conflict;
    const absl::Status status = net_.Execute(t, at, &conflict);
    if (model_.executed[t].has_value()) {
      ASSERT_EQ(status.code(), absl::StatusCode::kFailedPrecondition);
      return;
    }
    OracleModel trial = model_;
    trial.executed[t] = at;
    if (trial.Consistent()) {
      ASSERT_TRUE(status.ok()) << status;
      model_ = trial;
      ++stats.executed;
    } else {
      ASSERT_EQ(status.code(), absl::StatusCode::kFailedPrecondition);
      CheckConflict(conflict, nullptr, trial);
      ++stats.execute_refused;
    }
  }

  void AdvanceNow(int max_step) {
    const Time base = model_.now.value_or(0);
    if (model_.now.has_value() && Chance(5)) {
      ASSERT_EQ(net_.AdvanceNow(base - 1).status().code(), absl::StatusCode::kInvalidArgument);
      return;
    }
    const Time now = base + Scaled(0, max_step);
    const std::vector<Time> lb_before = model_.Lb();
    const std::vector<Time> ub = model_.Ub();
    // Two references: a copy that looks at every timepoint (SetAdvanceNowFullScan), for the
    // due-list net_ keeps through every operation, undo included; and the same network rebuilt
    // from its state, whose due list is built afresh. All must end in the same state,
    // potentials and parents included, and report the same overdue timepoints.
    Network full_scan = net_;
    full_scan.SetAdvanceNowFullScan(true);
    std::optional<Network> rebuilt;
    if (net_.num_checkpoints() == 0) {
      absl::StatusOr<NetworkState> state = net_.ExportState();
      ASSERT_TRUE(state.ok()) << state.status();
      absl::StatusOr<Network> from_state = Network::FromState(*state);
      ASSERT_TRUE(from_state.ok()) << from_state.status();
      rebuilt = *std::move(from_state);
    }
    const auto result = net_.AdvanceNow(now);
    ASSERT_TRUE(result.ok()) << result.status();
    auto same = [&](Network& reference) {
      const auto expected = reference.AdvanceNow(now);
      ASSERT_TRUE(expected.ok()) << expected.status();
      ASSERT_EQ(result->size(), expected->size());
      for (size_t i = 0; i < result->size(); ++i) {
        ASSERT_EQ((*result)[i].timepoint, (*expected)[i].timepoint);
        ASSERT_EQ((*result)[i].ub, (*expected)[i].ub);
        ASSERT_EQ((*result)[i].bounded_by, (*expected)[i].bounded_by);
      }
      const NetworkState a = StateOf(net_);
      const NetworkState b = StateOf(reference);
      ASSERT_EQ(a.lb, b.lb);
      ASSERT_EQ(a.ub, b.ub);
      ASSERT_EQ(a.pot, b.pot);
      ASSERT_EQ(a.lb_parent, b.lb_parent);
      ASSERT_EQ(a.ub_parent, b.ub_parent);
      ASSERT_EQ(a.exempt, b.exempt);
      ASSERT_EQ(a.now, b.now);
      for (TimepointId t = 0; t < net_.num_timepoints(); ++t) {
        ASSERT_EQ(net_.LowerBoundFollowsNow(t), reference.LowerBoundFollowsNow(t)) << t;
      }
      ++stats.now_compared;
    };
    same(full_scan);
    if (::testing::Test::HasFatalFailure()) return;
    if (rebuilt.has_value()) same(*rebuilt);
    if (::testing::Test::HasFatalFailure()) return;
    std::vector<TimepointId> late;
    for (TimepointId t = 1; t < model_.n; ++t) {
      if (model_.executed[t].has_value()) continue;
      model_.exempt[t] = ub[t] < now;
      if (ub[t] < now) late.push_back(t);
    }
    model_.now = now;
    // What the lower bounds did: followed now (a waiting timepoint and what rests on it) or
    // started following it past something fixed (a window, an execution).
    const std::vector<Time> lb_after = model_.Lb();
    for (TimepointId t = 1; t < model_.n && model_.now > base; ++t) {
      if (model_.executed[t].has_value() || !IsFinite(lb_before[t])) continue;
      if (lb_after[t] - lb_before[t] == now - base) {
        ++stats.followed;
      } else if (lb_after[t] > lb_before[t] && lb_after[t] > now) {
        ++stats.crossed;
      }
    }
    ASSERT_EQ(result->size(), late.size());
    stats.overdue += static_cast<int>(late.size());
    for (size_t i = 0; i < late.size(); ++i) {
      const Network::Overdue& o = (*result)[i];
      ASSERT_EQ(o.timepoint, late[i]);
      ASSERT_EQ(o.ub, ub[late[i]]);
      // bounded_by is a path origin ~> t whose weights add up to ub.
      TimepointId at = kOrigin;
      Time sum = 0;
      for (size_t k = 0; k < o.bounded_by.size(); ++k) {
        const ConstraintSide& s = o.bounded_by[k];
        if (s.id == kExecution) {
          ASSERT_EQ(s.side, Side::kMax);
          ASSERT_EQ(at, kOrigin);
          at = k + 1 < o.bounded_by.size() ? Tail(o.bounded_by[k + 1]) : late[i];
          ASSERT_TRUE(model_.executed[at].has_value());
          sum += *model_.executed[at];
          continue;
        }
        ASSERT_GE(s.id, 0);
        const OracleModel::C& c = model_.constraints[s.id];
        ASSERT_TRUE(c.active);
        if (s.side == Side::kMax) {
          ASSERT_EQ(at, c.from);
          at = c.to;
          sum += c.max;
        } else {
          ASSERT_EQ(at, c.to);
          at = c.from;
          sum -= c.min;
        }
      }
      ASSERT_EQ(at, late[i]);
      ASSERT_EQ(sum, o.ub);
    }
  }

  TimepointId Tail(const ConstraintSide& s) const {
    if (s.id < 0) return kOrigin;
    const OracleModel::C& c = model_.constraints[s.id];
    return s.side == Side::kMax ? c.from : c.to;
  }

  // The reported cycle is closed, weighs < 0, and every side is a real edge of `trial`.
  void CheckConflict(const Conflict& conflict, const OracleModel::C* candidate,
                     const std::optional<OracleModel>& trial) {
    ASSERT_FALSE(conflict.cycle.empty());
    ASSERT_EQ(conflict.cycle.size(), conflict.edges.size());
    ASSERT_FALSE(conflict.message.empty());
    const OracleModel& m = trial.has_value() ? *trial : model_;
    Time sum = 0;
    bool has_new = false;
    for (size_t i = 0; i < conflict.cycle.size(); ++i) {
      const ConstraintSide& s = conflict.cycle[i];
      const CycleEdge& e = conflict.edges[i];
      ASSERT_EQ(e.to, conflict.edges[(i + 1) % conflict.edges.size()].from);
      sum += e.weight;
      if (s.id == kCandidate || s.id >= 0) {
        ASSERT_TRUE(s.id == kCandidate || m.constraints[s.id].active);
        const OracleModel::C& c = s.id == kCandidate ? *candidate : m.constraints[s.id];
        has_new |= s.id == kCandidate;
        const OracleEdge want = s.side == Side::kMax ? OracleEdge{c.from, c.to, c.max}
                                                     : OracleEdge{c.to, c.from, -c.min};
        ASSERT_EQ(e.from, want.from);
        ASSERT_EQ(e.to, want.to);
        ASSERT_EQ(e.weight, want.weight);
      } else if (s.id == kExecution) {
        const TimepointId t = s.side == Side::kMax ? e.to : e.from;
        ASSERT_TRUE(m.executed[t].has_value());
        ASSERT_EQ(e.weight, s.side == Side::kMax ? *m.executed[t] : -*m.executed[t]);
        ASSERT_EQ(s.side == Side::kMax ? e.from : e.to, kOrigin);
        has_new |= !model_.executed[t].has_value();
      } else {
        ASSERT_EQ(s.id, kNow);
        ASSERT_TRUE(m.Constrained(e.from));
        ASSERT_EQ(e.to, kOrigin);
        ASSERT_EQ(e.weight, -*m.now);
      }
    }
    ASSERT_LT(sum, 0) << conflict.message;
    ASSERT_TRUE(has_new) << "the cycle must involve what was refused: " << conflict.message;
  }

  void CheckDistances(TimepointId a) {
    const std::vector<Time> d = model_.DistancesFrom(a);
    for (TimepointId b = 0; b < model_.n; ++b) {
      ASSERT_EQ(net_.Distance(a, b), d[b]) << a << " -> " << b;
      const Time sep = Scaled(-20, 20);
      ASSERT_EQ(net_.MayPrecede(a, b, sep), d[b] >= sep);
      // A capped query answers min(distance, cap): exact below the cap, the cap above it.
      const Time cap = Chance(10) ? kInfinity : Chance(50) ? d[b] : Scaled(-40, 40);
      ASSERT_EQ(net_.DistanceCapped(a, b, cap), std::min(d[b], cap))
          << a << " -> " << b << " capped at " << cap;
    }
  }

  void CheckAll() {
    ASSERT_TRUE(model_.Consistent());
    ASSERT_EQ(net_.num_timepoints(), model_.n);
    ASSERT_EQ(net_.num_constraint_ids(), static_cast<int32_t>(model_.constraints.size()));
    for (size_t i = 0; i < model_.constraints.size(); ++i) {
      ASSERT_EQ(net_.IsActive(static_cast<ConstraintId>(i)), model_.constraints[i].active);
    }
    ASSERT_EQ(net_.now(), model_.now.value_or(-kInfinity));
    const std::vector<Time> ub = model_.Ub();
    const std::vector<Time> lb = model_.Lb();
    // LowerBoundEpoch: unchanged only if no lower bound moved (callers cache on it); bounds
    // that follow now move with every clock step.
    if (net_.LowerBoundEpoch() == last_epoch_ && lb.size() == last_lb_.size()) {
      ASSERT_EQ(lb, last_lb_) << "LowerBoundEpoch kept while lower bounds changed";
      ++stats.epoch_kept;
    }
    last_epoch_ = net_.LowerBoundEpoch();
    last_lb_ = lb;
    // A bound said to follow now is one a path ending at a now edge sets, the others are set
    // without now (else they would not follow the clock, or follow it wrongly).
    const std::vector<Time> without_now = model_.LbWithoutNow();
    const std::vector<Time> through_now = model_.LbThroughNow();
    for (TimepointId t = 0; t < model_.n; ++t) {
      ASSERT_EQ(net_.LowerBoundFollowsNow(t) ? through_now[t] : without_now[t], lb[t])
          << "timepoint " << t << (net_.LowerBoundFollowsNow(t) ? " follows now" : "");
    }
    for (TimepointId t = 0; t < model_.n; ++t) {
      ASSERT_EQ(net_.bounds(t), (Bounds{lb[t], ub[t]})) << "timepoint " << t;
      ASSERT_EQ(net_.IsExecuted(t), model_.executed[t].has_value());
      ASSERT_EQ(net_.LowerBoundFromNow(t), model_.Constrained(t) && lb[t] == *model_.now);
      stats.now_bounds += net_.LowerBoundFromNow(t) ? 1 : 0;
      // Supports: exactly the constraint sides tight at lb(t).
      std::vector<Support> want;
      if (t != kOrigin && lb[t] > -kInfinity) {
        for (size_t i = 0; i < model_.constraints.size(); ++i) {
          const OracleModel::C& c = model_.constraints[i];
          if (!c.active) continue;
          const ConstraintId id = static_cast<ConstraintId>(i);
          if (c.to == t && c.min > -kInfinity && lb[c.from] > -kInfinity &&
              lb[t] == lb[c.from] + c.min) {
            want.push_back({{id, Side::kMin}, c.from});
          }
          if (c.from == t && c.max < kInfinity && lb[c.to] > -kInfinity &&
              lb[t] == lb[c.to] - c.max) {
            want.push_back({{id, Side::kMax}, c.to});
          }
        }
      }
      const std::vector<Support> got = net_.LowerBoundSupport(t);
      ASSERT_EQ(got.size(), want.size()) << "timepoint " << t;
      for (size_t i = 0; i < got.size(); ++i) {
        ASSERT_EQ(got[i].via, want[i].via);
        ASSERT_EQ(got[i].other, want[i].other);
      }
    }
  }

  // The state of `net` (a copy whose live checkpoints are released, so that it can be exported:
  // releasing keeps every change).
  NetworkState StateOf(const Network& net) {
    Network copy = net;
    for (const Saved& saved : stack_) {
      EXPECT_TRUE(copy.Release(saved.checkpoint).ok());
    }
    absl::StatusOr<NetworkState> state = copy.ExportState();
    EXPECT_TRUE(state.ok()) << state.status();
    return state.ok() ? *std::move(state) : NetworkState{};
  }

  struct Saved {
    Network::Checkpoint checkpoint;
    OracleModel model;
  };
  std::mt19937_64 rng_;
  Time scale_;
  int max_initial_;
  bool clock_ = false;
  uint64_t last_epoch_ = ~uint64_t{0};
  std::vector<Time> last_lb_;
  Network net_;
  OracleModel model_;
  std::vector<Saved> stack_;
};

TEST(StnPropertyTest, RandomSequencesMatchBellmanFord) {
  for (uint64_t seed = 1; seed <= 1500; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    Runner(seed).Run(50);
    if (::testing::Test::HasFatalFailure()) return;
  }
}

// Times near 10^15..10^17: the same properties where 32-bit or careless 64-bit sums would break.
TEST(StnPropertyTest, LargeTimesMatchBellmanFord) {
  for (uint64_t seed = 5001; seed <= 5200; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    Runner(seed, 1000000000000000).Run(50);
    if (::testing::Test::HasFatalFailure()) return;
  }
}

// Larger networks (up to 150 timepoints): longer propagations, deeper shortest-path trees.
TEST(StnPropertyTest, LargerNetworksMatchBellmanFord) {
  for (uint64_t seed = 9001; seed <= 9006; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    Runner(seed, 1, 150).Run(300);
    if (::testing::Test::HasFatalFailure()) return;
  }
}

// Lower bounds kept relative to now (stn/network_impl.h): plan-like chains under a clock in
// small steps, so that bounds follow waiting timepoints for many steps, windows and executions
// are overtaken (crossings), and exemptions and undo cut them off or move now back. Every bound
// against Bellman-Ford after every operation, every clock step against the full scan and a
// rebuilt network, and the lower-bound epoch against the bounds.
TEST(StnPropertyTest, BoundsFollowingNowMatchBellmanFord) {
  const Stats before = stats;
  for (uint64_t seed = 300001; seed <= 300300; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    Runner(seed, 1, 12).ClockHeavy().Run(120);
    if (::testing::Test::HasFatalFailure()) return;
  }
  // The cases this is about did happen (counted on the oracle's bounds).
  EXPECT_GT(stats.followed - before.followed, 2000);
  EXPECT_GT(stats.crossed - before.crossed, 200);
  EXPECT_GT(stats.epoch_kept - before.epoch_kept, 1000);
  std::printf("bounds following now: %d, crossed: %d, epoch kept: %d\n",
              stats.followed - before.followed, stats.crossed - before.crossed,
              stats.epoch_kept - before.epoch_kept);
}

// Long sequences on small networks: deep trails, many checkpoints, many removals.
TEST(StnPropertyTest, LongSequencesMatchBellmanFord) {
  for (uint64_t seed = 100001; seed <= 100040; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    Runner(seed).Run(600);
    if (::testing::Test::HasFatalFailure()) return;
  }
  std::printf(
      "exercised: %d added, %d refused (cycle), %d invalid, %d removed, %d undos, %d executed, "
      "%d executions refused, %d overdue reports, %d lb-from-now observations, %d AdvanceNow "
      "compared with a full-scan copy or a rebuilt network\n",
      stats.added, stats.refused, stats.invalid, stats.removed, stats.undone, stats.executed,
      stats.execute_refused, stats.overdue, stats.now_bounds, stats.now_compared);
}

}  // namespace
}  // namespace sextant::stn
