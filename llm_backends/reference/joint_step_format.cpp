// The reference model's answer in the form "one step's joint allocation": a line "robotX: skill"
// per robot of the scene for the next step of its plan (docs/reference-model.md, "Prompts by
// content"). No built-in planner asks for it; a plugin's prompt that shows the form does.

#include "llm_backends/reference/formats.h"
#include "llm_backends/reference/joint_plan.h"

namespace lipbench::llm::reference {

namespace {

std::string joint_step_answer(const ReferenceContext& context, const std::string& prompt) {
  const std::string scene = context.scene_of(prompt);
  auto world = context.remembered_world(scene);
  if (!world) return "I cannot read the environment.\n";
  const std::string instruction = instruction_of(prompt);
  auto goal = context.goal_for(*world, instruction);
  if (!goal) return goal.error().message + "\n";
  auto plan = context.plan_for(*world, instruction);
  if (!plan) return "I find no plan for '" + instruction + "'\n";
  if (plan->empty()) return "done()\n";
  std::vector<std::string> order;
  for (const auto& r : world->robots) order.push_back(r.name);
  // A draw in [0, 1) is never below a rate of 0: the noiseless model draws nothing.
  const bool ignore_constraints =
      context.noise().constraint_noise > 0 &&
      context.draw(scene + "\n" + instruction, 0x5739ull) < context.noise().constraint_noise;
  auto [rounds, left] = schedule_rounds(*world, *plan, derive_dependencies(*world, *plan),
                                        capabilities_from(*world, ignore_constraints), order);
  if (rounds.empty()) return "No robot can execute the next skill of my plan.\n";
  std::string text;
  for (const auto& robot : order) {
    auto it = rounds.front().find(robot);
    text += robot + ": " + (it == rounds.front().end() ? "stay()" : it->second.text()) + "\n";
  }
  return context.corrupt_names(text, instruction, 0x5739ull);
}

}  // namespace

std::vector<PromptFormat> content_formats() {
  return {
      {"",
       [](const ReferenceContext& c, const std::string& p, int) { return joint_step_answer(c, p); },
       nullptr, AnswerForm::joint_step}};
}

}  // namespace lipbench::llm::reference
