// `lipbench plan`: runs one trial with one planner and prints its skill list, dependency edges,
// allocation per step, timeline and metrics (or the trial record as JSON); `--out DIR` writes the
// record to DIR/trial.json and its pictures (graph.dot, graph.svg, gantt.svg, trial.html).
// `lipbench planners list`: the registered planners and parameters.

#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "app/commands.h"
#include "app/llm_options.h"
#include "app/plugin_options.h"
#include "harness/trial_runner.h"
#include "llm_cache/response_cache.h"
#include "report/html_report.h"
#include "scenarios/scenario.h"
#include "scenarios/trial_setup.h"
#include "util/text_file.h"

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
  std::vector<std::string> llm_for;  ///< --llm-for PLANNER=SPEC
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

// "robot=skill robot=skill" of a {robot: skill} object, or of {robot: {"skill": ...}}.
std::string robot_skills(const nlohmann::json& by_robot) {
  std::string out;
  for (const auto& [robot, value] : by_robot.items()) {
    const nlohmann::json& skill =
        value.is_object() && value.contains("skill") ? value["skill"] : value;
    out += " " + robot + "=" + (skill.is_string() ? skill.get<std::string>() : skill.dump());
  }
  return out.empty() ? " none" : out;
}

// A field as text: strings as they are, anything else as compact JSON (at most 100 characters).
std::string field_text(const nlohmann::json& value) {
  if (value.is_string()) return value.get<std::string>();
  std::string text = value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  if (text.size() > 100) text = text.substr(0, 97) + "...";
  return text;
}

// The lines of a model's answer, indented.
void print_answer(const nlohmann::json& answer) {
  std::istringstream lines(field_text(answer));
  for (std::string line; std::getline(lines, line);) std::cout << "    " << line << "\n";
}

// True when `event` has every field, each of the given JSON type.
bool has(const nlohmann::json& event,
         std::initializer_list<std::pair<const char*, nlohmann::json::value_t>> fields) {
  for (const auto& [name, type] : fields) {
    if (!event.contains(name)) return false;
    const auto actual = event[name].type();
    const bool number = type == nlohmann::json::value_t::number_integer &&
                        (actual == nlohmann::json::value_t::number_unsigned ||
                         actual == nlohmann::json::value_t::number_integer);
    if (actual != type && !number) return false;
  }
  return true;
}

// Prints an event of a built-in planner (docs/planners.md, docs/lip-llm.md, docs/roco.md); false
// when the event is not one of theirs or has another shape.
bool print_known_event(const std::string& kind, const nlohmann::json& event) {
  using T = nlohmann::json::value_t;
  if (kind == "skill_list" && has(event, {{"skills", T::array}})) {
    std::cout << "Skill list:\n";
    int i = 0;
    for (const auto& s : event["skills"])
      std::cout << fmt::format("  {}. {}\n", ++i, field_text(s));
    return true;
  }
  if (kind == "dependencies" &&
      has(event, {{"attempt", T::number_integer}, {"edges", T::array}, {"cycle", T::boolean}})) {
    std::cout << "Dependencies (attempt " << event["attempt"].get<int>() + 1 << "):";
    if (event["edges"].empty()) std::cout << " none";
    for (const auto& e : event["edges"]) {
      if (e.is_array() && e.size() == 2) std::cout << " " << e[0] << "->" << e[1];
    }
    std::cout << (event["cycle"].get<bool>() ? "  (cycle: regenerated)\n" : "\n");
    return true;
  }
  if (kind == "dependencies_unparseable" && has(event, {{"attempt", T::number_integer}})) {
    std::cout << "Dependencies (attempt " << event["attempt"].get<int>() + 1
              << "): the answer does not parse:\n";
    if (event.contains("answer")) print_answer(event["answer"]);
    return true;
  }
  if (kind == "allocation" &&
      has(event, {{"step", T::number_integer}, {"assignment", T::object}})) {
    std::cout << "Step " << event["step"] << " allocation:" << robot_skills(event["assignment"])
              << "\n";
    return true;
  }
  // SMART-LLM's three calls (decomposition, coalition, allocation): the model's answer.
  if ((kind == "decomposition" || kind == "coalition" || kind == "allocation") &&
      has(event, {{"answer", T::string}})) {
    std::cout << "SMART-LLM " << kind << " (tokens "
              << field_text(event.value("tokens_in", nlohmann::json(0))) << "/"
              << field_text(event.value("tokens_out", nlohmann::json(0))) << "):\n";
    print_answer(event["answer"]);
    return true;
  }
  if (kind == "plan" && has(event, {{"steps", T::array}})) {
    std::cout << "Plan:\n";
    int group = 0;
    for (const auto& step : event["steps"]) {
      std::cout << "  group " << ++group << ":"
                << (step.is_object() ? robot_skills(step) : " " + field_text(step)) << "\n";
    }
    return true;
  }
  if (kind == "plan_rejected" && has(event, {{"error", T::string}})) {
    std::cout << "Plan rejected: " << event["error"].get<std::string>() << "\n";
    return true;
  }
  if (kind == "step" && has(event, {{"step", T::number_integer}, {"skills", T::object}})) {
    std::cout << "Step " << event["step"] << " group "
              << field_text(event.value("group", nlohmann::json("?"))) << ":"
              << robot_skills(event["skills"]) << "\n";
    return true;
  }
  if (kind == "skill_failed" && has(event, {{"robot", T::string}, {"skill", T::string}})) {
    std::cout << "  " << event["robot"].get<std::string>() << " "
              << event["skill"].get<std::string>()
              << " failed: " << field_text(event.value("reason", nlohmann::json(""))) << "\n";
    return true;
  }
  if (kind == "dialogue" && has(event, {{"step", T::number_integer}, {"calls", T::array}})) {
    std::cout << "Step " << event["step"] << " dialogue";
    if (event.contains("attempt") && event["attempt"].is_number_integer()) {
      std::cout << " (attempt " << event["attempt"].get<int>() + 1 << ")";
    }
    std::cout << ": " << event["calls"].size() << " calls, "
              << field_text(event.value("outcome", nlohmann::json(""))) << "\n";
    if (event.contains("reasons") && event["reasons"].is_array()) {
      for (const auto& r : event["reasons"]) std::cout << "    " << field_text(r) << "\n";
    }
    return true;
  }
  if (kind == "oracle_round" && has(event, {{"step", T::number_integer}, {"skills", T::object}})) {
    std::cout << "Step " << event["step"] << " oracle round "
              << field_text(event.value("round", nlohmann::json("?"))) << "/"
              << field_text(event.value("of", nlohmann::json("?"))) << ":"
              << robot_skills(event["skills"]) << "\n";
    return true;
  }
  return false;
}

// Any other event (a plugin's): its name and its fields, `name: key=value, ...`.
void print_generic_event(const std::string& kind, const nlohmann::json& event) {
  std::cout << (kind.empty() ? "(event)" : kind);
  const char* separator = ": ";
  if (event.is_object()) {
    for (const auto& [key, value] : event.items()) {
      if (key == "event") continue;
      std::cout << separator << key << "=" << field_text(value);
      separator = ", ";
    }
  } else {
    std::cout << separator << field_text(event);
  }
  std::cout << "\n";
}

void print_record(const TrialRecord& record) {
  for (const auto& event : record.trace) {
    const nlohmann::json& name =
        event.is_object() ? event.value("event", nlohmann::json()) : nlohmann::json();
    const std::string kind = name.is_string() ? name.get<std::string>() : "";
    if (!event.is_object() || !print_known_event(kind, event)) print_generic_event(kind, event);
  }
  std::cout << "Timeline:\n";
  for (const auto& e : record.timeline) {
    std::cout << fmt::format("  step {:>2}  {:<8} {:>7.2f} s -> {:>7.2f} s  {:<45} {}\n", e.step,
                             e.robot, e.start, e.end, e.skill,
                             e.succeeded ? "ok" : "FAILED: " + e.reason);
  }
  std::cout << fmt::format(
      "Result: {}  steps {} (minimal {})  SPL {:.2f}  process time {:.1f} s (LLM {:.1f} s, {})  "
      "LLM calls {}  tokens {}/{}  makespan {:.1f} s\n",
      record.success ? "success" : "failure: " + record.failure.value_or(""), record.steps,
      record.min_steps, record.spl, record.process_time_s, record.llm_time_s,
      record.llm_time_source, record.usage.calls, record.usage.tokens_in, record.usage.tokens_out,
      record.makespan_s);
}

}  // namespace

void add_plan_command(CLI::App& program) {
  auto o = std::make_shared<PlanOptions>();
  CLI::App* cmd =
      program.add_subcommand("plan", "Run one trial with one planner and show its trace");
  cmd->add_option("--scenario", o->scenario, "Trial id, e.g. exp1:A:G1-01:C1")->required();
  cmd->add_option("--planner", o->planner, "Planner name (see `lipbench planners list`)");
  cmd->add_option("--planner-param", o->params, "Planner parameter NAME=VALUE (repeatable)");
  cmd->add_option("--mode", o->mode, "Execution mode")
      ->check(CLI::IsMember({"sync", "async"}))
      ->capture_default_str();
  add_scenarios_dir_option(*cmd, o->scenarios_dir);
  cmd->add_flag("--json", o->json, "Print the trial record as one JSON object");
  cmd->add_option("--out", o->out,
                  "Write DIR/trial.json, graph.dot, graph.svg, gantt.svg and trial.html");
  add_llm_options(*cmd, o->llm);
  cmd->add_option("--llm-for", o->llm_for,
                  "the model of one planner, PLANNER=SPEC (repeatable; used when PLANNER is "
                  "--planner)");
  add_plugin_option(*cmd, o->plugins);
  cmd->callback([o, cmd] {
    const auto llm_for = parse_llm_for(o->llm_for);
    if (auto it = llm_for.find(o->planner); it != llm_for.end()) o->llm.spec = it->second;
    auto catalog = ScenarioCatalog::load(o->scenarios_dir.empty() ? default_scenarios_dir()
                                                                  : o->scenarios_dir);
    if (!catalog) throw std::runtime_error(catalog.error().message);
    const Trial* trial = catalog->find(o->scenario);
    if (!trial)
      throw std::invalid_argument("unknown trial '" + o->scenario +
                                  "' (see `lipbench scenarios list`)");
    const PlannerRegistry planners = make_planner_registry(o->plugins);
    auto planner = planners.create(o->planner, parse_params(o->params));
    auto registry = make_llm_registry();
    if (!o->out.empty()) std::filesystem::create_directories(o->out);  // it holds the cache
    // No cache unless one is asked for: --cache FILE, --out DIR (DIR's cache) or --cache-mode.
    if (o->llm.cache_file.empty() && o->out.empty() &&
        cmd->get_option("--cache-mode")->count() == 0) {
      o->llm.cache_mode = "off";
    }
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
      const Status<> written =
          replace_file(o->out + "/trial.json",
                       json.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
      if (!written) throw std::runtime_error(written.error().message);
      auto view = report::parse_trial_view(json);
      if (!view) throw std::logic_error("trial record does not parse: " + view.error().message);
      const report::TrialContext context = report::trial_context(*trial);
      report::write_trial_files(o->out, *view, &context);
    }
    if (record.llm_error) {
      // An infrastructure error is not an outcome of the planner: exit 2, as for other errors.
      std::cerr << "lipbench: error: " << record.failure.value_or("") << "\n";
      throw ExitStatus{2};
    }
    if (!record.success) throw ExitStatus{1};
  });
}

void add_planners_command(CLI::App& program) {
  CLI::App* cmd = program.add_subcommand("planners", "The registered planners");
  cmd->require_subcommand(1);
  CLI::App* list =
      cmd->add_subcommand("list", "List planners with their description and parameters");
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
