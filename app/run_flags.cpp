#include "app/run_flags.h"

#include <stdexcept>

#include "app/commands.h"
#include "app/plugin_options.h"

namespace lipbench::app {

namespace {

// Set by SIGINT/SIGTERM. A signal handler can reach no object of the program, so this flag is
// the one static state of the commands; the handler does nothing but set it (a second signal
// restores the default action and re-raises, for a user who wants out at once).
static std::atomic<bool> stop_flag{false};

extern "C" void on_stop_signal(int signal_number) {
  if (stop_flag.exchange(true)) {
    std::signal(signal_number, SIG_DFL);
    std::raise(signal_number);
  }
}

/// "PLANNER:NAME=VALUE" into plan.planner_params.
void parse_planner_params(const std::vector<std::string>& items, experiments::RunPlan& plan) {
  for (const auto& item : items) {
    const auto colon = item.find(':');
    const auto eq = item.find('=', colon == std::string::npos ? 0 : colon);
    if (colon == std::string::npos || colon == 0 || eq == std::string::npos || eq == colon + 1) {
      throw std::invalid_argument(
          "--planner-param '" + item +
          "': expected PLANNER:NAME=VALUE, e.g. lip-llm@greedy:solver=greedy");
    }
    plan.planner_params[item.substr(0, colon)][item.substr(colon + 1, eq - colon - 1)] =
        item.substr(eq + 1);
  }
}

}  // namespace

const std::atomic<bool>& stop_requested() { return stop_flag; }

StopSignals::StopSignals() {
  stop_flag = false;
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, &previous_int_);
  sigaction(SIGTERM, &action, &previous_term_);
}

StopSignals::~StopSignals() {
  sigaction(SIGINT, &previous_int_, nullptr);
  sigaction(SIGTERM, &previous_term_, nullptr);
}

experiments::RunPlan make_plan(const RunFlags& flags) {
  experiments::RunPlan plan = flags.plan;
  plan.mode = parse_execution_mode(flags.mode);
  if (!flags.shard.empty()) plan.shard = experiments::parse_shard(flags.shard);
  plan.out = flags.out;
  plan.scenarios = flags.scenarios;
  plan.tables.paper_file = flags.paper_file;
  parse_planner_params(flags.planner_params, plan);
  plan.models.default_model = llm_spec(flags.llm);
  plan.models.cache_file = flags.llm.cache_file;
  for (const auto& [planner, spec] : parse_llm_for(flags.llm_for)) {
    plan.models.per_planner.emplace(planner, llm::BackendSpec::parse(spec));
  }
  std::vector<llm::BackendSpec> models = {plan.models.default_model};
  for (const auto& [planner, spec] : plan.models.per_planner) models.push_back(spec);
  plan.models.cache_mode = run_cache_mode(flags.llm, models);
  return plan;
}

void add_model_options(CLI::App& cmd, RunFlags& f) {
  add_llm_options(cmd, f.llm);
  cmd.add_option("--llm-for", f.llm_for,
                 "the model of one planner, PLANNER=SPEC (repeatable; --llm for the others)");
  cmd.add_option("--planner-param", f.planner_params,
                 "a planner's parameter, PLANNER:NAME=VALUE (repeatable; PLANNER may be a "
                 "variant such as lip-llm@greedy)");
  cmd.add_option("--max-consecutive-errors", f.plan.max_consecutive_errors,
                 "errored trials in a row after which the run stops")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
}

void add_jobs_option(CLI::App& cmd, RunFlags& o) {
  cmd.add_option("--jobs,-j", o.plan.jobs,
                 "trials run in parallel (default: one per hardware thread)")
      ->check(whole_number_in(0, 4096));
}

void add_scenarios_option(CLI::App& cmd, RunFlags& o) {
  add_scenarios_dir_option(cmd, o.scenarios);
}

void add_execution_options(CLI::App& cmd, RunFlags& o) {
  cmd.add_option("--mode", o.mode, "execution mode")
      ->check(CLI::IsMember({"sync", "async"}))
      ->capture_default_str();
  cmd.add_option("--step-limit", o.plan.step_limit,
                 "steps after which a trial fails (default 0: max(3 l_i, 10))")
      ->check(whole_number_in(0, 1'000'000));
}

void add_planners_option(CLI::App& cmd, RunFlags& o) {
  cmd.add_option("--planners", o.plan.planners,
                 "planners (default: lip-llm, roco, smart-llm and the plugins' planners; "
                 "PLANNER@LABEL adds a variant row)")
      ->delimiter(',');
}

void add_selection_options(CLI::App& cmd, RunFlags& o) {
  cmd.add_option("--experiment", o.plan.selection.experiment,
                 "experiment ids of the scenarios directory, comma-separated, or all")
      ->capture_default_str();
  cmd.add_option("--env", o.plan.selection.envs, "environments, e.g. A,B (default: all)")
      ->delimiter(',');
  cmd.add_option("--groups", o.plan.selection.groups, "instruction groups, e.g. G1,G3")
      ->delimiter(',');
  cmd.add_option("--constraints", o.plan.selection.constraints, "constraints, e.g. C1,C2")
      ->delimiter(',');
  cmd.add_option("--levels", o.plan.selection.levels,
                 "object placement levels of Experiment 2, e.g. L1,L3")
      ->delimiter(',');
  add_planners_option(cmd, o);
}

void add_run_options(CLI::App& cmd, RunFlags& o) {
  add_selection_options(cmd, o);
  add_plugin_option(cmd, o.plugins);
  add_model_options(cmd, o);
  add_execution_options(cmd, o);
  // At most 1000: every repeat of every trial and planner is one work unit held in memory.
  cmd.add_option("--repeats", o.plan.repeats, "runs of every trial and planner (1 to 1000)")
      ->check(whole_number_in(1, 1000))
      ->capture_default_str();
  add_jobs_option(cmd, o);
  cmd.add_option("--shard", o.shard, "run only part k of N of the trials (k/N, 1 <= k <= N)");
  cmd.add_flag("--resume", o.plan.resume, "finish the run in --out without repeating its trials");
  cmd.add_option("--out,-o", o.out, "run directory");
  add_scenarios_option(cmd, o);
  // add_flag_callback, not add_flag with an integer callback: CLI11 2.1 converts a value given
  // to such a flag (`--no-trace=x`) with std::stoll and lets its std::invalid_argument escape the
  // parse; this form reports it as the usage error "Could not convert".
  cmd.add_flag_callback(
      "--no-trace", [&o] { o.plan.keep_trace = false; },
      "leave planner traces and timelines out of the trial records");
  cmd.add_flag("--list", o.plan.list, "print the trials of the selection (this shard) and stop");
  cmd.add_flag("--paper", o.plan.tables.paper, "show the paper's values beside ours in the tables");
  cmd.add_option("--paper-file", o.paper_file, "the paper's values (JSON)");
  cmd.add_option("--stop-after", o.plan.stop_after,
                 "testing: die like a killed process after writing this many trials")
      ->group("");
}

}  // namespace lipbench::app
