#include "scenarios/min_steps_cache.h"

#include <filesystem>

#include "harness/simulator.h"
#include "scenarios/json_reader.h"

namespace lipbench {

namespace scenario_detail {

namespace {

/// Bumped whenever the search's model or the simulator's rules change what l_i is.
constexpr const char* kMinStepsModel = "min-steps model 2 (arm routes at travel heights)";

}  // namespace

MinStepsCache read_min_steps_cache(const std::string& file, std::vector<std::string>& errors,
                                   const std::function<bool(std::string_view)>& wanted) {
  MinStepsCache cache;
  cache.file = file;
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) return cache;
  auto doc = read_json_file(file);
  Reader r(file, errors);
  if (!doc) {
    errors.push_back(doc.error().message);
  } else if (r.header(*doc, "min_steps")) {
    if (const json* list = r.array(*doc, "", "trials")) {
      for (std::size_t i = 0; i < list->size(); ++i) {
        const json& t = (*list)[i];
        const std::string p = index_path("trials", i);
        auto id = r.string(t, p, "id");
        if (id && wanted && !wanted(std::string_view(*id).substr(0, id->find(':')))) continue;
        auto steps = r.number(t, p, "min_steps");
        auto method = r.string(t, p, "method");
        auto fingerprint = r.string(t, p, "fingerprint");
        const json* plan = r.array(t, p, "plan");
        if (!id || !steps || !method || !fingerprint || !plan) continue;
        MinStepsRecord rec;
        rec.min_steps = static_cast<int>(*steps);
        rec.method = *method;
        rec.fingerprint = *fingerprint;
        rec.plan_json = *plan;
        cache.records[*id] = rec;
      }
    }
  }
  return cache;
}

std::string fingerprint_environment(const EnvironmentData& data) {
  json environment = data.json;
  environment.erase("constraints");
  return environment.dump();
}

std::string min_steps_fingerprint(const FingerprintDocuments& documents, const std::string& level,
                                  const RobotConstraint& constraint) {
  const json grasp = constraint.json.value("grasp", json::object());
  return fnv1a_hex(std::string(kMinStepsModel) + "\n" + documents.environment + "\n" +
                   documents.instruction + "\n" + level + "\n" + constraint.name + "\n" +
                   grasp.dump());
}

void attach_cached_min_steps(Trial& t, MinStepsCache& cache, std::vector<std::string>& errors) {
  auto it = cache.records.find(t.id);
  if (it == cache.records.end() || it->second.fingerprint != t.fingerprint) return;
  auto plan =
      parse_plan(json{{"steps", it->second.plan_json}}.dump(), cache.file + ": " + t.id, t.env);
  if (plan) {
    it->second.plan = *plan;
    t.min_steps = it->second;
  } else {
    errors.push_back(plan.error().message);
  }
}

}  // namespace scenario_detail

using scenario_detail::json;

std::vector<std::string> check_cached_min_steps(const Trial& trial) {
  std::vector<std::string> errors;
  if (!trial.min_steps) return errors;
  const MinStepsRecord& rec = *trial.min_steps;
  ExecutionResult run = execute_plan(trial.env, trial.initial, rec.plan, ExecutionMode::sync);
  const GoalCheck goal = evaluate(trial.goal, trial.env, run.final_state);
  if (!run.success) {
    errors.push_back("min_steps.json: " + trial.id + ": cached plan fails in the simulator: " +
                     run.failure->robot + " " + run.failure->skill + ": " + run.failure->reason);
  } else if (!goal.satisfied) {
    errors.push_back("min_steps.json: " + trial.id +
                     ": cached plan does not reach the goal: " + goal.unsatisfied.front());
  } else if (run.steps != rec.min_steps) {
    errors.push_back("min_steps.json: " + trial.id + ": cached plan has " +
                     std::to_string(run.steps) + " steps, min_steps says " +
                     std::to_string(rec.min_steps));
  }
  return errors;
}
nlohmann::json min_steps_document(const ScenarioCatalog& catalog,
                                  const std::vector<TrialValidation>& results) {
  std::map<std::string, const TrialValidation*> by_id;
  for (const auto& r : results) by_id[r.id] = &r;
  json trials = json::array();
  for (const auto& t : catalog.trials()) {
    const MinStepsResult* computed = nullptr;
    if (auto it = by_id.find(t.id); it != by_id.end() && it->second->computed) {
      computed = &*it->second->computed;
    }
    if (!computed && t.min_steps) {
      trials.push_back({{"id", t.id},
                        {"min_steps", t.min_steps->min_steps},
                        {"method", t.min_steps->method},
                        {"fingerprint", t.min_steps->fingerprint},
                        {"plan", t.min_steps->plan_json}});
      continue;
    }
    if (!computed) continue;
    json steps = json::array();
    for (const auto& step : computed->plan.steps) {
      json s = json::object();
      for (const auto& [robot, skill] : step) s[robot] = to_string(skill);
      steps.push_back(s);
    }
    trials.push_back({{"id", t.id},
                      {"min_steps", computed->steps},
                      {"method", computed->method},
                      {"fingerprint", t.fingerprint},
                      {"plan", steps}});
  }
  return {{"kind", "min_steps"},
          {"format_version", 1},
          {"description",
           "Minimal step counts l_i of every trial, computed by `lipbench scenarios validate "
           "--update-min-steps` (exact search over joint actions in sync mode, see "
           "docs/minimal-steps.md); each plan is a reference plan of exactly min_steps rounds "
           "that the simulator executes to success. `fingerprint` hashes everything the value "
           "depends on; a mismatch marks the record stale."},
          {"trials", trials}};
}

}  // namespace lipbench
