// `lipbench calibrate`: fits a model profile's error-channel rates to the paper's Tables II and
// III (experiments/calibration.h) and writes the profile with its seeds, the residual of every
// fitted cell and the optimiser's trace.

#include <fmt/format.h>

#include <iostream>
#include <memory>
#include <optional>

#include "app/commands.h"
#include "app/llm_options.h"
#include "app/plugin_options.h"
#include "experiments/build_info.h"
#include "experiments/calibration.h"
#include "experiments/experiment_runner.h"
#include "util/strings.h"

namespace lipbench::app {

namespace {

struct CalibrateFlags {
  experiments::CalibrationPlan plan;
  std::string profile;
  std::string out;
  std::string work;
  std::string scenarios, paper_file;
  std::uint64_t seed = 1;
  std::optional<std::uint64_t> check_seed;  ///< empty: seed + 1
  bool no_check = false;
};

void execute(const CalibrateFlags& flags) {
  experiments::CalibrationPlan plan = flags.plan;
  auto start = llm::read_profile(llm::profile_path(flags.profile));
  if (!start) throw std::invalid_argument(start.error().message);
  plan.start = *start;
  plan.seed = flags.seed;
  if (!flags.no_check) plan.check_seed = flags.check_seed.value_or(flags.seed + 1);
  if (plan.planners.empty()) {
    for (const auto& [planner, model] : experiments::paper_model_pairing()) {
      if (model == plan.start.model) plan.planners.push_back(planner);
    }
    if (plan.planners.empty()) {
      throw std::invalid_argument("calibrate: no planner of the paper ran on " + plan.start.model +
                                  "; name the planners whose rows constrain it with --planners");
    }
  }
  plan.scenarios = flags.scenarios;
  plan.paper_file = flags.paper_file;
  const std::filesystem::path out = flags.out.empty()
                                        ? std::filesystem::path(plan.start.model + ".json")
                                        : std::filesystem::path(flags.out);
  plan.work_dir = flags.work.empty() ? std::filesystem::path(out.string() + ".work")
                                     : std::filesystem::path(flags.work);
  const PlannerRegistry registry = make_planner_registry({}, nullptr);
  LlmOptions llm;
  llm.cache_mode = "off";
  // Every evaluation runs on the same scenarios: loaded once.
  const experiments::RunComponents components{registry,
                                              {},
                                              make_model_opener(llm, llm::CacheMode::off),
                                              experiments::load_calibration_scenarios(plan)};
  std::atomic<bool> stop{false};
  std::cout << fmt::format("calibrating {} on Tables II and III from the rows of {} ({})\n",
                           plan.start.model, join(plan.planners), plan.algorithm);
  experiments::CalibrationResult result = experiments::calibrate(plan, components, stop, std::cout);
  result.profile.profile_version = plan.start.profile_version + 1;
  result.profile.calibration["command_line"] = experiments::process_command_line();
  result.profile.calibration["lipbench_version"] = experiments::build_versions()["lipbench"];
  result.profile.calibration["git_revision"] = experiments::git_revision();
  llm::write_profile(out, result.profile);
  std::cout << fmt::format("wrote {} (objective {:.4f} after {} evaluations)\n", out.string(),
                           result.objective, result.evaluations);
}

}  // namespace

void add_calibrate_command(CLI::App& program) {
  auto o = std::make_shared<CalibrateFlags>();
  CLI::App* cmd = program.add_subcommand(
      "calibrate",
      "Fit a model profile's error-channel rates to the paper's Tables II and III (NLopt, common "
      "random numbers) and write the profile with residuals and the optimiser's trace");
  cmd->add_option("--profile", o->profile,
                  "the starting profile, NAME (shipped) or PATH; its model names the result")
      ->required();
  cmd->add_option("--planners", o->plan.planners,
                  "the planners whose rows constrain the profile (default: those the paper ran on "
                  "the profile's model)")
      ->delimiter(',');
  cmd->add_option("--channels", o->plan.channels,
                  "the channels fitted (default: those of the acts the planners ask for)")
      ->delimiter(',');
  cmd->add_option("--groups", o->plan.groups, "restrict the trials to these groups of Table II")
      ->delimiter(',');
  cmd->add_option("--algorithm", o->plan.algorithm, "NLopt algorithm")
      ->check(CLI::IsMember({"bobyqa", "cobyla", "neldermead"}))
      ->capture_default_str();
  cmd->add_option("--max-evals", o->plan.max_evaluations, "evaluations of the objective")
      ->check(whole_number_in(1, 100000))
      ->capture_default_str();
  cmd->add_option("--max-time", o->plan.max_time_s,
                  "wall-clock budget in seconds: no evaluation starts after it (0: none)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--initial-step", o->plan.initial_step,
                  "first step of the optimiser in the unit cube of the rates")
      ->check(CLI::Range(0.001, 1.0))
      ->capture_default_str();
  cmd->add_option("--repeats", o->plan.repeats, "repeats of every trial per evaluation")
      ->check(whole_number_in(1, 1000))
      ->capture_default_str();
  cmd->add_option("--seed", o->seed, "the model's seed in every evaluation")->capture_default_str();
  auto* check = cmd->add_option(
      "--check-seed", o->check_seed,
      "after the fit, score the fitted rates once more with this model seed, draws no evaluation "
      "saw, recorded as calibration.check (default: --seed + 1)");
  cmd->add_flag("--no-check", o->no_check, "skip that check")->excludes(check);
  cmd->add_option("--success-weight", o->plan.success_weight, "weight of success-rate errors")
      ->capture_default_str();
  cmd->add_option("--spl-weight", o->plan.spl_weight, "weight of SPL errors")
      ->capture_default_str();
  cmd->add_option("--jobs,-j", o->plan.jobs,
                  "trials run in parallel (default: one per hardware "
                  "thread)")
      ->check(whole_number_in(0, 4096));
  cmd->add_option("--out,-o", o->out, "the fitted profile (default: MODEL.json)");
  cmd->add_option("--work", o->work, "where evaluations run (default: OUT.work)");
  add_scenarios_dir_option(*cmd, o->scenarios);
  cmd->add_option("--paper-file", o->paper_file, "the paper's values (JSON)");
  cmd->callback([o] { execute(*o); });
}

}  // namespace lipbench::app
