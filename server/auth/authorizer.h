#ifndef SEXTANT_SERVER_AUTH_AUTHORIZER_H_
#define SEXTANT_SERVER_AUTH_AUTHORIZER_H_

// Who may call what: bearer tokens ("authorization: Bearer <token>" metadata) mapped to roles by
// the server's token file (token_file.h), and the roles each sextant.v1 method allows
// (roles.h): `operator` (missions, goals, clock), `vehicle` (observations), every role reads
// (including the dispatch stream). Missing, malformed or unknown token: UNAUTHENTICATED; wrong
// role: PERMISSION_DENIED naming the method and the role it needs. Tokens never appear in
// messages or logs. See docs/security.md.

#include <memory>
#include <string_view>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "grpcpp/server_context.h"
#include "server/server.h"

namespace sextant::server {

class Authorizer {
 public:
  // From options.token_file; with no token file every call is allowed.
  static absl::StatusOr<std::shared_ptr<const Authorizer>> FromOptions(
      const ServerOptions& options);
  virtual ~Authorizer() = default;

  // OK when the call's token has a role that may call `method` (the sextant.v1 method name,
  // e.g. "AddGoal").
  virtual absl::Status Check(const grpc::ServerContextBase& context,
                             std::string_view method) const = 0;
};

}  // namespace sextant::server

#endif  // SEXTANT_SERVER_AUTH_AUTHORIZER_H_
