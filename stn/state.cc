// Exporting a network's whole state and rebuilding a network from it (stn/network_state.h).

#include <algorithm>
#include <utility>

#include "absl/strings/str_cat.h"
#include "stn/network.h"
#include "stn/network_impl.h"
#include "stn/network_state.h"

namespace sextant::stn {

namespace {

// Wide is a typedef of __int128 (network_impl.h): only it is named here, never the type itself
// (-Wpedantic). C++20 defines shifts of negative values: hi keeps the sign, lo the low bits.
WideValue ToValue(internal::Wide w) {
  return {static_cast<int64_t>(w >> 64), static_cast<uint64_t>(w)};
}

internal::Wide FromValue(const WideValue& v) {
  return (internal::Wide{v.hi} << 64) + internal::Wide{v.lo};
}

std::vector<WideValue> ToValues(const std::vector<internal::Wide>& ws) {
  std::vector<WideValue> out;
  out.reserve(ws.size());
  for (internal::Wide w : ws) out.push_back(ToValue(w));
  return out;
}

std::vector<internal::Wide> FromValues(const std::vector<WideValue>& vs) {
  std::vector<internal::Wide> out;
  out.reserve(vs.size());
  for (const WideValue& v : vs) out.push_back(FromValue(v));
  return out;
}

}  // namespace

absl::StatusOr<NetworkState> Network::ExportState() const {
  const Impl& s = *impl_;
  if (!s.checkpoints_.empty()) {
    return absl::FailedPreconditionError(
        absl::StrCat("stn: cannot export a network with ", s.checkpoints_.size(),
                     " live checkpoints (export between operations)"));
  }
  NetworkState st;
  st.names = s.names_;
  st.lb.reserve(s.lb_.size());  // the bounds themselves: relative ones at the current now
  for (TimepointId t = 0; t < s.n(); ++t) st.lb.push_back(ToValue(s.Lb(t)));
  st.ub = ToValues(s.ub_);
  st.pot = ToValues(s.pot_);
  st.lb_parent = s.lb_parent_;
  st.ub_parent = s.ub_parent_;
  st.executed = s.executed_;
  st.exempt = s.exempt_;
  st.out = s.out_;
  st.in = s.in_;
  st.edges.reserve(s.edges_.size());
  for (const internal::Edge& e : s.edges_) {
    st.edges.push_back({e.from, e.to, e.weight, e.cid, e.side, e.out_pos, e.in_pos});
  }
  st.constraints.reserve(s.constraints_.size());
  for (const internal::ConstraintRecord& c : s.constraints_) {
    st.constraints.push_back({c.c, c.edge_max, c.edge_min, c.active});
  }
  st.now = s.now_;
  st.next_checkpoint = s.next_checkpoint_;
  return st;
}

absl::StatusOr<Network> Network::FromState(const NetworkState& st) {
  const size_t n = st.names.size();
  auto bad = [](const std::string& what) {
    return absl::InvalidArgumentError(absl::StrCat("stn state: ", what));
  };
  if (n == 0) return bad("no timepoints (the origin is missing)");
  for (const auto& [name, size] :
       {std::pair<const char*, size_t>{"lb", st.lb.size()}, {"ub", st.ub.size()},
        {"pot", st.pot.size()}, {"lb_parent", st.lb_parent.size()},
        {"ub_parent", st.ub_parent.size()}, {"executed", st.executed.size()},
        {"exempt", st.exempt.size()}, {"out", st.out.size()}, {"in", st.in.size()}}) {
    if (size != n) {
      return bad(absl::StrCat(name, " has ", size, " entries for ", n, " timepoints"));
    }
  }
  const int32_t num_edges = static_cast<int32_t>(st.edges.size());
  const int32_t num_tp = static_cast<int32_t>(n);
  auto valid_ref = [&](int32_t r) {
    return r == internal::kNoEdge || (r >= 0 && r < num_edges) ||
           (internal::IsNowRef(r) && internal::NowRefNode(r) < num_tp);
  };
  for (size_t t = 0; t < n; ++t) {
    if (!valid_ref(st.lb_parent[t]) || !valid_ref(st.ub_parent[t])) {
      return bad(absl::StrCat("timepoint ", t, " has a parent edge that does not exist"));
    }
    for (const auto* list : {&st.out[t], &st.in[t]}) {
      for (int32_t e : *list) {
        if (e < 0 || e >= num_edges) {
          return bad(absl::StrCat("timepoint ", t, " lists edge ", e, " of ", num_edges));
        }
      }
    }
  }
  const int32_t num_c = static_cast<int32_t>(st.constraints.size());
  for (int32_t i = 0; i < num_edges; ++i) {
    const NetworkState::EdgeState& e = st.edges[i];
    if (e.from < 0 || e.from >= num_tp || e.to < 0 || e.to >= num_tp ||
        (e.cid >= num_c && e.cid != kExecution) || (e.cid < 0 && e.cid != kExecution)) {
      return bad(absl::StrCat("edge ", i, " refers to a timepoint or constraint that does not "
                              "exist"));
    }
  }
  for (int32_t i = 0; i < num_c; ++i) {
    const NetworkState::ConstraintState& c = st.constraints[i];
    if (c.constraint.from < 0 || c.constraint.from >= num_tp || c.constraint.to < 0 ||
        c.constraint.to >= num_tp || c.edge_max < internal::kNoEdge ||
        c.edge_max >= num_edges || c.edge_min < internal::kNoEdge || c.edge_min >= num_edges) {
      return bad(absl::StrCat("constraint ", i, " refers to a timepoint or edge that does not "
                              "exist"));
    }
  }
  Network net;
  Impl& s = *net.impl_;
  s.names_ = st.names;
  s.lb_ = FromValues(st.lb);
  s.ub_ = FromValues(st.ub);
  s.pot_ = FromValues(st.pot);
  s.lb_parent_ = st.lb_parent;
  s.ub_parent_ = st.ub_parent;
  s.executed_ = st.executed;
  s.exempt_ = st.exempt;
  s.out_ = st.out;
  s.in_ = st.in;
  s.edges_.clear();
  s.edges_.reserve(st.edges.size());
  for (const NetworkState::EdgeState& e : st.edges) {
    s.edges_.push_back({e.from, e.to, e.weight, e.cid, e.side, e.out_pos, e.in_pos});
  }
  s.constraints_.clear();
  s.constraints_.reserve(st.constraints.size());
  for (const NetworkState::ConstraintState& c : st.constraints) {
    s.constraints_.push_back({c.constraint, c.edge_max, c.edge_min, c.active});
  }
  s.now_ = st.now;
  s.next_checkpoint_ = st.next_checkpoint;
  // Which lower bounds follow now: those whose tree path ends at a now edge (network_impl.h).
  // Each path is followed once (memoized), so this is linear; a path that loops is refused.
  s.lb_rel_.assign(n, 0);
  s.num_relative_ = 0;
  s.cross_key_.assign(n, internal::kWideInf);
  std::vector<uint8_t> done(n, 0);  // 1: on the path being followed, 2: flag known
  std::vector<TimepointId> path;
  for (TimepointId t0 = 0; t0 < num_tp; ++t0) {
    path.clear();
    TimepointId t = t0;
    uint8_t rel = 0;
    for (;;) {
      if (done[t] == 2) {
        rel = s.lb_rel_[t];
        break;
      }
      if (done[t] == 1) return bad(absl::StrCat("the lower bound of timepoint ", t, " rests on itself"));
      const int32_t parent = s.lb_parent_[t];
      if (parent == internal::kNoEdge || t == kOrigin || !s.NowSet() ||
          s.lb_[t] <= -internal::kWideInf) {
        path.push_back(t);
        break;
      }
      if (internal::IsNowRef(parent)) {
        if (internal::NowRefNode(parent) != t) {
          return bad(absl::StrCat("the lower bound of timepoint ", t,
                                  " rests on the now edge of another timepoint"));
        }
        path.push_back(t);
        rel = 1;
        break;
      }
      if (s.edges_[parent].from != t) {
        return bad(absl::StrCat("the lower bound of timepoint ", t,
                                " rests on an edge that does not leave it"));
      }
      done[t] = 1;
      path.push_back(t);
      t = s.edges_[parent].to;
    }
    for (const TimepointId x : path) {
      // Origin, unset now or no finite lb: absolute, and so is what rests on it.
      const uint8_t flag = rel && x != kOrigin && s.lb_[x] > -internal::kWideInf ? 1 : 0;
      s.lb_rel_[x] = flag;
      done[x] = 2;
      if (flag) {
        s.lb_[x] -= internal::Wide{s.now_};
        ++s.num_relative_;
      }
    }
  }
  // The order of the executions is not state: id order is one that can have happened.
  s.execution_log_.clear();
  for (TimepointId t = 0; t < static_cast<TimepointId>(s.executed_.size()); ++t) {
    if (s.executed_[t] != 0) s.execution_log_.push_back(t);
  }
  ++s.lb_epoch_;
  s.open_valid_ = false;  // AdvanceNow builds it
  s.open_.clear();
  s.open_key_.assign(n, internal::kWideInf);
  s.exempt_list_.clear();
  s.trail_.clear();
  s.checkpoints_.clear();
  return net;
}

}  // namespace sextant::stn
