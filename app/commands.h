#pragma once
// Subcommands of the `lipbench` program. Each `add_*_command` adds one CLI11 subcommand to the
// program and owns its options; the callback runs the command and throws on a user error
// (main prints the message as one line and exits with status 2). Exit statuses
// (docs/reliability.md): 0 success, 1 a completed command whose result is a failure (a plan that
// fails, replay misses), 2 a usage or input error (unknown command or option, bad value, unreadable
// or invalid file), 130 interrupted.

#include <CLI/CLI.hpp>

#include <cstdint>
#include <string>

namespace lipbench::app {

/// Thrown by a command's callback to exit with a specific status and no further message.
struct ExitStatus {
  int code;
};

/// A CLI11 check that an option is a whole number from `min` to `max` (inclusive), whose error
/// says the range in words: "must be a whole number from 1 to 1000, got '0'".
CLI::Validator whole_number_in(std::int64_t min, std::int64_t max);

/// Adds `--scenarios DIR` (also $LIPBENCH_SCENARIOS) to `cmd`, stored in `dir`: empty when neither
/// is given, which means default_scenarios_dir() (scenarios/scenario.h).
CLI::Option* add_scenarios_dir_option(CLI::App& cmd, std::string& dir);

/// `lipbench execute`: runs a plan file in the simulator (harness).
void add_execute_command(CLI::App& program);

/// `lipbench plan`: one trial with one planner, with its trace.
void add_plan_command(CLI::App& program);

/// `lipbench planners list`: the registered planners and their parameters.
void add_planners_command(CLI::App& program);

/// `lipbench scenarios list|show|validate`: the experiments' trials as data (harness).
void add_scenarios_command(CLI::App& program);

/// `lipbench assign`: solves the allocation problem (3) on a JSON weight matrix (allocation).
void add_assign_command(CLI::App& program);

/// `lipbench serve`: a language model behind an OpenAI-compatible HTTP endpoint (llm).
void add_serve_command(CLI::App& program);

/// `lipbench cache stats|export|import`: inspect and move LLM response caches (llm).
void add_cache_command(CLI::App& program);

/// `lipbench run`: trials of the experiments in a thread pool, resumable and shardable (metrics).
void add_run_command(CLI::App& program);

/// `lipbench reproduce`: every trial of Tables II-V, then the tables beside the paper's.
void add_reproduce_command(CLI::App& program);

/// `lipbench calibrate`: fits a model profile to Tables II and III (experiments/calibration.h).
void add_calibrate_command(CLI::App& program);
/// `lipbench sweep`: the selection run for every rate of one error channel and every seed, then
/// success rate and SPL per planner against the rate (sweep.csv, report.html).
void add_sweep_command(CLI::App& program);

/// `lipbench merge`: joins the shards of a run.
void add_merge_command(CLI::App& program);

/// `lipbench report`: renders the tables of a run directory again.
void add_report_command(CLI::App& program);

}  // namespace lipbench::app
