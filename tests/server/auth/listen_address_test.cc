// Which listening addresses only this machine can reach.

#include "server/auth/listen_address.h"

#include "gtest/gtest.h"

namespace sextant::server {
namespace {

TEST(AuthListenAddressTest, Loopback) {
  for (const char* a : {"127.0.0.1:50051", "127.0.0.1:0", "127.1.2.3:7", "localhost:50051",
                        "LocalHost:1", "[::1]:50051", "[::1]", "::1", "[::ffff:127.0.0.1]:5",
                        "ipv4:127.0.0.1:50051", "ipv6:[::1]:50051", "unix:/tmp/sextant.sock",
                        "unix-abstract:sextant"}) {
    EXPECT_TRUE(IsLoopbackListenAddress(a)) << a;
  }
}

TEST(AuthListenAddressTest, NotLoopback) {
  for (const char* a : {"0.0.0.0:50051", "[::]:50051", "[::]", ":50051", "10.0.0.5:50051",
                        "128.0.0.1:1", "192.168.1.2:50051", "[::2]:1", "[::ffff:10.0.0.1]:1",
                        "[fe80::1]:1", "ship.example.org:50051", "localhost.evil.org:1",
                        "ipv4:0.0.0.0:1", "", "garbage"}) {
    EXPECT_FALSE(IsLoopbackListenAddress(a)) << a;
  }
}

}  // namespace
}  // namespace sextant::server
