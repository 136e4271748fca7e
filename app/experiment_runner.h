#pragma once
// The experiment runner behind `lipbench run` and `lipbench reproduce`: selects the trials of
// the experiments (filtered by environment, group, constraint, level; one shard of them), runs
// every (trial, planner, repeat) in a thread pool, appends each finished trial record to
// DIR/trials.jsonl (flushed line by line, so an interrupted run loses only the trials in flight),
// resumes such a run without repeating a trial, writes DIR/manifest.json and renders the tables.

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "app/llm_options.h"
#include "app/run_files.h"

namespace lipbench::app {

/// Every generate request of repeat r > 0 has its sample index raised by r times this stride
/// (and its seed, when set, by r), so that each repeat is a distinct request for the backend and
/// the cache while repeat 0 is the plain request.
inline constexpr int kRepeatSampleStride = 1000;

/// What to run and where.
struct RunOptions {
  std::string experiment = "all";        ///< exp1, exp2 or all
  std::vector<std::string> envs;         ///< empty: every environment of the experiments
  std::vector<std::string> groups;       ///< instruction groups (suite ids); empty: all
  std::vector<std::string> constraints;  ///< C1..C3; empty: all
  std::vector<std::string> levels;       ///< L1..L3; empty: all (only Experiment 2 has levels)
  std::vector<std::string> planners;     ///< empty: lip-llm, roco, smart-llm, plugins' planners
  std::vector<std::string> plugins;      ///< --plugin: planner libraries loaded before `planners`
  LlmOptions llm;                        ///< --llm and the cache options
  std::string mode = "sync";             ///< sync or async
  int step_limit = 0;                    ///< 0: the trial runner's default
  int repeats = 1;                       ///< runs of every (trial, planner), >= 1
  int jobs = 0;                          ///< trials in parallel; 0: one per hardware thread
  std::string shard;                     ///< "k/N" (1 <= k <= N) or empty
  bool resume = false;                   ///< finish the run in `out`
  bool fresh = false;                    ///< replace a previous run in `out` (reproduce)
  std::string out;                       ///< the run directory
  std::string scenarios;                 ///< scenarios directory; empty: the default
  bool keep_trace = true;                ///< planner traces and timelines in the records
  bool list = false;                     ///< print the trial keys of the selection and stop
  TablesOutput tables;                   ///< how the tables are rendered
  int stop_after = 0;  ///< testing: after this many records, write a torn line and _Exit(137)
};

/// What a run did.
struct RunOutcome {
  std::size_t total = 0;     ///< trials of this run (this shard)
  std::size_t resumed = 0;   ///< found in trials.jsonl and not run again
  std::size_t ran = 0;       ///< run and written now
  bool interrupted = false;  ///< stopped by `stop` before every trial was done
  /// Requests missing from the cache in replay mode (their trials failed with kind "llm").
  std::int64_t replay_misses = 0;
};

/// Runs the experiments. `stop` is polled between trials: once it is true no trial starts, the
/// ones in flight finish and are written. Throws std::invalid_argument or std::runtime_error with
/// a one-line message for a configuration error.
RunOutcome run_experiments(const RunOptions& options, const std::atomic<bool>& stop);

}  // namespace lipbench::app
