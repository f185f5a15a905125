#include "server/auth/credentials.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "grpcpp/security/server_credentials.h"
#include "openssl/bio.h"
#include "openssl/err.h"
#include "openssl/pem.h"
#include "openssl/x509.h"
#include "server/auth/listen_address.h"
#include "spdlog/spdlog.h"

namespace sextant::server {
namespace {

absl::StatusOr<std::string> ReadFile(std::string_view flag, const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return absl::InvalidArgumentError(
        absl::StrCat(std::string(flag), ": cannot read '", path, "': ", std::strerror(errno)));
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad() || text.str().empty()) {
    return absl::InvalidArgumentError(
        absl::StrCat(std::string(flag), ": cannot read '", path, "' (empty or not a file)"));
  }
  return text.str();
}

struct BioFree {
  void operator()(BIO* b) const { BIO_free(b); }
};
struct X509Free {
  void operator()(X509* x) const { X509_free(x); }
};
struct KeyFree {
  void operator()(EVP_PKEY* k) const { EVP_PKEY_free(k); }
};

// A passphrase callback that refuses: OpenSSL would otherwise prompt on the terminal.
int NoPassphrase(char*, int, int, void*) { return -1; }

// Checks what gRPC would otherwise only report as a failed BuildAndStart ("cannot listen"):
// both files are PEM, and the key belongs to the (first) certificate.
absl::Status CheckKeyPair(const ServerOptions& o, const std::string& cert, const std::string& key) {
  std::unique_ptr<BIO, BioFree> cert_bio(BIO_new_mem_buf(cert.data(), static_cast<int>(cert.size())));
  std::unique_ptr<X509, X509Free> x509(
      PEM_read_bio_X509(cert_bio.get(), nullptr, NoPassphrase, nullptr));
  std::unique_ptr<BIO, BioFree> key_bio(BIO_new_mem_buf(key.data(), static_cast<int>(key.size())));
  std::unique_ptr<EVP_PKEY, KeyFree> pkey(
      PEM_read_bio_PrivateKey(key_bio.get(), nullptr, NoPassphrase, nullptr));
  ERR_clear_error();  // this thread's OpenSSL error queue is not ours to leave filled
  if (x509 == nullptr) {
    return absl::InvalidArgumentError(
        absl::StrCat("--tls-cert: '", o.tls_cert_file, "' holds no PEM certificate"));
  }
  if (pkey == nullptr) {
    return absl::InvalidArgumentError(
        absl::StrCat("--tls-key: '", o.tls_key_file,
                     "' holds no unencrypted PEM private key (a passphrase is not supported)"));
  }
  if (X509_check_private_key(x509.get(), pkey.get()) != 1) {
    ERR_clear_error();
    return absl::InvalidArgumentError(
        absl::StrCat("--tls-key: '", o.tls_key_file,
                     "' is not the private key of the certificate in --tls-cert '",
                     o.tls_cert_file, "'"));
  }
  return absl::OkStatus();
}

// Refuses (or, with --allow-insecure-remote, warns about) a listener that other machines can
// reach without both TLS and tokens.
absl::Status CheckExposure(const ServerOptions& o, bool tls) {
  if (IsLoopbackListenAddress(o.listen)) return absl::OkStatus();
  const bool tokens = !o.token_file.empty();
  if (tls && tokens) return absl::OkStatus();
  std::string missing;
  if (!tls && !tokens) {
    missing = "neither TLS (--tls-cert, --tls-key) nor tokens (--token-file): anyone who can "
              "reach it may change goals, in clear";
  } else if (!tls) {
    missing = "no TLS (--tls-cert, --tls-key): the bearer tokens would travel in clear";
  } else {
    missing = "no tokens (--token-file): anyone who can reach it may change goals";
  }
  if (!o.allow_insecure_remote) {
    return absl::InvalidArgumentError(absl::StrCat(
        "--listen ", o.listen, " is not a loopback address and the server has ", missing,
        "; give them, listen on 127.0.0.1, or pass --allow-insecure-remote"));
  }
  spdlog::warn("--allow-insecure-remote: listening on {} with {}", o.listen, missing);
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<std::shared_ptr<grpc::ServerCredentials>> MakeServerCredentials(
    const ServerOptions& options) {
  const bool has_cert = !options.tls_cert_file.empty();
  const bool has_key = !options.tls_key_file.empty();
  if (has_cert != has_key) {
    return absl::InvalidArgumentError(
        has_cert ? "--tls-key: missing; --tls-cert needs its private key (give both or neither)"
                 : "--tls-cert: missing; --tls-key needs its certificate chain (give both or "
                   "neither)");
  }
  std::shared_ptr<grpc::ServerCredentials> credentials;
  if (has_cert) {
    absl::StatusOr<std::string> cert = ReadFile("--tls-cert", options.tls_cert_file);
    if (!cert.ok()) return cert.status();
    absl::StatusOr<std::string> key = ReadFile("--tls-key", options.tls_key_file);
    if (!key.ok()) return key.status();
    if (absl::Status st = CheckKeyPair(options, *cert, *key); !st.ok()) return st;
    grpc::SslServerCredentialsOptions ssl;
    ssl.pem_key_cert_pairs.push_back({*key, *cert});
    credentials = grpc::SslServerCredentials(ssl);
  } else {
    credentials = grpc::InsecureServerCredentials();
  }
  if (absl::Status st = CheckExposure(options, has_cert); !st.ok()) return st;
  if (has_cert) spdlog::info("TLS on {} with certificate {}", options.listen, options.tls_cert_file);
  return credentials;
}

}  // namespace sextant::server
