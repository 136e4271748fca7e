// `lipbench run` (any subset of the experiments, in a thread pool, resumable, shardable) and
// `lipbench reproduce` (every trial of Tables II–V with the three planners, then the tables
// beside the paper's). Ctrl-C stops starting trials; the ones in flight finish and are written,
// and the run can be finished with --resume.

#include <csignal>
#include <iostream>
#include <memory>

#include "app/commands.h"
#include "app/experiment_runner.h"
#include "app/plugin_options.h"

namespace lipbench::app {

namespace {

// Set by SIGINT/SIGTERM. A signal handler can reach no object of the program, so this flag is
// the one static state of the command; the handler does nothing but set it (a second signal
// restores the default action and re-raises, for a user who wants out at once).
static std::atomic<bool> stop_requested{false};

extern "C" void on_stop_signal(int signal_number) {
  if (stop_requested.exchange(true)) {
    std::signal(signal_number, SIG_DFL);
    std::raise(signal_number);
  }
}

/// Installs the stop handler for SIGINT and SIGTERM while alive.
class StopSignals {
 public:
  StopSignals() {
    stop_requested = false;
    struct sigaction action {};
    action.sa_handler = on_stop_signal;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &previous_int_);
    sigaction(SIGTERM, &action, &previous_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &previous_int_, nullptr);
    sigaction(SIGTERM, &previous_term_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction previous_int_ {};
  struct sigaction previous_term_ {};
};

void execute(const RunOptions& options) {
  RunOutcome outcome;
  {
    StopSignals signals;
    outcome = run_experiments(options, stop_requested);
  }
  if (outcome.interrupted) throw ExitStatus{130};
  if (outcome.replay_misses > 0) throw ExitStatus{1};
}

void add_jobs_option(CLI::App& cmd, RunOptions& o) {
  cmd.add_option("--jobs,-j", o.jobs, "trials run in parallel (default: one per hardware thread)")
      ->check(whole_number_in(0, 4096));
}

void add_scenarios_option(CLI::App& cmd, RunOptions& o) {
  cmd.add_option("--scenarios", o.scenarios,
                 "scenarios directory (default: $LIPBENCH_SCENARIOS, else the source tree's)")
      ->envname("LIPBENCH_SCENARIOS");
}

}  // namespace

void add_run_command(CLI::App& program) {
  auto o = std::make_shared<RunOptions>();
  CLI::App* cmd = program.add_subcommand(
      "run",
      "Run trials of the experiments (any subset) and write trials.jsonl, the manifest and "
      "the tables to --out");
  cmd->add_option("--experiment", o->experiment, "exp1, exp2 or all")->capture_default_str();
  cmd->add_option("--env", o->envs, "environments, e.g. A,B (default: all)")->delimiter(',');
  cmd->add_option("--groups", o->groups, "instruction groups, e.g. G1,G3")->delimiter(',');
  cmd->add_option("--constraints", o->constraints, "constraints, e.g. C1,C2")->delimiter(',');
  cmd->add_option("--levels", o->levels, "object placement levels of Experiment 2, e.g. L1,L3")
      ->delimiter(',');
  cmd->add_option("--planners", o->planners,
                  "planners (default: lip-llm, roco, smart-llm and the plugins' planners)")
      ->delimiter(',');
  add_plugin_option(*cmd, o->plugins);
  add_llm_options(*cmd, o->llm);
  cmd->add_option("--mode", o->mode, "execution mode")
      ->check(CLI::IsMember({"sync", "async"}))
      ->capture_default_str();
  cmd->add_option("--step-limit", o->step_limit,
                  "steps after which a trial fails (0: max(3 l, 10))")
      ->check(whole_number_in(0, 1'000'000));
  // At most 1000: every repeat of every trial and planner is one work unit held in memory.
  cmd->add_option("--repeats", o->repeats, "runs of every trial and planner (1 to 1000)")
      ->check(whole_number_in(1, 1000))
      ->capture_default_str();
  add_jobs_option(*cmd, *o);
  cmd->add_option("--shard", o->shard, "run only part k of N of the trials (k/N, 1 <= k <= N)");
  cmd->add_flag("--resume", o->resume, "finish the run in --out without repeating its trials");
  cmd->add_option("--out,-o", o->out, "run directory");
  add_scenarios_option(*cmd, *o);
  cmd->add_flag(
      "--no-trace", [o](std::int64_t) { o->keep_trace = false; },
      "leave planner traces and timelines out of the trial records");
  cmd->add_flag("--list", o->list, "print the trials of the selection (this shard) and stop");
  cmd->add_flag("--paper", o->tables.paper, "show the paper's values beside ours in the tables");
  cmd->add_option("--paper-file", o->tables.paper_file, "the paper's values (JSON)");
  cmd->add_option("--stop-after", o->stop_after,
                  "testing: die like a killed process after writing this many trials")
      ->group("");
  cmd->callback([o] { execute(*o); });
}

void add_reproduce_command(CLI::App& program) {
  auto o = std::make_shared<RunOptions>();
  o->out = "results/latest";
  o->tables.paper = true;
  CLI::App* cmd = program.add_subcommand(
      "reproduce",
      "Run every trial of Tables II-V with LiP-LLM, RoCo and SMART-LLM and write the tables "
      "beside the paper's (a fresh run each time unless --resume)");
  cmd->add_option("--out,-o", o->out, "run directory")->capture_default_str();
  add_plugin_option(*cmd, o->plugins);
  add_llm_options(*cmd, o->llm);
  add_jobs_option(*cmd, *o);
  cmd->add_flag("--resume", o->resume, "finish an interrupted reproduction in --out");
  add_scenarios_option(*cmd, *o);
  cmd->add_option("--paper-file", o->tables.paper_file, "the paper's values (JSON)");
  cmd->callback([o] {
    RunOptions options = *o;
    options.fresh = !options.resume;
    execute(options);
  });
}

}  // namespace lipbench::app
