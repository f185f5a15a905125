#ifndef SEXTANT_SERVER_PLAN_REVISER_H_
#define SEXTANT_SERVER_PLAN_REVISER_H_

// What the mission layer needs of the replanner (planner/replan, issue 5): a new plan version
// built on the current one (which holds every execution so far), or a refusal with its reason.
// Revisions are computed on copies, so a refusal or a dry run changes nothing; the mission
// installs a revision only when it is accepted and not a dry run.

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "planner/plan.h"

namespace sextant::server {

struct GoalSpec {
  std::string name;
  std::string literal;  // as the client wrote it: "(sampled vent1)"
  planner::FactId fact = -1;
  bool positive = true;
  planner::TimeWindow window;
  planner::Policy policy = planner::Policy::kNone;
  int32_t priority = 0;
};

struct PlanRevision {
  planner::Plan plan;          // version newer than the current one
  planner::GoalId goal = -1;   // the goal added or changed
  std::string summary;         // what changed, in words ("sample vent1: 3 steps after 13:00")
};

class PlanReviser {
 public:
  virtual ~PlanReviser() = default;
  // FAILED_PRECONDITION with the reason when the goal cannot be admitted.
  virtual absl::StatusOr<PlanRevision> AddGoal(const planner::Plan& current, const GoalSpec& goal,
                                               stn::Time now) = 0;
  virtual absl::StatusOr<PlanRevision> ChangeGoal(const planner::Plan& current,
                                                  planner::GoalId goal, const GoalSpec& spec,
                                                  stn::Time now) = 0;
  virtual absl::StatusOr<PlanRevision> CancelGoal(const planner::Plan& current,
                                                  planner::GoalId goal, stn::Time now) = 0;
};

// The replanner of planner/replan behind this interface, or null when this build has none.
std::shared_ptr<PlanReviser> MakeDefaultPlanReviser();

}  // namespace sextant::server

#endif  // SEXTANT_SERVER_PLAN_REVISER_H_
