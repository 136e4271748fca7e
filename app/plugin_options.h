#pragma once
// The `--plugin PATH.so` option of the commands that run or list planners (run, reproduce, plan,
// planners list), and the planner registry it leads to: the built-in planners, then every
// plugin's (harness/plugin.h).

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "harness/planner.h"
#include "harness/plugin.h"

namespace lipbench::app {

/// Adds `--plugin PATH` (repeatable; loaded in the order given) to a command.
void add_plugin_option(CLI::App& command, std::vector<std::string>& plugins);

/// A registry with the built-in planners and those the plugins register; what each plugin added
/// goes to `loaded` when given. Throws std::runtime_error with the loader's one-line message (it
/// names the file) when a plugin cannot be used.
PlannerRegistry make_planner_registry(const std::vector<std::string>& plugins,
                                      std::vector<LoadedPlugin>* loaded = nullptr);

}  // namespace lipbench::app
