#include "report/trial_graph.h"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <numeric>

#include "harness/skill.h"
#include "report/svg.h"

namespace lipbench::report {

namespace {

/// Adds an edge unless it is a self-loop, names a missing node or is there already.
void add_edge(TrialGraph& graph, GraphEdge edge) {
  const int n = static_cast<int>(graph.nodes.size());
  if (edge.from == edge.to || edge.from < 1 || edge.to < 1 || edge.from > n || edge.to > n) return;
  const bool present = std::any_of(graph.edges.begin(), graph.edges.end(), [&](const GraphEdge& e) {
    return e.from == edge.from && e.to == edge.to;
  });
  if (!present) graph.edges.push_back(edge);
}

void mark_execution(GraphNode& node, const TimelineEntry& entry) {
  node.robot = entry.robot;
  node.step = entry.step;
  node.status = entry.succeeded ? NodeStatus::succeeded : NodeStatus::failed;
  node.reason = entry.reason;
}

/// LiP-LLM's graph from its trace; nullopt when the trace has no skill list.
std::optional<TrialGraph> planner_graph(const TrialView& trial) {
  const nlohmann::json* skills = nullptr;
  const nlohmann::json* dependencies = nullptr;
  bool unparseable = false;
  for (const auto& event : trial.trace) {
    if (!event.is_object()) continue;
    const std::string kind = event.value("event", "");
    if (kind == "skill_list") skills = &event;
    if (kind == "dependencies") dependencies = &event;
    if (kind == "dependencies_unparseable") unparseable = true;
  }
  if (!skills || !skills->contains("skills") || !(*skills)["skills"].is_array())
    return std::nullopt;
  TrialGraph graph;
  graph.from_planner = true;
  // The planner numbers the non-idle skills of its list: those are the graph's nodes.
  for (const auto& s : (*skills)["skills"]) {
    GraphNode node;
    node.skill = s.is_string() ? s.get<std::string>() : s.dump();
    if (is_idle_skill(node.skill)) continue;
    node.id = static_cast<int>(graph.nodes.size()) + 1;
    graph.nodes.push_back(node);
  }
  if (dependencies && dependencies->contains("edges")) {
    for (const auto& e : (*dependencies)["edges"]) {
      if (e.is_array() && e.size() == 2 && e[0].is_number_integer() && e[1].is_number_integer()) {
        add_edge(graph, {e[0].get<int>(), e[1].get<int>(), EdgeKind::planner});
      }
    }
    if (dependencies->value("cycle", false)) {
      graph.note = "the planner's last dependency answer has a cycle; it was not executed";
    }
  } else {
    graph.note = unparseable ? "the planner's dependency answer could not be parsed"
                             : "the planner recorded no dependency edges";
  }
  // Which robot executed which node: the allocation events, matched to the timeline.
  for (const auto& event : trial.trace) {
    if (!event.is_object() || event.value("event", "") != "allocation") continue;
    const int step = event.value("step", 0);
    // A named copy: items() of the temporary that value() returns would dangle in the loop.
    const nlohmann::json assignment = event.value("assignment", nlohmann::json::object());
    for (const auto& [robot, a] : assignment.items()) {
      const int id = a.value("node", 0);
      if (id < 1 || id > static_cast<int>(graph.nodes.size())) continue;
      GraphNode& node = graph.nodes[id - 1];
      node.robot = robot;
      node.step = step;
      for (const auto& entry : trial.timeline) {
        if (entry.robot == robot && entry.step == step && entry.skill == node.skill) {
          mark_execution(node, entry);
        }
      }
    }
  }
  return graph;
}

/// The objects a skill touches: the one it moves and a target that is an object.
std::set<std::string> touched_objects(const std::string& skill_text,
                                      const std::set<std::string>& objects) {
  auto skill = parse_skill(skill_text);
  if (!skill || skill->is_idle()) return {};
  std::set<std::string> out{skill->object};
  if (objects.count(skill->target)) out.insert(skill->target);
  return out;
}

// Layout constants of the graph picture [px].
constexpr double kFont = 12;
constexpr double kNodeHeight = 40;
constexpr double kLayerGap = 44;
constexpr double kNodeGap = 20;
constexpr double kMargin = 16;

/// Layer of each node (index): 0 for roots, else one below its deepest predecessor. Nodes on a
/// cycle (a rejected planner graph) go one below every node placed before them.
std::vector<int> layers(const TrialGraph& g) {
  const std::size_t n = g.nodes.size();
  std::vector<int> layer(n, 0), indegree(n, 0);
  std::vector<std::vector<int>> out(n);
  for (const auto& e : g.edges) {
    out[e.from - 1].push_back(e.to - 1);
    ++indegree[e.to - 1];
  }
  std::vector<bool> placed(n, false);
  std::vector<int> ready;
  for (std::size_t i = 0; i < n; ++i) {
    if (indegree[i] == 0) ready.push_back(static_cast<int>(i));
  }
  std::size_t done = 0;
  while (done < n) {
    if (ready.empty()) {  // a cycle: release the lowest unplaced node
      int deepest = 0;
      for (std::size_t i = 0; i < n; ++i) {
        if (placed[i]) deepest = std::max(deepest, layer[i] + 1);
      }
      for (std::size_t i = 0; i < n; ++i) {
        if (!placed[i]) {
          layer[i] = std::max(layer[i], deepest);
          ready.push_back(static_cast<int>(i));
          indegree[i] = 0;
          break;
        }
      }
    }
    const int v = ready.back();
    ready.pop_back();
    if (placed[v]) continue;
    placed[v] = true;
    ++done;
    for (int w : out[v]) {
      if (placed[w]) continue;
      layer[w] = std::max(layer[w], layer[v] + 1);
      if (--indegree[w] == 0) ready.push_back(w);
    }
  }
  return layer;
}

std::string node_style(NodeStatus status) {
  switch (status) {
    case NodeStatus::succeeded:
      return " fill=\"#e8f1fb\" stroke=\"#1f77b4\" stroke-width=\"1.5\"";
    case NodeStatus::failed:
      return " fill=\"#fde8e8\" stroke=\"#d62728\" stroke-width=\"2.5\"";
    case NodeStatus::not_executed:
      break;
  }
  return " fill=\"#ffffff\" stroke=\"#888888\" stroke-width=\"1.2\" stroke-dasharray=\"4 3\"";
}

std::string node_heading(const GraphNode& node) {
  std::string text = std::to_string(node.id);
  if (node.robot.empty()) return text + " · not executed";
  text += " · " + node.robot + " · step " + std::to_string(node.step);
  if (node.status == NodeStatus::failed) text += " · FAILED";
  return text;
}

std::string dot_quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "\"";
}

}  // namespace

std::string to_string(EdgeKind kind) {
  switch (kind) {
    case EdgeKind::robot:
      return "robot";
    case EdgeKind::object:
      return "object";
    case EdgeKind::planner:
      break;
  }
  return "planner";
}

std::string to_string(NodeStatus status) {
  switch (status) {
    case NodeStatus::succeeded:
      return "succeeded";
    case NodeStatus::failed:
      return "failed";
    case NodeStatus::not_executed:
      break;
  }
  return "not executed";
}

TrialGraph timeline_graph(const std::vector<TimelineEntry>& timeline,
                          const std::set<std::string>& objects) {
  std::vector<const TimelineEntry*> executed;
  for (const auto& e : timeline) {
    if (!is_idle_skill(e.skill)) executed.push_back(&e);
  }
  // In the order the skills started (the timeline holds them in the order they ended).
  std::stable_sort(executed.begin(), executed.end(), [](const auto* a, const auto* b) {
    return std::tie(a->start, a->step, a->robot) < std::tie(b->start, b->step, b->robot);
  });
  TrialGraph graph;
  for (const auto* e : executed) {
    GraphNode node;
    node.id = static_cast<int>(graph.nodes.size()) + 1;
    node.skill = e->skill;
    mark_execution(node, *e);
    graph.nodes.push_back(node);
  }
  // Edges only from an earlier node to a later one, so the graph is acyclic.
  std::map<std::string, int> last_of_robot;
  for (std::size_t j = 0; j < executed.size(); ++j) {
    const int to = static_cast<int>(j) + 1;
    if (auto it = last_of_robot.find(executed[j]->robot); it != last_of_robot.end()) {
      add_edge(graph, {it->second, to, EdgeKind::robot});
    }
    last_of_robot[executed[j]->robot] = to;
    for (const auto& object : touched_objects(executed[j]->skill, objects)) {
      for (std::size_t i = j; i-- > 0;) {
        if (executed[i]->end > executed[j]->start) continue;  // still running: no ordering
        if (!touched_objects(executed[i]->skill, objects).count(object)) continue;
        add_edge(graph, {static_cast<int>(i) + 1, to, EdgeKind::object});
        break;
      }
    }
  }
  return graph;
}

TrialGraph trial_graph(const TrialView& trial) {
  if (auto graph = planner_graph(trial)) return std::move(*graph);
  TrialGraph graph = timeline_graph(trial.timeline, trial.objects);
  graph.note = trial.timeline.empty()
                   ? "no skill was executed (or the record was written without its timeline)"
                   : "derived from the executed timeline: each robot's order and object hand-offs";
  return graph;
}

std::string graph_to_dot(const TrialGraph& graph, const std::string& name) {
  std::string out = "digraph " + dot_quote(name) + " {\n";
  out +=
      "  graph [rankdir=TB];\n  node [shape=box, style=\"rounded,filled\", "
      "fontname=\"monospace\"];\n";
  if (!graph.note.empty()) out += "  label=" + dot_quote(graph.note) + ";\n";
  for (const auto& node : graph.nodes) {
    std::string label = node_heading(node) + "\n" + node.skill;
    if (node.status == NodeStatus::failed && !node.reason.empty()) label += "\n" + node.reason;
    const char* colours = node.status == NodeStatus::failed ? "color=red, fillcolor=\"#fde8e8\""
                          : node.status == NodeStatus::succeeded
                              ? "color=\"#1f77b4\", fillcolor=\"#e8f1fb\""
                              : "color=gray, fillcolor=white, style=\"rounded,dashed\"";
    out += fmt::format("  n{} [label={}, {}];\n", node.id, dot_quote(label), colours);
  }
  for (const auto& e : graph.edges) {
    out += fmt::format("  n{} -> n{}{};\n", e.from, e.to,
                       e.kind == EdgeKind::robot    ? " [style=dashed, color=gray]"
                       : e.kind == EdgeKind::object ? " [color=\"#555555\"]"
                                                    : "");
  }
  return out + "}\n";
}

std::string graph_to_svg(const TrialGraph& graph, const std::string& title) {
  const std::vector<int> layer = layers(graph);
  const int layer_count =
      graph.nodes.empty() ? 0 : *std::max_element(layer.begin(), layer.end()) + 1;
  // Nodes of each layer, ordered by the mean position of their predecessors (then by id).
  std::vector<std::vector<int>> rows(layer_count);
  std::vector<double> position(graph.nodes.size(), 0);
  for (int l = 0; l < layer_count; ++l) {
    std::vector<std::pair<double, int>> order;
    for (std::size_t i = 0; i < graph.nodes.size(); ++i) {
      if (layer[i] != l) continue;
      double sum = 0;
      int count = 0;
      for (const auto& e : graph.edges) {
        if (e.to - 1 == static_cast<int>(i) && layer[e.from - 1] < l) {
          sum += position[e.from - 1];
          ++count;
        }
      }
      order.emplace_back(count ? sum / count : static_cast<double>(i), static_cast<int>(i));
    }
    std::stable_sort(order.begin(), order.end());
    for (std::size_t k = 0; k < order.size(); ++k) {
      rows[l].push_back(order[k].second);
      position[order[k].second] = static_cast<double>(k);
    }
  }
  std::size_t widest_text = 12;
  std::size_t widest_row = 1;
  for (const auto& node : graph.nodes) {
    widest_text = std::max({widest_text, char_count(node.skill), char_count(node_heading(node))});
  }
  for (const auto& row : rows) widest_row = std::max(widest_row, row.size());
  const double node_width =
      std::min(monospace_width(std::min<std::size_t>(widest_text, 56), kFont) + 16, 420.0);
  const double note_height = graph.note.empty() ? 0 : 22;
  const double width = std::max(
      2 * kMargin + static_cast<double>(widest_row) * (node_width + kNodeGap) - kNodeGap, 320.0);
  const double height =
      2 * kMargin + note_height + std::max(1, layer_count) * (kNodeHeight + kLayerGap) - kLayerGap;
  Svg svg(width, height, "dependency-graph", title);
  if (!graph.note.empty()) {
    svg.text(kMargin, kMargin + 12, graph.note,
             " font-size=\"12\" fill=\"#555555\" font-style=\"italic\"");
  }
  // Centre of each node's box.
  std::vector<double> cx(graph.nodes.size()), top(graph.nodes.size());
  for (int l = 0; l < layer_count; ++l) {
    const double row_width =
        static_cast<double>(rows[l].size()) * (node_width + kNodeGap) - kNodeGap;
    const double left = (width - row_width) / 2;
    for (std::size_t k = 0; k < rows[l].size(); ++k) {
      const int i = rows[l][k];
      cx[i] = left + static_cast<double>(k) * (node_width + kNodeGap) + node_width / 2;
      top[i] = kMargin + note_height + l * (kNodeHeight + kLayerGap);
    }
  }
  if (graph.nodes.empty()) {
    svg.text(width / 2, kMargin + note_height + 24, "no skills",
             " font-size=\"13\" fill=\"#555555\"", Anchor::middle);
  }
  for (const auto& e : graph.edges) {
    const int a = e.from - 1, b = e.to - 1;
    const double x1 = cx[a], y1 = top[a] + kNodeHeight, x2 = cx[b], y2 = top[b] - 6;
    const bool upward = y2 <= y1;  // an edge of a cycle, drawn back up
    const double bend = upward ? 60 : std::max(16.0, (y2 - y1) / 2);
    const std::string d =
        fmt::format("M {} {} C {} {} {} {} {} {}", number(x1), number(y1), number(x1),
                    number(y1 + bend), number(x2), number(y2 - bend), number(x2), number(y2));
    const std::string colour = e.kind == EdgeKind::robot ? "#999999" : "#444444";
    svg.begin_group("edge " + to_string(e.kind),
                    fmt::format("{} -> {} ({})", e.from, e.to, to_string(e.kind)),
                    attribute("data-from", std::to_string(e.from)) +
                        attribute("data-to", std::to_string(e.to)));
    svg.path(d, " fill=\"none\" stroke=\"" + colour + "\" stroke-width=\"1.4\"" +
                    (e.kind == EdgeKind::robot ? " stroke-dasharray=\"5 3\"" : ""));
    svg.path(fmt::format("M {} {} L {} {} L {} {} Z", number(x2 - 4.5), number(y2 - 1),
                         number(x2 + 4.5), number(y2 - 1), number(x2), number(y2 + 6)),
             " fill=\"" + colour + "\"");
    svg.end_group();
  }
  const int text_chars = static_cast<int>((node_width - 12) / monospace_width(1, kFont));
  for (std::size_t i = 0; i < graph.nodes.size(); ++i) {
    const GraphNode& node = graph.nodes[i];
    std::string tooltip = fmt::format("{}. {} — {}", node.id, node.skill, to_string(node.status));
    if (!node.robot.empty()) tooltip += fmt::format(" ({}, step {})", node.robot, node.step);
    if (!node.reason.empty()) tooltip += ": " + node.reason;
    svg.begin_group("node " + std::string(node.status == NodeStatus::succeeded ? "succeeded"
                                          : node.status == NodeStatus::failed  ? "failed"
                                                                               : "not-executed"),
                    tooltip, attribute("data-node", std::to_string(node.id)));
    const double x = cx[i] - node_width / 2;
    svg.rect(x, top[i], node_width, kNodeHeight, node_style(node.status), 6);
    svg.text(x + 6, top[i] + 15, truncate(node_heading(node), text_chars),
             std::string(kMonospaceFont) + " font-size=\"11\" fill=\"" +
                 (node.status == NodeStatus::failed ? "#b00000" : "#555555") + "\"");
    svg.text(x + 6, top[i] + 32, truncate(node.skill, text_chars),
             std::string(kMonospaceFont) + " font-size=\"12\" fill=\"#111111\"");
    svg.end_group();
  }
  return svg.str();
}

}  // namespace lipbench::report
