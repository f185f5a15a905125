// sextant-mission-sim: runs simulated AUV missions under each execution-policy search and
// prints, per policy, the goals achieved / refused / not inserted / dropped, the mean makespan
// and time in transit, and the distribution of per-tick evaluation time.
//
// Default: the paper's set-up: 500 missions of the experiment model (200 ticks at 1 Hz), one
// goal (sample Vent1 at Waypoint8) arriving at a random tick.

#include <cstdio>
#include <string>
#include <vector>

#include "CLI/CLI.hpp"
#include "absl/strings/str_join.h"
#include "planner/pddl/load.h"
#include "planner/pop/planner.h"
#include "planner/replan/mission.h"
#include "absl/strings/str_split.h"
#include "executive/policy_search.h"
#include "executive/sim/mission_sim.h"

int main(int argc, char** argv) {
  using sextant::executive::sim::SimOptions;
  SimOptions options;
  std::string policies = "paper,cached,temporal,proactive,deferred";
  int waypoints = options.chain.num_waypoints;
  int64_t horizon = options.chain.horizon;
  CLI::App app{"Simulated AUV missions under the executive's execution-policy searches"};
  app.add_option("--missions", options.missions, "missions per policy")->check(CLI::PositiveNumber);
  app.add_option("--policies", policies, "comma-separated: paper,cached,temporal,proactive,deferred");
  app.add_option("--seed", options.seed, "random seed (arrival times, durations)");
  app.add_option("--noise", options.noise, "fraction a duration may overrun (0: exact)")
      ->check(CLI::Range(0.0, 10.0));
  app.add_option("--tick-period", options.tick_period, "ticks of mission time per executive tick")
      ->check(CLI::PositiveNumber);
  app.add_option("--waypoints", waypoints, "waypoints in the chain (the vent goal is at the last)")
      ->check(CLI::PositiveNumber);
  app.add_option("--horizon", horizon, "mission length in ticks")->check(CLI::PositiveNumber);
  app.add_option("--goals", options.random_goals, "goals arriving per mission")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--goal-waypoint", options.goal_waypoint,
                 "waypoint of the arriving sample goals (0: random)")
      ->check(CLI::NonNegativeNumber);
  std::string domain, problem;
  app.add_option("--domain", domain, "PDDL domain: plan the mission with the planner (with --problem)");
  app.add_option("--problem", problem, "PDDL problem; arriving goals then go through the replanner");
  app.add_option("--location-prefix", options.location_prefix,
                 "arriving goals sample <prefix><waypoint> (\"waypoint\" for examples/auv)");
  bool no_explain = false;
  app.add_flag("--no-explain", no_explain, "decisions without explanations");
  CLI11_PARSE(app, argc, argv);
  options.explain = !no_explain;
  if (waypoints != options.chain.num_waypoints || horizon != options.chain.horizon) {
    options.chain.num_waypoints = waypoints;
    options.chain.horizon = horizon;
    options.chain.vents = {sextant::executive::sim::VentGoal{waypoints, options.chain.vents[0].policy}};
  }
  if (options.goal_waypoint > waypoints) {
    std::fprintf(stderr, "--goal-waypoint %d is beyond the %d waypoints\n", options.goal_waypoint,
                 waypoints);
    return 2;
  }
  std::vector<std::string> names = absl::StrSplit(policies, ',', absl::SkipEmpty());
  for (const std::string& n : names) {
    auto s = sextant::executive::MakePolicySearch(n);
    if (!s.ok()) {
      std::fprintf(stderr, "--policies: %s\n", std::string(s.status().message()).c_str());
      return 2;
    }
  }
  sextant::executive::sim::GoalInserter inserter;
  std::string insertion = "no replanner (hand-built chain plans): arriving goals are not inserted";
  if (!domain.empty() || !problem.empty()) {
    if (domain.empty() || problem.empty()) {
      std::fprintf(stderr, "--domain and --problem go together\n");
      return 2;
    }
    if (options.noise > 0) {
      std::fprintf(stderr, "--noise applies to hand-built chain plans only\n");
      return 2;
    }
    auto task = sextant::planner::pddl::LoadTaskFromFiles(domain, problem);
    if (!task.ok()) {
      std::fprintf(stderr, "%s\n", std::string(task.status().message()).c_str());
      return 1;
    }
    auto shared = std::make_shared<const sextant::planner::Task>(*std::move(task));
    auto solved = sextant::planner::pop::Solve(shared, {});
    if (!solved.ok()) {
      std::fprintf(stderr, "%s\n", std::string(solved.status().message()).c_str());
      return 1;
    }
    if (solved->outcome != sextant::planner::pop::Outcome::kSolved) {
      std::fprintf(stderr, "the planner found no plan: %s\n", solved->reason.c_str());
      return 1;
    }
    sextant::planner::Plan plan = std::move(solved->plan);
    // Science goals (sampled ...) are proactive, the operational ones deferred: the paper's
    // set-up. Problem files carry no policies.
    for (sextant::planner::Goal& g : plan.goals) {
      const bool science = g.fact >= 0 && plan.task->facts[g.fact].predicate == "sampled";
      g.policy = science ? sextant::planner::Policy::kEarliestStart
                         : sextant::planner::Policy::kLatestStart;
    }
    // --horizon and --tick-period are in PDDL time units; the STN counts resolution ticks.
    options.resolution = plan.task->resolution;
    options.chain.horizon *= options.resolution;
    options.tick_period *= options.resolution;
    options.base_plan = std::make_shared<const sextant::planner::Plan>(std::move(plan));
    inserter = [](const sextant::planner::Plan& current,
                  const sextant::executive::sim::GoalRequest& g,
                  sextant::stn::Time now) -> absl::StatusOr<sextant::planner::Plan> {
      sextant::planner::replan::GoalSpec spec;
      spec.name = g.name;
      spec.literal = "(" + g.predicate + (g.args.empty() ? "" : " ") +
                     absl::StrJoin(g.args, " ") + ")";
      spec.window = g.window;
      spec.policy = g.policy;
      return sextant::planner::replan::InsertGoal(current, spec, now);
    };
    insertion = "through the replanner (planner/replan InsertGoal) on the planner's plan";
  }
  auto summaries = sextant::executive::sim::RunSimulation(options, names, inserter);
  if (!summaries.ok()) {
    std::fprintf(stderr, "%s\n", std::string(summaries.status().message()).c_str());
    return 1;
  }
  std::printf("%d missions per policy, %lld ticks each at period %lld, %d arriving goal(s), "
              "noise %.2f, seed %llu\n",
              options.missions,
              static_cast<long long>(options.chain.horizon / options.resolution),
              static_cast<long long>(options.tick_period / options.resolution), options.random_goals, options.noise,
              static_cast<unsigned long long>(options.seed));
  std::printf("goal insertion: %s\n", insertion.c_str());
  std::printf("%s", sextant::executive::sim::FormatSummary(*summaries).c_str());
  return 0;
}
