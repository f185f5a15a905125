#include "bench/server/loopback.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <utility>

#include "absl/strings/str_cat.h"
#include "server/mission_file.h"

namespace sextant::bench {

std::string AuvPath(const std::string& name) {
  return absl::StrCat(SEXTANT_EXAMPLES_DIR, "/auv/", name);
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

absl::StatusOr<v1::CreateMissionRequest> MissionRequest(const std::string& textproto,
                                                        const std::string& id) {
  v1::CreateMissionRequest request;
  if (absl::Status st = server::LoadMissionFile(AuvPath(textproto), &request); !st.ok()) return st;
  request.mutable_config()->set_id(id);
  request.mutable_config()->mutable_clock()->set_mode(v1::SIMULATED);
  request.mutable_config()->mutable_clock()->set_time_scale(0);
  return request;
}

std::unique_ptr<v1::Sextant::Stub> NewStub(int port) {
  // A channel of its own (its own connection): a separate client.
  grpc::ChannelArguments args;
  args.SetInt(GRPC_ARG_USE_LOCAL_SUBCHANNEL_POOL, 1);
  return v1::Sextant::NewStub(grpc::CreateCustomChannel(
      absl::StrCat("127.0.0.1:", port), grpc::InsecureChannelCredentials(), args));
}

void SetDeadline(grpc::ClientContext* ctx, int seconds) {
  ctx->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(seconds));
}

absl::Status FromGrpc(const grpc::Status& st, const std::string& what) {
  if (st.ok()) return absl::OkStatus();
  return absl::Status(static_cast<absl::StatusCode>(st.error_code()),
                      absl::StrCat(what, ": ", st.error_message()));
}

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

// ---- TimedSubscriber -----------------------------------------------------------------------

TimedSubscriber::TimedSubscriber(int port, const std::string& mission, int64_t from_sequence)
    : stub_(NewStub(port)) {
  request_.set_mission_id(mission);
  request_.set_from_sequence(from_sequence);
  thread_ = std::thread([this] {
    auto reader = stub_->Watch(&ctx_, request_);
    v1::MissionEvent e;
    while (reader->Read(&e)) {
      const Clock::time_point now = Clock::now();
      std::lock_guard<std::mutex> l(mu_);
      events_.push_back({e, now});
      cv_.notify_all();
    }
    grpc::Status st = reader->Finish();
    std::lock_guard<std::mutex> l(mu_);
    status_ = st;
    done_ = true;
    cv_.notify_all();
  });
}

TimedSubscriber::~TimedSubscriber() {
  Cancel();
  thread_.join();
}

int64_t TimedSubscriber::WaitFor(size_t from,
                                 const std::function<bool(const v1::MissionEvent&)>& pred,
                                 double seconds) {
  std::unique_lock<std::mutex> l(mu_);
  const Clock::time_point deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  size_t next = from;
  while (true) {
    for (; next < events_.size(); ++next) {
      if (pred(events_[next].event)) return static_cast<int64_t>(next);
    }
    if (done_) return -1;
    if (cv_.wait_until(l, deadline) == std::cv_status::timeout) return -1;
  }
}

size_t TimedSubscriber::size() const {
  std::lock_guard<std::mutex> l(mu_);
  return events_.size();
}

TimedSubscriber::Received TimedSubscriber::at(size_t i) const {
  std::lock_guard<std::mutex> l(mu_);
  return events_.at(i);
}

void TimedSubscriber::Cancel() { ctx_.TryCancel(); }

bool TimedSubscriber::WaitDone(double seconds) {
  std::unique_lock<std::mutex> l(mu_);
  return cv_.wait_for(l, std::chrono::duration<double>(seconds), [&] { return done_; });
}

grpc::Status TimedSubscriber::status() const {
  std::lock_guard<std::mutex> l(mu_);
  return status_;
}

// ---- PlanVehicle ---------------------------------------------------------------------------

absl::Status PlanVehicle::Init() {
  grpc::ClientContext ctx;
  SetDeadline(&ctx);
  v1::GetMissionRequest r;
  r.set_mission_id(mission_);
  v1::GetMissionResponse resp;
  if (grpc::Status st = stub_->GetMission(&ctx, r, &resp); !st.ok()) return FromGrpc(st, "GetMission");
  now_ = resp.mission().now();
  tick_period_ = std::max<int64_t>(1, resp.mission().tick_period());
  resolution_ = std::max<int64_t>(1, resp.mission().resolution());
  state_ = resp.mission().state();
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
    const int64_t end = s.started_at() + s.min_duration();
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
    o->set_at(end);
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
    grpc::ClientContext ctx;
    SetDeadline(&ctx);
    v1::AdvanceClockRequest r;
    r.set_mission_id(mission_);
    r.set_duration(tick_period_);
    v1::AdvanceClockResponse resp;
    if (grpc::Status st = stub_->AdvanceClock(&ctx, r, &resp); !st.ok()) {
      return FromGrpc(st, "AdvanceClock");
    }
    now_ = resp.mission().now();
    state_ = resp.mission().state();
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
