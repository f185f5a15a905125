#ifndef SEXTANT_PLANNER_PDDL_DOMAIN_PARSER_H_
#define SEXTANT_PLANNER_PDDL_DOMAIN_PARSER_H_

#include <string_view>

#include "absl/status/statusor.h"
#include "planner/pddl/ast.h"

namespace sextant::planner::pddl {

// Reads and checks a PDDL domain. Errors are "file:line:col: what is wrong" (InvalidArgument),
// or "file:line:col: unsupported feature: ..." (Unimplemented) for PDDL outside the subset.
absl::StatusOr<Domain> ParseDomain(std::string_view text, std::string_view file);

}  // namespace sextant::planner::pddl

#endif  // SEXTANT_PLANNER_PDDL_DOMAIN_PARSER_H_
