#include "planners/lip_llm/dependency_graph.h"

#include <algorithm>
#include <cctype>
#include <functional>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "util/strings.h"
#include "util/text_scanner.h"

namespace lipbench::lip_llm {

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

/// The two skill numbers of an edge line "[- ]i -> j[.]" (a bullet "-", "*" or "•"; "skill",
/// "step" or "node" before a number in any case; "->", "→" or "=>"; a trailing ".", "," or ";"),
/// as digit strings; nullopt when the line is not of that form.
std::optional<std::pair<std::string_view, std::string_view>> edge_line_numbers(
    std::string_view line) {
  TextScanner s(line);
  s.skip();
  if (s.consume("-") || s.consume("*") || s.consume("\u2022")) s.skip();
  auto skill_number = [&s]() {
    (void)(s.consume_nocase("skill") || s.consume_nocase("step") || s.consume_nocase("node"));
    s.skip();
    return s.take_digits();
  };
  const std::string_view from = skill_number();
  if (from.empty()) return std::nullopt;
  s.skip();
  if (!(s.consume("->") || s.consume("\u2192") || s.consume("=>"))) return std::nullopt;
  s.skip();
  const std::string_view to = skill_number();
  if (to.empty()) return std::nullopt;
  s.skip();
  if (s.consume(".") || s.consume(",") || s.consume(";")) s.skip();
  if (!s.at_end()) return std::nullopt;
  return std::pair{from, to};
}

}  // namespace

Result<std::vector<Edge>> parse_dependency_edges(const std::string& text, std::size_t node_count) {
  std::string body = text;
  const std::string marker = "dependencies:";
  std::string lowered = lower(text);
  if (auto at = lowered.rfind(marker); at != std::string::npos) {
    body = text.substr(at + marker.size());
  }
  std::set<Edge> edges;
  bool none = false;
  std::istringstream lines(body);
  std::string line;
  int line_number = 0;
  while (std::getline(lines, line)) {
    ++line_number;
    std::string t(trim(line, " \t\r"));
    if (t.empty()) continue;
    std::string tl = lower(t);
    if (tl == "none" || tl == "none." || tl == "no dependencies" || tl == "no dependencies.") {
      none = true;
      continue;
    }
    const auto numbers = edge_line_numbers(t);
    if (!numbers) {
      if (t.find("->") != std::string::npos || t.find("→") != std::string::npos) {
        return fail("dependency line '" + t.substr(0, 80) + "' is not of the form i -> j");
      }
      continue;  // prose around the list
    }
    auto parse_index = [&](std::string_view digits) -> Result<std::size_t> {
      if (digits.size() > 6) return fail("dependency line '" + t + "': index out of range");
      std::size_t v = std::stoul(std::string(digits));
      if (v < 1 || v > node_count) {
        return fail("dependency line '" + t + "': skill " + std::string(digits) +
                    " does not exist (the list has " + std::to_string(node_count) + " skills)");
      }
      return v - 1;
    };
    auto from = parse_index(numbers->first);
    if (!from) return Unexpected<Error>{from.error()};
    auto to = parse_index(numbers->second);
    if (!to) return Unexpected<Error>{to.error()};
    if (*from == *to) return fail("dependency line '" + t + "': a skill cannot depend on itself");
    edges.insert({*from, *to});
  }
  if (edges.empty() && !none) {
    return fail("no dependency edges \"i -> j\" and no \"none\" in the answer");
  }
  return std::vector<Edge>(edges.begin(), edges.end());
}

DependencyGraph::DependencyGraph(std::size_t node_count, std::vector<Edge> edges)
    : node_count_(node_count), edges_(std::move(edges)) {
  for (const auto& e : edges_) {
    if (e.from >= node_count_ || e.to >= node_count_) {
      throw std::invalid_argument("DependencyGraph: edge index out of range");
    }
  }
  for (std::size_t i = 0; i < node_count_; ++i) remaining_.insert(i);
}

std::vector<std::size_t> DependencyGraph::find_cycle() const {
  std::vector<int> colour(node_count_, 0);  // 0 new, 1 on stack, 2 done
  std::vector<std::size_t> parent(node_count_, node_count_);
  std::vector<std::vector<std::size_t>> next(node_count_);
  for (const auto& e : edges_) next[e.from].push_back(e.to);
  std::vector<std::size_t> cycle;
  std::function<bool(std::size_t)> visit = [&](std::size_t u) {
    colour[u] = 1;
    for (std::size_t v : next[u]) {
      if (colour[v] == 1) {
        cycle = {v};
        for (std::size_t w = u; w != v; w = parent[w]) cycle.push_back(w);
        cycle.push_back(v);
        std::reverse(cycle.begin(), cycle.end());
        return true;
      }
      if (colour[v] == 0) {
        parent[v] = u;
        if (visit(v)) return true;
      }
    }
    colour[u] = 2;
    return false;
  };
  for (std::size_t u = 0; u < node_count_; ++u) {
    if (colour[u] == 0 && visit(u)) return cycle;
  }
  return {};
}

bool DependencyGraph::has_cycle() const { return !find_cycle().empty(); }

std::vector<std::size_t> DependencyGraph::roots() const {
  std::vector<std::size_t> result;
  for (std::size_t node : remaining_) {
    bool blocked = std::any_of(edges_.begin(), edges_.end(), [&](const Edge& e) {
      return e.to == node && remaining_.count(e.from);
    });
    if (!blocked) result.push_back(node);
  }
  return result;
}

void DependencyGraph::remove(std::size_t node) { remaining_.erase(node); }

}  // namespace lipbench::lip_llm
