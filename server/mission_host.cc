#include "server/mission_host.h"

#include <cmath>
#include <utility>

#include "sextant/v1/sextant.pb.h"
#include "spdlog/spdlog.h"

namespace sextant::server {

MissionHost::MissionHost(std::string id, size_t history, size_t queue)
    : id_(std::move(id)), queue_(queue), log_(history) {}

MissionHost::~MissionHost() { executor_.Stop(); }

void MissionHost::Start(v1::CreateMissionRequest request, std::shared_ptr<PlanReviser> reviser,
                        std::function<void(const absl::Status&)> done,
                        const MissionLimits& limits) {
  auto self = shared_from_this();
  const bool posted = executor_.Post([self, request = std::move(request), limits,
                                      reviser = std::move(reviser), done = std::move(done)] {
    absl::StatusOr<std::unique_ptr<Mission>> mission =
        Mission::Create(self->id_, request, reviser, [self](v1::MissionEvent& event) {
          event.clear_sequence();
          self->log_.Publish(event.SerializeAsString());
        }, limits);
    if (!mission.ok()) {
      self->log_.Close(mission.status(), /*discard=*/true);
      done(mission.status());
      return;
    }
    self->mission_ = std::move(*mission);
    self->epoch_ = std::chrono::steady_clock::now();
    self->epoch_time_ = self->mission_->now();
    self->AfterOperation();
    done(absl::OkStatus());
    if (self->mission_->running() &&
        self->mission_->clock().mode != ClockSettings::Mode::kSimulated) {
      self->ScheduleTick();
    }
  });
  if (!posted) done(absl::UnavailableError("the server is shutting down"));
}

bool MissionHost::Run(std::function<void(Mission*)> fn) {
  auto self = shared_from_this();
  return executor_.Post([self, fn = std::move(fn)] {
    fn(self->mission_.get());
    if (self->mission_ == nullptr) return;
    self->ReactToObservations();
    self->AfterOperation();
  });
}

stn::Time MissionHost::WallNow() const {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - epoch_).count();
  return epoch_time_ +
         static_cast<stn::Time>(std::floor(elapsed * mission_->clock().ticks_per_second));
}

std::chrono::steady_clock::time_point MissionHost::WallTimeOf(stn::Time t) const {
  const double seconds =
      static_cast<double>(t - epoch_time_) / mission_->clock().ticks_per_second;
  return epoch_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                      std::chrono::duration<double>(seconds));
}

void MissionHost::ReactToObservations() {
  if (!mission_->running() || mission_->clock().mode == ClockSettings::Mode::kSimulated) return;
  mission_->ReactUntil(WallNow());
  const stn::Time next = mission_->next_observation_time();
  if (!mission_->running() || next >= mission_->next_tick_time()) return;  // the tick takes it
  std::weak_ptr<MissionHost> weak = weak_from_this();
  executor_.PostAt(WallTimeOf(next), [weak] {
    std::shared_ptr<MissionHost> self = weak.lock();
    if (self == nullptr || self->mission_ == nullptr) return;
    self->ReactToObservations();
    self->AfterOperation();
  });
}

std::string MissionHost::InfoSnapshot() const {
  std::lock_guard<std::mutex> l(info_mu_);
  return info_;
}

void MissionHost::AfterOperation() {
  v1::MissionInfo info;
  mission_->FillInfo(&info);
  info.set_last_sequence(log_.last_sequence());
  {
    std::lock_guard<std::mutex> l(info_mu_);
    info_ = info.SerializeAsString();
  }
  if (!mission_->running() && !log_.closed()) log_.Close(absl::OkStatus(), /*discard=*/false);
}

void MissionHost::ScheduleTick() {
  std::weak_ptr<MissionHost> weak = weak_from_this();
  executor_.PostAt(WallTimeOf(mission_->next_tick_time()), [weak] {
    std::shared_ptr<MissionHost> self = weak.lock();
    if (self == nullptr || self->mission_ == nullptr || !self->mission_->running()) return;
    const stn::Time target = self->WallNow();
    spdlog::debug("mission={} wake: target {} next {}", self->id_, target,
                  self->mission_->next_tick_time());
    // At least the tick this wake-up was for (floating point may land a hair short).
    self->mission_->AdvanceTo(std::max(target, self->mission_->next_tick_time()));
    self->AfterOperation();
    if (self->mission_->running()) self->ScheduleTick();
  });
}

void MissionHost::Stop(const absl::Status& status) {
  log_.Close(status, /*discard=*/true);
  executor_.Stop();
}

}  // namespace sextant::server
