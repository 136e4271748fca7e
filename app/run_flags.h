#pragma once
// The flags that `run`, `reproduce` and `sweep` share (selection, planners, models, execution,
// output) and the typed run plan made of them, and the stop signals of a long command: SIGINT
// or SIGTERM stops starting trials, the ones in flight finish and are written.

#include <CLI/CLI.hpp>

#include <atomic>
#include <csignal>
#include <string>
#include <vector>

#include "app/llm_options.h"
#include "experiments/run_plan.h"

namespace lipbench::app {

/// The flags of `run`, `reproduce` and `sweep`, as given.
struct RunFlags {
  experiments::RunPlan plan;                ///< the fields with a typed flag of their own
  std::string mode = "sync";                ///< --mode
  std::string shard;                        ///< --shard k/N
  std::vector<std::string> planner_params;  ///< --planner-param PLANNER:NAME=VALUE
  std::vector<std::string> llm_for;         ///< --llm-for PLANNER=SPEC
  std::vector<std::string> plugins;         ///< --plugin
  std::string out, scenarios, paper_file;
  LlmOptions llm;
};

/// The typed plan of the flags; throws std::invalid_argument naming a malformed flag.
experiments::RunPlan make_plan(const RunFlags& flags);

/// The stop flag of the command in progress: set by SIGINT/SIGTERM while a StopSignals lives.
const std::atomic<bool>& stop_requested();

/// Installs the stop handler for SIGINT and SIGTERM while alive (and clears the stop flag).
class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction previous_int_ {};
  struct sigaction previous_term_ {};
};

/// --llm and its options, --llm-for, --planner-param and --max-consecutive-errors.
void add_model_options(CLI::App& cmd, RunFlags& flags);
/// --jobs.
void add_jobs_option(CLI::App& cmd, RunFlags& flags);
/// --scenarios.
void add_scenarios_option(CLI::App& cmd, RunFlags& flags);
/// --mode and --step-limit.
void add_execution_options(CLI::App& cmd, RunFlags& flags);
/// --planners (PLANNER@LABEL rows included).
void add_planners_option(CLI::App& cmd, RunFlags& flags);
/// --experiment, --env, --groups, --constraints, --levels and --planners.
void add_selection_options(CLI::App& cmd, RunFlags& flags);
/// Every option of `run` (the ones above, --plugin, and the run's own: --mode, --repeats,
/// --shard, --out, --resume, ...) into `flags`, which must outlive `cmd`.
void add_run_options(CLI::App& cmd, RunFlags& flags);

}  // namespace lipbench::app
