#pragma once
// Runs one trial: a scenario (environment, initial state, instruction, goal, l_i) with one planner
// and one language model in one execution mode. Everything thrown inside the trial is caught here,
// at the trial boundary, and recorded as the trial's failure.

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "harness/goal.h"
#include "harness/model_accounting.h"
#include "harness/plan.h"
#include "harness/planner.h"
#include "harness/world.h"

namespace lipbench {

/// The failure kind of a trial whose language-model call failed with an infrastructure error
/// (http, timeout, connection, auth, unsupported, cache): not an outcome of the planner, left out
/// of the tables and run again by `run --resume`.
inline constexpr const char* kErroredKind = "errored";

/// Everything one trial needs. The planner never sees the goal.
struct TrialSetup {
  std::string trial_id;  ///< e.g. "exp1:A:G2-07:C3"
  Environment env;       ///< with the constraint applied and only the objects present
  WorldState initial;
  std::string instruction;
  int min_steps = 1;  ///< l_i, positive
  Goal goal;
  /// An optimal plan of min_steps sync rounds (from scenarios/min_steps.json), handed to the
  /// planner only as the privileged PlannerContext::reference_plan; std::nullopt when unknown.
  std::optional<Plan> reference_plan;
};

/// How to run it.
struct TrialOptions {
  ExecutionMode mode = ExecutionMode::sync;
  /// Steps after which the trial fails; 0 means the default max(3 * l_i, 10).
  int step_limit = 0;
  bool keep_trace = true;  ///< include the planner's trace and the timeline in the record
};

/// The outcome of a trial: the line of trials.jsonl and of `lipbench plan --json`.
struct TrialRecord {
  std::string trial;
  std::string planner;
  bool success = false;
  std::optional<std::string> failure;  ///< reason; nullopt on success
  std::string failure_kind;            ///< "", "goal", "collision", "skill", "planner", "llm", ...
  int steps = 0;                       ///< p_i
  int min_steps = 0;                   ///< l_i
  double spl = 0;                      ///< S_i * l_i / max(p_i, l_i)
  double planner_time_s = 0;           ///< the planner's own compute time
  double llm_time_s = 0;
  double process_time_s = 0;  ///< planner_time_s + llm_time_s
  std::string llm_time_source;
  LlmUsage usage;
  /// The infrastructure error that made the trial errored (failure_kind kErroredKind).
  std::optional<llm::LlmError> llm_error;
  double makespan_s = 0;
  std::string mode;
  std::vector<TimelineEntry> timeline;
  WorldState final_state;
  nlohmann::json trace = nlohmann::json::array();

  /// The record as JSON with the documented fields (docs/trial-record.md).
  nlohmann::json to_json(const Environment& env) const;
};

/// Runs the trial. Never throws for anything that happens inside the trial.
TrialRecord run_trial(const TrialSetup& setup, const std::string& planner_name, Planner& planner,
                      llm::LanguageModel& model, const TrialOptions& options = {});

}  // namespace lipbench
