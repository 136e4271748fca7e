// Tests of the reference model's reading of instructions (llm_backends/reference/instruction.h):
// stacks and lists (the eighteenth round's part "stacks and lists", docs/reference-model.md), and
// the kinds of the thirteenth blind set's last refusals. The sentences are written for the tests;
// none is one of the scenario suites'.

#include <gtest/gtest.h>

#include <string>

#include "llm_backends/reference/instruction.h"
#include "tests/llm_backends/instruction_worlds.h"

namespace lipbench::llm::reference {
namespace {

using test_worlds::environment_a;
using test_worlds::on_table;
using test_worlds::reading;
using test_worlds::reading_in_areas;
using test_worlds::refused;

/// Environment A with the blue block on the red block (red on the left side), yellow on the top
/// side and green on the bottom right corner.
TextWorld blue_on_red() {
  return environment_a(
      on_table("red block", "left side") +
      "- blue block: on red block. Reachable by robot1, robot2; graspable by robot1, robot2.\n" +
      on_table("yellow block", "top side") + on_table("green block", "bottom right corner"));
}

TEST(InstructionLists, MovedThenStackedIsOneStack) {
  // "move A, B and C to S and stack them there": one stack on S, whatever S is, in the order
  // listed unless an order is said.
  EXPECT_EQ(reading("Carry the green, yellow and red blocks to the top right corner and stack them "
                    "there."),
            "green block -> top right corner\nyellow block -> green block\n"
            "red block -> yellow block\n");
  EXPECT_EQ(reading("Bring the blue and the green block to the middle, then pile them up there in "
                    "that order."),
            "blue block -> middle\ngreen block -> blue block\n");
  // The orders it allows: a level at the bottom, a block on top (was it and the second level both
  // on the first, silently), and a list of levels.
  EXPECT_EQ(reading("Move the green, yellow and red blocks to the top right corner and stack them "
                    "there, with red at the bottom."),
            "red block -> top right corner\ngreen block -> red block\n"
            "yellow block -> green block\n");
  EXPECT_EQ(reading("Take the blue, red and yellow blocks to the bottom left corner and stack them "
                    "there with the blue one on top."),
            "red block -> bottom left corner\nyellow block -> red block\n"
            "blue block -> yellow block\n");
  EXPECT_EQ(
      reading("Move the red, blue and yellow blocks to the middle. Stack them there, from the "
              "bottom: yellow, red, blue."),
      "yellow block -> middle\nred block -> yellow block\nblue block -> red block\n");
  // "in reverse order": from the last listed up (was the order listed, silently).
  EXPECT_EQ(reading("Move the green, blue and red blocks to the left side and stack them there in "
                    "reverse order."),
            "red block -> left side\nblue block -> red block\ngreen block -> blue block\n");
  // A block as the place (was every block put on it, silently).
  EXPECT_EQ(reading("Move the red and yellow blocks onto the green block and stack them there."),
            "red block -> green block\nyellow block -> red block\n");
  // A spot of the kitchen counter in Environment C.
  EXPECT_EQ(reading_in_areas("Bring the red and yellow blocks to the right side of the counter and "
                             "stack them on top of each other."),
            "red block -> kitchen counter, right side\nyellow block -> red block\n");
}

TEST(InstructionLists, AStackOnTheShelfIsNotUnderstood) {
  // Which of the shelf's spots is not said (was the place dropped, the stack left where its base
  // stands, silently).
  EXPECT_TRUE(refused("Stack the yellow and green blocks on the shelf."));
  EXPECT_TRUE(refused("Stack the green block on the yellow block on the shelf."));
  EXPECT_EQ(reading("Stack the green block on the yellow block."), "green block -> yellow block\n");
}

TEST(InstructionLists, ARelativeClauseSaysWhereTheObjectIsNow) {
  // True in the world: dropped (was not understood, or "which is on the red block" read as an
  // order, the red block put on the place, silently).
  EXPECT_EQ(reading("Put the red block, which is under the blue one, on the yellow block.",
                    blue_on_red()),
            "red block -> yellow block\n");
  EXPECT_EQ(reading("Move the blue block, which sits on top of the red block, to the middle.",
                    blue_on_red()),
            "blue block -> middle\n");
  EXPECT_EQ(reading("Set the green block (which is currently in the bottom right corner) on the "
                    "top left corner.",
                    blue_on_red()),
            "green block -> top left corner\n");
  EXPECT_EQ(reading("Put the yellow block, which is on the top side of the table, on the green "
                    "block, and the red block on the middle."),
            "yellow block -> green block\nred block -> middle\n");
  // At the end of the sentence too ("..., on the green block, which is in the bottom right
  // corner."); false there, it was read as an order to put that block there, silently.
  EXPECT_EQ(reading("Put the yellow block on the green block, which is in the bottom right corner.",
                    blue_on_red()),
            "yellow block -> green block\n");
  EXPECT_TRUE(refused("Stack the red block on the green block, which is on the middle."));
  // False: which object or state is meant is not known.
  EXPECT_TRUE(refused("Put the yellow block, which is under the blue block, on the middle.",
                      blue_on_red()));
  EXPECT_TRUE(refused("Move the green block, which is on the left side, to the middle."));
  EXPECT_TRUE(refused("Move the red block, which is on the blue block, to the middle."));
}

TEST(InstructionLists, ABareColourBeforeOnTopAfterAnd) {
  // "put yellow on S and red on top", "..., then red on top and then blue on top": each on the
  // block placed just before (was not understood).
  EXPECT_EQ(reading("Put green on the top left corner and blue on top."),
            "green block -> top left corner\nblue block -> green block\n");
  EXPECT_EQ(reading("Place red on the bottom side, then yellow on top and then green on top."),
            "red block -> bottom side\nyellow block -> red block\ngreen block -> yellow block\n");
  EXPECT_EQ(reading("Put the blue block on the middle, then green on top and red on top."),
            "blue block -> middle\ngreen block -> blue block\nred block -> green block\n");
  // Bare colours with the top said by "with" ("put yellow in the middle with red on top"; was not
  // understood).
  EXPECT_EQ(reading("Place green on the top right corner with blue on top, and red on the left "
                    "side."),
            "green block -> top right corner\nblue block -> green block\nred block -> left side\n");
  EXPECT_EQ(reading("Set the yellow block on the bottom side with green on top."),
            "yellow block -> bottom side\ngreen block -> yellow block\n");
  // A clause before it that says no place is still left alone.
  EXPECT_TRUE(refused("Put the red block on the middle and then blue, then green on top."));
}

TEST(InstructionLists, TheBlocksOnTheSidesWithSomeOfThemNamed) {
  // The group one per side, each block named after it on its own side ("the left one" is the
  // left side); was not understood, or a stack of the group on that side, silently.
  EXPECT_EQ(reading("Put the blocks on the sides, green on the right one."),
            "green block -> right side\n"
            "distinct: red block blue block yellow block among top side bottom side left side\n");
  EXPECT_EQ(
      reading("Arrange the red, blue, yellow and green blocks on the four sides, with blue on "
              "the bottom side and yellow on the left one."),
      "blue block -> bottom side\nyellow block -> left side\n"
      "distinct: red block green block among top side right side\n");
  // A place that is not a side of the group's block, or a side twice: not understood.
  EXPECT_TRUE(refused("Put the blocks on the sides, red on the middle."));
  EXPECT_TRUE(refused("Put the blocks on the sides, red on the top one, blue on the top one."));
  EXPECT_TRUE(refused("Put the red and blue blocks on the sides, yellow on the left one."));
}

TEST(InstructionLists, AStatementThatLeavesAnObjectFree) {
  // "where X ends up doesn't matter", "X can go anywhere", "X can stay wherever it is", "X is not
  // part of this, ignore it", "ignore X": nothing asked of X, dropped where nothing else moves X.
  EXPECT_EQ(reading("Put the yellow block on the middle. Where the green block goes doesn't "
                    "matter."),
            "yellow block -> middle\n");
  EXPECT_EQ(reading("Move red to the top left corner; it does not matter where blue ends up."),
            "red block -> top left corner\n");
  EXPECT_EQ(reading("Put the blue block on the bottom side. The green block can go anywhere."),
            "blue block -> bottom side\n");
  EXPECT_EQ(reading("Put the blue block on the bottom side. The red one can stay wherever it is, "
                    "and the yellow and green blocks can stay wherever they are."),
            "blue block -> bottom side\n");
  EXPECT_EQ(reading("Put the red block on the middle. The blue block is not part of this, just "
                    "ignore it."),
            "red block -> middle\n");
  EXPECT_EQ(reading("Put the green block on the top side. Ignore the yellow block."),
            "green block -> top side\n");
  // "X doesn't matter", "the other blocks (the rest) can go anywhere".
  EXPECT_EQ(reading("Move the yellow block to the right side; the green one does not matter."),
            "yellow block -> right side\n");
  EXPECT_EQ(reading("Put the green block on the top left corner, and the other blocks can go "
                    "anywhere."),
            "green block -> top left corner\n");
  EXPECT_EQ(reading("Put the blue block on the middle. The rest can be anywhere you like."),
            "blue block -> middle\n");
  // A stack's text keeps "not part of this" for the stack's blocks.
  EXPECT_EQ(reading("Stack the green block on the yellow block. The red block isn't part of this, "
                    "ignore it."),
            "green block -> yellow block\n");
  // The statement contradicts the rest: not understood.
  EXPECT_TRUE(refused("Put the green block on the middle. All the blocks can go anywhere."));
  EXPECT_TRUE(
      refused("Put the yellow block on the middle. Where the yellow block ends up doesn't "
              "matter."));
  EXPECT_TRUE(
      refused("Put the red block on the middle. The blue block is not part of this. Then "
              "put the blue block on the left side."));
  EXPECT_TRUE(
      refused("Put the red block on the middle, then stack the blue block on it. The blue "
              "block is not part of this, ignore it."));
}

TEST(InstructionLists, PairsKeyedByABareColour) {
  // "Red: left side. Blue: top side.": each object on its place (was not understood).
  EXPECT_EQ(reading("Green: top right corner. Yellow: bottom side."),
            "green block -> top right corner\nyellow block -> bottom side\n");
  EXPECT_EQ(reading_in_areas("Yellow: counter's top left corner, red: the middle of the table."),
            "yellow block -> kitchen counter, top left corner\n"
            "red block -> living room table, middle\n");
  // Not a spot: left as it was (not understood).
  EXPECT_TRUE(refused("Red: middle. Blue: green block."));
}

TEST(InstructionLists, ATowerWithALevelAsItsBase) {
  // "with A as its base, B on it, and C on top" (was not understood with a level between).
  EXPECT_EQ(reading("Build a tower on the bottom side, with the yellow block as its base, the red "
                    "block on it, and the blue block on top."),
            "yellow block -> bottom side\nred block -> yellow block\nblue block -> red block\n");
  EXPECT_EQ(reading("Make a stack in the top left corner with green as the bottom, then blue, then "
                    "red."),
            "green block -> top left corner\nblue block -> green block\nred block -> blue block\n");
}

TEST(InstructionLists, AnObjectsBareNounOpensAClause) {
  // "Bowl to top side": the world's bowl, not a verb (was "put to top side", not understood).
  const TextWorld world = environment_a(
      on_table("red bowl", "middle") + on_table("red block", "left side") +
      on_table("blue block", "right side") + on_table("yellow block", "top left corner") +
      on_table("green block", "bottom side"));
  EXPECT_EQ(reading("Bowl to the bottom right corner.", world),
            "red bowl -> bottom right corner\n");
  EXPECT_EQ(reading("Bowl onto the top side, then the yellow block into it.", world),
            "red bowl -> top side\nyellow block -> red bowl\n");
  // Without a bowl in the world: not understood.
  EXPECT_TRUE(refused("Bowl to the middle."));
}

}  // namespace
}  // namespace lipbench::llm::reference
