// The `lipbench` command-line program: parses the subcommand and reports errors as one line.

#include <exception>
#include <iostream>
#include <string>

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
  lipbench::app::add_calibrate_command(program);
  lipbench::app::add_sweep_command(program);
  lipbench::app::add_merge_command(program);
  lipbench::app::add_report_command(program);
  try {
    program.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // Help and version exit 0; every usage error exits 2, an unknown command named as such.
    if (e.get_exit_code() == 0) return program.exit(e);
    const CLI::App& commands = program;
    std::string known;
    bool is_command = false;
    for (const CLI::App* command : commands.get_subcommands([](const CLI::App*) { return true; })) {
      known += (known.empty() ? "" : ", ") + command->get_name();
      is_command = is_command || (argc > 1 && command->check_name(argv[1]));
    }
    if (argc > 1 && argv[1][0] != '-' && !is_command) {
      std::cerr << "lipbench: error: unknown command '" << argv[1] << "' (commands: " << known
                << "; see lipbench --help)\n";
      return 2;
    }
    program.exit(e);
    return 2;
  } catch (const lipbench::app::ExitStatus& status) {
    return status.code;
  } catch (const std::exception& e) {
    std::cerr << "lipbench: error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
