#include "planner/replan/levels.h"

#include <algorithm>
#include <tuple>

#include "planner/plan/numeric_check.h"
#include "planner/replan/state.h"

namespace sextant::planner::replan {
namespace {

struct LevelHappening {
  Time time;
  StepId step;
  Happening at;
};

}  // namespace

std::vector<LevelChange> LevelChanges(const Plan& plan, Time now) {
  std::vector<LevelChange> out;
  const Task& task = *plan.task;
  if (!task.HasNumbers()) return out;
  std::vector<LevelHappening> happens;
  for (const Step& s : plan.steps) {
    if (!s.active || s.kind != StepKind::kAction) continue;
    const GroundAction& a = task.actions[s.action];
    if (a.num_effects.empty()) continue;
    // What has happened is in the level now (ResourceProfiles); what is still to come, here.
    if (ScheduledTime(plan, s.start) >= now && !plan.stn.IsExecuted(s.start)) {
      happens.push_back({ScheduledTime(plan, s.start), s.id, Happening::kStart});
    }
    if (s.status != StepStatus::kFailed && ScheduledTime(plan, s.end) >= now &&
        !plan.stn.IsExecuted(s.end)) {
      happens.push_back({ScheduledTime(plan, s.end), s.id, Happening::kEnd});
    }
  }
  std::sort(happens.begin(), happens.end(), [](const LevelHappening& x, const LevelHappening& y) {
    return std::tie(x.time, x.step, x.at) < std::tie(y.time, y.step, y.at);
  });
  std::vector<double> values = StateAt(plan, {}, now, /*inclusive=*/false).values;
  for (FluentId f = 0; f < static_cast<FluentId>(values.size()); ++f) {
    values[f] += ExecutedChangeAt(plan, f, now, /*ends_only=*/false);
  }
  std::vector<NumericUpdate> updates;
  for (const LevelHappening& h : happens) {
    updates.clear();
    CollectNumericUpdates(task.actions[plan.steps[h.step].action],
                          h.at == Happening::kStart ? SnapSide::kStart : SnapSide::kEnd, values,
                          &updates);
    std::vector<double> after = values;
    ApplyNumericUpdates(updates, &after);
    const ActionId action = plan.steps[h.step].action;
    for (FluentId f = 0; f < static_cast<FluentId>(values.size()); ++f) {
      if (after[f] == values[f]) continue;
      LevelChange c{h.step, h.at, f, after[f] - values[f], after[f] - values[f],
                    after[f] - values[f]};
      for (const Task::ConsumptionSpread& s : task.consumption_spread) {
        if (s.action != action || s.fluent != f || c.amount >= 0) continue;
        c.least = c.amount * s.least;
        c.nominal = c.amount / s.most;
      }
      out.push_back(c);
    }
    values = std::move(after);
  }
  return out;
}

std::vector<ResourceProfile> ResourceProfiles(const Plan& plan, Time now) {
  std::vector<ResourceProfile> out;
  const Task& task = *plan.task;
  if (!task.HasNumbers()) return out;
  std::vector<double> levels = StateAt(plan, {}, now, /*inclusive=*/false).values;
  for (FluentId f = 0; f < static_cast<FluentId>(levels.size()); ++f) {
    levels[f] += ExecutedChangeAt(plan, f, now, /*ends_only=*/false);
  }
  const std::vector<LevelChange> changes = LevelChanges(plan, now);
  for (FluentId f = 0; f < static_cast<FluentId>(task.fluents.size()); ++f) {
    ResourceProfile p;
    p.fluent = f;
    p.now = levels[f];
    p.at_end = p.now;
    for (const Task::Reserve& r : task.reserves) {
      if (r.fluent == f) p.has_reserve = true, p.reserve = r.level;
    }
    std::vector<stn::ResourceChange> mine, least;
    bool spread = false;
    for (const LevelChange& c : changes) {
      if (c.fluent != f) continue;
      const Step& s = plan.steps[c.step];
      mine.push_back({c.at == Happening::kStart ? s.start : s.end, c.amount});
      least.push_back({c.at == Happening::kStart ? s.start : s.end, c.least});
      spread = spread || c.least != c.amount;
      p.at_end += c.amount;
    }
    absl::StatusOr<stn::Envelope> e = stn::ComputeEnvelope(plan.stn, p.now, mine);
    if (e.ok() && spread) {
      // The highest levels are those of the least consumption: a second envelope.
      absl::StatusOr<stn::Envelope> hi = stn::ComputeEnvelope(plan.stn, p.now, least);
      if (hi.ok()) {
        std::vector<Time> times;
        for (const stn::EnvelopeStep& s : e->steps) times.push_back(s.from);
        for (const stn::EnvelopeStep& s : hi->steps) times.push_back(s.from);
        std::sort(times.begin(), times.end());
        times.erase(std::unique(times.begin(), times.end()), times.end());
        std::vector<stn::EnvelopeStep> steps;
        for (Time t : times) steps.push_back({t, e->At(t).min_level, hi->At(t).max_level});
        e->steps = std::move(steps);
        e->highest = hi->highest;
        e->highest_at = hi->highest_at;
      }
    }
    if (e.ok()) {
      p.envelope = std::move(*e);
    } else {
      // A change with no bounded time: the earliest schedule's profile, flagged inexact.
      p.exact = false;
      stn::Envelope& env = p.envelope;
      env.initial = env.lowest = env.highest = p.now;
      double level = p.now;
      std::vector<std::pair<Time, double>> at;
      for (const stn::ResourceChange& c : mine) at.push_back({plan.stn.lb(c.at), c.amount});
      std::stable_sort(at.begin(), at.end(),
                       [](const auto& x, const auto& y) { return x.first < y.first; });
      for (const auto& [t, amount] : at) {
        level += amount;
        if (!env.steps.empty() && env.steps.back().from == t) {
          env.steps.back().min_level = env.steps.back().max_level = level;
        } else {
          env.steps.push_back({t, level, level});
        }
        if (level < env.lowest) env.lowest = level, env.lowest_at = t;
        if (level > env.highest) env.highest = level, env.highest_at = t;
      }
    }
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace sextant::planner::replan
