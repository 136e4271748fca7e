// A test library with the version function but without the entry point.

#include "harness/plugin_api.h"

LIPBENCH_PLUGIN_EXPORT int lipbench_plugin_api_version() { return LIPBENCH_PLUGIN_API_VERSION; }
