// Tests of areas, sides and what a text says about the present state (docs/reference-model.md,
// "Seventeenth round: areas, sides and statements of state"): a spot's area in a world of two
// areas, a robot's own side, "its side" after an area, intensified corner words, lists of objects
// not to move, "nothing else should move" before more words, statements of the present state, and
// parts of an area said by a robot. The sentences are written for the tests.

#include <gtest/gtest.h>

#include <string>

#include "tests/llm_backends/instruction_worlds.h"

namespace lipbench::llm::reference {
namespace {

using test_worlds::reading;
using test_worlds::reading_in_areas;
using test_worlds::refused;
using test_worlds::two_rooms;

TEST(InstructionAreas, ADistributionAfterACommaKeepsTheClausesArea) {
  // Environment C: red and yellow start on the living room table, blue and green on the counter.
  EXPECT_EQ(
      reading_in_areas("Put the red and yellow blocks on the counter, red on the left side "
                       "and yellow on the right side."),
      "red block -> kitchen counter, left side\nyellow block -> kitchen counter, right side\n");
  EXPECT_EQ(
      reading_in_areas("Move the blue and green blocks over to the table: blue on the top "
                       "side, green on the middle."),
      "blue block -> living room table, top side\ngreen block -> living room table, middle\n");
  EXPECT_EQ(reading_in_areas("On the counter, set red on the top side and yellow on the middle."),
            "red block -> kitchen counter, top side\nyellow block -> kitchen counter, middle\n");
}

TEST(InstructionAreas, ASpotAfterTheTextSentTheObjectToAnAreaIsThatAreas) {
  EXPECT_EQ(reading_in_areas("Take the red block to the kitchen counter. Put it on the left side."),
            "red block -> kitchen counter, left side\n");
  EXPECT_EQ(
      reading_in_areas("Bring the blue block to the living room. Then place it in the middle."),
      "blue block -> living room table, middle\n");
}

TEST(InstructionAreas, ASpotWithNoAreaInAWorldOfTwoAreasIsNotUnderstood) {
  // Was the area the object starts in, chosen by the planner, silently.
  EXPECT_TRUE(refused("Put the red block on the left side.", two_rooms()));
  EXPECT_TRUE(refused("Set the blue block down on the top right corner.", two_rooms()));
  EXPECT_TRUE(refused("Put the red and yellow blocks on different corners.", two_rooms()));
  EXPECT_TRUE(refused("Place the green and blue blocks on the sides.", two_rooms()));
  // A choice of spots takes the area its clause names, also by its last word.
  EXPECT_EQ(reading_in_areas("Put the red and yellow blocks on the counter, each on a different "
                             "corner."),
            "distinct: red block yellow block among top left corner top right corner bottom right "
            "corner bottom left corner of kitchen counter\n");
  // In a world of one area a spot needs none.
  EXPECT_EQ(reading("Put the red block on the middle."), "red block -> middle\n");
}

TEST(InstructionAreas, ADirectedSideOfARobotIsNotUnderstood) {
  // Was the table's side, silently.
  EXPECT_TRUE(refused("Put the red block on robot2's left side."));
  EXPECT_TRUE(refused("Set the blue block at the right side of robot1."));
  EXPECT_TRUE(refused("Place the green block on robot1's top left corner."));
  EXPECT_TRUE(refused("Put the blue block on robot3's bottom right corner.", two_rooms()));
}

TEST(InstructionAreas, ItsSideAfterTheMovedObjectIsTheAreasSide) {
  EXPECT_EQ(reading_in_areas("The kitchen counter currently has the blue block on its middle; put "
                             "it on its right side."),
            "blue block -> kitchen counter, right side\n");
  EXPECT_EQ(reading_in_areas("Take the red block to the kitchen counter and set it on its left "
                             "side."),
            "red block -> kitchen counter, left side\n");
  // Another object named before may be what "its" is; with no area, "its" is not known.
  EXPECT_TRUE(
      refused("Put the red block on the kitchen counter. Put the yellow block on its "
              "right side.",
              two_rooms()));
  EXPECT_TRUE(refused("Pick up the yellow block and put it on its left side.", two_rooms()));
}

TEST(InstructionAreas, AnIntensifiedCornerOfASideIsNotUnderstood) {
  EXPECT_TRUE(refused("Put the blue block on the very-right corner."));
  EXPECT_TRUE(refused("Move the green block to the extreme left corner."));
  // With words after it that say which, it is read as before.
  EXPECT_EQ(reading("Put the yellow block on the very left corner, the one nearest robot1."),
            "yellow block -> living room table, bottom left corner\n");
}

TEST(InstructionAreas, AListOfObjectsNotToMoveStays) {
  EXPECT_EQ(reading("Put the yellow block on the middle. Don't move red, blue or green."),
            "yellow block -> middle\n");
  EXPECT_EQ(reading("Put the yellow block on the middle and leave red, blue and green alone."),
            "yellow block -> middle\n");
  EXPECT_EQ(reading("Set the green block on the top left corner. Never touch the red or blue "
                    "blocks."),
            "green block -> top left corner\n");
  // Before the next clause too.
  EXPECT_EQ(reading("Keep red and blue in place, and put yellow on the middle."),
            "yellow block -> middle\n");
  EXPECT_EQ(reading("Don't move green or yellow, but set the red block on the top left corner."),
            "red block -> top left corner\n");
  // A list that stays and a move of one of its objects is not understood.
  EXPECT_TRUE(
      refused("Move the red block to the middle. Do not touch the red, blue or green "
              "blocks."));
}

TEST(InstructionAreas, NothingElseShouldMoveIsDroppedOnlyAtTheEndOfItsSentence) {
  EXPECT_EQ(reading("Put the red block on the middle. Nothing else should move; then put the blue "
                    "block on it."),
            "red block -> middle\nblue block -> red block\n");
  // Words after it are not lost.
  EXPECT_TRUE(
      refused("Move the red block to the middle. No other block should move to the "
              "middle."));
  EXPECT_TRUE(
      refused("Put the green block on the top side. Nothing else should move before "
              "that."));
}

TEST(InstructionAreas, AStatementOfThePresentStateIsADescription) {
  // Environment A: red on the left side, blue on the right side, yellow on the top side, green
  // on the bottom side. True: dropped, and "where B is" is B's spot in the world.
  EXPECT_EQ(reading("Now: red block: left side, blue block: right side. Move the red block to "
                    "where the blue block is, and the blue block to where the red block was."),
            "red block -> right side\nblue block -> left side\n");
  EXPECT_EQ(reading("Currently the yellow block is on the top side. Move the green block to the "
                    "middle."),
            "green block -> middle\n");
  // True, with a pronoun after it: kept, an order the world meets.
  EXPECT_EQ(reading("The green block is on the bottom side at the moment. Put the red block on "
                    "it."),
            "green block -> bottom side\nred block -> green block\n");
  EXPECT_EQ(reading("The table has the blue block on its right side, so put the red block on it."),
            "blue block -> living room table, right side\nred block -> blue block\n");
  // False in the world: which state is meant is not known.
  EXPECT_TRUE(
      refused("Now: red block: top side, blue block: bottom side. Move the red block to "
              "where the blue block is, and the blue block to where the red block was."));
  EXPECT_TRUE(refused("Currently the green block is on the top side. Put the red block on it."));
  EXPECT_TRUE(
      refused("The table has the blue block on its left side, so put the red block on "
              "top of it."));
  // Statements of other forms (an object on or by another, a second one after "and") are not
  // checked against the world: not understood (were orders, silently, where the world disagreed).
  EXPECT_TRUE(
      refused("The green block is currently on top of the red block. Move the blue block "
              "to the middle."));
  EXPECT_TRUE(
      refused("Right now red is on the top side and blue is on the middle. Put the yellow "
              "block on the bottom side."));
  EXPECT_TRUE(
      refused("At the moment the yellow block sits next to the blue block. Move the red "
              "block to the left side."));
  // "now" alone may be the time of an order or of its result: an order, as before.
  EXPECT_EQ(reading("Make sure the yellow block is on the middle now."),
            "yellow block -> middle\n");
  EXPECT_EQ(reading("The green block is now on the top right corner."),
            "green block -> top right corner\n");
  // No word of the present: a picture of the goal, as before.
  EXPECT_EQ(reading("The red block is on the top side. Put the yellow block on it."),
            "red block -> top side\nyellow block -> red block\n");
}

TEST(InstructionAreas, APartOfAnAreaSaidByARobotIsNotUnderstood) {
  // Was the robot's whole area, silently.
  EXPECT_TRUE(refused("Put the blue block on robot1's half of the table.", two_rooms()));
  EXPECT_TRUE(
      refused("Put the red block on the part of the table where robot1 stands.", two_rooms()));
  EXPECT_TRUE(refused("Put the green block on robot2's half."));
}

}  // namespace
}  // namespace lipbench::llm::reference
