// Tests of the reference model's reading of the discourse around the task
// (llm_backends/reference/instruction_discourse.cpp; docs/reference-model.md, "Seventeenth round:
// discourse around the task"): corrections, "the other way round", sentences of context, title
// lines, time clauses that ask nothing and purposes the places already say. The sentences are
// written for the tests; none is one of the scenario suites'.

#include <gtest/gtest.h>

#include <string>

#include "llm_backends/reference/instruction.h"
#include "tests/llm_backends/instruction_worlds.h"

namespace lipbench::llm::reference {
namespace {

using test_worlds::on_table;
using test_worlds::reading;
using test_worlds::reading_in_areas;
using test_worlds::refused;

/// Environment A's blocks with a red and a blue bowl on the top corners.
TextWorld bowls_world() {
  return test_worlds::environment_a(
      on_table("red block", "left side") + on_table("blue block", "right side") +
      on_table("yellow block", "top side") + on_table("green block", "bottom side") +
      on_table("red bowl", "top left corner") + on_table("blue bowl", "top right corner"));
}

TEST(InstructionDiscourse, ACorrectionReplacesThePlaceBeforeIt) {
  EXPECT_EQ(reading("Move the green block to the bottom side - sorry, I mean the left side."),
            "green block -> left side\n");
  EXPECT_EQ(reading("Set the yellow block on the middle, actually make that the top left corner, "
                    "then put the blue block on it."),
            "yellow block -> top left corner\nblue block -> yellow block\n");
  // The corrected spot keeps the area it was of ("of it", or none said).
  EXPECT_EQ(reading_in_areas("Put the red block on the middle of the kitchen counter, no wait, "
                             "the top side of it."),
            "red block -> kitchen counter, top side\n");
  EXPECT_EQ(reading_in_areas("Place the yellow block on the left side of the kitchen counter - "
                             "oops, the bottom right corner - and the green block on the red one."),
            "yellow block -> kitchen counter, bottom right corner\ngreen block -> red block\n");
}

TEST(InstructionDiscourse, ACorrectionReplacesTheObjectBeforeIt) {
  EXPECT_EQ(reading("Put the blue block - oops, the red one - on the right side."),
            "red block -> right side\n");
  EXPECT_EQ(reading("Move the green block, sorry, I mean the yellow block, to the middle."),
            "yellow block -> middle\n");
  // The place an object leaves is corrected as well ("from S - sorry, from T -").
  EXPECT_EQ(reading("Move the red block from the middle - sorry, from the left side - to the top "
                    "side."),
            "red block -> top side\n");
  EXPECT_EQ(reading("Slide the yellow block from the bottom side, no, from the top side, to the "
                    "middle."),
            "yellow block -> middle\n");
}

TEST(InstructionDiscourse, ACorrectionThatCannotBeToldIsNotUnderstood) {
  // A correction of where an object comes from after its destination: no place of the goal to
  // correct (was the destination replaced, silently).
  EXPECT_TRUE(
      refused("Move the red block from the right side to the middle - sorry, from the left "
              "side."));
  EXPECT_TRUE(
      refused("Put the blue block from the right side onto the middle, oops, from the top "
              "side."));
  // What is corrected is not said just before, or the correction is not of its kind.
  EXPECT_TRUE(refused("Stack the blue block on the red one - sorry, I mean the other way."));
  EXPECT_TRUE(refused("Put the red block on the middle, i mean the one near the window."));
  EXPECT_TRUE(refused("Move the green block to the top side, sorry, the blue block."));
  // "actually," before a clause of its own: what it corrects is not said (was the blue block on
  // the yellow one, silently).
  EXPECT_TRUE(
      refused("Put the yellow block on the left side, actually, the blue block on the left "
              "side."));
  EXPECT_TRUE(refused("Set the green block on the middle, actually, put the red one there."));
}

TEST(InstructionDiscourse, TheOtherWayRoundSwapsTheTwoPlacesBefore) {
  EXPECT_EQ(reading("Put the green block on the top side and the yellow block on the bottom side "
                    "- no wait, the other way round."),
            "green block -> bottom side\nyellow block -> top side\n");
  EXPECT_EQ(reading("Move the blue bowl to the left side and the red bowl to the right side, "
                    "sorry, the other way around: blue bowl right, red bowl left.",
                    bowls_world()),
            "blue bowl -> right side\nred bowl -> left side\n");
  // A restatement that does not agree with the swap, or a clause of one place: not understood.
  EXPECT_TRUE(
      refused("Move the blue bowl to the left side and the red bowl to the right side, "
              "sorry, the other way around: blue bowl left, red bowl right.",
              bowls_world()));
  EXPECT_TRUE(refused("Put the red block on the middle - no wait, the other way round."));
}

TEST(InstructionDiscourse, SentencesOfContextAskNothing) {
  EXPECT_EQ(reading("Our lab was repainted last week and nobody has tidied up since. Put the red "
                    "block on the middle."),
            "red block -> middle\n");
  EXPECT_EQ(reading("Quick background: we are filming this session for a talk. Stack the blue "
                    "block on the green one."),
            "blue block -> green block\n");
  EXPECT_EQ(reading("Move the yellow block to the top left corner. Somebody spilled coffee on "
                    "the table earlier, which was annoying."),
            "yellow block -> top left corner\n");
  // Context alone asks for nothing and is not understood; an order that names nothing is not
  // context ("undo what we did earlier" is not dropped).
  EXPECT_TRUE(refused("We had a long day yesterday."));
  EXPECT_TRUE(refused("Put the red block on the middle. Then undo what we did earlier."));
}

TEST(InstructionDiscourse, RemarksThatNameNothingAskNothing) {
  // A remark with no word of the world, of an action or of an operator, before or after an
  // order, is dropped like context.
  EXPECT_EQ(reading("This is for the demo video. Put the green block on the top side."),
            "green block -> top side\n");
  EXPECT_EQ(reading("Move the blue block to the bottom left corner. Much appreciated, cheers!"),
            "blue block -> bottom left corner\n");
  EXPECT_EQ(reading_in_areas("Hope the weather is nice for you today! The red block goes on the "
                             "middle of the kitchen counter."),
            "red block -> kitchen counter, middle\n");
  // A remark alone asks for nothing; a sentence with an operator, a place or an action word is
  // no remark, even where it names no object ("safety first", "hold on", "start with the
  // table").
  EXPECT_TRUE(refused("Good morning, everybody."));
  EXPECT_TRUE(refused("Safety first. Put the red block on the middle."));
  EXPECT_TRUE(refused("Put the red block on the middle. Hold on a moment."));
  EXPECT_TRUE(refused("Start with the table. Put the red block on the middle."));
  EXPECT_TRUE(refused("Put the red block on the middle. Not yet though."));
}

TEST(InstructionDiscourse, ATitleLineBeforeTheGoalLine) {
  EXPECT_EQ(reading("Task: tidy corner\nGoal state: the blue block on the bottom left corner; "
                    "the red block on the middle."),
            "blue block -> bottom left corner\nred block -> middle\n");
  EXPECT_EQ(reading("Exercise 3: pair on the left\nTarget: the green block on the left side, the "
                    "yellow block on top of it."),
            "green block -> left side\nyellow block -> green block\n");
}

TEST(InstructionDiscourse, TimeClausesThatAskNothing) {
  EXPECT_EQ(reading("Before you start anything, put the yellow block on the bottom right "
                    "corner."),
            "yellow block -> bottom right corner\n");
  EXPECT_EQ(reading("Before any block is put in the blue bowl, move that bowl to the bottom "
                    "side. Then drop the green block into it.",
                    bowls_world()),
            "blue bowl -> bottom side\ngreen block -> blue bowl\n");
  EXPECT_EQ(reading("Put the green block on the left side and the red block on the right side; "
                    "once both are in place, stack the blue block on the green one."),
            "green block -> left side\nred block -> right side\nblue block -> green block\n");
  EXPECT_EQ(reading("Move the yellow block to the top side and the blue block to the middle. "
                    "When they are down, put the red block on the yellow one."),
            "yellow block -> top side\nblue block -> middle\nred block -> yellow block\n");
}

TEST(InstructionDiscourse, APurposeThePlacesAlreadySay) {
  // A later "there" may be the freed spot or the place just said: not understood (was the place
  // just said, silently).
  EXPECT_TRUE(
      refused("Move the red block to the middle so the right side is clear, and put the "
              "blue block there."));
  EXPECT_TRUE(
      refused("Shift the yellow block to the bottom side so that the top side is free, "
              "then set the green block there."));
  EXPECT_EQ(reading("Move the red block to the bottom side, so that the top right corner is "
                    "free."),
            "red block -> bottom side\n");
  EXPECT_EQ(reading("Put the yellow block on the top left corner so that the middle is clear, "
                    "then put the blue block on that freed-up spot."),
            "yellow block -> top left corner\nblue block -> middle\n");
  // No place said for the block: the purpose is its only place, not read.
  EXPECT_TRUE(refused("Move the red block so that the middle is free."));
}

}  // namespace
}  // namespace lipbench::llm::reference
