// Tests of the reference model on prompts of other wording and headings than the built-in
// planners' (docs/reference-model.md, "Prompts by content"): every answer form found by content.

#include "tests/llm_backends/reference_model_prompts.h"

namespace lipbench::llm {
namespace {

// --- Prompts by content: other wording, no built-in heading --------------------------------------

/// A prompt of a planner with its own wording and headings around the observation.
std::string own_wording(const std::string& observation, const std::string& form_example,
                        const std::string& instruction, const std::string& tail) {
  return "## Household robots\nYou coordinate the robots below.\n\n# What the robots see\n" +
         observation + "\n# How to answer\n" + form_example + "\n# Your job\nTask: " + instruction +
         "\n" + tail;
}

TEST_F(ReferenceModelTest, AScoredPromptOfOtherWordingGetsTheNextSkill) {
  const std::string prompt =
      own_wording(env_a(blocks_on_sides()),
                  "Answer with one skill, for example pick_and_place(red block, middle).",
                  "Put the green block on the top left corner and the red block on it.",
                  "Steps so far:\n1. pick_and_place(green block, top left corner)\n2. ");
  const std::vector<std::string> candidates{"pick_and_place(red block, green block)",
                                            "pick_and_place(red block, middle)", "done()"};
  auto scored = model->score({prompt, candidates});
  ASSERT_TRUE(scored.ok());
  EXPECT_GT(scored->logprobs[0], scored->logprobs[1]);
  EXPECT_GT(scored->logprobs[0], scored->logprobs[2]);
}

TEST_F(ReferenceModelTest, AGeneratedNumberedListOfOtherWordingIsTheWholePlan) {
  const std::string prompt =
      own_wording(env_a(blocks_on_sides()),
                  "Write the skills as a numbered list, for example\n1. "
                  "pick_and_place(red block, middle)\n2. done()",
                  "Stack the blue block on the red block in the middle.", "Plan:\n1. ");
  EXPECT_EQ(generate(*model, prompt),
            "pick_and_place(red block, middle)\n2. pick_and_place(blue block, red block)\n3. "
            "done()\n");
}

TEST_F(ReferenceModelTest, DependencyEdgesJointStepsAndPlansForPromptsOfOtherWording) {
  const std::string obs = env_a(blocks_on_sides());
  const std::string edges = generate(
      *model, own_wording(obs, "List edges such as\n1 -> 2\none per line.",
                          "Stack the blue block on the red block in the middle.",
                          "Skills:\n1. pick_and_place(red block, middle)\n2. pick_and_place(blue "
                          "block, red block)\n"));
  EXPECT_NE(edges.find("\n1 -> 2\n"), std::string::npos) << edges;
  const std::string step =
      generate(*model, own_wording(obs, "One line per robot, e.g.\nrobot1: stay()\nrobot2: stay()",
                                   "Put the red block on the middle.", ""));
  EXPECT_EQ(step, "robot1: pick_and_place(red block, middle)\nrobot2: stay()\n");
  const std::string plan =
      generate(*model, own_wording(obs, "Write\nplan:\n  parallel:\n    robot1: stay()\nend",
                                   "Put the red block on the middle.", ""));
  EXPECT_NE(plan.find("plan:\n  parallel:\n    robot1: pick_and_place(red block, middle)\nend"),
            std::string::npos)
      << plan;
  const std::string turn =
      generate(*model, own_wording(obs, "Finish with\nEXECUTE\nNAME robot1 ACTION stay()",
                                   "Put the red block on the middle.", ""));
  EXPECT_NE(turn.find("EXECUTE\nNAME robot1 ACTION pick_and_place(red block, middle)\nNAME "
                      "robot2 ACTION stay()"),
            std::string::npos)
      << turn;
}

TEST_F(ReferenceModelTest, AnUnreadInstructionInAPromptOfOtherWordingIsSaid) {
  const std::string step = generate(
      *model, own_wording(env_a(blocks_on_sides()), "One line per robot, e.g.\nrobot1: stay()",
                          "Put the purple block on the middle.", ""));
  EXPECT_EQ(step, "I do not understand 'purple block'\n");
}

}  // namespace
}  // namespace lipbench::llm
