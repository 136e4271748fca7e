#include "app/plugin_options.h"

#include <stdexcept>

#include "planners/planners.h"

namespace lipbench::app {

void add_plugin_option(CLI::App& command, std::vector<std::string>& plugins) {
  command.add_option("--plugin", plugins,
                     "shared library of planners to load (repeatable; docs/adding-a-planner.md)");
}

PlannerRegistry make_planner_registry(const std::vector<std::string>& plugins,
                                      std::vector<LoadedPlugin>* loaded) {
  PlannerRegistry registry;
  register_planners(registry);
  for (const auto& path : plugins) {
    auto plugin = load_planner_plugin(path, registry);
    if (!plugin) throw std::runtime_error(plugin.error().message);
    if (loaded) loaded->push_back(std::move(*plugin));
  }
  return registry;
}

}  // namespace lipbench::app
