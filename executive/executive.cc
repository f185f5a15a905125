#include "executive/executive.h"

#include <algorithm>
#include <utility>

#include "absl/strings/str_cat.h"
#include "executive/precedence.h"
#include "planner/task.h"

namespace sextant::executive {

using planner::StepKind;
using planner::StepStatus;

std::string_view DecisionReasonName(DecisionReason r) {
  switch (r) {
    case DecisionReason::kProactive:
      return "proactive";
    case DecisionReason::kLatestStartReached:
      return "latest start reached";
    case DecisionReason::kDeferred:
      return "deferred";
    case DecisionReason::kScheduled:
      return "scheduled";
    case DecisionReason::kMissionEnd:
      return "mission end";
  }
  return "deferred";
}

namespace {

absl::Status ValidatePlan(const planner::Plan& plan) {
  const int32_t num_tp = plan.stn.num_timepoints();
  for (size_t i = 0; i < plan.steps.size(); ++i) {
    const planner::Step& s = plan.steps[i];
    if (s.id != static_cast<StepId>(i)) {
      return absl::InvalidArgumentError(
          absl::StrCat("plan step ", i, " has id ", s.id, "; steps must be indexed by id"));
    }
    if (!s.active) continue;
    if (s.start < 0 || s.start >= num_tp || s.end < 0 || s.end >= num_tp) {
      return absl::InvalidArgumentError(absl::StrCat("plan step ", i, " refers to timepoint ",
                                                     s.start < 0 || s.start >= num_tp ? s.start
                                                                                      : s.end,
                                                     ", the STN has ", num_tp));
    }
    if (s.kind == StepKind::kGoal &&
        (s.goal < 0 || s.goal >= static_cast<planner::GoalId>(plan.goals.size()))) {
      return absl::InvalidArgumentError(
          absl::StrCat("plan goal step ", i, " refers to goal ", s.goal, ", the plan has ",
                       plan.goals.size()));
    }
    if (s.kind == StepKind::kAction && plan.task != nullptr &&
        (s.action < 0 || s.action >= static_cast<planner::ActionId>(plan.task->actions.size()))) {
      return absl::InvalidArgumentError(absl::StrCat("plan step ", i, " refers to action ",
                                                     s.action, ", the task has ",
                                                     plan.task->actions.size()));
    }
  }
  const StepId n = static_cast<StepId>(plan.steps.size());
  for (size_t i = 0; i < plan.links.size(); ++i) {
    const planner::CausalLink& l = plan.links[i];
    if (!l.active) continue;
    if (l.producer < 0 || l.producer >= n || l.consumer < 0 || l.consumer >= n) {
      return absl::InvalidArgumentError(absl::StrCat("plan causal link ", i, " joins steps ",
                                                     l.producer, " -> ", l.consumer,
                                                     ", the plan has ", n));
    }
  }
  return absl::OkStatus();
}

}  // namespace

std::string Executive::StepLabel(const planner::Plan& plan, StepId step) {
  if (step < 0 || step >= static_cast<StepId>(plan.steps.size())) {
    return absl::StrCat("timepoint-only (no step)");
  }
  const planner::Step& s = plan.steps[step];
  switch (s.kind) {
    case StepKind::kInitial:
      return "initial state";
    case StepKind::kTimedLiteral:
      return absl::StrCat("timed literal ", s.timed_literal);
    case StepKind::kGoal:
      if (s.goal >= 0 && s.goal < static_cast<planner::GoalId>(plan.goals.size())) {
        return absl::StrCat("goal ", plan.goals[s.goal].name);
      }
      return absl::StrCat("goal step ", step);
    case StepKind::kAction:
      if (plan.task != nullptr && s.action >= 0 &&
          s.action < static_cast<planner::ActionId>(plan.task->actions.size())) {
        return planner::ActionToString(plan.task->actions[s.action]);
      }
      return absl::StrCat("action step ", step);
  }
  return absl::StrCat("step ", step);
}

absl::StatusOr<std::unique_ptr<Executive>> Executive::Create(planner::Plan plan,
                                                             std::unique_ptr<PolicySearch> search,
                                                             ExecutiveOptions options) {
  if (search == nullptr) return absl::InvalidArgumentError("Executive::Create: no policy search");
  if (options.tick_period <= 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("Executive::Create: tick period must be positive, got ", options.tick_period));
  }
  if (absl::Status s = ValidatePlan(plan); !s.ok()) return s;
  return std::unique_ptr<Executive>(
      new Executive(std::move(plan), std::move(search), options));
}

Executive::Executive(planner::Plan plan, std::unique_ptr<PolicySearch> search,
                     ExecutiveOptions options)
    : plan_(std::move(plan)), search_(std::move(search)), options_(options) {
  Rebuild();
}

ExecutiveState Executive::ExportState() const {
  ExecutiveState s;
  s.pending = pending_;
  s.frontier.assign(frontier_.begin(), frontier_.end());
  s.queue = queue_;
  s.last_tick = last_tick_;
  s.last_now = last_now_;
  s.search = search_->ExportState();
  s.limits = limits_.ExportState();
  return s;
}

absl::StatusOr<std::unique_ptr<Executive>> Executive::Restore(
    planner::Plan plan, std::unique_ptr<PolicySearch> search, ExecutiveOptions options,
    ExecutiveState state) {
  absl::StatusOr<std::unique_ptr<Executive>> e =
      Create(std::move(plan), std::move(search), options);
  if (!e.ok()) return e.status();
  Executive& x = **e;
  const int32_t num_tp = x.plan_.stn.num_timepoints();
  if (state.pending.size() != static_cast<size_t>(num_tp)) {
    return absl::InvalidArgumentError(absl::StrCat("executive state: ", state.pending.size(),
                                                   " pending counts for ", num_tp,
                                                   " timepoints"));
  }
  for (TimepointId t : state.frontier) {
    if (t <= stn::kOrigin || t >= num_tp) {
      return absl::InvalidArgumentError(
          absl::StrCat("executive state: frontier timepoint ", t, " of ", num_tp));
    }
  }
  for (const Observation& o : state.queue) {
    if (o.step < 0 || o.step >= static_cast<StepId>(x.plan_.steps.size())) {
      return absl::InvalidArgumentError(
          absl::StrCat("executive state: queued observation of unknown step ", o.step));
    }
  }
  if (!x.search_->ImportState(state.search)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "executive state: the ", std::string(x.search_->name()), " search's state does not fit the plan"));
  }
  x.pending_ = std::move(state.pending);
  x.frontier_ = std::set<TimepointId>(state.frontier.begin(), state.frontier.end());
  x.queue_ = std::move(state.queue);
  x.last_tick_ = state.last_tick;
  x.last_now_ = state.last_now;
  x.limits_.ImportState(std::move(state.limits));
  return e;
}

TimepointRole Executive::role(TimepointId t) const {
  if (t < 0 || t >= static_cast<TimepointId>(info_.size())) return TimepointRole::kUnused;
  return info_[t].role;
}

void Executive::Rebuild() {
  const stn::Network& net = plan_.stn;
  const int32_t num_tp = net.num_timepoints();
  info_.assign(static_cast<size_t>(num_tp), TimepointInfo{});
  // Timepoints of inactive steps are unused; a later active owner wins over an inactive one.
  std::vector<bool> owned(static_cast<size_t>(num_tp), false);
  for (const planner::Step& s : plan_.steps) {
    const TimepointId tps[2] = {s.start, s.end};
    for (int k = 0; k < 2; ++k) {
      const TimepointId t = tps[k];
      if (t == stn::kOrigin) continue;
      if (!s.active) {
        if (!owned[t]) info_[t].role = TimepointRole::kUnused;
        continue;
      }
      owned[t] = true;
      TimepointInfo& ti = info_[t];
      ti.step = s.id;
      ti.happening = k == 0 ? Happening::kStart : Happening::kEnd;
      switch (s.kind) {
        case StepKind::kInitial:
        case StepKind::kTimedLiteral:
          ti.role = TimepointRole::kScheduled;
          break;
        case StepKind::kGoal:
          ti.role = TimepointRole::kControllable;
          break;
        case StepKind::kAction: {
          if (k == 0 || s.start == s.end) {
            ti.role = TimepointRole::kControllable;
            ti.happening = Happening::kStart;
            break;
          }
          bool flexible = false;
          if (plan_.task != nullptr && s.action >= 0 &&
              s.action < static_cast<planner::ActionId>(plan_.task->actions.size())) {
            const planner::GroundAction& a = plan_.task->actions[s.action];
            // A contingent duration is nature's: its end is only observed.
            flexible = a.min_duration < a.max_duration && !a.contingent;
          }
          ti.role = options_.end_control == EndControl::kControllableIfFlexible && flexible
                        ? TimepointRole::kControllable
                        : TimepointRole::kContingent;
          break;
        }
      }
    }
  }
  if (num_tp > 0) info_[stn::kOrigin].role = TimepointRole::kUnused;

  // The "must not come after" relation from the active constraints.
  const std::vector<std::pair<TimepointId, TimepointId>> edges =
      MustPrecede(net, [&](TimepointId before, TimepointId after) {
        if (info_[before].role == TimepointRole::kUnused && before != stn::kOrigin) return false;
        return info_[after].role != TimepointRole::kUnused;
      });
  succ_begin_.assign(static_cast<size_t>(num_tp) + 1, 0);
  for (const auto& e : edges) ++succ_begin_[e.first + 1];
  for (int32_t i = 0; i < num_tp; ++i) succ_begin_[i + 1] += succ_begin_[i];
  succ_.assign(edges.size(), 0);
  {
    std::vector<int32_t> fill(succ_begin_.begin(), succ_begin_.end() - 1);
    for (const auto& e : edges) succ_[fill[e.first]++] = e.second;
  }
  pending_.assign(static_cast<size_t>(num_tp), 0);
  for (const auto& e : edges) {
    if (!net.IsExecuted(e.first) && e.first != stn::kOrigin) ++pending_[e.second];
  }
  frontier_.clear();
  for (TimepointId t = 1; t < num_tp; ++t) {
    if (info_[t].role == TimepointRole::kUnused || net.IsExecuted(t)) continue;
    if (pending_[t] == 0) frontier_.insert(t);
  }
  search_->Bind(&plan_);
  if (options_.dynamic_control) {
    limits_.Reset(plan_,
                  options_.observation_delay >= 0 ? options_.observation_delay
                                                  : options_.tick_period,
                  options_.fold_executed, options_.incremental_dc);
  }
}

stn::Bounds Executive::DispatchWindow(TimepointId t) {
  if (t < 0 || t >= plan_.stn.num_timepoints()) return stn::Bounds{};
  if (plan_.stn.IsExecuted(t) || role(t) != TimepointRole::kControllable) {
    return plan_.stn.bounds(t);
  }
  return Window(t, nullptr);
}

stn::Bounds Executive::Window(TimepointId t, DispatchLimits::Hold* hold) {
  stn::Bounds b = plan_.stn.bounds(t);
  if (!options_.dynamic_control || !limits_.has_links() || !limits_.Active(plan_)) return b;
  b.lb = std::max(b.lb, limits_.Earliest(t));
  b.ub = std::min(b.ub, limits_.Latest(t));
  const DispatchLimits::Hold h = limits_.WaitOf(plan_, t);
  if (h.until > b.lb) {
    b.lb = h.until;
    if (hold != nullptr) *hold = h;
  }
  return b;
}

void Executive::OnExecuted(TimepointId t, std::vector<TimepointId>* newly_enabled) {
  frontier_.erase(t);
  limits_.Invalidate();
  const TimepointInfo& ti = info_[t];
  if (ti.step >= 0) {
    planner::Step& s = plan_.steps[ti.step];
    const bool start = t == s.start;
    const bool end = t == s.end;
    if (start && s.status == StepStatus::kPlanned) s.status = StepStatus::kStarted;
    if (end && plan_.stn.IsExecuted(s.start) && s.status != StepStatus::kFailed) {
      s.status = StepStatus::kFinished;
      if (s.kind == StepKind::kGoal && s.goal >= 0 &&
          s.goal < static_cast<planner::GoalId>(plan_.goals.size())) {
        planner::MarkAchieved(plan_, s.goal, plan_.stn.lb(s.start));
      }
    }
  }
  for (int32_t i = succ_begin_[t]; i < succ_begin_[t + 1]; ++i) {
    const TimepointId u = succ_[i];
    if (--pending_[u] == 0 && !plan_.stn.IsExecuted(u)) {
      frontier_.insert(u);
      if (newly_enabled != nullptr) newly_enabled->push_back(u);
    }
  }
}

absl::Status Executive::ReplacePlan(planner::Plan plan) {
  planner::Plan retired;
  return ReplacePlan(std::move(plan), &retired);
}

absl::Status Executive::ReplacePlan(planner::Plan plan, planner::Plan* retired) {
  if (plan.version <= plan_.version) {
    return absl::InvalidArgumentError(absl::StrCat("plan version ", plan.version,
                                                   " is not newer than the current version ",
                                                   plan_.version));
  }
  if (absl::Status s = ValidatePlan(plan); !s.ok()) return s;
  if (plan.stn.now() < plan_.stn.now()) {
    return absl::InvalidArgumentError(
        absl::StrCat("plan version ", plan.version, " is at time ", T(plan.stn.now()),
                     ", before the executive's now ", T(plan_.stn.now()),
                     "; a new version must be built on the executing plan"));
  }
  *retired = std::exchange(plan_, std::move(plan));
  Rebuild();  // roles, enabling and every search cache belong to the old version
  return absl::OkStatus();
}

absl::StatusOr<planner::GoalId> Executive::RecordGoal(planner::Goal goal) {
  if (goal.step >= 0 || goal.status == planner::GoalStatus::kAdmitted) {
    return absl::InvalidArgumentError(
        absl::StrCat("goal ", goal.name, " is in the plan; only a goal outside it is recorded"));
  }
  goal.id = static_cast<planner::GoalId>(plan_.goals.size());
  plan_.goals.push_back(std::move(goal));
  return plan_.goals.back().id;
}

absl::Status Executive::Observe(const Observation& o) {
  if (o.step < 0 || o.step >= static_cast<StepId>(plan_.steps.size())) {
    return absl::InvalidArgumentError(absl::StrCat("observation of unknown step ", o.step,
                                                   "; the plan has ", plan_.steps.size()));
  }
  const planner::Step& s = plan_.steps[o.step];
  if (!s.active) {
    return absl::InvalidArgumentError(
        absl::StrCat("observation of step ", o.step, " (", StepLabel(plan_, o.step),
                     "), which is no longer in the plan"));
  }
  if (s.kind != StepKind::kAction) {
    return absl::InvalidArgumentError(
        absl::StrCat("observation of step ", o.step, " (", StepLabel(plan_, o.step),
                     "), which is not an action"));
  }
  queue_.push_back(o);
  return absl::OkStatus();
}

absl::Status Executive::Apply(const Observation& o) {
  const std::string what = absl::StrCat("step ", o.step, " (", StepLabel(plan_, o.step), ")");
  if (o.step >= static_cast<StepId>(plan_.steps.size()) || !plan_.steps[o.step].active) {
    return absl::FailedPreconditionError(
        absl::StrCat("observation of ", what, " no longer applies: the step left the plan"));
  }
  planner::Step& s = plan_.steps[o.step];
  if (o.kind == ObservationKind::kFailed) {
    s.status = StepStatus::kFailed;
    return absl::OkStatus();
  }
  const TimepointId t = o.kind == ObservationKind::kStarted ? s.start : s.end;
  if (plan_.stn.IsExecuted(t)) {
    if (plan_.stn.lb(t) == o.at) return absl::OkStatus();  // a confirmation of what we did
    return absl::FailedPreconditionError(
        absl::StrCat(what, " observed ", o.kind == ObservationKind::kStarted ? "started" : "ended",
                     " at ", T(o.at), " but that timepoint was already executed at ",
                     T(plan_.stn.lb(t))));
  }
  if (o.kind == ObservationKind::kEnded && !plan_.stn.IsExecuted(s.start)) {
    // The vehicle's report of an end implies its start: record the start first, at the latest
    // time it can have had.
    return absl::FailedPreconditionError(
        absl::StrCat(what, " observed ended at ", T(o.at), " but it was never started"));
  }
  stn::Conflict conflict;
  if (absl::Status st = plan_.stn.Execute(t, o.at, &conflict); !st.ok()) {
    return absl::FailedPreconditionError(absl::StrCat(
        "observation: ", what, " ", o.kind == ObservationKind::kStarted ? "started" : "ended",
        " at ", T(o.at), " contradicts the plan: ", st.message()));
  }
  OnExecuted(t, nullptr);
  return absl::OkStatus();
}

absl::StatusOr<TickResult> Executive::Tick(const executive::Tick& tick) {
  if (tick.now < last_now_ || tick.index < last_tick_) {
    return absl::InvalidArgumentError(absl::StrCat("tick ", tick.index, " at ", T(tick.now),
                                                   " is earlier than the previous tick ",
                                                   last_tick_, " at ", T(last_now_)));
  }
  TickResult result;
  result.tick = tick;

  // 1. Observations, in time order (stable for equal times: arrival order).
  std::vector<Observation> obs;
  obs.swap(queue_);
  std::stable_sort(obs.begin(), obs.end(),
                   [](const Observation& a, const Observation& b) { return a.at < b.at; });
  for (const Observation& o : obs) {
    if (o.at > tick.now) {
      queue_.push_back(o);  // from the future of this tick: keep it for its tick
      continue;
    }
    if (o.kind == ObservationKind::kFailed && o.step >= 0 &&
        o.step < static_cast<StepId>(plan_.steps.size())) {
      result.failed.push_back(o.step);
    }
    absl::Status s = Apply(o);
    if (!s.ok()) result.errors.push_back(s);
    result.observations.push_back({o, std::move(s)});
  }

  // 2. Now.
  absl::StatusOr<std::vector<stn::Network::Overdue>> overdue = plan_.stn.AdvanceNow(tick.now);
  if (!overdue.ok()) return overdue.status();
  result.overdue = *std::move(overdue);
  last_tick_ = tick.index;
  last_now_ = tick.now;
  if (!tick.decide) return result;

  // 3. Time-dependent searches refresh.
  search_->BeginTick();

  // 4. Algorithm 1 over the enabled timepoints, in id order, then those they enable.
  std::vector<TimepointId> work(frontier_.begin(), frontier_.end());
  auto drain = [&](size_t from) {
    for (size_t i = from; i < work.size(); ++i) {
      std::vector<TimepointId> newly_enabled;
      Decide(work[i], tick, &result, &newly_enabled);
      std::sort(newly_enabled.begin(), newly_enabled.end());
      work.insert(work.end(), newly_enabled.begin(), newly_enabled.end());
    }
  };
  drain(0);
  // A dispatch lowers the upper bounds of what must come after or close to it: a timepoint that
  // was told to wait earlier in this tick may now have reached its latest time. Decide those
  // again (their wait is replaced by the dispatch) until nothing changes.
  for (bool changed = true; changed;) {
    changed = false;
    for (size_t i = 0; i < result.decisions.size(); ++i) {
      Decision& w = result.decisions[i];
      if (w.action != DecisionAction::kWait || plan_.stn.IsExecuted(w.timepoint)) continue;
      if (Window(w.timepoint, nullptr).ub >= stn::AddTime(tick.now, options_.tick_period)) {
        continue;
      }
      const TimepointId t = w.timepoint;
      const size_t before = result.decisions.size();
      const size_t from = work.size();
      std::vector<TimepointId> newly_enabled;
      Decide(t, tick, &result, &newly_enabled);
      if (result.decisions.size() > before) {
        // Decide appended the new decision: it takes the place of the wait.
        result.decisions[i] = std::move(result.decisions.back());
        result.decisions.pop_back();
        changed = true;
      }
      std::sort(newly_enabled.begin(), newly_enabled.end());
      work.insert(work.end(), newly_enabled.begin(), newly_enabled.end());
      drain(from);
    }
  }

  // 5. The end of the mission: nothing is left that will ever be executed, so the goals whose
  // steps are still open (deferred without a deadline: "hold it until the end") hold now, at
  // the end. Their steps are closed and the goals recorded achieved; an open goal step stays
  // only when it waits on a failed step (it is then not in the frontier).
  // Done() is asked once: closing a goal's start gives its end a finite latest time (now), and
  // that end must be closed in the same pass.
  for (bool closing = Done(); closing;) {
    std::vector<TimepointId> open;
    for (TimepointId t : frontier_) {
      const TimepointInfo& ti = info_[t];
      if (ti.step >= 0 && plan_.steps[ti.step].kind == StepKind::kGoal &&
          plan_.steps[ti.step].status != StepStatus::kFailed) {
        open.push_back(t);
      }
    }
    closing = !open.empty();
    for (TimepointId t : open) {
      const stn::Bounds b = plan_.stn.bounds(t);
      Decision d;
      d.tick = tick.index;
      d.now = tick.now;
      d.step = info_[t].step;
      d.happening = info_[t].happening;
      d.timepoint = t;
      d.at = std::max(tick.now, b.lb);
      d.latest = b.ub;
      d.action = DecisionAction::kDispatch;
      d.reason = DecisionReason::kMissionEnd;
      d.policy = search_->PolicyFor(d.step, d.happening);
      stn::Conflict conflict;
      if (absl::Status st = plan_.stn.Execute(t, d.at, &conflict); !st.ok()) {
        result.errors.push_back(absl::FailedPreconditionError(
            absl::StrCat("closing ", StepLabel(plan_, d.step), " at the end of the mission: ",
                         st.message())));
        return result;
      }
      if (options_.explain) d.explanation = Explain(d);
      result.decisions.push_back(std::move(d));
      std::vector<TimepointId> newly_enabled;
      OnExecuted(t, &newly_enabled);
    }
  }
  return result;
}

void Executive::Decide(TimepointId t, const executive::Tick& tick, TickResult* result,
                       std::vector<TimepointId>* newly_enabled) {
  stn::Network& net = plan_.stn;
  if (net.IsExecuted(t)) return;
  const TimepointInfo& ti = info_[t];
  if (ti.role == TimepointRole::kContingent || ti.role == TimepointRole::kUnused) return;
  // The STN's bounds, or the narrower window of the dynamic execution strategy when the plan
  // has contingent steps (its latest time leaves room for their longest durations; a wait
  // holds it until a contingent end is seen).
  DispatchLimits::Hold hold;
  const stn::Bounds b = ti.role == TimepointRole::kScheduled ? net.bounds(t) : Window(t, &hold);
  // Possible before the next tick? Then it is decided now, and a dispatch happens at its
  // earliest time within this tick's period (max(now, lb)): with a coarse tick over a fine
  // plan resolution, waiting for the tick after lb could miss a latest time in between.
  const Time next_tick = stn::AddTime(tick.now, options_.tick_period);
  if (ti.step >= 0 && plan_.steps[ti.step].status == StepStatus::kFailed) return;
  const bool held = hold.until > -stn::kInfinity && hold.until >= next_tick;
  if (b.lb >= next_tick && !held) return;  // not yet: its earliest time is after this period
  Decision d;
  d.tick = tick.index;
  d.now = tick.now;
  d.step = ti.step;
  d.happening = ti.happening;
  d.timepoint = t;
  d.latest = b.ub;
  if (held && b.ub >= next_tick) {
    // A wait of the strategy: not before the contingent end is seen (or its time is up).
    d.at = tick.now;
    d.action = DecisionAction::kWait;
    d.reason = DecisionReason::kDeferred;
    d.waits_for_step = info_[hold.contingent].step;
    d.wait_until = hold.until;
    d.policy = search_->PolicyFor(ti.step, ti.happening);
    if (options_.explain) {
      d.path = search_->ExplainPath(ti.step, ti.happening);
      d.explanation = Explain(d);
    }
    result->decisions.push_back(std::move(d));
    return;
  }
  // A deadline the strategy cannot wait past beats a wait (never in a controllable plan).
  const Time at = std::max(tick.now, held ? net.lb(t) : b.lb);
  d.at = at;
  if (ti.role == TimepointRole::kScheduled) {
    d.action = DecisionAction::kDispatch;
    d.reason = DecisionReason::kScheduled;
  } else {
    d.policy = search_->PolicyFor(ti.step, ti.happening);
    if (d.policy.policy == Policy::kEarliestStart) {
      d.action = DecisionAction::kDispatch;
      d.reason = DecisionReason::kProactive;
    } else if (b.ub < next_tick) {
      d.action = DecisionAction::kDispatch;
      d.reason = DecisionReason::kLatestStartReached;
    } else {
      d.action = DecisionAction::kWait;
      d.reason = DecisionReason::kDeferred;
    }
    if (options_.explain) d.path = search_->ExplainPath(ti.step, ti.happening);
  }
  if (d.action == DecisionAction::kDispatch) {
    stn::Conflict conflict;
    if (absl::Status s = net.Execute(t, at, &conflict); !s.ok()) {
      result->errors.push_back(absl::FailedPreconditionError(
          absl::StrCat("dispatching ", StepLabel(plan_, ti.step), " (timepoint ", t, ") at ",
                       T(at), " failed: ", s.message())));
      result->refused.push_back({ti.step, ti.happening, t, at, net.ub(t)});
      return;
    }
  }
  if (options_.explain) d.explanation = Explain(d);
  const bool dispatched = d.action == DecisionAction::kDispatch;
  result->decisions.push_back(std::move(d));
  if (dispatched) OnExecuted(t, newly_enabled);
}

std::string Executive::Explain(const Decision& d) const {
  std::string what = absl::StrCat(d.happening == Happening::kStart ? "start of " : "end of ",
                                  StepLabel(plan_, d.step));
  if (d.reason == DecisionReason::kScheduled) return absl::StrCat(what, ": at its time");
  if (d.reason == DecisionReason::kMissionEnd) {
    return absl::StrCat(what, ": the mission is complete, the goal holds at its end");
  }
  std::string why;
  const PolicyDecision& p = d.policy;
  switch (p.source) {
    case PolicySource::kOwn:
      why = absl::StrCat(std::string(PolicyName(p.policy)), " of goal ", plan_.goals[p.goal].name, " itself");
      break;
    case PolicySource::kGoal:
    case PolicySource::kTight:
    case PolicySource::kNotTight: {
      why = absl::StrCat(std::string(PolicyName(p.policy)), " from goal ", plan_.goals[p.goal].name);
      if (p.source == PolicySource::kTight) absl::StrAppend(&why, " (goal waits on it)");
      if (p.source == PolicySource::kNotTight) {
        absl::StrAppend(&why, " (leads to an EARLIEST_START goal that does not wait on it)");
      }
      if (!d.path.empty()) {
        absl::StrAppend(&why, " via ");
        for (size_t i = 0; i < d.path.size(); ++i) {
          absl::StrAppend(&why, i == 0 ? "" : " -> ", StepLabel(plan_, d.path[i]));
        }
      }
      break;
    }
    case PolicySource::kDefault:
      why = absl::StrCat("default ", std::string(PolicyName(p.policy)), ": no goal reached");
      break;
    case PolicySource::kBaseline:
      why = absl::StrCat(std::string(PolicyName(p.policy)), " for every step");
      break;
  }
  switch (d.reason) {
    case DecisionReason::kProactive:
      return absl::StrCat(what, ": dispatch now, ", why);
    case DecisionReason::kLatestStartReached:
      return absl::StrCat(what, ": dispatch now, latest start reached (", T(d.latest), "); ", why);
    case DecisionReason::kDeferred:
      if (d.waits_for_step >= 0) {
        return absl::StrCat(what, ": wait for the end of ", StepLabel(plan_, d.waits_for_step),
                            d.wait_until < stn::kInfinity
                                ? absl::StrCat(" or until ", T(d.wait_until))
                                : std::string(),
                            " (dynamic control: going earlier could break a constraint if it "
                            "ends late); ",
                            why);
      }
      return absl::StrCat(what, ": wait until ", T(d.latest),
                          d.latest < plan_.stn.ub(d.timepoint)
                              ? " (leaving room for the longest contingent durations)"
                              : "",
                          "; ", why);
    case DecisionReason::kScheduled:
    case DecisionReason::kMissionEnd:
      break;
  }
  return what;
}

bool Executive::Done() {
  // Every open timepoint that is not enabled waits, directly or not, on one in the frontier, so
  // the frontier decides: done when each of its members waits forever.
  for (TimepointId t : frontier_) {
    const TimepointInfo& ti = info_[t];
    if (ti.step >= 0 && plan_.steps[ti.step].status == StepStatus::kFailed) continue;
    if (ti.role != TimepointRole::kControllable) return false;
    if (plan_.stn.ub(t) < stn::kInfinity) return false;
    if (search_->PolicyFor(ti.step, ti.happening).policy == Policy::kEarliestStart) return false;
  }
  return true;
}

}  // namespace sextant::executive
