#include "executive/sim/mission_sim.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <random>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"

namespace sextant::executive::sim {
namespace {

double Percentile(std::vector<double>& v, double q) {
  if (v.empty()) return 0;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(std::floor(q * (v.size() - 1))));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

// Whether the goal's fact holds for it at the end: its goal step is achieved, or every causal
// link into it has its producer's happening executed (a goal with no deadline is never
// "dispatched" by a deferring policy, but it holds).
bool GoalHolds(const Plan& plan, const planner::Goal& g) {
  if (g.status == planner::GoalStatus::kAchieved) return true;
  if (g.step < 0 || !plan.steps[g.step].active) return false;
  bool any = false;
  for (const planner::CausalLink& l : plan.links) {
    if (!l.active || l.consumer != g.step) continue;
    any = true;
    const planner::Step& p = plan.steps[l.producer];
    const TimepointId t = l.produced_at == Happening::kStart ? p.start : p.end;
    if (!plan.stn.IsExecuted(t)) return false;
  }
  return any;
}

// When a goal's fact was established: the latest executed producer happening linked into its
// goal step; -1 when none is known.
Time AchievedAt(const Plan& plan, const planner::Goal& g) {
  if (g.step < 0) return -1;
  Time at = -1;
  for (const planner::CausalLink& l : plan.links) {
    if (!l.active || l.consumer != g.step) continue;
    const planner::Step& p = plan.steps[l.producer];
    const TimepointId t = l.produced_at == Happening::kStart ? p.start : p.end;
    if (plan.stn.IsExecuted(t)) at = std::max(at, plan.stn.lb(t));
  }
  return at;
}

// A time in mission units, exactly (resolution is a power of ten for PDDL tasks, but any
// divisor prints as a decimal with enough digits).
std::string Units(Time t, Time resolution) {
  if (resolution == 1) return absl::StrCat(t);
  return absl::StrFormat("%.6g", static_cast<double>(t) / static_cast<double>(resolution));
}

// CSV fields are written quoted when they hold a comma or a quote.
std::string CsvField(std::string_view v) {
  if (v.find_first_of(",\"\n") == std::string_view::npos) return std::string(v);
  std::string out = "\"";
  for (char c : v) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

}  // namespace

std::string RoundsCsv(std::string_view policy, int32_t mission, const MissionResult& r,
                      Time resolution) {
  std::string out;
  for (const RoundRecord& x : r.rounds) {
    absl::StrAppend(&out, CsvField(policy), ",", mission, ",", x.tick, ",",
                    Units(x.now, resolution), ",", x.reaction ? 1 : 0, ",",
                    absl::StrFormat("%.3f", x.us), ",", x.dispatched, ",", x.at_latest, ",",
                    x.proactive, ",", x.waiting, ",", x.goals_arrived, ",", x.plan_steps, "\n");
  }
  return out;
}

std::string TimelineCsv(std::string_view policy, int32_t mission, const MissionResult& r,
                        Time resolution) {
  std::string out;
  for (const ExecutedStep& x : r.timeline) {
    absl::StrAppend(&out, CsvField(policy), ",", mission, ",", CsvField(x.label), ",",
                    CsvField(x.schema), ",", CsvField(absl::StrJoin(x.args, " ")), ",",
                    Units(x.start, resolution), ",", x.end < 0 ? "" : Units(x.end, resolution),
                    "\n");
  }
  return out;
}

std::string GoalsCsv(std::string_view policy, int32_t mission, const MissionResult& r,
                     Time resolution) {
  std::string out;
  for (const GoalRecord& x : r.goals) {
    absl::StrAppend(&out, CsvField(policy), ",", mission, ",", CsvField(x.name), ",",
                    x.arrived < 0 ? "" : Units(x.arrived, resolution), ",",
                    CsvField(x.admission), ",", x.achieved ? 1 : 0, ",",
                    x.achieved_at < 0 ? "" : Units(x.achieved_at, resolution), "\n");
  }
  return out;
}

absl::StatusOr<MissionResult> RunMission(const SimOptions& options, std::string_view policy,
                                         int32_t mission, const GoalInserter& inserter) {
  std::mt19937_64 rng(options.seed * 1000003u + static_cast<uint64_t>(mission));
  ChainSpec spec = options.chain;
  // Noise widens every action's duration range; the vehicle's actual durations vary within it.
  spec.noise = options.noise;
  Plan plan;
  if (options.base_plan != nullptr) {
    plan = *options.base_plan;
  } else {
    absl::StatusOr<ChainPlan> chain = BuildChainPlan(spec);
    if (!chain.ok()) return chain.status();
    plan = std::move(chain->plan);
  }

  ExecutiveOptions eo;
  eo.tick_period = options.tick_period;
  eo.explain = options.explain;
  eo.end_control = options.noise > 0 && options.base_plan == nullptr ? EndControl::kAllContingent
                                     : EndControl::kControllableIfFlexible;
  absl::StatusOr<std::unique_ptr<PolicySearch>> search = MakePolicySearch(policy);
  if (!search.ok()) return search.status();
  absl::StatusOr<std::unique_ptr<Executive>> exec =
      Executive::Create(std::move(plan), *std::move(search), eo);
  if (!exec.ok()) return exec.status();

  MissionResult r;
  // Goal arrivals at random ticks in the first half of the mission (later ones could not be met).
  std::vector<std::pair<Time, GoalRequest>> arrivals;
  for (int32_t i = 0; i < options.random_goals; ++i) {
    std::uniform_int_distribution<Time> when(1, std::max<Time>(1, spec.horizon / 2));
    int32_t wp = options.goal_waypoint;
    if (wp <= 0) {
      std::uniform_int_distribution<int32_t> where(1, spec.num_waypoints);
      wp = where(rng);
    }
    GoalRequest g;
    const std::string where = absl::StrCat(options.location_prefix, wp);
    g.name = absl::StrCat("sample-", where, "-", i);
    g.predicate = "sampled";
    g.args = {where};
    g.policy = Policy::kEarliestStart;
    arrivals.emplace_back(when(rng) / options.tick_period * options.tick_period, std::move(g));
  }
  for (const auto& [at, g] : options.scheduled_goals) {
    arrivals.emplace_back(at / options.tick_period * options.tick_period, g);
  }
  std::stable_sort(arrivals.begin(), arrivals.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  r.goals_total = static_cast<int32_t>((*exec)->plan().goals.size() + arrivals.size());
  if (options.record) {
    for (const planner::Goal& g : (*exec)->plan().goals) r.goals.push_back(GoalRecord{g.name});
  }

  std::multimap<Time, StepId> running;  // action end times the vehicle will report
  // An action ends at its drawn time, or at the plan's latest end for it if that comes first,
  // or later if the plan's earliest end for it is later (an at-end condition not met yet):
  // the simulated vehicle keeps within the plan (an STN is not dynamically controllable
  // against overruns; that is the replanner's business, not the policy comparison's).
  auto end_time_of = [&](Time drawn, StepId step) {
    const Plan& cur = (*exec)->plan();
    const stn::Bounds b = cur.stn.bounds(cur.steps[step].end);
    return std::clamp(drawn, b.lb, b.ub);
  };
  // Reports every end due by `now` to the executive.
  auto observe_due = [&](Time now) {
    for (auto it = running.begin(); it != running.end();) {
      const Time t = end_time_of(it->first, it->second);
      if (t > now) {
        ++it;
        continue;
      }
      if (auto st = (*exec)->Observe(Observation{it->second, ObservationKind::kEnded, t});
          !st.ok()) {
        ++r.errors;
      }
      it = running.erase(it);
    }
  };
  // One decision round at `tick`: Algorithm 1, timed; starts the vehicle on what it dispatched.
  auto run_round = [&](const executive::Tick& tick, bool reaction,
                       int32_t arrived) -> absl::Status {
    const auto t0 = std::chrono::steady_clock::now();
    absl::StatusOr<TickResult> res = (*exec)->Tick(tick);
    const auto t1 = std::chrono::steady_clock::now();
    if (!res.ok()) return res.status();
    const double us = std::chrono::duration<double, std::micro>(t1 - t0).count();
    if (reaction) {
      ++r.reactions;
    } else {
      r.tick_us.push_back(us);
      ++r.ticks;
    }
    r.errors += static_cast<int64_t>(res->errors.size());
    const Plan& p = (*exec)->plan();
    RoundRecord rec{tick.index, tick.now, reaction, us};
    rec.goals_arrived = arrived;
    for (const Decision& d : res->decisions) {
      if (d.action == DecisionAction::kWait) {
        rec.waiting += d.reason == DecisionReason::kDeferred ? 1 : 0;
        continue;
      }
      ++rec.dispatched;
      rec.at_latest += d.reason == DecisionReason::kLatestStartReached ? 1 : 0;
      rec.proactive += d.reason == DecisionReason::kProactive ? 1 : 0;
      ++r.dispatches;
      if (d.step < 0 || d.happening != Happening::kStart) continue;
      const planner::Step& s = p.steps[d.step];
      if (s.kind != planner::StepKind::kAction || s.start == s.end) continue;
      if ((*exec)->role(s.end) != TimepointRole::kContingent) continue;
      const planner::GroundAction& a = p.task->actions[s.action];
      std::uniform_int_distribution<Time> dur(a.min_duration, a.max_duration);
      const Time actual = options.noise > 0 ? dur(rng) : a.min_duration;
      running.emplace(d.at + actual, d.step);
    }
    if (options.record) {
      for (const planner::Step& s : p.steps) rec.plan_steps += s.active ? 1 : 0;
      r.rounds.push_back(rec);
    }
    return absl::OkStatus();
  };

  SimulatedClock clock(options.tick_period);
  size_t next_arrival = 0;
  const Time end_time = spec.horizon + options.tick_period;
  int64_t last_index = 0;
  Time last_now = 0;
  for (;;) {
    const executive::Tick tick = clock.Next();
    if (tick.now > end_time) break;
    // Ends due strictly between the last round and this tick, each applied at its own time.
    while (options.reaction_rounds && tick.index > 0) {
      Time next = stn::kInfinity;
      for (const auto& [drawn, step] : running) next = std::min(next, end_time_of(drawn, step));
      if (next >= tick.now) break;
      const Time at = std::max(next, last_now);
      observe_due(at);
      if (absl::Status st = run_round({last_index, at}, /*reaction=*/true, 0); !st.ok()) {
        return st;
      }
      last_now = at;
    }
    observe_due(tick.now);
    int32_t arrived = 0;
    while (next_arrival < arrivals.size() && arrivals[next_arrival].first <= tick.now) {
      const GoalRequest& g = arrivals[next_arrival].second;
      ++next_arrival;
      ++arrived;
      GoalRecord record{g.name, tick.now};
      if (!inserter) {
        ++r.goals_not_inserted;
        record.admission = "not inserted";
        if (options.record) r.goals.push_back(std::move(record));
        continue;
      }
      absl::StatusOr<Plan> next = inserter((*exec)->plan(), g, tick.now);
      if (!next.ok()) {
        ++r.goals_refused;
        record.admission = absl::StrCat("refused: ", next.status().message());
      } else if (auto st = (*exec)->ReplacePlan(*std::move(next)); !st.ok()) {
        ++r.goals_refused;
        ++r.errors;
        record.admission = absl::StrCat("refused: ", st.message());
      }
      if (options.record) r.goals.push_back(std::move(record));
    }
    if (absl::Status st = run_round(tick, /*reaction=*/false, arrived); !st.ok()) return st;
    last_index = tick.index;
    last_now = tick.now;
  }

  const Plan& p = (*exec)->plan();
  for (const planner::Goal& g : p.goals) {
    if (GoalHolds(p, g)) {
      ++r.goals_achieved;
    } else {
      ++r.goals_dropped;
    }
  }
  for (const planner::Step& s : p.steps) {
    if (!s.active || s.kind != planner::StepKind::kAction) continue;
    if (!p.stn.IsExecuted(s.end)) continue;
    const Time end = p.stn.lb(s.end);
    r.makespan = std::max(r.makespan, end);
    if (p.task->actions[s.action].schema == "go") r.transit += end - p.stn.lb(s.start);
  }
  if (options.record) {
    for (const planner::Step& s : p.steps) {
      if (!s.active || s.kind != planner::StepKind::kAction) continue;
      if (!p.stn.IsExecuted(s.start)) continue;
      const planner::GroundAction& a = p.task->actions[s.action];
      r.timeline.push_back(ExecutedStep{Executive::StepLabel(p, s.id), a.schema, a.args,
                                        p.stn.lb(s.start),
                                        p.stn.IsExecuted(s.end) ? p.stn.lb(s.end) : -1});
    }
    std::stable_sort(r.timeline.begin(), r.timeline.end(),
                     [](const ExecutedStep& a, const ExecutedStep& b) { return a.start < b.start; });
    for (GoalRecord& record : r.goals) {
      for (const planner::Goal& g : p.goals) {
        if (g.name != record.name) continue;
        record.achieved = GoalHolds(p, g);
        if (record.achieved) record.achieved_at = AchievedAt(p, g);
      }
    }
  }
  return r;
}

absl::StatusOr<std::vector<PolicySummary>> RunSimulation(const SimOptions& options,
                                                         const std::vector<std::string>& policies,
                                                         const GoalInserter& inserter,
                                                         const MissionObserver& observer) {
  std::vector<PolicySummary> out;
  for (const std::string& policy : policies) {
    PolicySummary s;
    s.policy = policy;
    std::vector<double> ticks;
    double makespan = 0, transit = 0;
    for (int32_t m = 0; m < options.missions; ++m) {
      absl::StatusOr<MissionResult> r = RunMission(options, policy, m, inserter);
      if (!r.ok()) {
        return absl::Status(r.status().code(), absl::StrCat("mission ", m, " under ", policy,
                                                            ": ", r.status().message()));
      }
      if (observer) observer(policy, m, *r);
      ++s.missions;
      s.reactions += r->reactions;
      s.goals_total += r->goals_total;
      s.goals_achieved += r->goals_achieved;
      s.goals_refused += r->goals_refused;
      s.goals_not_inserted += r->goals_not_inserted;
      s.goals_dropped += r->goals_dropped;
      s.errors += r->errors;
      s.ticks += r->ticks;
      makespan += static_cast<double>(r->makespan);
      transit += static_cast<double>(r->transit);
      ticks.insert(ticks.end(), r->tick_us.begin(), r->tick_us.end());
    }
    s.resolution = options.resolution;
    if (s.missions > 0) {
      s.mean_makespan = makespan / s.missions / static_cast<double>(options.resolution);
      s.mean_transit = transit / s.missions / static_cast<double>(options.resolution);
    }
    size_t under = 0;
    for (double t : ticks) under += t < 200.0 ? 1 : 0;
    s.under_200us = ticks.empty() ? 0 : static_cast<double>(under) / static_cast<double>(ticks.size());
    s.p50_us = Percentile(ticks, 0.50);
    s.p90_us = Percentile(ticks, 0.90);
    s.p99_us = Percentile(ticks, 0.99);
    s.max_us = ticks.empty() ? 0 : *std::max_element(ticks.begin(), ticks.end());
    out.push_back(s);
  }
  return out;
}

std::string FormatSummaryCsv(const std::vector<PolicySummary>& summaries) {
  std::string out =
      "policy,missions,goals_total,achieved,refused,not_inserted,dropped,mean_makespan,"
      "mean_transit,errors,ticks,reactions,p50_us,p90_us,p99_us,max_us,under_200us\n";
  for (const PolicySummary& s : summaries) {
    absl::StrAppend(&out, absl::StrFormat("%s,%d,%.0f,%.0f,%.0f,%.0f,%.0f,%.3f,%.3f,%d,%d,%d,"
                                          "%.3f,%.3f,%.3f,%.3f,%.4f\n",
                                          s.policy, s.missions, s.goals_total, s.goals_achieved,
                                          s.goals_refused, s.goals_not_inserted, s.goals_dropped,
                                          s.mean_makespan, s.mean_transit, s.errors, s.ticks,
                                          s.reactions, s.p50_us, s.p90_us, s.p99_us, s.max_us,
                                          s.under_200us));
  }
  return out;
}

std::string FormatSummary(const std::vector<PolicySummary>& summaries) {
  std::string out = absl::StrFormat(
      "%-10s %8s %9s %8s %9s %8s %9s %8s %7s %8s %8s %8s %8s %7s\n", "policy", "missions",
      "achieved", "refused", "not-ins.", "dropped", "makespan", "transit", "errors", "p50us",
      "p90us", "p99us", "maxus", "<0.2ms");
  for (const PolicySummary& s : summaries) {
    absl::StrAppend(
        &out, absl::StrFormat("%-10s %8d %4.0f/%-4.0f %8.0f %9.0f %8.0f %9.1f %8.1f %7d %8.2f "
                              "%8.2f %8.2f %8.2f %6.1f%%\n",
                              s.policy, s.missions, s.goals_achieved, s.goals_total,
                              s.goals_refused, s.goals_not_inserted, s.goals_dropped,
                              s.mean_makespan, s.mean_transit, s.errors, s.p50_us, s.p90_us,
                              s.p99_us, s.max_us, 100.0 * s.under_200us));
  }
  return out;
}

}  // namespace sextant::executive::sim
