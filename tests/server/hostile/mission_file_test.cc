// Mission configuration files from a hostile or broken source: a device named as the domain
// file is refused (not read forever), an oversized file is refused, a malformed text names its
// place.

#include <cstdio>
#include <fstream>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "server/mission_file.h"
#include "sextant/v1/sextant.pb.h"

namespace sextant::server {
namespace {

using ::testing::HasSubstr;

std::string Write(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(HostileMissionFile, ADeviceIsNotReadAsAPddlFile) {
  const std::string path = Write("device.textproto",
                                 "domain_file: \"/dev/zero\"\nproblem_file: \"/dev/zero\"\n");
  v1::CreateMissionRequest request;
  const absl::Status st = LoadMissionFile(path, &request);
  EXPECT_EQ(st.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(st.message(), HasSubstr("domain_file: /dev/zero is not a regular file"));
}

TEST(HostileMissionFile, AFileLargerThanTheLimitIsRefused) {
  Write("big.pddl", std::string(5000, ';'));
  const std::string path =
      Write("big.textproto", "domain_file: \"big.pddl\"\nproblem_file: \"big.pddl\"\n");
  v1::CreateMissionRequest request;
  const absl::Status st = LoadMissionFile(path, &request, /*max_file_bytes=*/4096);
  EXPECT_EQ(st.code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(st.message(), HasSubstr("larger than 4096 bytes"));
}

TEST(HostileMissionFile, MalformedTextNamesItsPlace) {
  v1::MissionConfig config;
  const absl::Status st =
      ParseMissionConfig("id: \"x\"\nclock { mode: WARP }\n", "m.textproto", &config);
  EXPECT_EQ(st.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(st.message(), HasSubstr("m.textproto:2:"));
}

}  // namespace
}  // namespace sextant::server
