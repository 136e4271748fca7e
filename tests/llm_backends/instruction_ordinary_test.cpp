// Tests of the reference model's reading of ordinary sentences the fourteenth blind set's
// failures stood for (docs/reference-model.md, "Eighteenth round: the fourteenth blind set's
// failures"): a sentence that grants a free order, a line that only announces a task, several
// blocks put on one block, a spot whose area is the one named in its own clause, and a round of
// the corners said with the area it goes around. The sentences are written for the tests; none is
// one of the scenario suites'.

#include <gtest/gtest.h>

#include <string>

#include "llm_backends/reference/instruction.h"
#include "tests/llm_backends/instruction_worlds.h"

namespace lipbench::llm::reference {
namespace {

using test_worlds::reading;
using test_worlds::reading_in_areas;
using test_worlds::refused;

TEST(InstructionOrdinary, ASentenceGrantingAFreeOrderTheGoalLeaves) {
  EXPECT_EQ(reading("Move red and blue to the top corners and yellow and green to the bottom "
                    "corners. Either way round is fine."),
            "distinct: red block blue block among top left corner top right corner\n"
            "distinct: yellow block green block among bottom right corner bottom left corner\n");
  EXPECT_EQ(reading("Red and green go on the left corners, blue and yellow on the right corners. "
                    "The order in each pair doesn't matter."),
            "distinct: red block green block among top left corner bottom left corner\n"
            "distinct: blue block yellow block among top right corner bottom right corner\n");
  // Two blocks sent to one room: their order is free too.
  EXPECT_EQ(reading_in_areas("Take the red and yellow blocks to the kitchen. The order doesn't "
                             "matter."),
            "red block -> kitchen\nyellow block -> kitchen\n");
}

TEST(InstructionOrdinary, AFreeOrderTheGoalDoesNotLeaveIsNotUnderstood) {
  // A stack, or one place for each block, has no order to leave free.
  EXPECT_TRUE(
      refused("Stack the yellow block on the green block on the middle. Any order is "
              "fine."));
  EXPECT_TRUE(
      refused("Put the red block on the top left corner and the blue block on the bottom "
              "right corner. Whichever order is fine."));
  // "each pair" of a group of three.
  EXPECT_TRUE(
      refused("Put red, blue and yellow on different corners. The order within each pair "
              "is up to you."));
  // "each pair" where the goal stacks one pair: that pair's order is fixed, not free.
  EXPECT_TRUE(
      refused("Put yellow and green on the bottom corners and put red on blue on the top side. "
              "Either way round within each pair is fine."));
}

TEST(InstructionOrdinary, ALineThatOnlyAnnouncesATask) {
  EXPECT_EQ(reading("New task. Put the green block on the middle."), "green block -> middle\n");
  EXPECT_EQ(reading("Next one, please! Move the blue block to the top left corner."),
            "blue block -> top left corner\n");
  EXPECT_EQ(reading("Scenario 4. Move the blue block to the top left corner."),
            "blue block -> top left corner\n");
  EXPECT_EQ(reading("Hello team. Next task! Put the yellow block on the left side."),
            "yellow block -> left side\n");
  // A sentence naming a place or an object is no such line.
  EXPECT_TRUE(refused("Next to the red block. Move the blue block to the top left corner."));
}

TEST(InstructionOrdinary, SeveralBlocksPutOnOneBlockFormAStackInTheOrderSaid) {
  EXPECT_EQ(reading("Place the yellow block on the top left corner, then put blue and then green "
                    "on top of it."),
            "yellow block -> top left corner\nblue block -> yellow block\n"
            "green block -> blue block\n");
  EXPECT_EQ(reading("Set the green block on the middle and place the red block followed by the "
                    "yellow block on it."),
            "green block -> middle\nred block -> green block\nyellow block -> red block\n");
  // No order said: which goes on top is not known.
  EXPECT_TRUE(refused("Put red and yellow on the blue block."));
  EXPECT_TRUE(refused("Move the green block to the middle and put the red and blue blocks on it."));
}

TEST(InstructionOrdinary, ASpotTakesTheAreaNamedInItsOwnClause) {
  EXPECT_EQ(reading_in_areas("Put the green block on the top right corner of the counter, and the "
                             "red block on the living room table in the middle."),
            "green block -> kitchen counter, top right corner\n"
            "red block -> living room table, middle\n");
  EXPECT_EQ(reading_in_areas("Put the yellow block on the bottom left corner of the kitchen "
                             "counter, and the blue block in the living room on the left side."),
            "yellow block -> kitchen counter, bottom left corner\n"
            "blue block -> living room table, left side\n");
  // With no area named between, the spot keeps the area of the spot before it.
  EXPECT_EQ(reading_in_areas("Put the red block on the top left corner of the counter and the "
                             "yellow block on the middle."),
            "red block -> kitchen counter, top left corner\nyellow block -> kitchen counter, "
            "middle\n");
}

TEST(InstructionOrdinary, OneOnACornerAndTheOtherOnTheNextCornerOfItsSide) {
  EXPECT_EQ(reading("Put red and blue on the table, one on the top left corner and the other on "
                    "the bottom left corner."),
            "distinct: red block blue block among top left corner bottom left corner\n");
  EXPECT_EQ(reading_in_areas("Move the red and green blocks to the kitchen, one in the top right "
                             "corner of the counter and the other in the top left corner, and the "
                             "blue block on the table in the middle."),
            "blue block -> living room table, middle\n"
            "distinct: red block green block among top left corner top right corner of kitchen "
            "counter\n");
  // Two corners of no one side are not read.
  EXPECT_TRUE(
      refused("Put red and blue on the table, one on the top left corner and the other "
              "on the bottom right corner."));
}

TEST(InstructionOrdinary, ARoundOfTheCornersAroundAnArea) {
  EXPECT_EQ(reading("Going counterclockwise round the table from its bottom right corner, put "
                    "blue, green, red and yellow."),
            "blue block -> living room table, bottom right corner\n"
            "green block -> living room table, top right corner\n"
            "red block -> living room table, top left corner\n"
            "yellow block -> living room table, bottom left corner\n");
  EXPECT_EQ(reading_in_areas("Going clockwise around the living room table from the top right "
                             "corner, place yellow, blue, green and red."),
            "yellow block -> living room table, top right corner\n"
            "blue block -> living room table, bottom right corner\n"
            "green block -> living room table, bottom left corner\n"
            "red block -> living room table, top left corner\n");
  // A round headed by its start keeps the start's area.
  EXPECT_EQ(reading_in_areas("Counterclockwise from the bottom left corner of the living room "
                             "table: red, green, blue, yellow."),
            "red block -> living room table, bottom left corner\n"
            "green block -> living room table, bottom right corner\n"
            "blue block -> living room table, top right corner\n"
            "yellow block -> living room table, top left corner\n");
}

TEST(InstructionOrdinary, AFreeOrderClauseAfterAStackIsNotUnderstood) {
  EXPECT_TRUE(refused("Stack red on blue on the middle, in any order."));
  EXPECT_TRUE(
      refused("Build a tower of the red and blue blocks on the left side, either way "
              "round."));
  // After a clause of distinct places it is dropped, as before.
  EXPECT_EQ(reading("Stack the blue block on the yellow block on the left side, and put red and "
                    "green in the right corners, in either order."),
            "yellow block -> left side\nblue block -> yellow block\n"
            "distinct: red block green block among top right corner bottom right corner\n");
}

TEST(InstructionOrdinary, BlocksPutOnOneBlockWithALevelNamed) {
  EXPECT_EQ(reading("Put blue on the middle and then red and green on it, red first."),
            "blue block -> middle\nred block -> blue block\ngreen block -> red block\n");
  EXPECT_EQ(reading("Put the yellow and blue blocks on the green block, blue at the bottom."),
            "blue block -> green block\nyellow block -> blue block\n");
}

}  // namespace
}  // namespace lipbench::llm::reference
