// Execution: fixing timepoints at observed times, and the clock ("now").

#include <algorithm>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "stn/network_impl.h"

namespace sextant::stn {

using internal::EdgeRef;
using internal::Edge;
using internal::kNoEdge;
using internal::kWideInf;
using internal::NowRef;
using internal::Wide;

absl::Status Network::Execute(TimepointId t, Time at, Conflict* conflict) {
  Impl& s = *impl_;
  if (!s.ValidTimepoint(t)) {
    return absl::InvalidArgumentError(
        absl::StrCat("Execute: unknown timepoint ", t, " (the network has ", s.n(), ")"));
  }
  std::string name_buf;
  const std::string& name = s.DisplayName(t, &name_buf);
  if (t == kOrigin) {
    return absl::InvalidArgumentError("Execute: the origin is fixed at 0 and cannot be executed");
  }
  if (s.executed_[t]) {
    return absl::FailedPreconditionError(absl::StrCat(
        "Execute: ", name, " was already executed at ", s.Format().TimeText(lb(t))));
  }
  if (!IsFinite(at)) {
    return absl::InvalidArgumentError(
        absl::StrCat("Execute: ", name, " at ", TimeToString(at), ": the time must be finite"));
  }
  const size_t start = s.trail_.size();
  // An executed timepoint is no longer subject to now: drop its implicit now edge first (an
  // observation may be late, before now), loosening what that edge supported.
  const bool was_constrained = s.Constrained(t);
  s.SetExecuted(t, true);
  if (was_constrained) s.LoosenLb(NowRef(t));
  std::vector<internal::EdgeRef> cycle;
  for (const Side side : {Side::kMax, Side::kMin}) {
    const internal::EdgeRef e = side == Side::kMax ? s.NewEdge(kOrigin, t, at, kExecution, side)
                                                   : s.NewEdge(t, kOrigin, -at, kExecution, side);
    if (!s.InsertEdge(e, &cycle)) {
      Conflict local;
      Conflict* out = conflict != nullptr ? conflict : &local;
      s.FillConflict(cycle, kExecution, absl::StrCat("executing ", name, " at ", s.Format().TimeText(at)), out);
      s.Rewind(start);
      s.EndOperation();
      return absl::FailedPreconditionError(out->message);
    }
  }
  s.EndOperation();
  return absl::OkStatus();
}

void Network::SetAdvanceNowFullScan(bool full_scan) {
  impl_->full_scan_ = full_scan;
  impl_->open_valid_ = false;  // built again (from a full scan) when the heap is next used
  impl_->open_.clear();
}

void Network::Impl::BuildOpen() {
  open_.clear();
  std::fill(open_key_.begin(), open_key_.end(), kWideInf);
  exempt_list_.clear();
  for (TimepointId t = 1; t < n(); ++t) {
    if (exempt_[t]) exempt_list_.push_back(t);
    if (executed_[t]) continue;
    open_key_[t] = Lb(t);
    open_.push_back({open_key_[t], t});
  }
  std::make_heap(open_.begin(), open_.end(), std::greater<>());
  open_valid_ = true;
  BuildCross();
}

void Network::Impl::BuildCross() {
  cross_.clear();
  std::fill(cross_key_.begin(), cross_key_.end(), kWideInf);
  if (num_relative_ == 0) return;
  for (TimepointId t = 1; t < n(); ++t) {
    if (!lb_rel_[t]) FileCrossings(t);  // every pair has an absolute tail
  }
}

void Network::Impl::PopDue(Time now, std::vector<TimepointId>* due) {
  while (!open_.empty() && open_.front().key < Wide{now}) {
    const HeapItem item = OpenPop();
    const TimepointId t = item.node;
    // A leftover: of a timepoint undone since, or superseded by a lower key of its own.
    if (t >= n() || item.key != open_key_[t]) continue;
    open_key_[t] = kWideInf;
    if (executed_[t]) continue;  // needs no entry (Open files it again if it is undone)
    if (Lb(t) < now) {
      due->push_back(t);  // filed again by the caller once it is done with it
    } else {
      Open(t);  // its lb rose since it was filed: under lb >= now, not popped again here
    }
  }
}

void Network::Impl::CrossPush(Wide key, TimepointId t) {
  if (key >= cross_key_[t]) return;  // a lower entry is filed already
  cross_key_[t] = key;
  cross_.push_back({key, t});
  std::push_heap(cross_.begin(), cross_.end(), std::greater<>());
}

EdgeRef Network::Impl::BestRelativeEdge(TimepointId t, Wide* relative) const {
  EdgeRef best = kNoEdge;
  for (const EdgeRef r : out_[t]) {
    const Edge& edge = edges_[r];
    if (!lb_rel_[edge.to]) continue;
    const Wide candidate = lb_[edge.to] - edge.weight;
    if (best == kNoEdge || candidate > *relative) {
      best = r;
      *relative = candidate;
    }
  }
  return best;
}

void Network::Impl::FileCrossings(TimepointId t) {
  if (!open_valid_ || num_relative_ == 0) return;
  if (lb_rel_[t]) {
    for (const EdgeRef r : in_[t]) FileCrossingEdge(r);
  } else if (t != kOrigin && !executed_[t]) {
    Wide relative = 0;
    if (BestRelativeEdge(t, &relative) != kNoEdge) CrossPush(lb_[t] - relative, t);
  }
}

// An executed tail never crosses: lb(q) - w > lb(t) = ub(t) >= ub(q) - w would be inconsistent,
// and AdvanceNow exempts the overdue timepoints (loosening what they held) before crossings.
// Nor does the origin, for the same reason.
void Network::Impl::FileCrossingEdge(EdgeRef e) {
  if (!open_valid_ || num_relative_ == 0) return;
  const Edge& edge = edges_[e];
  const TimepointId t = edge.from;
  if (t == kOrigin || executed_[t] || lb_rel_[t] || !lb_rel_[edge.to]) return;
  CrossPush(lb_[t] - (lb_[edge.to] - edge.weight), t);
}

void Network::Impl::PopCrossings(Time now, std::vector<TimepointId>* crossing) {
  while (!cross_.empty() && cross_.front().key < Wide{now}) {
    std::pop_heap(cross_.begin(), cross_.end(), std::greater<>());
    const HeapItem item = cross_.back();
    cross_.pop_back();
    const TimepointId t = item.node;
    if (t >= n() || item.key != cross_key_[t]) continue;  // a leftover
    cross_key_[t] = kWideInf;
    if (t == kOrigin || executed_[t] || lb_rel_[t]) continue;  // filed again if that changes
    Wide relative = 0;
    if (BestRelativeEdge(t, &relative) == kNoEdge) continue;
    const Wide threshold = lb_[t] - relative;
    if (threshold < Wide{now}) {
      crossing->push_back(t);
    } else {
      CrossPush(threshold, t);
    }
  }
}

// The implicit now edges (t -> origin, weight -now) only close a negative cycle through a
// timepoint whose ub is already below now: exactly the overdue ones. They are exempted from now
// (not moved) until the next AdvanceNow, and every other unexecuted timepoint gets lb >= now.
//
// Which timepoints this looks at: with the full scan, all of them. Otherwise the candidates are
// those with lb < now (open_, Impl::PopDue) and the exempt ones, and the steps below visit them
// in ascending id order, as the scan does; every other timepoint is one the scan passes over
// without a change: not late (ub >= lb >= now), not exempt, no potential to raise
// (pot - pot(origin) >= lb >= now) and no lb to raise. So both paths make the same changes in the
// same order, which StnProperty.AdvanceNowHeapMatchesFullScan checks state by state.
absl::StatusOr<std::vector<Network::Overdue>> Network::AdvanceNow(Time now) {
  Impl& s = *impl_;
  if (!IsFinite(now)) {
    return absl::InvalidArgumentError(
        absl::StrCat("AdvanceNow: ", TimeToString(now), " is not a finite time"));
  }
  if (s.NowSet() && now < s.now_) {
    return absl::InvalidArgumentError(absl::StrCat(
        "AdvanceNow: now is ", s.Format().TimeText(s.now_), " and cannot go back to ",
        s.Format().TimeText(now)));
  }
  const size_t start = s.trail_.size();
  const bool scan = s.full_scan_;
  std::vector<TimepointId>& due = s.due_;
  due.clear();
  if (!scan) {
    // Leftovers pile up (a loosening files a whole subtree): rebuild once they outnumber the
    // timepoints, which costs what they did.
    if (!s.open_valid_ || s.open_.size() > 2 * static_cast<size_t>(s.n()) + 64) s.BuildOpen();
    s.PopDue(now, &due);
    for (const TimepointId t : s.exempt_list_) {
      if (t < s.n() && s.exempt_[t] && !s.executed_[t]) due.push_back(t);
    }
    std::sort(due.begin(), due.end());
    due.erase(std::unique(due.begin(), due.end()), due.end());
  }
  const auto visit = [&](auto&& each) {
    if (scan) {
      for (TimepointId t = 1; t < s.n(); ++t) each(t);
    } else {
      for (size_t i = 0; i < due.size(); ++i) each(due[i]);  // each may not append
    }
  };
  std::vector<Overdue> overdue;
  visit([&](TimepointId t) {
    if (s.executed_[t]) return;
    const bool late = s.ub_[t] < now;
    if (late) {
      Overdue o;
      o.timepoint = t;
      o.ub = internal::ToTime(s.ub_[t]);
      for (TimepointId x = t; s.ub_parent_[x] != kNoEdge; x = s.From(s.ub_parent_[x])) {
        o.bounded_by.push_back(s.SideOf(s.ub_parent_[x]));
      }
      std::reverse(o.bounded_by.begin(), o.bounded_by.end());
      overdue.push_back(std::move(o));
    }
    if (late != (s.exempt_[t] != 0)) {
      const bool was_constrained = s.Constrained(t);
      s.SetExempt(t, late);
      if (was_constrained) s.LoosenLb(NowRef(t));
    }
  });
  if (!s.NowSet() || now > s.now_) s.SetNow(now);
  if (!scan) {
    // The exempt ones are all among the candidates (SetExempt above listed them again).
    s.exempt_list_.clear();
    for (const TimepointId t : due) {
      if (s.exempt_[t]) s.exempt_list_.push_back(t);
    }
    // Lower bounds the exemptions loosened below now join the candidates.
    const size_t before = due.size();
    s.PopDue(now, &due);
    if (due.size() > before) {
      std::sort(due.begin(), due.end());
      due.erase(std::unique(due.begin(), due.end()), due.end());
    }
  }
  // The absolute lower bounds that a relative one overtakes at this now.
  std::vector<TimepointId>& crossing = s.crossing_;
  crossing.clear();
  if (s.num_relative_ > 0) {
    if (scan) {
      for (TimepointId t = 1; t < s.n(); ++t) {
        if (s.executed_[t] || s.lb_rel_[t]) continue;
        Wide relative = 0;
        if (s.BestRelativeEdge(t, &relative) != kNoEdge && s.lb_[t] - relative < Wide{now}) {
          crossing.push_back(t);
        }
      }
    } else {
      // Leftovers pile up as in open_: rebuilt once they outnumber the timepoints.
      if (s.cross_.size() > 2 * static_cast<size_t>(s.n()) + 64) s.BuildCross();
      s.PopCrossings(now, &crossing);
      std::sort(crossing.begin(), crossing.end());
    }
  }
  // Also with an unchanged now: timepoints that stopped being overdue take it on again.
  absl::Status status = s.RaisePotentialsForNow(scan ? nullptr : &due);
  if (status.ok()) {
    s.RaiseLowerBoundsToNow(crossing);
  } else {
    s.Rewind(start);
  }
  for (const TimepointId t : due) s.Open(t);  // filed again (a no-op with the full scan)
  s.EndOperation();
  if (!status.ok()) return status;
  return overdue;
}

}  // namespace sextant::stn
