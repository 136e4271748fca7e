// `lipbench execute`: runs a plan file in the simulator and prints the timeline, the final state
// and any failure (or one JSON object with --json). Exit status 0 when the plan ran without
// failure.

#include <fmt/format.h>

#include <iostream>
#include <memory>

#include "app/commands.h"
#include "harness/environments.h"
#include "harness/plan.h"

namespace lipbench::app {

namespace {

struct ExecuteOptions {
  std::string env = "A";
  std::string constraint = "C1";
  std::string level = "L1";
  std::string plan_file;
  std::string mode = "sync";
  bool json = false;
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
  std::cout << fmt::format("Steps: {}  Makespan: {:.2f} s\n", result.steps, result.makespan);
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
  cmd->add_option("--env", options->env, "Environment")->check(CLI::IsMember({"A", "B", "C"}));
  cmd->add_option("--constraint", options->constraint, "Robot constraint")
      ->check(CLI::IsMember({"C1", "C2", "C3"}));
  cmd->add_option("--level", options->level, "Object placement level (Environment C)")
      ->check(CLI::IsMember({"L1", "L2", "L3"}));
  cmd->add_option("--plan", options->plan_file, "Plan file (JSON)")->required();
  cmd->add_option("--mode", options->mode, "Execution mode")
      ->check(CLI::IsMember({"sync", "async"}));
  cmd->add_flag("--json", options->json, "Print the result as one JSON object");
  cmd->callback([options] {
    Environment env = builtin_environment(options->env);
    apply_constraint(env, options->constraint);
    WorldState initial = builtin_initial_state(env, options->level);
    auto plan = load_plan_file(options->plan_file, env);
    if (!plan) throw std::runtime_error(plan.error().message);
    ExecutionResult result = execute_plan(env, initial, *plan, parse_execution_mode(options->mode));
    if (options->json) {
      std::cout << execution_to_json(env, result).dump(2) << "\n";
    } else {
      print_text(env, result);
    }
    if (!result.success) throw ExitStatus{1};
  });
}

}  // namespace lipbench::app
