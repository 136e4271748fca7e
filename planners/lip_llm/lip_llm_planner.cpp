#include "planners/lip_llm/lip_llm_planner.h"

#include <fmt/format.h>
#include <algorithm>
#include <limits>
#include <optional>

#include "llm/prompt_forms.h"
#include "planners/allocation/solvers.h"
#include "planners/allocation/tie_break.h"
#include "planners/lip_llm/dependency_graph.h"
#include "planners/lip_llm/prompts.h"
#include "planners/lip_llm/skill_list.h"
#include "planners/lip_llm/weights.h"

namespace lipbench {

namespace {

using lip_llm::DependencyGraph;

class LipLlmPlanner : public Planner {
 public:
  explicit LipLlmPlanner(const PlannerParams& params)
      : alpha_(param_double(params, "alpha")),
        solver_(allocation::make_solver(param_string(params, "solver"))),
        batched_(lip_llm::parse_scoring_mode("lip-llm", param_string(params, "scoring"))),
        max_regenerations_(static_cast<int>(param_int(params, "max_regenerations"))),
        max_skills_(static_cast<int>(param_int(params, "max_skills"))),
        distance_scale_(
            lip_llm::parse_distance_scale("lip-llm", param_string(params, "distance_scale"))),
        canonical_ties_(parse_tie_break(param_string(params, "tie_break"))),
        dependency_max_tokens_(static_cast<int>(param_int(params, "dependency_max_tokens"))) {
    if (!(alpha_ >= 0 && alpha_ < 1))
      throw std::invalid_argument("lip-llm: alpha must be in [0, 1)");
    if (max_regenerations_ < 0)
      throw std::invalid_argument("lip-llm: max_regenerations must be >= 0");
    if (max_skills_ < 1) throw std::invalid_argument("lip-llm: max_skills must be >= 1");
    if (dependency_max_tokens_ < 1) {
      throw std::invalid_argument("lip-llm: dependency_max_tokens must be >= 1");
    }
  }

  StepProposal propose(PlannerContext& context, const PlannerView& view) override {
    if (!graph_) {
      if (auto failure = generate_skill_list(context, view)) return *failure;
      if (auto failure = generate_graph(context, view)) return *failure;
    }
    if (graph_->empty()) return StepProposal::finished();
    std::vector<std::size_t> roots;
    for (std::size_t node : graph_->roots()) {
      bool running = std::any_of(in_flight_.begin(), in_flight_.end(),
                                 [&](const auto& entry) { return entry.second == node; });
      if (!running) roots.push_back(node);
    }
    std::vector<Skill> root_skills;
    for (std::size_t node : roots) root_skills.push_back(nodes_[node]);
    auto problem = lip_llm::skill_weights(context.env, view.state, view.idle_robots, root_skills,
                                          alpha_, distance_scale_);
    auto solved = canonical_ties_ && solver_->exact()
                      ? allocation::canonical_optimum(*solver_, problem)
                      : solver_->solve(problem);
    if (!solved)
      return StepProposal::failed("planner", "allocation failed: " + solved.error().message);
    std::map<std::string, Skill> skills;
    nlohmann::json assigned = nlohmann::json::object();
    for (const auto& pair : solved->pairs) {
      const std::string& robot = view.idle_robots[pair.robot];
      skills[robot] = root_skills[pair.skill];
      in_flight_[robot] = roots[pair.skill];
      assigned[robot] = {{"node", roots[pair.skill] + 1},
                         {"skill", to_string(root_skills[pair.skill])},
                         {"weight", problem.weight(pair.robot, pair.skill)}};
    }
    nlohmann::json weights = nlohmann::json::array();
    for (std::size_t j = 0; j < problem.robots(); ++j) {
      weights.push_back(std::vector<double>(problem.row(j), problem.row(j) + problem.skills()));
    }
    nlohmann::json root_numbers = nlohmann::json::array();
    for (std::size_t node : roots) root_numbers.push_back(node + 1);
    context.trace.push_back({{"event", "allocation"},
                             {"step", view.step},
                             {"roots", root_numbers},
                             {"robots", view.idle_robots},
                             {"weights", weights},
                             {"assignment", assigned},
                             {"objective", solved->objective}});
    if (skills.empty() && in_flight_.empty()) {
      std::string pending;
      for (std::size_t node : roots)
        pending += (pending.empty() ? "" : ", ") + to_string(nodes_[node]);
      return StepProposal::failed("planner",
                                  "no remaining skill can be executed by any robot: " + pending);
    }
    return StepProposal::act(std::move(skills));
  }

  void observe(PlannerContext&, const std::vector<TimelineEntry>& outcomes) override {
    for (const auto& outcome : outcomes) {
      auto it = in_flight_.find(outcome.robot);
      if (it == in_flight_.end()) continue;
      if (outcome.succeeded) graph_->remove(it->second);
      in_flight_.erase(it);
    }
  }

 private:
  /// "canonical" (solver-independent, the default) or "solver" (whatever optimum it returns).
  static bool parse_tie_break(const std::string& text) {
    if (text == "canonical") return true;
    if (text == "solver") return false;
    throw std::invalid_argument("lip-llm: tie_break must be canonical or solver, not '" + text +
                                "'");
  }

  std::string robot_count(const PlannerContext& context) const {
    return std::to_string(context.env.arms.size() + context.env.mobiles.size());
  }

  /// Algorithm 1 (planners/lip_llm/skill_list.h); the graph's nodes are the non-idle skills.
  std::optional<StepProposal> generate_skill_list(PlannerContext& context,
                                                  const PlannerView& view) {
    auto list = lip_llm::generate_skill_list(context, view.observation, {batched_, max_skills_});
    if (!list) return StepProposal::failed(list.error().kind, list.error().message);
    for (const auto& s : *list) {
      if (!s.is_idle()) nodes_.push_back(s);
    }
    return std::nullopt;
  }

  /// Algorithm 2, lines 1-4: dependency edges with cycle detection and regeneration. A
  /// regeneration re-asks with a note naming the cycle of the previous answer, so a deterministic
  /// model is asked a different question (docs/lip-llm.md, "Regeneration"). An answer cut at
  /// dependency_max_tokens is a parse failure: its edge list may be incomplete.
  std::optional<StepProposal> generate_graph(PlannerContext& context, const PlannerView& view) {
    std::string regeneration;
    std::string last_problem;
    for (int attempt = 0; attempt <= max_regenerations_; ++attempt) {
      llm::GenerateRequest request;
      request.prompt = lip_llm::fill_template(lip_llm::dependency_template(),
                                              {{"robot_count", robot_count(context)},
                                               {"observation", view.observation},
                                               {"instruction", context.instruction},
                                               {"skills", lip_llm::numbered_skills(nodes_, false)},
                                               {"regeneration", regeneration}});
      llm::fill_both_forms(request);  // chat-only models get it as system + user messages
      request.max_tokens = dependency_max_tokens_;
      request.temperature = 0.0;
      request.sample_index = attempt;
      auto answer = context.model.generate(request);
      if (!answer)
        return StepProposal::failed("llm", "LLM generation failed: " + answer.error().message);
      const std::string& text = answer->texts.at(0);
      const bool truncated =
          !answer->finish_reasons.empty() && answer->finish_reasons.front() == "length";
      if (truncated) {
        context.trace.push_back({{"event", "dependencies_truncated"},
                                 {"attempt", attempt},
                                 {"tokens_out", answer->stats.tokens_out},
                                 {"answer", text}});
        return StepProposal::failed(
            "parse",
            fmt::format("dependency answer cut at the {}-token limit", dependency_max_tokens_));
      }
      auto edges = lip_llm::parse_dependency_edges(text, nodes_.size());
      if (!edges) {
        context.trace.push_back(
            {{"event", "dependencies_unparseable"}, {"attempt", attempt}, {"answer", text}});
        return StepProposal::failed(
            "parse", "dependency answer could not be parsed: " + edges.error().message);
      }
      DependencyGraph graph(nodes_.size(), *edges);
      nlohmann::json edge_list = nlohmann::json::array();
      for (const auto& e : *edges) edge_list.push_back({e.from + 1, e.to + 1});
      auto cycle = graph.find_cycle();
      context.trace.push_back({{"event", "dependencies"},
                               {"attempt", attempt},
                               {"edges", edge_list},
                               {"cycle", !cycle.empty()},
                               {"tokens_out", answer->stats.tokens_out},
                               {"answer", text}});
      if (cycle.empty()) {
        graph_ = std::move(graph);
        return std::nullopt;
      }
      last_problem.clear();
      for (std::size_t node : cycle)
        last_problem += (last_problem.empty() ? "" : " -> ") + std::to_string(node + 1);
      regeneration += "Note: an earlier answer had the cycle " + last_problem +
                      ", which no plan can execute. Dependencies must not form a cycle.\n";
    }
    return StepProposal::failed(
        "planner", fmt::format("dependency graph still cyclic after {} regenerations ({})",
                               max_regenerations_, last_problem));
  }

  double alpha_;
  std::unique_ptr<allocation::AssignmentSolver> solver_;
  bool batched_;
  int max_regenerations_;
  int max_skills_;
  lip_llm::DistanceScale distance_scale_;
  bool canonical_ties_;
  int dependency_max_tokens_;
  std::vector<Skill> nodes_;
  std::optional<DependencyGraph> graph_;
  std::map<std::string, std::size_t> in_flight_;  ///< robot -> node it executes
};

}  // namespace

void register_lip_llm_planner(PlannerRegistry& registry) {
  registry.add({"lip-llm",
                "LiP-LLM: likelihood skill list, LLM dependency graph, LP allocation per step",
                {{"alpha", "0.3", "distance weight of equation (1), in [0, 1)"},
                 {"solver", "sap", "assignment solver: sap, ipopt, simplex, greedy, brute"},
                 {"scoring", "batched", "batched (one request per step) or per-candidate"},
                 {"max_regenerations", "3", "regenerations of a cyclic dependency graph"},
                 {"max_skills", "40", "skill-list length at which generation fails"},
                 {"distance_scale", "reach",
                  "normalization of eq. (1)'s distance: reach (the arm's reach) or farthest (the "
                  "farthest capable arm)"},
                 {"tie_break", "canonical",
                  "among tied optimal assignments: canonical (solver-independent) or solver"},
                 {"dependency_max_tokens", "1024",
                  "token cap of the dependency answer; an answer cut there is a parse failure"}},
                "LiP-LLM"},
               [](const PlannerParams& params) { return std::make_unique<LipLlmPlanner>(params); });
}

}  // namespace lipbench
