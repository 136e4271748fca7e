#include "experiments/run_files.h"

#include <fmt/format.h>

#include <fstream>
#include <iostream>
#include <optional>
#include <set>
#include <stdexcept>

#include "experiments/build_info.h"
#include "experiments/run_directory.h"
#include "experiments/selection.h"
#include "experiments/studies.h"
#include "report/html_report.h"

namespace lipbench::experiments {

namespace {

/// A paragraph describing the run for the top of tables.md.
std::string preamble(const nlohmann::json& manifest, const std::vector<TrialOutcome>& outcomes,
                     const LeftOut& left_out) {
  std::set<std::string> planners;
  for (const auto& o : outcomes) planners.insert(o.key.planner);
  std::vector<std::string> methods;
  const MethodNames names(outcomes);
  for (const auto& p : order_methods(planners)) methods.push_back(names(p));
  std::string text = fmt::format("{} trial records; methods: {}.", outcomes.size(), join(methods));
  if (left_out.count > 0) {
    std::vector<std::string> kinds;
    for (const auto& [kind, n] : left_out.by_error) kinds.push_back(fmt::format("{} {}", n, kind));
    text += fmt::format(
        " {} errored trials left out (infrastructure errors, not outcomes: {}); `lipbench run "
        "... --resume` runs them again.",
        left_out.count, join(kinds));
  }
  if (!manifest.is_object() || !manifest.contains("run")) return text;
  const nlohmann::json& run = manifest["run"];
  const nlohmann::json identity =
      run.value("llm", nlohmann::json::object()).value("identity", nlohmann::json::object());
  std::string model = identity.value("kind", std::string("?"));
  if (identity.contains("model") && identity["model"] != identity["kind"]) {
    model += " model " + identity["model"].get<std::string>();
  }
  if (auto s = identity.value("settings", nlohmann::json::object()); s.contains("latency")) {
    model += ", latency preset " + s["latency"].get<std::string>();
  }
  // A named copy: items() of the temporary that value() returns would dangle in the loop.
  const nlohmann::json llm_for = run.value("llm_for", nlohmann::json::object());
  for (const auto& [planner, llm] : llm_for.items()) {
    model += fmt::format(" ({}: {})", names(planner), llm.value("spec", std::string("?")));
  }
  if (manifest.contains("models_note")) text += " " + manifest["models_note"].get<std::string>();
  text +=
      fmt::format(" Model: {}; cache mode {}; execution mode {}; repeats {}.", model,
                  manifest.value("cache", nlohmann::json::object()).value("mode", std::string("?")),
                  run.value("mode", std::string("?")), run.value("repeats", 1));
  text +=
      fmt::format(" lipbench {} at revision {}.", run.value("lipbench_version", std::string("?")),
                  run.value("git_revision", std::string("?")));
  if (const auto shard = manifest.find("shard"); shard != manifest.end() && shard->is_object()) {
    text +=
        fmt::format(" Shard {} of {} only.", shard->value("index", 0), shard->value("count", 0));
  }
  if (manifest.value("status", std::string()) != "complete") {
    text += fmt::format(" Run status: {} ({} of {} trials).",
                        manifest.value("status", std::string("unknown")), outcomes.size(),
                        manifest.value("trials_in_shard", run.value("trials", 0)));
  }
  return text;
}

/// The baseline run's tables.json: output.baseline, else the manifest's "fidelity_baseline".
std::filesystem::path baseline_file(const nlohmann::json& manifest, const TablesOutput& output) {
  if (!output.baseline.empty()) return output.baseline;
  if (manifest.is_object() && manifest.contains("fidelity_baseline"))
    return manifest["fidelity_baseline"].get<std::string>();
  return {};
}

}  // namespace

std::vector<FidelityColumn> fidelity_columns(const nlohmann::json& tables,
                                             const nlohmann::json& manifest,
                                             const TablesOutput& output, const PaperTables& paper) {
  std::vector<FidelityColumn> columns{{"this run", table_fidelity(tables, paper)}};
  const std::filesystem::path baseline = baseline_file(manifest, output);
  if (baseline.empty()) return columns;
  std::ifstream in(baseline);
  nlohmann::json document;
  try {
    document = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    std::cerr << "lipbench: warning: fidelity without the noiseless model's: " << baseline.string()
              << ": " << e.what() << "\n";
    return columns;
  }
  columns.push_back({"noiseless model", table_fidelity(document, paper)});
  return columns;
}

PaperTables load_paper_tables(const TablesOutput& output) {
  const std::filesystem::path file =
      output.paper_file.empty() ? default_paper_file() : output.paper_file;
  auto loaded = PaperTables::load(file);
  if (!loaded) throw std::runtime_error(loaded.error().message);
  return std::move(*loaded);
}

std::vector<TrialOutcome> tabulated(const std::vector<report::TrialSummary>& trials,
                                    LeftOut& left_out) {
  std::vector<TrialOutcome> shown;
  left_out = {};
  for (const auto& trial : trials) {
    const TrialOutcome* outcome = trial.outcome();
    if (!outcome) continue;
    if (!is_errored(*outcome)) {
      shown.push_back(*outcome);
      continue;
    }
    ++left_out.count;
    ++left_out.by_error[trial.llm_error_kind];
  }
  return shown;
}

std::optional<ScenarioCatalog> load_run_catalog(const nlohmann::json& manifest,
                                                const std::string& without) {
  const std::string dir = manifest.is_object() && manifest.contains("scenarios_dir")
                              ? manifest["scenarios_dir"].get<std::string>()
                              : default_scenarios_dir();
  auto result = ScenarioCatalog::load(dir);
  if (result) return std::move(*result);
  std::cerr << "lipbench: warning: " << without << ": scenarios " << dir
            << " cannot be loaded: " << result.error().message << "\n";
  return std::nullopt;
}

std::vector<TableSpec> catalog_table_specs(const ScenarioCatalog* catalog) {
  return catalog ? experiment_table_specs(experiment_layouts(*catalog)) : paper_table_specs();
}

std::string write_tables(const std::filesystem::path& out,
                         const std::vector<report::TrialSummary>& trials,
                         const nlohmann::json& manifest, const TablesOutput& output,
                         std::vector<Table>* built) {
  std::optional<PaperTables> paper;
  if (output.paper) paper = load_paper_tables(output);
  LeftOut left_out;
  const std::vector<TrialOutcome> shown = tabulated(trials, left_out);
  const std::vector<Table> tables =
      build_tables(shown, output.specs.empty() ? paper_table_specs() : output.specs);
  RenderOptions render;
  render.paper = paper ? &*paper : nullptr;
  render.preamble = preamble(manifest, shown, left_out);
  std::string markdown = render_markdown(tables, render);
  nlohmann::json document = tables_to_json(tables, render);
  if (paper) {
    const std::vector<FidelityColumn> columns =
        fidelity_columns(document, manifest, output, *paper);
    markdown +=
        "\n## Fidelity to the paper\n\nPer table: the root-mean-square difference from the "
        "paper's success rates and SPLs, and the row groups (a row in one environment) whose best "
        "method by success rate is the paper's (docs/fidelity.md).\n\n" +
        render_fidelity_markdown(columns);
    for (const auto& c : columns) document["fidelity"][c.label] = fidelity_to_json(c.tables);
  }
  write_text(out / "tables.md", markdown);
  write_text(out / "tables.csv", render_csv(tables, render));
  write_text(out / "tables.tex", render_latex(tables, render));
  write_text(out / "tables.json", document.dump(2) + "\n");
  if (built) *built = tables;
  return markdown;
}

void write_report(const std::filesystem::path& out, const std::filesystem::path& run,
                  const nlohmann::json& manifest, const TablesOutput& output,
                  const ScenarioCatalog* catalog) {
  RunRecords file = read_run_records(trials_path(run));
  std::vector<nlohmann::json> shown;
  std::set<std::string> ids;
  for (std::size_t i = 0; i < file.records.size(); ++i) {
    if (is_errored(file.outcomes[i])) continue;
    ids.insert(file.outcomes[i].key.trial);
    shown.push_back(std::move(file.records[i]));
  }
  std::optional<ScenarioCatalog> loaded;
  if (!catalog) {
    loaded = load_run_catalog(manifest, "report.html without instructions");
    if (loaded) catalog = &*loaded;
  }
  std::map<std::string, report::TrialContext> contexts;
  if (catalog) contexts = report::trial_contexts(*catalog, ids);
  report::reset_trial_pages(out);
  report::write_trial_pages(out, shown, contexts, 1);
  std::vector<report::TrialSummary> trials;
  trials.reserve(file.records.size());
  std::size_t next_shown = 0;
  for (std::size_t i = 0; i < file.records.size(); ++i) {
    trials.push_back(report::summarize_trial(is_errored(file.outcomes[i]) ? file.records[i]
                                                                          : shown[next_shown++]));
  }
  write_report(out, run, manifest, output, std::move(trials));
}

void write_report(const std::filesystem::path& out, const std::filesystem::path& run,
                  const nlohmann::json& manifest, const TablesOutput& output,
                  std::vector<report::TrialSummary> trials, const std::vector<Table>* tables) {
  report::RunReportInput input;
  input.title = std::filesystem::absolute(run).lexically_normal().string();
  LeftOut left_out;
  const std::vector<TrialOutcome> shown = tabulated(trials, left_out);
  for (auto& trial : trials) {
    const TrialOutcome* outcome = trial.outcome();
    if (outcome && !is_errored(*outcome)) input.trials.push_back(std::move(trial));
  }
  input.description = preamble(manifest, shown, left_out);
  input.specs = output.specs;
  std::optional<PaperTables> paper;
  try {
    paper = load_paper_tables(output);
    input.paper = &*paper;
  } catch (const std::runtime_error& e) {
    if (output.paper) throw;
    std::cerr << "lipbench: warning: report.html without the paper's values: " << e.what() << "\n";
  }
  // The tables of the shown outcomes, built once for the fidelity columns and the page.
  input.tables =
      tables ? *tables
             : build_tables(shown, output.specs.empty() ? paper_table_specs() : output.specs);
  if (input.paper) {
    RenderOptions render;
    render.paper = input.paper;
    input.fidelity =
        fidelity_columns(tables_to_json(*input.tables, render), manifest, output, *input.paper);
  }
  input.extra_sections = study_sections(run);
  report::write_run_report(out, input);
}

}  // namespace lipbench::experiments
