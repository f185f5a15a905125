#ifndef SEXTANT_CLIENTS_COMMON_CONNECTION_H_
#define SEXTANT_CLIENTS_COMMON_CONNECTION_H_

// How a Sextant client reaches sextantd: the address, TLS (when a CA certificate is given) and
// the bearer token sent with every call. Shared by `sextant` and `sextant-vehicle-sim`.
//
//   auto channel = sextant::clients::MakeChannelFromEnvironment("127.0.0.1:50051");
//   if (!channel.ok()) ...;  // e.g. SEXTANT_CA_CERT names a file that cannot be read
//   auto stub = sextant::v1::Sextant::NewStub(*channel);  // every call carries the token
//
// Environment (flags of the same meaning take precedence where a program has them):
//   SEXTANT_SERVER           host:port of sextantd, or several, comma-separated
//                            ("hostA:50051,hostB:50051": an active/standby group; the client
//                            calls the one that serves and moves on when it stops: server_set.h)
//   SEXTANT_TOKEN            the bearer token
//   SEXTANT_TOKEN_FILE       a file whose first non-blank line is the token (safer: a token in
//                            the environment or on a command line is easier to leak)
//   SEXTANT_CA_CERT          PEM file of the CA that signed the server's certificate: use TLS
//   SEXTANT_TLS_SERVER_NAME  the name to verify in the server's certificate, when it is not the
//                            host part of the server address

#include <memory>
#include <string>
#include <string_view>

#include "absl/status/statusor.h"
#include "grpcpp/channel.h"
#include "grpcpp/client_context.h"

namespace sextant::clients {

struct Connection {
  std::string server = "127.0.0.1:50051";  // or "hostA:50051,hostB:50051" (ServerSet)
  std::string token;            // empty: no token is sent (unless token_file gives one)
  std::string token_file;       // read when `token` is empty
  std::string ca_file;          // non-empty: TLS, verifying the server against this CA
  std::string tls_server_name;  // empty: the host of `server` (of each address of a list)

  // The defaults above, overridden by the SEXTANT_* environment variables that are set.
  static Connection FromEnvironment();
};

// The token to send: `token`, else the first non-blank line of `token_file`, else "".
// INVALID_ARGUMENT naming the file (never the token) when it cannot be read, and when both are
// given (which one was meant is not clear).
absl::StatusOr<std::string> ResolveToken(const Connection& connection);

// A channel to connection.server, which must be ONE address (INVALID_ARGUMENT for a list: a
// list needs a ServerSet, server_set.h, one channel per address): TLS when ca_file is set, plaintext otherwise. When there is a
// token, every call made on the channel carries "authorization: Bearer <token>" (a client
// interceptor adds it unless the call's context already has an authorization entry), so callers
// need not touch their ClientContexts. INVALID_ARGUMENT naming the file when the CA certificate
// or the token file cannot be read.
absl::StatusOr<std::shared_ptr<grpc::Channel>> MakeChannel(const Connection& connection);

// MakeChannel(Connection::FromEnvironment()) with `server` as the address (for programs whose own
// --server flag already read SEXTANT_SERVER).
absl::StatusOr<std::shared_ptr<grpc::Channel>> MakeChannelFromEnvironment(const std::string& server);

// Adds "authorization: Bearer <token>" to one call, for channels not made by MakeChannel.
// Nothing is added for an empty token.
void Authorize(grpc::ClientContext* context, std::string_view token);

}  // namespace sextant::clients

#endif  // SEXTANT_CLIENTS_COMMON_CONNECTION_H_
