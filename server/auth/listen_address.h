#ifndef SEXTANT_SERVER_AUTH_LISTEN_ADDRESS_H_
#define SEXTANT_SERVER_AUTH_LISTEN_ADDRESS_H_

// Whether a gRPC listening address can only be reached from this machine.

#include <string_view>

namespace sextant::server {

// True for 127.0.0.0/8, ::1 (also as ::ffff:127.x.y.z), "localhost" and Unix domain sockets
// ("unix:PATH", "unix-abstract:NAME"), with or without gRPC's "ipv4:" / "ipv6:" prefixes:
//   "127.0.0.1:50051", "[::1]:0", "localhost:50051", "ipv4:127.0.0.2:7".
// False for everything else, including every interface ("0.0.0.0:50051", "[::]:50051",
// ":50051") and host names, which may resolve anywhere.
bool IsLoopbackListenAddress(std::string_view listen);

}  // namespace sextant::server

#endif  // SEXTANT_SERVER_AUTH_LISTEN_ADDRESS_H_
