// Tests of how the reference model finds the parts of a prompt (llm_backends/reference/
// prompt_reading.h): the instruction line by its label, and the scene, also through the
// context's memo of remembered worlds.

#include "llm_backends/reference/prompt_reading.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "llm_backends/reference/formats.h"

namespace lipbench::llm::reference {
namespace {

const std::string kScene =
    "Environment A.\nAreas:\n- living room table (in the living room). Spots: top left corner, "
    "middle.\nRobots:\n- robot1: robot arm at the living room table, base at (-0.35, -0.55) m, "
    "reach 1.10 m. It can grasp objects of any colour.\nObjects:\n- red block: on living room "
    "table, middle. Reachable by robot1; graspable by robot1.\n";

TEST(PromptReading, TheInstructionIsTheLastLabelledLineWhateverItsDecorationAndOtherColons) {
  const std::vector<std::pair<std::string, std::string>> cases{
      {"Task: stack the blocks\nrobot1: pick_and_place(red block, middle)\nNote: later\n",
       "stack the blocks"},
      {"**Task**: put the red block on the middle\n", "put the red block on the middle"},
      {"## Goal:   swap them  \n", "swap them"},
      {"- Instruction : move it\n", "move it"},
      {"What the user wants -> Request: \"sort the blocks\"\n", "sort the blocks"},
      {"YOUR INSTRUCTION:\n\nclear the table\n", "clear the table"},
      {"Your new task_: go\n", "go"},
      {"Instructions\t*: first\nInstruction: second\nExample: third\n", "second"},
      {"Multitask: no\nSubtask: no either\nSummary: nothing\n", ""},
      {"Ordering: nothing\nTasks: nothing\n", ""},
  };
  for (const auto& [prompt, instruction] : cases) {
    EXPECT_EQ(instruction_of(prompt), instruction) << prompt;
  }
}

TEST(PromptReading, TheContextReadsAPromptsSceneAsPromptReadingDoes) {
  const ReferenceNoise noiseless;
  const InstructionWords words;
  const ReferenceContext context(noiseless, words);
  const std::vector<std::string> prompts{
      "[Scene]\nEnvironment:\n" + kScene + "[Next]\nInstruction: go\n",
      "Environment:\nnot a scene\n[Next]\n" + kScene + "Instruction: go\n",
      "Environment:\nnot a scene\n[Next]\nInstruction: go\n",
      "Instruction: go\n",
  };
  for (int pass = 0; pass < 2; ++pass) {  // the second pass reads through the memo
    for (const auto& prompt : prompts) EXPECT_EQ(context.scene_of(prompt), scene_of(prompt));
  }
  EXPECT_EQ(scene_of(prompts[0]), kScene);
  EXPECT_EQ(scene_of(prompts[1]), kScene);
  EXPECT_EQ(scene_of(prompts[2]), "");
}

}  // namespace
}  // namespace lipbench::llm::reference
