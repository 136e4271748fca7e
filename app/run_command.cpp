// `lipbench run` (any subset of the experiments, in a thread pool, resumable, shardable) and
// `lipbench reproduce` (every trial of Tables II–V with the three planners, then the tables
// beside the paper's). Ctrl-C stops starting trials; the ones in flight finish and are written,
// and the run can be finished with --resume.

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <set>

#include "app/commands.h"
#include "app/llm_options.h"
#include "app/plugin_options.h"
#include "app/run_flags.h"
#include "experiments/calibration.h"
#include "experiments/experiment_runner.h"
#include "experiments/studies.h"

namespace lipbench::app {

namespace {

/// Throws the exit status of a run that did not end complete (docs/reliability.md).
void exit_on(experiments::RunStatus status, const std::string& failure, std::int64_t replay_misses,
             const char* what) {
  if (status == experiments::RunStatus::failed) {
    std::cerr << "lipbench: error: the " << what << " stopped: " << failure << "\n";
    throw ExitStatus{2};
  }
  if (status == experiments::RunStatus::interrupted) throw ExitStatus{130};
  if (status == experiments::RunStatus::incomplete || replay_misses > 0) throw ExitStatus{1};
}

/// Runs the flags' run; `scenarios`: the catalog loaded already (null: the run loads it).
void execute(const RunFlags& flags, std::shared_ptr<const ScenarioCatalog> scenarios = nullptr) {
  const experiments::RunPlan plan = make_plan(flags);
  std::vector<LoadedPlugin> plugins;
  const PlannerRegistry registry = make_planner_registry(flags.plugins, &plugins);
  const experiments::RunComponents components{registry, plugins,
                                              make_model_opener(flags.llm, plan.models.cache_mode),
                                              std::move(scenarios)};
  experiments::RunOutcome outcome;
  {
    StopSignals signals;
    outcome = experiments::run_experiments(plan, components, stop_requested());
  }
  exit_on(outcome.status, outcome.failure, outcome.replay_misses, "run");
}

/// The flags of `reproduce` beyond those of a run: its studies.
struct ReproduceFlags {
  RunFlags run;
  /// --same-model SPEC[,SPEC...] (repeatable); not given: the profiles of the paper's pairing.
  std::vector<std::string> same_model;
  std::string ablation = "subset";  ///< --ablation subset|full|off
  bool llm_given = false;           ///< --llm was given: no pairing, no noiseless run
};

/// The channels with a rate above zero in some model of the plan, in the order of `channels`:
/// read from each model's identity, which states every rate in effect (a profile's included).
std::vector<std::string> active_channels(const experiments::RunPlan& plan,
                                         const std::vector<std::string>& channels) {
  std::vector<llm::BackendSpec> specs{plan.models.default_model};
  for (const auto& [planner, spec] : plan.models.per_planner) specs.push_back(spec);
  const llm::LanguageModelRegistry registry = make_llm_registry();
  std::vector<std::string> active;
  for (const auto& channel : channels) {
    for (const auto& spec : specs) {
      if (spec.kind != "reference") continue;
      const auto settings = registry.create(spec)->identity().settings;
      const auto it = settings.find(channel);
      if (it != settings.end() && std::strtod(it->second.c_str(), nullptr) > 0) {
        active.push_back(channel);
        break;
      }
    }
  }
  return active;
}

/// The studies of the flags: the ablation's channels and trials, the same-model list.
experiments::StudyPlan make_study_plan(const ReproduceFlags& flags,
                                       const experiments::RunPlan& plan) {
  experiments::StudyPlan studies;
  for (const auto& item : flags.same_model) {
    if (item == "none") continue;
    for (auto& spec : llm::parse_backend_spec_list(item)) studies.same_model.push_back(spec);
  }
  if (flags.same_model.empty()) {
    // Default: every planner on each model of the paper's pairing (gpt-4-0613, text-davinci-003).
    std::set<std::string> profiles;
    for (const auto& [planner, model] : experiments::paper_model_pairing()) profiles.insert(model);
    for (const auto& model : profiles) {
      studies.same_model.push_back(llm::BackendSpec::parse("reference:profile=" + model));
    }
  }
  if (flags.ablation != "off") {
    studies.ablation_channels = active_channels(plan, reference_error_channels());
    studies.ablation_selection = plan.selection;
    if (flags.ablation == "subset") {
      // Experiment 1 in Environments A and B under constraint C3 (126 of the 513 scenario
      // trials, every group): the strictest condition, where every channel acts (constraint_noise
      // too, and transfer_slip on B's transfers between areas), and small enough that the default
      // reproduction stays within its 60 s on two cores (docs/running-experiments.md);
      // --ablation full runs every trial.
      studies.ablation_selection.experiment = "exp1";
      studies.ablation_selection.envs = {"A", "B"};
      studies.ablation_selection.constraints = {"C3"};
    }
  }
  return studies;
}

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

/// Runs one reproduction run and its studies (the ablation and the same-model tables), all on
/// the scenarios loaded once.
void run_with_studies(const ReproduceFlags& flags, const RunFlags& run,
                      std::shared_ptr<const ScenarioCatalog> scenarios) {
  const experiments::RunPlan plan = make_plan(run);
  const experiments::StudyPlan studies = make_study_plan(flags, plan);
  std::vector<LoadedPlugin> plugins;
  const PlannerRegistry registry = make_planner_registry(run.plugins, &plugins);
  const experiments::RunComponents components{
      registry, plugins, make_model_opener(run.llm, plan.models.cache_mode), std::move(scenarios)};
  StopSignals signals;
  const experiments::RunOutcome outcome =
      experiments::run_experiments(plan, components, stop_requested());
  if (outcome.status != experiments::RunStatus::complete || outcome.replay_misses > 0) {
    exit_on(outcome.status, outcome.failure, outcome.replay_misses, "run");
  }
  if (studies.ablation_channels.empty() && flags.ablation != "off") {
    std::cout << "lipbench: no ablation: no error channel has a rate above zero in the models of "
                 "the run\n";
  }
  const experiments::StudyOutcome study =
      experiments::run_studies(plan, studies, components, stop_requested(), &outcome.trials);
  if (!study.tables.empty()) {
    std::cout << "  wrote " << (plan.out / "studies.md").string()
              << " (and studies.csv, studies.json; report.html shows them)\n";
  }
  exit_on(study.status, study.failure, 0, "studies");
}

/// With --llm: that model for every planner. Without: the noiseless model first (one repeat: it
/// is deterministic) in OUT/noiseless, then the paper's pairing of profiles with the noiseless
/// model's tables beside its own, and the studies on the pairing.
void reproduce(const ReproduceFlags& flags) {
  RunFlags run = flags.run;
  run.plan.fresh = !run.plan.resume;
  // Every run of the reproduction reads the same scenarios.
  const auto scenarios =
      experiments::load_plan_scenarios(run.scenarios, run.plan.selection.experiment);
  if (flags.llm_given) {
    run_with_studies(flags, run, scenarios);
    return;
  }
  RunFlags noiseless = run;
  noiseless.out = (std::filesystem::path(run.out) / "noiseless").string();
  noiseless.plan.repeats = 1;
  execute(noiseless, scenarios);
  add_paper_pairing(run);
  run.plan.tables.baseline = std::filesystem::path(noiseless.out) / "tables.json";
  run_with_studies(flags, run, scenarios);
}

}  // namespace

void add_run_command(CLI::App& program) {
  auto o = std::make_shared<RunFlags>();
  CLI::App* cmd = program.add_subcommand(
      "run",
      "Run trials of the experiments (any subset) and write trials.jsonl, the manifest and "
      "the tables to --out");
  add_run_options(*cmd, *o);
  cmd->callback([o] { execute(*o); });
}

void add_reproduce_command(CLI::App& program) {
  auto f = std::make_shared<ReproduceFlags>();
  RunFlags* o = &f->run;
  o->out = "results/latest";
  o->plan.tables.paper = true;
  // The paper's experiments only: other experiment files of the scenarios directory (the
  // reference model's generality set `dev`, a user's own) are run with `run --experiment`.
  o->plan.selection.experiment = "exp1,exp2";
  CLI::App* cmd = program.add_subcommand(
      "reproduce",
      "Run every trial of Tables II-V with LiP-LLM, RoCo and SMART-LLM and write the tables "
      "beside the paper's, then the ablation and same-model tables (a fresh run each time "
      "unless --resume). Without --llm the planners run on the paper's pairing of models (the "
      "reference model's profiles), and the noiseless model's run in OUT/noiseless is shown "
      "beside it");
  cmd->add_option("--out,-o", o->out, "run directory")->capture_default_str();
  add_planners_option(*cmd, *o);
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
  cmd->add_option("--same-model", f->same_model,
                  "models to run every planner on, SPEC[,SPEC...] (repeatable; default: "
                  "reference:profile=gpt-4-0613 and reference:profile=text-davinci-003; none: no "
                  "same-model table)");
  cmd->add_option(
         "--ablation", f->ablation,
         "the ablation's trials: subset (Experiment 1 in Environments A and B under C3), full "
         "(every trial) or off")
      ->check(CLI::IsMember({"subset", "full", "off"}))
      ->capture_default_str();
  cmd->callback([f, cmd] {
    ReproduceFlags flags = *f;
    flags.llm_given = cmd->get_option("--llm")->count() > 0;
    reproduce(flags);
  });
}

}  // namespace lipbench::app
