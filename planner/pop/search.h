#ifndef SEXTANT_PLANNER_POP_SEARCH_H_
#define SEXTANT_PLANNER_POP_SEARCH_H_

// Forward-chaining temporal search over snap actions, in the manner of POPF: a state is the facts
// that hold, the actions (and goal steps) running, and the timed literals still to come; a
// successor starts an action, ends a running one, lets the next timed literal happen, or opens or
// closes a goal step. The happenings of a path are kept in a PathContext (an STN of their
// orderings, durations, timed-literal times and goal windows); a successor whose STN is
// inconsistent is pruned, so deadlines cut the search. Greedy best-first on the temporal relaxed
// plan heuristic, helpful actions in a preferred queue, duplicate states dropped.
//
// Bounded, cancellable and resumable: Step(n) expands at most n states and returns; the caller
// may interleave other work and call Step again. Deterministic: ties break on generation order.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <queue>
#include <string>
#include <unordered_map>
#include <vector>

#include "absl/status/statusor.h"
#include "planner/pop/compiled_task.h"
#include "planner/pop/goal_order.h"
#include "planner/pop/path_context.h"
#include "planner/pop/relaxed_plan.h"
#include "planner/pop/timed_reach.h"

namespace sextant::planner::pop {

enum class SearchStatus {
  kRunning,          // call Step again
  kSolved,           // solution() holds the happenings
  kUnsolvable,       // proven: a goal is unreachable even relaxed, or the complete search
                     // space is exhausted (see Search)
  kBudgetExhausted,  // node or time budget used up
  kCancelled,        // the cancellation token was set
};

std::string SearchStatusName(SearchStatus status);

struct SearchOptions {
  int64_t max_expansions = -1;      // < 0: unbounded
  double time_limit_seconds = -1;   // < 0: unbounded; counted from the first Step
  // An absolute deadline as well (the earlier of the two stops the search): lets a caller
  // count the time spent before the search (parsing, grounding, compiling) in its limit.
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
  const std::atomic<bool>* cancel = nullptr;  // set to true to stop at the next check
  // After the first plan, keep searching this many more expansions for one that finishes
  // earlier (pruning by makespan). < 0: as many as the first plan took, at least 1000; 0: stop
  // at the first plan. Any budget or cancellation then ends the search with the best plan.
  int64_t improve_expansions = -1;
  // Duplicate detection ignores timing: a state reached again later than before... or earlier,
  // with more room before a deadline, is dropped, so exhausting the search then proves
  // nothing. When that happens the search starts over without merging states (complete for
  // the happening sequences it considers) for at most this many more expansions; if that ends
  // too, the outcome is proven kUnsolvable, else kBudgetExhausted. < 0: max(100000, 4 x the
  // expansions before).
  int64_t complete_expansions = -1;
  // On tasks with at least this many ground actions, successors are evaluated when they are
  // expanded, not when they are generated (deferred evaluation, as Fast Downward's lazy
  // search): they enter the queues with their parent's estimate. One relaxed exploration of
  // a large task costs milliseconds and an expansion generates hundreds of successors, so
  // evaluating them all made such tasks expand a state every few seconds. < 0: never.
  int64_t deferred_evaluation_actions = 40000;
  // Deadline-aware reachability (timed_reach.h) on every successor, on tasks where timed
  // literals open windows that some action needs: prunes states from which a goal can no
  // longer be reached in time, and breaks ties by the least slack to a deadline. Sound; off
  // only to measure what it buys, or to test what the search does without it.
  bool timed_reachability = true;
  // Within it, the token groups' bounds (token_groups.h: a truck is at one place at a time
  // and drives between places no faster than its roads allow). Sound; off only to measure
  // what they buy.
  bool token_bounds = true;
  // Actions whose end deletes nothing and needs nothing beyond their over-all conditions (a
  // move, a pick, a drop) are started and ended in one successor by the merging search (see
  // Search::Search); the complete search without merging tries their starts alone, so
  // "unsolvable" stays a proof. Off to measure what it buys, and in Solve's plain search
  // that improves a compressed search's first plan (planner.cc).
  bool compress_actions = true;
  // Ties in the queues break newest first (depth first across plateaus); once this many
  // expansions in a row (at least twice the initial estimate) find no state with a better
  // estimate than before, and no plan, every fourth expansion comes from queues whose ties
  // break oldest first (see Search::Step). < 0: never.
  int64_t alternate_ties_after = 1000;
  // Once alternating, one expansion in this many breaks ties oldest first (1: all of them;
  // with alternate_ties_after 0, from the first plateau on: Solve's second search).
  int64_t oldest_ties_every = 4;
  // Prunes states from which the goals nothing deletes cannot all be reached in any order
  // (goal_order.h: a painted tile is never walked on again). Sound; off only to measure what
  // it buys.
  bool goal_order = true;
  // It is built once the relaxed plan has found this many dead ends, a tenth of its
  // evaluations or more (where dead ends abound: its mutexes cost a quarter of the search on
  // the AUV's 1000-waypoint chain); 0: from the first successor on.
  int64_t goal_order_after_dead_ends = 50;
  // With the default improvement budget (improve_expansions < 0) and the makespan as the
  // measure: once that budget is spent, if it found a plan better than the first, the search
  // goes on for as many expansions again, every other one the open state of least makespan so
  // far plus its estimate at the best plan's time per happening (StartCostOrder). The
  // heuristic's order alone stays near the first plan (doorway p02 30.005, fleet p03 52.001;
  // with this phase 23.004, 28.002). Off to measure what it buys.
  bool makespan_order = true;
};

struct SearchStats {
  int64_t expanded = 0;
  int64_t generated = 0;
  int64_t evaluated = 0;
  int64_t duplicates = 0;
  int64_t temporally_inconsistent = 0;
  int64_t dead_ends = 0;
  // Of the dead ends: states from which a goal can no longer be reached before its deadline
  // (timed_reach.h), found although the relaxed plan still reached every goal.
  int64_t too_late = 0;
  // Of the dead ends: states whose remaining goals no order reaches (goal_order.h), found
  // although the relaxed plan still reached every goal.
  int64_t trapped = 0;
  int64_t solutions = 0;  // plans found (each better than the one before)
  int64_t first_solution_expanded = 0;  // expansions when the first plan was found
  // Expansions of the complete search without duplicate merging (0: not needed).
  int64_t complete_expanded = 0;
  double first_solution_seconds = 0;
  // Expansions when ties started alternating with oldest first (0: they never did).
  int64_t alternated_at = 0;
  // Expansions of Solve's second search, ties oldest first (planner.cc; 0: not run).
  int64_t second_search_expanded = 0;
  int32_t initial_h = 0;
  int32_t best_h = 0;
  double seconds = 0;
};

class Search {
 public:
  // `prefix`: happenings already in the plan (in an order that executes), searched on from
  // the state they leave; new happenings are ordered after the prefix happenings they
  // interfere with. INVALID_ARGUMENT when the prefix does not execute.
  static absl::StatusOr<std::unique_ptr<Search>> Create(std::shared_ptr<const CompiledTask> task,
                                                        SearchOptions options = {},
                                                        const std::vector<Op>& prefix = {});

  // Expands up to `expansions` states. Returns kRunning when it stopped only because of that.
  SearchStatus Step(int64_t expansions);
  // Steps until the search ends.
  SearchStatus Run();

  SearchStatus status() const { return status_; }
  // Why kUnsolvable / kBudgetExhausted / kCancelled, in words.
  const std::string& reason() const { return reason_; }
  const SearchStats& stats() const { return stats_; }
  // The happenings of the solution after the prefix, in the order the search applied them
  // (kSolved only).
  const std::vector<Op>& solution() const { return solution_; }
  // Earliest finishing time of the solution's last happening.
  Time makespan() const { return makespan_; }
  // The task's metric (Task::metric) on the solution, as a cost (negated for maximize); the
  // makespan in time units when there is no metric.
  double cost() const { return best_cost_; }
  const CompiledTask& task() const { return *task_; }
  // Whether the merging search compresses some action (SearchOptions::compress_actions).
  bool compresses() const {
    return std::find(compressed_.begin(), compressed_.end(), 1) != compressed_.end();
  }

 private:
  struct Node {
    int32_t parent;
    Op op;
    int32_t depth;
    int32_t h;
    int32_t next_til;
    Time makespan;  // latest earliest time on the path (a tie-breaker)
    uint64_t hash;  // of the state (facts, running, next timed literal)
    bool evaluated;  // h and helpful are its own (else its parent's h, deferred evaluation)
    std::vector<int32_t> running;  // sorted runnable ids
    std::vector<int32_t> helpful;  // sorted op ids
    // `op` is a start whose end follows it at once (a compressed action, see compressed_):
    // the node stands for both happenings (and counts both in depth).
    bool compressed = false;
  };
  // Best heuristic first; among equals the most recently generated (depth first across
  // plateaus: the relaxed plan often stays flat while a vehicle travels away from home), or,
  // in the second pair of queues, the oldest (breadth first: a plateau wandered depth first
  // collects happenings that do nothing useful; see Step). With deadlines (timed_reach.h),
  // before either, the one whose most urgent goal has the most slack.
  struct QueueEntry {
    int32_t h;
    Time makespan;
    int32_t node;
    int32_t tie;  // node (newest first) or -node (oldest first): the larger goes first
    Time slack;   // kInfinity without deadlines
    bool operator>(const QueueEntry& o) const {
      if (h != o.h) return h > o.h;
      if (slack != o.slack) return slack < o.slack;
      return tie < o.tie;
    }
  };
  using Queue = std::priority_queue<QueueEntry, std::vector<QueueEntry>, std::greater<>>;
  // Pushes a node to the regular queue (and the preferred one) of each tie order in use.
  // `h_plain` >= 0 (numeric tasks): also to the plain queues, ordered by the relaxed plan
  // without its numeric repairs (RelaxedPlanner::Result::h_plain).
  void Push(int32_t h, Time makespan, int32_t node, bool preferred, Time slack,
            int32_t h_plain = -1);
  // Fills the oldest-first queues with the open nodes of the newest-first ones.
  void StartAlternatingTies();
  // After the first plan under a metric with cost bounds (metric_bounds_): every other
  // expansion takes the open state of least CostKey (ties: lower h, then newest), the rest go
  // on in the heuristic's order. The heuristic's order alone dives into the neighbourhood of
  // the first plan: on numeric-survey p01 its 1000 expansions improved 26.5 to 21 and never
  // returned to the root's economical first flight; by the cost so far alone (uniform cost),
  // 500 expansions reached states of cost 12 of 19; by CostKey, 19 (optimal) is found.
  void StartCostOrder();
  // Once the improvement budget is spent: starts SearchOptions::makespan_order's phase and
  // extends the budget; false when that does not apply (the search then ends).
  bool StartMakespanOrder();
  // The open state of least cost bound that may still improve on the best plan; -1 if none.
  int32_t PopCheapest();
  // The cost queue's key: CostBound plus h happenings at cost_per_step_.
  double CostKey(const uint64_t* words, Time makespan, int32_t h) const;
  struct CostEntry {
    double bound;
    int32_t h;
    int32_t node;
    bool operator>(const CostEntry& o) const {
      if (bound != o.bound) return bound > o.bound;
      if (h != o.h) return h > o.h;
      return node < o.node;
    }
  };

  Search(std::shared_ptr<const CompiledTask> task, SearchOptions options);
  absl::Status ApplyPrefix(const std::vector<Op>& prefix);
  void Initialize();
  // Back to the root, searching again without merging duplicate states.
  void StartCompleteSearch();
  void SwitchTo(int32_t node);
  void Expand(int32_t node);
  // Tries the successor of the current path's last node by `op` with the child facts in
  // scratch_facts_ and running set `running`.
  void TrySuccessor(int32_t parent, Op op, std::vector<int32_t> running, int32_t next_til,
                    bool preferred, bool compressed = false);
  // Applies a node's happenings (one, or a compressed start and its end) to the context;
  // false (and the context unchanged) when they are temporally inconsistent.
  bool ApplyToContext(Op op, bool compressed);
  void UndoFromContext(bool compressed);
  bool InvariantsHold(const std::vector<int32_t>& running, const std::vector<uint64_t>& facts,
                      int32_t skip) const;
  uint64_t Hash(const std::vector<uint64_t>& facts, const std::vector<int32_t>& running,
                int32_t next_til) const;
  bool SameState(int32_t node, const std::vector<uint64_t>& facts,
                 const std::vector<int32_t>& running, int32_t next_til) const;
  bool IsGoal(const std::vector<uint64_t>& facts, const std::vector<int32_t>& running) const;
  // Whether the state just applied to the context (a successor of `parent`) is that of an
  // ancestor on the same path, every running item having started at or before that ancestor:
  // then the ancestor dominates it (see StartCompleteSearch).
  bool RevisitsAncestor(int32_t parent, const std::vector<uint64_t>& facts,
                        const std::vector<int32_t>& running, int32_t next_til,
                        uint64_t hash) const;
  bool BeforeNextTil(int32_t next_til) const;
  // Numeric tasks only (numeric_ops.h): applies `op`'s numeric conditions and effects to the
  // values of the state being expanded (expand_values_), writing the child's values after the
  // facts of scratch_facts_; false when a condition or a running action's over-all condition
  // does not hold, or a value is undefined. `running`: before the op.
  bool NumericStep(Op op, const std::vector<int32_t>& running);

  // Plan metrics other than the makespan (Task::metric, !IsMakespan()): the improvement phase
  // keeps a plan only when it costs less than the best so far, and prunes by CostBound.
  // The cost of a plan whose final state is `words` (facts, then values), ending at `total`.
  double PlanCost(const uint64_t* words, Time total) const;
  // A lower bound of the cost of every plan through a state (`words`, its makespan so far):
  // -infinity unless every fluent of the metric only moves the cost up (a total-fuel-used
  // that is only increased, minimised), since the makespan only grows too.
  double CostBound(const uint64_t* words, Time makespan) const;
  // Whether a state cannot lead to a better plan than the best one (has_solution_ only).
  bool CannotImprove(const uint64_t* words, Time makespan, Time seen_makespan) const;

  // Whether the time limit has passed or the cancellation token is set, checked between
  // successors too: on a large task one expansion evaluates hundreds of successors, so a
  // check between expansions alone overshoots the limit by seconds. Sets out_of_time_ /
  // cancelled_ so that the expansion stops and Step reports why.
  bool ShouldStop();
  // Deferred evaluation: computes a node's own h and helpful actions before its expansion.
  // False when it is a dead end.
  bool EvaluateDeferred(int32_t node);
  const uint64_t* FactsOf(int32_t node) const { return &pool_[size_t(node) * words_]; }

  std::shared_ptr<const CompiledTask> task_;
  SearchOptions options_;
  PathContext context_;
  RelaxedPlanner relaxed_;
  TimedReach timed_;
  // The goal-order test (goal_order.h), once built (SearchOptions::goal_order_after_dead_ends);
  // null before, or when off or useless on the task.
  bool GoalOrderOn();
  std::unique_ptr<GoalOrder> goal_order_;
  bool goal_order_built_ = false;
  bool use_timed_;  // options_.timed_reachability && timed_.enabled()
  bool timed_helpful_on_;  // helpful actions from timed_ (TimedReach::deadlines_only)
  std::vector<int32_t> timed_helpful_;  // scratch of TimedReach::Reachable
  size_t fact_words_;  // words of fact bits per state
  size_t words_;       // fact_words_ + one word per numeric fluent (its double's bits)
  bool numeric_;       // the task has numbers (CompiledTask::numeric())
  // The words of a state that make its identity (hash, duplicates): every fact word, and the
  // value of each fluent but counters (NumericOps::IsCounter). Empty when that is all words_
  // (no counters: every task without numbers), which Hash and SameState then read as before.
  std::vector<uint32_t> identity_words_;
  // With counters, while improving under a metric: the metric's value on the state's values
  // alone, which is all two states of one identity can differ by in cost.
  double CounterCost(const uint64_t* words) const;
  std::vector<double> expand_values_, child_values_;  // scratch of Expand / NumericStep
  std::vector<Node> nodes_;
  std::vector<uint64_t> pool_;
  std::vector<uint8_t> expanded_;
  std::vector<int32_t> path_;  // search node of each happening in context_
  std::unordered_map<uint64_t, std::vector<int32_t>> seen_;
  // [0]: ties newest first, [1]: oldest first (filled once Step alternates between them).
  Queue preferred_[2], regular_[2];
  // Numeric tasks: two estimates (as Fast Downward alternates heuristics). The plain queues
  // order by the relaxed plan's length alone, the others by it plus the repairs its replay
  // on the values needs (RelaxedPlanner::Result). The repairs see a battery running out far
  // ahead (survey g04, rover g05: 2,823 expansions -> 76 with them alone), but they pile the
  // relaxed plan's work on one vehicle's resource when several could share it (survey g05
  // did not plan with them alone). So the plain queues are used while their estimate keeps
  // falling, and once it has not fallen for 300 expansions, one expansion in four.
  bool alternate_numeric_ = false;
  Queue plain_preferred_, plain_regular_;
  int64_t plain_turn_ = 0;
  int32_t best_plain_h_ = INT32_MAX;
  int64_t best_plain_expanded_ = 0;
  int64_t boost_ = 0;
  int64_t turn_ = 0;
  int64_t tie_turn_ = 0;
  bool alternate_ties_ = false;
  int64_t best_h_expanded_ = 0;  // expansions when stats_.best_h last fell
  // Per action: whether the merging search applies its end at once after its start, as one
  // successor (compressed; see Search::Search).
  std::vector<uint8_t> compressed_;
  std::vector<uint64_t> scratch_facts_;
  std::vector<uint64_t> candidate_bits_;  // Expand's candidate starts, by action id
  SearchStatus status_ = SearchStatus::kRunning;
  std::string reason_;
  SearchStats stats_;
  std::vector<Op> solution_;
  Time makespan_ = 0;
  bool has_solution_ = false;
  bool metric_mode_ = false;    // a metric other than the makespan (see PlanCost)
  bool metric_bounds_ = false;  // CostBound is finite (the metric's fluents are monotone)
  double best_cost_ = 0;
  bool cost_order_ = false;  // StartCostOrder was called
  double cost_per_step_ = 0;
  int64_t cost_turn_ = 0;
  std::priority_queue<CostEntry, std::vector<CostEntry>, std::greater<>> cost_queue_;
  int64_t improve_limit_ = 0;
  int64_t improve_window_ = 0;  // the improvement budget (expansions after the first plan)
  std::chrono::steady_clock::time_point step_begin_;
  std::chrono::steady_clock::time_point deadline_;  // of the current Step (time limit)
  bool has_deadline_ = false;
  bool out_of_time_ = false;
  bool cancelled_ = false;
  int64_t stop_checks_ = 0;
  bool initialized_ = false;
  std::vector<uint64_t> root_facts_;
  std::vector<int32_t> root_running_;
  int32_t root_til_ = 0;
  int32_t prefix_size_ = 0;
  bool merge_duplicates_ = true;  // false in the complete search
  bool deferred_ = false;         // deferred evaluation (large tasks)
  int64_t complete_limit_ = 0;    // total expansions at which the complete search gives up
};

}  // namespace sextant::planner::pop

#endif  // SEXTANT_PLANNER_POP_SEARCH_H_
