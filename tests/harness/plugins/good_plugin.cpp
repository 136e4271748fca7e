// A test plugin that registers `test-idle`: a planner that finishes at once (after one trace
// event of its own, `test_note`).

#include "harness/plugin_api.h"

namespace {

class FinishAtOnce : public lipbench::Planner {
 public:
  lipbench::StepProposal propose(lipbench::PlannerContext& context,
                                 const lipbench::PlannerView& view) override {
    // An event of the plugin's own: `lipbench plan` prints it in its generic form.
    context.trace.push_back(
        {{"event", "test_note"}, {"step", view.step}, {"why", "finishes at once"}});
    return lipbench::StepProposal::finished();
  }
  void observe(lipbench::PlannerContext&, const std::vector<lipbench::TimelineEntry>&) override {}
};

void register_test_planners(lipbench::PlannerRegistry& registry) {
  registry.add(
      {"test-idle", "test plugin: finishes at once", {{"unused", "1", "a parameter"}}, "Test Idle"},
      [](const lipbench::PlannerParams&) { return std::make_unique<FinishAtOnce>(); });
}

}  // namespace

LIPBENCH_PLANNER_PLUGIN(register_test_planners)
