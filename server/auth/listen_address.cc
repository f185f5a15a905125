#include "server/auth/listen_address.h"

#include <arpa/inet.h>

#include <string>

#include "absl/strings/ascii.h"

namespace sextant::server {
namespace {

bool StartsWith(std::string_view s, std::string_view prefix) {
  return s.substr(0, prefix.size()) == prefix;
}

// The host part of "host:port" or "[v6]:port"; the whole text when there is no port.
std::string_view HostOf(std::string_view address) {
  if (StartsWith(address, "[")) {
    const size_t close = address.find(']');
    return close == std::string_view::npos ? address : address.substr(1, close - 1);
  }
  const size_t colon = address.rfind(':');
  if (colon == std::string_view::npos) return address;
  // More than one ':' without brackets is a bare IPv6 address with no port.
  if (address.find(':') != colon) return address;
  return address.substr(0, colon);
}

}  // namespace

bool IsLoopbackListenAddress(std::string_view listen) {
  if (StartsWith(listen, "unix:") || StartsWith(listen, "unix-abstract:")) return true;
  if (StartsWith(listen, "ipv4:") || StartsWith(listen, "ipv6:")) listen.remove_prefix(5);
  const std::string host(HostOf(listen));
  if (absl::AsciiStrToLower(host) == "localhost") return true;
  unsigned char v4[4];
  if (inet_pton(AF_INET, host.c_str(), v4) == 1) return v4[0] == 127;
  unsigned char v6[16];
  if (inet_pton(AF_INET6, host.c_str(), v6) == 1) {
    bool zero_prefix = true;
    for (int i = 0; i < 10; ++i) zero_prefix = zero_prefix && v6[i] == 0;
    if (zero_prefix && v6[10] == 0 && v6[11] == 0) {
      for (int i = 12; i < 15; ++i) {
        if (v6[i] != 0) return false;
      }
      return v6[15] == 1;  // ::1
    }
    return zero_prefix && v6[10] == 0xff && v6[11] == 0xff && v6[12] == 127;  // ::ffff:127.x.y.z
  }
  return false;
}

}  // namespace sextant::server
