#ifndef SEXTANT_SERVER_AUTH_CREDENTIALS_H_
#define SEXTANT_SERVER_AUTH_CREDENTIALS_H_

// The listener's credentials from the server options: TLS when a certificate and key are given,
// and bearer-token authentication with per-method roles when a token file is given.

#include <memory>

#include "absl/status/statusor.h"
#include "grpcpp/security/server_credentials.h"
#include "server/server.h"

namespace sextant::server {

// INVALID_ARGUMENT naming the option when a file cannot be read or the combination is unsafe.
absl::StatusOr<std::shared_ptr<grpc::ServerCredentials>> MakeServerCredentials(
    const ServerOptions& options);

}  // namespace sextant::server

#endif  // SEXTANT_SERVER_AUTH_CREDENTIALS_H_
