#include "tests/executive/random_plans.h"

#include <string>

#include "absl/strings/str_cat.h"
#include "gtest/gtest.h"

namespace sextant::executive::testing {
namespace {

using planner::ConditionKind;
using planner::Happening;
using planner::Policy;
using planner::StepId;

int Uniform(std::mt19937_64& rng, int lo, int hi) {
  return std::uniform_int_distribution<int>(lo, hi)(rng);
}

Policy RandomPolicy(std::mt19937_64& rng) {
  switch (Uniform(rng, 0, 2)) {
    case 0:
      return Policy::kEarliestStart;
    case 1:
      return Policy::kLatestStart;
    default:
      return Policy::kNone;
  }
}

}  // namespace

planner::Plan RandomPlan(std::mt19937_64& rng, const RandomPlanShape& shape) {
  const int n = Uniform(rng, shape.min_actions, shape.max_actions);
  std::vector<std::pair<stn::Time, stn::Time>> durations;
  stn::Time horizon = 10;
  for (int i = 0; i < n; ++i) {
    const stn::Time lo = Uniform(rng, 1, 8);
    const stn::Time hi = Uniform(rng, 0, 2) == 0 ? lo + Uniform(rng, 1, 5) : lo;
    durations.emplace_back(lo, hi);
    horizon += hi;
  }
  sim::PlanBuilder b({{"ready", {}}}, horizon);
  std::vector<StepId> steps = {b.initial()};
  for (int i = 0; i < n; ++i) {
    auto s = b.Action("act", {absl::StrCat("a", i)}, durations[i].first, durations[i].second);
    EXPECT_TRUE(s.ok()) << s.status();
    const int links = Uniform(rng, 1, 3);
    for (int k = 0; k < links; ++k) {
      const StepId producer = steps[Uniform(rng, 0, static_cast<int>(steps.size()) - 1)];
      const Happening at = producer != b.initial() && Uniform(rng, 0, 3) == 0 ? Happening::kStart
                                                                             : Happening::kEnd;
      const ConditionKind cond =
          Uniform(rng, 0, 4) == 0 ? ConditionKind::kAtEnd : ConditionKind::kAtStart;
      const auto fact = b.Fact("p", {absl::StrCat("s", producer), absl::StrCat("s", *s)});
      EXPECT_TRUE(b.Link(producer, at, fact, *s, cond).ok());
    }
    if (steps.size() > 2 && Uniform(rng, 0, 3) == 0) {
      const StepId before = steps[Uniform(rng, 1, static_cast<int>(steps.size()) - 1)];
      EXPECT_TRUE(b.Order(b.EndOf(before), b.StartOf(*s), 0, "random ordering").ok());
    }
    steps.push_back(*s);
  }
  const int goals = Uniform(rng, 1, shape.max_goals);
  for (int g = 0; g < goals; ++g) {
    const StepId producer = steps[Uniform(rng, 1, static_cast<int>(steps.size()) - 1)];
    const auto fact = b.Fact("done", {absl::StrCat("s", producer)});
    planner::TimeWindow w;
    if (Uniform(rng, 0, 2) == 0) w.earliest = Uniform(rng, 0, static_cast<int>(horizon / 2));
    if (Uniform(rng, 0, 2) == 0) w.latest = horizon + Uniform(rng, 0, 20);
    auto goal = b.Goal(absl::StrCat("g", g), fact, RandomPolicy(rng), w);
    if (!goal.ok()) goal = b.Goal(absl::StrCat("g", g), fact, RandomPolicy(rng), {});
    EXPECT_TRUE(goal.ok()) << goal.status();
    EXPECT_TRUE(b.Link(producer, Happening::kEnd, fact, b.plan().goals[*goal].step,
                       ConditionKind::kGoal)
                    .ok());
  }
  return b.Build();
}

absl::StatusOr<planner::Plan> AddRandomGoal(const planner::Plan& current, std::mt19937_64& rng,
                                            int serial) {
  sim::PlanBuilder b(current);
  std::vector<const planner::CausalLink*> candidates;
  for (const planner::CausalLink& l : current.links) {
    if (l.active && current.steps[l.producer].kind == planner::StepKind::kAction) {
      candidates.push_back(&l);
    }
  }
  if (candidates.empty()) return absl::NotFoundError("no action produces anything");
  const planner::CausalLink& l = *candidates[Uniform(rng, 0, static_cast<int>(candidates.size()) - 1)];
  auto goal = b.Goal(absl::StrCat("arrival", serial), l.fact, RandomPolicy(rng), {});
  if (!goal.ok()) return goal.status();
  if (auto s = b.Link(l.producer, l.produced_at, l.fact, b.plan().goals[*goal].step,
                      ConditionKind::kGoal);
      !s.ok()) {
    return s;
  }
  return b.Build();
}

}  // namespace sextant::executive::testing
