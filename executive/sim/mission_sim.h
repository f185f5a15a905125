#ifndef SEXTANT_EXECUTIVE_SIM_MISSION_SIM_H_
#define SEXTANT_EXECUTIVE_SIM_MISSION_SIM_H_

// The mission simulator: runs missions of a simulated vehicle under the executive, for each
// policy search, and reports what the paper cares about (goals achieved, refused or dropped,
// makespan, time in transit) and the per-tick evaluation time of Algorithm 1.
//
// The vehicle: a dispatched action runs for its duration; with noise, the plan's actions have a
// duration range [d, d + noise * d] and the vehicle draws the actual duration in it (every end
// is then observed, EndControl::kAllContingent); without noise ends come after exactly d.
//
// New goals during a mission go through a GoalInserter: the replanner's job (plan + goal ->
// new plan version). Without one, arriving goals cannot be inserted and are counted as
// not inserted; the missions then run their pre-built plans.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "executive/executive.h"
#include "executive/sim/auv_plans.h"

namespace sextant::executive::sim {

struct GoalRequest {
  std::string name;
  std::string predicate;
  std::vector<std::string> args;
  Policy policy = Policy::kEarliestStart;
  planner::TimeWindow window;
};

// The replanner's interface: a new version of `current` (which holds every execution so far)
// that also achieves `goal`, or an error when the goal cannot be admitted (then refused).
using GoalInserter =
    std::function<absl::StatusOr<Plan>(const Plan& current, const GoalRequest& goal, Time now)>;

struct SimOptions {
  int32_t missions = 500;
  Time tick_period = 1;
  uint64_t seed = 1;
  double noise = 0;             // fraction of each duration the vehicle may overrun
  ChainSpec chain = ExperimentSpec();
  int32_t random_goals = 1;     // goals arriving per mission, at random ticks
  int32_t goal_waypoint = 8;    // where they ask to sample (Vent1); 0: a random waypoint
  bool explain = true;          // decisions carry explanations (part of the timed work)
  // When set, every mission runs this plan (e.g. the planner's plan for a PDDL mission) instead
  // of a hand-built chain; chain.horizon is still the mission length and noise is not applied.
  std::shared_ptr<const Plan> base_plan;
  std::string location_prefix = "wp";  // arriving goals sample "<prefix><waypoint>"
  // STN ticks per mission time unit (a PDDL task's resolution). tick_period and chain.horizon
  // are in STN ticks; the summary reports makespan and transit in mission time units.
  Time resolution = 1;
};

struct MissionResult {
  int32_t goals_total = 0;
  int32_t goals_achieved = 0;
  int32_t goals_refused = 0;       // the inserter said no
  int32_t goals_not_inserted = 0;  // no inserter available
  int32_t goals_dropped = 0;       // admitted but not achieved by the end
  Time makespan = 0;               // time of the last action end
  Time transit = 0;                // time spent in go actions
  int64_t ticks = 0;
  int64_t dispatches = 0;
  int64_t errors = 0;              // executive errors (observations or dispatches refused)
  std::vector<double> tick_us;     // evaluation time of each tick (Executive::Tick), µs
};

struct PolicySummary {
  std::string policy;
  int32_t missions = 0;
  double goals_achieved = 0;  // totals over the missions
  double goals_total = 0;
  double goals_refused = 0;
  double goals_not_inserted = 0;
  double goals_dropped = 0;
  double mean_makespan = 0;
  double mean_transit = 0;
  int64_t errors = 0;
  int64_t ticks = 0;
  double p50_us = 0, p90_us = 0, p99_us = 0, max_us = 0;
  Time resolution = 1;     // makespan and transit above are already divided by it
  double under_200us = 0;  // fraction of ticks under 0.2 ms (the paper's figure: 90%)
};

// One mission under one policy. `mission` seeds the random arrivals and durations: the same
// (options, mission) gives the same mission for every policy.
absl::StatusOr<MissionResult> RunMission(const SimOptions& options, std::string_view policy,
                                         int32_t mission, const GoalInserter& inserter);

// options.missions missions under each policy.
absl::StatusOr<std::vector<PolicySummary>> RunSimulation(const SimOptions& options,
                                                         const std::vector<std::string>& policies,
                                                         const GoalInserter& inserter);

std::string FormatSummary(const std::vector<PolicySummary>& summaries);

}  // namespace sextant::executive::sim

#endif  // SEXTANT_EXECUTIVE_SIM_MISSION_SIM_H_
