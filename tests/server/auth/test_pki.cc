#include "tests/server/auth/test_pki.h"

#include <sys/stat.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"

namespace sextant::testing {
namespace {

// Extensions that make a CA and a TLS server certificate regardless of the system's
// openssl.cnf defaults.
constexpr char kConfig[] = R"([req]
distinguished_name = dn
prompt = no
[dn]
[ca]
basicConstraints = critical, CA:TRUE
keyUsage = critical, keyCertSign, cRLSign
subjectKeyIdentifier = hash
[server]
basicConstraints = critical, CA:FALSE
keyUsage = critical, digitalSignature, keyEncipherment
extendedKeyUsage = serverAuth
subjectAltName = IP:127.0.0.1, DNS:localhost
authorityKeyIdentifier = keyid
)";

absl::Status Run(const std::string& dir, const std::string& command) {
  const std::string log = dir + "/openssl.log";
  const std::string full = absl::StrCat("cd '", dir, "' && ", command, " >'", log, "' 2>&1");
  if (std::system(full.c_str()) != 0) {
    std::ifstream in(log);
    std::ostringstream out;
    out << in.rdbuf();
    return absl::FailedPreconditionError(
        absl::StrCat("`", command, "` failed (is openssl installed?):\n", out.str()));
  }
  return absl::OkStatus();
}

}  // namespace

std::string TestPki::Write(const std::string& name, const std::string& text) const {
  const std::string path = dir + "/" + name;
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << text;
  }
  ::chmod(path.c_str(), 0600);
  return path;
}

void TestPki::Remove() const {
  std::error_code ignored;
  if (!dir.empty()) std::filesystem::remove_all(dir, ignored);
}

absl::StatusOr<TestPki> MakeTestPki() {
  const char* tmp = std::getenv("TMPDIR");
  std::string pattern = absl::StrCat(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp",
                                     "/sextant-pki-XXXXXX");
  if (mkdtemp(pattern.data()) == nullptr) {
    return absl::FailedPreconditionError(absl::StrCat("cannot create ", pattern));
  }
  TestPki pki;
  pki.dir = pattern;
  pki.Write("openssl.cnf", kConfig);
  const std::string ec = "-newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes";
  for (const std::string& command : {
           absl::StrCat("openssl req -x509 ", ec, " -keyout ca.key -out ca.pem -days 2 ",
                        "-subj '/CN=Sextant test CA' -config openssl.cnf -extensions ca"),
           absl::StrCat("openssl req -x509 ", ec, " -keyout other-ca.key -out other-ca.pem ",
                        "-days 2 -subj '/CN=Unrelated CA' -config openssl.cnf -extensions ca"),
           absl::StrCat("openssl req -new ", ec, " -keyout server.key -out server.csr ",
                        "-subj '/CN=localhost' -config openssl.cnf"),
           std::string("openssl x509 -req -in server.csr -CA ca.pem -CAkey ca.key "
                       "-CAcreateserial -out server.pem -days 2 -extfile openssl.cnf "
                       "-extensions server"),
       }) {
    if (absl::Status st = Run(pki.dir, command); !st.ok()) {
      pki.Remove();
      return st;
    }
  }
  pki.ca_cert = pki.dir + "/ca.pem";
  pki.ca_key = pki.dir + "/ca.key";
  pki.server_cert = pki.dir + "/server.pem";
  pki.server_key = pki.dir + "/server.key";
  pki.other_ca_cert = pki.dir + "/other-ca.pem";
  return pki;
}

}  // namespace sextant::testing
