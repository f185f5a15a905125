#include "planner/task.h"

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"

namespace sextant::planner {

std::string FactToString(const Fact& fact) {
  if (fact.args.empty()) return absl::StrCat("(", fact.predicate, ")");
  return absl::StrCat("(", fact.predicate, " ", absl::StrJoin(fact.args, " "), ")");
}

std::string ActionToString(const GroundAction& action) {
  if (action.args.empty()) return absl::StrCat("(", action.schema, ")");
  return absl::StrCat("(", action.schema, " ", absl::StrJoin(action.args, " "), ")");
}

}  // namespace sextant::planner
