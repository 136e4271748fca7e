#include "planners/lip_llm/weights.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "harness/rules.h"

namespace lipbench::lip_llm {

DistanceScale parse_distance_scale(std::string_view planner, std::string_view text) {
  if (text == "reach") return DistanceScale::reach;
  if (text == "farthest") return DistanceScale::farthest;
  throw std::invalid_argument(std::string(planner) +
                              ": distance_scale must be reach or farthest, not '" +
                              std::string(text) + "'");
}

allocation::AssignmentProblem skill_weights(const Environment& env, const WorldState& state,
                                            const std::vector<std::string>& robots,
                                            const std::vector<Skill>& skills, double alpha,
                                            DistanceScale scale) {
  if (!(alpha >= 0.0 && alpha < 1.0)) throw std::invalid_argument("alpha must be in [0, 1)");
  const Geometry geometry(env);
  allocation::AssignmentProblem problem(robots.size(), skills.size());
  for (std::size_t k = 0; k < skills.size(); ++k) {
    const Skill& skill = skills[k];
    std::vector<double> arm_distance(robots.size(), -1.0);
    std::vector<double> arm_reach(robots.size(), 0.0);
    double farthest = 0.0;
    for (std::size_t j = 0; j < robots.size(); ++j) {
      if (!check_skill_preconditions(env, state, robots[j], skill)) continue;
      if (const ArmSpec* arm = env.find_arm(robots[j])) {
        auto position = geometry.object_bottom(state, skill.object);
        double d = position ? (*position - arm->base).norm() : 0.0;
        arm_distance[j] = d;
        arm_reach[j] = arm->reach;
        farthest = std::max(farthest, d);
      } else {
        problem.set_weight(j, k, 1.0);
      }
    }
    for (std::size_t j = 0; j < robots.size(); ++j) {
      if (arm_distance[j] < 0) continue;
      const double divisor = scale == DistanceScale::reach ? arm_reach[j] : farthest;
      const double normalized = divisor > 0 ? std::min(arm_distance[j] / divisor, 1.0) : 0.0;
      problem.set_weight(j, k, 1.0 - alpha * normalized);
    }
  }
  return problem;
}

}  // namespace lipbench::lip_llm
