#ifndef SEXTANT_CLIENTS_COMMON_CONNECTION_FLAGS_H_
#define SEXTANT_CLIENTS_COMMON_CONNECTION_FLAGS_H_

// The TLS and token flags of Sextant's command-line clients, each with its environment variable
// (see connection.h). The program adds its own --server (env SEXTANT_SERVER).

#include "CLI/CLI.hpp"
#include "clients/common/connection.h"

namespace sextant::clients {

inline void AddConnectionOptions(CLI::App* app, Connection* c) {
  app->add_option("--token", c->token,
                  "bearer token sent with every call (a command line is visible to other users "
                  "of the machine: prefer --token-file)")
      ->envname("SEXTANT_TOKEN");
  app->add_option("--token-file", c->token_file, "file whose first line is the bearer token")
      ->envname("SEXTANT_TOKEN_FILE");
  app->add_option("--ca-cert", c->ca_file,
                  "PEM certificate of the CA that signed sextantd's certificate: connect with TLS")
      ->envname("SEXTANT_CA_CERT");
  app->add_option("--tls-server-name", c->tls_server_name,
                  "name to verify in sextantd's certificate (default: the host of each --server "
                  "address)")
      ->envname("SEXTANT_TLS_SERVER_NAME");
}

}  // namespace sextant::clients

#endif  // SEXTANT_CLIENTS_COMMON_CONNECTION_FLAGS_H_
