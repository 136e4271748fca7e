// A test plugin that registers one planner and then throws: the host must add none of them.

#include <stdexcept>

#include "harness/plugin_api.h"

namespace {

void register_then_throw(lipbench::PlannerRegistry& registry) {
  registry.add({"test-partial", "never visible", {}, "Never Visible"},
               [](const lipbench::PlannerParams&) { return std::unique_ptr<lipbench::Planner>(); });
  throw std::runtime_error("test plugin refuses to register");
}

}  // namespace

LIPBENCH_PLANNER_PLUGIN(register_then_throw)
