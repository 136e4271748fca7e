#pragma once
// The dependency graph of LiP-LLM (paper §III-B): skills as nodes, an edge i -> j when skill j
// cannot start before skill i has finished. Parsing of the LLM's "i -> j" lines, cycle detection,
// root nodes and removal of finished nodes.

#include <set>
#include <string>
#include <utility>
#include <vector>

#include "util/result.h"

namespace lipbench::lip_llm {

/// A directed edge between 0-based node indices: `to` depends on `from`.
struct Edge {
  std::size_t from = 0;
  std::size_t to = 0;
  auto operator<=>(const Edge&) const = default;
};

/// Parses the dependency lines of an LLM answer for a skill list of `node_count` skills numbered
/// from 1. Reads after the last "Dependencies:" marker when there is one (else the whole text);
/// accepts "i -> j", "i->j", "i → j", with bullets, "skill"/"step" words and trailing punctuation;
/// "none" means no edges. Strict about indices: a number outside 1..node_count or a self-loop is an
/// error naming the line; text with neither an edge nor "none" is an error. Duplicates are merged.
Result<std::vector<Edge>> parse_dependency_edges(const std::string& text, std::size_t node_count);

/// A DAG over node indices with nodes removed as their skills finish.
class DependencyGraph {
 public:
  DependencyGraph(std::size_t node_count, std::vector<Edge> edges);

  /// True when the edges contain a directed cycle (checked over all nodes, removed or not).
  bool has_cycle() const;
  /// One cycle as node indices (first == last), empty when acyclic.
  std::vector<std::size_t> find_cycle() const;
  /// Remaining nodes none of whose predecessors remain, in increasing order.
  std::vector<std::size_t> roots() const;
  /// Removes a node and its edges; removing twice is a no-op.
  void remove(std::size_t node);
  /// True when every node has been removed.
  bool empty() const { return remaining_.empty(); }
  /// Nodes not yet removed.
  const std::set<std::size_t>& remaining() const { return remaining_; }
  const std::vector<Edge>& edges() const { return edges_; }

 private:
  std::size_t node_count_;
  std::vector<Edge> edges_;
  std::set<std::size_t> remaining_;
};

}  // namespace lipbench::lip_llm
