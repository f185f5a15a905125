// The plan timeline SVG (`sextant plan svg`), from hand-made PlanInfo messages.

#include "clients/cli/plan_svg.h"

#include <limits>
#include <string>

#include "absl/strings/str_format.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace sextant::cli {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

constexpr int64_t kInf = std::numeric_limits<int64_t>::max() / 4;  // the server's "no bound"

// Minutes from 08:00, 1000 ticks a minute, as the AUV missions.
MissionClock AuvClock() {
  MissionClock c;
  c.unit_seconds = 60;
  c.start_minutes = 8 * 60;
  return c;
}

// Ticks of that clock (60 ms each) as the API's Duration.
google::protobuf::Duration T(int64_t ticks) { return MissionClock::D(ticks * 60'000'000); }

v1::StepInfo* AddAction(v1::PlanInfo* p, int id, const std::string& label, int64_t start_lb,
                        int64_t start_ub, int64_t duration, v1::Policy policy) {
  v1::StepInfo* s = p->add_steps();
  s->set_id(id);
  s->set_kind(v1::ACTION);
  s->set_label(label);
  s->set_status(v1::PLANNED);
  *s->mutable_start_lb() = T(start_lb);
  if (start_ub < kInf / 2) *s->mutable_start_ub() = T(start_ub);
  *s->mutable_end_lb() = T(start_lb + duration);
  if (start_ub < kInf / 2) *s->mutable_end_ub() = T(start_ub + duration);
  *s->mutable_min_duration() = T(duration);
  *s->mutable_max_duration() = T(duration);
  s->mutable_policy()->set_policy(policy);
  return s;
}

// The AUV mission at 09:30: the first dive done, the second under way, the return deferred.
v1::PlanInfo AuvPlan() {
  v1::PlanInfo p;
  p.set_version(3);
  *p.mutable_now() = T(90'000);
  p.set_policy_search("paper");
  v1::StepInfo* go1 = AddAction(&p, 1, "(go auv1 surface vent1)", 0, 0, 60'000, v1::EARLIEST_START);
  *go1->mutable_started_at() = T(0);
  *go1->mutable_ended_at() = T(60'000);
  go1->set_status(v1::FINISHED);
  v1::StepInfo* go2 = AddAction(&p, 2, "(go auv1 vent1 vent2)", 60'001, 60'001, 65'000, v1::EARLIEST_START);
  *go2->mutable_started_at() = T(60'001);
  go2->set_status(v1::STARTED);
  AddAction(&p, 3, "(go auv1 vent2 vent1)", 136'003, 595'000, 65'000, v1::LATEST_START)
      ->mutable_policy()
      ->set_explanation("LATEST_START from goal (at auv1 surface)");
  v1::StepInfo* g = p.add_steps();
  g->set_id(4);
  g->set_kind(v1::GOAL);
  g->set_label("goal (at auv1 surface)");
  *g->mutable_start_lb() = T(261'004);
  *g->mutable_start_ub() = T(720'000);
  *g->mutable_end_lb() = T(261'004);
  g->mutable_policy()->set_policy(v1::LATEST_START);
  return p;
}

// The x coordinate the renderer gives time t (the label column is 290 px, 20 px right margin).
double X(int64_t t, int64_t horizon, int width) {
  return 290 + static_cast<double>(t) * (width - 290 - 20) / static_cast<double>(horizon);
}

TEST(PlanSvg, IsOneSvgDocumentWithARowPerActionAndGoal) {
  const std::string svg = PlanSvg(AuvPlan(), AuvClock());
  EXPECT_THAT(svg, ::testing::StartsWith("<svg xmlns=\"http://www.w3.org/2000/svg\""));
  EXPECT_THAT(svg, ::testing::EndsWith("</svg>\n"));
  EXPECT_THAT(svg, HasSubstr("<g class=\"step proactive\" id=\"step-1\">"));
  EXPECT_THAT(svg, HasSubstr("<g class=\"step proactive\" id=\"step-2\">"));
  EXPECT_THAT(svg, HasSubstr("<g class=\"step deferred\" id=\"step-3\">"));
  EXPECT_THAT(svg, HasSubstr("<g class=\"goal\" id=\"step-4\">"));
  EXPECT_THAT(svg, HasSubstr("plan version 3 (paper), now 09:30"));
  // Clock labels on the axis, no unbounded times leaking into coordinates or text.
  EXPECT_THAT(svg, HasSubstr(">08:00</text>"));
  EXPECT_THAT(svg, HasSubstr(">20:00</text>"));
  EXPECT_THAT(svg, Not(HasSubstr("nan")));
  EXPECT_THAT(svg, Not(HasSubstr("e+")));
}

TEST(PlanSvg, DrawsExecutedPartsWindowsAndTheLatestTimes) {
  const std::string svg = PlanSvg(AuvPlan(), AuvClock());
  const int64_t horizon = 720'000;  // the goal window's end is the latest finite time
  // The finished dive: executed over 08:00-09:00.
  EXPECT_THAT(svg, HasSubstr(absl::StrFormat("<rect class=\"executed\" x=\"%.1f\" y=\"63.0\" width=\"%.1f\"",
                                             X(0, horizon, 1100), X(60'000, horizon, 1100) - X(0, horizon, 1100))));
  // The running one: executed up to now, and it may end in its end window.
  EXPECT_THAT(svg, HasSubstr(absl::StrFormat("<rect class=\"executed\" x=\"%.1f\" y=\"87.0\" width=\"%.1f\"",
                                             X(60'001, horizon, 1100),
                                             X(90'000, horizon, 1100) - X(60'001, horizon, 1100))));
  // The deferred return: its start window 10:16..17:55 and its dashed latest bar from 17:55.
  EXPECT_THAT(svg, HasSubstr(absl::StrFormat("<rect class=\"window\" x=\"%.1f\"", X(136'003, horizon, 1100))));
  EXPECT_THAT(svg, HasSubstr(absl::StrFormat("<rect class=\"latest\" x=\"%.1f\"", X(595'000, horizon, 1100))));
  EXPECT_THAT(svg, HasSubstr("start 10:16..17:55"));
  EXPECT_THAT(svg, HasSubstr("deferred: LATEST_START from goal (at auv1 surface)"));
  // Colours are inline attributes (no CSS), so every renderer shows them: proactive green, deferred
  // orange.
  EXPECT_THAT(svg, ::testing::MatchesRegex(".*<rect class=\"executed\" [^>]* fill=\"#2e8b57\"/>.*"));
  EXPECT_THAT(svg, ::testing::MatchesRegex(".*<rect class=\"latest\" [^>]* stroke=\"#e07b00\" stroke-dasharray=\"4 3\"/>.*"));
  EXPECT_THAT(svg, Not(HasSubstr("<style>")));
  EXPECT_THAT(svg, Not(HasSubstr("opacity")));
  // Now.
  EXPECT_THAT(svg, HasSubstr(absl::StrFormat("<line class=\"now\" x1=\"%.1f\"", X(90'000, horizon, 1100))));
  EXPECT_THAT(svg, HasSubstr(">now 09:30</text>"));
}

TEST(PlanSvg, EscapesLabelsAndHandlesAnEmptyPlan) {
  v1::PlanInfo p;
  AddAction(&p, 1, "(go a<b \"c\" & d)", 0, kInf, 10, v1::POLICY_UNSPECIFIED);
  const std::string svg = PlanSvg(p, MissionClock{});
  EXPECT_THAT(svg, HasSubstr("(go a&lt;b &quot;c&quot; &amp; d)"));
  EXPECT_THAT(svg, Not(HasSubstr("a<b")));
  EXPECT_THAT(svg, HasSubstr("<g class=\"step nopolicy\" id=\"step-1\">"));
  // No clock time: times from the origin.
  EXPECT_THAT(svg, HasSubstr(">+0:00:00</text>"));

  const std::string empty = PlanSvg(v1::PlanInfo{}, AuvClock());
  EXPECT_THAT(empty, HasSubstr("no actions in the plan"));
  EXPECT_THAT(empty, ::testing::EndsWith("</svg>\n"));
}

TEST(PlanSvg, SameInputSameBytesAndWidthIsHonoured) {
  PlanSvgOptions o;
  o.width = 800;
  o.title = "AUV <experiment>";
  const std::string a = PlanSvg(AuvPlan(), AuvClock(), o);
  EXPECT_EQ(a, PlanSvg(AuvPlan(), AuvClock(), o));
  EXPECT_THAT(a, HasSubstr("width=\"800\""));
  EXPECT_THAT(a, HasSubstr(">AUV &lt;experiment&gt;</text>"));
  EXPECT_THAT(a, HasSubstr(absl::StrFormat("<line class=\"now\" x1=\"%.1f\"", X(90'000, 720'000, 800))));
}

}  // namespace
}  // namespace sextant::cli
