// `lipbench execute`: runs a plan file in the simulator and prints the timeline, the final state
// and any failure (or one JSON object with --json). The environment comes from the scenario
// files (scenarios/environments/*.json, in the --scenarios directory): with --env/--constraint/
// --level its demo placement, with --scenario ID a trial's environment, constraint, level,
// initial state and goal. Exit status 0 when the plan ran without failure (and, with --scenario,
// reached the goal).

#include <fmt/format.h>

#include <iostream>
#include <memory>
#include <optional>

#include "app/commands.h"
#include "harness/goal.h"
#include "harness/plan.h"
#include "scenarios/scenario.h"
#include "util/durations.h"

namespace lipbench::app {

namespace {

struct ExecuteOptions {
  std::string env = "A";
  std::string constraint = "C1";
  std::string level = "L1";
  std::string plan_file;
  std::string mode = "sync";
  bool json = false;
  std::string scenario;
  std::string scenarios_dir;
};

void print_text(const Environment& env, const ExecutionResult& result) {
  std::cout << "Timeline:\n";
  for (const auto& e : result.timeline) {
    std::cout << fmt::format("  step {:>2}  {:<8} {:>7.2f} s -> {:>7.2f} s  {:<45} {}\n", e.step,
                             e.robot, e.start, e.end, e.skill,
                             e.succeeded ? "ok" : "FAILED: " + e.reason);
  }
  std::cout << "Final state:\n";
  for (const auto& [name, where] : result.final_state.objects) {
    std::cout << "  " << name << ": " << describe_location(env, result.final_state, where) << "\n";
  }
  for (const auto& [name, area] : result.final_state.mobile_area) {
    std::cout << "  " << name << ": at the " << area << "\n";
  }
  std::cout << fmt::format("Steps: {}  Makespan: {}\n", result.steps,
                           format_seconds(result.makespan, 2));
  if (result.failure) {
    std::cout << "Failure: " << result.failure->robot << " " << result.failure->skill << ": "
              << result.failure->reason << "\n";
  } else {
    std::cout << "Success: the plan ran without failure\n";
  }
}

}  // namespace

void add_execute_command(CLI::App& program) {
  auto options = std::make_shared<ExecuteOptions>();
  CLI::App* cmd = program.add_subcommand("execute", "Run a plan file in the simulator");
  CLI::Option* env = cmd->add_option("--env", options->env, "Environment (demo placement)");
  CLI::Option* constraint = cmd->add_option(
      "--constraint", options->constraint,
      "Robot constraint: one the environment file defines (C1, C2, C3 in the shipped ones)");
  CLI::Option* level =
      cmd->add_option("--level", options->level, "Object placement level (Environment C only)")
          ->check(CLI::IsMember({"L1", "L2", "L3"}));
  cmd->add_option("--scenario", options->scenario,
                  "Trial id (e.g. exp1:A:G2-07:C3): its environment, constraint, level, initial "
                  "state and goal")
      ->excludes(env)
      ->excludes(constraint)
      ->excludes(level);
  add_scenarios_dir_option(*cmd, options->scenarios_dir);
  cmd->add_option("--plan", options->plan_file, "Plan file (JSON)")->required();
  cmd->add_option("--mode", options->mode, "Execution mode")
      ->check(CLI::IsMember({"sync", "async"}))
      ->capture_default_str();
  cmd->add_flag("--json", options->json, "Print the result as one JSON object");
  cmd->callback([options] {
    const std::string dir =
        options->scenarios_dir.empty() ? default_scenarios_dir() : options->scenarios_dir;
    auto catalog = ScenarioCatalog::load(dir);
    if (!catalog) throw std::runtime_error(catalog.error().message);
    Environment env;
    WorldState initial;
    const Trial* trial = nullptr;
    if (!options->scenario.empty()) {
      if (auto parts = parse_trial_id(options->scenario); !parts) {
        throw std::runtime_error(parts.error().message);
      }
      trial = catalog->find(options->scenario);
      if (!trial) throw std::runtime_error("unknown trial '" + options->scenario + "'");
      env = trial->env;
      initial = trial->initial;
    } else {
      auto demo = catalog->demo(options->env, options->constraint, options->level);
      if (!demo) throw std::runtime_error(demo.error().message);
      env = demo->first;
      initial = demo->second;
    }
    auto plan = load_plan_file(options->plan_file, env);
    if (!plan) throw std::runtime_error(plan.error().message);
    ExecutionResult result = execute_plan(env, initial, *plan, parse_execution_mode(options->mode));
    std::optional<GoalCheck> goal;
    if (trial) goal = evaluate(trial->goal, env, result.final_state);
    if (options->json) {
      nlohmann::json out = execution_to_json(env, result);
      if (trial) {
        out["scenario"] = trial->id;
        out["goal_satisfied"] = goal->satisfied;
        out["goal_unsatisfied"] = goal->unsatisfied;
      }
      std::cout << out.dump(2) << "\n";
    } else {
      print_text(env, result);
      if (trial) {
        std::cout << (goal->satisfied ? "Goal: satisfied" : "Goal: not satisfied") << "\n";
        for (const auto& line : goal->unsatisfied) std::cout << "  " << line << "\n";
      }
    }
    if (!result.success || (goal && !goal->satisfied)) throw ExitStatus{1};
  });
}

}  // namespace lipbench::app
