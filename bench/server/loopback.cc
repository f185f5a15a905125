#include "bench/server/loopback.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <utility>

#include "absl/strings/str_cat.h"
#include "tests/support/proto_time.h"

namespace sextant::bench {

int64_t ResidentBytes() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmRSS:", 0) == 0) {
      std::istringstream s(line.substr(6));
      int64_t kb = 0;
      s >> kb;
      return kb * 1024;
    }
  }
  return 0;
}

double Quantile(std::vector<double> values, double q) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  const size_t rank = static_cast<size_t>(std::ceil(q * static_cast<double>(values.size())));
  return values[std::clamp<size_t>(rank, 1, values.size()) - 1];
}

// ---- PlanVehicle ---------------------------------------------------------------------------

absl::Status PlanVehicle::Init() {
  absl::StatusOr<v1::MissionInfo> mission = test_support::GetMission(stub_, mission_);
  if (!mission.ok()) return mission.status();
  now_ = Ns(mission->now());
  tick_period_ = std::max<int64_t>(1, Ns(mission->tick_period()));
  resolution_ = NsPerUnit(*mission);
  state_ = mission->state();
  return absl::OkStatus();
}

absl::Status PlanVehicle::ReportDue(std::vector<double>* latencies, bool* any) {
  grpc::ClientContext ctx;
  SetDeadline(&ctx);
  v1::GetPlanRequest r;
  r.set_mission_id(mission_);
  v1::GetPlanResponse resp;
  if (grpc::Status st = stub_->GetPlan(&ctx, r, &resp); !st.ok()) return FromGrpc(st, "GetPlan");
  std::vector<std::pair<int64_t, int32_t>> due;  // (end, step)
  for (const v1::StepInfo& s : resp.plan().steps()) {
    if (s.kind() != v1::ACTION || !s.has_started_at() || s.has_ended_at()) continue;
    if (reported_steps_[s.id()]) continue;
    const int64_t end = Ns(s.started_at()) + Ns(s.min_duration());
    if (end < now_ + tick_period_) due.emplace_back(end, s.id());
  }
  std::sort(due.begin(), due.end());
  *any = !due.empty();
  for (const auto& [end, step] : due) {
    reported_steps_[step] = true;
    v1::ReportObservationRequest req;
    req.set_mission_id(mission_);
    v1::Observation* o = req.add_observations();
    o->set_kind(v1::OBSERVED_ENDED);
    o->set_step(step);
    *o->mutable_at() = Nanos(end);
    grpc::ClientContext c;
    SetDeadline(&c);
    v1::ReportObservationResponse rr;
    const Clock::time_point t0 = Clock::now();
    grpc::Status st = stub_->ReportObservation(&c, req, &rr);
    if (latencies != nullptr) {
      latencies->push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    }
    if (!st.ok()) return FromGrpc(st, "ReportObservation");
    ++reported_;
  }
  return absl::OkStatus();
}

absl::Status PlanVehicle::Step(std::vector<double>* report_latencies) {
  {
    absl::StatusOr<v1::MissionInfo> advanced =
        test_support::AdvanceClock(stub_, mission_, Nanos(tick_period_));
    if (!advanced.ok()) return advanced.status();
    now_ = Ns(advanced->now());
    state_ = advanced->state();
  }
  for (int round = 0; round < 100 && state_ == v1::EXECUTING; ++round) {
    bool any = false;
    if (absl::Status st = ReportDue(report_latencies, &any); !st.ok()) return st;
    if (!any) break;
  }
  return absl::OkStatus();
}

absl::Status PlanVehicle::RunUntil(int64_t until, std::vector<double>* report_latencies) {
  while (state_ == v1::EXECUTING && now_ < until) {
    if (absl::Status st = Step(report_latencies); !st.ok()) return st;
  }
  return absl::OkStatus();
}

}  // namespace sextant::bench
