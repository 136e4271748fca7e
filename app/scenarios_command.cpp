// `lipbench scenarios list|show|validate`: the experiments' trials as data. `list` prints the
// trials (or one JSON array with --json), `show ID` one trial's text, goal, minimal steps and
// reference plan, `validate [FILE...]` checks the shipped scenarios (or the given files in their
// context) and recomputes every l_i. The scenarios directory is --scenarios DIR, else
// $LIPBENCH_SCENARIOS, else the source tree's scenarios/.

#include <fmt/format.h>
#include <unistd.h>
#include <algorithm>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <set>

#include "app/commands.h"
#include "scenarios/scenario.h"
#include "util/durations.h"
#include "util/strings.h"
#include "util/text_file.h"

namespace lipbench::app {

namespace {

struct ScenariosOptions {
  std::string dir;
  std::string experiment;
  bool json = false;
  std::string id;
  std::vector<std::string> files;
  bool update = false;
};

ScenarioCatalog load_catalog(const std::string& dir, const std::vector<std::string>& files = {}) {
  auto catalog = ScenarioCatalog::load(dir.empty() ? default_scenarios_dir() : dir, files);
  if (!catalog) throw std::runtime_error(catalog.error().message);
  return std::move(*catalog);
}

/// The trial's l_i: the cached record when current, else a fresh search.
std::optional<MinStepsRecord> min_steps_of(const Trial& t, std::string* error) {
  if (t.min_steps) return t.min_steps;
  auto result = compute_min_steps(t.env, t.initial, t.goal);
  if (!result) {
    if (error) *error = result.error().message;
    return std::nullopt;
  }
  MinStepsRecord rec;
  rec.min_steps = result->steps;
  rec.method = result->method + " (computed now: not in min_steps.json)";
  rec.plan = result->plan;
  rec.fingerprint = t.fingerprint;
  return rec;
}

nlohmann::json plan_json(const Plan& plan) {
  nlohmann::json steps = nlohmann::json::array();
  for (const auto& step : plan.steps) {
    nlohmann::json s = nlohmann::json::object();
    for (const auto& [robot, skill] : step) s[robot] = to_string(skill);
    steps.push_back(s);
  }
  return steps;
}

void list(const ScenariosOptions& o) {
  ScenarioCatalog catalog = load_catalog(o.dir);
  if (!o.experiment.empty()) {
    std::vector<std::string> known;
    for (const auto& e : catalog.experiments()) known.push_back(e.id);
    if (std::find(known.begin(), known.end(), o.experiment) == known.end()) {
      throw std::runtime_error("unknown experiment '" + o.experiment + "' (known: " + join(known) +
                               ")");
    }
  }
  auto trials = catalog.trials_of(o.experiment);
  if (o.json) {
    nlohmann::json out = nlohmann::json::array();
    for (const Trial* t : trials) {
      nlohmann::json j = trial_summary_json(*t);
      if (j["min_steps"].is_null()) {
        if (auto rec = min_steps_of(*t, nullptr)) j["min_steps"] = rec->min_steps;
      }
      out.push_back(j);
    }
    std::cout << out.dump(2) << "\n";
    return;
  }
  for (const Trial* t : trials) {
    auto rec = min_steps_of(*t, nullptr);
    std::cout << fmt::format("{:<22} l={:<2} {}\n", t->id,
                             rec ? std::to_string(rec->min_steps) : "?", t->text);
  }
  std::cout << fmt::format("{} trials\n", trials.size());
}

void show(const ScenariosOptions& o) {
  ScenarioCatalog catalog = load_catalog(o.dir);
  auto parts = parse_trial_id(o.id);
  if (!parts) throw std::runtime_error(parts.error().message);
  const Trial* t = catalog.find(o.id);
  if (!t) throw std::runtime_error("unknown trial '" + o.id + "' (see `lipbench scenarios list`)");
  std::string error;
  auto rec = min_steps_of(*t, &error);
  if (o.json) {
    nlohmann::json j = trial_summary_json(*t);
    j["objects"] = nlohmann::json::array();
    for (const auto& object : t->env.objects) j["objects"].push_back(object.name());
    j["initial_state"] = state_to_json(t->env, t->initial);
    j["goal"] = goal_to_json(t->goal);
    j["goal_text"] = describe(t->goal);
    if (rec) {
      j["min_steps"] = rec->min_steps;
      j["min_steps_method"] = rec->method;
      j["reference_plan"] = plan_json(rec->plan);
    } else {
      j["min_steps_error"] = error;
    }
    j["file"] = t->file;
    j["path"] = t->path;
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::cout << "Trial:       " << t->id << "\n";
  std::cout << "Instruction: " << t->text << "\n";
  std::cout << "Experiment:  " << t->experiment << ", environment " << t->env_name << ", group "
            << t->group << (t->level.empty() ? "" : ", level " + t->level) << ", constraint "
            << t->constraint << "\n";
  std::cout << "Source:      " << t->file << ": " << t->path << "\n";
  std::cout << "Robots:\n";
  for (const auto& arm : t->env.arms) {
    std::vector<std::string> colours;
    for (Colour c : arm.allowed_colours) colours.push_back(to_string(c));
    std::cout << fmt::format("  {} (arm at the {}): grasps {}\n", arm.name, arm.area,
                             fmt::join(colours, ", "));
  }
  for (const auto& mobile : t->env.mobiles) {
    std::cout << fmt::format("  {} (mobile robot, starts at the {})\n", mobile.name,
                             t->initial.mobile_area.at(mobile.name));
  }
  std::cout << "Initial state:\n";
  for (const auto& [name, where] : t->initial.objects) {
    std::cout << "  " << name << ": " << describe_location(t->env, t->initial, where) << "\n";
  }
  std::cout << "Goal:\n";
  for (const auto& atom : t->goal.atoms) std::cout << "  - " << describe(atom) << "\n";
  if (!rec) {
    std::cout << "Minimal steps: not available: " << error << "\n";
    return;
  }
  std::cout << "Minimal steps: " << rec->min_steps << "\n";
  std::cout << "  obtained by: " << rec->method << "\n";
  std::cout << "Reference plan:\n";
  for (std::size_t i = 0; i < rec->plan.steps.size(); ++i) {
    std::vector<std::string> parts_text;
    for (const auto& [robot, skill] : rec->plan.steps[i]) {
      parts_text.push_back(robot + ": " + to_string(skill));
    }
    std::cout << fmt::format("  step {}: {}\n", i + 1, fmt::join(parts_text, "; "));
  }
}

/// Progress of `validate` on stderr: one line rewritten in place on a terminal; otherwise (a log
/// file, CI) a line at the first trial and at every tenth of the way, so that a long search
/// shows which trial it is in without flooding the log.
class ValidationProgress {
 public:
  explicit ValidationProgress(std::size_t total) : total_(total), tty_(isatty(STDERR_FILENO)) {}
  /// Trial `index` (0-based) of the total is about to be validated.
  void starting(std::size_t index, const std::string& id) {
    if (tty_) {
      std::cerr << fmt::format("\rvalidating {}/{} {:<24}", index + 1, total_, id);
      return;
    }
    const std::size_t tenth = total_ == 0 ? 0 : index * 10 / total_;
    if (index == 0 || tenth != last_tenth_) {
      std::cerr << fmt::format("validating {}/{}: {}\n", index + 1, total_, id);
      last_tenth_ = tenth;
    }
  }
  /// Clears the terminal line.
  void finished() {
    if (tty_) std::cerr << "\r" << std::string(60, ' ') << "\r";
  }

 private:
  std::size_t total_;
  bool tty_;
  std::size_t last_tenth_ = 0;
};

/// The separate report of `validate FILE...`: the validated trials that have no current record
/// in min_steps.json (new trials, or trials the files change), with the l_i just computed.
void print_missing_min_steps(const ScenarioCatalog& catalog,
                             const std::vector<const Trial*>& trials,
                             const std::vector<TrialValidation>& results) {
  std::vector<std::string> lines;
  for (std::size_t i = 0; i < trials.size(); ++i) {
    if (trials[i]->min_steps) continue;
    const auto& computed = results[i].computed;
    lines.push_back(fmt::format("  {}  l_i = {}", trials[i]->id,
                                computed ? std::to_string(computed->steps) : "not found"));
  }
  if (lines.empty()) return;
  std::cout << fmt::format(
      "Minimal steps missing from {} for {} of the {} trials checked (new trials, or trials the "
      "files change):\n{}\n",
      catalog.min_steps_file(), lines.size(), trials.size(), join(lines, "\n"));
  std::cout << "To record them, put the files into the scenarios directory and run `lipbench "
               "scenarios validate --update-min-steps FILE...` on them there (it writes only "
               "their records).\n";
}

/// The current text of the catalog's min_steps.json; empty when there is none.
std::string read_min_steps_text(const ScenarioCatalog& catalog) {
  std::error_code ec;
  if (!std::filesystem::exists(catalog.min_steps_file(), ec)) return "";
  auto text = read_text_file(catalog.min_steps_file());
  if (!text) throw std::runtime_error(text.error().message);
  return std::move(*text);
}

/// Records the searched trials of `results` in min_steps.json, whose text was `current`, and
/// says how many records that adds, changes and keeps; the file is not touched when nothing
/// changes.
void write_min_steps(const ScenarioCatalog& catalog, const std::vector<TrialValidation>& results,
                     const std::string& current, bool remove_unknown) {
  const std::string& file = catalog.min_steps_file();
  auto update = update_min_steps_text(catalog, results, file, current, remove_unknown);
  if (!update) throw std::runtime_error(update.error().message);
  std::string counts = fmt::format("{} record{} added, {} changed, {} kept", update->added,
                                   update->added == 1 ? "" : "s", update->changed, update->kept);
  if (update->removed > 0) {
    counts += fmt::format(", {} removed (their trials no longer exist)", update->removed);
  }
  if (update->text == current) {
    std::cout << file << " unchanged: " << counts << "\n";
    return;
  }
  // Through a temporary file and a rename: a full disk or a kill mid-write keeps every record.
  const Status<> written = replace_file(file, update->text);
  if (!written) throw std::runtime_error(written.error().message + " (the file is as it was)");
  std::cout << "wrote " << file << ": " << counts << "\n";
}

void validate(const ScenariosOptions& o) {
  const auto started = std::chrono::steady_clock::now();
  const std::string dir = o.dir.empty() ? default_scenarios_dir() : o.dir;
  auto loaded = ScenarioCatalog::load(dir, o.files);
  if (!loaded) {
    std::cout << loaded.error().message << "\n";
    std::cout << "validation failed: the scenario files have errors\n";
    throw ExitStatus{1};
  }
  const ScenarioCatalog& catalog = *loaded;
  std::string min_steps_text;
  if (o.update) {
    // The file's layout is checked before the search, which may take minutes.
    min_steps_text = read_min_steps_text(catalog);
    auto check =
        update_min_steps_text(catalog, {}, catalog.min_steps_file(), min_steps_text, false);
    if (!check) {
      std::cout << check.error().message << "\n";
      std::cout << "min_steps.json not written\n";
      throw ExitStatus{1};
    }
  }
  std::vector<const Trial*> trials;
  std::set<std::string> files;
  for (const auto& f : o.files) files.insert(f);
  for (const auto& t : catalog.trials()) {
    bool affected = files.empty();
    for (const auto& f : catalog.files_of(t)) affected = affected || files.count(f);
    if (affected) trials.push_back(&t);
  }
  ValidationOptions options;
  options.check_cache = !o.update && o.files.empty();
  ValidationProgress progress(trials.size());
  std::vector<TrialValidation> results;
  for (std::size_t i = 0; i < trials.size(); ++i) {
    progress.starting(i, trials[i]->id);
    auto one = validate_trials(catalog, {trials[i]}, options);
    results.push_back(std::move(one.front()));
  }
  progress.finished();
  int errors = 0;
  for (const auto& r : results) {
    for (const auto& e : r.errors) {
      std::cout << e << "\n";
      ++errors;
    }
  }
  if (!o.files.empty() && !o.update) print_missing_min_steps(catalog, trials, results);
  if (o.update) {
    if (errors > 0) {
      std::cout << "min_steps.json not written: fix the errors first\n";
    } else {
      write_min_steps(catalog, results, min_steps_text, o.files.empty());
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  std::map<int, int> histogram;
  for (const auto& r : results) {
    if (r.computed) ++histogram[r.computed->steps];
  }
  std::vector<std::string> bins;
  for (const auto& [steps, count] : histogram) bins.push_back(fmt::format("{}: {}", steps, count));
  std::cout << fmt::format("{} trials validated in {}, {} error{}; l_i distribution {{{}}}\n",
                           results.size(), format_seconds(seconds, 2), errors,
                           errors == 1 ? "" : "s", fmt::join(bins, ", "));
  if (errors > 0) throw ExitStatus{1};
}

}  // namespace

void add_scenarios_command(CLI::App& program) {
  auto options = std::make_shared<ScenariosOptions>();
  CLI::App* cmd = program.add_subcommand(
      "scenarios", "List, show and validate the experiments' trials (scenarios/ as data)");
  cmd->require_subcommand(1);
  auto dir_option = [&](CLI::App* sub) { add_scenarios_dir_option(*sub, options->dir); };
  CLI::App* list_cmd = cmd->add_subcommand("list", "List trials with their minimal steps");
  list_cmd->add_option("--experiment", options->experiment,
                       "Only this experiment (an experiment file's id, e.g. exp1)");
  list_cmd->add_flag("--json", options->json, "Print one JSON array of trials");
  dir_option(list_cmd);
  list_cmd->callback([options] { list(*options); });

  CLI::App* show_cmd =
      cmd->add_subcommand("show", "Show one trial: text, goal, minimal steps and reference plan");
  show_cmd->add_option("id", options->id, "Trial id, e.g. exp1:A:G2-07:C3 or exp2:C:E2-07:L3:C1")
      ->required();
  show_cmd->add_flag("--json", options->json, "Print one JSON object");
  dir_option(show_cmd);
  show_cmd->callback([options] { show(*options); });

  CLI::App* validate_cmd = cmd->add_subcommand(
      "validate",
      "Validate scenario files and recompute the minimal step counts of the trials they "
      "affect (no FILE: every trial of the scenarios directory); exit status 1 on any error");
  validate_cmd->add_option("files", options->files,
                           "Environment, suite or experiment files to check in the context of "
                           "the scenarios directory (each replaces the document of the same name "
                           "or id)");
  validate_cmd->add_flag("--update-min-steps", options->update,
                         "Record the l_i and reference plans of the validated trials in "
                         "min_steps.json: new and changed records only, every other line kept as "
                         "it is");
  dir_option(validate_cmd);
  validate_cmd->callback([options] { validate(*options); });
}

}  // namespace lipbench::app
