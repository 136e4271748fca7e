// Validation of trials: the minimal-step search against the cache and the hand-written
// reference plans.

#include "harness/simulator.h"
#include "scenarios/scenario.h"

namespace lipbench {

using nlohmann::json;

std::vector<TrialValidation> validate_trials(const ScenarioCatalog& catalog,
                                             const std::vector<const Trial*>& trials,
                                             const ValidationOptions& options) {
  (void)catalog;
  std::vector<TrialValidation> out;
  for (const Trial* t : trials) {
    TrialValidation v;
    v.id = t->id;
    const std::string where = t->file + ": " + t->path + ": " + t->id + ": ";
    auto result = compute_min_steps(t->env, t->initial, t->goal, options.search);
    if (!result) {
      v.errors.push_back(where + result.error().message);
    } else {
      v.computed = *result;
      if (options.check_cache) {
        if (!t->min_steps) {
          v.errors.push_back("min_steps.json: " + t->id +
                             ": missing or stale (run `lipbench scenarios validate "
                             "--update-min-steps`)");
        } else if (t->min_steps->min_steps != result->steps) {
          v.errors.push_back("min_steps.json: " + t->id + ": min_steps is " +
                             std::to_string(t->min_steps->min_steps) + " but the search gives " +
                             std::to_string(result->steps));
        } else {
          for (auto& e : check_cached_min_steps(*t)) v.errors.push_back(e);
        }
      }
      for (const auto& ref : t->reference_plans) {
        auto plan =
            parse_plan(json{{"steps", ref.steps}}.dump(), t->file + ": " + ref.path, t->env);
        if (!plan) {
          v.errors.push_back(plan.error().message);
          continue;
        }
        ExecutionResult run = execute_plan(t->env, t->initial, *plan, ExecutionMode::sync);
        const GoalCheck goal = evaluate(t->goal, t->env, run.final_state);
        const std::string rp = t->file + ": " + ref.path + ": ";
        if (!run.success) {
          v.errors.push_back(rp + "reference plan fails at step " + std::to_string(run.steps) +
                             ": " + run.failure->robot + " " + run.failure->skill + ": " +
                             run.failure->reason);
        } else if (!goal.satisfied) {
          v.errors.push_back(rp +
                             "reference plan does not reach the goal: " + goal.unsatisfied.front());
        } else if (run.steps < result->steps) {
          v.errors.push_back(rp + "reference plan has " + std::to_string(run.steps) +
                             " steps, fewer than the search's minimum " +
                             std::to_string(result->steps) + " (the search model is wrong)");
        }
      }
    }
    out.push_back(std::move(v));
  }
  return out;
}

}  // namespace lipbench
