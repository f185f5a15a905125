#include "planner/uncertainty.h"

#include <cmath>
#include <cstdlib>
#include <algorithm>
#include <limits>

#include "absl/container/flat_hash_map.h"
#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"

namespace sextant::planner {

namespace {

// Percent of a duration, rounded outwards: down for the shortest, up for the longest, so that
// the range always holds every duration the rule allows. The 1e-9 absorbs binary fractions
// (90% of 10 is 9, not 8.999...).
Time Scaled(Time d, double percent, bool up) {
  const double v = static_cast<double>(d) * percent / 100.0;
  return static_cast<Time>(up ? std::ceil(v - 1e-9) : std::floor(v + 1e-9));
}

using Kind = DurationDistribution::Kind;

// The distribution's own fields, checked against the range (in percent; both 0: the domain's
// bounds, then only positivity can be checked).
absl::Status CheckDistribution(const ContingentRule& r) {
  const bool domain_bounds = r.min_percent == 0 && r.max_percent == 0;
  auto within = [&](double p) {
    return domain_bounds ? p > 0 && p <= 1000 : p >= r.min_percent && p <= r.max_percent;
  };
  const std::string range =
      domain_bounds ? std::string("(0, 1000]")
                    : absl::StrCat("[", r.min_percent, ", ", r.max_percent, "] (the range)");
  if (r.distribution != Kind::kNormal && (r.mean_percent != 0 || r.stddev_percent != 0)) {
    return absl::InvalidArgumentError(absl::StrCat(
        r.where, ".mean_percent, stddev_percent: only a NORMAL distribution takes them"));
  }
  if (r.distribution != Kind::kEmpirical && !r.past_percent.empty()) {
    return absl::InvalidArgumentError(absl::StrCat(
        r.where, ".past_percent: only an EMPIRICAL distribution takes past durations"));
  }
  if (r.distribution == Kind::kNormal) {
    if (!(r.stddev_percent > 0 && r.stddev_percent <= 1000)) {
      return absl::InvalidArgumentError(absl::StrCat(
          r.where, ".stddev_percent: ", r.stddev_percent, " is not in (0, 1000]"));
    }
    if (!within(r.mean_percent)) {
      return absl::InvalidArgumentError(absl::StrCat(
          r.where, ".mean_percent: ", r.mean_percent, " is not in ", range));
    }
  }
  if (r.distribution == Kind::kEmpirical) {
    if (r.past_percent.empty()) {
      return absl::InvalidArgumentError(absl::StrCat(
          r.where, ".past_percent: an EMPIRICAL distribution needs at least one past duration"));
    }
    if (r.past_percent.size() > kMaxPastDurations) {
      return absl::InvalidArgumentError(absl::StrCat(r.where, ".past_percent: ",
                                                     r.past_percent.size(), " entries; at most ",
                                                     kMaxPastDurations));
    }
    for (size_t i = 0; i < r.past_percent.size(); ++i) {
      if (!within(r.past_percent[i])) {
        return absl::InvalidArgumentError(absl::StrCat(r.where, ".past_percent[", i, "]: ",
                                                       r.past_percent[i], " is not in ", range));
      }
    }
  }
  return absl::OkStatus();
}

// The rule's distribution for one ground action whose domain duration is `base` (its shortest)
// and whose widened range is [lo, hi], in ticks.
DurationDistribution DistributionFor(const ContingentRule& r, Time base, Time lo, Time hi) {
  DurationDistribution d;
  d.kind = r.distribution;
  const double b = static_cast<double>(base);
  if (d.kind == Kind::kNormal) {
    d.mean = b * r.mean_percent / 100.0;
    d.stddev = std::max(1e-9, b * r.stddev_percent / 100.0);
  }
  for (double p : r.past_percent) {
    d.past.push_back(std::clamp<Time>(std::llround(b * p / 100.0), lo, hi));
  }
  std::sort(d.past.begin(), d.past.end());
  return d;
}

// The standard normal's CDF and its inverse (Acklam's rational approximation, refined by one
// Halley step on erfc: about 1e-15 relative; no packaged library here has a quantile).
double NormalCdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

double NormalQuantile(double p) {
  if (p <= 0) return -std::numeric_limits<double>::infinity();
  if (p >= 1) return std::numeric_limits<double>::infinity();
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,
                                 -2.759285104469687e+02, 1.383577518672690e+02,
                                 -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02,
                                 -1.556989798598866e+02, 6.680131188771972e+01,
                                 -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01,
                                 -2.400758277161838e+00, -2.549732539343734e+00,
                                 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01,
                                 2.445134137142996e+00, 3.754408661907416e+00};
  constexpr double kLow = 0.02425;
  double x;
  if (p < kLow || p > 1 - kLow) {
    const double q = std::sqrt(-2 * std::log(p < kLow ? p : 1 - p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
    if (p > 1 - kLow) x = -x;
  } else {
    const double q = p - 0.5;
    const double r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
  }
  const double e = NormalCdf(x) - p;
  const double u = e * std::sqrt(2 * M_PI) * std::exp(x * x / 2);
  return x - u / (1 + x * u / 2);
}

}  // namespace

Time DrawContingentDuration(const GroundAction& a, double unit) {
  const Time lo = std::max<Time>(0, a.min_duration);
  const Time hi = std::max(lo, a.max_duration);
  unit = std::clamp(unit, 0.0, std::nextafter(1.0, 0.0));
  const DurationDistribution& d = a.distribution;
  switch (d.kind) {
    case Kind::kUniform: {
      const Time span = hi - lo + 1;
      return lo + std::min(span - 1, static_cast<Time>(unit * static_cast<double>(span)));
    }
    case Kind::kNormal: {
      // Inverse CDF of the normal truncated to [lo, hi]: unit maps into [F(lo), F(hi)].
      const double fa = NormalCdf((static_cast<double>(lo) - d.mean) / d.stddev);
      const double fb = NormalCdf((static_cast<double>(hi) - d.mean) / d.stddev);
      if (!(fb - fa > 1e-12)) return std::clamp<Time>(std::llround(d.mean), lo, hi);
      const double x = d.mean + d.stddev * NormalQuantile(fa + unit * (fb - fa));
      return std::clamp<Time>(std::llround(x), lo, hi);
    }
    case Kind::kEmpirical: {
      if (d.past.empty()) return lo;
      const size_t n = d.past.size();
      return d.past[std::min(n - 1, static_cast<size_t>(unit * static_cast<double>(n)))];
    }
  }
  return lo;
}

absl::Status CheckRuleAction(const Task& task, const std::string& action,
                             const std::string& where) {
  const std::string lower = absl::AsciiStrToLower(action);
  if (lower.empty()) return absl::InvalidArgumentError(absl::StrCat(where, ".action: empty"));
  if (lower == "*") return absl::OkStatus();
  for (const SchemaInfo& s : task.schemas) {
    if (s.name == lower) return absl::OkStatus();
  }
  return absl::InvalidArgumentError(absl::StrCat(where, ".action: no durative action '", action,
                                                 "' in domain ", task.domain_name));
}

absl::Status ApplyContingentRules(Task& task, const std::vector<ContingentRule>& rules) {
  // Check everything first: a refused rule leaves the task as it was.
  for (const ContingentRule& r : rules) {
    if (absl::Status st = CheckRuleAction(task, r.action, r.where); !st.ok()) return st;
    const bool domain_bounds = r.min_percent == 0 && r.max_percent == 0;
    if (!domain_bounds && !(r.min_percent > 0 && r.min_percent <= 100)) {
      return absl::InvalidArgumentError(absl::StrCat(
          r.where, ".min_percent: ", r.min_percent, " is not in (0, 100]"));
    }
    if (!domain_bounds && !(r.max_percent >= 100 && r.max_percent <= 1000)) {
      return absl::InvalidArgumentError(absl::StrCat(
          r.where, ".max_percent: ", r.max_percent, " is not in [100, 1000]"));
    }
    if (absl::Status st = CheckDistribution(r); !st.ok()) return st;
  }
  for (GroundAction& a : task.actions) {
    const ContingentRule* rule = nullptr;
    for (const ContingentRule& r : rules) {
      const std::string action = absl::AsciiStrToLower(r.action);
      if (action == "*" || action == a.schema) rule = &r;
    }
    if (rule == nullptr) continue;
    a.contingent = true;
    const Time base = a.min_duration;
    if (rule->min_percent != 0 || rule->max_percent != 0) {
      a.min_duration = Scaled(a.min_duration, rule->min_percent, /*up=*/false);
      a.max_duration = Scaled(a.max_duration, rule->max_percent, /*up=*/true);
    }
    a.distribution = DistributionFor(*rule, base, a.min_duration, a.max_duration);
  }
  return absl::OkStatus();
}

absl::StatusOr<ContingentRule> ParseContingentRule(std::string_view view) {
  const std::string text(view);  // Debian's Abseil takes its own string_view, not std's
  const std::vector<std::string> parts = absl::StrSplit(text, ':');
  ContingentRule r;
  r.where = absl::StrCat("--contingent ", text);
  r.action = parts[0];
  auto bad = [&](std::string_view why) {
    return absl::InvalidArgumentError(absl::StrCat(
        "--contingent '", text, "': ", std::string(why),
        " (expected ACTION, ACTION:MIN%:MAX% or ACTION:MIN%:MAX%:DISTRIBUTION with uniform, "
        "normal:MEAN%:STDDEV% or empirical:P1,P2,... e.g. go:90:130:normal:100:8)"));
  };
  if (parts.size() == 2) return bad("a range needs MIN%:MAX%");
  if (parts.size() >= 3 && (!absl::SimpleAtod(parts[1], &r.min_percent) ||
                            !absl::SimpleAtod(parts[2], &r.max_percent))) {
    return bad("the percentages must be numbers");
  }
  if (parts.size() >= 4) {
    const std::string kind = absl::AsciiStrToLower(parts[3]);
    if (kind == "uniform" && parts.size() == 4) {
      r.distribution = DurationDistribution::Kind::kUniform;
    } else if (kind == "normal" && parts.size() == 6) {
      r.distribution = DurationDistribution::Kind::kNormal;
      if (!absl::SimpleAtod(parts[4], &r.mean_percent) ||
          !absl::SimpleAtod(parts[5], &r.stddev_percent)) {
        return bad("normal's MEAN% and STDDEV% must be numbers");
      }
    } else if (kind == "empirical" && parts.size() == 5) {
      r.distribution = DurationDistribution::Kind::kEmpirical;
      for (absl::string_view p : absl::StrSplit(parts[4], ',')) {
        double v = 0;
        if (!absl::SimpleAtod(p, &v)) return bad("empirical's past durations must be numbers");
        r.past_percent.push_back(v);
      }
    } else {
      return bad(absl::StrCat("unknown distribution '", parts[3], "' or wrong field count"));
    }
  }
  if (r.action.empty()) {
    return absl::InvalidArgumentError(absl::StrCat("--contingent '", text, "': no action"));
  }
  return r;
}

std::shared_ptr<Task> DurationsChosen(const Task& task) {
  auto chosen = std::make_shared<Task>(task);
  for (GroundAction& a : chosen->actions) a.contingent = false;
  return chosen;
}

std::vector<stn::ContingentLink> ContingentLinks(const Plan& plan) {
  std::vector<stn::ContingentLink> links;
  if (plan.task == nullptr) return links;
  // Most tasks have no contingent action: then there is nothing to look up (Valid() asks this
  // for every plan the replanner tries).
  bool any = false;
  for (const GroundAction& a : plan.task->actions) any = any || a.contingent;
  if (!any) return links;
  // The duration constraint of each contingent step (start -> end), found in one pass: the
  // link stands for it (nature's range, not a requirement the executive must meet). Only the
  // steps still running or to run are looked up (the executive asks after every execution).
  absl::flat_hash_map<std::pair<stn::TimepointId, stn::TimepointId>, stn::ConstraintId> duration;
  for (const Step& s : plan.steps) {
    if (s.active && s.kind == StepKind::kAction && s.start != s.end &&
        s.status != StepStatus::kFailed && s.action >= 0 &&
        s.action < static_cast<ActionId>(plan.task->actions.size()) &&
        plan.task->actions[s.action].contingent && !plan.stn.IsExecuted(s.end)) {
      duration.try_emplace({s.start, s.end}, -1);
    }
  }
  for (stn::ConstraintId c = 0; c < plan.stn.num_constraint_ids() && !duration.empty(); ++c) {
    if (!plan.stn.IsActive(c)) continue;
    const stn::Constraint& k = plan.stn.constraint(c);
    auto it = duration.find({k.from, k.to});
    if (it != duration.end() && it->second < 0) it->second = c;
  }
  for (const Step& s : plan.steps) {
    if (!s.active || s.kind != StepKind::kAction || s.start == s.end) continue;
    if (s.status == StepStatus::kFailed) continue;
    if (s.action < 0 || s.action >= static_cast<ActionId>(plan.task->actions.size())) continue;
    const GroundAction& a = plan.task->actions[s.action];
    if (!a.contingent) continue;
    // An executed end is a fact, not a choice of nature any more (and may lie outside the
    // bounds: an end the replanner absorbed), so its link is left out.
    if (plan.stn.IsExecuted(s.end)) continue;
    stn::ContingentLink l;
    l.activation = s.start;
    l.contingent = s.end;
    l.lower = a.min_duration;
    l.upper = a.max_duration;
    if (plan.stn.IsExecuted(s.start) && stn::IsFinite(plan.stn.now())) {
      const Time ran = plan.stn.now() - plan.stn.lb(s.start);
      // Running past its bounds: the model did not foresee it, and the end comes when it
      // comes. It is checked as ending now (within the observation delay), as the STN
      // follows a late end with now, so that what depends on it is planned from now on.
      if (ran > a.max_duration + plan.observation_delay) l.lower = l.upper = ran;
    }
    l.label = ActionToString(a);
    if (auto it = duration.find({s.start, s.end}); it != duration.end() && it->second >= 0) {
      const stn::Constraint& k = plan.stn.constraint(it->second);
      // Only the duration itself: a tighter or other constraint between the two stays a
      // requirement (and a plan that squeezes nature's range is then not controllable).
      if (k.min == a.min_duration && k.max == a.max_duration) l.constraint = it->second;
    }
    links.push_back(std::move(l));
  }
  return links;
}

std::string DynamicControlProblem(const Plan& plan, bool fold_executed) {
  const std::vector<stn::ContingentLink> links = ContingentLinks(plan);
  if (links.empty()) return "";
  stn::DcOptions options;
  options.reaction_delay = plan.observation_delay;
  options.fold_executed = fold_executed;
  absl::StatusOr<stn::DcResult> r = stn::CheckDynamicControllability(plan.stn, links, options);
  if (!r.ok()) return std::string(r.status().message());
  return r->controllable ? "" : r->message;
}

}  // namespace sextant::planner
