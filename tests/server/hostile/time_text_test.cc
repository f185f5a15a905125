// No raw ticks in what the server writes (issue 26, section 3): every time and duration in an
// event, a goal's reason, a plan's texts or a refusal prints as the CLI prints them ("20:05",
// "5m", "+3:30:00"), never as the STN's integers ("at 725002", "cycle sums to -5003",
// "'timed literal at 720000'"). A noisy mission (ends late and early, an end reported late, an
// end past the mission's close, goals added, refused and previewed, observations refused) is
// run through server::Mission and every text it produced is scanned for tick-sized integers.

#include <google/protobuf/descriptor.h>
#include <google/protobuf/message.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <iostream>
#include <cstdint>
#include <map>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/server/hostile/fixture.h"
#include "tests/support/proto_time.h"

namespace sextant::server::hostile::time_text_scan {
namespace {

constexpr int64_t kMinute = 1000;  // STN units per mission minute

// Every string field of `m`, recursively, with where it was found.
void CollectStrings(const google::protobuf::Message& m, const std::string& where,
                    std::vector<std::pair<std::string, std::string>>* out) {
  const google::protobuf::Reflection* r = m.GetReflection();
  std::vector<const google::protobuf::FieldDescriptor*> fields;
  r->ListFields(m, &fields);
  for (const google::protobuf::FieldDescriptor* f : fields) {
    const std::string here = where + "." + f->name();
    if (f->cpp_type() == google::protobuf::FieldDescriptor::CPPTYPE_STRING) {
      if (f->is_repeated()) {
        for (int i = 0; i < r->FieldSize(m, f); ++i) {
          out->emplace_back(here, r->GetRepeatedString(m, f, i));
        }
      } else {
        out->emplace_back(here, r->GetString(m, f));
      }
    } else if (f->cpp_type() == google::protobuf::FieldDescriptor::CPPTYPE_MESSAGE) {
      if (f->is_repeated()) {
        for (int i = 0; i < r->FieldSize(m, f); ++i) {
          CollectStrings(r->GetRepeatedMessage(m, f, i), here, out);
        }
      } else {
        CollectStrings(r->GetMessage(m, f), here, out);
      }
    }
  }
}

// The first integer of 1000 or more in `text` that is not part of a time text (the digits after
// a '.' or ':' of "20:05:00.002", "5m00.18s") nor a count of search nodes: "" when none.
std::string TickSized(const std::string& text) {
  for (size_t i = 0; i < text.size();) {
    if (!std::isdigit(static_cast<unsigned char>(text[i]))) {
      ++i;
      continue;
    }
    size_t j = i;
    while (j < text.size() && std::isdigit(static_cast<unsigned char>(text[j]))) ++j;
    const bool part_of_time = i > 0 && (text[i - 1] == '.' || text[i - 1] == ':');
    const std::string rest = text.substr(j, 20);
    const bool count = rest.rfind(" search node", 0) == 0 || rest.rfind(" expansion", 0) == 0 ||
                       rest.rfind(" node", 0) == 0;
    const bool in_name = i > 0 && (std::isalpha(static_cast<unsigned char>(text[i - 1])) ||
                                   text[i - 1] == '_' ||
                                   (text[i - 1] == '-' && i > 1 &&
                                    std::isalpha(static_cast<unsigned char>(text[i - 2]))));
    if (!part_of_time && !count && !in_name && j - i >= 4) {
      const size_t from = i >= 40 ? i - 40 : 0;
      return text.substr(from, std::min<size_t>(text.size(), j + 40) - from);
    }
    i = j;
  }
  return "";
}

TEST(TimeTextScan, FindsTicksAndLetsTimeTextsPass) {
  EXPECT_NE(TickSized("executing end (go auv1 vent1 surface) at 725002 conflicts"), "");
  EXPECT_NE(TickSized("(their cycle sums to -5003)"), "");
  EXPECT_NE(TickSized("'timed literal at 720000'"), "");
  EXPECT_NE(TickSized("takes up to 15300 (bounds [9900, 14300]"), "");
  EXPECT_EQ(TickSized("ended at 20:05:00.002 after 1h06m instead of 1h, 5m00.183s late"), "");
  EXPECT_EQ(TickSized("at +3:30:00.0015; the planning budget of 100000 search nodes; til12"), "");
}

// Mission ticks (1000 a minute) and the API's Durations of a mission in minutes.
constexpr int64_t kNsPerTick = 60'000'000;
int64_t Tk(const google::protobuf::Duration& d) { return Ns(d) / kNsPerTick; }
google::protobuf::Duration Tk(int64_t ticks) { return Nanos(ticks * kNsPerTick); }

struct Texts {
  std::vector<std::pair<std::string, std::string>> all;  // where, text
  void Add(const google::protobuf::Message& m, const std::string& where) {
    CollectStrings(m, where, &all);
  }
  void Add(const absl::Status& s, const std::string& where) {
    if (!s.ok()) all.emplace_back(where, std::string(s.message()));
  }
  void ExpectNoTicks() const {
    if (std::getenv("SEXTANT_PRINT_TEXTS") != nullptr) {
      for (const auto& [where, text] : all) std::cerr << where << ": " << text << "\n";
    }
    int bad = 0;
    for (const auto& [where, text] : all) {
      const std::string tick = TickSized(text);
      if (tick.empty()) continue;
      if (++bad <= 25) ADD_FAILURE() << where << ": raw ticks in \"..." << tick << "...\"\n  " << text;
    }
    EXPECT_EQ(bad, 0) << "texts with raw ticks, of " << all.size();
  }
};

// Runs the 12-hour demo as a vehicle does (each start at its dispatch's `at`, each end reported
// at its true time before the next tick), with every transit taking `transit_percent` of
// nominal and samples 120%, the end of the `late_report`-th step reported 30 minutes after it
// happened; at 11:30 the paper's goal, a goal that cannot be met, a preview and bad reports.
Texts RunNoisy(const v1::CreateMissionRequest& request, int transit_percent, int late_report,
               int fail = -1) {
  Texts texts;
  v1::CreateMissionRequest demo = request;  // as the demo's configuration: minutes from 08:00
  demo.mutable_config()->set_time_unit(v1::MINUTE);
  demo.mutable_config()->set_start_clock_time("08:00");
  absl::StatusOr<std::unique_ptr<TestMission>> made = MakeMission(demo);
  EXPECT_TRUE(made.ok()) << made.status();
  if (!made.ok()) return texts;
  TestMission& m = **made;
  {
    // At 08:00, a preview of Vent1 by 09:10: it fits the nominal durations, not the longest
    // (a contingent mission's refusal explains dynamic controllability).
    v1::AddGoalRequest g;
    g.set_literal("(sampled vent1)");
    g.set_policy(v1::EARLIEST_START);
    *g.mutable_window()->mutable_latest() = Tk(70 * kMinute);
    g.set_dry_run(true);
    v1::AddGoalResponse resp;
    texts.Add(m->AddGoal(g, &resp), "AddGoal 09:10");
    texts.Add(resp, "AddGoalResponse 09:10");
  }
  std::multimap<int64_t, int> running;  // end time -> step
  std::map<int, int64_t> report_at;     // step -> when its end is reported
  std::set<int> failing;                // steps that fail instead of ending
  size_t seen = 0;
  int starts = 0;
  bool at_1130 = false;
  while (m->running() && m->now() <= 800 * kMinute) {
    for (; seen < m.events.size(); ++seen) {
      const v1::MissionEvent& e = m.events[seen];
      if (!e.has_decision()) continue;
      const v1::DispatchDecision& d = e.decision();
      if (d.action() != v1::DISPATCH || d.happening() != v1::START || !d.has_min_duration()) continue;
      const bool sample = d.label().find("sample") != std::string::npos;
      const int64_t dur = Tk(d.min_duration()) * (sample ? 120 : transit_percent) / 100;
      if (starts == fail) failing.insert(d.step());
      running.emplace(Tk(d.at()) + dur, d.step());
      if (starts++ == late_report) report_at[d.step()] = Tk(d.at()) + dur + 30 * kMinute;
    }
    const int64_t next = m->next_tick_time();
    std::vector<std::pair<int, google::protobuf::Duration>> due;
    for (auto it = running.begin(); it != running.end() && it->first < next;) {
      if (auto r = report_at.find(it->second); r != report_at.end() && r->second >= next) {
        ++it;
        continue;
      }
      due.emplace_back(it->second, Tk(it->first));
      it = running.erase(it);
    }
    std::vector<std::pair<int, google::protobuf::Duration>> ends;
    for (const auto& [step, at] : due) {
      if (!failing.contains(step)) {
        ends.emplace_back(step, at);
        continue;
      }
      v1::ReportObservationRequest report;
      v1::Observation* o = report.add_observations();
      o->set_kind(v1::OBSERVED_FAILED);
      o->set_step(step);
      *o->mutable_at() = at;
      texts.Add(m->Observe(report).status(), "Observe failure");
    }
    ReportEnds(m, ends);
    if (!at_1130 && next > 210 * kMinute) {
      at_1130 = true;
      // A goal that cannot be met, a preview, the paper's goal, and reports that are refused.
      for (const char* latest : {"", "11:35"}) {
        v1::AddGoalRequest g;
        g.set_literal("(sampled vent1)");
        g.set_policy(v1::EARLIEST_START);
        if (std::string(latest) == "11:35") {
          *g.mutable_window()->mutable_latest() = Tk(215 * kMinute);
          g.set_dry_run(true);
        }
        v1::AddGoalResponse resp;
        const absl::Status st = m->AddGoal(g, &resp);
        texts.Add(st, std::string("AddGoal ") + latest);
        texts.Add(resp, std::string("AddGoalResponse ") + latest);
        if (!st.ok() || std::string(latest) == "11:35") continue;
        // Its window changed (previewed, then a deadline it cannot meet), and a cancel previewed.
        for (const int64_t by : {int64_t{360}, int64_t{215}}) {
          v1::ChangeGoalRequest c;
          c.set_goal_id(resp.goal().id());
          *c.mutable_window()->mutable_latest() = Tk(by * kMinute);
          c.set_dry_run(by == 360);
          v1::ChangeGoalResponse cr;
          texts.Add(m->ChangeGoal(c, &cr), "ChangeGoal");
          texts.Add(cr, "ChangeGoalResponse");
        }
        v1::CancelGoalRequest cancel;
        cancel.set_goal_id(resp.goal().id());
        cancel.set_dry_run(true);
        v1::CancelGoalResponse cr;
        texts.Add(m->CancelGoal(cancel, &cr), "CancelGoal");
        texts.Add(cr, "CancelGoalResponse");
      }
      v1::AddGoalRequest early;
      early.set_literal("(sampled vent1)");
      *early.mutable_window()->mutable_earliest() = Tk(710 * kMinute);
      *early.mutable_window()->mutable_latest() = Tk(715 * kMinute);
      v1::AddGoalResponse resp;
      texts.Add(m->AddGoal(early, &resp), "AddGoal late vent1");
      texts.Add(resp, "AddGoalResponse late vent1");
      v1::ReportObservationRequest bad;
      v1::Observation* o = bad.add_observations();
      o->set_kind(v1::OBSERVED_ENDED);
      o->set_step(1);
      *o->mutable_at() = Tk(m->now() + 90 * kMinute);
      texts.Add(m->Observe(bad).status(), "Observe ahead");
      const v1::PlanInfo plan = m.Plan();
      for (const v1::StepInfo& st : plan.steps()) {
        if (st.kind() == v1::ACTION && st.status() == v1::PLANNED) o->set_step(st.id());
      }
      *o->mutable_at() = Tk(m->now());
      texts.Add(m->Observe(bad).status(), "Observe not started");
      // A fact that contradicts the plan: Vent2's sample seen lost.
      v1::ReportObservationRequest fact;
      v1::Observation* f = fact.add_observations();
      f->set_kind(v1::OBSERVED_FACT);
      f->set_fact("(not (sampled vent2))");
      *f->mutable_at() = Tk(m->now());
      texts.Add(m->Observe(fact).status(), "Observe fact");
    }
    m->AdvanceTo(next);
  }
  EXPECT_FALSE(m->running());
  for (const v1::MissionEvent& e : m.events) texts.Add(e, "event " + std::to_string(e.sequence()));
  v1::ListGoalsResponse goals;
  m->ListGoals(&goals);
  texts.Add(goals, "ListGoals");
  texts.Add(m.Plan(), "GetPlan");
  v1::MissionInfo info;
  m->FillInfo(&info);
  texts.Add(info, "GetMission");
  return texts;
}

TEST(TimeText, ANoisyMissionWritesNoRawTicks) {
  // Transits 110% (ends off the plan, repaired; the return ends after the mission closes),
  // a late report of the third step's end.
  RunNoisy(Experiment12h(/*contingent=*/false), 110, 2).ExpectNoTicks();
  // Transits 95%: ends earlier than planned.
  RunNoisy(Experiment12h(/*contingent=*/false), 95, 4).ExpectNoTicks();
  // Contingent durations: the refusals explain dynamic controllability.
  RunNoisy(Experiment12h(/*contingent=*/true), 105, 1).ExpectNoTicks();
  // A transit that fails (the fourth step), transits 100%.
  RunNoisy(Experiment12h(/*contingent=*/false), 100, -1, 3).ExpectNoTicks();
  // Transits up to 290%: a mission that starts with what can be guaranteed, Vent2 AT_RISK.
  v1::CreateMissionRequest risky = Experiment12h(/*contingent=*/true);
  risky.mutable_config()->mutable_contingent_durations(0)->set_max_percent(290);
  RunNoisy(risky, 150, 0).ExpectNoTicks();
}

}  // namespace
}  // namespace sextant::server::hostile::time_text_scan
