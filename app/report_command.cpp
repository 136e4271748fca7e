// `lipbench merge DIR... --out DIR` joins the shards of a run (their manifests must agree in
// everything but the shard) and `lipbench report DIR` renders the tables and report.html again
// from trials.jsonl.

#include <fmt/format.h>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <set>

#include "app/commands.h"
#include "experiments/build_info.h"
#include "experiments/run_directory.h"
#include "experiments/run_files.h"
#include "metrics/tables.h"
#include "util/text_file.h"

namespace lipbench::app {

namespace {

using experiments::read_manifest;
using experiments::read_run_records;
using experiments::TablesOutput;
using experiments::trials_path;

struct MergeOptions {
  std::vector<std::string> inputs;
  std::string out;
  bool partial = false;
  TablesOutput tables;
  std::string paper_file;
};

struct ReportOptions {
  std::string dir;
  std::string out;
  std::string format = "md";
  TablesOutput tables;
  std::string paper_file;
};

void merge(const MergeOptions& o) {
  const std::filesystem::path out(o.out);
  std::vector<nlohmann::json> manifests;
  for (const auto& input : o.inputs) {
    if (std::filesystem::exists(out) && std::filesystem::exists(input) &&
        std::filesystem::equivalent(out, input)) {
      throw std::invalid_argument("--out " + o.out + " is one of the inputs");
    }
    manifests.push_back(read_manifest(input));
  }
  // Shards of one run: the same settings, the same count, each index once.
  int count = 0;
  std::map<int, std::string> shards;
  for (std::size_t i = 0; i < manifests.size(); ++i) {
    const auto diff = experiments::run_differences(manifests.front(), manifests[i]);
    if (!diff.empty()) {
      throw std::runtime_error(
          "cannot merge " + o.inputs[i] + " with " + o.inputs.front() + ": their runs differ in " +
          diff.front() +
          (diff.size() > 1 ? fmt::format(" (and {} more)", diff.size() - 1) : std::string()));
    }
    const nlohmann::json shard = manifests[i].value("shard", nlohmann::json());
    if (!shard.is_object()) {
      throw std::runtime_error(o.inputs[i] + " is not a shard (run with --shard k/N)");
    }
    const int k = shard.value("index", 0), n = shard.value("count", 0);
    if (count == 0) count = n;
    if (n != count) {
      throw std::runtime_error(fmt::format("{} is shard {}/{}, but {} is of {} shards", o.inputs[i],
                                           k, n, o.inputs.front(), count));
    }
    if (!shards.emplace(k, o.inputs[i]).second) {
      throw std::runtime_error(
          fmt::format("{} and {} are both shard {}/{}", shards[k], o.inputs[i], k, n));
    }
    const std::string status = manifests[i].value("status", std::string("unknown"));
    if (status != "complete" && !o.partial) {
      throw std::runtime_error(fmt::format(
          "{} is {} ({} of {} trials); finish it with `lipbench run ... --resume`, or pass "
          "--partial",
          o.inputs[i], status, manifests[i].value("trials_done", 0),
          manifests[i].value("trials_in_shard", 0)));
    }
  }
  std::vector<int> missing;
  for (int k = 1; k <= count; ++k) {
    if (!shards.count(k)) missing.push_back(k);
  }
  if (!missing.empty() && !o.partial) {
    std::string list;
    for (int k : missing) list += (list.empty() ? "" : ", ") + fmt::format("{}/{}", k, count);
    throw std::runtime_error("shards missing: " + list + " (pass --partial to merge without them)");
  }

  // Records of every shard, each key once, in key order.
  std::map<OutcomeKey, nlohmann::json> records;
  std::size_t errored = 0;
  for (const auto& input : o.inputs) {
    const auto path = trials_path(input);
    experiments::RunRecords file = read_run_records(path);
    for (std::size_t i = 0; i < file.records.size(); ++i) {
      OutcomeKey key = file.outcomes[i].key;
      nlohmann::json& record = file.records[i];
      if (records.count(key)) {
        throw std::runtime_error(path.string() + ": trial " + to_string(key) +
                                 " is also in another shard");
      }
      errored += experiments::is_errored(file.outcomes[i]) ? 1 : 0;
      records.emplace(std::move(key), std::move(record));
    }
  }

  std::filesystem::create_directories(out);
  const experiments::RunLock lock(out);
  if (std::filesystem::exists(trials_path(out)) && std::filesystem::file_size(trials_path(out))) {
    throw std::runtime_error(out.string() + " already holds a run (trials.jsonl)");
  }
  {
    const Status<> written = replace_file(trials_path(out), [&](std::ostream& file) {
      for (const auto& [key, record] : records) {
        file << record.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
      }
    });
    if (!written) throw std::runtime_error(written.error().message);
  }
  nlohmann::json manifest = manifests.front();
  const bool complete =
      missing.empty() && errored == 0 && records.size() == manifest["run"].value("trials", 0u);
  manifest["command_line"] = experiments::process_command_line();
  manifest["shard"] = nullptr;
  manifest["trials_in_shard"] = manifest["run"]["trials"];
  manifest["trials_done"] = records.size();
  manifest["status"] = complete ? "complete" : "partial";
  manifest["sessions"] = nlohmann::json::array();
  manifest["merged_from"] = nlohmann::json::array();
  for (std::size_t i = 0; i < manifests.size(); ++i) {
    manifest["merged_from"].push_back({{"dir", o.inputs[i]},
                                       {"shard", manifests[i]["shard"]},
                                       {"status", manifests[i].value("status", "")},
                                       {"trials_done", manifests[i].value("trials_done", 0)}});
    for (auto session : manifests[i].value("sessions", nlohmann::json::array())) {
      session["shard"] = manifests[i]["shard"];
      manifest["sessions"].push_back(session);
    }
  }
  experiments::write_manifest(out, manifest);
  TablesOutput tables = o.tables;
  tables.paper_file = o.paper_file;
  const experiments::RunRecords merged = read_run_records(trials_path(out));
  const auto catalog = experiments::load_run_catalog(
      manifest, "Tables II-V only and report.html without instructions");
  tables.specs = experiments::catalog_table_specs(catalog ? &*catalog : nullptr);
  experiments::write_tables(out, report::summarize_trials(merged.records), manifest, tables);
  experiments::write_report(out, out, manifest, tables, catalog ? &*catalog : nullptr);
  std::cout << fmt::format("lipbench: merged {} shards ({} trials) into {}{}\n", manifests.size(),
                           records.size(), out.string(),
                           complete ? "" : " (partial: not every trial of the run is present)");
}

void report(const ReportOptions& o) {
  const std::filesystem::path dir(o.dir);
  nlohmann::json manifest;
  if (std::filesystem::exists(experiments::manifest_path(dir))) manifest = read_manifest(dir);
  if (!std::filesystem::exists(trials_path(dir))) {
    throw std::runtime_error(trials_path(dir).string() + ": no such file");
  }
  const experiments::RunRecords records = read_run_records(trials_path(dir));
  const std::filesystem::path out = o.out.empty() ? dir : std::filesystem::path(o.out);
  std::filesystem::create_directories(out);
  TablesOutput tables = o.tables;
  tables.paper_file = o.paper_file;
  const auto catalog = experiments::load_run_catalog(
      manifest, "Tables II-V only and report.html without instructions");
  tables.specs = experiments::catalog_table_specs(catalog ? &*catalog : nullptr);
  const std::string markdown =
      experiments::write_tables(out, report::summarize_trials(records.records), manifest, tables);
  experiments::write_report(out, dir, manifest, tables, catalog ? &*catalog : nullptr);
  if (o.format == "md") {
    std::cout << markdown;
    return;
  }
  std::ifstream in(out / ("tables." + o.format));
  std::cout << in.rdbuf();
}

}  // namespace

void add_merge_command(CLI::App& program) {
  auto o = std::make_shared<MergeOptions>();
  CLI::App* cmd = program.add_subcommand(
      "merge", "Join the shards of a run (lipbench run --shard k/N) into one run directory");
  cmd->add_option("dirs", o->inputs, "shard run directories")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--out,-o", o->out, "merged run directory")->required();
  cmd->add_flag("--partial", o->partial, "merge even when shards are missing or unfinished");
  cmd->add_flag("--paper", o->tables.paper, "show the paper's values beside ours in the tables");
  cmd->add_option("--paper-file", o->paper_file, "the paper's values (JSON)");
  cmd->callback([o] { merge(*o); });
}

void add_report_command(CLI::App& program) {
  auto o = std::make_shared<ReportOptions>();
  CLI::App* cmd = program.add_subcommand(
      "report", "Render Tables II-V and report.html again from a run directory's trials.jsonl");
  cmd->add_option("dir", o->dir, "run directory")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--out,-o", o->out,
                  "write the tables and report.html here instead of into the run directory");
  cmd->add_option("--format", o->format, "what to print on stdout")
      ->check(CLI::IsMember({"md", "csv", "tex", "json"}))
      ->capture_default_str();
  cmd->add_flag("--paper", o->tables.paper, "show the paper's values beside ours");
  cmd->add_option("--paper-file", o->paper_file, "the paper's values (JSON)");
  cmd->callback([o] { report(*o); });
}

}  // namespace lipbench::app
