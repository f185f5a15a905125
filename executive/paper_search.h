#ifndef SEXTANT_EXECUTIVE_PAPER_SEARCH_H_
#define SEXTANT_EXECUTIVE_PAPER_SEARCH_H_

// "paper": Algorithm 2 (SearchForPolicy) exactly as written, run afresh for every question.
// If the step carries a policy, that is the answer. Otherwise a forward breadth-first search
// (Boost.Graph) along causal links from the step marks every step reached and collects the
// policies of the goal steps among them; SelectPolicy arbitrates (EARLIEST > LATEST, default
// LATEST). Nothing is cached between questions: this is the reference the other searches are
// checked against.
//
// Which goal an answer names (the paper only needs the policy): among the goal steps reached
// whose policy is the selected one, the nearest in causal links, ties to the lowest goal id.
// The path is the breadth-first tree path to it.

#include <vector>

#include "executive/causal_graph.h"
#include "executive/policy_search.h"

namespace sextant::executive {

class PaperSearch : public PolicySearch {
 public:
  std::string_view name() const override { return "paper"; }
  void Bind(const planner::Plan* plan) override;
  PolicyDecision PolicyFor(StepId step, Happening at) override;
  std::vector<StepId> ExplainPath(StepId step, Happening at) override;
  size_t MemoryBytes() const override;

 private:
  // One full search from `step`; fills pred_ for the steps it reached.
  PolicyDecision Search(StepId step);

  const planner::Plan* plan_ = nullptr;
  CausalGraph graph_;
  // Scratch for the search, reset after each search for the vertices it touched only, so a
  // search costs what it reaches, not the plan's size.
  std::vector<boost::default_color_type> color_;
  std::vector<int32_t> dist_;
  std::vector<StepId> pred_;
  std::vector<StepId> touched_;
  StepId last_step_ = -1;  // pred_ holds the tree of the last search from this step
};

}  // namespace sextant::executive

#endif  // SEXTANT_EXECUTIVE_PAPER_SEARCH_H_
