// Tests of the reference model's reading of instructions (llm_backends/reference/instruction.h):
// ordinary task instructions of the kinds a lab colleague writes (eighteenth round, read20d):
// several blocks put on one block, the order of a stack said after it, colour classes with their
// count, and a block placed beside a stacked group. Each is read right or refused with a clear
// error. The sentences are written for the tests; none is one of the scenario suites'.

#include <gtest/gtest.h>

#include <string>

#include "llm_backends/reference/instruction.h"
#include "tests/llm_backends/instruction_worlds.h"

namespace lipbench::llm::reference {
namespace {

using test_worlds::environment_a;
using test_worlds::on_table;
using test_worlds::reading;
using test_worlds::refused;

/// Environment A with the four blocks (as table_world) and the green bowl on the middle.
TextWorld with_a_bowl() {
  return environment_a(on_table("red block", "left side") + on_table("blue block", "right side") +
                       on_table("yellow block", "top side") +
                       on_table("green block", "bottom side") + on_table("green bowl", "middle"));
}

TEST(InstructionEveryday, SeveralBlocksDirectlyOnOneBlockAreRefused) {
  // A block holds one block: which of two goes on top is not said (was a goal no state
  // satisfies, silently).
  EXPECT_TRUE(refused("Put the yellow and green blocks on the red block."));
  EXPECT_TRUE(refused("Place the blue block and the red block on top of the green block."));
  EXPECT_TRUE(
      refused("Set the green block on the left side and put the other three blocks on it."));
  // A bowl holds several.
  EXPECT_EQ(reading("Put the yellow and red blocks in the bowl.", with_a_bowl()),
            "yellow block -> green bowl\nred block -> green bowl\n");
}

TEST(InstructionEveryday, SeveralBlocksPutOnOneWithTheirLevelsAfterAColon) {
  // "put <blocks> on <block>: <levels>": stacked on it in that order (was not understood).
  EXPECT_EQ(reading("Set the green block on the left side and put the other three blocks on it: "
                    "blue, then yellow, then red."),
            "green block -> left side\nblue block -> green block\nyellow block -> blue block\n"
            "red block -> yellow block\n");
  EXPECT_EQ(reading("Put the yellow and blue blocks on the red one: blue first, then yellow."),
            "blue block -> red block\nyellow block -> blue block\n");
  EXPECT_EQ(reading("Move the red block to the top side. Place the remaining blocks on top of it: "
                    "first green, then blue, then yellow."),
            "red block -> top side\ngreen block -> red block\nblue block -> green block\n"
            "yellow block -> blue block\n");
}

TEST(InstructionEveryday, ADirectionHeadingTheLevelsAfterAStacksSentence) {
  // "Stack ... . From the bottom up: A, B, C, D.": that stack's order (was not understood).
  EXPECT_EQ(reading("Pile the four blocks on the bottom side. Bottom to top: yellow, red, green, "
                    "blue."),
            "yellow block -> bottom side\nred block -> yellow block\ngreen block -> red block\n"
            "blue block -> green block\n");
  EXPECT_EQ(reading("Build a tower in the top left corner. From the top down: red, green, blue, "
                    "yellow."),
            "yellow block -> top left corner\nblue block -> yellow block\n"
            "green block -> blue block\nred block -> green block\n");
  EXPECT_EQ(reading("Stack the red and green blocks on the right side. From the bottom up: green, "
                    "red."),
            "green block -> right side\nred block -> green block\n");
  // A list that leaves out blocks of the stack, or after no stack: not understood.
  EXPECT_TRUE(refused("Stack the blocks on the right side. From the bottom up: red, blue."));
  EXPECT_TRUE(refused("Put the green block in the middle. From the bottom up: red, blue."));
}

TEST(InstructionEveryday, AColourClassWithItsCount) {
  // "the two warm-coloured blocks": the class's blocks (was "the two the red block and the
  // yellow block", not understood in a put).
  EXPECT_EQ(reading("Put the two cool-coloured blocks on the two right corners."),
            "distinct: blue block green block among top right corner bottom right corner\n");
  EXPECT_EQ(reading("Put the two warm blocks in the bowl.", with_a_bowl()),
            "red block -> green bowl\nyellow block -> green bowl\n");
}

TEST(InstructionEveryday, ABlockPlacedBesideAStackedGroup) {
  // "put A on S and <blocks> on T, stacked with C at the bottom": A keeps S, the tower is the
  // other blocks' (was A stacked into the tower and S dropped, silently).
  EXPECT_EQ(reading("Put the red block on the top side and the other blocks on the bottom side, "
                    "stacked with green at the bottom."),
            "red block -> top side\n"
            "green block -> bottom side\nblue block -> green block\nyellow block -> blue block\n");
  EXPECT_EQ(reading("Place the yellow block in the middle and the red and blue blocks on the left "
                    "side, stacked with blue on top."),
            "yellow block -> middle\nred block -> left side\nblue block -> red block\n");
  // The stacked group first: "A and B on S, stacked with A at the bottom, and C on T" (was
  // every block in one tower on T, silently).
  EXPECT_EQ(reading("Set the blue and green blocks on the top side, stacked with green at the "
                    "bottom, and the yellow block on the left side."),
            "green block -> top side\nblue block -> green block\nyellow block -> left side\n");
  EXPECT_EQ(reading("Move the red and yellow blocks to the right side in a stack with yellow on "
                    "top and the green block to the left side."),
            "red block -> right side\nyellow block -> red block\ngreen block -> left side\n");
  // Without an "and" between the two parts: not understood.
  EXPECT_TRUE(
      refused("Put the red block on the top side, the other blocks on the bottom side, "
              "stacked with green at the bottom."));
}

TEST(InstructionEveryday, TheFarCornersAreTheTopOnes) {
  // "the far right corner": the table's far side is its top (was "the right corner", one of
  // two, chosen silently).
  EXPECT_EQ(reading("Set the green block in the far right corner."),
            "green block -> top right corner\n");
  EXPECT_EQ(reading("Move the red block to the far-left corner and the blue block to the back "
                    "right corner."),
            "red block -> top left corner\nblue block -> top right corner\n");
  EXPECT_EQ(reading("Put the yellow and green blocks on the two far corners."),
            "distinct: yellow block green block among top left corner top right corner\n");
}

TEST(InstructionEveryday, AnEllipticalOnTopWithItsVerbBeforeAnotherClause) {
  // "..., then put B on top, then C on B": B on the block placed just before (was B dropped,
  // silently, or not understood).
  EXPECT_EQ(reading("Put the yellow block on the left side, then place the green block on top, "
                    "and finally the red block on top of the green one."),
            "yellow block -> left side\ngreen block -> yellow block\nred block -> green block\n");
  EXPECT_EQ(
      reading("Put the blue block on the bottom right corner, and then set the red block on "
              "top, then move the yellow block to the top side."),
      "blue block -> bottom right corner\nred block -> blue block\nyellow block -> top side\n");
}

TEST(InstructionEveryday, ACornerNamedByOneSideOnly) {
  // "the right corner": one of two, the text does not say which (was one of them, chosen
  // silently): not understood. "a right corner", "one of the bottom corners": either of them.
  EXPECT_TRUE(refused("Move the yellow block to the left corner."));
  EXPECT_TRUE(refused("Put the red block on the green one and both in the bottom corner."));
  EXPECT_EQ(reading("Set the blue block on a left corner."),
            "distinct: blue block among top left corner bottom left corner\n");
  EXPECT_EQ(reading("Place the green block in one of the top corners."),
            "distinct: green block among top left corner top right corner\n");
  // With what says which, as before.
  EXPECT_EQ(reading("Put the red block on the top corner that is not the top left corner."),
            "red block -> top right corner\n");
}

TEST(InstructionEveryday, TheFirstNamedOfAPairOnTopOfTheOther) {
  // "put A and B on S, the A one on the B one": B on S, A on B (was each on the other, a goal no
  // plan reaches, silently).
  EXPECT_EQ(
      reading("Put the green and blue blocks on the left side, the green one on the blue one."),
      "blue block -> left side\ngreen block -> blue block\n");
  EXPECT_EQ(reading("Set the red and yellow blocks on the top side, with the red one on top of the "
                    "yellow one."),
            "yellow block -> top side\nred block -> yellow block\n");
}

TEST(InstructionEveryday, AnAreasPossessiveBeforeItsCorners) {
  // "the kitchen counter's top corners": those corners of the counter (was "the top side of the
  // kitchen counter corners", a stack on the top side, silently).
  EXPECT_EQ(test_worlds::reading_in_areas(
                "Put the red and yellow blocks on the kitchen counter's two bottom corners."),
            "distinct: red block yellow block among bottom right corner bottom left corner of "
            "kitchen counter\n");
  EXPECT_EQ(test_worlds::reading_in_areas("Move the blue and green blocks to the table's corners."),
            "distinct: blue block green block among top left corner top right corner bottom right "
            "corner bottom left corner of living room table\n");
}

}  // namespace
}  // namespace lipbench::llm::reference
