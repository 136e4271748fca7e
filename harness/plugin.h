#pragma once
// Loading planner plugins: shared libraries that export the C entry point of harness/plugin_api.h
// and register their planners into a PlannerRegistry (`lipbench run --plugin PATH.so`).

#include <string>
#include <vector>

#include "harness/planner.h"
#include "util/result.h"

namespace lipbench {

/// What a plugin added.
struct LoadedPlugin {
  std::string path;                   ///< the file as given
  std::vector<std::string> planners;  ///< names it registered, in name order
};

/// Loads the shared library at `path`, checks its API version (LIPBENCH_PLUGIN_API_VERSION) and
/// calls its entry point, adding its planners to `registry` all together or not at all. An error,
/// with a message that names the file, when the file is missing or not a loadable library, lacks
/// the version function or the entry point, was built for another API version, reports a failed
/// registration, or registers a planner whose name is taken. A loaded library is never unloaded
/// (the registered factories and the planners they make run its code).
Result<LoadedPlugin> load_planner_plugin(const std::string& path, PlannerRegistry& registry);

}  // namespace lipbench
