#pragma once
// Subcommands of the `lipbench` program. Each `add_*_command` adds one CLI11 subcommand to the
// program and owns its options; the callback runs the command and throws on a user error
// (main prints the message as one line and exits with status 2).

#include <CLI/CLI.hpp>

namespace lipbench::app {

/// Thrown by a command's callback to exit with a specific status and no further message.
struct ExitStatus {
  int code;
};

/// `lipbench execute`: runs a plan file in the simulator (harness).
void add_execute_command(CLI::App& program);

/// `lipbench scenarios list|show|validate`: the experiments' trials as data (harness).
void add_scenarios_command(CLI::App& program);

/// `lipbench assign`: solves the allocation problem (3) on a JSON weight matrix (allocation).
void add_assign_command(CLI::App& program);

/// `lipbench serve`: a language model behind an OpenAI-compatible HTTP endpoint (llm).
void add_serve_command(CLI::App& program);

/// `lipbench cache stats|export|import`: inspect and move LLM response caches (llm).
void add_cache_command(CLI::App& program);

}  // namespace lipbench::app
