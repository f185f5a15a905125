#ifndef SEXTANT_PLANNER_PDDL_CHECK_COMMON_H_
#define SEXTANT_PLANNER_PDDL_CHECK_COMMON_H_

// Pieces shared by the domain and problem checkers: typed lists, terms, atoms and
// goal descriptions, each resolved against the names in scope and type-checked.

#include <string>
#include <string_view>
#include <vector>

#include "absl/container/flat_hash_map.h"
#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "planner/pddl/ast.h"
#include "planner/pddl/sexpr.h"

namespace sextant::planner::pddl {

#define SEXTANT_PDDL_RETURN_IF_ERROR(expr)   \
  do {                                       \
    const absl::Status pddl_status = (expr); \
    if (!pddl_status.ok()) return pddl_status; \
  } while (false)

// Names in scope while checking a formula.
struct Scope {
  std::string_view file;
  const Domain* domain = nullptr;
  const std::vector<Object>* objects = nullptr;
  const absl::flat_hash_map<std::string, ObjectId>* object_by_name = nullptr;
  // Parameters of the enclosing action; null where variables are not allowed (problems).
  const std::vector<std::string>* var_names = nullptr;
  const std::vector<TypeSet>* var_types = nullptr;
};

struct TypedEntry {
  std::string name;
  Location loc;
  TypeSet types;
};

// "a b - t c - (either u v) d": names with their types (untyped ones are "object").
// `variables`: the names must be ?variables (parameters) or must not be (objects).
absl::StatusOr<std::vector<TypedEntry>> ParseTypedList(std::string_view file,
                                                       const std::vector<SExpr>& items,
                                                       size_t begin, const TypeTable& types,
                                                       bool variables);

// A type name or (either t1 t2 ...), resolved.
absl::StatusOr<TypeSet> ParseTypeRef(std::string_view file, const SExpr& e, const TypeTable& types);

// True if `name` is a syntactically valid PDDL name (letter first; letters, digits, - and _).
bool IsValidName(std::string_view name);
absl::Status CheckName(std::string_view file, const SExpr& e, std::string_view what);

absl::StatusOr<Term> ParseTerm(const Scope& scope, const SExpr& e);
// The types a term can have: a variable's declared types or an object's types.
TypeSet TermTypes(const Scope& scope, const Term& term);
std::string TermName(const Scope& scope, const Term& term);

// (pred t1 ... tn) or (= t1 t2), checked for arity and types.
absl::StatusOr<Atom> ParseAtom(const Scope& scope, const SExpr& e);

// A goal description: a literal, (not literal), (and GD ...) or (); anything else is refused
// with the feature's name. Appends the literals of the conjunction to `out`.
absl::Status ParseCondition(const Scope& scope, const SExpr& e, std::vector<Literal>* out);

// Checks a requirement list (:requirements :strips ...).
absl::Status ParseRequirements(std::string_view file, const SExpr& section,
                               std::vector<std::string>* out);

}  // namespace sextant::planner::pddl

#endif  // SEXTANT_PLANNER_PDDL_CHECK_COMMON_H_
