// The trail: every change to the network is recorded with the value it overwrote, so that a
// checkpoint is just a trail position and undoing costs exactly what was changed since.

#include <algorithm>

#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "stn/network_impl.h"

namespace sextant::stn {

using internal::kNoEdge;
using internal::kWideInf;
using internal::TrailKind;

void Network::Impl::SetUb(TimepointId t, Wide v, EdgeRef parent) {
  trail_.push_back({TrailKind::kUb, t, ub_parent_[t], ub_[t]});
  ub_[t] = v;
  ub_parent_[t] = parent;
}

void Network::Impl::SetLb(TimepointId t, Wide v, EdgeRef parent) {
  const uint8_t was = lb_rel_[t];
  trail_.push_back({was ? TrailKind::kLbRelative : TrailKind::kLb, t, lb_parent_[t], lb_[t]});
  if (v != Lb(t)) ++lb_epoch_;
  const uint8_t rel = v > -kWideInf ? RelativeVia(t, parent) : 0;
  num_relative_ += static_cast<int32_t>(rel) - static_cast<int32_t>(was);
  lb_rel_[t] = rel;
  lb_[t] = rel ? v - Wide{now_} : v;
  lb_parent_[t] = parent;
  Open(t);
  // As a tail; as a head (relative), its pairs are filed once it is settled (RunLbDijkstra:
  // every caller that sets a relative bound propagates from it).
  if (!rel) FileCrossings(t);
}

void Network::Impl::SetPot(TimepointId t, Wide v) {
  trail_.push_back({TrailKind::kPot, t, 0, pot_[t]});
  pot_[t] = v;
}

void Network::Impl::SetActive(ConstraintId c, bool active) {
  trail_.push_back({TrailKind::kActive, c, constraints_[c].active ? 1 : 0, 0});
  ++lb_epoch_;
  constraints_[c].active = active;
}

void Network::Impl::SetExecuted(TimepointId t, bool executed) {
  trail_.push_back({TrailKind::kExecuted, t, executed_[t], 0});
  if (executed && executed_[t] == 0) execution_log_.push_back(t);
  executed_[t] = executed ? 1 : 0;
  Open(t);
}

void Network::Impl::SetExempt(TimepointId t, bool exempt) {
  trail_.push_back({TrailKind::kExempt, t, exempt_[t], 0});
  exempt_[t] = exempt ? 1 : 0;
  if (exempt && open_valid_) exempt_list_.push_back(t);  // else BuildOpen lists them
}

void Network::Impl::SetNow(Time now) {
  trail_.push_back({TrailKind::kNow, 0, 0, now_});
  if (now != now_ && num_relative_ > 0) ++lb_epoch_;  // the relative bounds move with it
  now_ = now;
}

void Network::Impl::Attach(EdgeRef e) {
  Edge& edge = edges_[e];
  edge.out_pos = static_cast<int32_t>(out_[edge.from].size());
  out_[edge.from].push_back(e);
  edge.in_pos = static_cast<int32_t>(in_[edge.to].size());
  in_[edge.to].push_back(e);
  trail_.push_back({TrailKind::kAttach, e, 0, 0});
  if (edge.cid >= 0) ++lb_epoch_;  // a constraint side: supports may change
  FileCrossingEdge(e);
}

// Swap-with-last removal, O(1). Its undo puts the edge back at the very same positions, so the
// adjacency order (and with it every tie-break) is restored exactly.
void Network::Impl::Detach(EdgeRef e) {
  Edge& edge = edges_[e];
  trail_.push_back({TrailKind::kDetach, e, edge.out_pos, edge.in_pos});
  if (edge.cid >= 0) ++lb_epoch_;
  auto& out = out_[edge.from];
  const EdgeRef last_out = out.back();
  out[edge.out_pos] = last_out;
  edges_[last_out].out_pos = edge.out_pos;
  out.pop_back();
  auto& in = in_[edge.to];
  const EdgeRef last_in = in.back();
  in[edge.in_pos] = last_in;
  edges_[last_in].in_pos = edge.in_pos;
  in.pop_back();
  edge.out_pos = -1;
  edge.in_pos = -1;
}

void Network::Impl::Rewind(size_t trail_pos) {
  if (trail_.size() > trail_pos) ++lb_epoch_;
  const Time now_before = now_;
  while (trail_.size() > trail_pos) {
    const TrailEntry entry = trail_.back();
    trail_.pop_back();
    switch (entry.kind) {
      case TrailKind::kUb:
        ub_[entry.a] = entry.v;
        ub_parent_[entry.a] = entry.b;
        break;
      case TrailKind::kLb:
      case TrailKind::kLbRelative: {
        const uint8_t rel = entry.kind == TrailKind::kLbRelative ? 1 : 0;
        num_relative_ += static_cast<int32_t>(rel) - static_cast<int32_t>(lb_rel_[entry.a]);
        lb_rel_[entry.a] = rel;
        lb_[entry.a] = entry.v;
        lb_parent_[entry.a] = entry.b;
        Open(entry.a);
        FileCrossings(entry.a);
        break;
      }
      case TrailKind::kPot:
        pot_[entry.a] = entry.v;
        break;
      case TrailKind::kNewTimepoint:
        names_.pop_back();
        lb_.pop_back();
        num_relative_ -= lb_rel_.back();  // set without a trail entry (AddTimepoint)
        lb_rel_.pop_back();
        cross_key_.pop_back();
        ub_.pop_back();
        pot_.pop_back();
        lb_parent_.pop_back();
        ub_parent_.pop_back();
        executed_.pop_back();
        exempt_.pop_back();
        open_key_.pop_back();  // its entries in open_ are skipped (or re-checked) when popped
        out_.pop_back();
        in_.pop_back();
        break;
      case TrailKind::kNewConstraint:
        constraints_.pop_back();
        break;
      case TrailKind::kNewEdge:
        edges_.pop_back();
        break;
      case TrailKind::kAttach: {
        Edge& edge = edges_[entry.a];
        out_[edge.from].pop_back();
        in_[edge.to].pop_back();
        edge.out_pos = -1;
        edge.in_pos = -1;
        break;
      }
      case TrailKind::kDetach: {
        Edge& edge = edges_[entry.a];
        auto& out = out_[edge.from];
        const EdgeRef moved_out = out.size() > static_cast<size_t>(entry.b) ? out[entry.b] : kNoEdge;
        if (moved_out == kNoEdge) {
          out.push_back(entry.a);
        } else {
          edges_[moved_out].out_pos = static_cast<int32_t>(out.size());
          out.push_back(moved_out);
          out[entry.b] = entry.a;
        }
        edge.out_pos = entry.b;
        const int32_t in_pos = static_cast<int32_t>(entry.v);
        auto& in = in_[edge.to];
        const EdgeRef moved_in = in.size() > static_cast<size_t>(in_pos) ? in[in_pos] : kNoEdge;
        if (moved_in == kNoEdge) {
          in.push_back(entry.a);
        } else {
          edges_[moved_in].in_pos = static_cast<int32_t>(in.size());
          in.push_back(moved_in);
          in[in_pos] = entry.a;
        }
        edge.in_pos = in_pos;
        FileCrossingEdge(entry.a);
        break;
      }
      case TrailKind::kActive:
        constraints_[entry.a].active = entry.b != 0;
        break;
      case TrailKind::kExecuted:
        // LIFO like the trail: the execution undone is the log's last one.
        if (entry.b == 0 && executed_[entry.a] != 0 && !execution_log_.empty() &&
            execution_log_.back() == entry.a) {
          execution_log_.pop_back();
        }
        executed_[entry.a] = static_cast<uint8_t>(entry.b);
        Open(entry.a);
        FileCrossings(entry.a);
        break;
      case TrailKind::kExempt:
        exempt_[entry.a] = static_cast<uint8_t>(entry.b);
        if (entry.b != 0 && open_valid_) exempt_list_.push_back(entry.a);
        break;
      case TrailKind::kNow:
        now_ = static_cast<Time>(entry.v);
        break;
    }
  }
  // now went back: relative bounds went down with it, maybe below their keys in open_.
  if (now_ != now_before && num_relative_ > 0) {
    open_valid_ = false;
    open_.clear();
  }
}

void Network::Impl::EndOperation() {
  if (checkpoints_.empty()) trail_.clear();
}

Network::Checkpoint Network::MakeCheckpoint() {
  const Checkpoint id = impl_->next_checkpoint_++;
  impl_->checkpoints_.push_back({id, impl_->trail_.size()});
  return id;
}

namespace {

// The live checkpoint `c`, or an INVALID_ARGUMENT naming the operation. Ids increase along the
// stack, so the stack is sorted and a checkpoint is found by bisection.
template <typename Marks>
absl::StatusOr<typename Marks::iterator> FindCheckpoint(Marks& marks, Network::Checkpoint c,
                                                        const char* op) {
  auto it = std::lower_bound(marks.begin(), marks.end(), c,
                             [](const auto& m, Network::Checkpoint x) { return m.id < x; });
  if (it == marks.end() || it->id != c) {
    return absl::InvalidArgumentError(
        absl::StrCat(op, ": unknown checkpoint ", c,
                     " (never taken, released, or taken after a checkpoint that was since "
                     "undone)"));
  }
  return it;
}

}  // namespace

absl::Status Network::Undo(Checkpoint checkpoint) {
  auto& marks = impl_->checkpoints_;
  absl::StatusOr<std::vector<Impl::CheckpointMark>::iterator> found =
      FindCheckpoint(marks, checkpoint, "Undo");
  if (!found.ok()) return found.status();
  const auto it = *found;
  impl_->Rewind(it->trail_pos);
  marks.erase(it + 1, marks.end());  // c stays valid: a search may undo to it again
  return absl::OkStatus();
}

absl::Status Network::Release(Checkpoint checkpoint) {
  auto& marks = impl_->checkpoints_;
  absl::StatusOr<std::vector<Impl::CheckpointMark>::iterator> found =
      FindCheckpoint(marks, checkpoint, "Release");
  if (!found.ok()) return found.status();
  const auto it = *found;
  const bool oldest = it == marks.begin();
  marks.erase(it);
  auto& trail = impl_->trail_;
  if (marks.empty()) {
    trail.clear();
    // Give the memory back: a big transaction's trail should not stay allocated.
    if (trail.capacity() > 256) std::vector<internal::TrailEntry>().swap(trail);
  } else if (oldest) {
    // Nothing before the oldest live checkpoint can be undone any more. Dropping that prefix
    // costs the entries kept, so do it only once it is at least half of the trail (amortized).
    const size_t drop = marks.front().trail_pos;
    if (drop > 0 && 2 * drop >= trail.size()) {
      trail.erase(trail.begin(), trail.begin() + static_cast<std::ptrdiff_t>(drop));
      for (Impl::CheckpointMark& m : marks) m.trail_pos -= drop;
    }
  }
  return absl::OkStatus();
}

int32_t Network::num_checkpoints() const {
  return static_cast<int32_t>(impl_->checkpoints_.size());
}

}  // namespace sextant::stn
