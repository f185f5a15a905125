#include "planner/pop/search.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "planner/pop/numeric_ops.h"

namespace sextant::planner::pop {
namespace {

inline bool Has(const uint64_t* facts, FactId f) { return facts[f >> 6] >> (f & 63) & 1; }
inline void Set(std::vector<uint64_t>& facts, FactId f) { facts[f >> 6] |= uint64_t{1} << (f & 63); }
inline void Clear(std::vector<uint64_t>& facts, FactId f) {
  facts[f >> 6] &= ~(uint64_t{1} << (f & 63));
}

bool AllHold(const uint64_t* facts, const std::vector<FactId>& pos,
             const std::vector<FactId>& neg) {
  for (FactId f : pos) {
    if (!Has(facts, f)) return false;
  }
  for (FactId f : neg) {
    if (Has(facts, f)) return false;
  }
  return true;
}

// Whether `f` holds once `s` is applied to `facts` (ApplyEffects: deletes, then adds).
bool HoldsAfter(const uint64_t* facts, const Snap& s, FactId f) {
  if (std::binary_search(s.add.begin(), s.add.end(), f)) return true;
  return Has(facts, f) && !std::binary_search(s.del.begin(), s.del.end(), f);
}

// AllHold on the state `s` leads to, without building it.
bool AllHoldAfter(const uint64_t* facts, const Snap& s, const std::vector<FactId>& pos,
                  const std::vector<FactId>& neg) {
  for (FactId f : pos) {
    if (!HoldsAfter(facts, s, f)) return false;
  }
  for (FactId f : neg) {
    if (HoldsAfter(facts, s, f)) return false;
  }
  return true;
}

void ApplyEffects(const Snap& s, std::vector<uint64_t>& facts) {
  for (FactId f : s.del) Clear(facts, f);
  for (FactId f : s.add) Set(facts, f);
}

std::vector<int32_t> With(std::vector<int32_t> v, int32_t x) {
  v.insert(std::lower_bound(v.begin(), v.end(), x), x);
  return v;
}

std::vector<int32_t> Without(std::vector<int32_t> v, int32_t x) {
  v.erase(std::lower_bound(v.begin(), v.end(), x));
  return v;
}

}  // namespace

std::string SearchStatusName(SearchStatus status) {
  switch (status) {
    case SearchStatus::kRunning:
      return "running";
    case SearchStatus::kSolved:
      return "solved";
    case SearchStatus::kUnsolvable:
      return "unsolvable";
    case SearchStatus::kBudgetExhausted:
      return "budget exhausted";
    case SearchStatus::kCancelled:
      return "cancelled";
  }
  return "?";
}

absl::StatusOr<std::unique_ptr<Search>> Search::Create(std::shared_ptr<const CompiledTask> task,
                                                       SearchOptions options,
                                                       const std::vector<Op>& prefix) {
  if (task == nullptr) return absl::InvalidArgumentError("no compiled task given");
  std::unique_ptr<Search> search(new Search(std::move(task), options));
  if (absl::Status s = search->ApplyPrefix(prefix); !s.ok()) return s;
  return search;
}

Search::Search(std::shared_ptr<const CompiledTask> task, SearchOptions options)
    : task_(std::move(task)),
      options_(options),
      context_(task_.get()),
      relaxed_(task_.get()),
      timed_(task_.get(), options_.token_bounds),
      use_timed_(options_.timed_reachability && timed_.enabled()),
      fact_words_((task_->num_facts() + 63) / 64 + 1),
      words_(fact_words_ + task_->num_fluents()),
      numeric_(!task_->numeric().empty()),
      deferred_(options_.deferred_evaluation_actions >= 0 &&
                task_->num_actions() >= options_.deferred_evaluation_actions) {
  alternate_numeric_ = numeric_ && !deferred_;
  // Deferred evaluation takes a node's helpful actions when it is expanded, from its own
  // relaxed plan.
  timed_helpful_on_ = use_timed_ && timed_.deadlines_only() && !deferred_;
  if (numeric_) {
    bool counters = false;
    for (int32_t f = 0; f < task_->num_fluents(); ++f) counters |= task_->numeric().IsCounter(f);
    if (counters) {
      for (size_t w = 0; w < fact_words_; ++w) identity_words_.push_back(static_cast<uint32_t>(w));
      for (int32_t f = 0; f < task_->num_fluents(); ++f) {
        if (!task_->numeric().IsCounter(f)) {
          identity_words_.push_back(static_cast<uint32_t>(fact_words_ + f));
        }
      }
    }
  }
  // Compressed actions. A robot's move deletes where it is at its start and adds where it
  // arrives at its end: in the state between, the relaxed plan has the robot nowhere, so every
  // errand it still had in the room it left (or reached only through it) costs a way back,
  // and the estimate rises by several happenings until the end is applied. Such a start
  // waits behind the whole plateau, and the plateau walked depth first collects picks and
  // drops in place instead (latch p03: 51,165 expansions to the first plan; 1,689 so).
  // Where an action is such a transition (its start deletes a fact whose predicate its end
  // adds with other arguments, or that shares an object with a fact its end adds: a crate
  // lifted from a store area is on nothing until the hoist holds it), its end deletes
  // nothing and needs nothing its over-all conditions do not (they hold right after the
  // start), and no end nor timed literal undoes those conditions (no envelope's window; a
  // start that undoes one cannot come while the action runs, its invariant forbids it), the
  // merging search applies start and end as one successor. A plan seldom needs a happening
  // between them; where one does (it deletes what the end adds, and must come first), the
  // complete search without merging, which tries starts alone, still finds it, so
  // "unsolvable" stays a proof. The
  // end keeps its own happening, timepoint and orderings: only happenings that interfere
  // with it are ordered after it, and the lifted plan is as flexible as before. Measured
  // (bench/planner/coverage): compressing also actions whose over-all conditions something
  // undoes (a bake in a firing kiln, an image in its phase) lost kilnworks p12-p20 and
  // skywatch-compiled p08 (no plan in 30 s: the relaxed plan's running windows read the
  // path's latest happening, which a compressed action moves on by its whole duration), and
  // compressing every action whose end only adds (stacks' orders and products, no
  // transitions) gave stacks p12 / p16 first plans 6 longer. Not on numeric tasks, nor for
  // contingent durations. Nor where the helpful actions come from the deadline-aware pass
  // (deadlines that only close, timed_reach.h): courier p05 (five deliveries, two trucks,
  // compressed drives) found no plan in 226,571 expansions, 66,039 without. Lifts and drops
  // (bench/planner/coverage/storage: the crate changes predicate, the hoist's moves undo their
  // over-all condition) were left out until the object rule and the starts' exemption: p04's
  // first plan after 7,285 expansions, 2,337 with them (p05 65,705 and 9,447).
  if (!numeric_ && options_.compress_actions && !timed_helpful_on_) {
    const int32_t na = task_->num_actions();
    // Facts some end deletes (1) or adds (2), or a timed literal: what could undo an over-all
    // condition while its action runs. A start that would is refused then (the invariant).
    std::vector<uint8_t> changed(task_->num_facts(), 0);
    for (ActionId a = 0; a < na; ++a) {
      for (FactId f : task_->snap(Op{OpKind::kEnd, a}).del) changed[f] |= 1;
      for (FactId f : task_->snap(Op{OpKind::kEnd, a}).add) changed[f] |= 2;
    }
    for (const TimedLiteral& til : task_->task().timed_literals) {
      changed[til.fact] |= til.positive ? 2 : 1;
    }
    // Goals nothing deletes (goal_order.h): an action whose end adds one is not compressed by
    // the object rule below. Floortile's paints (the tile is clear, then painted) would be,
    // and there the first plan of p05 took 163,149 expansions instead of 1,102.
    std::vector<uint8_t> deleted(task_->num_facts(), 0);
    for (ActionId a = 0; a < na; ++a) {
      for (OpKind kind : {OpKind::kStart, OpKind::kEnd}) {
        for (FactId f : task_->snap(Op{kind, a}).del) deleted[f] = 1;
      }
    }
    for (const TimedLiteral& til : task_->task().timed_literals) {
      if (!til.positive) deleted[til.fact] = 1;
    }
    std::vector<uint8_t> permanent_goal(task_->num_facts(), 0);
    for (FactId g : task_->task().goal_pos) permanent_goal[g] = deleted[g] == 0;
    compressed_.assign(na, 0);
    for (ActionId a = 0; a < na; ++a) {
      const Snap& start = task_->snap(Op{OpKind::kStart, a});
      const Snap& end = task_->snap(Op{OpKind::kEnd, a});
      auto within = [](const std::vector<FactId>& sub, const std::vector<FactId>& set) {
        return std::all_of(sub.begin(), sub.end(), [&](FactId f) {
          return std::find(set.begin(), set.end(), f) != set.end();
        });
      };
      // A transition: the start deletes a fact whose predicate the end adds with other
      // arguments (where the robot is), or one that names an object a fact the end adds
      // names too (where the crate is: on an area, then held), so in between the object has
      // no value at all.
      const std::vector<Fact>& facts = task_->task().facts;
      const bool transition = std::any_of(start.del.begin(), start.del.end(), [&](FactId d) {
        return std::any_of(end.add.begin(), end.add.end(), [&](FactId f) {
          if (f == d) return false;
          if (facts[f].predicate == facts[d].predicate) return true;
          return permanent_goal[f] == 0 && std::any_of(facts[d].args.begin(), facts[d].args.end(),
                             [&](const std::string& o) {
                               return std::find(facts[f].args.begin(), facts[f].args.end(), o) !=
                                      facts[f].args.end();
                             });
        });
      });
      compressed_[a] = transition && !task_->task().actions[a].contingent && end.del.empty() &&
                       within(end.pre_pos, start.inv_pos) &&
                       within(end.pre_neg, start.inv_neg) &&
                       std::none_of(start.inv_pos.begin(), start.inv_pos.end(),
                                    [&](FactId f) { return (changed[f] & 1) != 0; }) &&
                       std::none_of(start.inv_neg.begin(), start.inv_neg.end(),
                                    [&](FactId f) { return (changed[f] & 2) != 0; });
    }
  }
  const std::optional<Metric>& metric = task_->task().metric;
  metric_mode_ = metric.has_value() && !metric->IsMakespan();
  if (metric_mode_) {
    const double sign = metric->maximize ? -1 : 1;
    metric_bounds_ = std::all_of(metric->fluents.terms.begin(), metric->fluents.terms.end(),
                                 [&](const LinearTerm& t) {
                                   return sign * t.coef > 0 ? !task_->numeric().CanFall(t.fluent)
                                                            : !task_->numeric().CanRise(t.fluent);
                                 });
  }
}

double Search::PlanCost(const uint64_t* words, Time total) const {
  const Task& t = task_->task();
  const double units = static_cast<double>(total) / static_cast<double>(t.resolution);
  if (!metric_mode_) return units;
  std::vector<double> values(task_->num_fluents());
  if (numeric_) NumericOps::Load(words + fact_words_, task_->num_fluents(), values.data());
  return t.metric->Cost(units, values.data());
}

double Search::CostBound(const uint64_t* words, Time makespan) const {
  if (metric_mode_ && !metric_bounds_) return -std::numeric_limits<double>::infinity();
  // The makespan alone: PlanCost is the makespan so far. (total-time) never has a negative weight in the cost (the front end refuses it), the
  // makespan so far only grows, and so do the metric's fluents, weighted, by metric_bounds_.
  const double cost = PlanCost(words, makespan);
  return std::isnan(cost) ? -std::numeric_limits<double>::infinity() : cost;  // an undefined fluent
}

bool Search::CannotImprove(const uint64_t* words, Time makespan, Time seen_makespan) const {
  if (!metric_mode_) return makespan >= makespan_ || makespan >= seen_makespan;
  // The same state (facts and values) reached no earlier than before cannot do better.
  if (makespan >= seen_makespan) return true;
  const double slack = 1e-9 * std::max(1.0, std::fabs(best_cost_));
  return CostBound(words, makespan) >= best_cost_ - slack;
}

uint64_t Search::Hash(const std::vector<uint64_t>& facts, const std::vector<int32_t>& running,
                      int32_t next_til) const {
  uint64_t h = 0x9e3779b97f4a7c15ull ^ static_cast<uint64_t>(next_til);
  auto mix = [&h](uint64_t x) {
    h ^= x + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
    h *= 0xff51afd7ed558ccdull;
  };
  if (identity_words_.empty()) {
    for (size_t i = 0; i < words_; ++i) mix(facts[i]);
  } else {
    for (uint32_t i : identity_words_) mix(facts[i]);
  }
  for (int32_t r : running) mix(static_cast<uint64_t>(r) + 1);
  return h;
}

bool Search::SameState(int32_t node, const std::vector<uint64_t>& facts,
                       const std::vector<int32_t>& running, int32_t next_til) const {
  const Node& n = nodes_[node];
  if (n.next_til != next_til || n.running != running) return false;
  const uint64_t* other = FactsOf(node);
  if (identity_words_.empty()) return std::equal(facts.begin(), facts.begin() + words_, other);
  return std::all_of(identity_words_.begin(), identity_words_.end(),
                     [&](uint32_t i) { return facts[i] == other[i]; });
}

double Search::CounterCost(const uint64_t* words) const { return PlanCost(words, 0); }

bool Search::IsGoal(const std::vector<uint64_t>& facts, const std::vector<int32_t>& running) const {
  if (!running.empty()) return false;
  const Task& t = task_->task();
  if (!AllHold(facts.data(), t.goal_pos, t.goal_neg)) return false;
  if (numeric_) {
    std::vector<double> values(task_->num_fluents());
    NumericOps::Load(facts.data() + fact_words_, task_->num_fluents(), values.data());
    if (!task_->numeric().GoalsHold(values.data())) return false;
  }
  for (int32_t g = 0; g < task_->num_window_goals(); ++g) {
    if (!Has(facts.data(), task_->done_fact(g))) return false;
  }
  return true;
}

bool Search::InvariantsHold(const std::vector<int32_t>& running,
                            const std::vector<uint64_t>& facts, int32_t skip) const {
  const int32_t na = task_->num_actions();
  for (int32_t r : running) {
    if (r == skip) continue;
    const Snap& s = task_->snap(r < na ? Op{OpKind::kStart, r} : Op{OpKind::kGoalStart, r - na});
    if (!AllHold(facts.data(), s.inv_pos, s.inv_neg)) return false;
  }
  return true;
}

bool Search::BeforeNextTil(int32_t next_til) const {
  // The plan ends before the timed literals still to come, and none of them undoes a goal
  // (validators check the goals after every timed literal, PDDL 2.2).
  if (next_til >= task_->num_tils()) return true;
  const Task& t = task_->task();
  if (context_.Makespan() >= t.timed_literals[next_til].time) return false;
  for (int32_t i = next_til; i < task_->num_tils(); ++i) {
    const TimedLiteral& til = t.timed_literals[i];
    const auto& goals = til.positive ? t.goal_neg : t.goal_pos;
    if (std::find(goals.begin(), goals.end(), til.fact) == goals.end()) continue;
    // The last timed literal on this fact decides.
    bool last = true;
    for (int32_t j = i + 1; j < task_->num_tils(); ++j) {
      last &= t.timed_literals[j].fact != til.fact;
    }
    if (last) return false;
  }
  return true;
}

bool Search::NumericStep(Op op, const std::vector<int32_t>& running) {
  if (op.kind != OpKind::kStart && op.kind != OpKind::kEnd) {  // no numbers: values unchanged
    NumericOps::Store(expand_values_.data(), task_->num_fluents(),
                      scratch_facts_.data() + fact_words_);
    return true;
  }
  const NumericOps& n = task_->numeric();
  const bool end = op.kind == OpKind::kEnd;
  if (!n.PreHolds(op.index, end, expand_values_.data())) return false;
  child_values_ = expand_values_;
  if (!n.Apply(op.index, end, expand_values_.data(), child_values_.data())) return false;
  // Over-all conditions on the values after the happening: the new action's own, and those of
  // the actions still running (an end releases its own).
  if (!end && !n.InvariantsHold(op.index, child_values_.data())) return false;
  const int32_t na = task_->num_actions();
  for (int32_t r : running) {
    if (r >= na || (end && r == op.index) || !n.HasInvariants(r)) continue;
    if (!n.InvariantsHold(r, child_values_.data())) return false;
  }
  NumericOps::Store(child_values_.data(), task_->num_fluents(),
                    scratch_facts_.data() + fact_words_);
  return true;
}

absl::Status Search::ApplyPrefix(const std::vector<Op>& prefix) {
  root_facts_.assign(words_, 0);
  for (FactId f : task_->task().init) Set(root_facts_, f);
  if (numeric_) {
    NumericOps::Store(task_->task().fluent_init.data(), task_->num_fluents(),
                      root_facts_.data() + fact_words_);
  }
  const int32_t na = task_->num_actions();
  for (size_t i = 0; i < prefix.size(); ++i) {
    const Op op = prefix[i];
    if (op.index < 0 || task_->OpId(op) >= task_->num_ops() ||
        (op.kind == OpKind::kStart && op.index >= na) ||
        (op.kind == OpKind::kEnd && op.index >= na) ||
        (op.kind == OpKind::kTimedLiteral && op.index >= task_->num_tils())) {
      return absl::InvalidArgumentError(absl::StrCat("prefix happening ", i, ": bad op"));
    }
    const Snap& s = task_->snap(op);
    const int32_t runnable = op.kind == OpKind::kStart || op.kind == OpKind::kEnd
                                 ? op.index
                                 : na + op.index;
    const bool starts = op.kind == OpKind::kStart || op.kind == OpKind::kGoalStart;
    const bool ends = op.kind == OpKind::kEnd || op.kind == OpKind::kGoalEnd;
    const bool running = std::binary_search(root_running_.begin(), root_running_.end(), runnable);
    std::string problem;
    if (op.kind == OpKind::kTimedLiteral && op.index != root_til_) {
      problem = "timed literal out of order";
    } else if ((starts && running) || (ends && !running)) {
      problem = starts ? "starts what is running" : "ends what is not running";
    } else if (!AllHold(root_facts_.data(), s.pre_pos, s.pre_neg)) {
      problem = "a condition does not hold";
    }
    std::vector<int32_t> next_running = root_running_;
    if (problem.empty()) {
      if (starts) next_running = With(next_running, runnable);
      if (ends) next_running = Without(next_running, runnable);
      std::vector<uint64_t> next = root_facts_;
      ApplyEffects(s, next);
      if (numeric_) {
        expand_values_.resize(task_->num_fluents());
        NumericOps::Load(root_facts_.data() + fact_words_, task_->num_fluents(),
                         expand_values_.data());
        scratch_facts_ = next;
        if (!NumericStep(op, root_running_)) problem = "a numeric condition does not hold";
        next = scratch_facts_;
      }
      if (!problem.empty()) {
        // reported below
      } else if (!AllHold(next.data(), s.inv_pos, s.inv_neg) ||
                 !InvariantsHold(next_running, next, -1)) {
        problem = "an invariant is broken";
      } else if (!context_.Apply(op)) {
        problem = "its timing is inconsistent";
      }
      root_facts_ = std::move(next);
    }
    if (!problem.empty()) {
      return absl::InvalidArgumentError(
          absl::StrCat("prefix happening ", i, " (", task_->OpName(op), "): ", problem));
    }
    root_running_ = std::move(next_running);
    if (op.kind == OpKind::kTimedLiteral) ++root_til_;
  }
  prefix_size_ = static_cast<int32_t>(prefix.size());
  return absl::OkStatus();
}

void Search::Initialize() {
  initialized_ = true;
  const std::vector<uint64_t> facts = root_facts_;
  RelaxedPlanner::Result r = relaxed_.Evaluate(facts, root_running_, root_til_, &context_);
  ++stats_.evaluated;
  // Which numeric goal blocks, when one does (the relaxed plan only says that one does).
  std::string numeric_why;
  if (numeric_) {
    std::vector<double> values(task_->num_fluents());
    NumericOps::Load(facts.data() + fact_words_, task_->num_fluents(), values.data());
    if (task_->numeric().GoalCanNeverHold(values.data(), &numeric_why)) {
      status_ = SearchStatus::kUnsolvable;
      reason_ = absl::StrCat(numeric_why, " (from the ",
                             prefix_size_ > 0 ? "end of the plan" : "initial state", ")");
      return;
    }
  }
  if (r.h == kDeadEnd) {
    status_ = SearchStatus::kUnsolvable;
    if (r.unreachable >= 0) {
      reason_ = absl::StrCat("goal ", FactToString(task_->task().facts[r.unreachable]),
                             " is not reachable from the ",
                             prefix_size_ > 0 ? "end of the plan" : "initial state");
      // Which fluent blocks it, when a numeric condition is on the way.
      if (numeric_) {
        if (std::string why = relaxed_.NumericBlock(r.unreachable); !why.empty()) {
          absl::StrAppend(&reason_, ": ", why);
        }
      }
    } else {
      reason_ = absl::StrCat("a goal is not reachable from the ",
                             prefix_size_ > 0 ? "end of the plan" : "initial state");
    }
    return;
  }
  FactId late = -1;
  if (use_timed_ &&
      !timed_.Reachable(facts.data(), root_running_, root_til_, context_, &late)) {
    status_ = SearchStatus::kUnsolvable;
    const std::string what =
        late < 0 ? "a running action cannot end in time"
        : late < task_->num_task_facts()
            ? absl::StrCat("goal ", FactToString(task_->task().facts[late]),
                           " cannot be reached before its deadline")
            : absl::StrCat("goal ", task_->window_goals()[late - task_->num_task_facts()].name,
                           " cannot be reached inside its window");
    reason_ = absl::StrCat(what, " from the ", prefix_size_ > 0 ? "end of the plan" : "initial state",
                           " (even ignoring deletes)");
    return;
  }
  stats_.initial_h = stats_.best_h = r.h;
  const uint64_t root_hash = Hash(facts, root_running_, root_til_);
  Node root{-1, Op{}, 0, r.h, root_til_, context_.Makespan(), root_hash,
            /*evaluated=*/true, root_running_, {}};
  for (Op op : r.helpful) root.helpful.push_back(task_->OpId(op));
  nodes_.push_back(std::move(root));
  pool_.insert(pool_.end(), facts.begin(), facts.end());
  expanded_.push_back(0);
  seen_[root_hash].push_back(0);
  if (IsGoal(facts, root_running_) && BeforeNextTil(root_til_)) {
    status_ = SearchStatus::kSolved;
    makespan_ = context_.Makespan();
    best_cost_ = PlanCost(facts.data(), makespan_);
    return;
  }
  Push(r.h, 0, 0, /*preferred=*/false, stn::kInfinity, r.h_plain);
}

void Search::Push(int32_t h, Time makespan, int32_t node, bool preferred, Time slack,
                  int32_t h_plain) {
  if (alternate_numeric_ && h_plain >= 0) {
    const QueueEntry e{h_plain, makespan, node, node, slack};
    plain_regular_.push(e);
    if (preferred) plain_preferred_.push(e);
  }
  const int orders = alternate_ties_ ? 2 : 1;
  for (int order = 0; order < orders; ++order) {
    const QueueEntry e{h, makespan, node, order == 1 ? -node : node, slack};
    regular_[order].push(e);
    if (preferred) preferred_[order].push(e);
  }
}

double Search::CostKey(const uint64_t* words, Time makespan, int32_t h) const {
  return CostBound(words, makespan) + cost_per_step_ * h;
}

void Search::StartCostOrder() {
  cost_order_ = true;
  // What the best plan so far paid per happening, the price of each happening the estimate
  // says is still to come.
  cost_per_step_ = std::max(0.0, best_cost_ - CostBound(root_facts_.data(), 0)) /
                   static_cast<double>(std::max<size_t>(1, solution_.size()));
  for (Queue copy = regular_[0]; !copy.empty(); copy.pop()) {
    const int32_t node = copy.top().node;
    if (!expanded_[node]) {
      cost_queue_.push(CostEntry{CostKey(FactsOf(node), nodes_[node].makespan, nodes_[node].h), nodes_[node].h, node});
    }
  }
}

bool Search::StartMakespanOrder() {
  // Only where the heuristic's order improved the first plan at all: elsewhere (the AUV
  // missions, whose first plan the budget never improves) the search ends as before.
  if (!options_.makespan_order || options_.improve_expansions >= 0 || metric_mode_ ||
      cost_order_ || stats_.solutions < 2) {
    return false;
  }
  StartCostOrder();
  improve_limit_ = stats_.expanded + improve_window_;
  return true;
}

int32_t Search::PopCheapest() {
  while (!cost_queue_.empty()) {
    const int32_t top = cost_queue_.top().node;
    cost_queue_.pop();
    if (expanded_[top] || CannotImprove(FactsOf(top), nodes_[top].makespan, stn::kInfinity)) continue;
    return top;
  }
  return -1;
}

void Search::StartAlternatingTies() {
  alternate_ties_ = true;
  stats_.alternated_at = std::max<int64_t>(1, stats_.expanded);
  for (auto [from, to] : {std::pair{&regular_[0], &regular_[1]},
                          std::pair{&preferred_[0], &preferred_[1]}}) {
    Queue copy = *from;
    for (; !copy.empty(); copy.pop()) {
      QueueEntry e = copy.top();
      if (expanded_[e.node]) continue;
      e.tie = -e.node;
      to->push(e);
    }
  }
}

SearchStatus Search::Run() {
  while (Step(1 << 20) == SearchStatus::kRunning) {
  }
  return status_;
}

SearchStatus Search::Step(int64_t expansions) {
  if (status_ != SearchStatus::kRunning) return status_;
  const auto begin = std::chrono::steady_clock::now();
  step_begin_ = begin;
  auto elapsed = [&] {
    return stats_.seconds +
           std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  };
  deadline_ = options_.deadline;
  if (options_.time_limit_seconds >= 0) {
    deadline_ = std::min(deadline_, begin + std::chrono::duration_cast<
                                                std::chrono::steady_clock::duration>(
                                                std::chrono::duration<double>(std::max(
                                                    0.0, options_.time_limit_seconds -
                                                             stats_.seconds))));
  }
  has_deadline_ = deadline_ != std::chrono::steady_clock::time_point::max();
  if (!initialized_) Initialize();
  // Stopping with a plan in hand (while improving it) is success.
  auto stop = [&](SearchStatus status, std::string reason) {
    status_ = has_solution_ ? SearchStatus::kSolved : status;
    reason_ = has_solution_ ? "" : std::move(reason);
  };
  for (int64_t i = 0; i < expansions && status_ == SearchStatus::kRunning; ++i) {
    if (options_.cancel != nullptr && options_.cancel->load(std::memory_order_relaxed)) {
      stop(SearchStatus::kCancelled, "cancelled");
      break;
    }
    if (has_solution_ && stats_.expanded >= improve_limit_ && !StartMakespanOrder()) {
      status_ = SearchStatus::kSolved;
      break;
    }
    if (options_.max_expansions >= 0 && stats_.expanded >= options_.max_expansions) {
      stop(SearchStatus::kBudgetExhausted,
           absl::StrCat("expansion budget of ", options_.max_expansions, " used up"));
      break;
    }
    if (has_deadline_ && (i & 15) == 0 && std::chrono::steady_clock::now() > deadline_) {
      stop(SearchStatus::kBudgetExhausted,
           absl::StrCat("time limit of ", options_.time_limit_seconds, " s reached"));
      break;
    }
    // Preferred (helpful-action) successors first while they make progress, else alternate.
    // Ties break newest first; once alternate_ties_after expansions in a row found no state
    // closer to the goal (a plateau) and no plan, every fourth expansion for the rest of the
    // search breaks them oldest first: on some tasks only one of the two
    // finds a plan soon (newest first dives through plateaus where a resource wasted is a
    // dead end the relaxation cannot see, as in kilnworks; oldest first does not wander down
    // a plateau collecting happenings that do nothing, as in latch, skywatch and fleet, whose
    // first plans newest first were several times too long). One in four, not one in two:
    // latch p04 needs newest first's 58,000 expansions and lost its 30 s at one in two,
    // while skywatch p16 plans in 8,411 at one in four. Not at once, nor while it falls, nor on a
    // plateau shorter than twice the initial estimate (a vehicle travelling away from home
    // on a long mission): small tasks and the AUV missions keep the plans and speed they
    // had (alternating there costs ~10%: SwitchTo jumps between the queues' distant paths).
    if (!alternate_ties_ && !has_solution_ && options_.alternate_ties_after >= 0 &&
        stats_.expanded - best_h_expanded_ >=
            std::max<int64_t>(options_.alternate_ties_after, 2 * int64_t{stats_.initial_h})) {
      StartAlternatingTies();
    }
    // Improving under a metric with cost bounds, or the makespan once the heuristic's order
    // has had its budget (StartMakespanOrder): every other expansion is the open state with
    // the least cost so far (see StartCostOrder).
    const int32_t cheapest = cost_order_ && (cost_turn_++ & 1) == 0 ? PopCheapest() : -1;
    Queue* q = nullptr;
    // The next open node of a pair of queues: preferred while boosted, else alternating;
    // expanded nodes and, while improving, nodes that cannot improve are dropped on the way.
    auto pick = [&](Queue& preferred, Queue& regular, bool spend_boost) {
      while (q == nullptr) {
        if (preferred.empty() && regular.empty()) break;
        const bool use_pref = !preferred.empty() && (boost_ > 0 || (turn_++ & 1) == 0 ||
                                                     regular.empty());
        Queue* candidate = use_pref ? &preferred : &regular;
        const int32_t top = candidate->top().node;
        if (expanded_[top] || (has_solution_ && CannotImprove(FactsOf(top), nodes_[top].makespan,
                                                              stn::kInfinity))) {
          candidate->pop();
          continue;
        }
        q = candidate;
        if (spend_boost && use_pref && boost_ > 0) --boost_;
      }
    };
    // Numeric tasks: the plain queues while their estimate keeps falling (within
    // kPlainStall expansions), then one expansion in four (see plain_regular_).
    constexpr int64_t kPlainStall = 300;
    const bool plain_phase = stats_.expanded - best_plain_expanded_ < kPlainStall;
    if (alternate_numeric_ && cheapest < 0 && !has_solution_ &&
        (plain_phase || (plain_turn_++ & 3) == 3)) {
      pick(plain_preferred_, plain_regular_, /*spend_boost=*/false);
    }
    for (int attempt = 0; attempt < 2 && q == nullptr && cheapest < 0; ++attempt) {
      const int64_t every = std::max<int64_t>(1, options_.oldest_ties_every);
      const bool oldest = alternate_ties_ && tie_turn_ % every == every - 1;
      const int order = static_cast<int>(oldest != (attempt == 1));
      pick(preferred_[order], regular_[order], /*spend_boost=*/true);
    }
    ++tie_turn_;
    if (q == nullptr && cheapest < 0) {
      if (merge_duplicates_ && (stats_.duplicates > 0 || compresses()) && !has_solution_) {
        // Some states were dropped as duplicates whatever their timing, or some actions were
        // only tried with their end at once after their start: not a proof yet.
        StartCompleteSearch();
        continue;
      }
      stop(SearchStatus::kUnsolvable,
           merge_duplicates_
               ? "search space exhausted: no plan meets the goals and deadlines"
               : "search space exhausted: no sequence of happenings meets the goals and "
                 "deadlines (searched again without merging states that differ only in timing)");
      break;
    }
    if (!merge_duplicates_ && stats_.expanded >= complete_limit_) {
      stop(SearchStatus::kBudgetExhausted,
           absl::StrCat("no plan found, but no proof either: the search space was exhausted with "
                        "states merged regardless of their timing, and the complete search "
                        "without merging used up its ", stats_.complete_expanded,
                        " expansions"));
      break;
    }
    const int32_t node = cheapest >= 0 ? cheapest : q->top().node;
    if (cheapest < 0) q->pop();
    expanded_[node] = 1;
    ++stats_.expanded;
    if (!merge_duplicates_) ++stats_.complete_expanded;
    SwitchTo(node);
    if (!nodes_[node].evaluated && !EvaluateDeferred(node)) continue;
    Expand(node);
    if (cancelled_) {
      stop(SearchStatus::kCancelled, "cancelled");
    } else if (out_of_time_) {
      stop(SearchStatus::kBudgetExhausted,
           absl::StrCat("time limit of ", options_.time_limit_seconds, " s reached"));
    }
  }
  stats_.seconds = elapsed();
  return status_;
}

bool Search::EvaluateDeferred(int32_t node) {
  Node& n = nodes_[node];
  n.evaluated = true;
  const std::vector<uint64_t> facts(FactsOf(node), FactsOf(node) + words_);
  RelaxedPlanner::Result r = relaxed_.Evaluate(facts, n.running, n.next_til, &context_);
  ++stats_.evaluated;
  if (r.h == kDeadEnd) {
    ++stats_.dead_ends;
    return false;
  }
  n.h = r.h;
  for (Op h : r.helpful) n.helpful.push_back(task_->OpId(h));
  if (r.h < stats_.best_h) {
    stats_.best_h = r.h;
    best_h_expanded_ = stats_.expanded;
    boost_ += 1000;
  }
  return true;
}

bool Search::ShouldStop() {
  if (out_of_time_ || cancelled_) return true;
  // Every 4th successor: a clock read is cheap next to an evaluation, but not free on a task
  // whose evaluations take microseconds.
  if ((++stop_checks_ & 3) != 0) return false;
  if (options_.cancel != nullptr && options_.cancel->load(std::memory_order_relaxed)) {
    cancelled_ = true;
  } else if (has_deadline_ && std::chrono::steady_clock::now() > deadline_) {
    out_of_time_ = true;
  }
  return out_of_time_ || cancelled_;
}

bool Search::RevisitsAncestor(int32_t parent, const std::vector<uint64_t>& facts,
                              const std::vector<int32_t>& running, int32_t next_til,
                              uint64_t hash) const {
  int32_t latest_start = -1;
  for (int32_t r : running) latest_start = std::max(latest_start, context_.StartOf(r));
  for (int32_t a = parent; a >= 0; a = nodes_[a].parent) {
    // The happening that led to node a (the root: the prefix's last).
    const int32_t index = prefix_size_ + nodes_[a].depth - 1;
    if (index < latest_start) break;
    if (nodes_[a].hash == hash && SameState(a, facts, running, next_til)) return true;
  }
  return false;
}

// Why the complete search may still drop a state that revisits an ancestor's (same facts,
// running items and next timed literal, every running item started at or before the
// ancestor): for any continuation C, the path ancestor + C is a relaxation of the path
// ancestor + cycle + C. C's durations hang on the same starts, timed literals and windows are
// fixed, and every ordering C gets after the ancestor's happenings is implied in the longer
// path through the cycle's happenings that touched the same facts (PathContext's groups).
// So if the longer path leads to a plan, the shorter one does too, and nothing is lost.
// Without this, repeating a happening that changes nothing would make every space infinite.
void Search::StartCompleteSearch() {
  merge_duplicates_ = false;
  while (!path_.empty()) {
    context_.Undo();
    path_.pop_back();
  }
  nodes_.clear();
  pool_.clear();
  expanded_.clear();
  seen_.clear();
  for (int order = 0; order < 2; ++order) {
    preferred_[order] = Queue();
    regular_[order] = Queue();
  }
  plain_preferred_ = Queue();
  plain_regular_ = Queue();
  best_plain_h_ = INT32_MAX;
  best_plain_expanded_ = stats_.expanded;
  boost_ = 0;
  turn_ = 0;
  tie_turn_ = 0;
  const int64_t budget = options_.complete_expansions >= 0
                             ? options_.complete_expansions
                             : std::max<int64_t>(100000, 4 * stats_.expanded);
  complete_limit_ = stats_.expanded + budget;
  Initialize();
}

void Search::SwitchTo(int32_t node) {
  const int32_t current = path_.empty() ? 0 : path_.back();
  if (current == node) return;
  if (nodes_[node].parent == current) {
    ApplyToContext(nodes_[node].op, nodes_[node].compressed);
    path_.push_back(node);
    if (nodes_[node].compressed) path_.push_back(node);
    return;
  }
  std::vector<int32_t> chain;
  for (int32_t n = node; n != 0; n = nodes_[n].parent) {
    chain.push_back(n);
    if (nodes_[n].compressed) chain.push_back(n);  // one entry per happening, as path_
  }
  std::reverse(chain.begin(), chain.end());
  size_t common = 0;
  while (common < chain.size() && common < path_.size() && chain[common] == path_[common]) {
    ++common;
  }
  while (path_.size() > common) {
    context_.Undo();
    path_.pop_back();
  }
  for (size_t i = common; i < chain.size(); ++i) {
    // These succeeded when the node was generated; the context is deterministic.
    const Node& n = nodes_[chain[i]];
    if (n.compressed && i > 0 && chain[i - 1] == chain[i]) {
      context_.Apply(Op{OpKind::kEnd, n.op.index});
    } else {
      context_.Apply(n.op);
    }
    path_.push_back(chain[i]);
  }
}

bool Search::ApplyToContext(Op op, bool compressed) {
  if (!context_.Apply(op)) return false;
  if (compressed && !context_.Apply(Op{OpKind::kEnd, op.index})) {
    context_.Undo();
    return false;
  }
  return true;
}

bool Search::GoalOrderOn() {
  const int64_t after = options_.goal_order_after_dead_ends;
  if (!goal_order_built_ && options_.goal_order && stats_.dead_ends >= after &&
      (after <= 0 || 10 * stats_.dead_ends >= stats_.evaluated)) {
    goal_order_built_ = true;
    goal_order_ = std::make_unique<GoalOrder>(*task_);
    if (!goal_order_->enabled()) goal_order_.reset();
  }
  return goal_order_ != nullptr;
}

void Search::UndoFromContext(bool compressed) {
  context_.Undo();
  if (compressed) context_.Undo();
}

void Search::TrySuccessor(int32_t parent, Op op, std::vector<int32_t> running, int32_t next_til,
                          bool preferred, bool compressed) {
  ++stats_.generated;
  const uint64_t hash = Hash(scratch_facts_, running, next_til);
  // The best makespan this state was reached with before (a duplicate is dropped, unless,
  // while improving a plan, it is reached earlier than before).
  Time seen_makespan = stn::kInfinity;
  auto it = merge_duplicates_ ? seen_.find(hash) : seen_.end();
  // With counters, improving under a metric: only a state reached at no greater cost so far
  // (the same identity, so the same future) counts as seen before.
  const bool by_cost = has_solution_ && metric_mode_ && !identity_words_.empty();
  const double counter_cost = by_cost ? CounterCost(scratch_facts_.data()) : 0;
  const double cost_slack = 1e-9 * std::max(1.0, std::fabs(counter_cost));
  int32_t seen_h = kDeadEnd;
  if (it != seen_.end()) {
    for (int32_t other : it->second) {
      if (SameState(other, scratch_facts_, running, next_til)) {
        if (by_cost && CounterCost(FactsOf(other)) > counter_cost + cost_slack) continue;
        seen_makespan = std::min(seen_makespan, nodes_[other].makespan);
        seen_h = std::min(seen_h, nodes_[other].h);
        if (!has_solution_) break;
      }
    }
  }
  // Where the estimate reads the path's times (RelaxedPlanner's running windows), it comes
  // after the successor's happening is applied, and a state seen before is kept when its
  // estimate is lower than then: the same facts and running actions, but an envelope started
  // later, so with more of its window left (a kiln fired again, where before it was about to
  // cool). Dropped as a duplicate, the fresh firing was lost with it.
  const bool timed_estimate = !deferred_ && relaxed_.uses_running_windows();
  const bool recheck = timed_estimate && seen_makespan < stn::kInfinity && !has_solution_;
  if (seen_makespan < stn::kInfinity && !has_solution_ && !recheck) {
    ++stats_.duplicates;
    return;
  }
  if (ShouldStop()) return;
  // The heuristic first: a dead end (often a timed literal that closes the mission) is dropped
  // before its orderings are computed.
  RelaxedPlanner::Result r;
  if (deferred_) {
    r.h = nodes_[parent].h;  // its own estimate when it is expanded
  } else if (!timed_estimate) {
    r = relaxed_.Evaluate(scratch_facts_, running, next_til);
    ++stats_.evaluated;
  }
  if (r.h == kDeadEnd && !timed_estimate) {
    ++stats_.dead_ends;
    return;
  }
  if (GoalOrderOn() && goal_order_->Trapped(scratch_facts_.data(), running)) {
    ++stats_.dead_ends;
    ++stats_.trapped;
    return;
  }
  if (!ApplyToContext(op, compressed)) {
    ++stats_.temporally_inconsistent;
    return;
  }
  if (timed_estimate) {
    r = relaxed_.Evaluate(scratch_facts_, running, next_til, &context_);
    ++stats_.evaluated;
    if (r.h == kDeadEnd) {
      ++stats_.dead_ends;
      UndoFromContext(compressed);
      return;
    }
    if (recheck && r.h >= seen_h) {
      ++stats_.duplicates;
      UndoFromContext(compressed);
      return;
    }
  }
  Time slack = stn::kInfinity;
  if (use_timed_ &&
      !timed_.Reachable(scratch_facts_.data(), running, next_til, context_, nullptr, &slack,
                        timed_helpful_on_ ? &timed_helpful_ : nullptr)) {
    ++stats_.dead_ends;
    ++stats_.too_late;
    UndoFromContext(compressed);
    return;
  }
  if (!merge_duplicates_ && RevisitsAncestor(parent, scratch_facts_, running, next_til, hash)) {
    ++stats_.duplicates;
    UndoFromContext(compressed);
    return;
  }
  // A lower bound of the makespan of every plan through this node: bounds only grow.
  const Time makespan =
      std::max(nodes_[parent].makespan, context_.EarliestTime(context_.size() - 1));
  if (has_solution_ && CannotImprove(scratch_facts_.data(), makespan, seen_makespan)) {
    ++stats_.duplicates;
    UndoFromContext(compressed);
    return;
  }
  const int32_t id = static_cast<int32_t>(nodes_.size());
  if (IsGoal(scratch_facts_, running) && BeforeNextTil(next_til)) {
    const Time total = context_.Makespan();
    const double cost = PlanCost(scratch_facts_.data(), total);
    const bool better = metric_mode_ ? cost < best_cost_ - 1e-9 * std::max(1.0, std::fabs(best_cost_))
                                     : total < makespan_;
    if (!has_solution_ || better) {
      solution_.clear();
      for (int32_t h = prefix_size_; h < context_.size(); ++h) solution_.push_back(context_.op(h));
      makespan_ = total;
      best_cost_ = cost;
      ++stats_.solutions;
      if (!has_solution_) {
        has_solution_ = true;
        stats_.first_solution_expanded = stats_.expanded;
        stats_.first_solution_seconds =
            stats_.seconds + std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                                           step_begin_).count();
        const int64_t extra = options_.improve_expansions >= 0
                                  ? options_.improve_expansions
                                  : std::max<int64_t>(1000, stats_.expanded);
        improve_limit_ = stats_.expanded + extra;
        improve_window_ = extra;
        if (extra == 0) status_ = SearchStatus::kSolved;
        if (extra > 0 && metric_bounds_) StartCostOrder();
      }
    }
    UndoFromContext(compressed);
    return;
  }
  if (merge_duplicates_) seen_[hash].push_back(id);
  Node child{parent, op, nodes_[parent].depth + (compressed ? 2 : 1), r.h, next_til, makespan,
             hash, /*evaluated=*/!deferred_, std::move(running), {}, compressed};
  nodes_.push_back(std::move(child));
  pool_.insert(pool_.end(), scratch_facts_.begin(), scratch_facts_.begin() + words_);
  expanded_.push_back(0);
  UndoFromContext(compressed);
  if (timed_helpful_on_) {
    nodes_[id].helpful = timed_helpful_;
  } else {
    for (Op h : r.helpful) nodes_[id].helpful.push_back(task_->OpId(h));
  }
  if (r.h < stats_.best_h) {
    stats_.best_h = r.h;
    best_h_expanded_ = stats_.expanded;
    boost_ += 1000;
  }
  if (!deferred_ && r.h_plain < best_plain_h_) {
    best_plain_h_ = r.h_plain;
    best_plain_expanded_ = stats_.expanded;
  }
  Push(r.h, makespan, id, preferred, slack, deferred_ ? -1 : r.h_plain);
  if (cost_order_) cost_queue_.push(CostEntry{CostKey(FactsOf(id), makespan, r.h), r.h, id});
}

void Search::Expand(int32_t node) {
  const int32_t na = task_->num_actions();
  // Copy what we need: nodes_ grows while successors are added.
  const std::vector<int32_t> running = nodes_[node].running;
  const std::vector<int32_t> helpful = nodes_[node].helpful;
  const int32_t next_til = nodes_[node].next_til;
  const std::vector<uint64_t> facts(FactsOf(node), FactsOf(node) + words_);
  if (numeric_) {
    expand_values_.resize(task_->num_fluents());
    NumericOps::Load(facts.data() + fact_words_, task_->num_fluents(),
                     expand_values_.data());
  }
  // Timed literals happen in order: the next one is helpful when any later one is.
  const int32_t first_til = task_->OpId(Op{OpKind::kTimedLiteral, 0});
  const bool til_helpful = std::any_of(helpful.begin(), helpful.end(), [&](int32_t id) {
    return id >= first_til + next_til && id < first_til + task_->num_tils();
  });
  auto is_helpful = [&](Op op) {
    if (op.kind == OpKind::kTimedLiteral) return til_helpful;
    return std::binary_search(helpful.begin(), helpful.end(), task_->OpId(op));
  };
  // `op` starts (`adds`) or ends (`removes`) a running item, or neither (-1). The tests that
  // need no child state come first: most candidate starts fail their own over-all condition
  // (a truck's drive with each driver not in it), and building their facts and running set
  // before testing cost more than the rest of an expansion.
  auto try_op = [&](Op op, int32_t adds, int32_t removes, int32_t child_til,
                    bool compress = false) {
    if (status_ != SearchStatus::kRunning || out_of_time_ || cancelled_) return;
    if (op.kind != OpKind::kStart) {  // a start's were tested when it was marked
      const Snap& s = task_->snap(op);
      if (!AllHold(facts.data(), s.pre_pos, s.pre_neg)) return;
      if (!AllHoldAfter(facts.data(), s, s.inv_pos, s.inv_neg)) return;
    }
    const Snap& s = task_->snap(op);
    // The running items' invariants (an added item's are the op's own, tested above).
    for (int32_t r : running) {
      if (r == removes) continue;
      const Snap& rs = task_->snap(r < na ? Op{OpKind::kStart, r} : Op{OpKind::kGoalStart, r - na});
      if (!AllHoldAfter(facts.data(), s, rs.inv_pos, rs.inv_neg)) return;
    }
    scratch_facts_ = facts;
    ApplyEffects(s, scratch_facts_);
    if (numeric_ && !NumericStep(op, running)) return;
    if (compress) {
      // The end at once: its conditions on the state the start leaves, and the running
      // items' invariants after it (it deletes nothing: only negative ones can break).
      const Snap& e = task_->snap(Op{OpKind::kEnd, op.index});
      if (!AllHold(scratch_facts_.data(), e.pre_pos, e.pre_neg)) return;
      ApplyEffects(e, scratch_facts_);
      if (!InvariantsHold(running, scratch_facts_, -1)) return;
      TrySuccessor(node, op, running, child_til, is_helpful(op), /*compressed=*/true);
      return;
    }
    std::vector<int32_t> child_running = adds >= 0      ? With(running, adds)
                                         : removes >= 0 ? Without(running, removes)
                                                        : running;
    TrySuccessor(node, op, std::move(child_running), child_til, is_helpful(op));
  };
  // Ends of running actions and goal steps.
  for (int32_t r : running) {
    const Op op = r < na ? Op{OpKind::kEnd, r} : Op{OpKind::kGoalEnd, r - na};
    try_op(op, -1, r, next_til);
  }
  // The next timed literal.
  if (next_til < task_->num_tils()) {
    try_op(Op{OpKind::kTimedLiteral, next_til}, -1, -1, next_til + 1);
  }
  // Goal steps not yet done.
  for (int32_t g = 0; g < task_->num_window_goals(); ++g) {
    if (Has(facts.data(), task_->done_fact(g))) continue;
    if (std::binary_search(running.begin(), running.end(), na + g)) continue;
    try_op(Op{OpKind::kGoalStart, g}, na + g, -1, next_til);
  }
  // Starts of actions, found through their first positive start condition, whose own
  // conditions hold (tested list by list, on contiguous records), tried in increasing action
  // id: marked in a bitset and read back in order.
  candidate_bits_.assign((static_cast<size_t>(na) + 63) / 64, 0);
  auto mark = [&](ActionId a) { candidate_bits_[a >> 6] |= uint64_t{1} << (a & 63); };
  task_->ForEachStartThatHolds(-1, facts.data(), mark);
  for (size_t w = 0; w < fact_words_; ++w) {
    for (uint64_t bits = facts[w]; bits != 0; bits &= bits - 1) {
      const FactId f = static_cast<FactId>(w * 64 + __builtin_ctzll(bits));
      if (f >= task_->num_facts()) break;
      task_->ForEachStartThatHolds(f, facts.data(), mark);
    }
  }
  for (size_t w = 0; w < candidate_bits_.size(); ++w) {
    for (uint64_t bits = candidate_bits_[w]; bits != 0; bits &= bits - 1) {
      const ActionId a = static_cast<ActionId>(w * 64 + __builtin_ctzll(bits));
      if (std::binary_search(running.begin(), running.end(), a)) continue;
      const bool compress = merge_duplicates_ && !compressed_.empty() && compressed_[a];
      try_op(Op{OpKind::kStart, a}, a, -1, next_til, compress);
    }
  }
}

}  // namespace sextant::planner::pop
