#include "planner/replan/plan_editor.h"

#include <memory>
#include <string>
#include <utility>

#include "gtest/gtest.h"
#include "planner/pddl/names.h"
#include "planner/pop/plan_builder.h"
#include "planner/pop/planner.h"
#include "planner/replan/state.h"
#include "tests/planner/replan/test_util.h"

namespace sextant::planner::replan {
namespace {

using testing::CheckPlan;
using testing::ExecuteEarliestUntil;
using testing::FindAction;
using testing::LoadAuv;
using testing::Min;
using testing::PaperMissionAt1130;
using testing::SolveOrDie;

GoalSpec Spec(std::string literal, TimeWindow w = {}, int32_t priority = 0) {
  GoalSpec g;
  g.literal = std::move(literal);
  g.window = w;
  g.priority = priority;
  return g;
}

TEST(PlanEditorTest, PaperScenarioSampleVent1IsPlacedAfterThe1300Surfacing) {
  PlanEditor m = PaperMissionAt1130();
  const Plan& before = m.plan();
  // At 11:30 the vehicle has sampled Vent2 and is on its way back (proactive execution).
  const StepId back = FindAction(before, "(go auv1 vent1 surface)");
  ASSERT_GE(back, 0);
  EXPECT_TRUE(before.stn.IsExecuted(before.steps[back].start));
  EXPECT_FALSE(before.stn.IsExecuted(before.steps[back].end));
  const int64_t v0 = before.version;

  absl::StatusOr<EditResult> r = m.AddGoal(Spec("(sampled vent1)"));
  ASSERT_TRUE(r.ok()) << r.status();
  ASSERT_EQ(r->outcome, EditOutcome::kAdmitted) << r->reason;
  EXPECT_EQ(r->method, Method::kSplice) << "refinement should suffice";
  EXPECT_TRUE(r->committed);
  const Plan& p = m.plan();
  EXPECT_EQ(p.version, v0 + 1);
  EXPECT_EQ(r->changes.version_after, v0 + 1);
  EXPECT_FALSE(r->changes.steps_added.empty());

  const StepId sample = FindAction(p, "(sample auv1 vent1)");
  const StepId meet = FindAction(p, "(rendezvous auv1 surface)");
  ASSERT_GE(sample, 0);
  ASSERT_GE(meet, 0);
  // After the 13:00 rendezvous, in every schedule the STN allows.
  EXPECT_LE(p.stn.Distance(p.steps[sample].start, p.steps[meet].end), -p.task->epsilon);
  EXPECT_GE(p.stn.lb(p.steps[sample].start), Min(p, 300));
  // Refinement kept every step that was there.
  for (const Step& s : before.steps) EXPECT_EQ(p.steps[s.id].active, s.active) << s.id;
  EXPECT_EQ(CheckPlan(m), "");
  // And the plan still gets back by 20:00: the latest start of the final return is 19:00.
  const StepId home = FindAction(p, "(go auv1 vent1 surface)", 1);
  ASSERT_GE(home, 0);
  // (less the epsilon that keeps the arrival apart from the mission's end)
  EXPECT_EQ(p.stn.ub(p.steps[home].start), Min(p, 660) - p.task->epsilon);
}

// EditOptions::replan_first (creation-time partial admission): the same goal is admitted by
// replanning the rest, before any splice is tried; the plan is as valid. Without the option the
// splice comes first (the test above).
TEST(PlanEditorTest, ReplanFirstReplansTheRestBeforeSplicing) {
  PlanEditor m = PaperMissionAt1130();
  EditOptions options;
  options.replan_first = true;
  absl::StatusOr<EditResult> r = m.AddGoal(Spec("(sampled vent1)"), options);
  ASSERT_TRUE(r.ok()) << r.status();
  ASSERT_EQ(r->outcome, EditOutcome::kAdmitted) << r->reason;
  EXPECT_EQ(r->method, Method::kReplan);
  EXPECT_GE(FindAction(m.plan(), "(sample auv1 vent1)"), 0);
  EXPECT_EQ(CheckPlan(m), "");
  // A refusal gives the replan's reason in either order.
  for (const bool first : {false, true}) {
    PlanEditor late = PaperMissionAt1130();
    EditOptions o;
    o.replan_first = first;
    TimeWindow w;
    w.latest = Min(late.plan(), 240);
    absl::StatusOr<EditResult> refused = late.AddGoal(Spec("(sampled vent1)", w), o);
    ASSERT_TRUE(refused.ok()) << refused.status();
    EXPECT_EQ(refused->outcome, EditOutcome::kRefused);
    EXPECT_NE(refused->reason.find("cannot be met by 240"), std::string::npos)
        << first << ": " << refused->reason;
  }
}

TEST(PlanEditorTest, GoalThatCannotFitIsRefusedWithReasonAndPlanUnchanged) {
  PlanEditor m = PaperMissionAt1130();
  const std::string dump = CanonicalDump(m.plan());
  // By 12:00 (minute 240): the vehicle is still on its way up and Vent1 is an hour away.
  TimeWindow w;
  w.latest = Min(m.plan(), 240);
  absl::StatusOr<EditResult> r = m.AddGoal(Spec("(sampled vent1)", w));
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_EQ(r->outcome, EditOutcome::kRefused);
  EXPECT_FALSE(r->committed);
  EXPECT_NE(r->reason.find("cannot be met by 240"), std::string::npos) << r->reason;
  EXPECT_NE(r->reason.find("earliest it can be achieved is 332"), std::string::npos) << r->reason;
  EXPECT_EQ(CanonicalDump(m.plan()), dump);
}

TEST(PlanEditorTest, BadInputIsAnErrorAndChangesNothing) {
  PlanEditor m = PaperMissionAt1130();
  const std::string dump = CanonicalDump(m.plan());
  absl::StatusOr<EditResult> r = m.AddGoal(Spec("(sampled vent9)"));
  EXPECT_FALSE(r.ok());
  EXPECT_NE(std::string(r.status().message()).find("vent9"), std::string::npos);
  TimeWindow empty;
  empty.earliest = 10;
  empty.latest = 5;
  EXPECT_FALSE(m.AddGoal(Spec("(sampled vent1)", empty)).ok());
  EXPECT_FALSE(m.CancelGoal(99).ok());
  EXPECT_FALSE(m.AdvanceTime(0).ok());
  EXPECT_EQ(CanonicalDump(m.plan()), dump);
}

TEST(PlanEditorTest, DryRunComputesButCommitsNothing) {
  PlanEditor m = PaperMissionAt1130();
  const std::string dump = CanonicalDump(m.plan());
  EditOptions o;
  o.dry_run = true;
  absl::StatusOr<EditResult> r = m.AddGoal(Spec("(sampled vent1)"), o);
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_EQ(r->outcome, EditOutcome::kAdmitted);
  EXPECT_FALSE(r->committed);
  ASSERT_NE(r->proposed, nullptr);
  EXPECT_GE(FindAction(*r->proposed, "(sample auv1 vent1)"), 0);
  EXPECT_EQ(CanonicalDump(m.plan()), dump);
}

// At the start of the paper's experiment, "be at Vent2 from 12:40 to 13:30" cannot be met
// together with the 13:00 rendezvous at the surface.
TEST(PlanEditorTest, HigherPriorityGoalDisplacesLowerOneOtherwiseRefused) {
  Plan plan = SolveOrDie(LoadAuv("mission-12h-surface1300.pddl"));
  TimeWindow w;
  w.earliest = Min(plan, 280);
  w.latest = Min(plan, 280);
  w.min_duration = Min(plan, 50);
  {
    PlanEditor m(plan);
    const std::string dump = CanonicalDump(m.plan());
    absl::StatusOr<EditResult> r = m.AddGoal(Spec("(at auv1 vent2)", w, 0));
    ASSERT_TRUE(r.ok()) << r.status();
    EXPECT_EQ(r->outcome, EditOutcome::kRefused);
    EXPECT_NE(r->reason.find("not together with the admitted goals"), std::string::npos)
        << r->reason;
    EXPECT_NE(r->reason.find("(met-ship auv1)"), std::string::npos) << r->reason;
    EXPECT_EQ(CanonicalDump(m.plan()), dump);
  }
  PlanEditor m(plan);
  absl::StatusOr<EditResult> r = m.AddGoal(Spec("(at auv1 vent2)", w, 5));
  ASSERT_TRUE(r.ok()) << r.status();
  ASSERT_EQ(r->outcome, EditOutcome::kAdmittedWithDrops) << r->reason;
  ASSERT_EQ(r->dropped.size(), 1u);
  const Goal& dropped = m.plan().goals[r->dropped[0]];
  EXPECT_EQ(dropped.name, "(met-ship auv1)");
  EXPECT_EQ(dropped.status, GoalStatus::kDropped);
  EXPECT_NE(dropped.reason.find("displaced"), std::string::npos);
  EXPECT_EQ(FindAction(m.plan(), "(rendezvous auv1 surface)"), -1);
  EXPECT_EQ(CheckPlan(m), "");
}

TEST(PlanEditorTest, CancelRemovesTheStepsThatServedOnlyThatGoal) {
  PlanEditor m = PaperMissionAt1130();
  absl::StatusOr<EditResult> add = m.AddGoal(Spec("(sampled vent1)"));
  ASSERT_TRUE(add.ok() && add->outcome == EditOutcome::kAdmitted);
  const StepId sample = FindAction(m.plan(), "(sample auv1 vent1)");
  ASSERT_GE(sample, 0);
  absl::StatusOr<EditResult> c = m.CancelGoal(add->goal);
  ASSERT_TRUE(c.ok()) << c.status();
  EXPECT_EQ(c->outcome, EditOutcome::kApplied);
  EXPECT_FALSE(m.plan().steps[sample].active);
  EXPECT_EQ(m.plan().goals[add->goal].status, GoalStatus::kDropped);
  EXPECT_EQ(FindAction(m.plan(), "(sample auv1 vent1)"), -1);
  EXPECT_FALSE(c->changes.steps_removed.empty());
  EXPECT_EQ(CheckPlan(m), "");
  // The rendezvous and the return stay.
  EXPECT_GE(FindAction(m.plan(), "(rendezvous auv1 surface)"), 0);
}

TEST(PlanEditorTest, ChangeGoalWindowIsTransactional) {
  PlanEditor m = PaperMissionAt1130();
  absl::StatusOr<EditResult> add = m.AddGoal(Spec("(sampled vent1)"));
  ASSERT_TRUE(add.ok() && add->outcome == EditOutcome::kAdmitted);
  const std::string dump = CanonicalDump(m.plan());
  TimeWindow tight;
  tight.latest = Min(m.plan(), 250);
  absl::StatusOr<EditResult> bad =
      m.ChangeGoal(add->goal, tight, Policy::kEarliestStart, 0);
  ASSERT_TRUE(bad.ok()) << bad.status();
  EXPECT_EQ(bad->outcome, EditOutcome::kRefused);
  EXPECT_EQ(CanonicalDump(m.plan()), dump);
  TimeWindow later;
  later.earliest = Min(m.plan(), 500);
  absl::StatusOr<EditResult> ok = m.ChangeGoal(add->goal, later, Policy::kLatestStart, 1);
  ASSERT_TRUE(ok.ok()) << ok.status();
  EXPECT_EQ(ok->outcome, EditOutcome::kAdmitted) << ok->reason;
  const Goal& g = m.plan().goals[add->goal];
  EXPECT_EQ(g.policy, Policy::kLatestStart);
  EXPECT_GE(m.plan().stn.lb(m.plan().steps[g.step].start), Min(m.plan(), 500));
  EXPECT_EQ(CheckPlan(m), "");
}

TEST(PlanEditorTest, DelayedTransitIsAbsorbedThenBreaksTheRendezvousWhichFails) {
  PlanEditor m = PaperMissionAt1130();
  const StepId back = FindAction(m.plan(), "(go auv1 vent1 surface)");
  ASSERT_GE(back, 0);
  // Still under way at 13:00 (due at 12:21): it runs late; the rendezvous can still start.
  absl::StatusOr<EditResult> a = m.AdvanceTime(Min(m.plan(), 300));
  ASSERT_TRUE(a.ok()) << a.status();
  EXPECT_EQ(a->outcome, EditOutcome::kApplied) << a->reason;
  EXPECT_EQ(CheckPlan(m), "");
  absl::StatusOr<EditResult> e = m.ObserveStep(back, ObservationKind::kEnded, Min(m.plan(), 300));
  ASSERT_TRUE(e.ok()) << e.status();
  EXPECT_EQ(CheckPlan(m), "");
  EXPECT_TRUE(m.plan().stn.IsExecuted(m.plan().steps[back].end));
  EXPECT_EQ(m.plan().stn.lb(m.plan().steps[back].end), Min(m.plan(), 300));
  for (const Goal& g : m.plan().goals) EXPECT_NE(g.status, GoalStatus::kFailed) << g.name;

  // The same transit, later still: at 13:15 the rendezvous window (closes 13:10) is lost.
  PlanEditor late = PaperMissionAt1130();
  absl::StatusOr<EditResult> l = late.AdvanceTime(Min(late.plan(), 315));
  ASSERT_TRUE(l.ok()) << l.status();
  EXPECT_EQ(l->outcome, EditOutcome::kRepaired);
  ASSERT_EQ(l->failed.size(), 1u);
  const Goal& f = late.plan().goals[l->failed[0]];
  EXPECT_EQ(f.name, "(met-ship auv1)");
  EXPECT_EQ(f.status, GoalStatus::kFailed);
  EXPECT_NE(f.reason.find("overdue"), std::string::npos) << f.reason;
  EXPECT_EQ(CheckPlan(late), "");
  absl::StatusOr<EditResult> e2 =
      late.ObserveStep(back, ObservationKind::kEnded, Min(late.plan(), 320));
  ASSERT_TRUE(e2.ok()) << e2.status();
  EXPECT_EQ(CheckPlan(late), "");
}

TEST(PlanEditorTest, FailedStepAndContradictingFactAreRepairedOrReported) {
  PlanEditor m = PaperMissionAt1130();
  const StepId back = FindAction(m.plan(), "(go auv1 vent1 surface)");
  // The vehicle reports it is back at Vent1 (the ascent aborted) at 11:40.
  absl::StatusOr<EditResult> f = m.ObserveStep(back, ObservationKind::kFailed, Min(m.plan(), 220));
  ASSERT_TRUE(f.ok()) << f.status();
  EXPECT_EQ(f->outcome, EditOutcome::kRepaired);
  // Nowhere (the transit deleted its origin and never arrived): nothing can be planned.
  EXPECT_FALSE(f->failed.empty());
  for (GoalId g : f->failed) EXPECT_NE(m.plan().goals[g].reason.find("failed"), std::string::npos);
  absl::StatusOr<EditResult> o = m.ObserveFact("(at auv1 vent1)", true, Min(m.plan(), 221));
  ASSERT_TRUE(o.ok()) << o.status();
  EXPECT_EQ(CheckPlan(m), "");
}

// Repairs after observations run under the budget given (not a default one), so a caller
// that needs a deterministic outcome (journal replay) gets it. The ascent from Vent1 fails
// with the vehicle seen back at Vent1: the repair must plan the ascent again, which takes more
// than one search expansion. With a budget of one every open goal fails; with the default
// (and the same call without options) the repair meets them.
TEST(PlanEditorTest, ObservationRepairsRunUnderTheBudgetGiven) {
  EditOptions tiny;
  tiny.splice.max_expansions = 1;
  tiny.splice.time_limit_seconds = 1e6;  // the node budget alone decides
  for (const bool small : {false, true}) {
    SCOPED_TRACE(small ? "max_expansions 1" : "default budget");
    const EditOptions options = small ? tiny : EditOptions{};
    PlanEditor m = PaperMissionAt1130();
    const StepId back = FindAction(m.plan(), "(go auv1 vent1 surface)");
    ASSERT_GE(back, 0);
    absl::StatusOr<EditResult> o =
        m.ObserveFact("(at auv1 vent1)", true, Min(m.plan(), 220), options);
    ASSERT_TRUE(o.ok()) << o.status();
    absl::StatusOr<EditResult> f =
        m.ObserveStep(back, ObservationKind::kFailed, Min(m.plan(), 221), options);
    ASSERT_TRUE(f.ok()) << f.status();
    EXPECT_EQ(f->outcome, EditOutcome::kRepaired);
    EXPECT_EQ(CheckPlan(m), "");
    if (small) {
      EXPECT_FALSE(f->failed.empty());
    } else {
      EXPECT_TRUE(f->failed.empty()) << m.plan().goals[f->failed[0]].reason;
    }
  }
}

// An end later than the duration allows, observed before the plan noticed it running late:
// the step is recorded ended then and the rest is repaired (the duration gives way).
TEST(PlanEditorTest, AnEndOutsideTheDurationIsTheTruthAndTriggersARepair) {
  PlanEditor m = PaperMissionAt1130();
  const StepId back = FindAction(m.plan(), "(go auv1 vent1 surface)");
  ASSERT_GE(back, 0);
  const Step& s = m.plan().steps[back];
  ASSERT_TRUE(m.plan().stn.IsExecuted(s.start));
  const Time start = m.plan().stn.lb(s.start);
  const Time planned = m.plan().task->actions[s.action].max_duration;
  // Half as long again, but before 13:00 (the rendezvous can still be met).
  const Time end = start + planned + planned / 2;
  ASSERT_LT(end, Min(m.plan(), 300));
  absl::StatusOr<EditResult> e = m.ObserveStep(back, ObservationKind::kEnded, end);
  ASSERT_TRUE(e.ok()) << e.status();
  EXPECT_EQ(e->outcome, EditOutcome::kRepaired);
  EXPECT_NE(e->reason.find("ended at"), std::string::npos) << e->reason;
  EXPECT_TRUE(m.plan().stn.IsExecuted(m.plan().steps[back].end));
  EXPECT_EQ(m.plan().stn.lb(m.plan().steps[back].end), end);
  EXPECT_EQ(m.plan().steps[back].status, StepStatus::kFinished);
  EXPECT_EQ(CheckPlan(m), "");
}

}  // namespace
}  // namespace sextant::planner::replan

namespace sextant::planner::replan {
namespace {

// Refinement alone (no fallback) splices the new goal in, although a timed literal closes the
// mission (deletes "mission open") at 20:00: the facts later steps need from before the cut
// are kept by protecting their links, not demanded as goals of the sub-plan, which the search
// must make hold after every timed literal still to come (impossible for "mission open", so
// every cut was refused and admission fell back to replanning the whole rest). The set-up of
// replan_bench's paper case: the first plan found (no makespan improvement), and only action
// timepoints executed by 11:30 (the goals achieved by then not yet marked so), which keeps
// the links into "mission open" of the steps after the cut in the plan.
TEST(PlanEditorTest, RefinementAloneSplicesDespiteATimedLiteralClosingTheMission) {
  std::shared_ptr<const Task> task = LoadAuv("mission-12h-surface1300.pddl");
  ASSERT_NE(task, nullptr);
  pop::SolveOptions so;
  so.search.improve_expansions = 0;
  absl::StatusOr<pop::SolveResult> solved = pop::Solve(task, so);
  ASSERT_TRUE(solved.ok()) << solved.status();
  ASSERT_EQ(solved->outcome, pop::Outcome::kSolved) << solved->reason;
  Plan plan = std::move(solved->plan);
  const Time now = Min(plan, 210);
  for (;;) {  // every action timepoint before now, earliest first, at its earliest time
    stn::TimepointId best = -1;
    StepId best_step = -1;
    for (const Step& s : plan.steps) {
      if (!s.active || s.kind != StepKind::kAction) continue;
      for (stn::TimepointId t : {s.start, s.end}) {
        if (plan.stn.IsExecuted(t) || (t == s.end && !plan.stn.IsExecuted(s.start))) continue;
        if (plan.stn.lb(t) < now && (best < 0 || plan.stn.lb(t) < plan.stn.lb(best))) {
          best = t, best_step = s.id;
        }
      }
    }
    if (best < 0) break;
    ASSERT_TRUE(plan.stn.Execute(best, plan.stn.lb(best)).ok());
    plan.steps[best_step].status =
        best == plan.steps[best_step].start ? StepStatus::kStarted : StepStatus::kFinished;
  }
  ASSERT_TRUE(plan.stn.AdvanceNow(now).ok());
  PlanEditor m(std::move(plan));

  EditOptions o;
  o.replan = false;
  absl::StatusOr<EditResult> r = m.AddGoal(Spec("(sampled vent1)"), o);
  ASSERT_TRUE(r.ok()) << r.status();
  ASSERT_EQ(r->outcome, EditOutcome::kAdmitted) << r->reason;
  EXPECT_EQ(r->method, Method::kSplice);
  const Plan& p = m.plan();
  const StepId sample = FindAction(p, "(sample auv1 vent1)");
  ASSERT_GE(sample, 0);
  // The new steps still end by the time the mission closes (a transit needs the mission open
  // over all only: it may end as the timed literal closes it), in every schedule the STN
  // allows.
  for (const Step& s : p.steps) {
    if (s.active && s.kind == StepKind::kAction) {
      EXPECT_LE(p.stn.ub(s.end), Min(p, 720)) << pop::StepName(p, s.id);
    }
  }
  EXPECT_EQ(CheckPlan(m), "");
}

TEST(PlanEditorTest, FallbackReplanAloneAlsoAdmitsTheGoalAfterTheRendezvous) {
  Plan plan = testing::SolveOrDie(testing::LoadAuv("mission-12h-surface1300.pddl"));
  testing::ExecuteEarliestUntil(plan, 210 * plan.task->resolution);
  PlanEditor m(std::move(plan));
  EditOptions o;
  o.refine = false;
  GoalSpec g;
  g.literal = "(sampled vent1)";
  absl::StatusOr<EditResult> r = m.AddGoal(g, o);
  ASSERT_TRUE(r.ok()) << r.status();
  ASSERT_EQ(r->outcome, EditOutcome::kAdmitted) << r->reason;
  EXPECT_EQ(r->method, Method::kReplan);
  const Plan& p = m.plan();
  const StepId sample = testing::FindAction(p, "(sample auv1 vent1)");
  const StepId meet = testing::FindAction(p, "(rendezvous auv1 surface)");
  ASSERT_GE(sample, 0);
  ASSERT_GE(meet, 0);
  EXPECT_GE(p.stn.lb(p.steps[sample].start), p.stn.lb(p.steps[meet].end));
  EXPECT_EQ(testing::CheckPlan(m), "");
}

}  // namespace
}  // namespace sextant::planner::replan

namespace sextant::planner::replan {
namespace {

// The shape the mission simulator's GoalInserter wants: plan + goal + now -> next version.
// One edit's sub-searches (splices, the replan of the rest, the refusal's diagnosis) share
// EditOptions::max_total_expansions. The goal of the test above cannot fit; with a total of
// 3 expansions (of the 6 it needs) the edit stops early and says the budget was spent (and where), changing
// nothing; with an ample total it reaches its normal, diagnosed refusal.
TEST(PlanEditorTest, TotalBudgetBoundsAnEditAndItsRefusalSaysItWasSpent) {
  PlanEditor m = PaperMissionAt1130();
  const std::string dump = CanonicalDump(m.plan());
  const int64_t v0 = m.plan().version;
  TimeWindow w;
  w.latest = Min(m.plan(), 240);
  EditOptions tight;
  tight.max_total_expansions = 3;
  tight.splice.time_limit_seconds = 1e6;  // the node budgets alone decide
  absl::StatusOr<EditResult> r = m.AddGoal(Spec("(sampled vent1)", w), tight);
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_EQ(r->outcome, EditOutcome::kRefused);
  EXPECT_FALSE(r->committed);
  EXPECT_TRUE(r->budget_spent);
  EXPECT_NE(r->reason.find("planning budget of this edit (3 search expansions in all) was spent"),
            std::string::npos)
      << r->reason;
  EXPECT_NE(r->reason.find("while "), std::string::npos) << r->reason;  // the stage reached
  EXPECT_GT(r->expansions, 0);
  EXPECT_LE(r->expansions, 3);
  EXPECT_EQ(CanonicalDump(m.plan()), dump);
  EXPECT_EQ(m.plan().version, v0);

  EditOptions ample = tight;
  ample.max_total_expansions = 1000000;
  absl::StatusOr<EditResult> a = m.AddGoal(Spec("(sampled vent1)", w), ample);
  ASSERT_TRUE(a.ok()) << a.status();
  EXPECT_EQ(a->outcome, EditOutcome::kRefused);
  EXPECT_FALSE(a->budget_spent);
  EXPECT_NE(a->reason.find("cannot be met by 240"), std::string::npos) << a->reason;
  EXPECT_EQ(a->reason.find("budget"), std::string::npos) << a->reason;
  EXPECT_GT(a->expansions, 3) << "the tight budget must have cut the edit short";
  EXPECT_EQ(CanonicalDump(m.plan()), dump);
}

// An ample total changes nothing: the same admission, the same plan, the same expansions as
// with no total at all (0), and the count is reported.
TEST(PlanEditorTest, AmpleTotalBudgetGivesTheSameAdmissionAsNone) {
  std::string dumps[2];
  int64_t expansions[2] = {0, 0};
  for (int i = 0; i < 2; ++i) {
    PlanEditor m = PaperMissionAt1130();
    EditOptions o;
    o.max_total_expansions = i == 0 ? 0 : 1000000;
    o.splice.time_limit_seconds = 1e6;
    absl::StatusOr<EditResult> r = m.AddGoal(Spec("(sampled vent1)"), o);
    ASSERT_TRUE(r.ok()) << r.status();
    ASSERT_EQ(r->outcome, EditOutcome::kAdmitted) << r->reason;
    EXPECT_FALSE(r->budget_spent);
    EXPECT_GT(r->expansions, 0);
    dumps[i] = CanonicalDump(m.plan());
    expansions[i] = r->expansions;
  }
  EXPECT_EQ(dumps[0], dumps[1]);
  EXPECT_EQ(expansions[0], expansions[1]);
}

// A repair shares the total too: once spent, the goals not tried are failed saying so (the
// observation is still applied and the plan valid), and the repair's result says it.
TEST(PlanEditorTest, ARepairThatSpendsTheTotalBudgetFailsTheGoalsItCouldNotTry) {
  EditOptions tight;
  tight.max_total_expansions = 1;
  tight.splice.time_limit_seconds = 1e6;
  PlanEditor m = PaperMissionAt1130();
  const StepId back = FindAction(m.plan(), "(go auv1 vent1 surface)");
  ASSERT_GE(back, 0);
  absl::StatusOr<EditResult> o = m.ObserveFact("(at auv1 vent1)", true, Min(m.plan(), 220), tight);
  ASSERT_TRUE(o.ok()) << o.status();
  absl::StatusOr<EditResult> f =
      m.ObserveStep(back, ObservationKind::kFailed, Min(m.plan(), 221), tight);
  ASSERT_TRUE(f.ok()) << f.status();
  EXPECT_EQ(f->outcome, EditOutcome::kRepaired);
  EXPECT_TRUE(f->budget_spent);
  EXPECT_NE(f->reason.find("planning budget"), std::string::npos) << f->reason;
  ASSERT_FALSE(f->failed.empty());
  EXPECT_NE(m.plan().goals[f->failed[0]].reason.find("planning budget"), std::string::npos)
      << m.plan().goals[f->failed[0]].reason;
  EXPECT_EQ(CheckPlan(m), "");
}

TEST(InsertGoalTest, ReturnsTheNextVersionOrTheRefusal) {
  Plan plan = testing::SolveOrDie(testing::LoadAuv("mission-12h-surface1300.pddl"));
  testing::ExecuteEarliestUntil(plan, 200 * plan.task->resolution);
  const std::string dump = CanonicalDump(plan);
  GoalSpec g;
  g.literal = "(sampled vent1)";
  absl::StatusOr<Plan> next = InsertGoal(plan, g, 210 * plan.task->resolution);
  ASSERT_TRUE(next.ok()) << next.status();
  EXPECT_EQ(next->version, plan.version + 1);
  EXPECT_GE(testing::FindAction(*next, "(sample auv1 vent1)"), 0);
  EXPECT_EQ(next->stn.now(), 210 * plan.task->resolution);
  g.window.latest = 215 * plan.task->resolution;
  absl::StatusOr<Plan> refused = InsertGoal(plan, g, 210 * plan.task->resolution);
  EXPECT_EQ(refused.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_NE(std::string(refused.status().message()).find("earliest"), std::string::npos)
      << refused.status();
  EXPECT_EQ(CanonicalDump(plan), dump);
}

}  // namespace
}  // namespace sextant::planner::replan
