// The `lipbench` command-line program: parses the subcommand and reports errors as one line.

#include <exception>
#include <iostream>

#include "app/commands.h"

int main(int argc, char** argv) {
  CLI::App program{"lipbench: a discrete-event benchmark of LLM-based multi-robot task planners"};
  program.require_subcommand(1);
  lipbench::app::add_execute_command(program);
  lipbench::app::add_plan_command(program);
  lipbench::app::add_planners_command(program);
  lipbench::app::add_scenarios_command(program);
  lipbench::app::add_assign_command(program);
  lipbench::app::add_serve_command(program);
  lipbench::app::add_cache_command(program);
  lipbench::app::add_run_command(program);
  lipbench::app::add_reproduce_command(program);
  lipbench::app::add_merge_command(program);
  lipbench::app::add_report_command(program);
  try {
    program.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return program.exit(e);
  } catch (const lipbench::app::ExitStatus& status) {
    return status.code;
  } catch (const std::exception& e) {
    std::cerr << "lipbench: error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
