// Building the network: timepoints, constraints, their removal, and the plain accessors.

#include "stn/network.h"

#include <algorithm>
#include <string>
#include <utility>

#include "absl/strings/str_cat.h"
#include "stn/network_impl.h"

namespace sextant::stn {

using internal::kNoEdge;
using internal::kWideInf;
using internal::NowRef;
using internal::ToTime;
using internal::TrailKind;

Network::Impl::Impl() { AddTimepoint("origin"); }

void Network::Impl::NewEpoch() {
  if (stamp_.size() < names_.size()) {
    stamp_.resize(names_.size(), 0);
    tmp_.resize(names_.size(), 0);
    pred_.resize(names_.size(), kNoEdge);
  }
  if (++epoch_ == 0) {  // wrapped: old stamps could collide
    std::fill(stamp_.begin(), stamp_.end(), 0);
    epoch_ = 1;
  }
}

void Network::Impl::OpenPush(Wide key, TimepointId t) {
  open_.push_back({key, t});
  std::push_heap(open_.begin(), open_.end(), std::greater<>());
}

Network::Impl::HeapItem Network::Impl::OpenPop() {
  std::pop_heap(open_.begin(), open_.end(), std::greater<>());
  const HeapItem item = open_.back();
  open_.pop_back();
  return item;
}

void Network::Impl::HeapPush(Wide key, TimepointId t) {
  heap_.push_back({key, t});
  std::push_heap(heap_.begin(), heap_.end(), std::greater<>());
}

internal::HeapItem Network::Impl::HeapPop() {
  std::pop_heap(heap_.begin(), heap_.end(), std::greater<>());
  const HeapItem item = heap_.back();
  heap_.pop_back();
  return item;
}

TimepointId Network::Impl::AddTimepoint(std::string_view name) {
  const TimepointId t = n();
  names_.emplace_back(name);
  const bool at_origin = t == kOrigin;
  ub_.push_back(at_origin ? 0 : kWideInf);
  lb_.push_back(at_origin ? 0 : -kWideInf);
  lb_rel_.push_back(0);
  cross_key_.push_back(kWideInf);
  ub_parent_.push_back(kNoEdge);
  lb_parent_.push_back(kNoEdge);
  executed_.push_back(0);
  exempt_.push_back(0);
  open_key_.push_back(kWideInf);
  out_.emplace_back();
  in_.emplace_back();
  // A fresh timepoint has no edges, so any potential is feasible, except that it is already
  // subject to now: pot(t) >= pot(origin) + now.
  pot_.push_back(at_origin ? 0 : pot_[kOrigin]);
  if (!at_origin && NowSet()) {
    pot_[t] = pot_[kOrigin] + now_;
    lb_[t] = 0;  // relative: now
    lb_rel_[t] = 1;
    ++num_relative_;
    lb_parent_[t] = NowRef(t);
  }
  trail_.push_back({TrailKind::kNewTimepoint, t, 0, 0});
  ++lb_epoch_;
  Open(t);
  return t;
}

internal::EdgeRef Network::Impl::NewEdge(TimepointId from, TimepointId to, Time weight,
                                         ConstraintId cid, Side side) {
  const EdgeRef e = static_cast<EdgeRef>(edges_.size());
  edges_.push_back({from, to, weight, cid, side, -1, -1});
  trail_.push_back({TrailKind::kNewEdge, e, 0, 0});
  return e;
}

// --- Network ------------------------------------------------------------------------------------

Network::Network() : impl_(std::make_unique<Impl>()) { impl_->EndOperation(); }
Network::~Network() = default;
Network::Network(const Network& other) : impl_(std::make_unique<Impl>(*other.impl_)) {}
Network& Network::operator=(const Network& other) {
  if (this != &other) impl_ = std::make_unique<Impl>(*other.impl_);
  return *this;
}
Network::Network(Network&&) noexcept = default;
Network& Network::operator=(Network&&) noexcept = default;

TimepointId Network::AddTimepoint(std::string_view name) {
  const TimepointId t = impl_->AddTimepoint(name);
  impl_->EndOperation();
  return t;
}

TimepointId Network::AddTimepoint(std::string_view name, Time expected) {
  Impl& s = *impl_;
  const TimepointId t = s.AddTimepoint(name);
  if (IsFinite(expected)) {
    // Any potential is feasible for a timepoint without edges, as long as it respects now:
    // pot(t) >= pot(origin) + now. A schedule (plus a constant) is a feasible potential, so
    // one close to the final schedule needs few repairs.
    internal::Wide want = s.pot_[kOrigin] + internal::Wide{expected};
    if (s.NowSet()) want = std::max(want, s.pot_[kOrigin] + internal::Wide{s.now_});
    s.pot_[t] = want;  // the timepoint is new: undoing it drops its potential with it
  }
  s.EndOperation();
  return t;
}

int32_t Network::num_timepoints() const { return impl_->n(); }

void Network::SetTimeFormat(std::shared_ptr<const TimeFormat> format) {
  impl_->format_ = std::move(format);
}
const TimeFormat& Network::time_format() const { return impl_->Format(); }

const std::string& Network::name(TimepointId t) const {
  static const std::string* const kUnknown = new std::string();
  return impl_->ValidTimepoint(t) ? impl_->names_[t] : *kUnknown;
}

absl::StatusOr<ConstraintId> Network::AddConstraint(TimepointId from, TimepointId to, Time min,
                                                    Time max, std::string_view label,
                                                    Conflict* conflict) {
  Impl& s = *impl_;
  // Built only on the error paths: the accepted path does not allocate for messages.
  auto what = [&] { return absl::StrCat("constraint '", std::string(label), "'"); };
  if (!s.ValidTimepoint(from) || !s.ValidTimepoint(to)) {
    return absl::InvalidArgumentError(
        absl::StrCat(what(), ": unknown timepoint ", s.ValidTimepoint(from) ? to : from,
                     " (the network has ", s.n(), ")"));
  }
  if (min >= kInfinity || max <= -kInfinity) {
    return absl::InvalidArgumentError(absl::StrCat(
        what(), ": ", s.ConstraintText(from, to, min, max), " can never hold (infinite ",
        min >= kInfinity ? "minimum" : "maximum", ")"));
  }
  if (min > max) {
    return absl::InvalidArgumentError(
        absl::StrCat(what(), ": ", s.ConstraintText(from, to, min, max), " has min > max"));
  }
  const size_t start = s.trail_.size();
  const ConstraintId id = static_cast<ConstraintId>(s.constraints_.size());
  s.constraints_.push_back({Constraint{from, to, min, max, std::string(label)}, kNoEdge, kNoEdge,
                            true});
  s.trail_.push_back({TrailKind::kNewConstraint, id, 0, 0});
  std::vector<internal::EdgeRef> cycle;
  for (const Side side : {Side::kMax, Side::kMin}) {
    const bool finite = side == Side::kMax ? max < kInfinity : min > -kInfinity;
    if (!finite) continue;
    const internal::EdgeRef e = side == Side::kMax ? s.NewEdge(from, to, max, id, side)
                                                   : s.NewEdge(to, from, -min, id, side);
    (side == Side::kMax ? s.constraints_[id].edge_max : s.constraints_[id].edge_min) = e;
    if (!s.InsertEdge(e, &cycle)) {
      const std::string full_what =
          absl::StrCat(what(), " (", s.ConstraintText(from, to, min, max), ")");
      Conflict local;
      Conflict* out = conflict != nullptr ? conflict : &local;
      s.FillConflict(cycle, id, full_what, out);
      s.Rewind(start);
      s.EndOperation();
      return absl::FailedPreconditionError(out->message);
    }
  }
  s.EndOperation();
  return id;
}

absl::Status Network::RemoveConstraint(ConstraintId id) {
  Impl& s = *impl_;
  if (!IsActive(id)) {
    return absl::NotFoundError(absl::StrCat(
        "RemoveConstraint: constraint ", id,
        id >= 0 && id < num_constraint_ids() ? " was already removed" : " does not exist"));
  }
  s.SetActive(id, false);
  for (const internal::EdgeRef e : {s.constraints_[id].edge_max, s.constraints_[id].edge_min}) {
    if (e == kNoEdge) continue;
    s.Detach(e);
    s.LoosenAfterRemoval(e);
  }
  s.EndOperation();
  return absl::OkStatus();
}

absl::Status Network::RemoveConstraints(const std::vector<ConstraintId>& ids) {
  Impl& s = *impl_;
  for (size_t i = 0; i < ids.size(); ++i) {
    if (!IsActive(ids[i])) {
      return absl::NotFoundError(absl::StrCat(
          "RemoveConstraints: constraint ", ids[i], " (entry ", i, ")",
          ids[i] >= 0 && ids[i] < num_constraint_ids() ? " was already removed"
                                                       : " does not exist"));
    }
  }
  std::vector<ConstraintId> sorted = ids;
  std::sort(sorted.begin(), sorted.end());
  if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) {
    return absl::InvalidArgumentError("RemoveConstraints: a constraint is named twice");
  }
  std::vector<internal::EdgeRef> removed;
  removed.reserve(2 * ids.size());
  for (const ConstraintId id : ids) {
    s.SetActive(id, false);
    for (const internal::EdgeRef e : {s.constraints_[id].edge_max, s.constraints_[id].edge_min}) {
      if (e == kNoEdge) continue;
      s.Detach(e);
      removed.push_back(e);
    }
  }
  s.LoosenUb(removed);
  s.LoosenLb(removed);
  s.EndOperation();
  return absl::OkStatus();
}

bool Network::IsActive(ConstraintId id) const {
  return id >= 0 && id < num_constraint_ids() && impl_->constraints_[id].active;
}

const Constraint& Network::constraint(ConstraintId id) const {
  static const Constraint* const kUnknown = new Constraint();
  return id >= 0 && id < num_constraint_ids() ? impl_->constraints_[id].c : *kUnknown;
}

int32_t Network::num_constraint_ids() const {
  return static_cast<int32_t>(impl_->constraints_.size());
}

Bounds Network::bounds(TimepointId t) const {
  if (!impl_->ValidTimepoint(t)) return Bounds{};
  return Bounds{ToTime(impl_->Lb(t)), ToTime(impl_->ub_[t])};
}

bool Network::IsExecuted(TimepointId t) const {
  return impl_->ValidTimepoint(t) && impl_->executed_[t] != 0;
}

Time Network::now() const { return impl_->now_; }

}  // namespace sextant::stn
