// Gantt charts: one lane per robot (idle robots of the environment included), one bar per
// executed skill, stay() as gaps, failures and collisions marked with their reasons, the trial's
// own failure as a caption, and well-formed XML.

#include "report/gantt.h"

#include <gtest/gtest.h>

#include "tests/report/report_test_support.h"

namespace lipbench::report {
namespace {

using testing::lip_llm_record;
using testing::parse_xml;
using testing::roco_record;

GanttInput input_of(const nlohmann::json& record, const std::vector<std::string>& robots) {
  auto view = parse_trial_view(record);
  if (!view) throw std::runtime_error(view.error().message);
  return gantt_input(*view, robots);
}

TEST(Gantt, OneLanePerRobotAndOneBarPerExecutedSkill) {
  const GanttInput input = input_of(roco_record(), {"robot1", "robot2", "mobile1"});
  const std::string svg = gantt_svg(input);
  const auto summary = parse_xml(svg, "gantt.svg");
  ASSERT_TRUE(summary.ok) << summary.error << "\n" << svg;
  EXPECT_EQ(summary.find("svg", "gantt").size(), 1u);
  const auto lanes = summary.find("g", "lane");
  ASSERT_EQ(lanes.size(), 3u);
  EXPECT_EQ(lanes[0].data.value("data-robot", ""), "robot1");
  EXPECT_EQ(lanes[2].data.value("data-robot", ""), "mobile1");  // idle all trial long
  const auto bars = summary.find("g", "bar");
  ASSERT_EQ(bars.size(), 5u);  // six entries, one of them stay()
  std::size_t robot2 = 0;
  for (const auto& b : bars) robot2 += b.data.value("data-robot", "") == "robot2";
  EXPECT_EQ(robot2, 3u);
  EXPECT_EQ(summary.find("g", "stay").size(), 1u);
  EXPECT_TRUE(summary.find("g", "failed").empty());
  EXPECT_TRUE(summary.find("g", "failure-note").empty());
}

TEST(Gantt, RobotsOnlyInTheTimelineGetLanesToo) {
  const auto summary = parse_xml(gantt_svg(input_of(roco_record(), {})));
  ASSERT_TRUE(summary.ok) << summary.error;
  EXPECT_EQ(summary.find("g", "lane").size(), 2u);
}

TEST(Gantt, FailedSkillsAreMarkedWithTheirReason) {
  const std::string svg = gantt_svg(input_of(lip_llm_record(), {"robot1", "robot2"}));
  const auto summary = parse_xml(svg);
  ASSERT_TRUE(summary.ok) << summary.error;
  EXPECT_EQ(summary.find("g", "bar").size(), 3u);
  EXPECT_EQ(summary.find("g", "bar failed").size(), 1u);
  EXPECT_EQ(summary.find("g", "failure-note").size(), 1u);  // the skill failure only, once
  EXPECT_NE(svg.find("out of reach &amp; &lt;not&gt; graspable"), std::string::npos);
}

TEST(Gantt, CollisionsAndTrialFailuresAreShown) {
  GanttInput input;
  input.robots = {"robot1", "robot2"};
  const std::string reason = "collision: robot1 and robot2 came within 0.05 m of each other";
  input.timeline = {
      {"robot1", "pick_and_place(red block, blue block)", 1, 0, 4.2, false, reason},
      {"robot2", "pick_and_place(green block, blue block)", 1, 0, 4.2, false, reason}};
  input.failure_kind = "collision";
  input.failure = reason;
  const auto collided = parse_xml(gantt_svg(input));
  ASSERT_TRUE(collided.ok) << collided.error;
  EXPECT_EQ(collided.find("g", "bar failed collision").size(), 2u);
  EXPECT_EQ(collided.find("g", "failure-note").size(), 2u);  // one per skill, no repeat

  GanttInput goal = input_of(roco_record(), {"robot1", "robot2"});
  goal.failure_kind = "goal";
  goal.failure = "goal not reached: red block on blue block";
  const std::string svg = gantt_svg(goal);
  EXPECT_EQ(parse_xml(svg).find("g", "failure-note").size(), 1u);
  EXPECT_NE(svg.find("Trial failed (goal): goal not reached"), std::string::npos);
}

TEST(Gantt, AnEmptyTimelineIsAValidPicture) {
  GanttInput input;
  input.failure_kind = "planner";
  input.failure = "no plan";
  const auto summary = parse_xml(gantt_svg(input));
  ASSERT_TRUE(summary.ok) << summary.error;
  EXPECT_TRUE(summary.find("g", "bar").empty());
}

TEST(TickStep, OneTwoOrFiveTimesAPowerOfTen) {
  EXPECT_DOUBLE_EQ(tick_step(25), 5);
  EXPECT_DOUBLE_EQ(tick_step(80), 10);
  EXPECT_DOUBLE_EQ(tick_step(130), 20);
  EXPECT_DOUBLE_EQ(tick_step(0.9), 0.2);
  EXPECT_DOUBLE_EQ(tick_step(0), 1);
}

}  // namespace
}  // namespace lipbench::report
