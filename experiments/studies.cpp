#include "experiments/studies.h"

#include <fmt/format.h>

#include <algorithm>
#include <iostream>
#include <optional>
#include <set>
#include <stdexcept>

#include "experiments/run_directory.h"
#include "experiments/run_files.h"
#include "experiments/sweep.h"
#include "metrics/tables.h"
#include "util/strings.h"
#include "util/text_file.h"
#include "util/xml.h"

namespace lipbench::experiments {

namespace fs = std::filesystem;

namespace {

/// A directory name for a model spec: its text with every character other than a letter, a digit,
/// '-' or '.' written as '_'.
std::string spec_dir_name(const llm::BackendSpec& spec) {
  std::string name = spec.to_display_string();
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '.') c = '_';
  }
  return name;
}

/// The planners of the outcomes, in the tables' order.
std::vector<std::string> planners_of(const std::vector<TrialOutcome>& outcomes) {
  std::set<std::string> names;
  for (const auto& o : outcomes) names.insert(o.key.planner);
  return order_methods(names);
}

/// The statistics per planner of the outcomes (errored ones left out) of one experiment ("" for
/// all), in key order.
std::map<std::string, CellStats> cells_of(const std::vector<TrialOutcome>& outcomes,
                                          const std::string& experiment = "") {
  std::map<std::string, std::vector<const TrialOutcome*>> by_planner;
  for (const auto& o : outcomes) {
    if (is_errored(o) || (!experiment.empty() && o.parts.experiment != experiment)) continue;
    by_planner[o.key.planner].push_back(&o);
  }
  std::map<std::string, CellStats> cells;
  for (auto& [planner, list] : by_planner) {
    std::sort(list.begin(), list.end(),
              [](const TrialOutcome* a, const TrialOutcome* b) { return a->key < b->key; });
    cells.emplace(planner, aggregate(list));
  }
  return cells;
}

std::vector<std::string> experiments_of(const std::vector<TrialOutcome>& outcomes) {
  std::set<std::string> names;
  for (const auto& o : outcomes) names.insert(o.parts.experiment);
  return {names.begin(), names.end()};
}

/// The outcomes of the summaries of a run's records.
std::vector<TrialOutcome> outcomes_of(const std::vector<report::TrialSummary>& trials) {
  std::vector<TrialOutcome> outcomes;
  outcomes.reserve(trials.size());
  for (const auto& trial : trials) {
    if (const TrialOutcome* outcome = trial.outcome()) outcomes.push_back(*outcome);
  }
  return outcomes;
}

/// Runs one extra run of a study; the worst status so far is kept in `outcome`, the outcomes of
/// its records (those of trials.jsonl, in order) in `outcomes`. False when it did not finish (then
/// the studies stop).
bool run_extra(RunPlan plan, const RunComponents& components, const std::atomic<bool>& stop,
               const std::string& what, StudyOutcome& outcome,
               std::vector<TrialOutcome>& outcomes) {
  if (stop) {
    outcome.status = RunStatus::interrupted;
    return false;
  }
  plan.resume = fs::exists(manifest_path(plan.out));
  plan.fresh = false;
  plan.write_report = false;
  plan.quiet = true;
  const RunOutcome ran = run_experiments(plan, components, stop);
  std::cout << fmt::format("lipbench: {}: {} of {} trials ({} run now), {}\n", what,
                           ran.resumed + ran.ran, ran.total, ran.ran, to_string(ran.status));
  if (ran.status == RunStatus::failed) {
    outcome.status = RunStatus::failed;
    outcome.failure = what + ": " + ran.failure;
    return false;
  }
  if (ran.status == RunStatus::interrupted) {
    outcome.status = RunStatus::interrupted;
    return false;
  }
  if (ran.status == RunStatus::incomplete) outcome.status = RunStatus::incomplete;
  outcomes = outcomes_of(ran.trials);
  return true;
}

std::string cell_text(const CellStats& s) {
  return fmt::format("{:.2f} [{:.2f}, {:.2f}] / {:.2f} [{:.2f}, {:.2f}]", s.success_rate,
                     s.success_rate_ci.lower, s.success_rate_ci.upper, s.spl, s.spl_ci.lower,
                     s.spl_ci.upper);
}

nlohmann::json cell_json(const CellStats& s) {
  return {{"trials", s.trials},
          {"successes", s.successes},
          {"success_rate", s.success_rate},
          {"success_rate_ci", {s.success_rate_ci.lower, s.success_rate_ci.upper}},
          {"spl", s.spl},
          {"spl_ci", {s.spl_ci.lower, s.spl_ci.upper}}};
}

/// The HTML table of one study table as studies_json wrote it.
std::string table_html(const nlohmann::json& table) {
  std::string out = "<p class=\"note\">" + xml_escape(table.value("note", "")) + "</p>\n";
  out += "<table class=\"study\" data-study=\"" + xml_escape(table.value("id", "")) +
         "\">\n<thead><tr><th>Configuration</th><th>Experiment</th>";
  std::vector<std::string> planners = table.value("planners", std::vector<std::string>{});
  const nlohmann::json names = table.value("planner_names", nlohmann::json::object());
  for (const auto& p : planners) {
    out += "<th>" + xml_escape(names.value(p, p)) +
           "<br/>success [95 % Wilson] / SPL [95 % bootstrap]</th>";
  }
  out += "</tr></thead>\n<tbody>\n";
  for (const auto& row : table.value("rows", nlohmann::json::array())) {
    const std::string experiment = row.value("experiment", "");
    out += "<tr><td>" + xml_escape(row.value("label", "")) + "</td><td>" +
           xml_escape(experiment.empty() ? "all" : experiment) + "</td>";
    const nlohmann::json cells = row.value("cells", nlohmann::json::object());
    for (const auto& p : planners) {
      if (!cells.contains(p)) {
        out += "<td></td>";
        continue;
      }
      const auto& c = cells[p];
      out += fmt::format(
          "<td class=\"num\" title=\"{} trials\">{:.2f} [{:.2f}, {:.2f}] / {:.2f} [{:.2f}, "
          "{:.2f}]</td>",
          c.value("trials", 0), c.value("success_rate", 0.0), c["success_rate_ci"][0].get<double>(),
          c["success_rate_ci"][1].get<double>(), c.value("spl", 0.0), c["spl_ci"][0].get<double>(),
          c["spl_ci"][1].get<double>());
    }
    out += "</tr>\n";
  }
  return out + "</tbody>\n</table>\n";
}

}  // namespace

StudyTable ablation_table(
    const std::vector<TrialOutcome>& as_run,
    const std::vector<std::pair<std::string, std::vector<TrialOutcome>>>& without_channel) {
  std::set<std::string> trials;
  for (const auto& [channel, outcomes] : without_channel) {
    for (const auto& o : outcomes) trials.insert(o.key.trial);
  }
  std::vector<TrialOutcome> base;
  for (const auto& o : as_run) {
    if (trials.count(o.key.trial)) base.push_back(o);
  }
  StudyTable table;
  table.id = "ablation";
  table.title = "Ablation: the models as run, then with each error channel switched off in turn";
  table.note = fmt::format(
      "{} scenario trials per planner. Each row below the first sets one channel's rate to 0 in "
      "every planner's model and runs the same trials with the same seeds; a row that rises "
      "above the first shows the gap that channel explains.",
      trials.size());
  table.planners = planners_of(base);
  table.planner_names = MethodNames(base);
  table.rows.push_back({"as run", "", cells_of(base)});
  for (const auto& [channel, outcomes] : without_channel) {
    table.rows.push_back({"without " + channel, "", cells_of(outcomes)});
  }
  return table;
}

StudyTable same_model_table(
    const std::string& paired_label, const std::vector<TrialOutcome>& paired,
    const std::vector<std::pair<std::string, std::vector<TrialOutcome>>>& per_model) {
  StudyTable table;
  table.id = "same-model";
  table.title = "Same model: every planner on each model, beside the run as paired";
  table.note =
      "The first row of each experiment is the reproduction as run (" + paired_label +
      "); each further row runs every planner on one model, so the columns of a row differ only "
      "in the method.";
  table.planners = planners_of(paired);
  table.planner_names = MethodNames(paired);
  for (const auto& experiment : experiments_of(paired)) {
    table.rows.push_back({"as paired", experiment, cells_of(paired, experiment)});
    for (const auto& [model, outcomes] : per_model) {
      table.rows.push_back({model, experiment, cells_of(outcomes, experiment)});
    }
  }
  return table;
}

std::string studies_markdown(const std::vector<StudyTable>& tables) {
  std::string out;
  for (const auto& t : tables) {
    out += "## " + t.title + "\n\n" + t.note +
           "\n\nCells: success rate [95 % Wilson] / SPL "
           "[95 % percentile bootstrap].\n\n| Configuration | Experiment |";
    for (const auto& p : t.planners) out += " " + t.planner_names(p) + " |";
    out += "\n|---|---|";
    for (std::size_t i = 0; i < t.planners.size(); ++i) out += "---|";
    out += "\n";
    for (const auto& row : t.rows) {
      out += "| " + row.label + " | " + (row.experiment.empty() ? "all" : row.experiment) + " |";
      for (const auto& p : t.planners) {
        const auto it = row.cells.find(p);
        out.append(" ")
            .append(it == row.cells.end() ? std::string() : cell_text(it->second))
            .append(" |");
      }
      out += "\n";
    }
    out += "\n";
  }
  return out;
}

std::string studies_csv(const std::vector<StudyTable>& tables) {
  std::string out =
      "table,row,experiment,planner,method,trials,successes,success_rate,success_wilson_lower,"
      "success_wilson_upper,spl,spl_bootstrap_lower,spl_bootstrap_upper\n";
  auto num = [](double v) { return fmt::format("{:.6f}", v); };
  for (const auto& t : tables) {
    for (const auto& row : t.rows) {
      for (const auto& [planner, s] : row.cells) {
        out += fmt::format(
            "{},{},{},{},{},{},{},{},{},{},{},{},{}\n", t.id, csv_field(row.label),
            csv_field(row.experiment), csv_field(planner), csv_field(t.planner_names(planner)),
            s.trials, s.successes, num(s.success_rate), num(s.success_rate_ci.lower),
            num(s.success_rate_ci.upper), num(s.spl), num(s.spl_ci.lower), num(s.spl_ci.upper));
      }
    }
  }
  return out;
}

nlohmann::json studies_json(const std::vector<StudyTable>& tables) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& t : tables) {
    nlohmann::json rows = nlohmann::json::array();
    nlohmann::json names = nlohmann::json::object();
    for (const auto& p : t.planners) names[p] = t.planner_names(p);
    for (const auto& row : t.rows) {
      nlohmann::json cells = nlohmann::json::object();
      for (const auto& [planner, s] : row.cells) cells[planner] = cell_json(s);
      rows.push_back({{"label", row.label}, {"experiment", row.experiment}, {"cells", cells}});
    }
    out.push_back({{"id", t.id},
                   {"title", t.title},
                   {"note", t.note},
                   {"planners", t.planners},
                   {"planner_names", names},
                   {"rows", rows}});
  }
  return {{"format", 1}, {"tables", out}};
}

std::vector<report::PageSection> study_sections(const fs::path& dir) {
  const fs::path file = dir / "studies.json";
  if (!fs::exists(file)) return {};
  std::vector<report::PageSection> sections;
  try {
    const auto text = read_text_file(file);
    if (!text) throw std::runtime_error(text.error().message);
    const nlohmann::json doc = nlohmann::json::parse(*text);
    for (const auto& table : doc.at("tables")) {
      const std::string id = table.at("id").get<std::string>();
      sections.push_back({id, id == "ablation" ? "Ablation" : "Same model",
                          "<p>" + xml_escape(table.at("title").get<std::string>()) + ".</p>\n" +
                              table_html(table)});
    }
  } catch (const std::exception& e) {
    return {{"studies", "Ablation and same-model tables",
             "<p class=\"note\">" + xml_escape(file.string()) +
                 " cannot be shown: " + xml_escape(e.what()) + "</p>\n"}};
  }
  return sections;
}

StudyOutcome run_studies(const RunPlan& main, const StudyPlan& studies,
                         const RunComponents& components, const std::atomic<bool>& stop,
                         const std::vector<report::TrialSummary>* main_trials) {
  StudyOutcome outcome;
  const fs::path dir = main.out;
  if (studies.ablation_channels.empty() && studies.same_model.empty()) return outcome;

  std::optional<RunRecords> read;
  if (!main_trials) read = read_run_records(trials_path(dir));
  const std::vector<TrialOutcome> as_run = main_trials ? outcomes_of(*main_trials) : read->outcomes;
  const std::vector<std::string> planners = planners_of(as_run);
  const fs::path cache_file =
      main.models.cache_file.empty() ? llm::default_cache_path(dir) : main.models.cache_file;
  const RunComponents extra_components{components.planners, components.plugins,
                                       [&](const llm::BackendSpec& spec, const fs::path&) {
                                         return components.open_model(spec, cache_file);
                                       },
                                       components.scenarios};
  RunPlan base = main;
  base.planners = planners;
  base.models.cache_file = cache_file;
  base.repeats = main.repeats;

  std::vector<StudyTable> tables;
  if (!studies.ablation_channels.empty()) {
    std::vector<std::pair<std::string, std::vector<TrialOutcome>>> without;
    for (const auto& channel : studies.ablation_channels) {
      RunPlan plan = base;
      plan.selection = studies.ablation_selection;
      plan.models = map_models(main.models, [&](llm::BackendSpec spec) {
        return with_option(std::move(spec), channel, "0");
      });
      plan.models.cache_file = cache_file;
      plan.out = dir / "ablation" / ("without-" + channel);
      std::vector<TrialOutcome> ran;
      if (!run_extra(plan, extra_components, stop, "ablation without " + channel, outcome, ran)) {
        return outcome;
      }
      without.emplace_back(channel, std::move(ran));
    }
    tables.push_back(ablation_table(as_run, without));
  }
  if (!studies.same_model.empty()) {
    std::vector<std::pair<std::string, std::vector<TrialOutcome>>> per_model;
    std::vector<std::string> pairing;
    const MethodNames names(as_run);
    for (const auto& p : planners) {
      pairing.push_back(names(p) + " on " + main.models.for_planner(p).to_display_string());
    }
    for (std::size_t m = 0; m < studies.same_model.size(); ++m) {
      const llm::BackendSpec& model = studies.same_model[m];
      std::vector<TrialOutcome> outcomes;
      std::vector<std::string> to_run;
      for (const auto& p : planners) {
        if (main.models.for_planner(p) == model) continue;
        to_run.push_back(p);
      }
      for (const auto& o : as_run) {
        if (main.models.for_planner(o.key.planner) == model) outcomes.push_back(o);
      }
      if (!to_run.empty()) {
        RunPlan plan = base;
        plan.planners = to_run;
        plan.planner_params.clear();
        for (const auto& p : to_run) {
          if (const auto it = main.planner_params.find(p); it != main.planner_params.end()) {
            plan.planner_params.insert(*it);
          }
        }
        plan.models.default_model = model;
        plan.models.per_planner.clear();
        plan.out = dir / "same-model" / fmt::format("{}-{}", m + 1, spec_dir_name(model));
        std::vector<TrialOutcome> ran;
        if (!run_extra(plan, extra_components, stop,
                       "same model " + model.to_display_string() + " for " + join(to_run), outcome,
                       ran)) {
          return outcome;
        }
        outcomes.insert(outcomes.end(), ran.begin(), ran.end());
      }
      per_model.emplace_back(model.to_display_string(), std::move(outcomes));
    }
    tables.push_back(same_model_table(join(pairing), as_run, per_model));
  }
  write_text(dir / "studies.md", studies_markdown(tables));
  write_text(dir / "studies.csv", studies_csv(tables));
  write_text(dir / "studies.json", studies_json(tables).dump(2) + "\n");
  if (main.write_report) {
    const nlohmann::json manifest = read_manifest(dir);
    std::optional<ScenarioCatalog> loaded;
    const ScenarioCatalog* catalog = components.scenarios.get();
    if (!catalog) {
      loaded = load_run_catalog(manifest, "report.html without instructions");
      if (loaded) catalog = &*loaded;
    }
    TablesOutput output = main.tables;
    if (output.specs.empty()) output.specs = catalog_table_specs(catalog);
    // The trial pages of the main run's records are written already (they do not show the
    // studies): report.html alone is written again.
    if (main_trials) {
      write_report(dir, dir, manifest, output, *main_trials);
    } else {
      write_report(dir, dir, manifest, output, catalog);
    }
  }
  outcome.tables = std::move(tables);
  return outcome;
}

}  // namespace lipbench::experiments
