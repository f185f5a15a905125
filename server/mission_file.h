#ifndef SEXTANT_SERVER_MISSION_FILE_H_
#define SEXTANT_SERVER_MISSION_FILE_H_

// Mission configuration files: a sextant.v1.MissionConfig in protobuf text format whose
// domain_file and problem_file are relative to the configuration file's folder, e.g.
// examples/auv/mission-12h.textproto. Used by `sextantd --mission FILE` and by
// `sextant mission create --config FILE`.

#include <cstdint>
#include <string>
#include <string_view>

#include "absl/status/statusor.h"

namespace sextant::v1 {
class CreateMissionRequest;
class MissionConfig;
}  // namespace sextant::v1

namespace sextant::server {

// The request that creates the mission the file describes (PDDL texts read, names set to the
// files' paths so that errors read "examples/auv/domain.pddl:3:7: ..."). INVALID_ARGUMENT with
// "FILE:line:col: ..." for a malformed file, NOT_FOUND for a missing file. Every file read must
// be a regular file (not a device or a FIFO: "domain_file: /dev/zero" is refused, not read
// forever) of at most `max_file_bytes` (RESOURCE_EXHAUSTED); Mission::Create then applies the
// mission limits to the PDDL texts.
inline constexpr int64_t kMaxMissionFileBytes = int64_t{64} << 20;
absl::Status LoadMissionFile(const std::string& path, v1::CreateMissionRequest* request,
                             int64_t max_file_bytes = kMaxMissionFileBytes);

// The configuration in `text` (protobuf text format; `path` names it in errors): INVALID_ARGUMENT
// with "PATH:line:col: ..." when malformed. The domain and problem files are not read.
absl::Status ParseMissionConfig(std::string_view text, const std::string& path,
                                v1::MissionConfig* config);

}  // namespace sextant::server

#endif  // SEXTANT_SERVER_MISSION_FILE_H_
