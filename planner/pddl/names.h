#ifndef SEXTANT_PLANNER_PDDL_NAMES_H_
#define SEXTANT_PLANNER_PDDL_NAMES_H_

// Looking up ground facts and actions of a Task by name, and reading goal text such as
// "(sampled vent1)" or "(not (at auv ship))". Names are case-insensitive.
//
//   NameIndex names(task);
//   std::optional<FactId> f = names.FindFact("at", {"auv", "vent1"});
//   absl::StatusOr<GroundLiteral> g = names.ParseLiteral("(sampled vent1)");
//
// ParseLiteral's errors say what is wrong: "<goal>:1:10: unknown object 'vent9'" (NotFound for
// unknown predicates and objects, InvalidArgument for syntax, arity), or FailedPrecondition for a
// well-formed fact that is not in the task (static, or unreachable from the initial state).

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "absl/container/flat_hash_map.h"
#include "absl/status/statusor.h"
#include "planner/task.h"

namespace sextant::planner::pddl {

struct GroundLiteral {
  FactId fact = -1;
  bool positive = true;
};

class NameIndex {
 public:
  // Copies the names it needs: the index does not refer to `task` afterwards.
  explicit NameIndex(const Task& task);

  std::optional<FactId> FindFact(std::string_view predicate, const std::vector<std::string>& args) const;
  std::optional<ActionId> FindAction(std::string_view schema, const std::vector<std::string>& args) const;

  // "(pred a b)" or "(not (pred a b))". `source` names the text in errors.
  absl::StatusOr<GroundLiteral> ParseLiteral(std::string_view text, std::string_view source = "<goal>") const;
  // "(go auv wp1 wp2)".
  absl::StatusOr<ActionId> ParseAction(std::string_view text, std::string_view source = "<action>") const;

 private:
  static std::string KeyOf(std::string_view name, const std::vector<std::string>& args);

  absl::flat_hash_map<std::string, FactId> facts_;
  absl::flat_hash_map<std::string, ActionId> actions_;
  absl::flat_hash_map<std::string, PredicateInfo> predicates_;
  absl::flat_hash_map<std::string, int32_t> schema_arity_;
  absl::flat_hash_map<std::string, char> objects_;
};

// One-off look-ups without an index (linear in the task's size).
std::optional<FactId> FindFact(const Task& task, std::string_view predicate, const std::vector<std::string>& args);
std::optional<ActionId> FindAction(const Task& task, std::string_view schema, const std::vector<std::string>& args);

}  // namespace sextant::planner::pddl

#endif  // SEXTANT_PLANNER_PDDL_NAMES_H_
