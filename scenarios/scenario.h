#pragma once
// Scenarios as data (docs/scenario-format.md): environments, instruction suites and experiment
// definitions loaded from JSON files under a scenarios directory, the trials they define (one per
// environment, instruction, [level,] constraint), their static validation, and the cache of
// minimal step counts (scenarios/min_steps.json). Trial ids: "exp1:A:G2-07:C3",
// "exp2:C:E2-07:L3:C1".

#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "harness/goal.h"
#include "harness/plan.h"
#include "harness/world.h"
#include "metrics/tables.h"
#include "scenarios/goal_parser.h"
#include "scenarios/min_steps.h"
#include "util/result.h"

namespace lipbench {

/// The scenarios directory used when none is given: $LIPBENCH_SCENARIOS when set and non-empty,
/// else PREFIX/share/lipbench/scenarios for an installed program (util/install_paths.h), else
/// `<source dir>/scenarios` fixed at build time.
std::string default_scenarios_dir();

/// A robot constraint of an environment (its "constraints" object; the paper's Conditions 1-3 of
/// §IV-A are C1-C3): the colours some arms may grasp. Arms it does not name grasp every colour.
struct RobotConstraint {
  std::string name;  ///< "C2"
  std::string description;
  std::map<std::string, std::vector<Colour>> grasp;  ///< arm name -> the colours it may grasp
  nlohmann::json json;                               ///< its definition, for fingerprints
};

/// Restricts the arms of `env` as `constraint` says; every other arm may grasp every colour.
void apply_constraint(Environment& env, const RobotConstraint& constraint);

/// An environment file (scenarios/environments/<name>.json).
struct EnvironmentData {
  Environment env;  ///< every declared object; arms unconstrained (every colour)
  /// The robot constraints trials may apply, by name ("C1".."C3" in the shipped environments).
  std::map<std::string, RobotConstraint> constraints;
  /// Per area, its corners in clockwise order as seen from above (for clockwise goals).
  std::map<std::string, std::vector<std::string>> clockwise_rings;
  /// Demonstration placements of all declared objects, by level ("" when not level-dependent),
  /// used by `lipbench execute` without --scenario.
  std::map<std::string, WorldState> demo_placements;
  std::string description;
  std::string file;     ///< path it was read from
  nlohmann::json json;  ///< the document, for fingerprints
  /// The constraint `name`, or nullptr.
  const RobotConstraint* constraint(const std::string& name) const;
};

/// The environment of `data` with every declared object and `constraint` applied, and its demo
/// placement for `level` (the level-free placement, or the only one, when it has none for that
/// level). Errors name the file and what it lacks.
Result<std::pair<Environment, WorldState>> environment_demo(const EnvironmentData& data,
                                                            const std::string& constraint,
                                                            const std::string& level);

/// A hand-written reference plan of an instruction for one trial.
struct ReferencePlan {
  std::string env;
  std::string level;  ///< "" outside Experiment 2
  std::string constraint;
  nlohmann::json steps;  ///< the plan's "steps" array; parsed against the trial environment
  std::string path;      ///< JSON path, e.g. "instructions[0].reference_plans[1]"
};

/// One instruction of a suite.
struct Instruction {
  std::string id;                    ///< "G1-01", "E2-15"
  std::string group;                 ///< the suite id: "G1".."G4", "E2"
  std::string text;                  ///< what planners are told
  std::vector<std::string> objects;  ///< objects present in its trials
  nlohmann::json goal;               ///< the goal's JSON form, bound per environment
  nlohmann::json placements;         ///< array of {"env", ["level",] "objects", ["mobiles"]}
  std::vector<ReferencePlan> reference_plans;
  std::string file;  ///< the suite file
  std::string path;  ///< "instructions[6]"
  nlohmann::json json;
};

/// An instruction suite file (scenarios/exp1/g1.json, ...).
struct Suite {
  std::string id;          ///< "G1"
  std::string name;        ///< "Basic"
  std::string experiment;  ///< the experiment it belongs to: "exp1"
  std::string description;
  std::vector<Instruction> instructions;
  std::string file;
};

/// An experiment file (scenarios/experiments/exp1.json).
struct Experiment {
  std::string id;  ///< "exp1"
  std::string description;
  std::vector<std::string> environments;  ///< "A", "B"
  std::vector<std::string> suites;        ///< suite files, relative to the scenarios directory
  std::vector<std::string> constraints;   ///< names every environment of it defines: "C1".."C3"
  std::vector<std::string> levels;        ///< "L1".."L3"; empty when not level-dependent
  std::string file;
};

/// A cached minimal step count (scenarios/min_steps.json).
struct MinStepsRecord {
  int min_steps = 0;
  std::string method;  ///< how it was obtained
  Plan plan;           ///< reference plan of exactly min_steps rounds
  nlohmann::json plan_json;
  std::string fingerprint;  ///< of the trial it was computed for
};

/// One trial: an environment, an instruction, a constraint [and a level].
struct Trial {
  std::string id;          ///< "exp1:A:G2-07:C3" or "exp2:C:E2-07:L3:C1"
  std::string experiment;  ///< "exp1"
  std::string env_name;    ///< "A"
  std::string instruction_id;
  std::string group;       ///< suite id
  std::string level;       ///< "" outside Experiment 2
  std::string constraint;  ///< a constraint of the environment: "C1".."C3"
  std::string text;
  Environment env;  ///< only the instruction's objects; the constraint applied
  WorldState initial;
  Goal goal;
  std::vector<ReferencePlan> reference_plans;  ///< hand-written ones for this trial
  std::optional<MinStepsRecord> min_steps;     ///< from the cache when its fingerprint matches
  std::string fingerprint;                     ///< hash of everything l_i depends on (hex)
  std::string file;                            ///< the suite file
  std::string path;                            ///< the instruction's JSON path
};

/// The parts of a trial id.
struct TrialIdParts {
  std::string experiment, env, instruction, level, constraint;
};
/// "exp1:A:G2-07:C3" (no level) or "exp2:C:E2-07:L3:C1".
std::string make_trial_id(const TrialIdParts& parts);
/// Splits a trial id; an error for a malformed one.
Result<TrialIdParts> parse_trial_id(const std::string& id);

/// Reads one environment file; errors name the file and the JSON path.
Result<EnvironmentData> load_environment_file(const std::string& path);
/// Reads one instruction suite file.
Result<Suite> load_suite_file(const std::string& path);
/// Reads one experiment file.
Result<Experiment> load_experiment_file(const std::string& path);

/// Every scenario of a scenarios directory, statically validated: names resolve, placements are
/// physically valid, goals bind and are consistent, no goal holds at step 0, ids are unique.
class ScenarioCatalog {
 public:
  /// Loads `dir` (experiments/*.json, environments/*.json, the suites the experiments list, and
  /// min_steps.json when present). `overrides` are files that replace the document of the same
  /// kind and name or id, or add a suite to the experiment it names. `experiments`: the ids of
  /// the experiments whose suites, trials and min-steps records are read (every experiment when
  /// empty; an id that names none is ignored); every experiment and environment document is read
  /// and checked whatever it holds, so experiments() names them all. All errors are collected;
  /// the error message has one line per problem.
  static Result<ScenarioCatalog> load(const std::string& dir,
                                      const std::vector<std::string>& overrides = {},
                                      const std::vector<std::string>& experiments = {});

  const std::string& directory() const { return dir_; }
  /// The trials of the loaded experiments, in catalog order.
  const std::vector<Trial>& trials() const { return trials_; }
  /// Trials of one experiment, in catalog order; all when `experiment` is empty.
  std::vector<const Trial*> trials_of(const std::string& experiment) const;
  /// The trial with this id, or nullptr.
  const Trial* find(const std::string& id) const;
  /// Every experiment of the directory, in id order, whether its trials were loaded or not.
  const std::vector<Experiment>& experiments() const { return experiments_; }
  /// Whether the experiment's suites and trials were loaded (load's `experiments`).
  bool loaded(const std::string& experiment) const;
  /// The suites of the loaded experiments.
  const std::vector<Suite>& suites() const { return suites_; }
  /// The environment of this name, or nullptr.
  const EnvironmentData* environment(const std::string& name) const;
  /// Files each trial depends on (its environment, suite and experiment files).
  std::vector<std::string> files_of(const Trial& trial) const;
  /// Path of the min-steps cache file (it may not exist).
  std::string min_steps_file() const { return dir_ + "/min_steps.json"; }

  /// environment_demo of the environment `name`; for `lipbench execute` without --scenario.
  /// Errors name what is unknown.
  Result<std::pair<Environment, WorldState>> demo(const std::string& env,
                                                  const std::string& constraint,
                                                  const std::string& level) const;

 private:
  std::string dir_;
  std::map<std::string, EnvironmentData> environments_;
  std::vector<Experiment> experiments_;
  std::vector<Suite> suites_;
  std::vector<Trial> trials_;
  std::map<std::string, std::size_t> by_id_;
  std::map<std::string, std::string> trial_experiment_file_;
  std::vector<std::string> scope_;  ///< load's `experiments`, sorted; empty: every experiment
};

/// The outcome of validating one trial dynamically.
struct TrialValidation {
  std::string id;
  std::optional<MinStepsResult> computed;  ///< the search's result, when it succeeded
  std::vector<std::string> errors;         ///< "file: path: message" lines
};

/// The table layouts of the catalog's loaded experiments, in id order (metrics/tables.h
/// experiment_table_specs makes their tables): each experiment's suites, environments,
/// constraints and levels as its files list them.
std::vector<ExperimentLayout> experiment_layouts(const ScenarioCatalog& catalog);

/// Options of validate_trials.
struct ValidationOptions {
  MinStepsOptions search;
  /// Compare the recomputed l_i and check the cached plan against scenarios/min_steps.json.
  bool check_cache = true;
};

/// Validates trials dynamically: each must be solvable (the search finds a plan the simulator
/// executes to success; that is l_i), its cached record must match the recomputation, and its
/// hand-written reference plans must execute to success in at least l_i steps.
std::vector<TrialValidation> validate_trials(const ScenarioCatalog& catalog,
                                             const std::vector<const Trial*>& trials,
                                             const ValidationOptions& options = {});

/// Checks a trial's cached record without searching: its plan executes to success with the goal
/// in exactly min_steps rounds. Empty when fine or when there is no record.
std::vector<std::string> check_cached_min_steps(const Trial& trial);

/// The new text of a min_steps.json and how it differs from the old one, by record.
struct MinStepsUpdate {
  std::string text;  ///< the whole file
  int added = 0;     ///< records of trials the file had no record of
  int changed = 0;   ///< records rewritten: stale, another l_i, or a cached plan that fails
  int kept = 0;      ///< records left byte-identical, current or not
  int removed = 0;   ///< records of ids that name no trial of the catalog (`remove_unknown`)
};

/// Records the searched trials of `results` (those with a computed result) in `text`, the
/// current content of min_steps.json (`file`, for errors; empty when there is none), a file of
/// one record per line as this function writes it. A trial's line is rewritten in place only
/// when its record is stale, gives another l_i than the search or has a plan that fails
/// (check_cached_min_steps); a trial without a record gets a new line after the record of the
/// nearest trial before it in catalog order (at the front when there is none); every other line
/// stays byte-identical, in its order (the record before an appended last one gains its comma).
/// `remove_unknown` drops the records whose id names no trial of the catalog (used when every
/// trial was searched). A text not in this layout is an error naming the file and line.
Result<MinStepsUpdate> update_min_steps_text(const ScenarioCatalog& catalog,
                                             const std::vector<TrialValidation>& results,
                                             const std::string& file, const std::string& text,
                                             bool remove_unknown);

/// JSON summary of a trial as `scenarios list --json` prints it: id, experiment, env,
/// instruction_id, group or level, constraint, text, min_steps (null when not cached).
nlohmann::json trial_summary_json(const Trial& trial);

}  // namespace lipbench
