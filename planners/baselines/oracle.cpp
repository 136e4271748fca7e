#include "planners/baselines/oracle.h"

#include <cstddef>

namespace lipbench {

namespace {

/// Proposes round k of the reference plan as step k. In async mode it waits until every robot
/// is idle before it starts a round (the plan's rounds assume one another's results), so there
/// its step count also counts the waits.
class OraclePlanner : public Planner {
 public:
  StepProposal propose(PlannerContext& context, const PlannerView& view) override {
    if (!context.reference_plan) {
      return StepProposal::failed("planner",
                                  "oracle: this trial has no reference plan (scenarios/"
                                  "min_steps.json holds none for it)");
    }
    const Plan& plan = *context.reference_plan;
    if (next_ >= plan.steps.size()) return StepProposal::finished();
    const std::size_t robots = context.env.arms.size() + context.env.mobiles.size();
    if (view.idle_robots.size() < robots) return StepProposal::act({});
    const auto& round = plan.steps[next_++];
    nlohmann::json skills = nlohmann::json::object();
    for (const auto& [robot, skill] : round) skills[robot] = to_string(skill);
    context.trace.push_back({{"event", "oracle_round"},
                             {"step", view.step},
                             {"round", next_},
                             {"of", plan.steps.size()},
                             {"skills", skills}});
    return StepProposal::act(round);
  }

  void observe(PlannerContext&, const std::vector<TimelineEntry>&) override {}

 private:
  std::size_t next_ = 0;  ///< index of the next round of the reference plan
};

}  // namespace

void register_oracle_planner(PlannerRegistry& registry) {
  registry.add({"oracle",
                "calibration baseline: executes the trial's optimal reference plan (privileged; "
                "success 1 and SPL 1 by construction)",
                {},
                "Oracle"},
               [](const PlannerParams&) { return std::make_unique<OraclePlanner>(); });
}

}  // namespace lipbench
