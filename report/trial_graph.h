#pragma once
// The dependency graph of a trial (docs/report.md): nodes are skills with the robot that executed
// them and the step, edges are dependencies, failed skills are marked. A planner that builds a
// graph (LiP-LLM: the skill list and the accepted dependency edges of its trace) gives its own
// graph; for any other planner the graph is derived from the executed timeline: each robot's
// skills in order, and for each object a skill touches (moves, or places something on or in) an
// edge from the last earlier skill that touched it. Rendered as Graphviz DOT and as SVG.

#include <string>
#include <vector>

#include "report/trial_view.h"

namespace lipbench::report {

/// What became of a node's skill.
enum class NodeStatus { succeeded, failed, not_executed };

/// One skill of the graph.
struct GraphNode {
  int id = 0;         ///< 1-based, as the planner numbers its skill list
  std::string skill;  ///< canonical skill text
  std::string robot;  ///< the robot that executed it; empty when not executed
  int step = 0;       ///< the step it started in; 0 when not executed
  NodeStatus status = NodeStatus::not_executed;
  std::string reason;  ///< why it failed; empty otherwise
};

/// Why an edge exists.
enum class EdgeKind {
  planner,  ///< the planner's own dependency (LiP-LLM's edges i -> j)
  robot,    ///< derived: the same robot executed `from` and then `to`
  object,   ///< derived: `to` touches an object that `from` touched before it
};

/// A dependency: `to` depends on `from` (node ids).
struct GraphEdge {
  int from = 0;
  int to = 0;
  EdgeKind kind = EdgeKind::planner;
  bool operator==(const GraphEdge&) const = default;
};

/// A trial's dependency graph. Node ids are 1..nodes.size() in order; every edge names two of them
/// and no edge appears twice.
struct TrialGraph {
  std::vector<GraphNode> nodes;
  std::vector<GraphEdge> edges;
  bool from_planner = false;  ///< true: the planner's graph; false: derived from the timeline
  std::string note;           ///< a remark shown with the graph (e.g. "the planner found a cycle")
};

/// The graph of a trial: the planner's when its trace has one (a "skill_list" event and a
/// "dependencies" event), else derived from the timeline.
TrialGraph trial_graph(const TrialView& trial);

/// The graph derived from an executed timeline (stay() and done() left out); `objects` are the
/// object names of the world (a skill target not among them is a spot or an area).
TrialGraph timeline_graph(const std::vector<TimelineEntry>& timeline,
                          const std::set<std::string>& objects);

/// "planner", "robot" or "object".
std::string to_string(EdgeKind kind);
/// "succeeded", "failed" or "not executed".
std::string to_string(NodeStatus status);

/// The graph as a Graphviz digraph named `name` (escaped): one node statement per node (label:
/// number, skill, robot and step; failed nodes red), one edge statement per edge.
std::string graph_to_dot(const TrialGraph& graph, const std::string& name);

/// The graph as an SVG document, laid out in layers from the roots down (a node sits one layer
/// below its deepest predecessor). Each node is a <g class="node ..."> and each edge a
/// <g class="edge ...">, with tooltips; `title` labels the picture.
std::string graph_to_svg(const TrialGraph& graph, const std::string& title);

}  // namespace lipbench::report
