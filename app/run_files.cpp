#include "app/run_files.h"

#include <fmt/format.h>
#include <CLI/Version.hpp>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "metrics/tables.h"
#include "report/html_report.h"

#ifndef LIPBENCH_SOURCE_DIR
#define LIPBENCH_SOURCE_DIR "."
#endif
#ifndef LIPBENCH_VERSION
#define LIPBENCH_VERSION "unknown"
#endif

namespace lipbench::app {

namespace {

/// The first line a command prints, "" when it cannot run or fails.
std::string command_output(const std::string& command) {
  std::FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return "";
  std::string out;
  char buffer[256];
  while (std::fgets(buffer, sizeof buffer, pipe)) out += buffer;
  if (pclose(pipe) != 0) return "";
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

void differences(const nlohmann::json& a, const nlohmann::json& b, const std::string& path,
                 std::vector<std::string>& out) {
  if (a.is_object() && b.is_object()) {
    std::set<std::string> keys;
    for (const auto& [k, v] : a.items()) keys.insert(k);
    for (const auto& [k, v] : b.items()) keys.insert(k);
    for (const auto& k : keys) {
      const nlohmann::json none;
      differences(a.contains(k) ? a[k] : none, b.contains(k) ? b[k] : none, path + "." + k, out);
    }
    return;
  }
  if (a != b) out.push_back(path + ": " + a.dump() + " vs " + b.dump());
}

void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) throw std::runtime_error(path.string() + ": cannot be written");
}

std::string join_names(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

/// A paragraph describing the run for the top of tables.md.
std::string preamble(const nlohmann::json& manifest, const std::vector<TrialOutcome>& outcomes) {
  std::set<std::string> planners;
  for (const auto& o : outcomes) planners.insert(o.key.planner);
  std::vector<std::string> methods;
  for (const auto& p : order_methods(planners)) methods.push_back(method_display_name(p));
  std::string text =
      fmt::format("{} trial records; methods: {}.", outcomes.size(), join_names(methods));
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

}  // namespace

std::filesystem::path manifest_path(const std::filesystem::path& dir) {
  return dir / "manifest.json";
}

std::filesystem::path trials_path(const std::filesystem::path& dir) { return dir / "trials.jsonl"; }

nlohmann::json read_manifest(const std::filesystem::path& dir) {
  const auto path = manifest_path(dir);
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path.string() + ": cannot be read (not a run directory?)");
  nlohmann::json manifest = nlohmann::json::parse(in, nullptr, false);
  if (manifest.is_discarded()) throw std::runtime_error(path.string() + ": not valid JSON");
  if (!manifest.is_object() || !manifest.contains("run") || !manifest["run"].is_object()) {
    throw std::runtime_error(path.string() + ": not a lipbench run manifest (no \"run\" object)");
  }
  return manifest;
}

void write_manifest(const std::filesystem::path& dir, const nlohmann::json& manifest) {
  const auto path = manifest_path(dir);
  auto temporary = path;
  temporary += ".tmp";
  write_text(temporary,
             manifest.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
  std::error_code ec;
  std::filesystem::rename(temporary, path, ec);
  if (ec) throw std::runtime_error(path.string() + ": cannot be written: " + ec.message());
}

std::vector<std::string> run_differences(const nlohmann::json& a, const nlohmann::json& b) {
  std::vector<std::string> out;
  differences(a.value("run", nlohmann::json()), b.value("run", nlohmann::json()), "run", out);
  return out;
}

std::string git_revision() {
  const std::string dir = shell_quote(LIPBENCH_SOURCE_DIR);
  const std::string hash = command_output("git -C " + dir + " rev-parse HEAD 2>/dev/null");
  if (hash.empty()) return "unknown";
  const std::string changes =
      command_output("git -C " + dir + " status --porcelain --untracked-files=no 2>/dev/null");
  return changes.empty() ? hash : hash + "-dirty";
}

nlohmann::json build_versions() {
  return {
      {"lipbench", LIPBENCH_VERSION},
      {"compiler", fmt::format("{} {}", "g++", __VERSION__)},
      {"cplusplus", __cplusplus},
      {"nlohmann_json", fmt::format("{}.{}.{}", NLOHMANN_JSON_VERSION_MAJOR,
                                    NLOHMANN_JSON_VERSION_MINOR, NLOHMANN_JSON_VERSION_PATCH)},
      {"cli11", CLI11_VERSION},
      {"fmt", FMT_VERSION},
  };
}

std::vector<std::string> process_command_line() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::vector<std::string> args;
  std::string arg;
  while (std::getline(in, arg, '\0')) args.push_back(arg);
  return args;
}

std::filesystem::path default_paper_file() {
  return std::filesystem::path(LIPBENCH_SOURCE_DIR) / "results" / "paper" / "tables.json";
}

PaperTables load_paper_tables(const TablesOutput& output) {
  const std::filesystem::path file =
      output.paper_file.empty() ? default_paper_file() : std::filesystem::path(output.paper_file);
  auto loaded = PaperTables::load(file);
  if (!loaded) throw std::runtime_error(loaded.error().message);
  return std::move(*loaded);
}

std::string write_tables(const std::filesystem::path& dir,
                         const std::vector<TrialOutcome>& outcomes, const nlohmann::json& manifest,
                         const TablesOutput& output) {
  std::optional<PaperTables> paper;
  if (output.paper) paper = load_paper_tables(output);
  const std::vector<Table> tables = build_tables(outcomes, paper_table_specs());
  RenderOptions render;
  render.paper = paper ? &*paper : nullptr;
  render.preamble = preamble(manifest, outcomes);
  const std::string markdown = render_markdown(tables, render);
  write_text(dir / "tables.md", markdown);
  write_text(dir / "tables.csv", render_csv(tables, render));
  write_text(dir / "tables.tex", render_latex(tables, render));
  write_text(dir / "tables.json", tables_to_json(tables, render).dump(2) + "\n");
  return markdown;
}

void write_report(const std::filesystem::path& out, const std::filesystem::path& run,
                  const nlohmann::json& manifest, const TablesOutput& output,
                  const ScenarioCatalog* catalog) {
  const auto path = trials_path(run);
  auto file = read_trials_file(path);
  if (!file) throw std::runtime_error(file.error().message);
  report::RunReportInput input;
  input.title = std::filesystem::absolute(run).lexically_normal().string();
  input.records = std::move(file->records);
  std::vector<TrialOutcome> outcomes;
  std::set<std::string> ids;
  for (const auto& record : input.records) {
    if (auto o = parse_outcome(record)) {
      ids.insert(o->key.trial);
      outcomes.push_back(std::move(*o));
    }
  }
  input.description = preamble(manifest, outcomes);
  std::optional<PaperTables> paper;
  try {
    paper = load_paper_tables(output);
    input.paper = &*paper;
  } catch (const std::runtime_error& e) {
    if (output.paper) throw;
    std::cerr << "lipbench: warning: report.html without the paper's values: " << e.what() << "\n";
  }
  std::optional<ScenarioCatalog> loaded;
  if (!catalog) {
    const std::string dir = manifest.is_object() && manifest.contains("scenarios_dir")
                                ? manifest["scenarios_dir"].get<std::string>()
                                : default_scenarios_dir();
    auto result = ScenarioCatalog::load(dir);
    if (result) {
      loaded = std::move(*result);
      catalog = &*loaded;
    } else {
      std::cerr << "lipbench: warning: report.html without instructions: scenarios " << dir
                << " cannot be loaded: " << result.error().message << "\n";
    }
  }
  if (catalog) input.contexts = report::trial_contexts(*catalog, ids);
  write_text(out / "report.html", report::run_report_html(input));
}

std::vector<TrialOutcome> load_outcomes(const std::filesystem::path& dir) {
  const auto path = trials_path(dir);
  if (!std::filesystem::exists(path)) throw std::runtime_error(path.string() + ": no such file");
  auto file = read_trials_file(path);
  if (!file) throw std::runtime_error(file.error().message);
  if (file->torn_last_line) {
    std::cerr << "lipbench: warning: " << path.string()
              << ": the last line is incomplete (the run was killed while writing it); left out\n";
  }
  auto outcomes = parse_outcomes(*file, path);
  if (!outcomes) throw std::runtime_error(outcomes.error().message);
  return std::move(*outcomes);
}

}  // namespace lipbench::app
