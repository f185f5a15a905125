#ifndef SEXTANT_TESTS_SERVER_AUTH_TEST_PKI_H_
#define SEXTANT_TESTS_SERVER_AUTH_TEST_PKI_H_

// A throw-away PKI made at test time with the openssl command (scripts/setup.sh installs it):
// a test CA, a server certificate it signed for IP:127.0.0.1 and DNS:localhost, and a second,
// unrelated CA that must not be trusted. EC P-256 keys: quick to generate.

#include <string>

#include "absl/status/statusor.h"

namespace sextant::testing {

struct TestPki {
  std::string dir;          // a fresh temporary directory holding everything below
  std::string ca_cert;      // ca.pem
  std::string ca_key;       // ca.key (not the server's key: for mismatch tests)
  std::string server_cert;  // server.pem, signed by ca.pem
  std::string server_key;   // server.key
  std::string other_ca_cert;  // other-ca.pem, which signed nothing here

  // Writes `text` to dir/name (mode 0600) and returns the path.
  std::string Write(const std::string& name, const std::string& text) const;
  // Removes dir and all in it.
  void Remove() const;
};

// FAILED_PRECONDITION with openssl's output when a command fails.
absl::StatusOr<TestPki> MakeTestPki();

}  // namespace sextant::testing

#endif  // SEXTANT_TESTS_SERVER_AUTH_TEST_PKI_H_
