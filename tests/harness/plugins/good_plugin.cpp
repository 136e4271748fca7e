// A test plugin that registers `test-idle`: a planner that finishes at once.

#include "harness/plugin_api.h"

namespace {

class FinishAtOnce : public lipbench::Planner {
 public:
  lipbench::StepProposal propose(lipbench::PlannerContext&, const lipbench::PlannerView&) override {
    return lipbench::StepProposal::finished();
  }
  void observe(lipbench::PlannerContext&, const std::vector<lipbench::TimelineEntry>&) override {}
};

void register_test_planners(lipbench::PlannerRegistry& registry) {
  registry.add({"test-idle", "test plugin: finishes at once", {{"unused", "1", "a parameter"}}},
               [](const lipbench::PlannerParams&) { return std::make_unique<FinishAtOnce>(); });
}

}  // namespace

LIPBENCH_PLANNER_PLUGIN(register_test_planners)
