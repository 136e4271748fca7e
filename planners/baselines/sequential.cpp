#include "planners/baselines/sequential.h"

#include <optional>
#include <stdexcept>

#include "planners/lip_llm/skill_list.h"
#include "planners/lip_llm/weights.h"

namespace lipbench {

namespace {

class SequentialPlanner : public Planner {
 public:
  explicit SequentialPlanner(const PlannerParams& params)
      : alpha_(param_double(params, "alpha")),
        options_{lip_llm::parse_scoring_mode("sequential", param_string(params, "scoring")),
                 static_cast<int>(param_int(params, "max_skills"))} {
    if (!(alpha_ >= 0 && alpha_ < 1)) {
      throw std::invalid_argument("sequential: alpha must be in [0, 1)");
    }
    if (options_.max_skills < 1) throw std::invalid_argument("sequential: max_skills must be >= 1");
  }

  StepProposal propose(PlannerContext& context, const PlannerView& view) override {
    if (!skills_) {
      auto list = lip_llm::generate_skill_list(context, view.observation, options_);
      if (!list) return StepProposal::failed(list.error().kind, list.error().message);
      skills_.emplace();
      for (const auto& s : *list) {
        if (!s.is_idle()) skills_->push_back(s);
      }
    }
    if (next_ >= skills_->size()) return StepProposal::finished();
    const Skill& skill = (*skills_)[next_];
    // The one robot for the skill: the highest weight of equations (1)/(2), the first on a tie.
    auto problem =
        lip_llm::skill_weights(context.env, view.state, view.idle_robots, {skill}, alpha_);
    std::optional<std::size_t> best;
    for (std::size_t j = 0; j < problem.robots(); ++j) {
      if (problem.weight(j, 0) > 0 && (!best || problem.weight(j, 0) > problem.weight(*best, 0))) {
        best = j;
      }
    }
    if (!best) {
      return StepProposal::failed("planner", "no robot can execute skill " +
                                                 std::to_string(next_ + 1) + " (" +
                                                 to_string(skill) + ") now");
    }
    const std::string& robot = view.idle_robots[*best];
    context.trace.push_back({{"event", "allocation"},
                             {"step", view.step},
                             {"assignment",
                              {{robot,
                                {{"node", next_ + 1},
                                 {"skill", to_string(skill)},
                                 {"weight", problem.weight(*best, 0)}}}}}});
    return StepProposal::act({{robot, skill}});
  }

  void observe(PlannerContext&, const std::vector<TimelineEntry>& outcomes) override {
    for (const auto& outcome : outcomes) {
      if (outcome.succeeded) ++next_;
    }
  }

 private:
  double alpha_;
  lip_llm::SkillListOptions options_;
  std::optional<std::vector<Skill>> skills_;  ///< the skill list without idle skills, once made
  std::size_t next_ = 0;                      ///< index of the skill executed next
};

}  // namespace

void register_sequential_planner(PlannerRegistry& registry) {
  registry.add(
      {"sequential",
       "baseline: LiP-LLM's scored skill list, then one skill per step by one robot (no "
       "dependency graph, no parallel allocation)",
       {{"alpha", "0.3", "distance weight of equation (1) choosing each skill's robot"},
        {"scoring", "batched", "batched (one request per line) or per-candidate"},
        {"max_skills", "40", "skill-list length at which generation fails"}},
       "Sequential"},
      [](const PlannerParams& params) { return std::make_unique<SequentialPlanner>(params); });
}

}  // namespace lipbench
