// A test plugin built for another plugin API version: the host must not call its entry point.

#include <cstdlib>

#include "harness/plugin_api.h"

LIPBENCH_PLUGIN_EXPORT int lipbench_plugin_api_version() {
  return LIPBENCH_PLUGIN_API_VERSION + 998;
}

LIPBENCH_PLUGIN_EXPORT int lipbench_register_planners(lipbench::PlannerRegistry*, char*,
                                                      std::size_t) {
  std::abort();  // never reached: the version check comes first
}
