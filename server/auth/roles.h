#ifndef SEXTANT_SERVER_AUTH_ROLES_H_
#define SEXTANT_SERVER_AUTH_ROLES_H_

// The three roles of sextantd's bearer tokens and which sextant.v1.Sextant methods each may call.
// One table, deny by default: a method missing from it is refused to every role, so a new RPC
// is closed until someone decides who may call it (a test checks the table covers the proto).

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace sextant::server {

enum class Role : uint8_t { kOperator = 1, kVehicle = 2, kViewer = 4 };
using RoleSet = uint8_t;  // a bitwise OR of Role values

std::string_view RoleName(Role role);
// "operator", "vehicle" or "viewer" (exact, lower case); nullopt otherwise.
std::optional<Role> ParseRole(std::string_view name);

struct MethodRoles {
  std::string_view method;  // the sextant.v1.Sextant method name, e.g. "AddGoal"
  RoleSet roles;
};

// Every method of sextant.v1.Sextant with the roles that may call it, in the proto's order.
std::span<const MethodRoles> MethodTable();
// The roles that may call `method`; 0 (nobody) for a method not in the table.
RoleSet RolesAllowed(std::string_view method);
// "operator", "operator or viewer", "operator, vehicle or viewer"; "no role" for 0.
std::string DescribeRoles(RoleSet roles);

}  // namespace sextant::server

#endif  // SEXTANT_SERVER_AUTH_ROLES_H_
