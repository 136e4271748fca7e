// An example planner plugin: `stepwise`, a closed-loop baseline. Before every step it shows the
// language model the current world and the instruction, scores every skill of the skill set as
// the next one, and gives the most likely skill to the first idle robot that can execute it: one
// skill per step, one robot at a time, until the model answers done().
//
// Build it against an installed lipbench and run it with `lipbench run --plugin`
// (docs/adding-a-planner.md walks through every step).

#include <string>
#include <vector>

#include "harness/planner.h"
#include "harness/plugin_api.h"
#include "harness/rules.h"

namespace {

using namespace lipbench;

class StepwisePlanner : public Planner {
 public:
  StepProposal propose(PlannerContext& context, const PlannerView& view) override {
    // The prompt follows LiP-LLM's skill-list format, which the offline reference model answers;
    // with an OpenAI-compatible backend any prompt text works.
    const std::string prompt =
        "### LiP-LLM skill list generation\n"
        "You plan for a team of robots. Write the next skill that accomplishes the instruction, "
        "chosen from the predefined skill set; write done() when nothing is left to do.\n"
        "Environment:\n" +
        view.observation + "\n[Task]\nInstruction: " + context.instruction + "\nSkill list:\n1. ";
    std::vector<std::string> candidates;
    for (const Skill& skill : context.skill_set) candidates.push_back(to_string(skill));
    auto scores = context.model.score({prompt, candidates});
    if (!scores) return StepProposal::failed("llm", "scoring failed: " + scores.error().message);

    std::size_t best = 0;
    for (std::size_t i = 1; i < candidates.size(); ++i) {
      if (scores->logprobs[i] > scores->logprobs[best]) best = i;
    }
    const Skill& skill = context.skill_set[best];
    context.trace.push_back(
        {{"event", "stepwise"}, {"step", view.step}, {"skill", candidates[best]}});
    if (skill.kind == SkillKind::done) return StepProposal::finished();

    for (const std::string& robot : view.idle_robots) {
      if (check_skill_preconditions(context.env, view.state, robot, skill)) {
        return StepProposal::act({{robot, skill}});
      }
    }
    return StepProposal::failed("planner", "no idle robot can execute " + candidates[best]);
  }

  void observe(PlannerContext&, const std::vector<TimelineEntry>&) override {}
};

void register_stepwise(PlannerRegistry& registry) {
  registry.add({"stepwise",
                "example plugin: the LLM's next skill, one robot per step",
                {},
                "Stepwise (example)"},
               [](const PlannerParams&) { return std::make_unique<StepwisePlanner>(); });
}

}  // namespace

LIPBENCH_PLANNER_PLUGIN(register_stepwise)
