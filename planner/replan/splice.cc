#include "planner/replan/splice.h"

#include <algorithm>
#include <map>
#include <memory>
#include <set>
#include <utility>

#include "absl/strings/str_cat.h"
#include "planner/pop/plan_builder.h"
#include "planner/pop/planner.h"

namespace sextant::planner::replan {
namespace {

using pop::AddCausalLink;
using pop::AddOrdering;
using pop::LinkConsumerPoint;
using pop::LinkEnd;
using pop::StepName;
using pop::Threatens;
using pop::TimepointOf;

constexpr char kGoalPrefix[] = "#replan-goal-";

bool Contains(const std::vector<FactId>& v, FactId f) {
  return std::find(v.begin(), v.end(), f) != v.end();
}

// Orderings a splice has put into the plan (its sub-plan's causal links and orderings, and
// those its threat checks add), none of which it removes: a path along them from a to b is a
// proof that a is at least the path's separations before b, whatever else the network holds.
// On a long plan most threats the splice checks are ordered so, a few hops apart (a step after
// the one before it on the same fact), where the network's distance search from b would visit
// every timepoint that may have to come before it.
class KnownOrder {
 public:
  void Add(stn::TimepointId from, stn::TimepointId to, Time separation) {
    if (from < 0 || to < 0 || from == to || separation < 0) return;
    const size_t need = static_cast<size_t>(std::max(from, to)) + 1;
    if (after_.size() < need) after_.resize(need);
    after_[from].push_back({to, separation});
  }
  // Whether such a path of at most kHops orderings leads from a to b, adding up to >= eps
  // (a bounded look: false says nothing).
  bool Proves(stn::TimepointId a, stn::TimepointId b, Time eps) const {
    int64_t budget = kVisits;
    return Reach(a, b, eps, 0, kHops, budget);
  }

 private:
  static constexpr int kHops = 3;
  static constexpr int64_t kVisits = 64;
  bool Reach(stn::TimepointId x, stn::TimepointId b, Time eps, Time sum, int hops,
             int64_t& budget) const {
    if (x == b) return sum >= eps;
    if (hops == 0 || static_cast<size_t>(x) >= after_.size()) return false;
    for (const auto& [y, separation] : after_[x]) {
      if (--budget < 0) return false;
      if (Reach(y, b, eps, sum + separation, hops - 1, budget)) return true;
    }
    return false;
  }
  std::vector<std::vector<std::pair<stn::TimepointId, Time>>> after_;
};

// Whether `a` is certainly at least `eps` before `b`: by the bounds first (cheap), then by the
// orderings the splice knows of (`known`, may be null), then by the network's distance.
bool SurelyBefore(const stn::Network& n, stn::TimepointId a, stn::TimepointId b, Time eps,
                  const KnownOrder* known = nullptr) {
  const stn::Bounds ba = n.bounds(a), bb = n.bounds(b);
  if (ba.ub < stn::kInfinity && bb.lb > -stn::kInfinity && ba.ub + eps <= bb.lb) return true;
  // Surely not when a schedule the network allows has `a` less than eps before `b`: the
  // earliest one (every timepoint at its lower bound) and the latest one (at its upper bound)
  // are such schedules, and the distance from b to a is at least t(a) - t(b) in each. The
  // answer is the search's; it is spared the search, which from b visits every timepoint that
  // may have to come before it (on a chain of steps, much of the plan) for each threat checked.
  if (ba.lb > -stn::kInfinity && bb.lb > -stn::kInfinity && ba.lb - bb.lb > -eps) return false;
  if (ba.ub < stn::kInfinity && bb.ub < stn::kInfinity && ba.ub - bb.ub > -eps) return false;
  if (known != nullptr && known->Proves(a, b, eps)) return true;
  return n.DistanceCapped(b, a, 1 - eps) <= -eps;
}

const Goal* GoalOfStep(const Plan& plan, StepId s) {
  const Step& st = plan.steps[s];
  if (st.kind != StepKind::kGoal || st.goal < 0) return nullptr;
  return &plan.goals[st.goal];
}

// Protects `link` from the happening (threat, at): the threat goes epsilon before the producer
// or epsilon after the link's end (not after an end goal: it must hold at the end).
absl::Status Protect(Plan& plan, const CausalLink& link, StepId threat, Happening at,
                     bool prefer_before, KnownOrder* known = nullptr) {
  const stn::TimepointId t = TimepointOf(plan, threat, at);
  const stn::TimepointId producer = TimepointOf(plan, link.producer, link.produced_at);
  const stn::TimepointId until = LinkEnd(plan, link);
  if (t == until || t == producer) return absl::OkStatus();
  const Time eps = plan.task->epsilon;
  // A fact sourced from an observation (or the initial state) with an executed deleter before:
  // the state already accounts for the deletion.
  if (plan.steps[link.producer].kind == StepKind::kInitial && plan.stn.IsExecuted(t)) {
    return absl::OkStatus();
  }
  if (SurelyBefore(plan.stn, t, producer, eps, known) ||
      SurelyBefore(plan.stn, until, t, eps, known)) {
    return absl::OkStatus();
  }
  const Goal* g = GoalOfStep(plan, link.consumer);
  const bool allow_after = g == nullptr || !IsEndGoal(*g);
  const std::string fact_name = FactToString(plan.task->facts[link.fact]);
  const std::string why = absl::StrCat("threat: ", StepName(plan, threat), " would ",
                                       link.positive ? "delete " : "add ", fact_name,
                                       " needed from ", StepName(plan, link.producer), " to ",
                                       StepName(plan, link.consumer));
  std::string last;
  for (int attempt = 0; attempt < 2; ++attempt) {
    const bool before = (attempt == 0) == prefer_before;
    if (before && plan.steps[link.producer].kind == StepKind::kInitial) continue;
    if (!before && !allow_after) continue;
    absl::StatusOr<int32_t> o = before ? AddOrdering(plan, t, producer, eps, why)
                                       : AddOrdering(plan, until, t, eps, why);
    if (o.ok()) {
      if (known != nullptr) {
        before ? known->Add(t, producer, eps) : known->Add(until, t, eps);
      }
      return absl::OkStatus();
    }
    last = std::string(o.status().message());
  }
  return absl::FailedPreconditionError(
      absl::StrCat(why, ", and it can be ordered neither before nor after", last.empty() ? "" : ": ",
                   last));
}

struct Happen {
  StepId step;
  Happening at;
};

// How a happening touches a fact (bits).
constexpr uint8_t kRead = 1, kAdd = 2, kDel = 4;
struct Touch {
  StepId step;
  Happening at;
  uint8_t kind;
};

// Two touches of one fact interfere when one changes it and the other reads it, or one adds
// and the other deletes it (PDDL 2.1 mutual exclusion).
bool Interfere(uint8_t a, uint8_t b) {
  const bool a_changes = (a & (kAdd | kDel)) != 0, b_changes = (b & (kAdd | kDel)) != 0;
  return (a_changes && (b & kRead)) || (b_changes && (a & kRead)) ||
         ((a & kAdd) && (b & kDel)) || ((a & kDel) && (b & kAdd));
}

// The facts a happening reads, adds and deletes (conditions at that instant only). What it
// reads is what VAL's mutex rule reads (MutexReads: every literal the written condition
// mentions, not only those left after the ADL compilation), so that a splice keeps apart what
// the validator would refuse to see together.
void Touches(const Plan& plan, const Step& s, Happening at, std::vector<FactId>& pre,
             std::vector<FactId>& add, std::vector<FactId>& del) {
  pre.clear();
  add.clear();
  del.clear();
  if (s.kind == StepKind::kTimedLiteral) {
    const TimedLiteral& til = plan.task->timed_literals[s.timed_literal];
    (til.positive ? add : del).push_back(til.fact);
    return;
  }
  if (s.kind != StepKind::kAction) return;
  const GroundAction& a = plan.task->actions[s.action];
  pre = MutexReads(a, at == Happening::kEnd);
  if (at == Happening::kStart) {
    add = a.start_add;
    del = a.start_del;
  } else {
    add = a.end_add;
    del = a.end_del;
  }
}

// Moves the step just appended (the last one: nothing refers to its id yet but its goal) into
// the inactive step `into`, which is active again under its old id with the new timepoints.
StepId TakeBack(Plan& plan, StepId into) {
  Step s = plan.steps.back();
  plan.steps.pop_back();
  s.id = into;
  if (s.kind == StepKind::kGoal) plan.goals[s.goal].step = into;
  plan.steps[into] = s;
  return into;
}

}  // namespace

std::vector<TakenOut> WithScheduledStarts(const Plan& plan, const std::vector<StepId>& steps) {
  std::vector<TakenOut> out;
  out.reserve(steps.size());
  for (StepId id : steps) out.push_back({id, plan.stn.lb(plan.steps[id].start)});
  return out;
}

bool IsEndGoal(const Goal& goal) { return goal.window.latest >= stn::kInfinity; }

absl::Status AttachGoalStep(Plan& plan, GoalId goal_id) {
  absl::Status s = pop::AddGoalStep(plan, goal_id);
  if (s.ok() || !absl::IsFailedPrecondition(s)) return s;
  return absl::FailedPreconditionError(absl::StrCat("the window of goal ", plan.goals[goal_id].name,
                                                    " cannot fit: ", s.message()));
}

absl::Status ReuseProducer(Plan& plan, GoalId goal_id) {
  const Goal goal = plan.goals[goal_id];
  const Task& task = *plan.task;
  std::vector<std::pair<Time, Happen>> candidates;
  const bool in_init = std::binary_search(task.init.begin(), task.init.end(), goal.fact);
  if (in_init == goal.positive) candidates.push_back({0, {0, Happening::kStart}});
  for (const Step& s : plan.steps) {
    if (!s.active || s.status == StepStatus::kFailed) continue;
    for (Happening at : {Happening::kStart, Happening::kEnd}) {
      if (s.kind == StepKind::kAction) {
        const GroundAction& a = task.actions[s.action];
        const auto& add = at == Happening::kStart ? a.start_add : a.end_add;
        const auto& del = at == Happening::kStart ? a.start_del : a.end_del;
        if (goal.positive ? !Contains(add, goal.fact) : !Contains(del, goal.fact)) continue;
      } else if (s.kind == StepKind::kTimedLiteral && at == Happening::kStart) {
        const TimedLiteral& til = task.timed_literals[s.timed_literal];
        if (til.fact != goal.fact || til.positive != goal.positive) continue;
      } else {
        continue;
      }
      candidates.push_back({ScheduledTime(plan, TimepointOf(plan, s.id, at)), {s.id, at}});
    }
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::string last = "nothing in the plan produces it";
  int tries = 0;
  for (const auto& [time, h] : candidates) {
    if (++tries > 8) break;
    const size_t links = plan.links.size();
    const size_t orderings = plan.orderings.size();
    const stn::Network::Checkpoint cp = plan.stn.MakeCheckpoint();
    absl::Status st = AddCausalLink(plan, h.step, h.at, goal.fact, goal.positive, goal.step,
                                    ConditionKind::kGoal)
                          .status();
    if (st.ok()) {
      const CausalLink link = plan.links.back();
      for (const Step& s : plan.steps) {
        if (!st.ok()) break;
        if (!s.active || s.id == goal.step) continue;
        for (Happening at : {Happening::kStart, Happening::kEnd}) {
          if (s.kind == StepKind::kTimedLiteral && at == Happening::kEnd) continue;
          if (!Threatens(plan, s.id, at, goal.fact, goal.positive)) continue;
          st = Protect(plan, link, s.id, at, ScheduledTime(plan, TimepointOf(plan, s.id, at)) <
                                                 time);
          if (!st.ok()) break;
        }
      }
    }
    if (st.ok()) {
      (void)plan.stn.Release(cp);
      return absl::OkStatus();
    }
    last = std::string(st.message());
    (void)plan.stn.Undo(cp);
    (void)plan.stn.Release(cp);
    plan.links.resize(links);
    plan.orderings.resize(orderings);
  }
  return absl::FailedPreconditionError(
      absl::StrCat("no existing producer of ", goal.name, " fits: ", last));
}

std::vector<Time> QuiescentCuts(const Plan& plan, Time now) {
  std::vector<std::pair<Time, Time>> intervals;
  std::vector<Time> candidates = {now};
  for (const Step& s : plan.steps) {
    if (!s.active || s.kind != StepKind::kAction) continue;
    const Time a = ScheduledTime(plan, s.start);
    const Time b = ScheduledTime(plan, s.end);
    intervals.push_back({a, b});
    if (b >= now) candidates.push_back(b);
  }
  std::sort(intervals.begin(), intervals.end());
  std::sort(candidates.begin(), candidates.end());
  candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
  std::vector<Time> out;
  size_t i = 0;
  Time max_end = -stn::kInfinity;
  for (Time c : candidates) {
    // Intervals starting at or before c; c is quiescent when none of them ends after it.
    while (i < intervals.size() && intervals[i].first <= c) {
      max_end = std::max(max_end, intervals[i].second);
      ++i;
    }
    if (max_end <= c) out.push_back(c);
  }
  return out;
}

std::vector<Time> RankCuts(const Plan& plan, const std::vector<Time>& cuts, const Goal& goal) {
  const Task& task = *plan.task;
  // The start conditions of each achiever of the goal's fact.
  std::vector<const std::vector<FactId>*> achievers;
  for (const GroundAction& a : task.actions) {
    const auto& eff = goal.positive ? a.end_add : a.end_del;
    const auto& eff2 = goal.positive ? a.start_add : a.start_del;
    if (Contains(eff, goal.fact) || Contains(eff2, goal.fact)) achievers.push_back(&a.start_pos);
  }
  struct Ev {
    Time time;
    StepId step;
    Happening at;
  };
  std::vector<Ev> events;
  for (const Step& s : plan.steps) {
    if (!s.active) continue;
    if (s.kind == StepKind::kTimedLiteral) events.push_back({plan.stn.lb(s.start), s.id, Happening::kStart});
    if (s.kind != StepKind::kAction) continue;
    events.push_back({plan.stn.lb(s.start), s.id, Happening::kStart});
    events.push_back({plan.stn.lb(s.end), s.id, Happening::kEnd});
  }
  std::sort(events.begin(), events.end(), [](const Ev& a, const Ev& b) {
    return a.time != b.time ? a.time < b.time : a.step != b.step ? a.step < b.step : a.at < b.at;
  });
  std::vector<uint8_t> holds(task.facts.size(), 0);
  for (FactId f : task.init) holds[f] = 1;
  std::vector<FactId> pre, add, del;
  std::vector<std::pair<int, Time>> scored;
  size_t i = 0;
  for (Time cut : cuts) {
    while (i < events.size() && events[i].time <= cut) {
      size_t j = i;
      while (j < events.size() && events[j].time == events[i].time) ++j;
      for (size_t k = i; k < j; ++k) {
        Touches(plan, plan.steps[events[k].step], events[k].at, pre, add, del);
        if (events[k].at == Happening::kEnd && plan.steps[events[k].step].status == StepStatus::kFailed) continue;
        for (FactId f : del) holds[f] = 0;
      }
      for (size_t k = i; k < j; ++k) {
        Touches(plan, plan.steps[events[k].step], events[k].at, pre, add, del);
        if (events[k].at == Happening::kEnd && plan.steps[events[k].step].status == StepStatus::kFailed) continue;
        for (FactId f : add) holds[f] = 1;
      }
      i = j;
    }
    int best = 0;
    for (const std::vector<FactId>* p : achievers) {
      int n = 0;
      for (FactId f : *p) n += holds[f];
      best = std::max(best, n);
    }
    scored.push_back({-best, cut});
  }
  std::stable_sort(scored.begin(), scored.end());
  std::vector<Time> out;
  for (const auto& [score, cut] : scored) out.push_back(cut);
  return out;
}

absl::Status SpliceAt(Plan& plan, const std::vector<FactObservation>& observations, Time cut,
                      const std::vector<GoalId>& goals, const SpliceOptions& options,
                      int64_t* expanded, const std::vector<TakenOut>* reusable) {
  const Task& task = *plan.task;
  const int32_t nf = static_cast<int32_t>(task.facts.size());
  std::vector<Time> sched(plan.stn.num_timepoints());
  for (stn::TimepointId t = 0; t < plan.stn.num_timepoints(); ++t) sched[t] = plan.stn.lb(t);
  const PlanState st = StateAt(plan, observations, cut, /*inclusive=*/true);
  if (!st.running.empty()) {
    return absl::FailedPreconditionError(
        absl::StrCat(StepName(plan, st.running[0]), " is under way at ",
                     TimeTextOf(plan).Time(cut)));
  }

  // The sub-task: the state at the cut, the timed literals still to come (shifted), the facts
  // later steps need from before the cut, and the goals with their windows shifted.
  auto sub = std::make_shared<Task>(task);
  sub->init.clear();
  for (FactId f = 0; f < nf; ++f) {
    if (st.holds[f]) sub->init.push_back(f);
  }
  // The levels at the cut: the plan's effects and the vehicle's reports up to it.
  if (task.HasNumbers()) sub->fluent_init = st.values;
  sub->timed_literals.clear();
  std::vector<int32_t> til_map;
  for (size_t i = 0; i < task.timed_literals.size(); ++i) {
    TimedLiteral til = task.timed_literals[i];
    if (til.time <= cut) continue;
    til.time -= cut;
    sub->timed_literals.push_back(til);
    til_map.push_back(static_cast<int32_t>(i));
  }
  std::vector<uint8_t> need_pos(nf, 0), need_neg(nf, 0);
  for (const CausalLink& l : plan.links) {
    if (!l.active) continue;
    const Goal* g = GoalOfStep(plan, l.consumer);
    if (g != nullptr && GoalSettled(plan, *g)) continue;
    const Time p = sched[TimepointOf(plan, l.producer, l.produced_at)];
    const Time e = sched[LinkEnd(plan, l)];
    const bool end_goal = g != nullptr && IsEndGoal(*g);
    if (p <= cut && (e > cut || end_goal)) (l.positive ? need_pos : need_neg)[l.fact] = 1;
  }
  // Those facts become the sub-task's (end) goals, so that the sub-plan leaves them as it found
  // them. But the search checks goals after every timed literal still to come (PDDL 2.2), and
  // a fact whose last timed literal undoes it (the "mission open" that a timed literal closes
  // at the horizon) would have to be achieved again after that timed literal: far more than
  // the steps that need it ask for, and impossible in the AUV domain, so every sub-search
  // exhausted its space or its budget and every splice failed. Those steps come before that
  // timed literal (the plan is valid) and their links are protected against the sub-plan's
  // steps below, so the fact is left out of the sub-task's goals (the spliced plan is then
  // validated as a whole).
  {
    std::vector<int8_t> last_til(nf, 0);  // +1: the last one adds the fact, -1: deletes it
    for (const TimedLiteral& til : task.timed_literals) {
      if (til.time > cut) last_til[til.fact] = til.positive ? 1 : -1;
    }
    for (FactId f = 0; f < nf; ++f) {
      if (last_til[f] < 0) need_pos[f] = 0;
      if (last_til[f] > 0) need_neg[f] = 0;
    }
  }
  sub->goal_pos.clear();
  sub->goal_neg.clear();
  for (FactId f = 0; f < nf; ++f) {
    if (need_pos[f]) sub->goal_pos.push_back(f);
    if (need_neg[f]) sub->goal_neg.push_back(f);
  }
  std::vector<pop::WindowGoal> wgs;
  std::map<std::string, GoalId> by_name;
  // Goals without a deadline hold at the end: the sub-task's own (end) goals, not window goals.
  std::map<std::pair<FactId, bool>, std::vector<GoalId>> end_goals;
  for (GoalId gid : goals) {
    const Goal& g = plan.goals[gid];
    if (IsEndGoal(g) && g.window.earliest <= cut && g.window.min_duration == 0) {
      end_goals[{g.fact, g.positive}].push_back(gid);
      if (g.positive && !need_pos[g.fact]) need_pos[g.fact] = 1, sub->goal_pos.push_back(g.fact);
      if (!g.positive && !need_neg[g.fact]) need_neg[g.fact] = 1, sub->goal_neg.push_back(g.fact);
      continue;
    }
    pop::WindowGoal w;
    w.name = absl::StrCat(kGoalPrefix, gid);
    w.fact = g.fact;
    w.positive = g.positive;
    w.policy = g.policy;
    w.priority = g.priority;
    w.window.min_duration = g.window.min_duration;
    w.window.earliest = std::max<Time>(0, g.window.earliest - cut);
    if (g.window.latest < stn::kInfinity) {
      if (g.window.latest < cut) {
        return absl::FailedPreconditionError(
            absl::StrCat("the window of goal ", g.name, " closes at ",
                         TimeTextOf(plan).Time(g.window.latest), ", before ",
                         TimeTextOf(plan).Time(cut)));
      }
      w.window.latest = g.window.latest - cut;
    }
    by_name[w.name] = gid;
    wgs.push_back(std::move(w));
  }
  std::sort(sub->goal_pos.begin(), sub->goal_pos.end());
  std::sort(sub->goal_neg.begin(), sub->goal_neg.end());
  pop::SolveOptions so;
  // The sub-plan's times start at the cut: its texts write the mission's times.
  so.time_text = TimeTextOf(plan);
  so.time_text.offset = stn::AddTime(so.time_text.offset, cut);
  so.search.max_expansions = options.max_expansions;
  so.search.time_limit_seconds = options.time_limit_seconds;
  so.search.improve_expansions = 0;
  // Only "solved or not" matters here (a cut that does not work is just not used), so no
  // complete re-search to prove a failure: it would spend the budget of every refusal.
  so.search.complete_expansions = 0;
  so.window_goals = std::move(wgs);
  absl::StatusOr<pop::SolveResult> res = pop::Solve(sub, so);
  if (!res.ok()) return res.status();
  if (expanded != nullptr) *expanded += res->stats.expanded;
  if (res->outcome != pop::Outcome::kSolved) {
    return absl::FailedPreconditionError(absl::StrCat(
        "no plan from the state at ", TimeTextOf(plan).Time(cut), " (",
        pop::OutcomeName(res->outcome), "): ",
        res->reason));
  }
  const Plan& sp = res->plan;

  // The steps taken out that the sub-plan takes back: per ground action, the k-th sub-plan
  // step by start time gets the k-th old one by scheduled time; a goal gets its old step.
  // Each old step once (a caller may list one twice), and only while it is inactive.
  std::vector<StepId> taken(sp.steps.size(), -1);
  std::map<GoalId, StepId> old_goal_step;
  if (reusable != nullptr && !reusable->empty()) {
    std::vector<TakenOut> order = *reusable;
    std::sort(order.begin(), order.end(), [](const TakenOut& a, const TakenOut& b) {
      return a.start != b.start ? a.start < b.start : a.step < b.step;
    });
    std::map<ActionId, std::vector<StepId>> old_steps;
    std::set<StepId> seen;
    for (const TakenOut& t : order) {
      if (t.step <= 0 || t.step >= static_cast<StepId>(plan.steps.size())) continue;
      const Step& s = plan.steps[t.step];
      if (s.active || !seen.insert(t.step).second) continue;
      if (s.kind == StepKind::kAction) old_steps[s.action].push_back(t.step);
      if (s.kind == StepKind::kGoal && s.goal >= 0) old_goal_step.emplace(s.goal, t.step);
    }
    if (!old_steps.empty()) {
      std::vector<std::pair<Time, StepId>> by_start;
      for (const Step& ps : sp.steps) {
        if (ps.active && ps.kind == StepKind::kAction) {
          by_start.push_back({sp.stn.lb(ps.start), ps.id});
        }
      }
      std::sort(by_start.begin(), by_start.end());
      std::map<ActionId, size_t> next;
      for (const auto& [t, id] : by_start) {
        auto it = old_steps.find(sp.steps[id].action);
        if (it == old_steps.end()) continue;
        size_t& k = next[it->first];
        if (k < it->second.size()) taken[id] = it->second[k++];
      }
    }
  }
  // A goal step for gid, under its old id when it had one.
  auto attach_goal = [&](GoalId gid) -> absl::Status {
    if (absl::Status a = AttachGoalStep(plan, gid); !a.ok()) return a;
    auto old = old_goal_step.find(gid);
    if (old != old_goal_step.end() && !plan.steps[old->second].active) {
      TakeBack(plan, old->second);
    }
    return absl::OkStatus();
  };

  // Steps.
  std::vector<StepId> til_step(task.timed_literals.size(), -1);
  for (const Step& s : plan.steps) {
    if (s.kind == StepKind::kTimedLiteral) til_step[s.timed_literal] = s.id;
  }
  std::vector<StepId> smap(sp.steps.size(), -1);
  std::vector<stn::TimepointId> tmap(sp.stn.num_timepoints(), -1);
  std::vector<uint8_t> restore_step(sp.steps.size(), 0);
  std::vector<std::vector<StepId>> restore_targets(sp.steps.size());
  std::vector<StepId> new_steps;
  auto map_tp = [&](stn::TimepointId from, stn::TimepointId to) {
    tmap[from] = to;
    if (static_cast<size_t>(to) >= sched.size()) sched.resize(to + 1, 0);
    sched[to] = cut + sp.stn.lb(from);
  };
  for (const Step& ps : sp.steps) {
    if (!ps.active) continue;
    switch (ps.kind) {
      case StepKind::kInitial:
        break;
      case StepKind::kTimedLiteral: {
        const StepId m = til_step[til_map[ps.timed_literal]];
        smap[ps.id] = m;
        tmap[ps.start] = plan.steps[m].start;
        break;
      }
      case StepKind::kAction: {
        absl::StatusOr<StepId> id =
            pop::AddActionStep(plan, ps.action, cut + sp.stn.lb(ps.start));
        if (!id.ok()) return id.status();
        if (taken[ps.id] >= 0) id = TakeBack(plan, taken[ps.id]);
        smap[ps.id] = *id;
        map_tp(ps.start, plan.steps[*id].start);
        map_tp(ps.end, plan.steps[*id].end);
        new_steps.push_back(*id);
        break;
      }
      case StepKind::kGoal: {
        auto it = by_name.find(sp.goals[ps.goal].name);
        if (it == by_name.end()) {
          restore_step[ps.id] = 1;
          auto e = end_goals.find({sp.goals[ps.goal].fact, sp.goals[ps.goal].positive});
          if (e == end_goals.end()) break;
          for (GoalId gid : e->second) {
            if (plan.goals[gid].step >= 0) continue;
            if (absl::Status a = attach_goal(gid); !a.ok()) return a;
            restore_targets[ps.id].push_back(plan.goals[gid].step);
          }
          break;
        }
        if (absl::Status s = attach_goal(it->second); !s.ok()) return s;
        const StepId m = plan.goals[it->second].step;
        smap[ps.id] = m;
        map_tp(ps.start, plan.steps[m].start);
        map_tp(ps.end, plan.steps[m].end);
        break;
      }
    }
  }
  for (GoalId gid : goals) {
    if (plan.goals[gid].step < 0) {
      return absl::InternalError(absl::StrCat("the sub-plan has no step for ", plan.goals[gid].name));
    }
  }

  // The orderings the splice adds from here on (KnownOrder), the new steps' durations first.
  KnownOrder known;
  auto know = [&](stn::ConstraintId c) {
    if (c < 0 || !plan.stn.IsActive(c)) return;
    const stn::Constraint& k = plan.stn.constraint(c);
    known.Add(k.from, k.to, k.min);
  };
  for (StepId ns : new_steps) {
    const Step& step = plan.steps[ns];
    known.Add(step.start, step.end, task.actions[step.action].min_duration);
  }

  // Causal links; the sub-plan's achievers of the facts to restore.
  const size_t old_links = plan.links.size();
  std::vector<LinkId> new_links;
  std::map<std::pair<FactId, bool>, FactSource> restorer;
  for (const CausalLink& pl : sp.links) {
    if (!pl.active) continue;
    const bool from_initial = sp.steps[pl.producer].kind == StepKind::kInitial;
    const FactSource prod =
        from_initial ? st.source[pl.fact] : FactSource{smap[pl.producer], pl.produced_at};
    if (restore_step[pl.consumer]) {
      if (!from_initial) restorer[{pl.fact, pl.positive}] = prod;
      for (StepId target : restore_targets[pl.consumer]) {
        absl::StatusOr<LinkId> l = AddCausalLink(plan, prod.step, prod.at, pl.fact, pl.positive,
                                                 target, ConditionKind::kGoal);
        if (!l.ok()) return l.status();
        new_links.push_back(*l);
        know(plan.links[*l].constraint);
      }
      continue;
    }
    absl::StatusOr<LinkId> l = AddCausalLink(plan, prod.step, prod.at, pl.fact, pl.positive,
                                             smap[pl.consumer], pl.condition);
    if (!l.ok()) return l.status();
    new_links.push_back(*l);
    know(plan.links[*l].constraint);
  }
  // Latest first (by the earlier end): each ordering then tightens the upper bounds before it
  // once, instead of every later one tightening all the earlier ones again.
  std::vector<const Ordering*> sub_orderings;
  for (const Ordering& o : sp.orderings) sub_orderings.push_back(&o);
  std::stable_sort(sub_orderings.begin(), sub_orderings.end(),
                   [&](const Ordering* a, const Ordering* b) {
                     return sp.stn.lb(sp.stn.constraint(a->constraint).from) >
                            sp.stn.lb(sp.stn.constraint(b->constraint).from);
                   });
  for (const Ordering* op : sub_orderings) {
    const Ordering& o = *op;
    if (!sp.stn.IsActive(o.constraint)) continue;
    const stn::Constraint& c = sp.stn.constraint(o.constraint);
    const stn::TimepointId from = tmap[c.from];
    const stn::TimepointId to = tmap[c.to];
    if (from < 0 || to < 0 || c.min <= -stn::kInfinity) continue;
    absl::StatusOr<int32_t> r = AddOrdering(plan, from, to, c.min, o.reason);
    if (!r.ok()) return r.status();
    known.Add(from, to, c.min);
  }

  // Who deletes / adds / touches each fact, over the whole plan now. A touch records how
  // (kRead / kAdd / kDel bits); `changers` are the touches that add or delete.
  std::vector<std::vector<Happen>> deleters(nf), adders(nf);
  std::vector<std::vector<Touch>> touchers(nf), changers(nf);
  std::vector<FactId> pre, add, del, touched;
  std::vector<uint8_t> mask(nf, 0);
  // The facts a happening touches, each with its mask in mask[] (reset by the caller).
  auto touch_masks = [&](const Step& s, Happening at) {
    Touches(plan, s, at, pre, add, del);
    touched.clear();
    auto put = [&](const std::vector<FactId>& facts, uint8_t bit) {
      for (FactId f : facts) {
        if (mask[f] == 0) touched.push_back(f);
        mask[f] |= bit;
      }
    };
    put(pre, kRead);
    put(add, kAdd);
    put(del, kDel);
  };
  for (const Step& s : plan.steps) {
    if (!s.active || (s.kind != StepKind::kAction && s.kind != StepKind::kTimedLiteral)) continue;
    for (Happening at : {Happening::kStart, Happening::kEnd}) {
      if (s.kind == StepKind::kTimedLiteral && at == Happening::kEnd) continue;
      touch_masks(s, at);
      for (FactId f : del) deleters[f].push_back({s.id, at});
      for (FactId f : add) adders[f].push_back({s.id, at});
      for (FactId f : touched) {
        touchers[f].push_back({s.id, at, mask[f]});
        if (mask[f] & (kAdd | kDel)) changers[f].push_back({s.id, at, mask[f]});
        mask[f] = 0;
      }
    }
  }
  auto time_of = [&](StepId s, Happening at) { return sched[TimepointOf(plan, s, at)]; };
  auto protect_all = [&](LinkId lid) -> absl::Status {
    const CausalLink link = plan.links[lid];
    const auto& cands = link.positive ? deleters[link.fact] : adders[link.fact];
    const Time pt = time_of(link.producer, link.produced_at);
    for (const Happen& h : cands) {
      if (h.step == link.consumer && h.step == link.producer) continue;
      if (!Threatens(plan, h.step, h.at, link.fact, link.positive)) continue;
      if (absl::Status s =
              Protect(plan, link, h.step, h.at, time_of(h.step, h.at) < pt, &known);
          !s.ok()) {
        return s;
      }
    }
    return absl::OkStatus();
  };
  for (LinkId lid : new_links) {
    if (absl::Status s = protect_all(lid); !s.ok()) return s;
  }
  // Links that were in the plan, against the new steps' happenings.
  std::vector<std::vector<LinkId>> links_by_fact(nf);
  for (size_t i = 0; i < old_links; ++i) {
    const CausalLink& l = plan.links[i];
    if (l.active && !plan.stn.IsExecuted(LinkEnd(plan, l))) links_by_fact[l.fact].push_back(l.id);
  }
  for (StepId ns : new_steps) {
    for (Happening at : {Happening::kStart, Happening::kEnd}) {
      Touches(plan, plan.steps[ns], at, pre, add, del);
      std::vector<FactId> facts = del;
      facts.insert(facts.end(), add.begin(), add.end());
      for (FactId f : facts) {
        for (LinkId lid : links_by_fact[f]) {
          if (!plan.links[lid].active) continue;
          const CausalLink link = plan.links[lid];
          if (!Threatens(plan, ns, at, f, link.positive)) continue;
          const Time pt = time_of(link.producer, link.produced_at);
          absl::Status s = Protect(plan, link, ns, at, time_of(ns, at) < pt, &known);
          if (s.ok()) continue;
          // Re-link the consumer to the sub-plan's achiever of the fact, when it has one.
          auto r = restorer.find({f, link.positive});
          if (r == restorer.end() || plan.stn.IsExecuted(LinkConsumerPoint(plan, link))) return s;
          if (link.constraint >= 0 && plan.stn.IsActive(link.constraint)) {
            if (absl::Status rm = plan.stn.RemoveConstraint(link.constraint); !rm.ok()) return rm;
          }
          plan.links[lid].active = false;
          absl::StatusOr<LinkId> nl = AddCausalLink(plan, r->second.step, r->second.at, f,
                                                    link.positive, link.consumer, link.condition);
          if (!nl.ok()) return nl.status();
          know(plan.links[*nl].constraint);
          if (absl::Status ps = protect_all(*nl); !ps.ok()) return ps;
        }
      }
    }
  }
  // Interfering happenings stay epsilon apart: a change of a fact against any other touch of
  // it, so a happening that only reads a fact meets only its changers (the many readers of a
  // fact like "mission open" are never paired with each other).
  const Time eps = task.epsilon;
  std::set<std::pair<stn::TimepointId, stn::TimepointId>> done;
  for (StepId ns : new_steps) {
    for (Happening at : {Happening::kStart, Happening::kEnd}) {
      touch_masks(plan.steps[ns], at);
      const stn::TimepointId a = TimepointOf(plan, ns, at);
      for (FactId f : touched) {
        const uint8_t ma = mask[f];
        mask[f] = 0;
        for (const Touch& h : (ma & (kAdd | kDel)) ? touchers[f] : changers[f]) {
          if (h.step == ns || !Interfere(ma, h.kind)) continue;
          const stn::TimepointId b = TimepointOf(plan, h.step, h.at);
          if (!done.insert({std::min(a, b), std::max(a, b)}).second) continue;
          if (SurelyBefore(plan.stn, a, b, eps, &known) ||
              SurelyBefore(plan.stn, b, a, eps, &known)) {
            continue;
          }
          const std::string why =
              absl::StrCat("mutex on ", FactToString(task.facts[f]), ": ", StepName(plan, ns),
                           " and ", StepName(plan, h.step));
          const bool a_first = sched[a] <= sched[b];
          absl::StatusOr<int32_t> o = a_first ? AddOrdering(plan, a, b, eps, why)
                                              : AddOrdering(plan, b, a, eps, why);
          if (!o.ok()) {
            o = a_first ? AddOrdering(plan, b, a, eps, why) : AddOrdering(plan, a, b, eps, why);
          }
          if (!o.ok()) return o.status();
          know(plan.orderings[*o].constraint);
        }
      }
    }
  }
  return absl::OkStatus();
}

absl::Status RemoveSteps(Plan& plan, const std::vector<StepId>& steps) {
  std::vector<uint8_t> gone_tp(plan.stn.num_timepoints(), 0);
  std::vector<uint8_t> gone_step(plan.steps.size(), 0);
  for (StepId id : steps) {
    if (id <= 0 || id >= static_cast<StepId>(plan.steps.size()) || !plan.steps[id].active) {
      return absl::InvalidArgumentError(absl::StrCat("no active step ", id, " to remove"));
    }
    const Step& s = plan.steps[id];
    if (s.kind == StepKind::kInitial || s.kind == StepKind::kTimedLiteral) {
      return absl::InvalidArgumentError(absl::StrCat("step ", id, " cannot be removed"));
    }
    if (plan.stn.IsExecuted(s.start)) {
      return absl::InvalidArgumentError(
          absl::StrCat(StepName(plan, id), " has started: it cannot be removed"));
    }
    gone_step[id] = 1;
    gone_tp[s.start] = gone_tp[s.end] = 1;
  }
  // All at once: one by one, each removal would re-settle every bound after it.
  std::vector<stn::ConstraintId> gone;
  for (stn::ConstraintId c = 0; c < plan.stn.num_constraint_ids(); ++c) {
    if (!plan.stn.IsActive(c)) continue;
    const stn::Constraint& k = plan.stn.constraint(c);
    if (gone_tp[k.from] || gone_tp[k.to]) gone.push_back(c);
  }
  if (absl::Status s = plan.stn.RemoveConstraints(gone); !s.ok()) return s;
  for (CausalLink& l : plan.links) {
    if (l.active && (gone_step[l.producer] || gone_step[l.consumer])) l.active = false;
  }
  for (StepId id : steps) {
    Step& s = plan.steps[id];
    s.active = false;
    if (s.kind == StepKind::kGoal && s.goal >= 0 && plan.goals[s.goal].step == id) {
      plan.goals[s.goal].step = -1;
    }
  }
  return absl::OkStatus();
}

std::vector<GoalId> OpenGoals(const Plan& plan) {
  std::vector<GoalId> out;
  for (const Goal& g : plan.goals) {
    if (g.status == GoalStatus::kAdmitted && !GoalSettled(plan, g)) out.push_back(g.id);
  }
  return out;
}

std::vector<StepId> StepsServingNone(const Plan& plan) {
  std::vector<std::vector<StepId>> producers(plan.steps.size());
  for (const CausalLink& l : plan.links) {
    if (l.active) producers[l.consumer].push_back(l.producer);
  }
  std::vector<uint8_t> needed(plan.steps.size(), 0);
  std::vector<StepId> stack;
  for (const Goal& g : plan.goals) {
    if (g.status != GoalStatus::kAdmitted && g.status != GoalStatus::kAchieved) continue;
    if (g.step >= 0 && plan.steps[g.step].active) stack.push_back(g.step);
  }
  for (const Step& s : plan.steps) {
    // Steps under way keep what they need: they cannot be taken back.
    if (s.active && s.kind == StepKind::kAction && plan.stn.IsExecuted(s.start)) {
      stack.push_back(s.id);
    }
  }
  while (!stack.empty()) {
    const StepId s = stack.back();
    stack.pop_back();
    if (needed[s]) continue;
    needed[s] = 1;
    for (StepId p : producers[s]) stack.push_back(p);
  }
  std::vector<StepId> out;
  for (const Step& s : plan.steps) {
    if (s.active && s.kind == StepKind::kAction && !needed[s.id] && !plan.stn.IsExecuted(s.start)) {
      out.push_back(s.id);
    }
  }
  return out;
}

}  // namespace sextant::planner::replan
