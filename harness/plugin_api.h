#pragma once
// The binary interface of planner plugins: a shared library that lipbench loads with
// `--plugin PATH.so` exports two C functions, both defined by LIPBENCH_PLANNER_PLUGIN below:
//
//   int lipbench_plugin_api_version(void);
//       the LIPBENCH_PLUGIN_API_VERSION the plugin was compiled with; lipbench refuses a plugin
//       whose version differs from its own before calling anything else;
//   int lipbench_register_planners(lipbench::PlannerRegistry* registry, char* error,
//                                  size_t error_size);
//       the entry point: registers the plugin's planners into the host's registry and returns 0,
//       or writes a NUL-terminated message of at most error_size bytes and returns nonzero.
//
// The registry and the planners are C++ objects shared with the host, so a plugin must be built
// against the installed headers of the same lipbench, with the same compiler and C++ standard
// library (g++ and libstdc++ of Debian bookworm). docs/adding-a-planner.md walks through it.

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <exception>

#include "harness/planner.h"

/// Version of the plugin interface: the planner API of harness/planner.h and what it includes
/// (PlannerContext, PlannerView, StepProposal, Planner, PlannerRegistry, llm::LanguageModel).
/// Raised whenever a change to those declarations breaks plugins built before it.
#define LIPBENCH_PLUGIN_API_VERSION 1

/// Exported with default visibility, whatever -fvisibility the plugin is built with.
#define LIPBENCH_PLUGIN_EXPORT extern "C" __attribute__((visibility("default")))

/// The name of the entry point and of the version function, as looked up by the host.
#define LIPBENCH_PLUGIN_ENTRY_POINT "lipbench_register_planners"
#define LIPBENCH_PLUGIN_VERSION_FUNCTION "lipbench_plugin_api_version"

namespace lipbench {

/// The type of the entry point `lipbench_register_planners`.
using PluginEntryPoint = int (*)(PlannerRegistry* registry, char* error, std::size_t error_size);
/// The type of `lipbench_plugin_api_version`.
using PluginVersionFunction = int (*)();

/// Calls `register_function(*registry)` and turns an exception into the entry point's error
/// return: the message copied into `error` (truncated to error_size - 1 bytes) and 1.
template <typename RegisterFunction>
int call_plugin_registration(RegisterFunction register_function, PlannerRegistry* registry,
                             char* error, std::size_t error_size) {
  auto report = [&](const char* message) {
    if (error && error_size > 0) {
      const std::size_t length = std::min(std::strlen(message), error_size - 1);
      std::memcpy(error, message, length);
      error[length] = '\0';
    }
    return 1;
  };
  if (!registry) return report("no registry given");
  try {
    register_function(*registry);
    return 0;
  } catch (const std::exception& e) {
    return report(e.what());
  } catch (...) {
    return report("exception of unknown type");
  }
}

}  // namespace lipbench

/// Defines the plugin's two exported functions around `register_function`, a function
/// `void(lipbench::PlannerRegistry&)` that adds the plugin's planners (and may throw). Use it
/// once, at namespace scope, in one source file of the plugin.
#define LIPBENCH_PLANNER_PLUGIN(register_function)                                                 \
  LIPBENCH_PLUGIN_EXPORT int lipbench_plugin_api_version() { return LIPBENCH_PLUGIN_API_VERSION; } \
  LIPBENCH_PLUGIN_EXPORT int lipbench_register_planners(lipbench::PlannerRegistry* registry,       \
                                                        char* error, std::size_t error_size) {     \
    return lipbench::call_plugin_registration(register_function, registry, error, error_size);     \
  }
