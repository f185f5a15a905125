#ifndef SEXTANT_PLANNER_PDDL_PROBLEM_PARSER_H_
#define SEXTANT_PLANNER_PDDL_PROBLEM_PARSER_H_

#include <string_view>

#include "absl/status/statusor.h"
#include "planner/pddl/ast.h"

namespace sextant::planner::pddl {

// Reads and checks a PDDL problem against its (checked) domain. Errors as for ParseDomain.
absl::StatusOr<Problem> ParseProblem(const Domain& domain, std::string_view text, std::string_view file);

}  // namespace sextant::planner::pddl

#endif  // SEXTANT_PLANNER_PDDL_PROBLEM_PARSER_H_
