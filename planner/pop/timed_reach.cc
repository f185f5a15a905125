#include "planner/pop/timed_reach.h"

#include <algorithm>
#include <functional>  // std::greater
#include <memory>

#include "planner/pop/flat_index.h"

namespace sextant::planner::pop {
namespace {

inline bool HasFact(const uint64_t* facts, FactId f) { return facts[f >> 6] >> (f & 63) & 1; }

}  // namespace

TimedReach::TimedReach(const CompiledTask* task, bool token_bounds) : task_(task) {
  const Task& t = task->task();
  const int32_t na = task->num_actions();
  num_facts_ = task->num_facts();
  num_rfacts_ = num_facts_ + task->num_runnables();
  num_snaps_ = task->num_ops();
  window_index_.assign(num_facts_, -1);
  if (t.timed_literals.empty() && task->num_window_goals() == 0) {
    // No timed literal: deadlines may still be compiled into a clock of actions inside an
    // envelope (envelope.h). Its deadline facts are the window facts, each window closing at
    // the latest time of its tick, relative to the envelope's start.
    envelope_ = std::make_unique<EnvelopeDeadlines>(task);
    if (!envelope_->found()) return;
    for (FactId f : envelope_->deadline_facts()) {
      window_index_[f] = static_cast<int32_t>(window_facts_.size());
      window_facts_.push_back(f);
    }
  } else {
    // Window facts: no action adds them, some timed literal deletes them.
    std::vector<uint8_t> added_by_action(num_facts_, 0), deleted_by_til(num_facts_, 0);
    for (int32_t id = 0; id < 2 * na; ++id) {
      for (FactId f : task->snap(id).add) added_by_action[f] = 1;
    }
    for (const TimedLiteral& til : t.timed_literals) {
      if (!til.positive) deleted_by_til[til.fact] = 1;
    }
    for (FactId f = 0; f < task->num_task_facts(); ++f) {
      if (added_by_action[f] || !deleted_by_til[f]) continue;
      window_index_[f] = static_cast<int32_t>(window_facts_.size());
      window_facts_.push_back(f);
    }
  }
  // Worth its cost (an evaluation costs about twice the relaxed plan's) when some snap reads
  // a window fact that a timed literal opens (the relaxed plan treats a window that opens
  // later as open now and cannot tell the order the windows need), or reads two or more
  // deadline facts (true until a timed literal deletes them, nothing adds them: trucks'
  // deliveries each before its own time): the relaxed plan counts the same happenings
  // whichever delivery comes first and the merging search, blind to the deadlines, filled
  // with states reached too late (courier p02, 4 packages on one truck: without the test it
  // gave up after 141,735 expansions, with it the first plan comes after 553). One
  // deadline alone (a mission horizon, the AUV's (mission-open)) is already pruned where it
  // binds (PathContext::BoundByComingTils, the goal steps' windows), and on a mission of a
  // thousand waypoints the pass made the search three times slower while pruning nothing.
  std::vector<uint8_t> opens(num_facts_, 0), read(num_facts_, 0);
  for (const TimedLiteral& til : t.timed_literals) {
    if (til.positive && window_index_[til.fact] >= 0) opens[til.fact] = 1;
  }
  for (int32_t id = 0; id < task->num_ops(); ++id) {
    for (FactId f : task->snap(id).read_pos) read[f] = 1;
  }
  int32_t deadlines = 0;
  for (FactId f : window_facts_) {
    opens_windows_ |= read[f] && opens[f];
    deadlines += read[f] && !opens[f];
  }
  enabled_ = opens_windows_ || deadlines >= 2;
  if (!enabled_) {
    envelope_.reset();
    return;
  }
  if (envelope_ != nullptr) {
    latest_end_.assign(na, stn::kInfinity);
    deleters_.resize(window_facts_.size());
    for (size_t w = 0; w < window_facts_.size(); ++w) deleters_[w] = envelope_->deleters(w);
  }
  const int32_t ng = task->num_window_goals();
  window_tils_.resize(window_facts_.size());
  windows_.resize(window_facts_.size());
  for (int32_t i = 0; i < task->num_tils(); ++i) {
    const int32_t w = window_index_[t.timed_literals[i].fact];
    if (w >= 0) window_tils_[w].push_back(i);
  }
  pre_off_.push_back(0);
  read_off_.push_back(0);
  inv_off_.push_back(0);
  eff_off_.push_back(0);
  for (int32_t id = 0; id < num_snaps_; ++id) {
    const Op op = task->OpAt(id);
    const Snap& s = task->snap(id);
    const bool is_end = op.kind == OpKind::kEnd;
    for (FactId f : s.read_pos) {
      // An end's over-all read holds on the open interval before it: its start's window test
      // (inv_) covers it, and the end itself may be at the window's close.
      if (window_index_[f] >= 0 && is_end && s.OpenAtEnd(f, /*positive=*/true)) continue;
      (window_index_[f] >= 0 ? read_ : pre_).push_back(f);
    }
    // A goal step's end reads its fact at the end: never open.
    const Snap* end = op.kind == OpKind::kStart ? &task->snap(Op{OpKind::kEnd, op.index}) : nullptr;
    for (FactId f : s.inv_pos) {
      if (window_index_[f] < 0) continue;
      inv_.push_back(f);
      inv_open_.push_back(end != nullptr && end->OpenAtEnd(f, /*positive=*/true) ? 1 : 0);
    }
    for (FactId f : s.add) {
      if (window_index_[f] < 0) eff_.push_back(f);
    }
    Time length = 0, earliest = 0, latest = stn::kInfinity;
    switch (op.kind) {
      case OpKind::kStart: {
        const GroundAction& a = t.actions[op.index];
        length = a.contingent ? a.max_duration : a.min_duration;
        eff_.push_back(RunFact(op.index));  // at start + length: see Reachable
        break;
      }
      case OpKind::kEnd:
        pre_.push_back(RunFact(op.index));
        break;
      case OpKind::kGoalStart: {
        const TimeWindow& w = task->window_goals()[op.index].window;
        length = w.min_duration;
        earliest = w.earliest;
        latest = w.latest;
        eff_.push_back(RunFact(na + op.index));
        break;
      }
      case OpKind::kGoalEnd:
        pre_.push_back(RunFact(na + op.index));
        break;
      case OpKind::kTimedLiteral:
        break;
    }
    pre_off_.push_back(static_cast<int32_t>(pre_.size()));
    read_off_.push_back(static_cast<int32_t>(read_.size()));
    inv_off_.push_back(static_cast<int32_t>(inv_.size()));
    eff_off_.push_back(static_cast<int32_t>(eff_.size()));
    length_.push_back(length);
    earliest_.push_back(earliest);
    latest_.push_back(latest);
  }
  InvertFlatIndex(pre_off_, pre_, num_rfacts_, &users_off_, &users_);
  for (FactId f : t.goal_pos) {
    if (window_index_[f] < 0) goals_.push_back(f);
  }
  for (int32_t g = 0; g < ng; ++g) goals_.push_back(task->done_fact(g));
  goal_achievers_.resize(goals_.size());
  for (size_t g = 0; g < goals_.size(); ++g) {
    for (int32_t id = 0; id < num_snaps_; ++id) {
      const std::vector<FactId>& add = task->snap(id).add;
      if (std::find(add.begin(), add.end(), goals_[g]) != add.end()) {
        goal_achievers_[g].push_back(id);
      }
    }
  }
  time_.resize(num_rfacts_);
  achiever_.resize(num_rfacts_);
  in_plan_.resize(num_snaps_);
  t0_.resize(num_snaps_);
  counter_.resize(num_snaps_);
  fired_.resize(num_snaps_);
  goal_mark_.assign(num_facts_, 0);
  if (token_bounds) BuildTokenPairs();
}

void TimedReach::BuildTokenPairs() {
  tokens_ = std::make_unique<TokenGroups>(task_);
  const Task& t = task_->task();
  const int32_t na = task_->num_actions();
  const int32_t ntf = task_->num_task_facts();
  // What an action's snap needs at its own time: a start its at-start and over-all
  // conditions (the latter hold from just after it), an end its at-end and over-all ones
  // (until just before it). Other snaps: nothing here.
  std::vector<FactId> reads;
  auto read_by = [&](int32_t id) -> const std::vector<FactId>& {
    reads.clear();
    if (id >= 2 * na) return reads;
    const Op op = task_->OpAt(id);
    const GroundAction& a = t.actions[op.index];
    reads = op.kind == OpKind::kStart ? a.start_pos : a.end_pos;
    reads.insert(reads.end(), a.over_pos.begin(), a.over_pos.end());
    return reads;
  };
  std::vector<std::vector<int32_t>> adders(ntf);
  for (int32_t id = 0; id < num_snaps_; ++id) {
    for (FactId f : task_->snap(id).add) {
      if (f < ntf) adders[f].push_back(id);
    }
  }
  // A fact every achiever of which needs one fact of the same group: its group, and per
  // achiever that fact.
  token_of_.assign(ntf, -1);
  slot_off_.assign(1, 0);
  std::vector<FactId> needs;
  for (FactId p = 0; p < ntf; ++p) {
    if (window_index_[p] < 0 && !adders[p].empty()) {
      std::vector<int32_t> groups;  // of p's first achiever's conditions, but p's own
      for (FactId f : read_by(adders[p][0])) {
        const int32_t g = tokens_->group_of(f);
        if (g >= 0 && g != tokens_->group_of(p)) groups.push_back(g);
      }
      for (int32_t g : groups) {
        needs.clear();
        for (int32_t id : adders[p]) {
          FactId need = -1;
          for (FactId f : read_by(id)) {
            if (tokens_->group_of(f) == g) need = f;
          }
          if (need < 0) break;
          needs.push_back(need);
        }
        if (needs.size() != adders[p].size()) continue;
        token_of_[p] = g;
        // One slot per fact of the group some achiever needs.
        const int32_t first_slot = static_cast<int32_t>(slot_fact_.size());
        for (size_t k = 0; k < needs.size(); ++k) {
          int32_t slot = first_slot;
          while (slot < static_cast<int32_t>(slot_fact_.size()) && slot_fact_[slot] != needs[k]) {
            ++slot;
          }
          if (slot == static_cast<int32_t>(slot_fact_.size())) slot_fact_.push_back(needs[k]);
          achiever_snap_.push_back(adders[p][k]);
          achiever_slot_.push_back(slot);
        }
        break;
      }
    }
    slot_off_.push_back(static_cast<int32_t>(slot_fact_.size()));
  }
  std::vector<std::vector<int32_t>> slots_of(num_snaps_);
  for (size_t j = 0; j < achiever_snap_.size(); ++j) {
    slots_of[achiever_snap_[j]].push_back(achiever_slot_[j]);
  }
  snap_slot_off_.assign(1, 0);
  for (const std::vector<int32_t>& v : slots_of) {
    snap_slots_.insert(snap_slots_.end(), v.begin(), v.end());
    snap_slot_off_.push_back(static_cast<int32_t>(snap_slots_.size()));
  }
  // Per snap: the pairs (p, w) it needs at once, p such a fact and w a fact of p's group.
  pair_off_.assign(1, 0);
  for (int32_t id = 0; id < num_snaps_; ++id) {
    const std::vector<FactId> r = read_by(id);
    for (FactId p : r) {
      if (token_of_[p] < 0) continue;
      for (FactId w : r) {
        if (tokens_->group_of(w) != token_of_[p]) continue;
        pair_p_.push_back(p);
        pair_w_.push_back(w);
      }
    }
    if (pair_p_.size() > static_cast<size_t>(pair_off_.back())) token_snaps_.push_back(id);
    pair_off_.push_back(static_cast<int32_t>(pair_p_.size()));
  }
  if (pair_p_.empty()) {
    tokens_.reset();
    return;
  }
  // A pair whose p has one slot v, and that its snap waits for (a start's over-all
  // condition the start adds itself is none): once p is reached, at time_[p], that slot's
  // earliest achiever has fired at time_[p], and every later one fires no earlier; so the
  // bound is time_[p] plus the distance from v to w, taken as the snap fires (direct_).
  // The others (p with several slots: a cargo area freed at any place) are distinct pairs
  // (bounds) with heap entries: per bound its snaps, per slot the bounds of its fact.
  std::vector<std::vector<int32_t>> snaps_of;
  std::vector<std::vector<int32_t>> bounds_of_fact(ntf);
  direct_off_.assign(num_snaps_ + 1, 0);
  event_off_.assign(num_snaps_ + 1, 0);
  for (int32_t id = 0; id < num_snaps_; ++id) {
    for (int32_t k = pair_off_[id]; k < pair_off_[id + 1]; ++k) {
      const FactId p = pair_p_[k];
      if (slot_off_[p + 1] - slot_off_[p] == 1 &&
          std::find(pre_.begin() + pre_off_[id], pre_.begin() + pre_off_[id + 1], p) !=
              pre_.begin() + pre_off_[id + 1]) {
        const Time d = tokens_->Distance(slot_fact_[slot_off_[p]], pair_w_[k]);
        direct_p_.push_back(p);
        direct_d_.push_back(d);  // kInfinity: w cannot follow v
        continue;
      }
      event_p_.push_back(p);
      std::vector<int32_t>& of_p = bounds_of_fact[pair_p_[k]];
      auto it = std::find_if(of_p.begin(), of_p.end(),
                             [&](int32_t u) { return bound_w_[u] == pair_w_[k]; });
      int32_t u;
      if (it != of_p.end()) {
        u = *it;
      } else {
        u = static_cast<int32_t>(bound_w_.size());
        bound_w_.push_back(pair_w_[k]);
        snaps_of.emplace_back();
        of_p.push_back(u);
      }
      snaps_of[u].push_back(id);
    }
    direct_off_[id + 1] = static_cast<int32_t>(direct_p_.size());
    event_off_[id + 1] = static_cast<int32_t>(event_p_.size());
  }
  bound_snap_off_.assign(1, 0);
  for (const std::vector<int32_t>& v : snaps_of) {
    bound_snaps_.insert(bound_snaps_.end(), v.begin(), v.end());
    bound_snap_off_.push_back(static_cast<int32_t>(bound_snaps_.size()));
  }
  slot_p_.resize(slot_fact_.size());
  slot_bound_off_.assign(1, 0);
  for (FactId p = 0; p < ntf; ++p) {
    for (int32_t slot = slot_off_[p]; slot < slot_off_[p + 1]; ++slot) {
      slot_p_[slot] = p;
      slot_bounds_.insert(slot_bounds_.end(), bounds_of_fact[p].begin(), bounds_of_fact[p].end());
      slot_bound_off_.push_back(static_cast<int32_t>(slot_bounds_.size()));
    }
  }
  bound_time_.resize(bound_w_.size());
  slot_best_.resize(slot_fact_.size());
}

void TimedReach::BuildWindows(const uint64_t* facts, int32_t next_til,
                              const PathContext& context) {
  const Task& t = task_->task();
  if (envelope_ != nullptr) {
    // A deadline fact holds from when it may be read until the earliest bound of a tick end
    // that deletes it (none without a running envelope: no window closes).
    for (size_t w = 0; w < window_facts_.size(); ++w) {
      const FactId f = window_facts_[w];
      std::vector<Window>& out = windows_[w];
      out.clear();
      if (!HasFact(facts, f)) continue;
      Time close = stn::kInfinity;
      if (frame_ >= 0) {
        for (ActionId a : deleters_[w]) close = std::min(close, latest_end_[a]);
      }
      const Time open = ReadTime(f, context);
      if (open < close) out.push_back({open, close});
    }
    return;
  }
  for (size_t w = 0; w < window_facts_.size(); ++w) {
    const FactId f = window_facts_[w];
    std::vector<Window>& out = windows_[w];
    out.clear();
    bool on = HasFact(facts, f);
    Time open = on ? context.EarliestRead(f) : 0;
    for (int32_t i : window_tils_[w]) {
      if (i < next_til) continue;  // happened: the state says what it did
      const TimedLiteral& til = t.timed_literals[i];
      if (til.positive && !on) {
        on = true;
        open = til.time;
      } else if (!til.positive && on) {
        if (open < til.time) out.push_back({open, til.time});
        on = false;
      }
    }
    if (on) out.push_back({open, stn::kInfinity});
  }
}

Time TimedReach::ReadTime(FactId f, const PathContext& context) const {
  if (frame_ >= 0) return context.EarliestReadAfter(f, rel_);
  return f < task_->num_task_facts() ? context.EarliestRead(f) : 0;
}

Time TimedReach::Feasible(int32_t id, Time t0) const {
  Time t = t0;
  // Each pass moves t to the next window some condition needs; windows only open later, so
  // this ends after at most as many passes as the conditions have windows.
  for (bool moved = true; moved;) {
    moved = false;
    for (int32_t k = read_off_[id]; k < read_off_[id + 1]; ++k) {
      const std::vector<Window>& ws = windows_[window_index_[read_[k]]];
      auto it = std::find_if(ws.begin(), ws.end(), [t](const Window& w) { return t < w.close; });
      if (it == ws.end()) return stn::kInfinity;
      if (it->open > t) {
        t = it->open;
        moved = true;
      }
    }
    const Time length = length_[id];
    for (int32_t k = inv_off_[id]; k < inv_off_[id + 1]; ++k) {
      const std::vector<Window>& ws = windows_[window_index_[inv_[k]]];
      // The first window that holds the whole of [max(t, open), + length] before its close
      // (or up to its close, when the end reads the fact only as an over-all condition).
      const Time slack = inv_open_[k] ? 1 : 0;
      auto it = std::find_if(ws.begin(), ws.end(), [t, length, slack](const Window& w) {
        return !stn::IsFinite(w.close) || std::max(t, w.open) + length < w.close + slack;
      });
      if (it == ws.end()) return stn::kInfinity;
      if (it->open > t) {
        t = it->open;
        moved = true;
      }
    }
  }
  return t;
}

Time TimedReach::Latest(int32_t id) const {
  Time latest = latest_[id];
  for (int32_t k = read_off_[id]; k < read_off_[id + 1]; ++k) {
    const std::vector<Window>& ws = windows_[window_index_[read_[k]]];
    latest = std::min(latest, ws.empty() ? Time{-1} : ws.back().close - 1);
  }
  for (int32_t k = inv_off_[id]; k < inv_off_[id + 1]; ++k) {
    const std::vector<Window>& ws = windows_[window_index_[inv_[k]]];
    const Time close = ws.empty() ? Time{-1} : ws.back().close - (inv_open_[k] ? 0 : 1);
    latest = std::min(latest, ws.empty() ? Time{-1} : close - length_[id]);
  }
  return latest;
}

bool TimedReach::Reachable(const uint64_t* facts, const std::vector<int32_t>& running,
                           int32_t next_til, const PathContext& context, FactId* unreached,
                           Time* slack, std::vector<int32_t>* helpful) {
  if (unreached != nullptr) *unreached = -1;
  if (slack != nullptr) *slack = stn::kInfinity;
  if (!enabled_) return true;
  if (envelope_ != nullptr) {
    // The tick ends' bounds of this state (envelope.h), as their latest times; the last
    // evaluation's put back first. Times are then relative to the envelope's start.
    for (const auto& [id, latest] : latest_saved_) latest_[id] = latest;
    latest_saved_.clear();
    frame_ = envelope_->Bound(facts, running, context, &latest_end_);
    if (frame_ >= 0) {
      context.TimesAfter(frame_, &rel_, &rel_queue_, &rel_queued_);
      for (ActionId a : envelope_->clock_actions()) {
        if (!stn::IsFinite(latest_end_[a])) continue;
        const int32_t end = task_->num_actions() + a;
        latest_saved_.push_back({end, latest_[end]});
        latest_[end] = std::min(latest_[end], latest_end_[a]);
      }
    }
  }
  BuildWindows(facts, next_til, context);
  if (!Pass(facts, running, next_til, context, unreached)) return false;
  const int32_t na = task_->num_actions();
  const int32_t til_base = 2 * na;
  if (helpful != nullptr) ExtractHelpful(facts, running, helpful);
  if (slack != nullptr) {
    for (size_t g = 0; g < goals_.size(); ++g) {
      const FactId f = goals_[g];
      if (HasFact(facts, f)) continue;
      Time latest = -1;
      if (f >= task_->num_task_facts()) {
        // A goal step's done fact: its end, the shortest stay after the latest start.
        const int32_t start = til_base + task_->num_tils() + (f - task_->num_task_facts());
        latest = stn::IsFinite(latest_[start]) ? latest_[start] + length_[start]
                                               : stn::kInfinity;
      } else {
        for (int32_t id : goal_achievers_[g]) latest = std::max(latest, Latest(id));
      }
      if (stn::IsFinite(latest)) *slack = std::min(*slack, latest - time_[f]);
    }
  }
  return true;
}

bool TimedReach::Pass(const uint64_t* facts, const std::vector<int32_t>& running,
                      int32_t next_til, const PathContext& context, FactId* unreached) {
  ++passes_;
  const Task& t = task_->task();
  const int32_t na = task_->num_actions();
  const int32_t til_base = 2 * na;
  std::fill(time_.begin(), time_.end(), stn::kInfinity);
  if (frame_ >= 0) {
    // Relative to the envelope's start a new happening may come before it (unordered).
    std::fill(t0_.begin(), t0_.end(), -stn::kMaxFinite);
  } else {
    std::copy(earliest_.begin(), earliest_.end(), t0_.begin());
  }
  for (int32_t id = 0; id < num_snaps_; ++id) counter_[id] = pre_off_[id + 1] - pre_off_[id];
  if (tokens_ != nullptr) {
    // Each pair (p, w) whose p is not in the state is one more condition of its snap, met
    // when the token can be at w after p's last achiever: the earliest, over p's slots v, of
    // the slot's first achiever's time plus the distance from v to w (fire, below).
    std::fill(bound_time_.begin(), bound_time_.end(), stn::kInfinity);
    std::fill(slot_best_.begin(), slot_best_.end(), stn::kInfinity);
    for (int32_t id : token_snaps_) {
      for (int32_t k = event_off_[id]; k < event_off_[id + 1]; ++k) {
        counter_[id] += HasFact(facts, event_p_[k]) ? 0 : 1;
      }
    }
  }
  std::fill(fired_.begin(), fired_.end(), 0);
  heap_.clear();
  auto reach = [&](int32_t f, Time at, int32_t by) {
    if (at >= time_[f]) return;
    time_[f] = at;
    achiever_[f] = by;
    heap_.push_back({at, f});
    std::push_heap(heap_.begin(), heap_.end(), std::greater<>());
  };
  // A condition of snap `id` is met at `at` (final: Dijkstra order, or a start's end, below).
  // Ends are met from inside a start's firing: queued in pending_ rather than recursing.
  pending_.clear();
  auto met = [&](int32_t id, Time at) {
    t0_[id] = std::max(t0_[id], at);
    if (--counter_[id] == 0) pending_.push_back(id);
  };
  auto fire = [&](int32_t id) {
    if (tokens_ != nullptr && direct_off_[id] < direct_off_[id + 1]) {
      Time from = t0_[id];
      for (int32_t k = direct_off_[id]; k < direct_off_[id + 1]; ++k) {
        if (HasFact(facts, direct_p_[k])) continue;
        if (!stn::IsFinite(direct_d_[k])) return;
        from = std::max(from, time_[direct_p_[k]] + direct_d_[k]);
      }
      if (from > t0_[id]) {
        // Later than its other conditions: taken up again there (a heap entry of its own,
        // -1 - bounds - snap), when the bounds above are the same.
        t0_[id] = from;
        heap_.push_back({from, -1 - static_cast<int32_t>(bound_w_.size()) - id});
        std::push_heap(heap_.begin(), heap_.end(), std::greater<>());
        return;
      }
    }
    const Time when = Feasible(id, t0_[id]);
    if (!stn::IsFinite(when) || when > latest_[id]) return;
    fired_[id] = 1;
    if (tokens_ != nullptr) {
      // An achiever of p at its slot v, p not in the state: each bound (p, w) at `when` plus
      // the distance from v to w, an entry of its own in the heap (-1 - bound).
      for (int32_t j = snap_slot_off_[id]; j < snap_slot_off_[id + 1]; ++j) {
        const int32_t slot = snap_slots_[j];
        // A later achiever at the same slot, no sooner, bounds nothing sooner.
        if (when >= slot_best_[slot] || HasFact(facts, slot_p_[slot])) continue;
        slot_best_[slot] = when;
        for (int32_t i = slot_bound_off_[slot]; i < slot_bound_off_[slot + 1]; ++i) {
          const int32_t u = slot_bounds_[i];
          const Time d = tokens_->Distance(slot_fact_[slot], bound_w_[u]);
          if (!stn::IsFinite(d) || when + d >= bound_time_[u]) continue;
          bound_time_[u] = when + d;
          heap_.push_back({when + d, -1 - u});
          std::push_heap(heap_.begin(), heap_.end(), std::greater<>());
        }
      }
    }
    for (int32_t k = eff_off_[id]; k < eff_off_[id + 1]; ++k) {
      const int32_t f = eff_[k];
      if (f < num_facts_) {
        reach(f, when, id);
        continue;
      }
      // The running fact of a start: only its end reads it, and the start fires once, at its
      // final time, so the end is told at once instead of through the heap (half the heap's
      // traffic).
      for (int32_t u = users_off_[f]; u < users_off_[f + 1]; ++u) met(users_[u], when + length_[id]);
    }
  };
  auto drain = [&] {
    while (!pending_.empty()) {
      const int32_t id = pending_.back();
      pending_.pop_back();
      fire(id);
    }
  };
  // The state: its facts, from when a new happening may read them; what runs, ending its
  // shortest duration after its start.
  for (FactId f = 0; f < num_facts_; ++f) {
    if (window_index_[f] < 0 && HasFact(facts, f)) {
      reach(f, ReadTime(f, context), -1);
    }
  }
  for (int32_t r : running) {
    const Time start =
        frame_ >= 0 ? std::max(rel_[PathContext::Node(context.StartOf(r))], -stn::kMaxFinite)
                    : context.EarliestTime(context.StartOf(r));
    const Time length = r < na ? length_[r] : length_[til_base + task_->num_tils() + (r - na)];
    for (int32_t u = users_off_[RunFact(r)]; u < users_off_[RunFact(r) + 1]; ++u) {
      met(users_[u], start + length);
    }
  }
  // Timed literals still to come add their facts at their times.
  for (int32_t i = next_til; i < task_->num_tils(); ++i) {
    const int32_t id = til_base + i;
    for (int32_t k = eff_off_[id]; k < eff_off_[id + 1]; ++k) {
      reach(eff_[k], t.timed_literals[i].time, -1);
    }
  }
  for (int32_t id = 0; id < til_base; ++id) {
    if (counter_[id] == 0) pending_.push_back(id);
  }
  for (int32_t id = til_base + task_->num_tils(); id < num_snaps_; ++id) {
    if (counter_[id] == 0) pending_.push_back(id);
  }
  drain();
  // Once every goal has its final time and everything running has ended, the rest cannot
  // change the verdict or the slack.
  int32_t open = static_cast<int32_t>(goals_.size());
  for (int32_t g : goals_) goal_mark_[g] = 1;
  auto ends_fired = [&] {
    for (int32_t r : running) {
      if (!fired_[r < na ? na + r : til_base + task_->num_tils() + task_->num_window_goals() +
                                        (r - na)]) {
        return false;
      }
    }
    return true;
  };
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), std::greater<>());
    const auto [at, f] = heap_.back();
    heap_.pop_back();
    if (f < 0) {
      // A token pair's bound (fire): a condition of its snaps, met once, at its final time.
      const int32_t u = -1 - f;
      if (u >= static_cast<int32_t>(bound_w_.size())) {
        fire(u - static_cast<int32_t>(bound_w_.size()));  // a snap its direct pairs delayed
        drain();
        continue;
      }
      if (at > bound_time_[u]) continue;
      bound_time_[u] = -stn::kInfinity;  // met: no later entry counts
      for (int32_t i = bound_snap_off_[u]; i < bound_snap_off_[u + 1]; ++i) {
        met(bound_snaps_[i], at);
      }
      drain();
      continue;
    }
    if (at > time_[f]) continue;  // reached earlier since
    if (goal_mark_[f] && --open == 0 && ends_fired()) break;
    for (int32_t k = users_off_[f]; k < users_off_[f + 1]; ++k) met(users_[k], at);
    drain();
  }
  for (int32_t g : goals_) goal_mark_[g] = 0;
  for (int32_t g : goals_) {
    if (!stn::IsFinite(time_[g])) {
      if (unreached != nullptr) *unreached = g;
      return false;
    }
  }
  // What runs must be able to end.
  for (int32_t r : running) {
    const int32_t end = r < na ? na + r
                               : til_base + task_->num_tils() + task_->num_window_goals() + (r - na);
    if (!fired_[end]) return false;
  }
  return true;
}

void TimedReach::ExtractHelpful(const uint64_t* facts, const std::vector<int32_t>& running,
                                std::vector<int32_t>* helpful) {
  const int32_t na = task_->num_actions();
  helpful->clear();
  std::fill(in_plan_.begin(), in_plan_.end(), 0);
  open_facts_.clear();
  for (int32_t g : goals_) {
    if (!HasFact(facts, g)) open_facts_.push_back(g);
  }
  while (!open_facts_.empty()) {
    const int32_t f = open_facts_.back();
    open_facts_.pop_back();
    int32_t id;
    if (f >= num_facts_) {
      // A running fact: its start achieves it, unless it runs already (its end can happen
      // now, as far as the start is concerned).
      const int32_t r = f - num_facts_;
      if (std::binary_search(running.begin(), running.end(), r)) continue;
      id = r < na ? r : 2 * na + task_->num_tils() + (r - na);
    } else {
      id = achiever_[f];
      if (id < 0 || !stn::IsFinite(time_[f])) continue;  // in the state, or a timed literal's
    }
    if (in_plan_[id]) continue;
    in_plan_[id] = 1;
    bool now = true;
    for (int32_t k = pre_off_[id]; k < pre_off_[id + 1]; ++k) {
      const int32_t c = pre_[k];
      if (c >= num_facts_) {
        now &= std::binary_search(running.begin(), running.end(), c - num_facts_);
      } else {
        now &= HasFact(facts, c);
      }
      open_facts_.push_back(c);
    }
    if (now) helpful->push_back(id);
  }
  std::sort(helpful->begin(), helpful->end());
}

}  // namespace sextant::planner::pop
