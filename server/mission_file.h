#ifndef SEXTANT_SERVER_MISSION_FILE_H_
#define SEXTANT_SERVER_MISSION_FILE_H_

// Mission configuration files: a sextant.v1.MissionConfig in protobuf text format whose
// domain_file and problem_file are relative to the configuration file's folder, e.g.
// examples/auv/mission-12h.textproto. Used by `sextantd --mission FILE` and by
// `sextant mission create --config FILE`.

#include <string>

#include "absl/status/statusor.h"

namespace sextant::v1 {
class CreateMissionRequest;
}  // namespace sextant::v1

namespace sextant::server {

// The request that creates the mission the file describes (PDDL texts read, names set to the
// files' paths so that errors read "examples/auv/domain.pddl:3:7: ..."). INVALID_ARGUMENT with
// "FILE:line:col: ..." for a malformed file, NOT_FOUND for a missing file.
absl::Status LoadMissionFile(const std::string& path, v1::CreateMissionRequest* request);

}  // namespace sextant::server

#endif  // SEXTANT_SERVER_MISSION_FILE_H_
