#include "planner/pddl/names.h"

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "planner/pddl/sexpr.h"

namespace sextant::planner::pddl {
namespace {

std::string Lower(std::string_view s) {
  std::string out(s);
  absl::AsciiStrToLower(&out);
  return out;
}

bool SameNames(std::string_view name, const std::vector<std::string>& args, const std::string& have_name,
               const std::vector<std::string>& have_args) {
  if (Lower(name) != have_name || args.size() != have_args.size()) return false;
  for (size_t i = 0; i < args.size(); ++i) {
    if (Lower(args[i]) != have_args[i]) return false;
  }
  return true;
}

// (name a b ...) with atom arguments.
absl::Status ReadCall(const SExpr& e, std::string_view source, std::string* name, std::vector<std::string>* args) {
  if (!e.is_list || e.items.empty() || !e.items[0].IsAtom()) {
    return ErrorAt(source, e.loc, absl::StrCat("expected (name args...), found ", e.ToString()));
  }
  *name = e.items[0].atom;
  for (size_t i = 1; i < e.items.size(); ++i) {
    if (!e.items[i].IsAtom()) return ErrorAt(source, e.items[i].loc, "expected an object name, found a list");
    if (e.items[i].atom[0] == '?') {
      return ErrorAt(source, e.items[i].loc, absl::StrCat("variable '", e.items[i].atom, "' in a ground literal"));
    }
    args->push_back(e.items[i].atom);
  }
  return absl::OkStatus();
}

}  // namespace

std::string NameIndex::KeyOf(std::string_view name, const std::vector<std::string>& args) {
  std::string key = Lower(name);
  for (const std::string& a : args) {
    key.push_back(' ');
    key.append(Lower(a));
  }
  return key;
}

NameIndex::NameIndex(const Task& task) {
  for (size_t i = 0; i < task.facts.size(); ++i) {
    facts_[KeyOf(task.facts[i].predicate, task.facts[i].args)] = static_cast<FactId>(i);
  }
  for (size_t i = 0; i < task.actions.size(); ++i) {
    // The variants of an ADL action share its name: the first one stands for it, as in
    // planner/plan/plan_reader.h (planner/pddl/variants.h picks the one a plan uses).
    actions_.try_emplace(KeyOf(task.actions[i].schema, task.actions[i].args), static_cast<ActionId>(i));
  }
  for (const PredicateInfo& p : task.predicates) predicates_[p.name] = p;
  for (const SchemaInfo& s : task.schemas) schema_arity_[s.name] = s.arity;
  for (const std::string& o : task.objects) objects_[o] = 1;
}

std::optional<FactId> NameIndex::FindFact(std::string_view predicate, const std::vector<std::string>& args) const {
  auto it = facts_.find(KeyOf(predicate, args));
  if (it == facts_.end()) return std::nullopt;
  return it->second;
}

std::optional<ActionId> NameIndex::FindAction(std::string_view schema, const std::vector<std::string>& args) const {
  auto it = actions_.find(KeyOf(schema, args));
  if (it == actions_.end()) return std::nullopt;
  return it->second;
}

absl::StatusOr<GroundLiteral> NameIndex::ParseLiteral(std::string_view text, std::string_view source) const {
  absl::StatusOr<SExpr> e = ReadSExpr(text, source);
  if (!e.ok()) return e.status();
  GroundLiteral lit;
  const SExpr* atom = &*e;
  if (e->HasHead("not")) {
    if (e->items.size() != 2) return ErrorAt(source, e->loc, "'not' takes exactly one argument");
    lit.positive = false;
    atom = &e->items[1];
  }
  std::string name;
  std::vector<std::string> args;
  absl::Status s = ReadCall(*atom, source, &name, &args);
  if (!s.ok()) return s;
  auto p = predicates_.find(name);
  if (p == predicates_.end()) {
    return absl::NotFoundError(absl::StrCat(FormatLocation(source, atom->items[0].loc), ": unknown predicate '", name, "'"));
  }
  if (static_cast<int32_t>(args.size()) != p->second.arity) {
    return ErrorAt(source, atom->loc, absl::StrCat("wrong number of arguments for predicate '", name, "': expected ",
                                                   p->second.arity, ", got ", args.size()));
  }
  for (size_t i = 0; i < args.size(); ++i) {
    if (!objects_.contains(args[i])) {
      return absl::NotFoundError(
          absl::StrCat(FormatLocation(source, atom->items[i + 1].loc), ": unknown object '", args[i], "'"));
    }
  }
  std::optional<FactId> id = FindFact(name, args);
  if (!id) {
    const std::string why = p->second.is_static
                                ? "is static (no action changes it), so it is not a fact of the task"
                                : "can never become true (no action reachable from the initial state adds it)";
    return absl::FailedPreconditionError(absl::StrCat(FormatLocation(source, atom->loc), ": ", atom->ToString(), " ", why));
  }
  lit.fact = *id;
  return lit;
}

absl::StatusOr<ActionId> NameIndex::ParseAction(std::string_view text, std::string_view source) const {
  absl::StatusOr<SExpr> e = ReadSExpr(text, source);
  if (!e.ok()) return e.status();
  std::string name;
  std::vector<std::string> args;
  absl::Status s = ReadCall(*e, source, &name, &args);
  if (!s.ok()) return s;
  auto a = schema_arity_.find(name);
  if (a == schema_arity_.end()) {
    return absl::NotFoundError(absl::StrCat(FormatLocation(source, e->items[0].loc), ": unknown action '", name, "'"));
  }
  if (static_cast<int32_t>(args.size()) != a->second) {
    return ErrorAt(source, e->loc, absl::StrCat("wrong number of arguments for action '", name, "': expected ",
                                                a->second, ", got ", args.size()));
  }
  for (size_t i = 0; i < args.size(); ++i) {
    if (!objects_.contains(args[i])) {
      return absl::NotFoundError(
          absl::StrCat(FormatLocation(source, e->items[i + 1].loc), ": unknown object '", args[i], "'"));
    }
  }
  std::optional<ActionId> id = FindAction(name, args);
  if (!id) {
    return absl::FailedPreconditionError(absl::StrCat(FormatLocation(source, e->loc), ": ", e->ToString(),
                                                      " is not applicable in this task (a static condition is "
                                                      "false, a condition is unreachable, or its duration is undefined)"));
  }
  return *id;
}

std::optional<FactId> FindFact(const Task& task, std::string_view predicate, const std::vector<std::string>& args) {
  for (size_t i = 0; i < task.facts.size(); ++i) {
    if (SameNames(predicate, args, task.facts[i].predicate, task.facts[i].args)) return static_cast<FactId>(i);
  }
  return std::nullopt;
}

std::optional<ActionId> FindAction(const Task& task, std::string_view schema, const std::vector<std::string>& args) {
  for (size_t i = 0; i < task.actions.size(); ++i) {
    if (SameNames(schema, args, task.actions[i].schema, task.actions[i].args)) return static_cast<ActionId>(i);
  }
  return std::nullopt;
}

}  // namespace sextant::planner::pddl
