// Tests of the reference model's free-text answers in RoCo's dialogue (turns, EXECUTE blocks,
// the task as first read) and SMART-LLM's single-shot decomposition and allocation.

#include "tests/llm_backends/reference_model_prompts.h"

namespace lipbench::llm {
namespace {

// --- RoCo-style dialogue ------------------------------------------------------------------------

TEST_F(ReferenceModelTest, RocoFirstSpeakerIntroducesItselfAndProposes) {
  const std::string view = env_a(blocks_on_sides(), "red, blue, yellow");
  auto out =
      model->generate(roco_turn("robot1", view, "Put the red block on the middle.", "", false));
  ASSERT_TRUE(out.ok());
  const std::string& text = out->texts.at(0);
  EXPECT_EQ(text.rfind("I am robot1, a robot arm at the living room table; I can grasp only red, "
                       "blue, yellow objects.",
                       0),
            0u)
      << text;
  EXPECT_NE(text.find("pick_and_place(red block, middle)"), std::string::npos) << text;
  EXPECT_EQ(text.find("EXECUTE"), std::string::npos) << text;
}

TEST_F(ReferenceModelTest, RocoLastSpeakerExecutesWithinTheConstraints) {
  // C-style constraint: robot1 may not grasp green, so the green block goes to robot2.
  const std::string view = env_a(blocks_on_sides(), "red, blue, yellow", "red, green");
  const std::string dialogue =
      "[robot1]:\nI am robot1, a robot arm at the living room table; I can grasp only red, blue, "
      "yellow objects.\n";
  auto out = model->generate(
      roco_turn("robot2", view, "Put the green block on the middle.", dialogue, true));
  ASSERT_TRUE(out.ok());
  const std::string& text = out->texts.at(0);
  const auto at = text.find("\nEXECUTE\n");
  ASSERT_NE(at, std::string::npos) << text;
  EXPECT_EQ(text.substr(at),
            "\nEXECUTE\nNAME robot1 ACTION stay()\nNAME robot2 ACTION pick_and_place(green block, "
            "middle)\n");
}

TEST_F(ReferenceModelTest, RocoSaysDoneWhenTheInstructionHoldsAlready) {
  const std::string view =
      env_a(object("red block", "on living room table, middle", "robot1, robot2"));
  auto out =
      model->generate(roco_turn("robot1", view, "Put the red block on the middle.", "", false));
  ASSERT_TRUE(out.ok());
  EXPECT_NE(out->texts.at(0).find("\nDONE"), std::string::npos) << out->texts.at(0);
}

TEST_F(ReferenceModelTest, RocoDialogueCarriesTheTaskAsFirstRead) {
  // "Swap" read in the first round's world; a later round, after the blue block moved away,
  // keeps that reading from the dialogue instead of swapping again in the new world.
  const std::string swap = "Swap the red block and the blue block.";
  auto first = model->generate(roco_turn("robot1", env_a(blocks_on_sides()), swap, "", false));
  ASSERT_TRUE(first.ok());
  const std::string stated =
      "Our task, as I read it: put the red block on the right side; put the blue block on the left "
      "side.";
  EXPECT_NE(first->texts.at(0).find("\n" + stated), std::string::npos) << first->texts.at(0);
  const std::string moved =
      env_a(object("red block", "on living room table, left side", "robot1, robot2") +
            object("blue block", "on living room table, top left corner", "robot1, robot2"));
  auto later = model->generate(
      roco_turn("robot1", moved, swap, "[robot2]:\nI am robot2.\n" + stated + "\n", false));
  ASSERT_TRUE(later.ok());
  EXPECT_NE(later->texts.at(0).find("pick_and_place(red block, right side)"), std::string::npos)
      << later->texts.at(0);
}

TEST_F(ReferenceModelTest, RocoTransportsAnObjectByTheMobileRobotCarryingIt) {
  // Environment C with each mobile robot carrying the block the other's area needs: mobile1 (at
  // the living room table) carries the blue block bound for the kitchen counter, mobile2 the red
  // block bound for the table. Only the carrier can transport a block it carries.
  std::string view = env_c();
  auto replace = [&](const std::string& from, const std::string& to) {
    const auto at = view.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    view.replace(at, from.size(), to);
  };
  replace("living room table, carries up to 2 objects, carrying nothing",
          "living room table, carries up to 2 objects, carrying blue block");
  replace("kitchen counter, carries up to 2 objects, carrying nothing",
          "kitchen counter, carries up to 2 objects, carrying red block");
  replace(object("red block", "on living room table, left side", "robot1, robot2"),
          "- red block: on mobile2. No arm can reach it; a mobile robot must bring it.\n"
          "- blue block: on mobile1. No arm can reach it; a mobile robot must bring it.\n");
  GenerateRequest request =
      roco_turn("mobile2", view,
                "Put the red block on the middle of the living room table and the blue block on "
                "the middle of the kitchen counter.",
                "", true);
  std::string& system = request.messages.at(0).content;
  const std::string order = "You speak in the order robot1, robot2.";
  system.replace(system.find(order), order.size(),
                 "You speak in the order robot1, robot2, robot3, mobile1, mobile2.");
  auto out = model->generate(request);
  ASSERT_TRUE(out.ok());
  const std::string& text = out->texts.at(0);
  EXPECT_NE(text.find("NAME mobile1 ACTION transport(blue block, kitchen counter)"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("NAME mobile2 ACTION transport(red block, living room table)"),
            std::string::npos)
      << text;
}

TEST_F(ReferenceModelTest, RocoTakesApartARoundTheFeedbackSaysPlacesTwiceOnOneSpot) {
  // robot1 (living room table) and robot3 (kitchen counter) would both place on a "middle"; the
  // feedback of the last attempt says that cannot run in one round: robot3 waits.
  std::string view = env_c();
  const std::string green = object("green block", "on kitchen counter, middle", "robot3");
  view.replace(view.find(green), green.size(),
               object("green block", "on kitchen counter, top left corner", "robot3"));
  const std::string instruction =
      "Put the red block on the middle of the living room table and the green block on the middle "
      "of the kitchen counter.";
  auto request_with = [&](const std::string& feedback) {
    GenerateRequest request = roco_turn("robot3", view, instruction, "", true);
    std::string& system = request.messages.at(0).content;
    const std::string order = "You speak in the order robot1, robot2.";
    system.replace(system.find(order), order.size(),
                   "You speak in the order robot1, robot2, robot3, mobile1, mobile2.");
    system += feedback;
    return request;
  };
  auto first = model->generate(request_with(""));
  ASSERT_TRUE(first.ok());
  EXPECT_NE(first->texts.at(0).find("NAME robot3 ACTION pick_and_place(green block, middle)"),
            std::string::npos)
      << first->texts.at(0);
  auto after = model->generate(request_with(
      "[Environment Feedback]\nrobot3 and robot1 both place on middle in the same round\n"));
  ASSERT_TRUE(after.ok());
  const std::string& text = after->texts.at(0);
  EXPECT_NE(text.find("NAME robot1 ACTION pick_and_place(red block, middle)"), std::string::npos)
      << text;
  EXPECT_NE(text.find("NAME robot3 ACTION stay()"), std::string::npos) << text;
}

// robot2's last turn of a RoCo dialogue in Environment A with the blocks on the sides, with
// `feedback` (environment feedback, or nothing) at the end of its prompt.
std::string last_turn_in_a(LanguageModel& model, const std::string& instruction,
                           const std::string& feedback) {
  GenerateRequest request = roco_turn("robot2", env_a(blocks_on_sides()), instruction, "", true);
  request.messages.at(0).content += feedback;
  auto out = model.generate(request);
  EXPECT_TRUE(out.ok());
  return out ? out->texts.at(0) : std::string();
}

TEST_F(ReferenceModelTest, RocoBelievesTheFeedbackOnWhereAnObjectStandsOverItsView) {
  // The view has the middle free; the feedback says the red block stands there. The speaker
  // believes the environment: it clears the middle before the blue block can go there.
  const std::string instruction = "Put the blue block on the middle.";
  auto turn = [&](const std::string& feedback) {
    return last_turn_in_a(*model, instruction, feedback);
  };
  const std::string plain = turn("");
  EXPECT_NE(plain.find("ACTION pick_and_place(blue block, middle)"), std::string::npos) << plain;
  const std::string told =
      turn(occupied_feedback("pick_and_place(blue block, middle)",
                             "robot1: target spot 'middle' is occupied by red block"));
  EXPECT_EQ(told.find("pick_and_place(blue block, middle)"), std::string::npos) << told;
  EXPECT_NE(told.find("ACTION pick_and_place(red block, "), std::string::npos) << told;
  // A line about an object, a robot or a spot the speaker does not know tells it nothing.
  for (const std::string reason : {"robot1: target spot 'middle' is occupied by purple block",
                                   "robot9: target spot 'middle' is occupied by red block",
                                   "robot1: target spot 'attic' is occupied by red block",
                                   "robot1: target spot 'middle' is occupied by "}) {
    EXPECT_EQ(turn(occupied_feedback("pick_and_place(blue block, middle)", reason)), plain)
        << reason;
  }
}

TEST_F(ReferenceModelTest, RocoGivesNoStepOnWhatTheFeedbackSaysARobotCannotReach) {
  // robot1, first in the order, is given the placement until the feedback says the blue block
  // is out of its reach; then robot2 does it.
  const std::string instruction = "Put the red block on the blue block.";
  auto turn = [&](const std::string& feedback) {
    return last_turn_in_a(*model, instruction, feedback);
  };
  const std::string plain = turn("");
  EXPECT_NE(plain.find("NAME robot1 ACTION pick_and_place(red block, blue block)"),
            std::string::npos)
      << plain;
  for (const std::string reason : {"robot1: target blue block is not reachable by robot1",
                                   "robot1: red block is not reachable by robot1"}) {
    const std::string told =
        turn(occupied_feedback("pick_and_place(red block, blue block)", reason));
    EXPECT_NE(told.find("NAME robot2 ACTION pick_and_place(red block, blue block)"),
              std::string::npos)
        << reason << ":\n"
        << told;
  }
}

TEST_F(ReferenceModelTest, RocoPlacesNothingOnABlockTheFeedbackSaysIsInABowl) {
  // The task as stated in the dialogue stacks the blue block on the red block, which lies in the
  // green bowl. Told that a block in a bowl cannot be stacked on, the speaker gives nobody that
  // step again.
  const std::string view =
      env_a(object("green bowl", "on living room table, middle", "robot1, robot2") +
            object("red block", "in green bowl", "robot1, robot2") +
            object("blue block", "on living room table, right side", "robot1, robot2"));
  const std::string stated =
      "[robot1]:\nI am robot1, a robot arm at the living room table; I can grasp objects of any "
      "colour. I do not see how we can make progress in this round.\nOur task, as I read it: put "
      "the blue block on the red block.\n";
  GenerateRequest turn =
      roco_turn("robot2", view, "Put the blue block in the green bowl.", stated, true);
  const std::string stack = "pick_and_place(blue block, red block)";
  const std::string before = generate(*model, turn);
  EXPECT_NE(before.find("ACTION " + stack), std::string::npos) << before;
  add_feedback_before_chat(turn, occupied_feedback(stack,
                                                   "robot2: target red block is in a bowl and "
                                                   "cannot be stacked on"));
  const std::string after = generate(*model, turn);
  EXPECT_EQ(after.find(stack), std::string::npos) << after;
}

TEST_F(ReferenceModelTest, RocoToldThatNobodyActedReadsTheInstructionAgainWhenItsTaskLeadsNowhere) {
  // Both arms grasp only red objects. The task as stated in the dialogue (a misreading) moves the
  // blue block, which nobody may grasp: the speaker sees no round and the team stays. Told that
  // the team cannot all stay, it reads the instruction again, as written.
  const std::string stated =
      "[robot1]:\nI am robot1, a robot arm at the living room table; I can grasp only red "
      "objects. I do not see how we can make progress in this round.\nOur task, as I read it: "
      "put the blue block on the middle.\n";
  GenerateRequest turn = roco_turn("robot2", env_a(blocks_on_sides(), "red", "red"),
                                   "Put the red block on the middle.", stated, true);
  const std::string placed = "ACTION pick_and_place(red block, middle)";
  const std::string before = generate(*model, turn);
  EXPECT_NE(before.find("I do not see how we can make progress"), std::string::npos) << before;
  EXPECT_EQ(before.find(placed), std::string::npos) << before;
  add_feedback_before_chat(turn, all_stayed_feedback({"robot1", "robot2"}));
  const std::string after = generate(*model, turn);
  EXPECT_NE(after.find(placed), std::string::npos) << after;
  // It states the task as read again, for the later speakers to take up.
  EXPECT_NE(after.find("\nOur task, as I read it: put the red block on the middle."),
            std::string::npos)
      << after;
}

TEST_F(ReferenceModelTest, RocoTakesUpTheLatestStatementOfTheTask) {
  // In the round's earlier dialogue robot1 stated a misreading, then robot2 (told that the team
  // cannot all stay) the task read again: in the re-plan, robot1 takes up the second statement.
  const std::string earlier =
      "[Previous Chat]\n[robot1]:\nI am robot1, a robot arm at the living room table; I can grasp "
      "only red objects. I do not see how we can make progress in this round.\nOur task, as I "
      "read it: put the blue block on the middle.\n[robot2]:\nI am robot2, a robot arm at the "
      "living room table; I can grasp only red objects. I propose for this round: robot1 does "
      "pick_and_place(red block, middle); robot2 stays.\nOur task, as I read it: put the red "
      "block on the middle.\n";
  GenerateRequest turn = roco_turn("robot1", env_a(blocks_on_sides(), "red", "red"),
                                   "Put the red block on the middle.", "", false);
  turn.messages.at(0).content += earlier;
  const std::string reply = generate(*model, turn);
  EXPECT_NE(reply.find("I propose for this round: robot1 does pick_and_place(red block, middle)"),
            std::string::npos)
      << reply;
}

// --- SMART-LLM-style single shot --------------------------------------------------------------

TEST_F(ReferenceModelTest, SmartLlmDecompositionGroupsDependentSkills) {
  const std::string text =
      generate(*model, smart_prompt("### SMART-LLM task decomposition", env_a(blocks_on_sides()),
                                    "Stack the green block on the yellow block, and put the red "
                                    "block on the top left corner.",
                                    ""));
  EXPECT_EQ(text,
            "# SubTask 1: Stack the green block on the yellow block.\n"
            "Skills: pick_and_place(green block, yellow block)\n"
            "# SubTask 2: Put the red block on the top left corner.\n"
            "Skills: pick_and_place(red block, top left corner)\n");
  const std::string stack = generate(
      *model, smart_prompt("### SMART-LLM task decomposition", env_a(blocks_on_sides()),
                           "Stack the blocks in the order of red, yellow on the middle.", ""));
  EXPECT_EQ(stack,
            "# SubTask 1: Put the red block on the middle, then stack the yellow block on the red "
            "block.\n"
            "Skills: pick_and_place(red block, middle); pick_and_place(yellow block, red block)\n");
}

TEST_F(ReferenceModelTest, SmartLlmAllocationRespectsConstraintsAndDependencies) {
  const std::string obs = env_a(blocks_on_sides(), "red, blue, yellow", "red, green");
  const std::string text = generate(
      *model,
      smart_prompt("### SMART-LLM task allocation", obs, "Stack the green block on the red block.",
                   "Decomposition:\n# SubTask 1: Stack the green block on the red block.\n"
                   "Skills: pick_and_place(green block, red block)\nCoalition:\n"
                   "- pick_and_place(green block, red block): robot2\nPlan:"));
  EXPECT_EQ(text,
            "# 1 skill in 1 step.\nplan:\n  parallel:\n    robot2: pick_and_place(green block, red "
            "block)\nend\n");
  const std::string two = generate(
      *model,
      smart_prompt(
          "### SMART-LLM task allocation", obs, "Stack the yellow block on the red block.",
          "Decomposition:\n# SubTask 1: Put the red block on the middle, then stack the yellow "
          "block on the red block.\nSkills: pick_and_place(red block, middle); "
          "pick_and_place(yellow block, red block)\nCoalition:\nPlan:"));
  // The stack's levels run in consecutive steps; yellow only by robot1.
  EXPECT_EQ(
      two,
      "# 2 skills in 2 steps.\nplan:\n  parallel:\n    robot1: pick_and_place(red block, middle)\n"
      "  parallel:\n    robot1: pick_and_place(yellow block, red block)\nend\n");
}

}  // namespace
}  // namespace lipbench::llm
