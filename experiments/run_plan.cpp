#include "experiments/run_plan.h"

#include <stdexcept>

namespace lipbench::experiments {

Shard parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  auto number = [](const std::string& s) -> int {
    if (s.empty() || s.size() > 6 || s.find_first_not_of("0123456789") != std::string::npos) {
      return -1;
    }
    return std::stoi(s);
  };
  const int k = slash == std::string::npos ? -1 : number(text.substr(0, slash));
  const int n = slash == std::string::npos ? -1 : number(text.substr(slash + 1));
  if (k < 1 || n < 1 || k > n) {
    throw std::invalid_argument("--shard " + text + " is not k/N with 1 <= k <= N");
  }
  return Shard{k, n};
}

std::string planner_type(const std::string& name) {
  return name.substr(0, name.find(kVariantSeparator));
}

std::string planner_display_name(const PlannerRegistry& registry, const PlannerSpec& spec) {
  return registry.info(spec.type).shown_name() + spec.name.substr(spec.type.size());
}

const llm::BackendSpec& ModelPlan::for_planner(const std::string& planner) const {
  const auto it = per_planner.find(planner);
  return it == per_planner.end() ? default_model : it->second;
}

}  // namespace lipbench::experiments
