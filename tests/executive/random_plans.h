#ifndef SEXTANT_TESTS_EXECUTIVE_RANDOM_PLANS_H_
#define SEXTANT_TESTS_EXECUTIVE_RANDOM_PLANS_H_

// Random plans for differential tests: random DAG-shaped causal graphs (each action consumes
// facts produced by earlier steps), random durations (some flexible), random orderings, random
// goals with random policies and windows. Always consistent: the horizon is the sum of the
// longest durations. Deterministic for a given rng state.

#include <random>

#include "absl/status/statusor.h"
#include "executive/sim/plan_builder.h"

namespace sextant::executive::testing {

struct RandomPlanShape {
  int min_actions = 3;
  int max_actions = 30;
  int max_goals = 5;
};

planner::Plan RandomPlan(std::mt19937_64& rng, const RandomPlanShape& shape = {});

// A new version of `current` with one more goal (random policy) that consumes the fact of a
// random existing causal link, from that link's producer. Stands for a goal arrival: the test
// builds the new version itself, as the replanner would.
absl::StatusOr<planner::Plan> AddRandomGoal(const planner::Plan& current, std::mt19937_64& rng,
                                            int serial);

}  // namespace sextant::executive::testing

#endif  // SEXTANT_TESTS_EXECUTIVE_RANDOM_PLANS_H_
