#pragma once
// Which work a run does: the trials of the selection (filtered by experiment, environment,
// group, constraint and level), the planner rows (defaults, variants, parameters) and the work
// units (trial x planner x repeat) of one shard, in catalog order.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "experiments/run_plan.h"
#include "harness/planner.h"
#include "harness/plugin.h"
#include "metrics/outcome.h"
#include "scenarios/scenario.h"

namespace lipbench::experiments {

/// The trials a selection takes, in catalog order, and the experiments they come from.
struct SelectedTrials {
  std::vector<std::string> experiments;
  std::vector<const Trial*> trials;  ///< owned by the catalog; never empty
};

/// The experiment ids of a selection's `experiment` ("exp1,exp2": each once, in the order given);
/// empty for "all".
std::vector<std::string> selected_experiments(const std::string& experiment);

/// Applies the selection to the catalog. Throws std::invalid_argument naming the option
/// (--experiment, --env, --groups, --constraints, --levels) and the known values for a value
/// that matches no trial, and when nothing is left; std::logic_error when the catalog was loaded
/// without a selected experiment's trials.
SelectedTrials select_trials(const ScenarioCatalog& catalog, const Selection& selection);

/// The planner rows of a run: `names` (each once, in the order given; a variant "type@label" is
/// made by its type), else lip-llm, roco, smart-llm (where registered) followed by every planner
/// the plugins added. `params` holds parameters by row name; a name there that is no row is an
/// error. Throws std::invalid_argument naming the unknown planner or row with the known ones.
std::vector<PlannerSpec> resolve_planners(const PlannerRegistry& registry,
                                          const std::vector<std::string>& names,
                                          const std::map<std::string, PlannerParams>& params,
                                          const std::vector<LoadedPlugin>& plugins);

/// One trial with one planner, one repeat.
struct WorkUnit {
  std::size_t trial;  ///< index into the selected trials
  OutcomeKey key;
  bool operator==(const WorkUnit&) const = default;
};

/// The work units of a run.
struct WorkUnits {
  std::vector<WorkUnit> units;  ///< this shard's, in catalog order
  std::size_t all = 0;          ///< units of the whole run, every shard
};

/// Every (trial, planner, repeat) in that nesting order; shard k of N takes every N-th unit
/// starting from the k-th. `trial_ids` are the selected trials' ids.
WorkUnits make_work_units(const std::vector<std::string>& trial_ids,
                          const std::vector<std::string>& planners, int repeats,
                          const std::optional<Shard>& shard);

/// The distinct non-empty values of one field of the trials, sorted.
std::vector<std::string> distinct(const std::vector<const Trial*>& trials,
                                  std::string Trial::*field);

/// "a, b, c".
std::string join(const std::vector<std::string>& items, const char* separator = ", ");

}  // namespace lipbench::experiments
