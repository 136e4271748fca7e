// `lipbench run` (any subset of the experiments, in a thread pool, resumable, shardable) and
// `lipbench reproduce` (every trial of Tables II–V with the three planners, then the tables
// beside the paper's). Ctrl-C stops starting trials; the ones in flight finish and are written,
// and the run can be finished with --resume.

#include <iostream>
#include <memory>

#include "app/commands.h"
#include "app/llm_options.h"
#include "app/plugin_options.h"
#include "app/run_flags.h"
#include "experiments/experiment_runner.h"

namespace lipbench::app {

namespace {

void execute(const RunFlags& flags) {
  const experiments::RunPlan plan = make_plan(flags);
  std::vector<LoadedPlugin> plugins;
  const PlannerRegistry registry = make_planner_registry(flags.plugins, &plugins);
  const experiments::RunComponents components{registry, plugins, make_model_opener(flags.llm)};
  experiments::RunOutcome outcome;
  {
    StopSignals signals;
    outcome = experiments::run_experiments(plan, components, stop_requested());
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

}  // namespace

void add_run_command(CLI::App& program) {
  auto o = std::make_shared<RunFlags>();
  CLI::App* cmd = program.add_subcommand(
      "run",
      "Run trials of the experiments (any subset) and write trials.jsonl, the manifest and "
      "the tables to --out");
  add_selection_options(*cmd, *o);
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
      "beside the paper's (a fresh run each time unless --resume)");
  cmd->add_option("--out,-o", o->out, "run directory")->capture_default_str();
  cmd->add_option("--planners", o->plan.planners,
                  "planners (default: lip-llm, roco, smart-llm and the plugins' planners; "
                  "PLANNER@LABEL adds a variant row)")
      ->delimiter(',');
  add_plugin_option(*cmd, o->plugins);
  add_model_options(*cmd, *o);
  add_jobs_option(*cmd, *o);
  cmd->add_flag("--resume", o->plan.resume, "finish an interrupted reproduction in --out");
  add_scenarios_option(*cmd, *o);
  cmd->add_option("--paper-file", o->paper_file, "the paper's values (JSON)");
  cmd->callback([o] {
    RunFlags flags = *o;
    flags.plan.fresh = !flags.plan.resume;
    execute(flags);
  });
}

}  // namespace lipbench::app
