// `lipbench plan`: runs one trial with one planner and prints its skill list, dependency edges,
// allocation per step, timeline and metrics (or the trial record as JSON); `--out DIR` writes the
// record to DIR/trial.json and its pictures (graph.dot, graph.svg, gantt.svg, trial.html).
// `lipbench planners list`: the registered planners and parameters.

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "app/commands.h"
#include "app/llm_options.h"
#include "app/plugin_options.h"
#include "scenarios/scenario.h"
#include "scenarios/trial_setup.h"
#include "harness/trial_runner.h"
#include "llm_cache/response_cache.h"
#include "report/html_report.h"

namespace lipbench::app {

namespace {

struct PlanOptions {
  std::string scenario;
  std::string planner = "lip-llm";
  std::vector<std::string> params;
  std::string mode = "sync";
  std::string scenarios_dir;
  bool json = false;
  std::string out;
  std::vector<std::string> plugins;
  LlmOptions llm;
};

PlannerParams parse_params(const std::vector<std::string>& items) {
  PlannerParams params;
  for (const auto& item : items) {
    auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw std::invalid_argument("--planner-param '" + item + "': expected NAME=VALUE");
    }
    params[item.substr(0, eq)] = item.substr(eq + 1);
  }
  return params;
}

void print_record(const TrialRecord& record) {
  for (const auto& event : record.trace) {
    const std::string kind = event.value("event", "");
    if (kind == "skill_list") {
      std::cout << "Skill list:\n";
      int i = 0;
      for (const auto& s : event["skills"]) std::cout << fmt::format("  {}. {}\n", ++i, s.get<std::string>());
    } else if (kind == "dependencies") {
      std::cout << "Dependencies (attempt " << event["attempt"].get<int>() + 1 << "):";
      if (event["edges"].empty()) std::cout << " none";
      for (const auto& e : event["edges"]) std::cout << " " << e[0] << "->" << e[1];
      std::cout << (event["cycle"].get<bool>() ? "  (cycle: regenerated)\n" : "\n");
    } else if (kind == "allocation") {
      std::cout << "Step " << event["step"] << " allocation:";
      for (const auto& [robot, a] : event["assignment"].items()) {
        std::cout << " " << robot << "=" << a["skill"].get<std::string>();
      }
      std::cout << "\n";
    } else if (kind == "dialogue") {
      std::cout << "Step " << event["step"] << " dialogue: " << event["calls"].size() << " calls, "
                << event.value("outcome", "") << "\n";
    } else if (event.contains("event")) {
      std::cout << kind << "\n";
    }
  }
  std::cout << "Timeline:\n";
  for (const auto& e : record.timeline) {
    std::cout << fmt::format("  step {:>2}  {:<8} {:>7.2f} s -> {:>7.2f} s  {:<45} {}\n", e.step, e.robot,
                             e.start, e.end, e.skill, e.succeeded ? "ok" : "FAILED: " + e.reason);
  }
  std::cout << fmt::format(
      "Result: {}  steps {} (minimal {})  SPL {:.2f}  process time {:.1f} s (LLM {:.1f} s, {})  "
      "LLM calls {}  tokens {}/{}  makespan {:.1f} s\n",
      record.success ? "success" : "failure: " + record.failure.value_or(""), record.steps,
      record.min_steps, record.spl, record.process_time_s, record.llm_time_s, record.llm_time_source,
      record.usage.calls, record.usage.tokens_in, record.usage.tokens_out, record.makespan_s);
}

}  // namespace

void add_plan_command(CLI::App& program) {
  auto o = std::make_shared<PlanOptions>();
  CLI::App* cmd = program.add_subcommand("plan", "Run one trial with one planner and show its trace");
  cmd->add_option("--scenario", o->scenario, "Trial id, e.g. exp1:A:G1-01:C1")->required();
  cmd->add_option("--planner", o->planner, "Planner name (see `lipbench planners list`)");
  cmd->add_option("--planner-param", o->params, "Planner parameter NAME=VALUE (repeatable)");
  cmd->add_option("--mode", o->mode, "Execution mode")->check(CLI::IsMember({"sync", "async"}));
  cmd->add_option("--scenarios", o->scenarios_dir, "Scenarios directory");
  cmd->add_flag("--json", o->json, "Print the trial record as one JSON object");
  cmd->add_option("--out", o->out,
                  "Write DIR/trial.json, graph.dot, graph.svg, gantt.svg and trial.html");
  add_llm_options(*cmd, o->llm);
  add_plugin_option(*cmd, o->plugins);
  cmd->callback([o] {
    auto catalog = ScenarioCatalog::load(o->scenarios_dir.empty() ? default_scenarios_dir() : o->scenarios_dir);
    if (!catalog) throw std::runtime_error(catalog.error().message);
    const Trial* trial = catalog->find(o->scenario);
    if (!trial) throw std::invalid_argument("unknown trial '" + o->scenario + "' (see `lipbench scenarios list`)");
    const PlannerRegistry planners = make_planner_registry(o->plugins);
    auto planner = planners.create(o->planner, parse_params(o->params));
    auto registry = make_llm_registry();
    if (!o->out.empty()) std::filesystem::create_directories(o->out);  // it holds the cache
    auto model = open_language_model(
        o->llm, registry,
        o->out.empty() ? std::filesystem::path() : llm::default_cache_path(o->out));
    TrialOptions options;
    options.mode = parse_execution_mode(o->mode);
    TrialRecord record = run_trial(make_trial_setup(*trial), o->planner, *planner, *model, options);
    const nlohmann::json json = record.to_json(trial->env);
    if (o->json) {
      // A planner's trace may hold invalid UTF-8 (model output): escaped as U+FFFD, as `run`
      // writes its records, instead of failing the dump.
      std::cout << json.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
    } else {
      std::cout << trial->id << ": " << trial->text << "\n";
      print_record(record);
    }
    if (!o->out.empty()) {
      std::ofstream file(o->out + "/trial.json");
      if (!file) throw std::runtime_error(o->out + "/trial.json: cannot write");
      file << json.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
      auto view = report::parse_trial_view(json);
      if (!view) throw std::logic_error("trial record does not parse: " + view.error().message);
      const report::TrialContext context = report::trial_context(*trial);
      report::write_trial_files(o->out, *view, &context);
    }
    if (!record.success) throw ExitStatus{1};
  });
}

void add_planners_command(CLI::App& program) {
  CLI::App* cmd = program.add_subcommand("planners", "The registered planners");
  cmd->require_subcommand(1);
  CLI::App* list = cmd->add_subcommand("list", "List planners with their description and parameters");
  auto plugins = std::make_shared<std::vector<std::string>>();
  add_plugin_option(*list, *plugins);
  list->callback([plugins] {
    const PlannerRegistry planners = make_planner_registry(*plugins);
    for (const auto& info : planners.list()) {
      std::cout << info.name << "  " << info.description << "\n";
      for (const auto& p : info.parameters) {
        std::cout << fmt::format("    {}={}  {}\n", p.name, p.default_value, p.description);
      }
    }
  });
}

}  // namespace lipbench::app
