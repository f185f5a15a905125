#include "server/plan_reviser.h"

#include <utility>

#include "absl/strings/str_cat.h"
#include "planner/replan/mission.h"

namespace sextant::server {
namespace {

namespace replan = planner::replan;

// The mission editor of planner/replan on a copy of the executive's plan (executions and now
// included): a committed edit is the new version; a refusal is FAILED_PRECONDITION with the
// editor's reason. Nothing of the copy survives a refusal.
class ReplanReviser final : public PlanReviser {
 public:
  absl::StatusOr<PlanRevision> AddGoal(const planner::Plan& current, const GoalSpec& goal,
                                       stn::Time now) override {
    replan::Mission editor(current);
    if (absl::Status st = Catch(editor, now); !st.ok()) return st;
    replan::GoalSpec spec;
    spec.name = goal.name;
    spec.literal = goal.literal;
    spec.window = goal.window;
    spec.policy = goal.policy;
    spec.priority = goal.priority;
    absl::StatusOr<replan::EditResult> r = editor.AddGoal(spec);
    return Finish(editor, std::move(r));
  }

  absl::StatusOr<PlanRevision> ChangeGoal(const planner::Plan& current, planner::GoalId goal,
                                          const GoalSpec& spec, stn::Time now) override {
    replan::Mission editor(current);
    if (absl::Status st = Catch(editor, now); !st.ok()) return st;
    return Finish(editor, editor.ChangeGoal(goal, spec.window, spec.policy, spec.priority));
  }

  absl::StatusOr<PlanRevision> CancelGoal(const planner::Plan& current, planner::GoalId goal,
                                          stn::Time now) override {
    replan::Mission editor(current);
    if (absl::Status st = Catch(editor, now); !st.ok()) return st;
    return Finish(editor, editor.CancelGoal(goal));
  }

 private:
  // The editor's now follows the mission's (the STN's now is that of the last tick).
  static absl::Status Catch(replan::Mission& editor, stn::Time now) {
    if (now <= editor.now()) return absl::OkStatus();
    absl::StatusOr<replan::EditResult> r = editor.AdvanceTime(now);
    return r.ok() ? absl::OkStatus() : r.status();
  }

  static absl::StatusOr<PlanRevision> Finish(replan::Mission& editor,
                                             absl::StatusOr<replan::EditResult> r) {
    if (!r.ok()) return r.status();
    if (r->outcome == replan::EditOutcome::kRefused) {
      return absl::FailedPreconditionError(absl::StrCat("refused: ", r->reason));
    }
    PlanRevision revision;
    revision.goal = r->goal;
    revision.summary = absl::StrCat(replan::EditOutcomeName(r->outcome), " by ",
                                    replan::MethodName(r->method), ", +",
                                    r->changes.steps_added.size(), " steps, -",
                                    r->changes.steps_removed.size(), " steps");
    if (!r->dropped.empty()) {
      absl::StrAppend(&revision.summary, ", dropped goals");
      for (planner::GoalId g : r->dropped) absl::StrAppend(&revision.summary, " ", g);
    }
    revision.plan = editor.plan();
    return revision;
  }
};

}  // namespace

std::shared_ptr<PlanReviser> MakeDefaultPlanReviser() { return std::make_shared<ReplanReviser>(); }

}  // namespace sextant::server
