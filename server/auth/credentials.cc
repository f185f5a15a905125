#include "server/auth/credentials.h"

#include "grpcpp/security/server_credentials.h"

namespace sextant::server {

absl::StatusOr<std::shared_ptr<grpc::ServerCredentials>> MakeServerCredentials(
    const ServerOptions& options) {
  // TLS and tokens are not implemented yet: refuse rather than silently serve in the clear.
  if (!options.tls_cert_file.empty() || !options.tls_key_file.empty() ||
      !options.token_file.empty()) {
    return absl::UnimplementedError("--tls-cert, --tls-key and --token-file are not supported yet");
  }
  return grpc::InsecureServerCredentials();
}

}  // namespace sextant::server
