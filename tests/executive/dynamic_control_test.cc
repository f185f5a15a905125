// The executive on plans with contingent durations: a deferred leg leaves room for the longest
// duration of what follows it, a timepoint that must not run ahead of a contingent end waits
// for it, and an end anywhere within its bounds is absorbed (no error, no repair needed).
// The vehicle here reports every end at its true time: nothing is clamped to the plan.

#include <cstdio>
#include <map>
#include <memory>
#include <random>
#include <vector>

#include "executive/executive.h"
#include "executive/sim/auv_plans.h"
#include "executive/sim/plan_builder.h"
#include "gmock/gmock.h"
#include "tests/executive/random_plans.h"
#include "gtest/gtest.h"

namespace sextant::executive::testing {
namespace {

using ::testing::HasSubstr;
using planner::ConditionKind;
using planner::Happening;

// Marks every action of the plan's task whose schema is `schema` contingent.
planner::Plan WithContingent(planner::Plan plan, const std::string& schema) {
  auto task = std::make_shared<planner::Task>(*plan.task);
  for (planner::GroundAction& a : task->actions) a.contingent = a.contingent || a.schema == schema;
  plan.task = std::move(task);
  return plan;
}

// At the vent: sample it (science, EARLIEST), then go home (54..66 ticks, contingent) and be
// there by 200 (operational, LATEST).
struct ReturnPlan {
  planner::Plan plan;
  StepId sample = -1, go_home = -1;
  planner::GoalId home = -1;
};
ReturnPlan MakeReturnPlan() {
  sim::PlanBuilder b({{"at", {"auv", "vent"}}}, 1000);
  ReturnPlan r;
  const auto at_vent = b.Fact("at", {"auv", "vent"});
  const auto sampled = b.Fact("sampled", {"vent"});
  const auto at_home = b.Fact("at", {"auv", "home"});
  r.sample = *b.Action("sample", {"auv", "vent"}, 20, 20);
  EXPECT_TRUE(b.Link(b.initial(), Happening::kEnd, at_vent, r.sample, ConditionKind::kAtStart).ok());
  const planner::GoalId g = *b.Goal("sample-vent", sampled, Policy::kEarliestStart, {});
  EXPECT_TRUE(b.Link(r.sample, Happening::kEnd, sampled, b.plan().goals[g].step,
                     ConditionKind::kGoal).ok());
  r.go_home = *b.Action("go", {"auv", "vent", "home"}, 54, 66);
  EXPECT_TRUE(b.Link(b.initial(), Happening::kEnd, at_vent, r.go_home, ConditionKind::kAtStart).ok());
  EXPECT_TRUE(b.Order(b.EndOf(r.sample), b.StartOf(r.go_home), 1, "one thing at a time").ok());
  planner::TimeWindow by200;
  by200.latest = 200;
  r.home = *b.Goal("at-home", at_home, Policy::kLatestStart, by200);
  EXPECT_TRUE(b.Link(r.go_home, Happening::kEnd, at_home, b.plan().goals[r.home].step,
                     ConditionKind::kGoal).ok());
  r.plan = WithContingent(b.Build(), "go");
  return r;
}

// Ticks an executive to `until`, the vehicle ending each contingent step `duration(step)`
// after its dispatch and reporting it at its true time (applied at the next tick).
class TrueDurations {
 public:
  TrueDurations(planner::Plan plan, std::string_view policy, ExecutiveOptions options,
                std::function<stn::Time(StepId, stn::Time lo, stn::Time hi)> duration)
      : duration_(std::move(duration)), period_(options.tick_period) {
    auto exec = Executive::Create(std::move(plan), *MakePolicySearch(policy), options);
    EXPECT_TRUE(exec.ok()) << exec.status();
    exec_ = *std::move(exec);
  }
  void RunUntil(stn::Time until) {
    for (; now_ <= until; now_ += period_, ++tick_) {
      for (auto it = running_.begin(); it != running_.end() && it->first <= now_;) {
        EXPECT_TRUE(exec_->Observe({it->second, ObservationKind::kEnded, it->first}).ok());
        it = running_.erase(it);
      }
      absl::StatusOr<TickResult> r = exec_->Tick({tick_, now_});
      ASSERT_TRUE(r.ok()) << r.status();
      for (const absl::Status& e : r->errors) errors_.push_back(e);
      const planner::Plan& p = exec_->plan();
      for (const Decision& d : r->decisions) {
        decisions_.push_back(d);
        if (d.action != DecisionAction::kDispatch || d.step < 0) continue;
        if (d.happening != Happening::kStart) continue;
        const planner::Step& s = p.steps[d.step];
        if (s.kind != planner::StepKind::kAction || exec_->role(s.end) != TimepointRole::kContingent) {
          continue;
        }
        const planner::GroundAction& a = p.task->actions[s.action];
        running_.emplace(d.at + duration_(d.step, a.min_duration, a.max_duration), d.step);
      }
    }
  }
  Executive& exec() { return *exec_; }
  const std::vector<absl::Status>& errors() const { return errors_; }
  const std::vector<Decision>& decisions() const { return decisions_; }
  stn::Time StartTime(StepId s) const {
    const planner::Plan& p = exec_->plan();
    return p.stn.IsExecuted(p.steps[s].start) ? p.stn.lb(p.steps[s].start) : -1;
  }
  stn::Time EndTime(StepId s) const {
    const planner::Plan& p = exec_->plan();
    return p.stn.IsExecuted(p.steps[s].end) ? p.stn.lb(p.steps[s].end) : -1;
  }

 private:
  std::function<stn::Time(StepId, stn::Time, stn::Time)> duration_;
  stn::Time period_;
  stn::Time now_ = 0;
  int64_t tick_ = 0;
  std::unique_ptr<Executive> exec_;
  std::multimap<stn::Time, StepId> running_;
  std::vector<absl::Status> errors_;
  std::vector<Decision> decisions_;
};

stn::Time Longest(StepId, stn::Time, stn::Time hi) { return hi; }

TEST(DynamicControl, DeferredReturnLeavesRoomForTheLongestTransit) {
  ReturnPlan r = MakeReturnPlan();
  TrueDurations m(r.plan, "paper", {}, Longest);
  m.RunUntil(300);
  EXPECT_TRUE(m.errors().empty()) << m.errors().front();
  // Latest start: the deadline minus the worst transit, minus the one-tick observation delay
  // and the goal step's epsilon: 200 - 66 - 1 = 133 (the STN alone says 200 - 54 = 146).
  EXPECT_EQ(m.StartTime(r.go_home), 133);
  EXPECT_LE(m.EndTime(r.go_home), 200);
  EXPECT_EQ(m.exec().plan().goals[r.home].status, planner::GoalStatus::kAchieved);
  EXPECT_TRUE(m.exec().Done());
  bool said_why = false;
  for (const Decision& d : m.decisions()) {
    if (d.step == r.go_home && d.action == DecisionAction::kWait) {
      EXPECT_EQ(d.latest, 133);
      said_why = said_why || d.explanation.find("longest contingent durations") != std::string::npos;
    }
  }
  EXPECT_TRUE(said_why);
}

TEST(DynamicControl, WithoutItTheSlowTransitMissesTheDeadline) {
  // Today's model: the latest start assumes the shortest transit, and a long one ends past
  // the deadline, where the plan cannot take it.
  ReturnPlan r = MakeReturnPlan();
  ExecutiveOptions options;
  options.dynamic_control = false;
  TrueDurations m(r.plan, "paper", options, Longest);
  m.RunUntil(300);
  EXPECT_EQ(m.StartTime(r.go_home), 146);
  EXPECT_FALSE(m.errors().empty());
  EXPECT_NE(m.exec().plan().goals[r.home].status, planner::GoalStatus::kAchieved);
}

TEST(DynamicControl, EveryDurationWithinTheBoundsIsAbsorbed) {
  for (const char* policy : {"paper", "cached", "temporal", "proactive", "deferred"}) {
    for (uint64_t seed = 1; seed <= 30; ++seed) {
      std::mt19937_64 rng(seed);
      ReturnPlan r = MakeReturnPlan();
      TrueDurations m(r.plan, policy, {}, [&](StepId, stn::Time lo, stn::Time hi) {
        return std::uniform_int_distribution<stn::Time>(lo, hi)(rng);
      });
      m.RunUntil(300);
      EXPECT_TRUE(m.errors().empty()) << policy << " seed " << seed << ": " << m.errors().front();
      EXPECT_EQ(m.exec().plan().goals[r.home].status, planner::GoalStatus::kAchieved)
          << policy << " seed " << seed;
      EXPECT_TRUE(m.exec().Done()) << policy << " seed " << seed;
    }
  }
}

TEST(DynamicControl, ProactiveGoesAsEarlyAsTheStrategyAllows) {
  ReturnPlan r = MakeReturnPlan();
  TrueDurations m(r.plan, "proactive", {}, Longest);
  m.RunUntil(300);
  EXPECT_EQ(m.StartTime(r.sample), 0);
  EXPECT_EQ(m.StartTime(r.go_home), 21);  // after the sample and its separation
  EXPECT_TRUE(m.errors().empty());
}

TEST(DynamicControl, AStepThatMustNotRunAheadOfAContingentEndWaitsForIt) {
  // A transit (10..30, contingent) and a photo that must start no more than 5 before the
  // transit ends (end - photo <= 5) and not before the transit starts: the photo cannot be
  // scheduled in advance (the end is not known), so it waits for the end, or until
  // start + 25 (from then on, any end is at most 5 later).
  sim::PlanBuilder b({{"at", {"auv", "a"}}}, 1000);
  const auto at_a = b.Fact("at", {"auv", "a"});
  const auto shot = b.Fact("photographed", {"a"});
  const StepId go = *b.Action("go", {"auv", "a", "b"}, 10, 30);
  ASSERT_TRUE(b.Link(b.initial(), Happening::kEnd, at_a, go, ConditionKind::kAtStart).ok());
  const StepId photo = *b.Action("photo", {"auv", "a"}, 1, 1);
  ASSERT_TRUE(b.Link(b.initial(), Happening::kEnd, at_a, photo, ConditionKind::kAtStart).ok());
  ASSERT_TRUE(b.Order(b.StartOf(go), b.StartOf(photo), 0, "photo after leaving").ok());
  ASSERT_TRUE(b.mutable_plan()
                  .stn.AddConstraint(b.StartOf(photo), b.EndOf(go), -stn::kInfinity, 5,
                                     "photo at most 5 before arriving")
                  .ok());
  const planner::GoalId g = *b.Goal("photo-a", shot, Policy::kEarliestStart, {});
  ASSERT_TRUE(b.Link(photo, Happening::kEnd, shot, b.plan().goals[g].step, ConditionKind::kGoal).ok());
  const planner::Plan plan = WithContingent(b.Build(), "go");
  for (const stn::Time transit : {12, 30}) {
    // Proactive: both go as early as the strategy lets them.
    TrueDurations m(plan, "proactive", {}, [&](StepId s, stn::Time, stn::Time) {
      return s == go ? transit : 1;
    });
    m.RunUntil(100);
    EXPECT_TRUE(m.errors().empty()) << transit;
    // Without the wait it would go at 0 (its STN earliest: 10 - 5 = 5 at most from the
    // shortest transit... proactive at once) and a long transit would break the constraint.
    const stn::Time photo_at = m.StartTime(photo);
    EXPECT_GE(photo_at, m.EndTime(go) - 5) << transit;
    EXPECT_LE(photo_at, 25 + 1) << transit;  // the wait ends at start + 25 at the latest
    bool waited = false;
    for (const Decision& d : m.decisions()) {
      if (d.step == photo && d.action == DecisionAction::kWait && d.waits_for_step == go) {
        waited = true;
        EXPECT_THAT(d.explanation, HasSubstr("wait for the end of (go auv a b)"));
      }
    }
    std::string seen;
    for (const Decision& d : m.decisions()) {
      if (d.step == photo || d.step == go) seen += d.explanation + "\n";
    }
    EXPECT_TRUE(waited) << transit << "\n" << seen << m.exec().limits().problem();
  }
}

struct Tallies {
  int64_t compared = 0, controllable = 0, uncontrollable = 0, checks = 0, goals_added = 0;
  int64_t reused = 0, rerun = 0;  // back-propagations of a's checks
};

// The same chain missions (three policies, twelve duration draws: within the bounds, or for one
// step in ten up to three times its longest, when the plan stops being controllable and the
// executive falls back on the STN's bounds) dispatched with options `a` and `b`: the same
// decisions, tick by tick, with the same windows, waits and explanations, and the same DC
// checks. `same_limits`: the limits themselves are compared too (every 7 ticks). `add_goal`: a
// goal arrives halfway (a new plan version, the same for both).
void ExpectSameDispatch(ExecutiveOptions a_options, ExecutiveOptions b_options, bool same_limits,
                        bool add_goal, Tallies* tally) {
  for (const char* policy : {"proactive", "deferred", "temporal"}) {
    for (uint64_t seed = 1; seed <= 12; ++seed) {
      sim::ChainSpec spec = sim::ScaledSpec(40);
      spec.contingent_spread = 0.2;
      spec.horizon = 190;  // the round trip's worst case (156) and a little: late ends matter
      absl::StatusOr<sim::ChainPlan> chain = sim::BuildChainPlan(spec);
      ASSERT_TRUE(chain.ok()) << chain.status();
      const auto duration = [seed](StepId step, stn::Time lo, stn::Time hi) {
        std::mt19937_64 rng(seed * 1000003 + static_cast<uint64_t>(step));
        const stn::Time past = rng() % 10 == 0 ? 2 * hi : 0;
        return std::uniform_int_distribution<stn::Time>(lo, hi + past)(rng);
      };
      TrueDurations a(chain->plan, policy, a_options, duration);
      TrueDurations b(chain->plan, policy, b_options, duration);
      const stn::Time end = 2 * spec.horizon;
      bool added = !add_goal;
      for (stn::Time t = 0; t <= end; t += 7) {
        if (!added && t >= spec.horizon / 2) {
          added = true;
          std::mt19937_64 rng(seed);
          absl::StatusOr<planner::Plan> next = AddRandomGoal(b.exec().plan(), rng, 0);
          if (next.ok()) {
            ASSERT_TRUE(a.exec().ReplacePlan(*next).ok());
            ASSERT_TRUE(b.exec().ReplacePlan(*std::move(next)).ok());
            ++tally->goals_added;
          }
        }
        a.RunUntil(t);
        b.RunUntil(t);
        ASSERT_EQ(a.decisions().size(), b.decisions().size()) << policy << " " << seed;
        EXPECT_EQ(a.exec().limits().problem(), b.exec().limits().problem());
        (a.exec().limits().problem().empty() ? tally->controllable : tally->uncontrollable) += 1;
        if (same_limits) {
          SCOPED_TRACE(::testing::Message() << policy << " seed " << seed << " at " << t);
          const DispatchLimits::State x = a.exec().limits().ExportState();
          const DispatchLimits::State y = b.exec().limits().ExportState();
          EXPECT_EQ(x.controllable, y.controllable);
          EXPECT_EQ(x.earliest, y.earliest);
          EXPECT_EQ(x.latest, y.latest);
          EXPECT_EQ(x.waits, y.waits);
        }
      }
      for (size_t i = 0; i < b.decisions().size(); ++i) {
        const Decision& x = a.decisions()[i];
        const Decision& y = b.decisions()[i];
        SCOPED_TRACE(::testing::Message() << policy << " seed " << seed << " decision " << i);
        EXPECT_EQ(x.tick, y.tick);
        EXPECT_EQ(x.timepoint, y.timepoint);
        EXPECT_EQ(x.action, y.action);
        EXPECT_EQ(x.reason, y.reason);
        EXPECT_EQ(x.at, y.at);
        EXPECT_EQ(x.latest, y.latest);
        EXPECT_EQ(x.waits_for_step, y.waits_for_step);
        EXPECT_EQ(x.wait_until, y.wait_until);
        EXPECT_EQ(x.explanation, y.explanation);
        ++tally->compared;
      }
      EXPECT_EQ(a.errors().size(), b.errors().size());
      EXPECT_EQ(a.exec().limits().checks(), b.exec().limits().checks());
      tally->checks += a.exec().limits().checks();
      tally->reused += a.exec().limits().reused_backprops();
      tally->rerun += a.exec().limits().rerun_backprops();
    }
  }
  std::printf("decisions compared %lld, DC checks %lld, rounds controllable %lld, not %lld, "
              "goals added %lld, back-propagations taken %lld, run %lld\n",
              static_cast<long long>(tally->compared), static_cast<long long>(tally->checks),
              static_cast<long long>(tally->controllable),
              static_cast<long long>(tally->uncontrollable),
              static_cast<long long>(tally->goals_added), static_cast<long long>(tally->reused),
              static_cast<long long>(tally->rerun));
  EXPECT_GT(tally->compared, 1500);
  EXPECT_GT(tally->checks, 300);
  EXPECT_GT(tally->controllable, 500);
  EXPECT_GT(tally->uncontrollable, 100);
}

// The limits' DC check folds the executed past into the origin (stn::DcOptions::fold_executed):
// the same decisions as with the whole plan checked every time.
TEST(DynamicControl, FoldingTheExecutedPastChangesNoDecision) {
  ExecutiveOptions options;
  options.observation_delay = 1;
  options.fold_executed = true;
  ExecutiveOptions whole = options;
  whole.fold_executed = false;
  Tallies tally;
  ExpectSameDispatch(options, whole, /*same_limits=*/false, /*add_goal=*/false, &tally);
}

// The limits' DC check is incremental (stn::DcMemo): after an execution, a clock step or a goal
// arrival it re-runs only the back-propagations the change reaches, and the limits, decisions
// and explanations are those of a full check every time. Most back-propagations are taken.
TEST(DynamicControl, TheIncrementalCheckChangesNoLimitNorDecision) {
  ExecutiveOptions options;
  options.observation_delay = 1;
  options.incremental_dc = true;
  ExecutiveOptions full = options;
  full.incremental_dc = false;
  Tallies tally;
  ExpectSameDispatch(options, full, /*same_limits=*/true, /*add_goal=*/true, &tally);
  EXPECT_GT(tally.goals_added, 20);
  EXPECT_GT(tally.reused, 2 * tally.rerun);
}

}  // namespace
}  // namespace sextant::executive::testing
