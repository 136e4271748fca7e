// ScenarioCatalog::load in its phases: override files, environments, experiments, suites,
// instruction ids, the min-steps cache, the trials, and the reference plans' environments.

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>
#include <string_view>

#include "scenarios/documents.h"
#include "scenarios/min_steps_cache.h"
#include "scenarios/scenario.h"
#include "util/strings.h"

namespace lipbench {

using namespace scenario_detail;
namespace fs = std::filesystem;

namespace {

/// "C1, C2, C3": the constraints an environment defines, or "none".
std::string defined_constraints(const EnvironmentData& data) {
  std::vector<std::string> names;
  for (const auto& [name, constraint] : data.constraints) names.push_back(name);
  return names.empty() ? std::string("none") : join(names, ", ");
}

/// The .json files directly in `dir`/`sub`, sorted; none when that folder is absent.
std::vector<std::string> json_files(const std::string& dir, const std::string& sub) {
  std::error_code ec;
  std::vector<std::string> files;
  const fs::path folder = fs::path(dir) / sub;
  if (!fs::is_directory(folder, ec)) return files;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    // Anything named *.json is read, so that a directory or a special file of that name
    // is an error naming it rather than skipped.
    if (entry.path().extension() == ".json") files.push_back(entry.path().generic_string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

/// The override files' documents by path; a file of another kind is an error.
std::map<std::string, json> read_overrides(const std::vector<std::string>& overrides,
                                           std::vector<std::string>& errors) {
  std::map<std::string, json> override_docs;
  for (const auto& file : overrides) {
    auto doc = read_json_file(file);
    if (!doc) {
      errors.push_back(doc.error().message);
      continue;
    }
    const std::string kind = document_kind(*doc);
    if (kind != "environment" && kind != "instruction_suite" && kind != "experiment") {
      errors.push_back(file +
                       ": kind: expected \"environment\", \"instruction_suite\" or "
                       "\"experiment\"");
      continue;
    }
    override_docs[file] = *doc;
  }
  return override_docs;
}

/// The environments of `dir`/environments by name, an override replacing the file of its name.
std::map<std::string, EnvironmentData> load_environments(
    const std::string& dir, const std::map<std::string, json>& override_docs,
    std::vector<std::string>& errors) {
  std::map<std::string, EnvironmentData> environments;
  std::map<std::string, std::string> env_override_by_name;
  for (const auto& [file, doc] : override_docs) {
    if (document_kind(doc) != "environment") continue;
    if (auto data = parse_environment(doc, file, errors)) {
      env_override_by_name[data->env.name] = file;
      environments[data->env.name] = std::move(*data);
    }
  }
  for (const auto& file : json_files(dir, "environments")) {
    auto doc = read_json_file(file);
    if (!doc) {
      errors.push_back(doc.error().message);
      continue;
    }
    auto data = parse_environment(*doc, file, errors);
    if (!data) continue;
    const std::string stem = fs::path(file).stem().string();
    if (data->env.name != stem) {
      errors.push_back(file + ": name: environment '" + data->env.name +
                       "' must be in a file named " + data->env.name + ".json");
    }
    if (env_override_by_name.count(data->env.name)) continue;
    if (environments.count(data->env.name)) {
      errors.push_back(file + ": name: duplicate environment '" + data->env.name + "'");
      continue;
    }
    environments[data->env.name] = std::move(*data);
  }
  return environments;
}

/// The experiments of `dir`/experiments and the overrides (which replace the file of their id),
/// sorted by id; duplicate ids and an empty directory are errors.
std::vector<Experiment> load_experiments(const std::string& dir,
                                         const std::map<std::string, json>& override_docs,
                                         std::vector<std::string>& errors) {
  std::set<std::string> experiment_override_ids;
  std::vector<Experiment> experiments;
  for (const auto& [file, doc] : override_docs) {
    if (document_kind(doc) != "experiment") continue;
    if (auto e = parse_experiment(doc, file, errors)) {
      experiment_override_ids.insert(e->id);
      experiments.push_back(std::move(*e));
    }
  }
  for (const auto& file : json_files(dir, "experiments")) {
    auto doc = read_json_file(file);
    if (!doc) {
      errors.push_back(doc.error().message);
      continue;
    }
    auto e = parse_experiment(*doc, file, errors);
    if (!e || experiment_override_ids.count(e->id)) continue;
    experiments.push_back(std::move(*e));
  }
  std::sort(experiments.begin(), experiments.end(),
            [](const Experiment& a, const Experiment& b) { return a.id < b.id; });
  for (std::size_t i = 1; i < experiments.size(); ++i) {
    if (experiments[i].id == experiments[i - 1].id) {
      errors.push_back(experiments[i].file + ": id: duplicate experiment '" + experiments[i].id +
                       "' (also " + experiments[i - 1].file + ")");
    }
  }
  if (experiments.empty() && errors.empty()) {
    errors.push_back(dir + ": no experiment files in " + dir + "/experiments");
  }
  return experiments;
}

/// The catalog's suites and which belong to each experiment.
struct CatalogSuites {
  std::vector<Suite> suites;
  std::map<std::string, std::vector<std::string>> by_experiment;  ///< experiment -> suite ids
};

/// Whether `experiment` is in `scope` (sorted; empty: every experiment).
bool in_scope(const std::vector<std::string>& scope, std::string_view experiment) {
  return scope.empty() || std::binary_search(scope.begin(), scope.end(), experiment);
}

/// The suites the experiments of `scope` list, replaced by overrides of the same id, plus new
/// override suites (appended to their experiment's `suites`). Also checks every experiment's
/// environments and that each of them defines every constraint the experiment lists.
CatalogSuites load_suites(const std::string& dir, const std::map<std::string, json>& override_docs,
                          std::vector<Experiment>& experiments,
                          const std::map<std::string, EnvironmentData>& environments,
                          const std::vector<std::string>& scope, std::vector<std::string>& errors) {
  CatalogSuites out;
  std::map<std::string, Suite> suite_overrides;  // by id
  for (const auto& [file, doc] : override_docs) {
    if (document_kind(doc) != "instruction_suite") continue;
    if (auto s = parse_suite(doc, file, errors)) suite_overrides[s->id] = std::move(*s);
  }
  std::set<std::string> suite_ids;
  std::set<std::string> used_overrides;
  for (auto& e : experiments) {
    for (std::size_t i = 0; i < e.environments.size(); ++i) {
      auto env = environments.find(e.environments[i]);
      if (env == environments.end()) {
        errors.push_back(e.file + ": " + index_path("environments", i) + ": unknown environment '" +
                         e.environments[i] + "'");
        continue;
      }
      for (std::size_t k = 0; k < e.constraints.size(); ++k) {
        if (env->second.constraint(e.constraints[k])) continue;
        errors.push_back(e.file + ": " + index_path("constraints", k) + ": environment " +
                         e.environments[i] + " defines no constraint '" + e.constraints[k] + "' (" +
                         env->second.file + " defines " + defined_constraints(env->second) + ")");
      }
    }
    if (!in_scope(scope, e.id)) continue;
    for (std::size_t i = 0; i < e.suites.size(); ++i) {
      const std::string file = (fs::path(dir) / e.suites[i]).generic_string();
      auto doc = read_json_file(file);
      if (!doc) {
        errors.push_back(e.file + ": " + index_path("suites", i) + ": " + doc.error().message);
        continue;
      }
      auto suite = parse_suite(*doc, file, errors);
      if (!suite) continue;
      if (auto it = suite_overrides.find(suite->id); it != suite_overrides.end()) {
        suite = it->second;
        used_overrides.insert(suite->id);
      }
      if (suite->experiment != e.id) {
        errors.push_back(suite->file + ": experiment: the suite names experiment '" +
                         suite->experiment + "' but " + e.file + " lists it");
      }
      if (!suite_ids.insert(suite->id).second) {
        errors.push_back(suite->file + ": id: duplicate suite id '" + suite->id + "'");
        continue;
      }
      out.by_experiment[e.id].push_back(suite->id);
      out.suites.push_back(std::move(*suite));
    }
  }
  for (auto& [id, suite] : suite_overrides) {
    if (used_overrides.count(id)) continue;
    auto e =
        std::find_if(experiments.begin(), experiments.end(),
                     [&suite = suite](const Experiment& x) { return x.id == suite.experiment; });
    if (e == experiments.end()) {
      errors.push_back(suite.file + ": experiment: unknown experiment '" + suite.experiment + "'");
      continue;
    }
    if (!in_scope(scope, e->id)) continue;
    if (!suite_ids.insert(id).second) {
      errors.push_back(suite.file + ": id: duplicate suite id '" + id + "'");
      continue;
    }
    e->suites.push_back(relative_to(dir, suite.file));
    out.by_experiment[e->id].push_back(id);
    out.suites.push_back(suite);
  }
  return out;
}

/// Instruction ids are unique over the catalog.
void check_instruction_ids(const std::vector<Suite>& suites, std::vector<std::string>& errors) {
  std::map<std::string, std::string> instruction_owner;
  for (const auto& s : suites) {
    for (const auto& ins : s.instructions) {
      auto [it, fresh] = instruction_owner.insert({ins.id, s.file});
      if (!fresh) {
        errors.push_back(ins.file + ": " + ins.path + ".id: duplicate instruction id '" + ins.id +
                         "' (also in " + it->second + ")");
      }
    }
  }
}

/// The environment restricted to the instruction's objects (in the environment's order);
/// std::nullopt after an error for an object the environment does not declare.
std::optional<Environment> instruction_environment(const EnvironmentData& data,
                                                   const std::string& env_name,
                                                   const Instruction& ins, Reader& r) {
  Environment base = data.env;
  base.objects.clear();
  bool objects_ok = true;
  for (std::size_t k = 0; k < ins.objects.size(); ++k) {
    const ObjectSpec* spec = data.env.find_object(ins.objects[k]);
    if (!spec) {
      r.error(index_path(child_path(ins.path, "objects"), k),
              "object '" + ins.objects[k] + "' is not declared in environment " + env_name + " (" +
                  data.file + ")");
      objects_ok = false;
    }
  }
  if (!objects_ok) return std::nullopt;
  for (const auto& o : data.env.objects) {
    if (std::find(ins.objects.begin(), ins.objects.end(), o.name()) != ins.objects.end()) {
      base.objects.push_back(o);
    }
  }
  return base;
}

/// The instruction's placement for the environment and level, with its JSON path; nullptr
/// after an error when there is none. A second one is an error (the last one counts).
const json* find_placement(const Instruction& ins, const std::string& env_name,
                           const std::string& level, const std::string& experiment, Reader& r,
                           std::string& placement_path) {
  const json* placement = nullptr;
  for (std::size_t k = 0; k < ins.placements.size(); ++k) {
    const json& pl = ins.placements[k];
    if (!pl.is_object() || pl.value("env", "") != env_name) continue;
    const std::string pl_level = pl.value("level", "");
    if (pl_level != level) continue;
    if (placement) {
      r.error(index_path(child_path(ins.path, "placements"), k),
              "second placement for environment " + env_name +
                  (level.empty() ? "" : " level " + level));
    }
    placement = &pl;
    placement_path = index_path(child_path(ins.path, "placements"), k);
  }
  if (!placement) {
    r.error(child_path(ins.path, "placements"), "no placement for environment " + env_name +
                                                    (level.empty() ? "" : " level " + level) +
                                                    " (experiment " + experiment + ")");
  }
  return placement;
}

/// The trials being built, with their indexes.
struct TrialTable {
  std::vector<Trial> trials;
  std::map<std::string, std::size_t> by_id;
  std::map<std::string, std::string> experiment_file;  ///< trial id -> experiment file
};

/// Adds the trials of one instruction in one environment of an experiment: one per level and
/// constraint, with the cached minimal steps attached where the fingerprint matches.
void add_instruction_trials(const Experiment& e, const std::string& env_name,
                            const EnvironmentData& data, const std::string& environment_document,
                            const Suite& suite, const Instruction& ins, MinStepsCache& cache,
                            TrialTable& table, std::vector<std::string>& errors) {
  Reader r(ins.file, errors);
  auto base = instruction_environment(data, env_name, ins, r);
  if (!base) return;
  std::vector<std::string> levels = e.levels.empty() ? std::vector<std::string>{""} : e.levels;
  // Goal binding and consistency once per environment.
  const std::size_t before_goal = errors.size();
  auto goal =
      parse_goal(ins.goal, {*base, data.clockwise_rings, ins.file, child_path(ins.path, "goal")});
  if (!goal) {
    errors.push_back(goal.error().message + " (environment " + env_name + ")");
    return;
  }
  if (auto ok = check_goal_consistency(*goal, *base, ins.file); !ok) {
    errors.push_back(ok.error().message);
    return;
  }
  if (errors.size() != before_goal) return;
  const FingerprintDocuments documents{environment_document, ins.json.dump()};
  for (const auto& level : levels) {
    std::string placement_path;
    const json* placement = find_placement(ins, env_name, level, e.id, r, placement_path);
    if (!placement) continue;
    auto initial = parse_placement(r, *placement, placement_path, *base);
    if (!initial) continue;
    if (evaluate(*goal, *base, *initial).satisfied) {
      r.error(child_path(ins.path, "goal"), "the goal already holds at step 0 in environment " +
                                                env_name +
                                                (level.empty() ? "" : " level " + level));
      continue;
    }
    for (const auto& constraint : e.constraints) {
      Trial t;
      t.experiment = e.id;
      t.env_name = env_name;
      t.instruction_id = ins.id;
      t.group = suite.id;
      t.level = level;
      t.constraint = constraint;
      t.id = make_trial_id({e.id, env_name, ins.id, level, constraint});
      t.text = ins.text;
      const RobotConstraint& robot_constraint = *data.constraint(constraint);
      t.env = *base;
      apply_constraint(t.env, robot_constraint);
      t.initial = *initial;
      t.goal = *goal;
      t.file = ins.file;
      t.path = ins.path;
      for (const auto& ref : ins.reference_plans) {
        if (ref.env == env_name && ref.level == level && ref.constraint == constraint) {
          t.reference_plans.push_back(ref);
        }
      }
      t.fingerprint = min_steps_fingerprint(documents, level, robot_constraint);
      attach_cached_min_steps(t, cache, errors);
      table.by_id[t.id] = table.trials.size();
      table.experiment_file[t.id] = e.file;
      table.trials.push_back(std::move(t));
    }
  }
  // Reference plans must name a trial of this instruction.
  for (const auto& ref : ins.reference_plans) {
    if (ref.env != env_name) continue;
    const std::string id = make_trial_id({e.id, ref.env, ins.id, ref.level, ref.constraint});
    if (!table.by_id.count(id))
      r.error(ref.path, "names no trial of this instruction (" + id + ")");
  }
}

/// Reference plans may only name environments their suite's experiment uses.
void check_reference_plan_environments(const std::vector<Suite>& suites,
                                       const std::vector<Experiment>& experiments,
                                       std::vector<std::string>& errors) {
  for (const auto& suite : suites) {
    auto e = std::find_if(experiments.begin(), experiments.end(),
                          [&](const Experiment& x) { return x.id == suite.experiment; });
    if (e == experiments.end()) continue;
    for (const auto& ins : suite.instructions) {
      for (const auto& ref : ins.reference_plans) {
        if (std::find(e->environments.begin(), e->environments.end(), ref.env) ==
            e->environments.end()) {
          errors.push_back(ins.file + ": " + ref.path + ".env: environment '" + ref.env +
                           "' is not in experiment " + e->id);
        }
      }
    }
  }
}

}  // namespace

Result<ScenarioCatalog> ScenarioCatalog::load(const std::string& dir,
                                              const std::vector<std::string>& overrides,
                                              const std::vector<std::string>& experiments) {
  ScenarioCatalog cat;
  cat.dir_ = dir;
  cat.scope_ = experiments;
  std::sort(cat.scope_.begin(), cat.scope_.end());
  cat.scope_.erase(std::unique(cat.scope_.begin(), cat.scope_.end()), cat.scope_.end());
  const std::vector<std::string>& scope = cat.scope_;
  std::vector<std::string> errors;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return fail(dir + ": not a scenarios directory");

  const std::map<std::string, json> override_docs = read_overrides(overrides, errors);
  cat.environments_ = load_environments(dir, override_docs, errors);
  cat.experiments_ = load_experiments(dir, override_docs, errors);
  CatalogSuites suites =
      load_suites(dir, override_docs, cat.experiments_, cat.environments_, scope, errors);
  cat.suites_ = std::move(suites.suites);
  check_instruction_ids(cat.suites_, errors);
  if (!errors.empty()) return fail(join(errors, "\n"));

  MinStepsCache cache = read_min_steps_cache(
      cat.min_steps_file(), errors,
      [&](std::string_view experiment) { return in_scope(scope, experiment); });
  TrialTable table;
  std::map<std::string, std::string> environment_documents;  ///< by environment name
  for (const auto& e : cat.experiments_) {
    if (!in_scope(scope, e.id)) continue;
    for (const auto& env_name : e.environments) {
      const EnvironmentData& data = cat.environments_.at(env_name);
      auto [document, added] = environment_documents.try_emplace(env_name);
      if (added) document->second = fingerprint_environment(data);
      for (const auto& suite_id : suites.by_experiment[e.id]) {
        const Suite& suite = *std::find_if(cat.suites_.begin(), cat.suites_.end(),
                                           [&](const Suite& s) { return s.id == suite_id; });
        for (const auto& ins : suite.instructions) {
          add_instruction_trials(e, env_name, data, document->second, suite, ins, cache, table,
                                 errors);
        }
      }
    }
  }
  cat.trials_ = std::move(table.trials);
  cat.by_id_ = std::move(table.by_id);
  cat.trial_experiment_file_ = std::move(table.experiment_file);
  check_reference_plan_environments(cat.suites_, cat.experiments_, errors);
  if (!errors.empty()) return fail(join(errors, "\n"));
  return cat;
}

bool ScenarioCatalog::loaded(const std::string& experiment) const {
  return in_scope(scope_, experiment);
}

std::vector<const Trial*> ScenarioCatalog::trials_of(const std::string& experiment) const {
  std::vector<const Trial*> out;
  for (const auto& t : trials_) {
    if (experiment.empty() || t.experiment == experiment) out.push_back(&t);
  }
  return out;
}

const Trial* ScenarioCatalog::find(const std::string& id) const {
  auto it = by_id_.find(id);
  return it == by_id_.end() ? nullptr : &trials_[it->second];
}

const EnvironmentData* ScenarioCatalog::environment(const std::string& name) const {
  auto it = environments_.find(name);
  return it == environments_.end() ? nullptr : &it->second;
}

std::vector<std::string> ScenarioCatalog::files_of(const Trial& trial) const {
  std::vector<std::string> files;
  if (const EnvironmentData* env = environment(trial.env_name)) files.push_back(env->file);
  files.push_back(trial.file);
  if (auto it = trial_experiment_file_.find(trial.id); it != trial_experiment_file_.end()) {
    files.push_back(it->second);
  }
  return files;
}

Result<std::pair<Environment, WorldState>> environment_demo(const EnvironmentData& data,
                                                            const std::string& constraint,
                                                            const std::string& level) {
  const RobotConstraint* robot_constraint = data.constraint(constraint);
  if (!robot_constraint) {
    return fail("unknown constraint '" + constraint + "' of environment " + data.env.name + " (" +
                data.file + " defines " + defined_constraints(data) + ")");
  }
  if (data.demo_placements.empty()) return fail(data.file + ": no demo_placements");
  auto it = data.demo_placements.find(level);
  if (it == data.demo_placements.end()) it = data.demo_placements.find("");
  if (it == data.demo_placements.end()) {
    if (data.demo_placements.size() == 1) {
      it = data.demo_placements.begin();
    } else {
      return fail(data.file + ": no demo placement for level '" + level + "'");
    }
  }
  Environment env = data.env;
  apply_constraint(env, *robot_constraint);
  return std::make_pair(env, it->second);
}

Result<std::pair<Environment, WorldState>> ScenarioCatalog::demo(const std::string& env_name,
                                                                 const std::string& constraint,
                                                                 const std::string& level) const {
  const EnvironmentData* data = environment(env_name);
  if (!data) return fail("unknown environment '" + env_name + "' in " + dir_);
  return environment_demo(*data, constraint, level);
}

nlohmann::json trial_summary_json(const Trial& t) {
  json j = {{"id", t.id},        {"experiment", t.experiment},
            {"env", t.env_name}, {"instruction_id", t.instruction_id},
            {"group", t.group},  {"constraint", t.constraint},
            {"text", t.text}};
  if (!t.level.empty()) j["level"] = t.level;
  j["min_steps"] = t.min_steps ? json(t.min_steps->min_steps) : json(nullptr);
  return j;
}

std::vector<ExperimentLayout> experiment_layouts(const ScenarioCatalog& catalog) {
  std::vector<ExperimentLayout> out;
  for (const Experiment& e : catalog.experiments()) {
    if (!catalog.loaded(e.id)) continue;
    ExperimentLayout layout{e.id, e.description, {}, e.environments, e.constraints, e.levels};
    for (const Suite& s : catalog.suites()) {
      if (s.experiment == e.id) layout.groups.push_back(s.id);
    }
    out.push_back(std::move(layout));
  }
  return out;
}

}  // namespace lipbench
