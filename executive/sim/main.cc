// sextant-mission-sim: runs simulated AUV missions under each execution-policy search and
// prints, per policy, the goals achieved / refused / not inserted / dropped, the mean makespan
// and time in transit, and the distribution of per-tick evaluation time.
//
// Default: the paper's set-up: 500 missions of the experiment model (200 ticks at 1 Hz), one
// goal (sample Vent1 at Waypoint8) arriving at a random tick.

#include <cstdio>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "CLI/CLI.hpp"
#include "absl/strings/str_join.h"
#include "planner/pddl/load.h"
#include "planner/pop/planner.h"
#include "planner/replan/mission.h"
#include "absl/strings/numbers.h"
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
  std::vector<std::string> inserts;
  app.add_option("--insert", inserts,
                 "TIME:LOCATION: a (sampled LOCATION) goal, proactive, arriving at TIME (mission "
                 "time units) in every mission; repeatable")
      ->type_name("TIME:LOCATION");
  app.add_flag("--react", options.reaction_rounds,
               "reaction rounds: an action end between two ticks is applied at its time and "
               "decided on at once (as sextantd does)");
  std::string rounds_csv, timeline_csv, goals_csv, summary_csv;
  app.add_option("--ticks-csv", rounds_csv,
                 "write every decision round (ticks and reaction rounds) of every mission: "
                 "evaluation time, dispatches, waits");
  app.add_option("--timeline-csv", timeline_csv,
                 "write the executed actions of every mission (start, end)");
  app.add_option("--goals-csv", goals_csv,
                 "write every goal of every mission: arrival, admission, achieved");
  app.add_option("--summary-csv", summary_csv, "write the per-policy summary as CSV");
  CLI11_PARSE(app, argc, argv);
  options.explain = !no_explain;
  std::vector<std::pair<double, std::string>> scheduled;
  for (const std::string& spec : inserts) {
    std::vector<std::string> parts = absl::StrSplit(spec, absl::MaxSplits(':', 1));
    double at = 0;
    if (parts.size() != 2 || parts[1].empty() || !absl::SimpleAtod(parts[0], &at) || at < 0) {
      std::fprintf(stderr, "--insert %s: expected TIME:LOCATION with TIME >= 0 (e.g. 210:vent1)\n",
                   spec.c_str());
      return 2;
    }
    scheduled.emplace_back(at, parts[1]);
  }
  // Opened before the missions run, so that a bad path fails at once.
  struct Output {
    const std::string* path;
    std::unique_ptr<std::ofstream> out;
  };
  std::vector<Output> outputs;
  for (const std::string* path : {&rounds_csv, &timeline_csv, &goals_csv, &summary_csv}) {
    Output o{path, nullptr};
    if (!path->empty()) {
      o.out = std::make_unique<std::ofstream>(*path, std::ios::trunc);
      if (!*o.out) {
        std::fprintf(stderr, "cannot write %s\n", path->c_str());
        return 1;
      }
    }
    outputs.push_back(std::move(o));
  }
  options.record = !rounds_csv.empty() || !timeline_csv.empty() || !goals_csv.empty();
  if (outputs[0].out) *outputs[0].out << sextant::executive::sim::kRoundsCsvHeader;
  if (outputs[1].out) *outputs[1].out << sextant::executive::sim::kTimelineCsvHeader;
  if (outputs[2].out) *outputs[2].out << sextant::executive::sim::kGoalsCsvHeader;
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
  for (const auto& [at, where] : scheduled) {
    sextant::executive::sim::GoalRequest g;
    g.name = "sample-" + where;
    g.predicate = "sampled";
    g.args = {where};
    g.policy = sextant::planner::Policy::kEarliestStart;
    options.scheduled_goals.emplace_back(
        static_cast<sextant::stn::Time>(at * static_cast<double>(options.resolution)), g);
  }
  auto write_mission = [&](std::string_view policy, int32_t mission,
                           const sextant::executive::sim::MissionResult& r) {
    namespace sim = sextant::executive::sim;
    if (outputs[0].out) *outputs[0].out << sim::RoundsCsv(policy, mission, r, options.resolution);
    if (outputs[1].out) {
      *outputs[1].out << sim::TimelineCsv(policy, mission, r, options.resolution);
    }
    if (outputs[2].out) *outputs[2].out << sim::GoalsCsv(policy, mission, r, options.resolution);
  };
  auto summaries = sextant::executive::sim::RunSimulation(options, names, inserter, write_mission);
  if (!summaries.ok()) {
    std::fprintf(stderr, "%s\n", std::string(summaries.status().message()).c_str());
    return 1;
  }
  if (outputs[3].out) *outputs[3].out << sextant::executive::sim::FormatSummaryCsv(*summaries);
  for (Output& o : outputs) {
    if (o.out && !o.out->flush()) {
      std::fprintf(stderr, "cannot write %s\n", o.path->c_str());
      return 1;
    }
  }
  std::printf("%d missions per policy, %lld ticks each at period %lld, %d arriving goal(s), "
              "noise %.2f, seed %llu\n",
              options.missions,
              static_cast<long long>(options.chain.horizon / options.resolution),
              static_cast<long long>(options.tick_period / options.resolution), options.random_goals, options.noise,
              static_cast<unsigned long long>(options.seed));
  std::printf("goal insertion: %s%s\n", insertion.c_str(),
              options.reaction_rounds ? "; reaction rounds between ticks" : "");
  std::printf("%s", sextant::executive::sim::FormatSummary(*summaries).c_str());
  return 0;
}
