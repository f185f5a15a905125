#include "executive/sim/auv_plans.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>

#include "absl/strings/str_cat.h"

namespace sextant::executive::sim {

std::string WaypointName(int32_t index) {
  return index == 0 ? std::string("ship") : absl::StrCat("wp", index);
}

ChainSpec ExperimentSpec() { return ChainSpec{}; }

ChainSpec ScaledSpec(int32_t num_steps) {
  ChainSpec spec;
  spec.num_waypoints = std::max(2, (num_steps - 6) / 2);
  spec.vents = {VentGoal{spec.num_waypoints / 2, Policy::kEarliestStart},
                VentGoal{spec.num_waypoints, Policy::kEarliestStart}};
  const Time round_trip = 2 * (spec.ship_leg + spec.leg * (spec.num_waypoints - 1)) +
                          spec.survey * static_cast<Time>(spec.vents.size());
  spec.horizon = round_trip * 2 + 100;
  return spec;
}

absl::StatusOr<ChainPlan> BuildChainPlan(const ChainSpec& spec) {
  if (spec.num_waypoints < 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("chain plan: need at least one waypoint, got ", spec.num_waypoints));
  }
  std::vector<VentGoal> vents = spec.vents;
  std::sort(vents.begin(), vents.end(),
            [](const VentGoal& a, const VentGoal& b) { return a.waypoint < b.waypoint; });
  for (const VentGoal& v : vents) {
    if (v.waypoint < 1 || v.waypoint > spec.num_waypoints) {
      return absl::InvalidArgumentError(absl::StrCat("chain plan: vent at waypoint ", v.waypoint,
                                                     " is outside 1..", spec.num_waypoints));
    }
  }
  auto widen = [&](Time d) { return d + static_cast<Time>(std::ceil(spec.noise * d)); };
  // Percent of a duration rounded outwards, as planner::ApplyContingentRules does it, so that a
  // hand-built contingent chain declares the ranges a planner plan would (the 1e-9 absorbs
  // binary fractions: 90% of 10 is 9).
  const double spread = spec.contingent_spread;
  auto scaled = [&](Time d, double percent, bool up) {
    const double v = static_cast<double>(d) * percent / 100.0;
    return static_cast<Time>(up ? std::ceil(v - 1e-9) : std::floor(v + 1e-9));
  };
  auto shortest = [&](Time d) { return spread > 0 ? scaled(d, 100 * (1 - spread), false) : d; };
  auto longest = [&](Time d, Time otherwise) {
    return spread > 0 ? scaled(d, 100 * (1 + spread), true) : otherwise;
  };
  const int32_t far = vents.empty() ? spec.num_waypoints : vents.back().waypoint;
  PlanBuilder b({{"at", {"auv", "ship"}}}, spec.horizon);
  // Every action precedes the last go home: one deadline on it bounds them all (see
  // PlanBuilder::set_horizon_per_action).
  b.set_horizon_per_action(false);
  ChainPlan out;
  auto at = [&](int32_t wp) { return b.Fact("at", {"auv", WaypointName(wp)}); };
  // Links and orderings are collected and added last, from the end of the chain back to its
  // start: the STN's incremental potential repair then touches O(1) timepoints per constraint,
  // where adding them front to back shifts every earlier potential (quadratic at 10,000 steps).
  std::vector<std::function<absl::Status()>> constraints;
  auto link = [&](StepId p, Happening h, FactId f, StepId c, ConditionKind k) {
    constraints.push_back([&b, p, h, f, c, k] { return b.Link(p, h, f, c, k); });
    return absl::OkStatus();
  };
  auto order = [&](StepId before_end_of, StepId after_start_of, std::string reason) {
    constraints.push_back([&b, before_end_of, after_start_of, reason] {
      return b.Order(b.EndOf(before_end_of), b.StartOf(after_start_of), 0, reason);
    });
    return absl::OkStatus();
  };
  auto leg = [&](int32_t a, int32_t c) {
    return (a == 0 || c == 0) ? spec.ship_leg : spec.leg;
  };

  // `holder` produced (at auv wp) at its end; `last_user` is the last step that needs it.
  StepId holder = b.initial();
  Happening holder_at = Happening::kEnd;
  size_t next_vent = 0;
  auto visit = [&](int32_t wp, StepId arriving) -> absl::StatusOr<StepId> {
    // Samples at wp: consume (at auv wp) at start and over all; the next go must wait for them
    // (it deletes the fact at its start: threat resolution orders it after).
    StepId last_user = -1;
    while (next_vent < vents.size() && vents[next_vent].waypoint == wp) {
      const std::string vent = WaypointName(wp);
      auto s = b.Action("sample", {"auv", vent}, shortest(spec.survey),
                        longest(spec.survey, widen(spec.survey) + spec.survey_slack));
      if (!s.ok()) return s.status();
      out.nominal_durations.push_back(spec.survey);
      if (auto st = link(arriving, Happening::kEnd, at(wp), *s, ConditionKind::kAtStart);
          !st.ok()) {
        return st;
      }
      const FactId sampled = b.Fact("sampled", {vent});
      auto g = b.Goal(absl::StrCat("sample-", vent), sampled, vents[next_vent].policy,
                      planner::TimeWindow{});
      if (!g.ok()) return g.status();
      if (auto st = link(*s, Happening::kEnd, sampled, b.plan().goals[*g].step,
                           ConditionKind::kGoal);
          !st.ok()) {
        return st;
      }
      out.samples.push_back(*s);
      out.vent_goals.push_back(*g);
      last_user = *s;
      ++next_vent;
    }
    return last_user;
  };

  int32_t here = 0;
  auto go = [&](int32_t to, std::vector<StepId>* list) -> absl::Status {
    auto s = b.Action("go", {"auv", WaypointName(here), WaypointName(to)},
                      shortest(leg(here, to)), longest(leg(here, to), widen(leg(here, to))));
    if (!s.ok()) return s.status();
    out.nominal_durations.push_back(leg(here, to));
    if (auto st = link(holder, holder_at, at(here), *s, ConditionKind::kAtStart); !st.ok()) {
      return st;
    }
    list->push_back(*s);
    return absl::OkStatus();
  };
  auto after_users = [&](StepId user, StepId go_step) -> absl::Status {
    if (user < 0) return absl::OkStatus();
    return order(user, go_step,
                 absl::StrCat("go ", go_step, " deletes what sample ", user, " needs over all"));
  };

  StepId pending_user = -1;
  for (int32_t wp = 1; wp <= far; ++wp) {
    if (auto st = go(wp, &out.outbound); !st.ok()) return st;
    if (auto st = after_users(pending_user, out.outbound.back()); !st.ok()) return st;
    holder = out.outbound.back();
    holder_at = Happening::kEnd;
    here = wp;
    auto user = visit(wp, holder);
    if (!user.ok()) return user.status();
    pending_user = *user;
  }
  for (int32_t wp = far - 1; wp >= 0; --wp) {
    if (auto st = go(wp, &out.inbound); !st.ok()) return st;
    if (auto st = after_users(pending_user, out.inbound.back()); !st.ok()) return st;
    pending_user = -1;
    holder = out.inbound.back();
    holder_at = Happening::kEnd;
    here = wp;
  }
  for (auto it = constraints.rbegin(); it != constraints.rend(); ++it) {
    if (auto st = (*it)(); !st.ok()) return st;
  }
  if (auto st = b.Deadline(b.EndOf(holder), spec.horizon,
                           absl::StrCat("mission horizon: back at the ship by ",
                                        stn::TimeToString(spec.horizon)));
      !st.ok()) {
    return st;
  }
  // The final goal: at the ship from the horizon on.
  auto g = b.Goal("at-ship", at(0), spec.final_policy,
                  planner::TimeWindow{spec.horizon, stn::kInfinity, 0});
  if (!g.ok()) return g.status();
  if (auto st = b.Link(holder, holder_at, at(0), b.plan().goals[*g].step, ConditionKind::kGoal);
      !st.ok()) {
    return st;
  }
  out.final_goal = *g;
  out.plan = b.Build();
  if (spread > 0) {
    // Marked after the build: the builder makes no difference between the two, only the
    // executive (which only observes a contingent end) and the DC check do.
    auto task = std::make_shared<planner::Task>(*out.plan.task);
    for (planner::GroundAction& a : task->actions) a.contingent = true;
    out.plan.task = std::move(task);
  }
  return out;
}

}  // namespace sextant::executive::sim
