// libFuzzer target: the mission configuration parser (protobuf text format, server/
// mission_file.h) on arbitrary bytes, then Mission::Create's checks of what it parsed, over the
// AUV experiment's PDDL (the configuration's domain_file and problem_file are not read: a
// fuzzed path must not make the fuzzer read the machine's files). Beyond "no crash, no hang, no
// leak": a refusal has a message, and a created mission reports the configuration it was given.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "fuzz/server/mission_fixture.h"
#include "server/mission_file.h"
#include "server/plan_reviser.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace v1 = sextant::v1;
  using sextant::fuzz::Check;
  const std::string text(reinterpret_cast<const char*>(data), size);
  v1::CreateMissionRequest request;
  const absl::Status parsed =
      sextant::server::ParseMissionConfig(text, "fuzz.textproto", request.mutable_config());
  if (!parsed.ok()) {
    Check(parsed.message().rfind("fuzz.textproto", 0) == 0);  // names the file
    return 0;
  }
  request.set_domain_pddl(sextant::fuzz::Domain());
  request.set_problem_pddl(sextant::fuzz::Problem());
  // A configuration may ask for long planning: keep the fuzzer's inputs short.
  if (request.config().plan_time_limit().seconds() >= 1) {
    request.mutable_config()->mutable_plan_time_limit()->set_seconds(1);
    request.mutable_config()->mutable_plan_time_limit()->set_nanos(0);
  }
  sextant::server::MissionLimits limits;
  limits.max_goal_policies = 16;
  int64_t events = 0;
  absl::StatusOr<std::unique_ptr<sextant::server::Mission>> m = sextant::server::Mission::Create(
      "fuzz", request, sextant::server::MakeDefaultPlanReviser(),
      [&events](v1::MissionEvent&) { return ++events; }, limits);
  if (!m.ok()) {
    Check(!m.status().message().empty());
    Check(events == 0);  // a refused mission published nothing
    return 0;
  }
  v1::MissionInfo info;
  (*m)->FillInfo(&info);
  // Every default is filled in: the period as kept, positive.
  Check(info.config().has_tick_period() && info.tick_period().seconds() >= 0 &&
        (info.tick_period().seconds() > 0 || info.tick_period().nanos() > 0));
  Check(info.has_now() && info.has_time_resolution());
  Check(info.config().goal_policies_size() == request.config().goal_policies_size());
  Check(events > 0);
  return 0;
}
