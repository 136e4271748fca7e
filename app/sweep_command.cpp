// `lipbench sweep`: the selection of trials run for every rate of one error channel of the
// reference model and every model seed, then success rate and SPL per planner against the rate
// with 95 % intervals (sweep.csv, report.html). Ctrl-C stops after the trials in flight; the
// sweep is finished with --resume.

#include <iostream>
#include <memory>

#include "app/commands.h"
#include "app/llm_options.h"
#include "app/plugin_options.h"
#include "app/run_flags.h"
#include "experiments/experiment_runner.h"
#include "experiments/sweep.h"
#include "util/strings.h"

namespace lipbench::app {

namespace {

/// The flags of `sweep`.
struct SweepFlags {
  RunFlags run;
  std::string channel;  ///< --channel
  std::string values;   ///< --values A:B:STEP
  int seeds = 1;        ///< --seeds
};

/// Makes a model of the lowest and the highest rate, so that a rate the backend refuses (out of
/// its range) is one usage error before anything runs.
void check_rates(const experiments::SweepPlan& plan, const llm::LanguageModelRegistry& registry) {
  for (double rate : {plan.rates.front(), plan.rates.back()}) {
    const experiments::ModelPlan models =
        experiments::map_models(plan.run.models, [&](llm::BackendSpec spec) {
          return experiments::with_option(std::move(spec), plan.channel,
                                          experiments::rate_text(rate));
        });
    try {
      registry.create(models.default_model);
      for (const auto& [planner, spec] : models.per_planner) registry.create(spec);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("--values " + experiments::rate_text(rate) + " of " +
                                  plan.channel + ": " + e.what());
    }
  }
}

void execute(const SweepFlags& flags) {
  experiments::SweepPlan plan;
  experiments::check_channel(flags.channel, reference_error_channels());
  plan.channel = flags.channel;
  plan.rates = experiments::parse_value_range(flags.values);
  plan.seeds = flags.seeds;
  plan.run = make_plan(flags.run);
  const llm::LanguageModelRegistry backends = make_llm_registry();
  check_rates(plan, backends);
  // The seeds start at the seed the model states (a profile's, when the spec gives none).
  if (plan.run.models.default_model.kind == "reference") {
    const auto settings = backends.create(plan.run.models.default_model)->identity().settings;
    if (const auto it = settings.find("seed"); it != settings.end()) {
      plan.first_seed = std::stoull(it->second);
    }
  }
  std::vector<LoadedPlugin> plugins;
  const PlannerRegistry registry = make_planner_registry(flags.run.plugins, &plugins);
  // Every point runs on the same scenarios: loaded once.
  const experiments::RunComponents components{
      registry, plugins, make_model_opener(flags.run.llm, plan.run.models.cache_mode),
      experiments::load_plan_scenarios(plan.run.scenarios, plan.run.selection.experiment)};
  experiments::SweepOutcome outcome;
  {
    StopSignals signals;
    outcome = experiments::run_sweep(plan, components, stop_requested());
  }
  if (outcome.status == experiments::RunStatus::failed) {
    std::cerr << "lipbench: error: the sweep stopped: " << outcome.failure << "\n";
    throw ExitStatus{2};
  }
  if (outcome.status == experiments::RunStatus::interrupted) throw ExitStatus{130};
  if (outcome.status == experiments::RunStatus::incomplete) throw ExitStatus{1};
}

}  // namespace

void add_sweep_command(CLI::App& program) {
  auto o = std::make_shared<SweepFlags>();
  o->run.plan.keep_trace = false;
  CLI::App* cmd = program.add_subcommand(
      "sweep",
      "Run the selected trials for every rate of one error channel of the reference model and "
      "every seed, and write success rate and SPL per planner against the rate (sweep.csv, "
      "report.html) to --out");
  cmd->add_option("--channel", o->channel,
                  "the error channel to vary: " + join(reference_error_channels()))
      ->required();
  cmd->add_option("--values", o->values,
                  "its rates, A:B:STEP: A, A+STEP, ... up to B (e.g. 0:0.5:0.1)")
      ->required();
  cmd->add_option("--seeds", o->seeds,
                  "model seeds per rate, from the --llm spec's seed (else its profile's, else 0) "
                  "on; every rate uses the same seeds")
      ->check(whole_number_in(1, 1000))
      ->capture_default_str();
  add_selection_options(*cmd, o->run);
  add_plugin_option(*cmd, o->run.plugins);
  add_model_options(*cmd, o->run);
  add_execution_options(*cmd, o->run);
  add_jobs_option(*cmd, o->run);
  cmd->add_flag("--resume", o->run.plan.resume,
                "finish the sweep in --out without repeating its points' trials");
  cmd->add_option("--out,-o", o->run.out, "sweep directory")->required();
  add_scenarios_option(*cmd, o->run);
  // add_flag_callback: a value given to the flag is a usage error (see add_run_options).
  cmd->add_flag_callback(
      "--trace", [o] { o->run.plan.keep_trace = true; },
      "keep planner traces and timelines in the points' trial records (left out by default)");
  cmd->callback([o] { execute(*o); });
}

}  // namespace lipbench::app
