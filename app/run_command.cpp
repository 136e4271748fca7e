// `lipbench run` (any subset of the experiments, in a thread pool, resumable, shardable) and
// `lipbench reproduce` (every trial of Tables II–V with the three planners, then the tables
// beside the paper's). Ctrl-C stops starting trials; the ones in flight finish and are written,
// and the run can be finished with --resume.

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <memory>

#include "app/commands.h"
#include "app/llm_options.h"
#include "app/plugin_options.h"
#include "experiments/calibration.h"
#include "experiments/experiment_runner.h"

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

/// The flags of `run` and `reproduce`, as given.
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

/// The typed plan of the flags.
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

void execute(const RunFlags& flags) {
  const experiments::RunPlan plan = make_plan(flags);
  std::vector<LoadedPlugin> plugins;
  const PlannerRegistry registry = make_planner_registry(flags.plugins, &plugins);
  const experiments::RunComponents components{registry, plugins,
                                              make_model_opener(flags.llm, plan.models.cache_mode)};
  experiments::RunOutcome outcome;
  {
    StopSignals signals;
    outcome = experiments::run_experiments(plan, components, stop_requested);
  }
  if (outcome.status == experiments::RunStatus::failed) {
    std::cerr << "lipbench: error: the run stopped: " << outcome.failure << "\n";
    throw ExitStatus{2};
  }
  if (outcome.status == experiments::RunStatus::interrupted) throw ExitStatus{130};
  if (outcome.status == experiments::RunStatus::incomplete || outcome.replay_misses > 0) {
    throw ExitStatus{1};
  }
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
  cmd.add_option("--scenarios", o.scenarios,
                 "scenarios directory (default: $LIPBENCH_SCENARIOS, else the source tree's)")
      ->envname("LIPBENCH_SCENARIOS");
}

}  // namespace

void add_run_command(CLI::App& program) {
  auto o = std::make_shared<RunFlags>();
  CLI::App* cmd = program.add_subcommand(
      "run",
      "Run trials of the experiments (any subset) and write trials.jsonl, the manifest and "
      "the tables to --out");
  cmd->add_option("--experiment", o->plan.selection.experiment,
                  "experiment ids of the scenarios directory, comma-separated, or all")
      ->capture_default_str();
  cmd->add_option("--env", o->plan.selection.envs, "environments, e.g. A,B (default: all)")
      ->delimiter(',');
  cmd->add_option("--groups", o->plan.selection.groups, "instruction groups, e.g. G1,G3")
      ->delimiter(',');
  cmd->add_option("--constraints", o->plan.selection.constraints, "constraints, e.g. C1,C2")
      ->delimiter(',');
  cmd->add_option("--levels", o->plan.selection.levels,
                  "object placement levels of Experiment 2, e.g. L1,L3")
      ->delimiter(',');
  cmd->add_option("--planners", o->plan.planners,
                  "planners (default: lip-llm, roco, smart-llm and the plugins' planners)")
      ->delimiter(',');
  add_plugin_option(*cmd, o->plugins);
  add_model_options(*cmd, *o);
  cmd->add_option("--mode", o->mode, "execution mode")
      ->check(CLI::IsMember({"sync", "async"}))
      ->capture_default_str();
  cmd->add_option("--step-limit", o->plan.step_limit,
                  "steps after which a trial fails (0: max(3 l, 10))")
      ->check(whole_number_in(0, 1'000'000));
  // At most 1000: every repeat of every trial and planner is one work unit held in memory.
  cmd->add_option("--repeats", o->plan.repeats, "runs of every trial and planner (1 to 1000)")
      ->check(whole_number_in(1, 1000))
      ->capture_default_str();
  add_jobs_option(*cmd, *o);
  cmd->add_option("--shard", o->shard, "run only part k of N of the trials (k/N, 1 <= k <= N)");
  cmd->add_flag("--resume", o->plan.resume, "finish the run in --out without repeating its trials");
  cmd->add_option("--out,-o", o->out, "run directory");
  add_scenarios_option(*cmd, *o);
  cmd->add_flag(
      "--no-trace", [o](std::int64_t) { o->plan.keep_trace = false; },
      "leave planner traces and timelines out of the trial records");
  cmd->add_flag("--list", o->plan.list, "print the trials of the selection (this shard) and stop");
  cmd->add_flag("--paper", o->plan.tables.paper,
                "show the paper's values beside ours in the tables");
  cmd->add_option("--paper-file", o->paper_file, "the paper's values (JSON)");
  cmd->add_option("--stop-after", o->plan.stop_after,
                  "testing: die like a killed process after writing this many trials")
      ->group("");
  cmd->callback([o] { execute(*o); });
}

namespace {

/// The paper's pairing as --llm-for flags for the planners of the run that the paper ran and
/// that have no --llm-for of their own (the planners' default: the three built-ins).
void add_paper_pairing(RunFlags& flags) {
  const std::vector<std::string> planners =
      flags.plan.planners.empty() ? std::vector<std::string>{"lip-llm", "roco", "smart-llm"}
                                  : flags.plan.planners;
  for (const auto& planner : planners) {
    const auto& pairing = experiments::paper_model_pairing();
    const auto model = pairing.find(experiments::planner_type(planner));
    if (model == pairing.end()) continue;
    const bool given = std::any_of(flags.llm_for.begin(), flags.llm_for.end(),
                                   [&](const auto& f) { return f.rfind(planner + "=", 0) == 0; });
    if (!given) flags.llm_for.push_back(planner + "=reference:profile=" + model->second);
  }
  flags.plan.tables.models_note =
      "Models: the paper's pairing, LiP-LLM on text-davinci-003, RoCo and SMART-LLM on "
      "gpt-4-0613, each the reference model with that model's calibrated profile "
      "(reference:profile=NAME; `--llm reference` runs the noiseless model).";
}

}  // namespace

void add_reproduce_command(CLI::App& program) {
  auto o = std::make_shared<RunFlags>();
  o->out = "results/latest";
  o->plan.tables.paper = true;
  // The paper's experiments only: other experiment files of the scenarios directory (the
  // reference model's generality set `dev`, a user's own) are run with `run --experiment`.
  o->plan.selection.experiment = "exp1,exp2";
  CLI::App* cmd = program.add_subcommand(
      "reproduce",
      "Run every trial of Tables II-V with LiP-LLM, RoCo and SMART-LLM and write the tables "
      "beside the paper's (a fresh run each time unless --resume). Without --llm the planners "
      "run on the paper's pairing of models (the reference model's profiles), and the noiseless "
      "model's run in OUT/noiseless is shown beside it");
  cmd->add_option("--out,-o", o->out, "run directory")->capture_default_str();
  cmd->add_option("--planners", o->plan.planners,
                  "planners (default: lip-llm, roco, smart-llm and the plugins' planners; "
                  "PLANNER@LABEL adds a variant row)")
      ->delimiter(',');
  add_plugin_option(*cmd, o->plugins);
  add_model_options(*cmd, *o);
  add_jobs_option(*cmd, *o);
  cmd->add_option("--repeats", o->plan.repeats,
                  "runs of every trial and planner, each drawing the model's errors anew (1 to "
                  "1000)")
      ->check(whole_number_in(1, 1000))
      ->capture_default_str();
  cmd->add_flag("--resume", o->plan.resume, "finish an interrupted reproduction in --out");
  add_scenarios_option(*cmd, *o);
  cmd->add_option("--paper-file", o->paper_file, "the paper's values (JSON)");
  cmd->callback([o, cmd] {
    RunFlags flags = *o;
    flags.plan.fresh = !flags.plan.resume;
    if (cmd->get_option("--llm")->count() > 0) {
      execute(flags);
      return;
    }
    // The noiseless model first (one repeat: it is deterministic), then the paper's pairing
    // with the noiseless model's tables beside its own.
    RunFlags noiseless = flags;
    noiseless.out = (std::filesystem::path(flags.out) / "noiseless").string();
    noiseless.plan.repeats = 1;
    execute(noiseless);
    add_paper_pairing(flags);
    flags.plan.tables.baseline = std::filesystem::path(noiseless.out) / "tables.json";
    execute(flags);
  });
}

}  // namespace lipbench::app
