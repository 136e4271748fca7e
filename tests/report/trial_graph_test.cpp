// Dependency graphs: LiP-LLM's own graph from its trace (one node per non-idle skill of the list,
// one edge per accepted dependency, executions and failures matched from the allocation events),
// the graph derived from the timeline for planners without one, and the DOT and SVG renderings
// (one node and one edge element each, well-formed XML).

#include "report/trial_graph.h"

#include <gtest/gtest.h>

#include <regex>

#include "tests/report/report_test_support.h"

namespace lipbench::report {
namespace {

using testing::lip_llm_record;
using testing::parse_xml;
using testing::roco_record;

TrialView view_of(const nlohmann::json& record) {
  auto view = parse_trial_view(record);
  if (!view) throw std::runtime_error(view.error().message);
  return *view;
}

std::size_t count_matches(const std::string& text, const std::string& pattern) {
  const std::regex re(pattern);
  return static_cast<std::size_t>(
      std::distance(std::sregex_iterator(text.begin(), text.end(), re), std::sregex_iterator()));
}

TEST(TrialGraph, LipLlmGraphIsThePlannersAcceptedGraph) {
  const TrialGraph g = trial_graph(view_of(lip_llm_record()));
  EXPECT_TRUE(g.from_planner);
  ASSERT_EQ(g.nodes.size(), 3u);  // stay() is not a node
  EXPECT_EQ(g.nodes[1].skill, "pick_and_place(blue block, red block)");
  ASSERT_EQ(g.edges.size(), 1u);  // the cyclic first answer was rejected
  EXPECT_EQ(g.edges[0], (GraphEdge{1, 2, EdgeKind::planner}));
  EXPECT_EQ(g.nodes[0].status, NodeStatus::succeeded);
  EXPECT_EQ(g.nodes[0].robot, "robot1");
  EXPECT_EQ(g.nodes[0].step, 1);
  EXPECT_EQ(g.nodes[1].status, NodeStatus::failed);
  EXPECT_EQ(g.nodes[1].step, 2);
  EXPECT_NE(g.nodes[1].reason.find("out of reach"), std::string::npos);
  EXPECT_EQ(g.nodes[2].robot, "robot2");
  EXPECT_EQ(g.nodes[2].status, NodeStatus::succeeded);
}

TEST(TrialGraph, UnexecutedNodesStayUnexecuted) {
  nlohmann::json record = lip_llm_record();
  record["trace"].erase(record["trace"].size() - 1);  // drop the step 2 allocation
  const TrialGraph g = trial_graph(view_of(record));
  EXPECT_EQ(g.nodes[1].status, NodeStatus::not_executed);
  EXPECT_TRUE(g.nodes[1].robot.empty());
}

TEST(TrialGraph, WithoutAPlannerGraphItIsDerivedFromTheTimeline) {
  const TrialGraph g = trial_graph(view_of(roco_record()));
  EXPECT_FALSE(g.from_planner);
  // In start order: 1 r1 red, 2 r2 green, 3 r1 yellow->red, 4 r2 blue, 5 r2 green->yellow.
  ASSERT_EQ(g.nodes.size(), 5u);
  EXPECT_EQ(g.nodes[2].skill, "pick_and_place(yellow block, red block)");
  EXPECT_EQ(g.nodes[3].skill, "pick_and_place(blue block, top right corner)");
  const std::vector<GraphEdge> expected = {
      {1, 3, EdgeKind::robot},   // robot1's order (also the red block)
      {2, 4, EdgeKind::robot},   // robot2's order
      {4, 5, EdgeKind::robot},   // robot2's order
      {2, 5, EdgeKind::object},  // the green block moved again
      {3, 5, EdgeKind::object},  // onto the yellow block placed by 3
  };
  EXPECT_EQ(g.edges, expected);
}

TEST(TrialGraph, ObjectEdgesNeedTheEarlierSkillToHaveEnded) {
  // Both start at 0: no ordering between them, whatever they touch.
  const std::vector<TimelineEntry> timeline = {
      {"robot1", "pick_and_place(red block, middle)", 1, 0, 8, true, ""},
      {"robot2", "pick_and_place(blue block, red block)", 1, 0, 9, true, ""}};
  const TrialGraph g = timeline_graph(timeline, {"red block", "blue block"});
  EXPECT_EQ(g.nodes.size(), 2u);
  EXPECT_TRUE(g.edges.empty());
}

TEST(GraphToDot, OneStatementPerNodeAndPerEdge) {
  const TrialGraph g = trial_graph(view_of(roco_record()));
  const std::string dot = graph_to_dot(g, "exp1:A:G1-01:C1 \"roco\"");
  EXPECT_EQ(dot.rfind("digraph \"exp1:A:G1-01:C1 \\\"roco\\\"\" {", 0), 0u) << dot;
  EXPECT_EQ(count_matches(dot, R"(\n  n\d+ \[label=)"), g.nodes.size());
  EXPECT_EQ(count_matches(dot, R"(\n  n\d+ -> n\d+)"), g.edges.size());
  EXPECT_EQ(dot.back(), '\n');
}

TEST(GraphToDot, FailedNodesAreRedWithTheirReason) {
  const std::string dot = graph_to_dot(trial_graph(view_of(lip_llm_record())), "t");
  EXPECT_NE(dot.find("FAILED"), std::string::npos);
  EXPECT_NE(dot.find("color=red"), std::string::npos);
  EXPECT_NE(dot.find("out of reach & <not> graspable"), std::string::npos);
}

TEST(GraphToSvg, OneNodeElementPerSkillAndOneEdgeElementPerDependency) {
  for (const auto& record : {lip_llm_record(), roco_record()}) {
    const TrialGraph g = trial_graph(view_of(record));
    const std::string svg = graph_to_svg(g, "graph of " + record["planner"].get<std::string>());
    const auto summary = parse_xml(svg, "graph.svg");
    ASSERT_TRUE(summary.ok) << summary.error << "\n" << svg;
    EXPECT_EQ(summary.root, "svg");
    EXPECT_EQ(summary.find("svg", "dependency-graph").size(), 1u);
    EXPECT_EQ(summary.find("g", "node").size(), g.nodes.size());
    const auto edges = summary.find("g", "edge");
    ASSERT_EQ(edges.size(), g.edges.size());
    for (std::size_t i = 0; i < edges.size(); ++i) {
      EXPECT_EQ(edges[i].data.value("data-from", ""), std::to_string(g.edges[i].from));
      EXPECT_EQ(edges[i].data.value("data-to", ""), std::to_string(g.edges[i].to));
    }
  }
  const auto failed = parse_xml(graph_to_svg(trial_graph(view_of(lip_llm_record())), "t"));
  EXPECT_EQ(failed.find("g", "node failed").size(), 1u);
  EXPECT_EQ(failed.find("g", "node failed")[0].data.value("data-node", ""), "2");
}

TEST(GraphToSvg, ACyclicGraphStillRenders) {
  TrialGraph g;
  for (int i = 1; i <= 3; ++i) {
    GraphNode node;
    node.id = i;
    node.skill = "pick_and_place(red block, middle)";
    g.nodes.push_back(node);
  }
  g.edges = {{1, 2, EdgeKind::planner}, {2, 3, EdgeKind::planner}, {3, 1, EdgeKind::planner}};
  const auto summary = parse_xml(graph_to_svg(g, "cycle"));
  ASSERT_TRUE(summary.ok) << summary.error;
  EXPECT_EQ(summary.find("g", "node").size(), 3u);
  EXPECT_EQ(summary.find("g", "edge").size(), 3u);
}

TEST(GraphToSvg, AnEmptyGraphIsAValidPicture) {
  const auto summary = parse_xml(graph_to_svg(TrialGraph{}, "empty"));
  ASSERT_TRUE(summary.ok) << summary.error;
  EXPECT_TRUE(summary.find("g", "node").empty());
}

}  // namespace
}  // namespace lipbench::report
