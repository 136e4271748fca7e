#pragma once
// The experiment runner behind `lipbench run` and `lipbench reproduce`: selects the trials of a
// RunPlan (one shard of them), runs every (trial, planner, repeat) through the executor, resumes
// such a run without repeating a trial (errored trials run again), writes DIR/manifest.json and
// renders the tables and report.html. The run directory is locked for the whole run.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "experiments/run_plan.h"
#include "report/trial_view.h"

namespace lipbench::experiments {

/// How a run ended (the manifest's "status").
enum class RunStatus {
  complete,     ///< every unit has a record and none errored
  incomplete,   ///< every unit was run, but some errored: --resume runs them again
  interrupted,  ///< stopped by `stop` before every unit was run
  failed        ///< stopped by errored trials (or an error) before every unit was run
};

/// "complete", "incomplete", "interrupted", "failed".
const char* to_string(RunStatus status);

/// What a run did.
struct RunOutcome {
  std::size_t total = 0;    ///< units of this run (this shard)
  std::size_t resumed = 0;  ///< found in trials.jsonl and not run again
  std::size_t ran = 0;      ///< run and written now (errored ones included)
  std::size_t errored = 0;  ///< of `ran`, errored
  RunStatus status = RunStatus::complete;
  std::string failure;  ///< one line, when status is failed
  /// Requests missing from the cache in replay mode (their trials errored).
  std::int64_t replay_misses = 0;
  /// The summaries of the records of trials.jsonl (those kept from before, then those run now),
  /// in the order of the file; empty for a --list run.
  std::vector<report::TrialSummary> trials;
};

/// Runs the plan. `stop` is polled between trials: once it is true no trial starts, the ones in
/// flight finish and are written. Throws std::invalid_argument or std::runtime_error with a
/// one-line message for a configuration error (nothing run then) or a run directory in use.
RunOutcome run_experiments(const RunPlan& plan, const RunComponents& components,
                           const std::atomic<bool>& stop);

/// The scenario catalog of a plan's scenarios directory (RunPlan::scenarios; the default
/// directory when empty), for RunComponents::scenarios: the trials of the experiments that
/// `experiment` selects (Selection::experiment: "all" or "exp1,exp2"; every run made with the
/// catalog must select among them), every experiment document and environment read and checked
/// (docs/running-experiments.md). Throws std::runtime_error with the catalog's errors.
std::shared_ptr<const ScenarioCatalog> load_plan_scenarios(const std::filesystem::path& scenarios,
                                                           const std::string& experiment = "all");

}  // namespace lipbench::experiments
