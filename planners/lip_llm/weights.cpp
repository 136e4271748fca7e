#include "planners/lip_llm/weights.h"

#include <algorithm>
#include <stdexcept>

#include "harness/rules.h"

namespace lipbench::lip_llm {

allocation::AssignmentProblem skill_weights(const Environment& env, const WorldState& state,
                                            const std::vector<std::string>& robots,
                                            const std::vector<Skill>& skills, double alpha) {
  if (!(alpha >= 0.0 && alpha < 1.0)) throw std::invalid_argument("alpha must be in [0, 1)");
  const Geometry geometry(env);
  allocation::AssignmentProblem problem(robots.size(), skills.size());
  for (std::size_t k = 0; k < skills.size(); ++k) {
    const Skill& skill = skills[k];
    std::vector<double> arm_distance(robots.size(), -1.0);
    double farthest = 0.0;
    for (std::size_t j = 0; j < robots.size(); ++j) {
      if (!check_skill_preconditions(env, state, robots[j], skill)) continue;
      if (const ArmSpec* arm = env.find_arm(robots[j])) {
        auto position = geometry.object_bottom(state, skill.object);
        double d = position ? (*position - arm->base).norm() : 0.0;
        arm_distance[j] = d;
        farthest = std::max(farthest, d);
      } else {
        problem.set_weight(j, k, 1.0);
      }
    }
    for (std::size_t j = 0; j < robots.size(); ++j) {
      if (arm_distance[j] < 0) continue;
      double normalized = farthest > 0 ? arm_distance[j] / farthest : 0.0;
      problem.set_weight(j, k, 1.0 - alpha * normalized);
    }
  }
  return problem;
}

}  // namespace lipbench::lip_llm
