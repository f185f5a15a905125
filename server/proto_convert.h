#ifndef SEXTANT_SERVER_PROTO_CONVERT_H_
#define SEXTANT_SERVER_PROTO_CONVERT_H_

// Translation between the core types (planner, executive) and sextant.v1 messages. Only the
// server's .cc files include this; the generated types are forward-declared.

#include <string_view>
#include <vector>

#include "absl/status/status.h"
#include "google/protobuf/repeated_ptr_field.h"
#include "executive/executive.h"
#include "planner/plan.h"
#include "planner/time_text.h"
#include "server/time_codec.h"

namespace sextant::v1 {
enum Policy : int;
class CausalLinkInfo;
class ChangeGoalRequest;
class DispatchDecision;
class GoalInfo;
class Observation;
class PlanInfo;
class PolicyInfo;
class ResourceInfo;
class StepInfo;
class TimeWindow;
}  // namespace sextant::v1

namespace sextant::server {

planner::Policy FromProto(v1::Policy policy);
v1::Policy ToProto(planner::Policy policy);

// A request window: latest absent means unbounded, bounds rounded inwards to the resolution;
// INVALID_ARGUMENT naming `field`.earliest / .latest / .min_duration when a value is negative
// or malformed, or earliest is after latest (both printed by `text`: clock times on a mission
// with a start clock time, as every other message of the mission).
absl::Status FromProto(const TimeCodec& codec, const planner::TimeText& text,
                       const v1::TimeWindow& window, std::string_view field,
                       planner::TimeWindow* out);

// A ChangeGoalRequest applied to a goal's window, policy and priority (in: as the goal has
// them now; out: as the change sets them): the fields its update_mask names, or without a
// mask the window and priority replaced and the policy unless UNSPECIFIED. INVALID_ARGUMENT
// naming the field (window.latest, update_mask.paths[1], ...).
absl::Status ApplyGoalChange(const TimeCodec& codec, const planner::TimeText& text,
                             const v1::ChangeGoalRequest& request, planner::TimeWindow* window,
                             planner::Policy* policy, int32_t* priority);

void ToProto(const TimeCodec& codec, const planner::Task& task, const planner::Goal& goal,
             v1::GoalInfo* out);
void ToProto(const TimeCodec& codec, const planner::Plan& plan, const planner::Step& step,
             v1::StepInfo* out);
void ToProto(const planner::Plan& plan, const executive::PolicyDecision& policy,
             const std::vector<planner::StepId>& path, v1::PolicyInfo* out);
void ToProto(const planner::Plan& plan, const planner::CausalLink& link, v1::CausalLinkInfo* out);
void ToProto(const TimeCodec& codec, const planner::Plan& plan,
             const executive::Decision& decision, v1::DispatchDecision* out);
void ToProto(const TimeCodec& codec, const executive::Observation& observation,
             v1::Observation* out);

// The plan's resources from `now` on (planner/replan/levels.h), one per numeric fluent, added
// to `out` (PlanInfo.resources, AddGoalResponse.resources, ...); nothing without numbers.
void AddResources(const TimeCodec& codec, const planner::Plan& plan, stn::Time now,
                  google::protobuf::RepeatedPtrField<v1::ResourceInfo>* out);
// StepInfo.resource_changes of every action step in `out` (one pass over the plan).
void AddResourceChanges(const planner::Plan& plan, stn::Time now, v1::PlanInfo* out);

}  // namespace sextant::server

#endif  // SEXTANT_SERVER_PROTO_CONVERT_H_
