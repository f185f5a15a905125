#include "planner/replan/state.h"

#include <algorithm>
#include <tuple>

#include "absl/strings/str_cat.h"
#include "planner/plan/ipc_plan.h"
#include "planner/plan/numeric_check.h"

namespace sextant::planner::replan {
namespace {

struct Event {
  Time time;
  StepId step;
  Happening at;
};

// The add and delete lists of a step's happening (a failed step's end does nothing).
void EffectsOf(const Plan& plan, const Step& s, Happening at, std::vector<FactId>& add,
               std::vector<FactId>& del) {
  add.clear();
  del.clear();
  const Task& task = *plan.task;
  if (s.kind == StepKind::kTimedLiteral) {
    const TimedLiteral& til = task.timed_literals[s.timed_literal];
    (til.positive ? add : del).push_back(til.fact);
    return;
  }
  if (s.kind != StepKind::kAction) return;
  if (at == Happening::kEnd && s.status == StepStatus::kFailed) return;
  const GroundAction& a = task.actions[s.action];
  add = at == Happening::kStart ? a.start_add : a.end_add;
  del = at == Happening::kStart ? a.start_del : a.end_del;
}

// The numeric updates of a step's happening, computed from `before` (a failed step's end does
// nothing; timed literals and goal steps change no number).
void NumericUpdatesOf(const Plan& plan, const Step& s, Happening at,
                      const std::vector<double>& before, std::vector<NumericUpdate>& updates) {
  if (s.kind != StepKind::kAction) return;
  if (at == Happening::kEnd && s.status == StepStatus::kFailed) return;
  CollectNumericUpdates(plan.task->actions[s.action],
                        at == Happening::kStart ? SnapSide::kStart : SnapSide::kEnd, before,
                        &updates);
}

}  // namespace

bool GoalSettled(const Plan& plan, const Goal& goal) {
  if (goal.status == GoalStatus::kAchieved) return true;
  if (goal.status != GoalStatus::kAdmitted || goal.step < 0) return false;
  return plan.stn.IsExecuted(plan.steps[goal.step].start);
}

PlanState StateAt(const Plan& plan, const std::vector<FactObservation>& observations, Time time,
                  bool inclusive) {
  const Task& task = *plan.task;
  PlanState st;
  st.time = time;
  st.holds.assign(task.facts.size(), 0);
  st.source.assign(task.facts.size(), FactSource{0, Happening::kStart});
  for (FactId f : task.init) st.holds[f] = 1;
  st.values = task.fluent_init;
  auto in_range = [&](Time t) { return inclusive ? t <= time : t < time; };

  std::vector<Event> events;
  for (const Step& s : plan.steps) {
    if (!s.active) continue;
    if (s.kind == StepKind::kTimedLiteral) {
      const Time t = ScheduledTime(plan, s.start);
      if (in_range(t)) events.push_back({t, s.id, Happening::kStart});
    } else if (s.kind == StepKind::kAction) {
      const Time ts = ScheduledTime(plan, s.start);
      const Time te = ScheduledTime(plan, s.end);
      if (!in_range(ts)) continue;
      events.push_back({ts, s.id, Happening::kStart});
      if (in_range(te)) {
        events.push_back({te, s.id, Happening::kEnd});
      } else if (s.status != StepStatus::kFailed) {
        st.running.push_back(s.id);
      }
    }
  }
  std::sort(events.begin(), events.end(), [](const Event& a, const Event& b) {
    return std::tie(a.time, a.step, a.at) < std::tie(b.time, b.step, b.at);
  });
  std::vector<FactObservation> obs;
  for (const FactObservation& o : observations) {
    if (in_range(o.time) && o.fact >= 0 && o.fact < static_cast<FactId>(task.facts.size())) {
      obs.push_back(o);
    }
  }
  std::stable_sort(obs.begin(), obs.end(),
                   [](const FactObservation& a, const FactObservation& b) { return a.time < b.time; });
  std::vector<LevelObservation> levels;
  for (const LevelObservation& l : plan.levels) {
    if (in_range(l.time) && l.fluent >= 0 && l.fluent < static_cast<FluentId>(st.values.size())) {
      levels.push_back(l);
    }
  }
  std::stable_sort(levels.begin(), levels.end(),
                   [](const LevelObservation& a, const LevelObservation& b) { return a.time < b.time; });

  std::vector<FactId> add, del;
  std::vector<NumericUpdate> updates;
  size_t next_obs = 0, next_level = 0;
  for (size_t i = 0; i < events.size();) {
    const Time t = events[i].time;
    // Observations made before this time group take effect first.
    for (; next_obs < obs.size() && obs[next_obs].time < t; ++next_obs) {
      st.holds[obs[next_obs].fact] = obs[next_obs].value ? 1 : 0;
      st.source[obs[next_obs].fact] = FactSource{0, Happening::kStart};
    }
    for (; next_level < levels.size() && levels[next_level].time < t; ++next_level) {
      st.values[levels[next_level].fluent] = levels[next_level].value;
    }
    size_t j = i;
    while (j < events.size() && events[j].time == t) ++j;
    if (!st.values.empty()) {
      // Every happening of the group reads the values before it (interfering ones are epsilon
      // apart in a valid plan; additive changes of one fluent commute).
      updates.clear();
      for (size_t k = i; k < j; ++k) {
        NumericUpdatesOf(plan, plan.steps[events[k].step], events[k].at, st.values, updates);
      }
      ApplyNumericUpdates(updates, &st.values);
    }
    // PDDL 2.1: all deletes of a happening time, then all adds.
    for (size_t k = i; k < j; ++k) {
      EffectsOf(plan, plan.steps[events[k].step], events[k].at, add, del);
      for (FactId f : del) st.holds[f] = 0, st.source[f] = {events[k].step, events[k].at};
    }
    for (size_t k = i; k < j; ++k) {
      EffectsOf(plan, plan.steps[events[k].step], events[k].at, add, del);
      for (FactId f : add) st.holds[f] = 1, st.source[f] = {events[k].step, events[k].at};
    }
    i = j;
  }
  for (; next_obs < obs.size(); ++next_obs) {
    st.holds[obs[next_obs].fact] = obs[next_obs].value ? 1 : 0;
    st.source[obs[next_obs].fact] = FactSource{0, Happening::kStart};
  }
  for (; next_level < levels.size(); ++next_level) {
    st.values[levels[next_level].fluent] = levels[next_level].value;
  }
  return st;
}

double ExecutedChangeAt(const Plan& plan, FluentId fluent, Time at, bool ends_only) {
  const Task& task = *plan.task;
  if (fluent < 0 || fluent >= static_cast<FluentId>(task.fluents.size())) return 0;
  std::vector<double> values = StateAt(plan, {}, at, /*inclusive=*/false).values;
  const double before = values[fluent];
  std::vector<NumericUpdate> updates;
  for (const Step& s : plan.steps) {
    if (!s.active || s.kind != StepKind::kAction) continue;
    for (Happening h : {Happening::kStart, Happening::kEnd}) {
      if (h == Happening::kStart && ends_only) continue;
      const stn::TimepointId t = h == Happening::kStart ? s.start : s.end;
      if (!plan.stn.IsExecuted(t) || plan.stn.lb(t) != at) continue;
      NumericUpdatesOf(plan, s, h, values, updates);
    }
  }
  ApplyNumericUpdates(updates, &values);
  return values[fluent] - before;
}

ExecutionState CurrentExecutionState(const Plan& plan,
                                     const std::vector<FactObservation>& observations, Time now) {
  PlanState ps = StateAt(plan, observations, now, /*inclusive=*/false);
  // A step that failed at the moment it started (now) is not part of the rest of the plan (its
  // duration and its end are not the action's): its start happened, so its start effects are
  // part of the current state, and its end has none.
  std::vector<FactId> add, del;
  std::vector<NumericUpdate> updates;
  for (const Step& s : plan.steps) {
    if (!s.active || s.kind != StepKind::kAction || s.status != StepStatus::kFailed ||
        ScheduledTime(plan, s.start) < now) {
      continue;
    }
    EffectsOf(plan, s, Happening::kStart, add, del);
    for (FactId f : del) ps.holds[f] = 0;
    for (FactId f : add) ps.holds[f] = 1;
    updates.clear();
    NumericUpdatesOf(plan, s, Happening::kStart, ps.values, updates);
    ApplyNumericUpdates(updates, &ps.values);
  }
  ExecutionState es;
  es.time = now;
  es.values = ps.values;
  for (FactId f = 0; f < static_cast<FactId>(ps.holds.size()); ++f) {
    if (ps.holds[f]) es.facts.push_back(f);
  }
  for (StepId id : ps.running) {
    const Step& s = plan.steps[id];
    es.running.push_back(
        {s.action, ScheduledTime(plan, s.start), std::max(now, ScheduledTime(plan, s.end))});
  }
  return es;
}

IpcPlan RemainingPlan(const Plan& plan, Time now) {
  IpcPlan out;
  for (const Step& s : plan.steps) {
    // A failed step has started (and ended, failed): nothing of it remains to do.
    if (!s.active || s.kind != StepKind::kAction || s.status == StepStatus::kFailed) continue;
    const Time start = ScheduledTime(plan, s.start);
    if (start < now) continue;
    out.actions.push_back({start, s.action, ScheduledTime(plan, s.end) - start});
  }
  SortPlan(out);
  return out;
}

absl::StatusOr<std::string> ValidateFromNow(const Plan& plan,
                                            const std::vector<FactObservation>& observations,
                                            Time now) {
  ValidationOptions vo;
  vo.from = CurrentExecutionState(plan, observations, now);
  vo.check_goals = false;  // goals are checked below, each by its own window
  const TimeText text = TimeTextOf(plan);  // the mission's clock in its messages
  vo.time_text = &text;
  absl::StatusOr<ValidationReport> r = ValidatePlan(*plan.task, RemainingPlan(plan, now), vo);
  if (!r.ok()) return r.status();
  if (!r->valid) return r->message;
  if (const std::string n = FailedNumericGoal(*plan.task, r->final_values); !n.empty()) {
    return absl::StrCat("at the end of the plan: ", n);
  }
  for (const Goal& g : plan.goals) {
    if (g.status != GoalStatus::kAdmitted || GoalSettled(plan, g)) continue;
    if (g.step < 0 || !plan.steps[g.step].active) {
      return absl::StrCat("admitted goal ", g.name, " has no goal step");
    }
    bool holds;
    if (g.window.latest >= stn::kInfinity) {
      holds = std::binary_search(r->final_facts.begin(), r->final_facts.end(), g.fact);
    } else {
      const Time t = ScheduledTime(plan, plan.steps[g.step].start);
      const PlanState ps = StateAt(plan, observations, t, /*inclusive=*/true);
      holds = ps.holds[g.fact] != 0;
    }
    if (holds != g.positive) {
      return absl::StrCat("goal ", g.name, " does not hold when the plan says it does");
    }
  }
  return std::string();
}

std::string CanonicalDump(const Plan& plan) {
  std::string out = absl::StrCat("version ", plan.version, "\n");
  for (const Step& s : plan.steps) {
    absl::StrAppend(&out, "step ", s.id, " k", static_cast<int>(s.kind), " a", s.action, " til",
                    s.timed_literal, " g", s.goal, " tp", s.start, "-", s.end, " st",
                    static_cast<int>(s.status), s.active ? " active" : " removed", "\n");
  }
  for (const CausalLink& l : plan.links) {
    absl::StrAppend(&out, "link ", l.id, " ", l.producer, ".", static_cast<int>(l.produced_at),
                    " f", l.fact, l.positive ? "+" : "-", " -> ", l.consumer, ".",
                    static_cast<int>(l.condition), " c", l.constraint,
                    l.active ? " active" : " removed", "\n");
  }
  for (const Goal& g : plan.goals) {
    absl::StrAppend(&out, "goal ", g.id, " ", g.name, " f", g.fact, g.positive ? "+" : "-", " [",
                    g.window.earliest, ",", g.window.latest, "]/", g.window.min_duration, " p",
                    static_cast<int>(g.policy), " pri", g.priority, " st",
                    static_cast<int>(g.status), " step", g.step, " why:", g.reason, "\n");
  }
  for (const Ordering& o : plan.orderings) {
    absl::StrAppend(&out, "ordering c", o.constraint, " ", o.reason, "\n");
  }
  const stn::Network& n = plan.stn;
  absl::StrAppend(&out, "now ", n.now(), "\n");
  for (stn::TimepointId t = 0; t < n.num_timepoints(); ++t) {
    const stn::Bounds b = n.bounds(t);
    absl::StrAppend(&out, "tp ", t, " ", n.name(t), " [", b.lb, ",", b.ub, "]",
                    n.IsExecuted(t) ? " executed" : "", "\n");
  }
  for (stn::ConstraintId c = 0; c < n.num_constraint_ids(); ++c) {
    if (!n.IsActive(c)) {
      absl::StrAppend(&out, "c ", c, " inactive\n");
      continue;
    }
    const stn::Constraint& k = n.constraint(c);
    absl::StrAppend(&out, "c ", c, " ", k.from, "->", k.to, " [", k.min, ",", k.max, "] ", k.label,
                    "\n");
  }
  return out;
}

}  // namespace sextant::planner::replan
