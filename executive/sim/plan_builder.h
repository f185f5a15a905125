#ifndef SEXTANT_EXECUTIVE_SIM_PLAN_BUILDER_H_
#define SEXTANT_EXECUTIVE_SIM_PLAN_BUILDER_H_

// Builds a planner::Plan by hand, step by step, with its Task and STN: what the simulator,
// the tests and the benchmarks use to make AUV-shaped plans without the planner. Every STN
// constraint it adds says what it is for, so refusals explain themselves.
//
// Conventions (those of plan.h): step 0 is the initial state, a happening at the origin; an
// action step has a start and an end timepoint and a duration constraint; a goal step consumes
// its goal's fact over [start, end] with its window on the origin; a causal link adds
// "consumer's condition time >= producer's happening time".

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "absl/container/flat_hash_map.h"
#include "absl/status/statusor.h"
#include "planner/plan.h"

namespace sextant::executive::sim {

using planner::ConditionKind;
using planner::FactId;
using planner::GoalId;
using planner::Happening;
using planner::Plan;
using planner::Policy;
using planner::StepId;
using stn::Time;
using stn::TimepointId;

class PlanBuilder {
 public:
  // A new plan whose initial step (step 0) produces `init`. Every action must end by `horizon`.
  PlanBuilder(std::vector<std::pair<std::string, std::vector<std::string>>> init_facts,
              Time horizon);
  // Continues an existing plan (a new version: the version is bumped by Build()). The plan's task
  // is copied so that new actions can be added.
  explicit PlanBuilder(const Plan& base);

  FactId Fact(std::string_view predicate, std::vector<std::string> args);

  // An action step with duration in [min_duration, max_duration]; ends by the horizon.
  absl::StatusOr<StepId> Action(std::string_view schema, std::vector<std::string> args,
                                Time min_duration, Time max_duration);
  // A goal and its goal step: `fact` must hold over the goal step, which lies in `window`.
  absl::StatusOr<GoalId> Goal(std::string_view name, FactId fact, Policy policy,
                              planner::TimeWindow window, int32_t priority = 0);
  // A causal link; adds the STN constraint that orders producer's happening before the
  // consumer's condition (at start / over all: the consumer's start; at end: its end).
  absl::Status Link(StepId producer, Happening produced_at, FactId fact, StepId consumer,
                    ConditionKind condition);
  // An ordering beyond causal links: t(after) - t(before) >= separation.
  absl::Status Order(TimepointId before, TimepointId after, Time separation,
                     std::string_view reason);

  // Whether Action() puts "starts after the origin" and "ends by the horizon" on every action
  // (default). Chain-shaped plans, where every action follows the initial step and precedes a
  // last one, can switch it off and put one Deadline on the last: the same bounds, without the
  // STN re-propagating through the whole chain for every action added.
  void set_horizon_per_action(bool on) { horizon_per_action_ = on; }
  // t <= latest (from the origin).
  absl::Status Deadline(TimepointId t, Time latest, std::string_view label);

  const Plan& plan() const { return plan_; }
  Plan& mutable_plan() { return plan_; }
  StepId initial() const { return 0; }
  TimepointId StartOf(StepId s) const { return plan_.steps[s].start; }
  TimepointId EndOf(StepId s) const { return plan_.steps[s].end; }
  Time horizon() const { return horizon_; }

  // The plan, with the task frozen into it.
  Plan Build();

 private:
  std::shared_ptr<planner::Task> task_;
  absl::flat_hash_map<std::string, FactId> fact_index_;  // FactToString -> id (lookups only)
  Plan plan_;
  Time horizon_ = stn::kInfinity;
  bool horizon_per_action_ = true;
};

}  // namespace sextant::executive::sim

#endif  // SEXTANT_EXECUTIVE_SIM_PLAN_BUILDER_H_
