// libFuzzer target: LoadTaskWithPddl3 (LoadTask, with PDDL3 read) on arbitrary bytes. The input is split into domain and problem at
// the first kSeparator (a PDDL comment line, so seeds stay readable PDDL); without one, all of it
// is the domain. Beyond "no crash, no hang, no leak", a loaded task must be well-formed and its
// name index must find every fact and action by its printed name.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "planner/pddl/load.h"
#include "planner/pddl/names.h"

namespace {

constexpr std::string_view kSeparator = "\n;;;; problem\n";

void Check(bool ok) {
  if (!ok) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace sextant::planner;
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const size_t split = input.find(kSeparator);
  const std::string_view domain = input.substr(0, split);
  const std::string_view problem =
      split == std::string_view::npos ? std::string_view() : input.substr(split + kSeparator.size());
  pddl::LoadOptions options;
  // Small limits: a blow-up must end in ResourceExhausted quickly, not in a fuzzer timeout.
  options.max_ground_actions = 20'000;
  options.max_facts = 20'000;
  options.max_binding_steps = 500'000;
  pddl::Pddl3Spec pddl3;
  absl::StatusOr<Task> task = pddl::LoadTaskWithPddl3(domain, "domain.pddl", problem, "problem.pddl", &pddl3, options);
  if (!task.ok()) {
    Check(!task.status().message().empty());
    return 0;
  }
  const auto n = static_cast<FactId>(task->facts.size());
  auto valid = [n](const std::vector<FactId>& ids) {
    for (FactId f : ids) Check(f >= 0 && f < n);
  };
  valid(task->init);
  valid(task->goal_pos);
  valid(task->goal_neg);
  for (const TimedLiteral& t : task->timed_literals) Check(t.fact >= 0 && t.fact < n && t.time >= 0);
  Check(task->fluent_init.size() == task->fluents.size());
  for (const pddl::Pddl3Constraint& c : pddl3.constraints) {
    for (const auto* conj : {&c.a, &c.b}) {
      for (const pddl::Pddl3Literal& l : *conj) Check(l.fact >= -1 && l.fact < n);
    }
    Check(c.t1 >= 0 && c.t2 >= 0 && !c.where.empty() && (c.hard() || c.weight >= 0));
  }
  pddl::NameIndex names(*task);
  for (FactId f = 0; f < n; ++f) {
    absl::StatusOr<pddl::GroundLiteral> lit = names.ParseLiteral(FactToString(task->facts[f]));
    Check(lit.ok() && lit->fact == f);
  }
  for (size_t a = 0; a < task->actions.size(); ++a) {
    const GroundAction& g = task->actions[a];
    Check(0 <= g.min_duration && g.min_duration <= g.max_duration);
    for (const auto* v : {&g.start_pos, &g.start_neg, &g.over_pos, &g.over_neg, &g.end_pos, &g.end_neg,
                          &g.start_add, &g.start_del, &g.end_add, &g.end_del}) {
      valid(*v);
    }
    // The variants of an ADL action share its name; the index finds the first of them.
    const auto nf = static_cast<FluentId>(task->fluents.size());
    auto valid_expr = [nf](const LinearExpr& e) {
      for (const LinearTerm& t : e.terms) Check(t.fluent >= 0 && t.fluent < nf && t.coef != 0);
    };
    for (const NumericCondition& c : g.num_conditions) valid_expr(c.expr);
    for (const NumericEffect& e : g.num_effects) {
      Check(e.fluent >= 0 && e.fluent < nf && e.when != NumericWhen::kOverAll);
      valid_expr(e.value);
    }
    absl::StatusOr<ActionId> id = names.ParseAction(ActionToString(g));
    Check(id.ok() && *id <= static_cast<ActionId>(a) && ActionToString(task->actions[*id]) == ActionToString(g));
  }
  return 0;
}
