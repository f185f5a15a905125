#include "planner/resources.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>
#include <utility>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "planner/uncertainty.h"

namespace sextant::planner {
namespace {

// "( battery   auv1 )" -> "(battery auv1)": names compare as PDDL reads them.
std::string Normalized(std::string_view text) {
  std::string spaced;
  for (char c : text) {
    if (c == '(' || c == ')') {
      spaced += ' ';
      spaced += c;
      spaced += ' ';
    } else {
      spaced += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    }
  }
  std::vector<std::string> words = absl::StrSplit(spaced, ' ', absl::SkipWhitespace());
  std::string out;
  for (size_t i = 0; i < words.size(); ++i) {
    const bool tight = i == 0 || words[i] == ")" || words[i - 1] == "(";
    if (!tight) out += ' ';
    out += words[i];
  }
  return out;
}

}  // namespace

absl::StatusOr<FluentId> FindFluent(const Task& task, const std::string& text,
                                    const std::string& where) {
  const std::string want = Normalized(text);
  std::vector<std::string> names;
  for (FluentId f = 0; f < static_cast<FluentId>(task.fluents.size()); ++f) {
    const std::string name = FluentToString(task.fluents[f]);
    if (Normalized(name) == want) return f;
    names.push_back(name);
  }
  if (names.empty()) {
    return absl::NotFoundError(absl::StrCat(
        where, ": ", text, " is not a numeric fluent that an action changes: the domain changes "
        "no number (nothing to keep a reserve of)"));
  }
  return absl::NotFoundError(absl::StrCat(
      where, ": ", text, " is not a numeric fluent that an action changes (a function no action "
      "changes is a constant); the task's are ", absl::StrJoin(names, ", ")));
}

absl::Status ApplyConsumptionRules(Task& task, const std::vector<ConsumptionRule>& rules) {
  std::vector<FluentId> fluents;  // per rule, -1: every one
  for (const ConsumptionRule& r : rules) {
    if (absl::Status st = CheckRuleAction(task, r.action, r.where); !st.ok()) return st;
    if (!(r.min_percent > 0 && r.min_percent <= 100)) {
      return absl::InvalidArgumentError(
          absl::StrCat(r.where, ".min_percent: ", r.min_percent, " is not in (0, 100]"));
    }
    if (!(r.max_percent >= 100 && r.max_percent <= 1000)) {
      return absl::InvalidArgumentError(
          absl::StrCat(r.where, ".max_percent: ", r.max_percent, " is not in [100, 1000]"));
    }
    if (r.fluent.empty()) {
      fluents.push_back(-1);
    } else {
      absl::StatusOr<FluentId> f = FindFluent(task, r.fluent, r.where + ".fluent");
      if (!f.ok()) return f.status();
      fluents.push_back(*f);
    }
  }
  for (ActionId id = 0; id < static_cast<ActionId>(task.actions.size()); ++id) {
    GroundAction& a = task.actions[id];
    for (NumericEffect& e : a.num_effects) {
      if (e.op != AssignOp::kDecrease) continue;
      const ConsumptionRule* rule = nullptr;  // a later rule wins
      for (size_t i = 0; i < rules.size(); ++i) {
        const std::string action = absl::AsciiStrToLower(rules[i].action);
        if ((action == "*" || action == a.schema) && (fluents[i] < 0 || fluents[i] == e.fluent)) {
          rule = &rules[i];
        }
      }
      if (rule == nullptr) continue;
      const double most = rule->max_percent / 100;
      e.value.constant *= most;
      for (LinearTerm& t : e.value.terms) t.coef *= most;
      bool seen = false;
      for (Task::ConsumptionSpread& s : task.consumption_spread) {
        if (s.action == id && s.fluent == e.fluent) {
          s.least = rule->min_percent / rule->max_percent;
          s.most = most;
          seen = true;
        }
      }
      if (!seen) {
        task.consumption_spread.push_back(
            {id, e.fluent, rule->min_percent / rule->max_percent, most});
      }
    }
  }
  return absl::OkStatus();
}

absl::Status ApplyResourceRules(Task& task, const std::vector<ResourceRule>& rules) {
  std::vector<std::pair<FluentId, const ResourceRule*>> found;
  std::set<FluentId> seen;
  for (const ResourceRule& r : rules) {
    absl::StatusOr<FluentId> f = FindFluent(task, r.fluent, r.where + ".fluent");
    if (!f.ok()) return f.status();
    if (!seen.insert(*f).second) {
      return absl::InvalidArgumentError(
          absl::StrCat(r.where, ".fluent: ", r.fluent, " is declared twice"));
    }
    if (r.has_reserve && !std::isfinite(r.reserve)) {
      return absl::InvalidArgumentError(absl::StrCat(r.where, ".reserve: not a finite number"));
    }
    found.emplace_back(*f, &r);
  }
  for (const auto& [f, r] : found) {
    task.fluent_units.resize(task.fluents.size());
    task.fluent_units[f] = r->unit;
    if (!r->has_reserve) continue;
    const int32_t index = static_cast<int32_t>(task.reserves.size());
    task.reserves.push_back({f, r->reserve});
    for (GroundAction& a : task.actions) {
      std::vector<NumericCondition> added;
      for (const NumericEffect& e : a.num_effects) {
        if (e.fluent != f) continue;
        // level - v - reserve >= 0 for a decrease by v; level + v - reserve for an increase
        // (v may be negative); level after an assign or a scale is not linear in what it
        // reads in general, so only additive changes carry the floor.
        if (e.op != AssignOp::kDecrease && e.op != AssignOp::kIncrease) continue;
        NumericCondition c;
        c.when = e.when;
        c.cmp = Comparison::kGreaterEq;
        c.reserve = index;
        const double sign = e.op == AssignOp::kDecrease ? -1 : 1;
        c.expr.constant = sign * e.value.constant - r->reserve;
        std::vector<LinearTerm> terms = {{f, 1.0}};
        for (const LinearTerm& t : e.value.terms) terms.push_back({t.fluent, sign * t.coef});
        std::sort(terms.begin(), terms.end(),
                  [](const LinearTerm& x, const LinearTerm& y) { return x.fluent < y.fluent; });
        for (const LinearTerm& t : terms) {
          if (!c.expr.terms.empty() && c.expr.terms.back().fluent == t.fluent) {
            c.expr.terms.back().coef += t.coef;
          } else {
            c.expr.terms.push_back(t);
          }
        }
        std::erase_if(c.expr.terms, [](const LinearTerm& t) { return t.coef == 0; });
        added.push_back(std::move(c));
      }
      a.num_conditions.insert(a.num_conditions.end(), added.begin(), added.end());
    }
  }
  return absl::OkStatus();
}

std::shared_ptr<const Task> WithoutReserves(const Task& task) {
  auto out = std::make_shared<Task>(task);
  for (GroundAction& a : out->actions) {
    std::erase_if(a.num_conditions, [](const NumericCondition& c) { return c.reserve >= 0; });
  }
  return out;
}

}  // namespace sextant::planner
