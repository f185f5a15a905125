#include "planner/replan/plan_editor.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <utility>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "planner/pddl/names.h"
#include "planner/plan/ipc_plan.h"
#include "planner/plan/numeric_check.h"
#include "planner/plan/validator.h"
#include "planner/pop/plan_builder.h"
#include "planner/replan/late_goals.h"
#include "planner/resources.h"
#include "planner/uncertainty.h"

namespace sextant::planner::replan {
namespace {

double Since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Every action step not yet started and every open goal's step: what replanning may redo.
std::vector<StepId> UnexecutedRest(const Plan& plan) {
  std::vector<StepId> out;
  for (const Step& s : plan.steps) {
    if (!s.active || plan.stn.IsExecuted(s.start)) continue;
    if (s.kind == StepKind::kAction) out.push_back(s.id);
    // Every goal step not yet reached: open goals get new ones, dropped or failed goals none.
    if (s.kind == StepKind::kGoal) out.push_back(s.id);
  }
  return out;
}

// An in-place transaction: the STN rolls back through its checkpoint (exactly, and in time
// proportional to what is undone), the plan's vectors from copies. Much cheaper than copying
// the whole plan (its STN) for every attempt. The checkpoint is released when the snapshot
// goes out of scope, whether it was restored or its changes kept: a checkpoint left behind
// would make the STN keep its trail (every bound change since) for the rest of the mission.
class Snapshot {
 public:
  explicit Snapshot(Plan& p)
      : plan_(&p),
        checkpoint(p.stn.MakeCheckpoint()),
        steps(p.steps),
        links(p.links),
        goals(p.goals),
        orderings(p.orderings),
        levels(p.levels),
        task(p.task),
        reserves_released(p.reserves_released),
        version(p.version) {}
  ~Snapshot() { (void)plan_->stn.Release(checkpoint); }
  Snapshot(const Snapshot&) = delete;
  Snapshot& operator=(const Snapshot&) = delete;

 private:
  Plan* plan_;

 public:
  stn::Network::Checkpoint checkpoint = 0;
  std::vector<Step> steps;
  std::vector<CausalLink> links;
  std::vector<Goal> goals;
  std::vector<Ordering> orderings;
  std::vector<LevelObservation> levels;
  std::shared_ptr<const Task> task;
  bool reserves_released = false;
  int64_t version = 0;
};

void Restore(Plan& p, const Snapshot& s) {
  (void)p.stn.Undo(s.checkpoint);
  p.steps = s.steps;
  p.links = s.links;
  p.goals = s.goals;
  p.orderings = s.orderings;
  p.levels = s.levels;
  p.task = s.task;
  p.reserves_released = s.reserves_released;
  p.version = s.version;
}

PlanChanges DiffSince(const Snapshot& before, const std::vector<stn::Bounds>& bounds,
                      const Plan& after);

// Rolls the plan back when it goes out of scope, unless committed.
class Transaction {
 public:
  explicit Transaction(Plan& plan) : plan_(plan), start_(plan) {
    bounds_.resize(plan.stn.num_timepoints());
    for (stn::TimepointId t = 0; t < plan.stn.num_timepoints(); ++t) bounds_[t] = plan.stn.bounds(t);
  }
  ~Transaction() {
    if (!done_) Restore(plan_, start_);
  }
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  // A new version; a dry run returns it (a copy) and rolls back.
  void Finish(const EditOptions& options, EditResult& result) {
    plan_.version = start_.version + 1;
    result.changes = DiffSince(start_, bounds_, plan_);
    if (options.dry_run) {
      if (options.return_proposed) result.proposed = std::make_shared<const Plan>(plan_);
      result.committed = false;
      return;  // the destructor rolls back
    }
    result.committed = true;
    done_ = true;
  }

 private:
  Plan& plan_;
  Snapshot start_;
  std::vector<stn::Bounds> bounds_;
  bool done_ = false;
};

PlanChanges DiffSince(const Snapshot& before, const std::vector<stn::Bounds>& bounds,
                      const Plan& after) {
  PlanChanges c;
  c.version_before = before.version;
  c.version_after = after.version;
  for (const Step& s : after.steps) {
    const bool was = s.id < static_cast<StepId>(before.steps.size()) && before.steps[s.id].active;
    if (s.active && !was) c.steps_added.push_back(s.id);
    if (!s.active && was) c.steps_removed.push_back(s.id);
    if (s.active && was &&
        (before.steps[s.id].start != s.start || before.steps[s.id].end != s.end)) {
      c.steps_retimed.push_back(s.id);
    }
  }
  for (const CausalLink& l : after.links) {
    const bool was = l.id < static_cast<LinkId>(before.links.size()) && before.links[l.id].active;
    if (l.active && !was) c.links_added.push_back(l.id);
    if (!l.active && was) c.links_removed.push_back(l.id);
  }
  const int32_t n = std::min<int32_t>(static_cast<int32_t>(bounds.size()), after.stn.num_timepoints());
  for (stn::TimepointId t = 1; t < n; ++t) {
    const stn::Bounds b = after.stn.bounds(t);
    if (!(bounds[t] == b)) c.bounds_moved.push_back({t, bounds[t], b});
  }
  return c;
}

}  // namespace

// The node budget one edit shares among its sub-searches: each gets the per-search budget
// capped by what is left, and every expansion made is charged. A count, not a clock: the same
// edit on the same plan spends the same and ends the same way on any machine.
class PlanEditor::Budget {
 public:
  explicit Budget(int64_t total) : total_(total) {}
  bool spent() const { return total_ > 0 && used_ >= total_; }
  SpliceOptions For(const SpliceOptions& per_search) const {
    SpliceOptions o = per_search;
    if (total_ > 0) {
      const int64_t left = std::max<int64_t>(0, total_ - used_);
      o.max_expansions =
          per_search.max_expansions < 0 ? left : std::min(per_search.max_expansions, left);
    }
    return o;
  }
  int64_t* counter() { return &used_; }
  void Charge(int64_t n) { used_ += n; }
  int64_t used() const { return used_; }
  // "the planning budget ... was spent <stage> (... used)".
  std::string SpentText(std::string_view stage) const {
    return absl::StrCat("the planning budget of this edit (", total_,
                        " search expansions in all) was spent ", std::string(stage), " (",
                        used_, " used)");
  }

 private:
  int64_t total_;
  int64_t used_ = 0;
};

std::string EditOutcomeName(EditOutcome outcome) {
  switch (outcome) {
    case EditOutcome::kAdmitted:
      return "admitted";
    case EditOutcome::kAdmittedWithDrops:
      return "admitted-with-drops";
    case EditOutcome::kRefused:
      return "refused";
    case EditOutcome::kApplied:
      return "applied";
    case EditOutcome::kRepaired:
      return "repaired";
  }
  return "?";
}

std::string MethodName(Method method) {
  switch (method) {
    case Method::kNone:
      return "none";
    case Method::kReuse:
      return "reuse";
    case Method::kSplice:
      return "splice";
    case Method::kReplan:
      return "replan";
  }
  return "?";
}

PlanEditor::PlanEditor(Plan plan) : plan_(std::move(plan)) {
  now_ = std::max<Time>(0, plan_.stn.now());
}

std::string PlanEditor::TimeText(Time t) const {
  return TimeTextOf(plan_).Time(t);
}

std::string PlanEditor::DurationText(Time d) const {
  return TimeTextOf(plan_).Duration(d);
}

std::string PlanEditor::Valid(const Plan& plan) const {
  absl::StatusOr<std::string> v = ValidateFromNow(plan, observations_, now_);
  if (!v.ok()) return std::string(v.status().message());
  // A plan with contingent steps must also meet its constraints whatever their durations turn
  // out to be: one that only fits the lucky case is not committed.
  // Unless goals were admitted on their odds (the mission checks those).
  if (v->empty()) {
    return plan.admitted_on_risk ? "" : DynamicControlProblem(plan, dc_fold_executed_);
  }
  return *v;
}

absl::Status PlanEditor::ReplanRest(Plan& trial, const std::vector<GoalId>& goals,
                                 const SpliceOptions& options, Budget& budget,
                                 const std::vector<TakenOut>& taken_out) const {
  if (budget.spent()) return absl::ResourceExhaustedError(budget.SpentText("before replanning"));
  const std::vector<StepId> rest = UnexecutedRest(trial);
  // The new rest takes back the old steps it still has: a bridge keeps naming them by id.
  std::vector<TakenOut> reusable = WithScheduledStarts(trial, rest);
  reusable.insert(reusable.end(), taken_out.begin(), taken_out.end());
  if (absl::Status s = RemoveSteps(trial, rest); !s.ok()) return s;
  const std::vector<Time> cuts = QuiescentCuts(trial, now_);
  if (cuts.empty()) return absl::InternalError("no quiescent time after now");
  return SpliceAt(trial, observations_, cuts.front(), goals, budget.For(options),
                  budget.counter(), &reusable);
}

bool PlanEditor::Admit(Plan& trial, GoalId goal, const EditOptions& options, Budget& budget,
                    EditResult& result) {
  std::string last;
  const auto t0 = std::chrono::steady_clock::now();
  // Once the budget is spent no further alternative is tried: the goal is refused (the caller
  // rolls the plan back), saying at which stage and what the last try ran into.
  auto refuse_spent = [&](std::string_view stage) {
    result.budget_spent = true;
    result.reason = absl::StrCat("goal ", trial.goals[goal].name, " was not admitted: ",
                                 budget.SpentText(stage),
                                 "; nothing changed. Raise the edit's total budget or simplify "
                                 "the goal to let it try further",
                                 last.empty() ? "" : ". Last conflict: ", last);
    return false;
  };
  std::vector<GoalId> goals = OpenGoals(trial);
  if (std::find(goals.begin(), goals.end(), goal) == goals.end()) goals.push_back(goal);
  // Replanning the unexecuted rest for every open goal (step 2): true when admitted; else the
  // plan is as it was and `last` says why not.
  auto replan_rest = [&]() {
    const auto t1 = std::chrono::steady_clock::now();
    const Snapshot before(trial);
    absl::Status s = ReplanRest(trial, goals, options.splice, budget);
    const std::string v = s.ok() ? Valid(trial) : std::string(s.message());
    result.replan_seconds += Since(t1);
    if (s.ok() && v.empty()) {
      result.method = Method::kReplan;
      return true;
    }
    last = v;
    Restore(trial, before);
    return false;
  };
  // EditOptions::replan_first: the replan's reason is the one a refusal gives (as when it runs
  // after the splices).
  bool replanned = false;
  std::string replan_last;
  if (options.refine) {
    const Snapshot before_attach(trial);
    if (absl::Status s = AttachGoalStep(trial, goal); !s.ok()) {
      last = std::string(s.message());
      Restore(trial, before_attach);
    } else {
      if (absl::Status r = ReuseProducer(trial, goal); r.ok()) {
        if (const std::string v = Valid(trial); v.empty()) {
          result.method = Method::kReuse;
          result.refine_seconds = Since(t0) - result.replan_seconds;
          return true;
        } else {
          last = v;
        }
      } else {
        last = std::string(r.message());
      }
      Restore(trial, before_attach);
      if (options.replan_first && options.replan) {
        result.refine_seconds = Since(t0) - result.replan_seconds;
        if (replan_rest()) return true;
        if (budget.spent()) return refuse_spent("while replanning the rest for every open goal");
        replanned = true;
        replan_last = last;
      }
      int32_t tried = 0;
      // A splice plans its sub-plan from the levels at the cut, blind to what the steps after
      // it consume: with numbers, the goal is planned with the whole rest instead (below), so
      // that every consumption is ordered and counted by one search.
      const int32_t max_cuts = trial.task->HasNumbers() ? 0 : options.max_cuts;
      for (Time cut : RankCuts(trial, QuiescentCuts(trial, now_), trial.goals[goal])) {
        if (tried >= max_cuts) break;
        if (budget.spent()) {
          result.refine_seconds = Since(t0) - result.replan_seconds;
          return refuse_spent(absl::StrCat("while refining the plan (splicing; ", tried,
                                           " cut(s) tried)"));
        }
        ++tried;
        const Snapshot before_splice(trial);
        absl::Status sp = SpliceAt(trial, observations_, cut, {goal},
                                   budget.For(options.splice), budget.counter());
        if (sp.ok()) {
          if (const std::string v = Valid(trial); v.empty()) {
            result.method = Method::kSplice;
            result.refine_seconds = Since(t0) - result.replan_seconds;
            return true;
          } else {
            last = v;
          }
        } else {
          last = std::string(sp.message());
        }
        Restore(trial, before_splice);
      }
    }
  }
  result.refine_seconds = Since(t0) - result.replan_seconds;
  if (budget.spent()) return refuse_spent("while refining the plan (splicing)");
  if (!options.replan) {
    result.reason = last;
    return false;
  }
  const auto t1 = std::chrono::steady_clock::now();
  if (replanned) {
    last = replan_last;
  } else {
    if (replan_rest()) return true;
    if (budget.spent()) return refuse_spent("while replanning the rest for every open goal");
  }
  // Oversubscription: displace lower-priority goals, the lowest (then the newest) first.
  const int32_t pri = trial.goals[goal].priority;
  std::vector<GoalId> lower;
  for (GoalId g : goals) {
    // A safety goal is never given up for another goal, whatever the priorities.
    if (g != goal && !trial.goals[g].safety && trial.goals[g].priority < pri) lower.push_back(g);
  }
  std::stable_sort(lower.begin(), lower.end(), [&](GoalId a, GoalId b) {
    if (trial.goals[a].priority != trial.goals[b].priority) {
      return trial.goals[a].priority < trial.goals[b].priority;
    }
    return a > b;
  });
  std::vector<GoalId> dropped;
  for (GoalId d : lower) {
    if (budget.spent()) {
      result.replan_seconds += Since(t1);
      return refuse_spent(absl::StrCat("while displacing lower-priority goals (", dropped.size(),
                                       " of ", lower.size(), " displacement(s) tried)"));
    }
    dropped.push_back(d);
    std::vector<GoalId> keep;
    for (GoalId g : goals) {
      if (std::find(dropped.begin(), dropped.end(), g) == dropped.end()) keep.push_back(g);
    }
    const Snapshot before(trial);
    for (GoalId x : dropped) {
      trial.goals[x].status = GoalStatus::kDropped;
      trial.goals[x].reason = absl::StrCat("displaced by higher-priority goal ",
                                           trial.goals[goal].name, " (priority ", pri, " > ",
                                           trial.goals[x].priority, ")");
    }
    absl::Status s = ReplanRest(trial, keep, options.splice, budget);
    if (s.ok() && Valid(trial).empty()) {
      result.method = Method::kReplan;
      result.dropped = dropped;
      result.replan_seconds += Since(t1);
      return true;
    }
    Restore(trial, before);
  }
  result.replan_seconds += Since(t1);
  if (budget.spent()) {
    return refuse_spent(absl::StrCat("while displacing lower-priority goals (", dropped.size(),
                                     " of ", lower.size(), " displacement(s) tried)"));
  }
  result.reason = RefusalReason(trial, goal, options, last, budget);
  result.budget_spent = budget.spent();
  return false;
}

std::string PlanEditor::RefusalReason(const Plan& trial, GoalId goal, const EditOptions& options,
                                   const std::string& last, Budget& budget) const {
  const Goal& g = trial.goals[goal];
  const std::string window =
      absl::StrCat("[", TimeText(g.window.earliest), ", ", TimeText(g.window.latest), "]");
  {
    Plan c = trial;
    if (absl::Status s = AttachGoalStep(c, goal); !s.ok()) {
      return absl::StrCat("goal ", g.name, " cannot be admitted: its window ", window,
                          " cannot hold at or after now (", TimeText(now_), "): ", s.message());
    }
  }
  // The diagnosis searches too; a budget spent before it ends leaves the reason unknown.
  auto spent = [&](std::string_view stage) {
    return absl::StrCat("goal ", g.name, " in ", window, " was not admitted: ",
                        budget.SpentText(stage),
                        " before the reason was found; nothing changed. Last conflict: ", last);
  };
  if (budget.spent()) return spent("before diagnosing the refusal");
  // Alone, from the current state, inside its window?
  Plan alone = trial;
  for (GoalId o : OpenGoals(alone)) {
    if (o != goal) alone.goals[o].status = GoalStatus::kDropped;
  }
  if (ReplanRest(alone, {goal}, options.splice, budget).ok()) {
    if (trial.task->HasNumbers()) {
      // Met alone: is it the resources the goals share? Plan them all blind to numbers.
      std::vector<GoalId> all = OpenGoals(trial);
      if (std::find(all.begin(), all.end(), goal) == all.end()) all.push_back(goal);
      if (std::string shortfall = ResourceShortfall(trial, all, options, budget);
          !shortfall.empty()) {
        int32_t top = g.priority;
        for (GoalId o : OpenGoals(trial)) top = std::max(top, trial.goals[o].priority);
        return absl::StrCat("goal ", g.name, " in ", window, " can be met alone but not with "
                            "the admitted goals on the resources left: ", shortfall,
                            "; cancel one of those goals, or give it a priority above ", top,
                            " to displace them");
      }
    }
    std::vector<std::string> others;
    int32_t top = g.priority;
    for (GoalId o : OpenGoals(trial)) {
      if (o == goal) continue;
      const Goal& og = trial.goals[o];
      top = std::max(top, og.priority);
      others.push_back(absl::StrCat(og.name, " [", TimeText(og.window.earliest), ", ",
                                    TimeText(og.window.latest), "] priority ", og.priority));
    }
    return absl::StrCat("goal ", g.name, " in ", window,
                        " can be met alone but not together with the admitted goals (",
                        absl::StrJoin(others, "; "), ") and the commitments already executed; ",
                        "widen its window, cancel one of those goals, or give it a priority above ",
                        top, " to displace them. Last conflict: ", last);
  }
  if (budget.spent()) return spent("while diagnosing the refusal (planning the goal alone)");
  // Without its deadline: when could it be met at the earliest?
  Plan relaxed = trial;
  for (GoalId o : OpenGoals(relaxed)) {
    if (o != goal) relaxed.goals[o].status = GoalStatus::kDropped;
  }
  relaxed.goals[goal].window.latest = stn::kInfinity;
  relaxed.goals[goal].window.earliest = std::max(g.window.earliest, now_);
  if (ReplanRest(relaxed, {goal}, options.splice, budget).ok()) {
    const Time at = relaxed.stn.lb(relaxed.steps[relaxed.goals[goal].step].start);
    return absl::StrCat("goal ", g.name, " cannot be met by ", TimeText(g.window.latest),
                        ": from the current state (now ", TimeText(now_),
                        ") the earliest it can be achieved is ", TimeText(at),
                        "; move its deadline to ", TimeText(at), " or later");
  }
  if (budget.spent()) {
    return spent("while diagnosing the refusal (planning the goal without its deadline)");
  }
  if (trial.task->HasNumbers()) {
    if (std::string shortfall = ResourceShortfall(trial, {goal}, options, budget);
        !shortfall.empty()) {
      return absl::StrCat("goal ", g.name, " in ", window, " cannot be met with the resources "
                          "left: ", shortfall);
    }
  }
  return absl::StrCat("goal ", g.name, " cannot be achieved from the current state (now ",
                      TimeText(now_), "): ", last);
}

absl::StatusOr<EditResult> PlanEditor::AddGoal(const GoalSpec& spec, const EditOptions& options) {
  pddl::NameIndex names(*plan_.task);
  absl::StatusOr<pddl::GroundLiteral> lit = names.ParseLiteral(spec.literal, "<goal>");
  if (!lit.ok()) return lit.status();
  if (spec.window.earliest > spec.window.latest || spec.window.min_duration < 0) {
    return absl::InvalidArgumentError(absl::StrCat("goal ", spec.literal, ": empty window [",
                                                   TimeText(spec.window.earliest), ", ",
                                                   TimeText(spec.window.latest), "]"));
  }
  // In place, rolled back unless committed.
  std::vector<stn::Bounds> bounds(plan_.stn.num_timepoints());
  for (stn::TimepointId t = 0; t < plan_.stn.num_timepoints(); ++t) bounds[t] = plan_.stn.bounds(t);
  const Snapshot start(plan_);
  Plan& trial = plan_;
  Goal g;
  g.id = static_cast<GoalId>(trial.goals.size());
  g.name = spec.name.empty() ? spec.literal : spec.name;
  g.fact = lit->fact;
  g.positive = lit->positive;
  g.window = spec.window;
  g.policy = spec.policy;
  g.priority = spec.priority;
  g.safety = spec.safety;
  g.status = GoalStatus::kAdmitted;
  trial.goals.push_back(g);
  EditResult result;
  result.goal = g.id;
  Budget budget(options.max_total_expansions);
  // Once a safety goal has claimed the reserve, the plan has no floor left: what remains is
  // for the way home, and no other goal may be planned on it.
  bool admitted = false;
  if (trial.reserves_released && !spec.safety) {
    result.reason = absl::StrCat("goal ", g.name, " cannot be admitted: the vehicle is "
                                 "returning on its reserve, which no other goal may use");
  } else {
    admitted = Admit(trial, g.id, options, budget, result);
  }
  result.expansions = budget.used();
  if (!admitted) {
    Restore(plan_, start);
    result.outcome = EditOutcome::kRefused;
    result.committed = false;
    result.changes.version_before = result.changes.version_after = plan_.version;
    return result;
  }
  result.outcome =
      result.dropped.empty() ? EditOutcome::kAdmitted : EditOutcome::kAdmittedWithDrops;
  plan_.version = start.version + 1;
  result.changes = DiffSince(start, bounds, plan_);
  if (options.dry_run) {
    if (options.return_proposed) result.proposed = std::make_shared<const Plan>(plan_);
    Restore(plan_, start);
    result.committed = false;
  } else {
    result.committed = true;
  }
  return result;
}

absl::StatusOr<EditResult> PlanEditor::CancelGoal(GoalId goal, const EditOptions& options) {
  if (goal < 0 || goal >= static_cast<GoalId>(plan_.goals.size())) {
    return absl::NotFoundError(absl::StrCat("no goal ", goal));
  }
  const Goal& g = plan_.goals[goal];
  if (g.status != GoalStatus::kAdmitted) {
    return absl::FailedPreconditionError(absl::StrCat("goal ", g.name, " is not admitted"));
  }
  if (GoalSettled(plan_, g)) {
    return absl::FailedPreconditionError(absl::StrCat("goal ", g.name, " is already achieved"));
  }
  const std::string name = g.name;
  Transaction tx(plan_);
  Plan& trial = plan_;
  // Whether the plan under execution validates before anything changes: one that does not (a
  // failure the replanner could not repair left the rest of it waiting on an effect that will
  // never come) is repaired below rather than blamed on the cancel.
  const std::string before = Valid(trial);
  const Snapshot as_it_was(trial);
  auto drop = [&](Plan& p) {
    p.goals[goal].status = GoalStatus::kDropped;
    p.goals[goal].reason = "cancelled";
  };
  if (g.step >= 0 && trial.steps[g.step].active) {
    if (absl::Status s = RemoveSteps(trial, {g.step}); !s.ok()) return s;
  }
  drop(trial);
  const Snapshot goal_step_removed(trial);
  const std::vector<StepId> serving_none = StepsServingNone(trial);
  // A replan below may need some of them after all: it takes them back under their ids.
  const std::vector<TakenOut> taken_out = WithScheduledStarts(trial, serving_none);
  if (absl::Status s = RemoveSteps(trial, serving_none); !s.ok()) return s;
  EditResult result;
  result.goal = goal;
  result.outcome = EditOutcome::kApplied;
  if (const std::string v = Valid(trial); !v.empty()) {
    // What remains no longer validates (a removed step was holding a fact a later step needs
    // without a link): replan the rest for the goals that stay.
    Budget budget(options.max_total_expansions);
    absl::Status s = ReplanRest(trial, OpenGoals(trial), options.splice, budget, taken_out);
    result.expansions = budget.used();
    if (s.ok() && Valid(trial).empty()) {
      result.method = Method::kReplan;
    } else if (budget.spent()) {
      // Rolled back by the transaction: the goal stays as it was.
      result.outcome = EditOutcome::kRefused;
      result.budget_spent = true;
      result.reason = absl::StrCat("cancelling ", name, " needs the rest of the plan replanned (",
                                   v, ") and ", budget.SpentText("while replanning it"),
                                   "; nothing changed");
      result.changes.version_before = result.changes.version_after = plan_.version;
      return result;
    } else {
      // The rest cannot be planned again without the steps that served only this goal: they
      // stay (unused work, harmless), only the goal's own step goes.
      Restore(trial, goal_step_removed);
      result.method = Method::kNone;
      if (const std::string kept = Valid(trial); !kept.empty()) {
        // Still not valid: the plan did not validate before the cancel either, or what the goal's
        // step held up mattered. Repaired as an observation's plan is: the goals the rest can no
        // longer meet are failed (said with the reason), and the plan committed validates.
        const std::string trigger =
            before.empty()
                ? absl::StrCat("cancelling ", name, " leaves the rest of the plan invalid (", kept,
                               ")")
                : absl::StrCat("the plan no longer validated before ", name, " was cancelled (",
                               before, ")");
        Budget repair_budget(options.max_total_expansions);
        absl::Status r = Repair(trial, trigger, options, repair_budget, result);
        result.expansions += repair_budget.used();
        if (r.ok()) {
          result.outcome = EditOutcome::kRepaired;
        } else {
          // Nothing commits a valid plan: the plan stays exactly as it was (as valid as it was),
          // and the goal is dropped from it; its goal step stays, serving no admitted goal.
          Restore(trial, as_it_was);
          drop(trial);
          result.method = Method::kNone;
          result.failed.clear();
          result.reason = absl::StrCat("cancelled; the plan is kept as it was (", trigger, ": ",
                                       r.message(), ")");
        }
      }
    }
  }
  tx.Finish(options, result);
  return result;
}

absl::StatusOr<EditResult> PlanEditor::ChangeGoal(GoalId goal, const TimeWindow& window,
                                               Policy policy, int32_t priority,
                                               const EditOptions& options) {
  if (goal < 0 || goal >= static_cast<GoalId>(plan_.goals.size())) {
    return absl::NotFoundError(absl::StrCat("no goal ", goal));
  }
  if (window.earliest > window.latest || window.min_duration < 0) {
    return absl::InvalidArgumentError(absl::StrCat("goal ", plan_.goals[goal].name,
                                                   ": empty window"));
  }
  const Goal& g = plan_.goals[goal];
  if (g.status != GoalStatus::kAdmitted || GoalSettled(plan_, g)) {
    return absl::FailedPreconditionError(
        absl::StrCat("goal ", g.name, " is not an open admitted goal"));
  }
  Transaction tx(plan_);
  Plan& trial = plan_;
  if (g.step >= 0 && trial.steps[g.step].active) {
    if (absl::Status s = RemoveSteps(trial, {g.step}); !s.ok()) return s;
  }
  Goal& ng = trial.goals[goal];
  ng.window = window;
  ng.policy = policy;
  ng.priority = priority;
  EditResult result;
  result.goal = goal;
  Budget budget(options.max_total_expansions);
  const bool admitted = Admit(trial, goal, options, budget, result);
  result.expansions = budget.used();
  if (!admitted) {
    result.outcome = EditOutcome::kRefused;
    result.changes.version_before = result.changes.version_after = plan_.version;
    return result;
  }
  // Steps that only served the old placement go.
  {
    const Snapshot before(trial);
    if (!RemoveSteps(trial, StepsServingNone(trial)).ok() || !Valid(trial).empty()) {
      Restore(trial, before);
    }
  }
  result.outcome =
      result.dropped.empty() ? EditOutcome::kAdmitted : EditOutcome::kAdmittedWithDrops;
  tx.Finish(options, result);
  return result;
}

absl::Status PlanEditor::Repair(Plan& trial, const std::string& trigger, const EditOptions& options,
                             Budget& budget, EditResult& result,
                             const std::vector<TakenOut>& taken_out) const {
  result.reason = trigger;
  std::vector<GoalId> goals = OpenGoals(trial);
  // Safety goals first (kept before any science), then by priority.
  std::stable_sort(goals.begin(), goals.end(), [&](GoalId a, GoalId b) {
    if (trial.goals[a].safety != trial.goals[b].safety) return trial.goals[a].safety;
    return trial.goals[a].priority > trial.goals[b].priority;
  });
  if (!budget.spent()) {
    const Snapshot before(trial);
    if (ReplanRest(trial, goals, options.splice, budget, taken_out).ok() &&
        Valid(trial).empty()) {
      result.method = Method::kReplan;
      return absl::OkStatus();
    }
    Restore(trial, before);
  }
  // Not all of them: keep goals greedily, highest priority first, each only if the rest can
  // still be planned with it; the others are failed, with the trigger as their reason.
  // Once the budget is spent the goals not yet tried (and the one whose try it cut short) are
  // failed for that reason, not as unmeetable.
  // A safety goal that cannot be kept by its deadline is tried once more without it: late, but
  // the vehicle still comes home (relaxed: goal -> the deadline it had).
  std::vector<GoalId> kept, failed, untried;
  std::vector<std::pair<GoalId, Time>> relaxed;
  auto keep_with = [&](const std::vector<GoalId>& with) {
    const Snapshot before(trial);
    for (GoalId o : goals) {
      if (std::find(with.begin(), with.end(), o) == with.end()) trial.goals[o].status = GoalStatus::kFailed;
    }
    const bool ok = ReplanRest(trial, with, options.splice, budget, taken_out).ok() &&
                    Valid(trial).empty();
    Restore(trial, before);
    return ok;
  };
  std::vector<GoalId> on_reserve;  // safety goals kept by releasing the reserves
  for (GoalId g : goals) {
    if (budget.spent()) {
      failed.push_back(g);
      untried.push_back(g);
      continue;
    }
    if (!on_reserve.empty() && !trial.goals[g].safety) {
      failed.push_back(g);
      continue;
    }
    std::vector<GoalId> with = kept;
    with.push_back(g);
    if (keep_with(with)) {
      kept = std::move(with);
      continue;
    }
    // (trial.goals is reassigned by each try's rollback: indexed, never held by reference.)
    if (trial.goals[g].safety && trial.goals[g].window.latest < stn::kInfinity &&
        !budget.spent()) {
      const Time deadline = trial.goals[g].window.latest;
      trial.goals[g].window.latest = stn::kInfinity;
      if (keep_with(with)) {
        kept = std::move(with);
        relaxed.emplace_back(g, deadline);
        continue;
      }
      trial.goals[g].window.latest = deadline;
    }
    // Safety goals keep first claim on the reserves: the vehicle comes home on them. Then no
    // other goal is kept (what is left is the reserve, for the way home).
    if (trial.goals[g].safety && !trial.task->reserves.empty() && !trial.reserves_released &&
        !budget.spent()) {
      const std::shared_ptr<const Task> with_reserves = trial.task;
      trial.task = WithoutReserves(*with_reserves);
      if (keep_with(with)) {
        kept = std::move(with);
        trial.reserves_released = true;
        on_reserve.push_back(g);
        continue;
      }
      trial.task = with_reserves;
    }
    failed.push_back(g);
    if (budget.spent()) untried.push_back(g);
  }
  Plan& c = trial;
  for (const auto& [g, deadline] : relaxed) {
    c.goals[g].missed_deadline = deadline;
    c.goals[g].reason = absl::StrCat(trigger, "; a safety goal: it can no longer be met by ",
                                     TimeText(deadline), ", so it is pursued as soon as possible "
                                     "(late) instead");
  }
  for (GoalId g : on_reserve) {
    c.goals[g].reason = absl::StrCat(trigger, "; a safety goal: it cannot be met above the "
                                     "reserve, so it is pursued on the reserve");
  }
  const std::string spent_text = budget.SpentText("during the repair");
  for (GoalId f : failed) {
    c.goals[f].status = GoalStatus::kFailed;
    const bool was_untried = std::find(untried.begin(), untried.end(), f) != untried.end();
    c.goals[f].reason =
        was_untried ? absl::StrCat(trigger, "; ", spent_text, " before a repair keeping it was found")
        : !on_reserve.empty() && !c.goals[f].safety
            ? absl::StrCat(trigger, "; the vehicle returns on its reserve, which no other goal "
                                    "may use")
            : absl::StrCat(trigger, "; no repair can meet it any more");
  }
  if (!untried.empty()) {
    result.budget_spent = true;
    result.reason = absl::StrCat(trigger, "; ", spent_text);
  }
  // The observation happened, so a repair must commit: this re-runs the search that succeeded
  // for `kept` (or plans no goal at all), outside the total budget but counted.
  Budget replay(0);
  absl::Status s = ReplanRest(c, kept, options.splice, replay, taken_out);
  budget.Charge(replay.used());
  if (!s.ok()) return absl::InternalError(absl::StrCat("no repair after: ", trigger, ": ", s.message()));
  if (const std::string v = Valid(c); !v.empty()) {
    return absl::InternalError(absl::StrCat("no valid repair after: ", trigger, ": ", v));
  }
  result.failed = failed;
  result.method = Method::kReplan;
  return absl::OkStatus();
}

absl::StatusOr<EditResult> PlanEditor::AdvanceTime(Time now, const EditOptions& options) {
  if (now < now_) {
    return absl::InvalidArgumentError(
        absl::StrCat("time cannot go back: now is ", TimeText(now_), ", asked for ", TimeText(now)));
  }
  Transaction tx(plan_);
  Plan& trial = plan_;
  // Timed literals happen by the clock; a goal whose fact's producers have all executed is met
  // at its scheduled time (nobody else executes goal steps).
  for (Step& s : trial.steps) {
    if (!s.active) continue;
    if (s.kind == StepKind::kTimedLiteral && !trial.stn.IsExecuted(s.start)) {
      const Time t = trial.task->timed_literals[s.timed_literal].time;
      if (t <= now) (void)trial.stn.Execute(s.start, t);
    }
    if (s.kind != StepKind::kGoal || s.goal < 0) continue;
    Goal& g = trial.goals[s.goal];
    // A goal without a deadline must hold at the end: it is never settled early.
    if (g.status != GoalStatus::kAdmitted || IsEndGoal(g) || trial.stn.IsExecuted(s.end)) continue;
    bool ready = true;
    for (const CausalLink& l : trial.links) {
      if (l.active && l.consumer == s.id &&
          !trial.stn.IsExecuted(pop::TimepointOf(trial, l.producer, l.produced_at))) {
        ready = false;
      }
    }
    if (!ready) continue;
    if (!trial.stn.IsExecuted(s.start)) {
      const Time t = trial.stn.lb(s.start);
      if (t > now || !trial.stn.Execute(s.start, t).ok()) continue;
    }
    const Time te = trial.stn.lb(s.end);
    if (te <= now && trial.stn.Execute(s.end, te).ok()) {
      MarkAchieved(trial, s.goal, trial.stn.lb(s.start));
    }
  }
  absl::StatusOr<std::vector<stn::Network::Overdue>> overdue = trial.stn.AdvanceNow(now);
  if (!overdue.ok()) return overdue.status();
  // An action under way that should have ended by now is running late: its end is observed,
  // not scheduled, so its duration loses its upper bound; what depends on it moves with now.
  bool relaxed = false;
  for (const stn::Network::Overdue& o : *overdue) {
    for (const Step& s : trial.steps) {
      if (!s.active || s.kind != StepKind::kAction || s.end != o.timepoint) continue;
      if (!trial.stn.IsExecuted(s.start)) continue;
      for (stn::ConstraintId c = 0; c < trial.stn.num_constraint_ids(); ++c) {
        if (!trial.stn.IsActive(c)) continue;
        const stn::Constraint& k = trial.stn.constraint(c);
        if (k.from == s.start && k.to == s.end) (void)trial.stn.RemoveConstraint(c);
      }
      const GroundAction& a = trial.task->actions[s.action];
      (void)trial.stn.AddConstraint(s.start, s.end, a.min_duration, stn::kInfinity,
                                    absl::StrCat("duration of ", ActionToString(a),
                                                 " (running late)"));
      relaxed = true;
    }
  }
  if (relaxed) {
    overdue = trial.stn.AdvanceNow(now);
    if (!overdue.ok()) return overdue.status();
  }
  const Time old_now = now_;
  now_ = now;
  EditResult result;
  result.outcome = EditOutcome::kApplied;
  if (!overdue->empty() || !Valid(trial).empty()) {
    const std::string trigger =
        overdue->empty()
            ? absl::StrCat("at ", TimeText(now), " the plan no longer validates: ", Valid(trial))
            : absl::StrCat("at ", TimeText(now), " ", trial.stn.name((*overdue)[0].timepoint),
                           " is overdue (latest ", TimeText((*overdue)[0].ub), ")");
    Budget budget(options.max_total_expansions);
    absl::Status s = Repair(trial, trigger, options, budget, result);
    result.expansions = budget.used();
    if (!s.ok()) {
      now_ = old_now;
      return s;
    }
    result.outcome = EditOutcome::kRepaired;
    // A timed literal whose time came while a step it had to follow had not happened (a late
    // end held that step back) could not happen then; the repair took that step out of the
    // rest, so it happens now, at its own time: nature does not wait for the plan. (Left
    // open, the executive would try to dispatch it after its time, for ever.)
    for (const Step& step : trial.steps) {
      if (!step.active || step.kind != StepKind::kTimedLiteral || trial.stn.IsExecuted(step.start)) continue;
      const Time t = trial.task->timed_literals[step.timed_literal].time;
      if (t <= now) (void)trial.stn.Execute(step.start, t);
    }
  }
  tx.Finish({}, result);
  return result;
}

absl::StatusOr<EditResult> PlanEditor::ObserveStep(StepId step, ObservationKind kind, Time at,
                                                const EditOptions& options) {
  if (step < 0 || step >= static_cast<StepId>(plan_.steps.size()) || !plan_.steps[step].active ||
      plan_.steps[step].kind != StepKind::kAction) {
    return absl::InvalidArgumentError(absl::StrCat("step ", step, " is not an action in the plan"));
  }
  // One observation, one budget: a repair on the way to `at` spends from it too.
  Budget budget(options.max_total_expansions);
  if (at > now_) {
    absl::StatusOr<EditResult> adv = AdvanceTime(at, options);
    if (!adv.ok()) return adv.status();
    budget.Charge(adv->expansions);
  }
  Transaction tx(plan_);
  Plan& trial = plan_;
  Step& s = trial.steps[step];
  const std::string name = pop::StepName(trial, step);
  const bool start_done = trial.stn.IsExecuted(s.start);
  if (kind == ObservationKind::kStarted && start_done) {
    return absl::FailedPreconditionError(absl::StrCat(name, " has already started"));
  }
  if (kind != ObservationKind::kStarted && !start_done) {
    return absl::FailedPreconditionError(absl::StrCat(name, " has not started"));
  }
  if (kind != ObservationKind::kStarted && trial.stn.IsExecuted(s.end)) {
    return absl::FailedPreconditionError(absl::StrCat(name, " has already ended"));
  }
  EditResult result;
  result.outcome = EditOutcome::kApplied;
  const stn::TimepointId tp = kind == ObservationKind::kStarted ? s.start : s.end;
  std::string trigger;
  if (kind != ObservationKind::kStarted) {
    const GroundAction& a = trial.task->actions[s.action];
    const Time d = at - trial.stn.lb(s.start);
    if (kind == ObservationKind::kFailed || d < a.min_duration || d > a.max_duration) {
      // The duration (or the whole effect) is not what was planned: free the end of the
      // duration constraint; the observed time is what counts.
      for (stn::ConstraintId c = 0; c < trial.stn.num_constraint_ids(); ++c) {
        if (!trial.stn.IsActive(c)) continue;
        const stn::Constraint& k = trial.stn.constraint(c);
        if (k.from == s.start && k.to == s.end) (void)trial.stn.RemoveConstraint(c);
      }
      trigger = kind == ObservationKind::kFailed
                    ? absl::StrCat(name, " failed at ", TimeText(at))
                    : absl::StrCat(name, " ended at ", TimeText(at), " after ", DurationText(d),
                                   " instead of ", DurationText(a.min_duration));
    }
    if (kind == ObservationKind::kFailed) {
      s.status = StepStatus::kFailed;
      for (CausalLink& l : trial.links) {
        if (!l.active || l.producer != step || l.produced_at != Happening::kEnd) continue;
        if (l.constraint >= 0 && trial.stn.IsActive(l.constraint)) {
          (void)trial.stn.RemoveConstraint(l.constraint);
        }
        l.active = false;
      }
    }
  }
  stn::Conflict conflict;
  std::vector<TakenOut> taken_out;  // what the contradiction below takes out for the repair
  // What this end was to achieve, read before the rest is taken out (late_goals.h).
  LateEnd late_end(trial, step, at);
  std::vector<GoalId> late;  // failed: this end achieved them only after a passed deadline
  absl::Status ex = trial.stn.Execute(tp, at, &conflict);
  if (!ex.ok()) {
    // The observed time contradicts what is planned after it: take the unexecuted rest out
    // (keeping this step) and execute again; the repair below plans the rest anew.
    std::vector<StepId> rest;
    for (StepId r : UnexecutedRest(trial)) {
      if (r != step) rest.push_back(r);
    }
    // The repair may take them back (keeping their ids): when they were due, from before.
    taken_out = WithScheduledStarts(trial, rest);
    if (absl::Status rm = RemoveSteps(trial, rest); !rm.ok()) return rm;
    ex = trial.stn.Execute(tp, at, &conflict);
    if (!ex.ok()) {
      // Still contradicted: by what has already happened (a step that was still under way
      // when a mission-close deadline passed). The vehicle's report is the truth and must be
      // recorded, or the step stays "started" and the mission never ends: the constraints
      // between this timepoint and executed ones give way (the causal links they enforced
      // are broken, and the repair below fails the goals that needed them).
      const std::string why = conflict.message;
      // What has happened: executed timepoints, and timed literals whose time is past (the
      // clock's, even when the editor has not executed them yet).
      std::vector<bool> past(static_cast<size_t>(trial.stn.num_timepoints()), false);
      for (const Step& st : trial.steps) {
        if (st.active && st.kind == StepKind::kTimedLiteral &&
            trial.task->timed_literals[st.timed_literal].time <= at) {
          past[st.start] = true;
        }
      }
      for (stn::ConstraintId c = 0; c < trial.stn.num_constraint_ids(); ++c) {
        if (!trial.stn.IsActive(c)) continue;
        const stn::Constraint& k = trial.stn.constraint(c);
        if (k.from != tp && k.to != tp) continue;
        const stn::TimepointId other = k.from == tp ? k.to : k.from;
        if (other == tp || !(trial.stn.IsExecuted(other) || past[other])) continue;
        if (k.from == s.start && k.to == s.end) continue;  // the step's own duration: kept
        if (tp == s.end) late_end.GivesWay(trial, k, other);
        (void)trial.stn.RemoveConstraint(c);
        for (CausalLink& l : trial.links) {
          if (l.active && l.constraint == c) l.active = false;
        }
      }
      ex = trial.stn.Execute(tp, at, &conflict);
      if (!ex.ok()) {
        return absl::FailedPreconditionError(absl::StrCat(
            "observation of ", name, " at ", TimeText(at),
            " contradicts what has already been executed: ", conflict.message));
      }
      // The timed literals it ran past happened at their times.
      for (const Step& st : trial.steps) {
        if (!st.active || st.kind != StepKind::kTimedLiteral || !past[st.start] ||
            trial.stn.IsExecuted(st.start)) {
          continue;
        }
        (void)trial.stn.Execute(st.start, trial.task->timed_literals[st.timed_literal].time);
      }
      trigger = absl::StrCat(name, " observed at ", TimeText(at),
                             " breaks what had already happened (", why,
                             "); recorded as observed");
      // What it was to achieve came too late: FAILED, with when and how late.
      late = late_end.FailGoals(trial);
    }
    if (trigger.empty()) {
      trigger = absl::StrCat(name, " observed at ", TimeText(at), ": ", conflict.message);
    }
  }
  if (kind == ObservationKind::kStarted) s.status = StepStatus::kStarted;
  if (kind == ObservationKind::kEnded) s.status = StepStatus::kFinished;
  if (!trigger.empty() || !Valid(trial).empty()) {
    if (trigger.empty()) trigger = absl::StrCat(name, " at ", TimeText(at), ": ", Valid(trial));
    absl::Status r = Repair(trial, trigger, options, budget, result, taken_out);
    if (!r.ok()) return r;
    result.outcome = EditOutcome::kRepaired;
    result.failed.insert(result.failed.begin(), late.begin(), late.end());
  }
  result.expansions = budget.used();
  tx.Finish({}, result);
  return result;
}

absl::StatusOr<EditResult> PlanEditor::ObserveFact(std::string_view literal, bool value, Time at,
                                                const EditOptions& options) {
  pddl::NameIndex names(*plan_.task);
  absl::StatusOr<pddl::GroundLiteral> lit = names.ParseLiteral(literal, "<observation>");
  if (!lit.ok()) return lit.status();
  return ObserveFact(lit->fact, lit->positive ? value : !value, at, options);
}

absl::StatusOr<EditResult> PlanEditor::ObserveFact(FactId fact, bool value, Time at,
                                                const EditOptions& options) {
  if (fact < 0 || fact >= static_cast<FactId>(plan_.task->facts.size())) {
    return absl::InvalidArgumentError(absl::StrCat("no fact ", fact));
  }
  Budget budget(options.max_total_expansions);  // shared with a repair on the way to `at`
  if (at > now_) {
    absl::StatusOr<EditResult> adv = AdvanceTime(at, options);
    if (!adv.ok()) return adv.status();
    budget.Charge(adv->expansions);
  }
  const std::vector<FactObservation> saved = observations_;
  observations_.push_back({at, fact, value});
  Transaction tx(plan_);
  Plan& trial = plan_;
  EditResult result;
  result.outcome = EditOutcome::kApplied;
  if (const std::string v = Valid(trial); !v.empty()) {
    const std::string trigger =
        absl::StrCat(FactToString(trial.task->facts[fact]), " observed ",
                     value ? "true" : "false", " at ", TimeText(at), ": ", v);
    if (absl::Status r = Repair(trial, trigger, options, budget, result); !r.ok()) {
      observations_ = saved;
      return r;
    }
    result.outcome = EditOutcome::kRepaired;
  }
  result.expansions = budget.used();
  tx.Finish({}, result);
  return result;
}

absl::StatusOr<EditResult> PlanEditor::ObserveLevel(FluentId fluent, double value, Time at,
                                                 const EditOptions& options) {
  const Task& task = *plan_.task;
  if (fluent < 0 || fluent >= static_cast<FluentId>(task.fluents.size())) {
    return absl::InvalidArgumentError(absl::StrCat("no fluent ", fluent));
  }
  if (!std::isfinite(value)) {
    return absl::InvalidArgumentError(absl::StrCat(FluentToString(task.fluents[fluent]),
                                                   ": the level must be a finite number"));
  }
  Budget budget(options.max_total_expansions);
  if (at > now_) {
    absl::StatusOr<EditResult> adv = AdvanceTime(at, options);
    if (!adv.ok()) return adv.status();
    budget.Charge(adv->expansions);
  }
  Transaction tx(plan_);
  Plan& trial = plan_;
  // The last report of a fluent is all the plan needs: it overrides the earlier ones. A report
  // at `at` counts the ends at `at` (reported with it), not the starts dispatched at `at`; the
  // plan keeps it as the level just before `at` less those ends' changes, so that the state at
  // now (the happenings strictly before it, planner/replan/state.h) sees it and every
  // happening at `at` counts once.
  std::erase_if(trial.levels, [&](const LevelObservation& l) { return l.fluent == fluent; });
  trial.levels.push_back({at - 1, fluent, value - ExecutedChangeAt(trial, fluent, at, /*ends_only=*/true)});
  EditResult result;
  result.outcome = EditOutcome::kApplied;
  if (const std::string v = Valid(trial); !v.empty()) {
    const Fluent& f = task.fluents[fluent];
    const std::string trigger = absl::StrCat(FluentToString(f), " measured ",
                                             LevelText(task.UnitOf(fluent), value), " at ", TimeText(at), ": ",
                                             WithMissionTime(v));
    if (absl::Status r = Repair(trial, trigger, options, budget, result); !r.ok()) return r;
    result.outcome = EditOutcome::kRepaired;
  }
  result.expansions = budget.used();
  tx.Finish({}, result);
  return result;
}

std::string PlanEditor::WithMissionTime(const std::string& message) const {
  // The validator writes "at 152.003: ..." in PDDL time units.
  const size_t colon = message.find(": ");
  double units = 0;
  if (message.rfind("at ", 0) != 0 || colon == std::string::npos ||
      !absl::SimpleAtod(message.substr(3, colon - 3), &units)) {
    return message;
  }
  const Time ticks = static_cast<Time>(std::llround(units * plan_.task->resolution));
  return absl::StrCat("at ", TimeText(ticks), ", ", message.substr(colon + 2));
}

std::string PlanEditor::ResourceShortfall(const Plan& trial, const std::vector<GoalId>& goals,
                                       const EditOptions& options, Budget& budget) const {
  // The goals, planned as if no numeric condition (nor reserve) had to hold; then the first
  // condition that plan breaks with the real levels is what the resources refuse.
  auto blind = std::make_shared<Task>(*trial.task);
  for (GroundAction& a : blind->actions) a.num_conditions.clear();
  blind->goal_numeric.clear();
  Plan alone = trial;
  alone.task = blind;
  for (GoalId o : OpenGoals(alone)) {
    if (std::find(goals.begin(), goals.end(), o) == goals.end()) {
      alone.goals[o].status = GoalStatus::kDropped;
    }
  }
  for (GoalId o : goals) alone.goals[o].status = GoalStatus::kAdmitted;
  if (!ReplanRest(alone, goals, options.splice, budget).ok()) return "";
  alone.task = trial.task;
  ValidationOptions vo;
  vo.from = CurrentExecutionState(alone, observations_, now_);
  vo.check_goals = false;
  absl::StatusOr<ValidationReport> r = ValidatePlan(*alone.task, RemainingPlan(alone, now_), vo);
  if (!r.ok()) return "";
  if (!r->valid) {
    // The validator's message starts "at <PDDL time>: "; the mission's clock says it better.
    return WithMissionTime(r->message);
  }
  if (std::string n = FailedNumericGoal(*alone.task, r->final_values); !n.empty()) {
    return absl::StrCat("at the end of the plan, ", n);
  }
  return "";
}

absl::StatusOr<Plan> InsertGoal(const Plan& current, const GoalSpec& goal, Time now,
                                const EditOptions& options) {
  PlanEditor m(current);
  if (now > m.now()) {
    absl::StatusOr<EditResult> adv = m.AdvanceTime(now, options);
    if (!adv.ok()) return adv.status();
  }
  absl::StatusOr<EditResult> r = m.AddGoal(goal, options);
  if (!r.ok()) return r.status();
  if (r->outcome == EditOutcome::kRefused) return absl::FailedPreconditionError(r->reason);
  Plan out = m.plan();
  out.version = current.version + 1;
  return out;
}

}  // namespace sextant::planner::replan
