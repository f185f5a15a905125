#ifndef SEXTANT_EXECUTIVE_SIM_AUV_PLANS_H_
#define SEXTANT_EXECUTIVE_SIM_AUV_PLANS_H_

// AUV-shaped plans, built by hand (no planner): the vehicle goes out along a chain of
// locations, samples vents on the way, and comes back to the ship, as in the design brief's
// experiment model (Ship, Waypoint1..10, Vent1 at Waypoint8, Vent2 at Waypoint10). Used by the
// mission simulator and the benchmarks; scaled by the number of waypoints.

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "executive/sim/plan_builder.h"

namespace sextant::executive::sim {

struct VentGoal {
  int32_t waypoint = 10;  // 1-based index along the chain
  Policy policy = Policy::kEarliestStart;
};

struct ChainSpec {
  int32_t num_waypoints = 10;
  Time ship_leg = 15;      // Ship <-> Waypoint1
  Time leg = 2;            // neighbouring waypoints
  Time survey = 10;        // sample duration
  Time survey_slack = 0;   // sample may last up to survey + slack (a controllable end)
  double noise = 0;        // every duration d becomes [d, d + ceil(noise * d)]
  // > 0: every action is contingent (nature picks its duration) in [d (1 - F), d (1 + F)],
  // rounded outwards to whole ticks, F = contingent_spread (noise and survey_slack then unused).
  double contingent_spread = 0;
  Time horizon = 200;      // actions end by it; the final goal (at ship) starts at or after it
  Policy final_policy = Policy::kLatestStart;
  std::vector<VentGoal> vents = {VentGoal{10, Policy::kEarliestStart}};
};

// The experiment model of the design brief with one sample goal at Waypoint10 (Vent2).
ChainSpec ExperimentSpec();
// A chain with about `num_steps` steps: waypoints = (num_steps - 4) / 2, one vent goal at the
// far end and one in the middle, horizon large enough for the whole round trip.
ChainSpec ScaledSpec(int32_t num_steps);

struct ChainPlan {
  Plan plan;
  std::vector<StepId> outbound;  // go steps, ship -> far end
  std::vector<StepId> inbound;   // go steps, far end -> ship
  std::vector<StepId> samples;   // one per vent goal, in waypoint order
  std::vector<GoalId> vent_goals;
  GoalId final_goal = -1;
  // The duration each action was built from (by ActionId), before any widening: the
  // simulated vehicle's nominal.
  std::vector<Time> nominal_durations;
};

// "ship", "wp1" .. "wpN".
std::string WaypointName(int32_t index);

absl::StatusOr<ChainPlan> BuildChainPlan(const ChainSpec& spec);

}  // namespace sextant::executive::sim

#endif  // SEXTANT_EXECUTIVE_SIM_AUV_PLANS_H_
