// Tests of the reference model's reading of remarks around an order (docs/reference-model.md,
// "Eighteenth round: remarks, stays and descriptions"): a greeting before a dash and "for this
// one", "apart from that" as an added sentence, a stay of an object the other orders use as a
// base, a count of the world's objects, a spot described by another spot, and a round of the
// corners started with its first block. The sentences are written for the tests; none is one of
// the scenario suites'.

#include <gtest/gtest.h>

#include <string>

#include "llm_backends/reference/instruction.h"
#include "tests/llm_backends/instruction_worlds.h"

namespace lipbench::llm::reference {
namespace {

using test_worlds::on_table;
using test_worlds::reading;
using test_worlds::refused;

/// Environment A's blocks with a red bowl on the top left corner and a blue bowl on the bottom
/// right corner.
TextWorld bowls_world() {
  return test_worlds::environment_a(
      on_table("red block", "left side") + on_table("blue block", "right side") +
      on_table("yellow block", "top side") + on_table("green block", "bottom side") +
      on_table("red bowl", "top left corner") + on_table("blue bowl", "bottom right corner"));
}

TEST(InstructionRemarks, AGreetingBeforeADashAndForThisOneAskNothing) {
  EXPECT_EQ(reading("Hello everyone - for this task, could you set the green block on the "
                    "middle? Cheers."),
            "green block -> middle\n");
  EXPECT_EQ(reading("Hey folks - please move the red block to the top right corner."),
            "red block -> top right corner\n");
  EXPECT_EQ(reading("For this round, stack the blue block on the yellow block."),
            "blue block -> yellow block\n");
}

TEST(InstructionRemarks, ApartFromThatAddsAnOrder) {
  EXPECT_EQ(reading("Move the red block to the middle. Apart from that, put the blue block on "
                    "the top left corner."),
            "red block -> middle\nblue block -> top left corner\n");
  EXPECT_EQ(reading("Place the yellow block on the bottom right corner. Besides that, stack the "
                    "green block on it."),
            "yellow block -> bottom right corner\ngreen block -> yellow block\n");
  EXPECT_EQ(reading("Set the green block on the top side. Other than that, move the red block to "
                    "the bottom left corner."),
            "green block -> top side\nred block -> bottom left corner\n");
}

TEST(InstructionRemarks, AStayOfABaseIsReadAndABareBowlIsTheOneNamed) {
  EXPECT_EQ(reading("The yellow block goes on the blue block, and the blue block stays where it "
                    "is now."),
            "yellow block -> blue block\n");
  EXPECT_EQ(reading("Stack the red block on the green block. The green block itself remains "
                    "where it is for now."),
            "red block -> green block\n");
  EXPECT_EQ(reading("Drop the yellow block in the red bowl. The bowl itself stays where it is.",
                    bowls_world()),
            "yellow block -> red bowl\n");
  // The one bowl named is the one the text moves: not understood.
  EXPECT_TRUE(refused("Move the red bowl to the middle. The bowl itself stays where it is.",
                      bowls_world()));
  // A stay of a block the text moves is not understood.
  EXPECT_TRUE(
      refused("Move the red block to the middle, and the red block stays where it is now."));
}

TEST(InstructionRemarks, ACountOfTheWorldsObjectsIsCheckedAndDropped) {
  EXPECT_EQ(reading("There are two bowls on the table. Put the blue block in the blue bowl.",
                    bowls_world()),
            "blue block -> blue bowl\n");
  EXPECT_EQ(reading("There is a red bowl on the table. Drop the green block in the red bowl and "
                    "don't move the bowls.",
                    bowls_world()),
            "green block -> red bowl\n");
  EXPECT_EQ(reading("There are four blocks on the table. Move the yellow block to the middle."),
            "yellow block -> middle\n");
  EXPECT_TRUE(refused("There are three bowls on the table. Put the blue block in the red bowl.",
                      bowls_world()));
  EXPECT_TRUE(refused("There is a green bowl on the table. Put the blue block in the red bowl.",
                      bowls_world()));
}

TEST(InstructionRemarks, ASpotDescribedByAnotherSpotIsChecked) {
  EXPECT_EQ(reading("Move the red block to the top right corner, the one diagonally opposite the "
                    "bottom left corner, then put the green block on it."),
            "red block -> top right corner\ngreen block -> red block\n");
  EXPECT_EQ(reading("Set the blue block on the bottom left corner, the corner across from the "
                    "top right corner."),
            "blue block -> bottom left corner\n");
  EXPECT_TRUE(
      refused("Move the yellow block to the top left corner, the one diagonally across "
              "from the top right corner."));
  EXPECT_TRUE(refused("Put the green block on the right side, the one opposite the top side."));
}

TEST(InstructionRemarks, ARoundOfTheCornersStartedWithItsFirstBlock) {
  EXPECT_EQ(reading("Place the blocks in the four corners going counterclockwise, starting with "
                    "yellow on the top right corner, then green, red and blue."),
            "yellow block -> top right corner\ngreen block -> top left corner\nred block -> "
            "bottom left corner\nblue block -> bottom right corner\n");
  EXPECT_EQ(reading("Arrange all four blocks in the four corners clockwise, beginning with the "
                    "blue block at the top left corner, followed by green, then red, and yellow."),
            "blue block -> top left corner\ngreen block -> top right corner\nred block -> "
            "bottom right corner\nyellow block -> bottom left corner\n");
  // A colour said twice: not understood.
  EXPECT_TRUE(
      refused("Put the blocks in the four corners going clockwise, starting with green in "
              "the top left corner, then red, green and blue."));
}

TEST(InstructionRemarks, ARoundStartedWithABlockWithoutFourOrCorner) {
  // "the corners" without "four", "the top left" without "corner" (was the round started one
  // corner after it, silently).
  EXPECT_EQ(reading("Put the blocks in the corners going clockwise, starting with green in the "
                    "bottom left corner, then yellow, red and blue."),
            "green block -> bottom left corner\nyellow block -> top left corner\nred block -> "
            "top right corner\nblue block -> bottom right corner\n");
  EXPECT_EQ(reading("Set the blocks in the corners counterclockwise, starting with red in the top "
                    "right, then blue, then green, then yellow."),
            "red block -> top right corner\nblue block -> top left corner\ngreen block -> "
            "bottom left corner\nyellow block -> bottom right corner\n");
}

}  // namespace
}  // namespace lipbench::llm::reference
