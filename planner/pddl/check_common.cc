#include "planner/pddl/check_common.h"

#include <algorithm>
#include <array>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"

namespace sextant::planner::pddl {
namespace {

std::string S(std::string_view v) { return std::string(v); }

// Requirements of PDDL 1.2 - 3.1. Declaring one is never an error by itself: many real domains
// declare more than they use (":adl", ":fluents" with only static functions). What is outside
// the subset is refused where it is used, with its place.
constexpr std::array<std::string_view, 22> kKnownRequirements = {
    ":strips",         ":typing",           ":negative-preconditions", ":disjunctive-preconditions",
    ":equality",       ":existential-preconditions", ":universal-preconditions",
    ":quantified-preconditions", ":conditional-effects", ":fluents", ":numeric-fluents",
    ":object-fluents", ":adl",              ":durative-actions",       ":duration-inequalities",
    ":continuous-effects", ":derived-predicates", ":timed-initial-literals", ":preferences",
    ":constraints",    ":action-costs",     ":time"};

}  // namespace

bool TypeTable::SetIsSubtype(const TypeSet& t, const TypeSet& u) const {
  for (TypeId a : t) {
    bool found = false;
    for (TypeId b : u) found = found || IsSubtype(a, b);
    if (!found) return false;
  }
  return true;
}

bool TypeTable::SetsOverlap(const TypeSet& t, const TypeSet& u) const {
  for (TypeId a : t) {
    for (TypeId b : u) {
      if (IsSubtype(a, b) || IsSubtype(b, a)) return true;
    }
  }
  return false;
}

std::string TypeTable::SetToString(const TypeSet& t) const {
  if (t.size() == 1) return names[t[0]];
  std::vector<std::string> parts;
  for (TypeId id : t) parts.push_back(names[id]);
  return absl::StrCat("(either ", absl::StrJoin(parts, " "), ")");
}

bool IsValidName(std::string_view name) {
  if (name.empty()) return false;
  const char c0 = name[0];
  if (!((c0 >= 'a' && c0 <= 'z') || c0 == '_')) return false;
  for (char c : name) {
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' || c == '_')) return false;
  }
  return true;
}

absl::Status CheckName(std::string_view file, const SExpr& e, std::string_view what) {
  if (!e.IsAtom()) {
    return ErrorAt(file, e.loc, absl::StrCat("expected ", S(what), ", found a list ", e.ToString()));
  }
  if (!IsValidName(e.atom)) {
    return ErrorAt(file, e.loc, absl::StrCat("invalid ", S(what), " '", e.atom, "'"));
  }
  return absl::OkStatus();
}

absl::StatusOr<TypeSet> ParseTypeRef(std::string_view file, const SExpr& e, const TypeTable& types) {
  TypeSet out;
  auto resolve = [&](const SExpr& name) -> absl::Status {
    if (!name.IsAtom()) return ErrorAt(file, name.loc, "expected a type name, found a list");
    auto it = types.by_name.find(name.atom);
    if (it == types.by_name.end()) {
      return ErrorAt(file, name.loc, absl::StrCat("unknown type '", name.atom, "'"));
    }
    out.push_back(it->second);
    return absl::OkStatus();
  };
  if (e.IsAtom()) {
    SEXTANT_PDDL_RETURN_IF_ERROR(resolve(e));
  } else if (e.HasHead("either") && e.items.size() >= 2) {
    for (size_t i = 1; i < e.items.size(); ++i) SEXTANT_PDDL_RETURN_IF_ERROR(resolve(e.items[i]));
  } else {
    return ErrorAt(file, e.loc, absl::StrCat("expected a type or (either ...), found ", e.ToString()));
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

absl::StatusOr<std::vector<TypedEntry>> ParseTypedList(std::string_view file,
                                                       const std::vector<SExpr>& items,
                                                       size_t begin, const TypeTable& types,
                                                       bool variables) {
  std::vector<TypedEntry> out;
  size_t pending = 0;  // entries of `out` still waiting for their type
  for (size_t i = begin; i < items.size(); ++i) {
    const SExpr& e = items[i];
    if (e.IsAtom("-")) {
      if (i + 1 >= items.size()) return ErrorAt(file, e.loc, "'-' must be followed by a type");
      if (pending == out.size()) return ErrorAt(file, e.loc, "'-' with no names before it");
      absl::StatusOr<TypeSet> t = ParseTypeRef(file, items[i + 1], types);
      if (!t.ok()) return t.status();
      for (size_t k = pending; k < out.size(); ++k) out[k].types = *t;
      pending = out.size();
      ++i;
      continue;
    }
    if (!e.IsAtom()) {
      return ErrorAt(file, e.loc, absl::StrCat("expected a ", variables ? "variable" : "name",
                                               ", found a list ", e.ToString()));
    }
    if (variables) {
      if (e.atom.size() < 2 || e.atom[0] != '?' || !IsValidName(std::string_view(e.atom).substr(1))) {
        return ErrorAt(file, e.loc, absl::StrCat("expected a variable like ?x, found '", e.atom, "'"));
      }
    } else {
      SEXTANT_PDDL_RETURN_IF_ERROR(CheckName(file, e, "name"));
    }
    out.push_back(TypedEntry{e.atom, e.loc, TypeSet{kObjectType}});
  }
  return out;
}

absl::StatusOr<Term> ParseTerm(const Scope& scope, const SExpr& e) {
  if (!e.IsAtom()) {
    if (e.is_list && !e.items.empty() && e.items[0].IsAtom() &&
        scope.domain->function_by_name.contains(e.items[0].atom)) {
      return UnsupportedAt(scope.file, e.loc,
                           absl::StrCat("object fluent or function term ", e.ToString(),
                                        " as an argument"));
    }
    return ErrorAt(scope.file, e.loc, absl::StrCat("expected a variable or an object, found ", e.ToString()));
  }
  Term term;
  if (e.atom[0] == '?') {
    if (scope.var_names == nullptr) {
      return ErrorAt(scope.file, e.loc, absl::StrCat("variable '", e.atom, "' where only objects are allowed"));
    }
    // From the innermost: a quantified variable shadows a parameter of the same name.
    for (size_t i = scope.var_names->size(); i-- > 0;) {
      if ((*scope.var_names)[i] == e.atom) {
        term.is_var = true;
        term.id = static_cast<int32_t>(i);
        return term;
      }
    }
    return ErrorAt(scope.file, e.loc, absl::StrCat("unknown variable '", e.atom, "'"));
  }
  auto it = scope.object_by_name->find(e.atom);
  if (it == scope.object_by_name->end()) {
    return ErrorAt(scope.file, e.loc, absl::StrCat("unknown object '", e.atom, "'"));
  }
  term.id = it->second;
  return term;
}

TypeSet TermTypes(const Scope& scope, const Term& term) {
  return term.is_var ? (*scope.var_types)[term.id] : (*scope.objects)[term.id].types;
}

std::string TermName(const Scope& scope, const Term& term) {
  return term.is_var ? (*scope.var_names)[term.id] : (*scope.objects)[term.id].name;
}

absl::StatusOr<Atom> ParseAtom(const Scope& scope, const SExpr& e) {
  if (!e.is_list || e.items.empty() || !e.items[0].IsAtom()) {
    return ErrorAt(scope.file, e.loc, absl::StrCat("expected an atom like (pred args...), found ", e.ToString()));
  }
  const std::string& head = e.items[0].atom;
  Atom atom;
  atom.loc = e.loc;
  const TypeTable& types = scope.domain->types;
  if (head == "=") {
    if (e.items.size() != 3) {
      return ErrorAt(scope.file, e.loc, absl::StrCat("wrong number of arguments for '=': expected 2, got ",
                                                     e.items.size() - 1));
    }
    if (!e.items[1].IsAtom() || !e.items[2].IsAtom()) {
      return UnsupportedAt(scope.file, e.loc, absl::StrCat("numeric comparison ", e.ToString()));
    }
    atom.predicate = kEquality;
    for (size_t i = 1; i < 3; ++i) {
      absl::StatusOr<Term> t = ParseTerm(scope, e.items[i]);
      if (!t.ok()) return t.status();
      atom.args.push_back(*t);
    }
    return atom;
  }
  auto it = scope.domain->predicate_by_name.find(head);
  if (it == scope.domain->predicate_by_name.end()) {
    if (scope.domain->function_by_name.contains(head)) {
      return UnsupportedAt(scope.file, e.loc, absl::StrCat("function '", head, "' used as a condition or effect"));
    }
    return ErrorAt(scope.file, e.items[0].loc, absl::StrCat("unknown predicate '", head, "'"));
  }
  atom.predicate = it->second;
  const Predicate& pred = scope.domain->predicates[it->second];
  if (e.items.size() - 1 != pred.params.size()) {
    return ErrorAt(scope.file, e.loc,
                   absl::StrCat("wrong number of arguments for predicate '", head, "': expected ",
                                pred.params.size(), ", got ", e.items.size() - 1));
  }
  for (size_t i = 1; i < e.items.size(); ++i) {
    absl::StatusOr<Term> t = ParseTerm(scope, e.items[i]);
    if (!t.ok()) return t.status();
    const TypeSet& want = pred.params[i - 1];
    const TypeSet have = TermTypes(scope, *t);
    // An object must belong to the declared type. A variable may be declared more generally
    // (the grounder then only binds objects of the predicate's type), but not with an
    // unrelated type, which is always a modelling mistake.
    const bool ok = t->is_var ? types.SetsOverlap(have, want) : types.ObjectInType(have, want);
    if (!ok) {
      return ErrorAt(scope.file, e.items[i].loc,
                     absl::StrCat("type mismatch: argument ", i, " of '", head, "' must be of type ",
                                  types.SetToString(want), ", but '", TermName(scope, *t), "' is of type ",
                                  types.SetToString(have)));
    }
    atom.args.push_back(*t);
  }
  return atom;
}

absl::Status ParseCondition(const Scope& scope, const SExpr& e, std::vector<Literal>* out) {
  if (!e.is_list) {
    return ErrorAt(scope.file, e.loc, absl::StrCat("expected a condition, found '", e.atom, "'"));
  }
  if (e.items.empty()) return absl::OkStatus();
  const SExpr& head = e.items[0];
  if (!head.IsAtom()) return ErrorAt(scope.file, e.loc, "expected a condition, found a list of lists");
  const std::string& h = head.atom;
  if (h == "and") {
    for (size_t i = 1; i < e.items.size(); ++i) {
      SEXTANT_PDDL_RETURN_IF_ERROR(ParseCondition(scope, e.items[i], out));
    }
    return absl::OkStatus();
  }
  if (h == "not") {
    if (e.items.size() != 2) return ErrorAt(scope.file, e.loc, "'not' takes exactly one argument");
    const SExpr& inner = e.items[1];
    if (inner.HasHead("and") || inner.HasHead("or") || inner.HasHead("not") || inner.HasHead("imply")) {
      return UnsupportedAt(scope.file, e.loc, absl::StrCat("disjunctive condition ", e.ToString()));
    }
    if (inner.HasHead("forall") || inner.HasHead("exists")) {
      return UnsupportedAt(scope.file, e.loc, absl::StrCat("quantified condition ", e.ToString()));
    }
    absl::StatusOr<Atom> atom = ParseAtom(scope, inner);
    if (!atom.ok()) return atom.status();
    out->push_back(Literal{std::move(*atom), false});
    return absl::OkStatus();
  }
  if (h == "or" || h == "imply") {
    return UnsupportedAt(scope.file, e.loc, absl::StrCat("disjunctive condition (", h, " ...)"));
  }
  if (h == "forall" || h == "exists") {
    return UnsupportedAt(scope.file, e.loc, absl::StrCat("quantified condition (", h, " ...)"));
  }
  if (h == "preference") return UnsupportedAt(scope.file, e.loc, "PDDL3 preference");
  if (h == "<" || h == ">" || h == "<=" || h == ">=") {
    return UnsupportedAt(scope.file, e.loc, absl::StrCat("numeric condition (", h, " ...)"));
  }
  if (h == "when") return UnsupportedAt(scope.file, e.loc, "conditional effect (when ...)");
  if ((h == "at" && e.items.size() == 3 && (e.items[1].IsAtom("start") || e.items[1].IsAtom("end")) &&
       e.items[2].is_list) ||
      (h == "over" && e.items.size() == 3 && e.items[1].IsAtom("all"))) {
    return ErrorAt(scope.file, e.loc,
                   absl::StrCat("timed condition ", e.ToString(), " is not allowed here"));
  }
  if (h == "at" && e.items.size() == 3 && e.items[1].IsAtom() &&
      Rational::LooksNumeric(e.items[1].atom) && e.items[2].is_list) {
    return ErrorAt(scope.file, e.loc, "timed literal (at TIME ...) is only allowed in :init");
  }
  absl::StatusOr<Atom> atom = ParseAtom(scope, e);
  if (!atom.ok()) return atom.status();
  out->push_back(Literal{std::move(*atom), true});
  return absl::OkStatus();
}

absl::Status ParseRequirements(std::string_view file, const SExpr& section,
                               std::vector<std::string>* out) {
  for (size_t i = 1; i < section.items.size(); ++i) {
    const SExpr& r = section.items[i];
    if (!r.IsAtom()) return ErrorAt(file, r.loc, "expected a requirement like :typing, found a list");
    if (std::find(kKnownRequirements.begin(), kKnownRequirements.end(), r.atom) ==
        kKnownRequirements.end()) {
      return ErrorAt(file, r.loc, absl::StrCat("unknown requirement '", r.atom, "'"));
    }
    out->push_back(r.atom);
  }
  return absl::OkStatus();
}

}  // namespace sextant::planner::pddl
