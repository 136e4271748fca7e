#pragma once
// `lipbench calibrate`: fits the error-channel rates of a model profile to the paper's Tables II
// and III (Experiment 1) with a derivative-free optimiser (NLopt), on common random numbers: every
// evaluation runs the same trials with the same seeds and repeats, so that two rate vectors are
// compared on the same draws. Tables IV and V are never read: they are the validation.
// docs/fidelity.md describes the fit and its results.

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "experiments/run_plan.h"
#include "llm_backends/reference/model_profile.h"

namespace lipbench::experiments {

/// The paper's pairing of planners and modelled models (section IV): LiP-LLM ran on
/// text-davinci-003, RoCo and SMART-LLM on gpt-4-0613. Planner -> profile name.
const std::map<std::string, std::string>& paper_model_pairing();

/// The tables a calibration fits (the paper's Experiment 1).
inline const std::vector<std::string> kFittedTables{"II", "III"};

/// What to fit and how.
struct CalibrationPlan {
  llm::ModelProfile start;  ///< the starting rates, the seed and the latency preset; its model
                            ///< name names the result
  /// The planners whose rows of Tables II and III constrain the profile (the planners the paper
  /// ran on this model), >= 1.
  std::vector<std::string> planners;
  /// The channels fitted; empty: those of the acts the planners' prompts ask for
  /// (channels_asked_by). The others keep their starting rates.
  std::vector<std::string> channels;
  std::string algorithm = "cobyla";  ///< cobyla, bobyqa or neldermead (NLopt's LN_*); BOBYQA moves
                                     ///< a start nearer a bound than the first step inwards
  int max_evaluations = 40;          ///< evaluations of the objective, >= 1
  /// Wall-clock budget in seconds: no evaluation starts after it (0: none). The best point so
  /// far is the result.
  double max_time_s = 0;
  double initial_step = 0.15;  ///< first step in the unit cube of the rates, (0, 1]
  int repeats = 2;             ///< repeats per trial and evaluation (common seeds), >= 1
  std::uint64_t seed = 1;      ///< the model's seed in every evaluation
  /// After the fit, the fitted rates are scored once more with this model seed (the same trials
  /// and repeats, draws no evaluation saw) and the result is recorded as `calibration.check`
  /// (null when absent or when the fit was stopped). Must differ from `seed`.
  std::optional<std::uint64_t> check_seed;
  double success_weight = 1.0;       ///< weight of the squared success-rate error of a cell
  double spl_weight = 1.0;           ///< weight of the squared SPL error of a cell
  int jobs = 0;                      ///< trials in parallel (0: one per hardware thread)
  std::filesystem::path scenarios;   ///< empty: the default scenarios directory
  std::filesystem::path paper_file;  ///< empty: the default paper values
  std::filesystem::path work_dir;    ///< where each evaluation's run is written (and replaced)
  std::vector<std::string> groups;   ///< restrict the trials (empty: every group of Table II)
};

/// The channels whose acts a built-in planner's prompts ask for: LiP-LLM scores skills and writes
/// a dependency graph; RoCo speaks in a dialogue and writes names, rounds and allocations in free
/// text; SMART-LLM writes a decomposition, names and allocations in free text. Every planner reads
/// the instruction, remembers the world and plans transfers between areas. Throws
/// std::invalid_argument for another planner.
std::vector<std::string> channels_asked_by(const std::vector<std::string>& planners);

/// The fitted profile (its rates, seed, and in `calibration` the plan, the residual of every
/// fitted cell and the optimiser's trace).
struct CalibrationResult {
  llm::ModelProfile profile;
  double objective = 0;  ///< the weighted sum of squared errors at the fitted rates
  int evaluations = 0;
};

/// The experiment a calibration runs (Tables II and III); Experiment 2 is the validation.
inline constexpr std::string_view kCalibrationExperiment = "exp1";

/// The scenario catalog a calibration's evaluations share (RunComponents::scenarios): only
/// kCalibrationExperiment's suites, trials and min-steps records are built, every experiment
/// and environment document read and checked (load_plan_scenarios). Throws std::runtime_error
/// with the catalog's errors.
std::shared_ptr<const ScenarioCatalog> load_calibration_scenarios(const CalibrationPlan& plan);

/// Runs the calibration; prints one line per evaluation to `log`. Throws std::invalid_argument
/// for a bad plan, std::runtime_error when a run fails.
CalibrationResult calibrate(const CalibrationPlan& plan, const RunComponents& components,
                            const std::atomic<bool>& stop, std::ostream& log);

}  // namespace lipbench::experiments
