#include "experiments/selection.h"

#include <algorithm>
#include <set>
#include <stdexcept>
#include <string_view>

namespace lipbench::experiments {

namespace {

/// Keeps the trials whose value of one dimension is listed; every listed value must exist.
void filter(std::vector<const Trial*>& trials, const std::vector<std::string>& wanted,
            const char* option, std::string Trial::*field) {
  if (wanted.empty()) return;
  const std::vector<std::string> known = distinct(trials, field);
  for (const auto& w : wanted) {
    if (std::find(known.begin(), known.end(), w) == known.end()) {
      throw std::invalid_argument(std::string(option) + " " + w +
                                  " matches no trial of the selected experiments (known: " +
                                  (known.empty() ? std::string("none") : join(known)) + ")");
    }
  }
  const std::set<std::string> keep(wanted.begin(), wanted.end());
  std::erase_if(trials, [&](const Trial* t) { return !keep.count(t->*field); });
}

}  // namespace

std::string join(const std::vector<std::string>& items, const char* separator) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : separator) + s;
  return out;
}

std::vector<std::string> distinct(const std::vector<const Trial*>& trials,
                                  std::string Trial::*field) {
  std::set<std::string> values;
  for (const Trial* t : trials) {
    if (!(t->*field).empty()) values.insert(t->*field);
  }
  return {values.begin(), values.end()};
}

std::vector<std::string> selected_experiments(const std::string& experiment) {
  std::vector<std::string> ids;
  if (experiment == "all") return ids;
  std::string_view rest = experiment;
  while (true) {
    const auto comma = rest.find(',');
    std::string id(rest.substr(0, comma));
    if (std::find(ids.begin(), ids.end(), id) == ids.end()) ids.push_back(std::move(id));
    if (comma == std::string_view::npos) break;
    rest = rest.substr(comma + 1);
  }
  return ids;
}

SelectedTrials select_trials(const ScenarioCatalog& catalog, const Selection& selection) {
  SelectedTrials out;
  std::vector<std::string> known;
  for (const auto& e : catalog.experiments()) known.push_back(e.id);
  out.experiments = selected_experiments(selection.experiment);
  if (out.experiments.empty()) out.experiments = known;
  for (const auto& id : out.experiments) {
    if (std::find(known.begin(), known.end(), id) == known.end()) {
      throw std::invalid_argument("--experiment " + (id.empty() ? "''" : id) +
                                  " is unknown (known: " + join(known) + ", all)");
    }
    if (!catalog.loaded(id)) {
      throw std::logic_error("the scenarios were loaded without experiment " + id + "'s trials");
    }
  }
  for (const auto& e : out.experiments) {
    auto of = catalog.trials_of(e);
    out.trials.insert(out.trials.end(), of.begin(), of.end());
  }
  filter(out.trials, selection.envs, "--env", &Trial::env_name);
  filter(out.trials, selection.groups, "--groups", &Trial::group);
  filter(out.trials, selection.constraints, "--constraints", &Trial::constraint);
  filter(out.trials, selection.levels, "--levels", &Trial::level);
  if (out.trials.empty()) throw std::invalid_argument("no trial matches the selection");
  return out;
}

std::vector<PlannerSpec> resolve_planners(const PlannerRegistry& registry,
                                          const std::vector<std::string>& names,
                                          const std::map<std::string, PlannerParams>& params,
                                          const std::vector<LoadedPlugin>& plugins) {
  std::vector<std::string> rows;
  if (names.empty()) {
    for (const char* name : {"lip-llm", "roco", "smart-llm"}) {
      if (registry.contains(name)) rows.push_back(name);
    }
    if (rows.empty()) throw std::invalid_argument("none of lip-llm, roco, smart-llm is registered");
    for (const auto& plugin : plugins) {
      rows.insert(rows.end(), plugin.planners.begin(), plugin.planners.end());
    }
  } else {
    std::set<std::string> seen;
    for (const auto& name : names) {
      if (seen.insert(name).second) rows.push_back(name);
    }
  }
  std::vector<PlannerSpec> specs;
  for (const auto& name : rows) {
    const std::string type = planner_type(name);
    if (type.empty() || !registry.contains(type) || name.size() == type.size() + 1) {
      std::vector<std::string> known;
      for (const auto& info : registry.list()) known.push_back(info.name);
      throw std::invalid_argument("--planners: unknown planner '" + name +
                                  "' (known: " + join(known) + "; a variant is PLANNER@LABEL)");
    }
    const auto found = params.find(name);
    specs.push_back({name, type, found == params.end() ? PlannerParams{} : found->second});
  }
  for (const auto& [name, values] : params) {
    if (std::none_of(specs.begin(), specs.end(),
                     [&name = name](const auto& s) { return s.name == name; })) {
      std::vector<std::string> known;
      for (const auto& s : specs) known.push_back(s.name);
      throw std::invalid_argument("--planner-param " + name + ":...: " + name +
                                  " is not a planner of this run (planners: " + join(known) + ")");
    }
  }
  return specs;
}

WorkUnits make_work_units(const std::vector<std::string>& trial_ids,
                          const std::vector<std::string>& planners, int repeats,
                          const std::optional<Shard>& shard) {
  WorkUnits out;
  for (std::size_t t = 0; t < trial_ids.size(); ++t) {
    for (const auto& p : planners) {
      for (int r = 0; r < repeats; ++r, ++out.all) {
        if (shard && static_cast<int>(out.all % shard->count) != shard->index - 1) continue;
        out.units.push_back({t, {trial_ids[t], p, r}});
      }
    }
  }
  return out;
}

}  // namespace lipbench::experiments
