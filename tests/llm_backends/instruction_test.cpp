// Tests of the reference model's reading of instructions (llm_backends/reference/instruction.h):
// words from the lexicon, the semantic layer (sequence words, exceptions, relative places,
// pronouns, bowl references) and honest failure. The sentences here are written for the tests;
// none is one of the scenario suites'.

#include "llm_backends/reference/instruction.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "tests/llm_backends/instruction_worlds.h"

namespace lipbench::llm::reference {
namespace {

using test_worlds::environment_a;
using test_worlds::kKitchenAndRobots;
using test_worlds::kTable;
using test_worlds::two_rooms;

/// An object line on a spot of the living room table (test_worlds::on_table).
std::string object(const std::string& name, const std::string& spot) {
  return test_worlds::on_table(name, spot);
}

/// The text of Environment B's table and shelf with one arm (robot1) and one mobile robot, and
/// the objects of the given object lines.
std::string environment_b_text(const std::string& objects) {
  return "Environment B.\nAreas:\n" + kTable +
         "- shelf (in the living room). Spots: shelf left (handover), shelf middle (handover).\n"
         "Robots:\n- robot1: robot arm at the living room table, base at (-0.35, -0.55) m, reach "
         "1.10 m. It can grasp objects of any colour.\n- mobile1: mobile robot at the living room "
         "table, carries up to 2 objects, carrying nothing. It moves objects between areas' "
         "handover spots.\nObjects:\n" +
         objects;
}

/// Environment A with the four blocks on the sides and optionally a bowl.
TextWorld world(const std::string& extra = "") {
  return environment_a(object("red block", "left side") + object("blue block", "right side") +
                       object("yellow block", "top side") + object("green block", "bottom side") +
                       extra);
}

/// The placements of a reading as "object -> target" lines, in order.
std::string reading(const std::string& instruction, const TextWorld& w = world()) {
  Lexicon lexicon;
  auto goal = parse_instruction(instruction, w, lexicon);
  if (!goal) return "error: " + goal.error().message;
  std::string out;
  for (const auto& p : goal->placements) out += p.object + " -> " + p.target.name + "\n";
  for (const auto& c : goal->choices) {
    out += "distinct:";
    for (const auto& o : c.objects) out += " " + o;
    out += " among";
    for (const auto& s : c.spots) out += " " + s;
    out += "\n";
  }
  return out;
}

TEST(InstructionReading, WordNetColoursAndNounsBecomeTheObjectsOfTheWorld) {
  EXPECT_EQ(reading("Set the ruby cuboid on the lower left corner."),
            "red block -> bottom left corner\n");
  EXPECT_EQ(reading("Place the azure brick at the centre and the jade brick on it."),
            "blue block -> middle\ngreen block -> blue block\n");
}

TEST(InstructionReading, SequenceWordsAndAfterClausesOrderTheSteps) {
  EXPECT_EQ(reading("First move the green block to the middle. Next, put the red block on it."),
            "green block -> middle\nred block -> green block\n");
  EXPECT_EQ(reading("Put the blue block on the yellow block after moving the yellow block to the "
                    "top left corner."),
            "yellow block -> top left corner\nblue block -> yellow block\n");
}

TEST(InstructionReading, RelativePlacesOnTheTableGrid) {
  EXPECT_EQ(reading("Put the red block on the corner to the right of the bottom left corner."),
            "red block -> bottom right corner\n");
  EXPECT_EQ(reading("Put the red block on the spot below the middle."),
            "red block -> bottom side\n");
  EXPECT_EQ(reading("Put the blue block on the corner that follows the top right corner "
                    "clockwise."),
            "blue block -> bottom right corner\n");
  EXPECT_EQ(reading("Put the green block on the top left corner and the red block on the corner "
                    "diagonally across from it."),
            "green block -> top left corner\nred block -> bottom right corner\n");
}

TEST(InstructionReading, ExceptionsAndColourClasses) {
  EXPECT_EQ(reading("Put every block except the yellow one on separate corners."),
            "distinct: red block blue block green block among top left corner top right corner "
            "bottom right corner bottom left corner\n");
  EXPECT_EQ(reading("Stack the cool blocks on the left side with the green one at the bottom."),
            "green block -> left side\nblue block -> green block\n");
}

TEST(InstructionReading, BowlsNamedByWhereTheyStand) {
  const TextWorld w = world(
      "- red bowl: on living room table, top left corner. Reachable by robot1, robot2; graspable "
      "by robot1, robot2.\n- blue bowl: on living room table, middle. Reachable by robot1, "
      "robot2; graspable by robot1, robot2.\n");
  EXPECT_EQ(reading("Drop the green block into the bowl that sits in the top left corner, and the "
                    "red block into the other bowl.",
                    w),
            "green block -> red bowl\nred block -> blue bowl\n");
  EXPECT_EQ(reading("Fill the blue bowl with the red and yellow blocks.", w),
            "red block -> blue bowl\nyellow block -> blue bowl\n");
}

TEST(InstructionReading, WhatTheModelDoesNotUnderstandIsSaid) {
  EXPECT_EQ(reading("Put the purple block on the middle."),
            "error: I do not understand 'purple block'");
  EXPECT_EQ(reading("Put the red block between the blue block and the green block."),
            "error: I do not understand 'put the red block between the blue block and the green "
            "block'");
}

TEST(InstructionReading, NormalizationIsIndependentOfTheWorld) {
  Lexicon lexicon;
  EXPECT_EQ(normalize_instruction("Heap the emerald dishes at the center.", lexicon),
            "stack the green bowls at the middle.");
  EXPECT_EQ(normalize_instruction("Pile the crimson cubes onto the upper-left edge.", lexicon),
            "pile the red blocks on the top left corner.");
}

TEST(InstructionReading, RareColourWordsByTheirGlossOrStem) {
  // olive: "a yellow-green color" (the head of the gloss's colour phrase); viridian is not in
  // WordNet, its stem is that of viridity, a word of green#n1.
  EXPECT_EQ(reading("Set the olive cube on the top right corner."),
            "green block -> top right corner\n");
  EXPECT_EQ(reading("Move the viridian brick to the bottom side, then the cherry one on it."),
            "green block -> bottom side\nred block -> green block\n");
  EXPECT_EQ(reading("Put the khaki block on the middle."),
            "error: I do not understand 'khaki block'");
}

TEST(InstructionReading, NextToAReferenceOnASpotIsThatSpot) {
  EXPECT_EQ(reading("Put the red block on the top left corner and the blue block next to it on "
                    "the top side."),
            "red block -> top left corner\nblue block -> top side\n");
  EXPECT_EQ(reading("Place the yellow block beside the green block on the bottom right corner."),
            "yellow block -> bottom right corner\n");
}

TEST(InstructionReading, OneOfAColourIsTheObjectOfThatColourTheWorldHas) {
  const TextWorld w = world(
      "- green bowl: on living room table, top left corner. Reachable by robot1, robot2; "
      "graspable by robot1, robot2.\n");
  EXPECT_EQ(
      reading("Move the green bowl to the middle, then drop the red block in the green one.", w),
      "green bowl -> middle\nred block -> green bowl\n");
  EXPECT_EQ(reading("Put the blue one on the bottom side."), "blue block -> bottom side\n");
}

TEST(InstructionReading, FrontedAreasAndSpotPronouns) {
  EXPECT_EQ(reading("On the living room table, put the red block on the top right corner and the "
                    "blue block on the corner opposite that corner."),
            "red block -> top right corner\nblue block -> bottom left corner\n");
  EXPECT_EQ(reading("Put the red block on the left side and the blue block there too."),
            "red block -> left side\nblue block -> red block\n");
  EXPECT_EQ(reading("Put the red and blue blocks both on the middle."),
            "red block -> middle\nblue block -> red block\n");
}

TEST(InstructionReading, WishesPassivesAndOrdinalsAreInstructions) {
  EXPECT_EQ(reading("Make sure that the green block is on the left side."),
            "green block -> left side\n");
  EXPECT_EQ(reading("The red block should end up on the bottom right corner, and the blue block "
                    "must be in the middle."),
            "red block -> bottom right corner\nblue block -> middle\n");
  EXPECT_EQ(reading("First, move the yellow block to the middle. Second, put the red block on "
                    "it."),
            "yellow block -> middle\nred block -> yellow block\n");
}

TEST(InstructionReading, CornersNamedByTheSideTheyShare) {
  EXPECT_EQ(reading("Put the red and green blocks on the two corners that are both on the top "
                    "side."),
            "distinct: red block green block among top left corner top right corner\n");
}

TEST(InstructionReading, SpatialWordsRelatedByWordNet) {
  EXPECT_EQ(reading("Put the red block on the top left corner and the blue block on the corner "
                    "kitty-corner to it."),
            "red block -> top left corner\nblue block -> bottom right corner\n");
  EXPECT_EQ(reading("Put the green block on the side underneath the middle."),
            "green block -> bottom side\n");
  EXPECT_EQ(reading("Put every warm block on the left side."),
            "red block -> left side\nyellow block -> red block\n");
}

TEST(InstructionReading, CompassPointsAndBareSides) {
  EXPECT_EQ(reading("Put the red block in the north-west corner and the blue block on the east "
                    "side."),
            "red block -> top left corner\nblue block -> right side\n");
  EXPECT_EQ(reading("Stack the green block on the yellow block on the left."),
            "yellow block -> left side\ngreen block -> yellow block\n");
  EXPECT_EQ(reading("Put the blue block in the leftmost bottom corner."),
            "blue block -> bottom left corner\n");
}

TEST(InstructionReading, MovesRelativeToWhereAnObjectIs) {
  // The red block is on the left side, the blue block on the right side (world()).
  EXPECT_EQ(reading("Shift the red block one spot up."), "red block -> top left corner\n");
  EXPECT_EQ(reading("Move the blue block to the opposite side."), "blue block -> left side\n");
}

TEST(InstructionReading, RelativeClausesAndHeldObjects) {
  EXPECT_EQ(reading("Put the red block on top of the blue block, which should be in the middle."),
            "red block -> blue block\nblue block -> middle\n");
  EXPECT_EQ(reading("Pick up the green block and put it on the top side."),
            "green block -> top side\n");
  EXPECT_EQ(reading("Grab the red and yellow blocks and stack them on the bottom side."),
            "red block -> bottom side\nyellow block -> red block\n");
}

TEST(InstructionReading, SwitchesRestsAndUntouchedObjects) {
  EXPECT_EQ(reading("Switch the red and blue blocks."),
            "red block -> right side\nblue block -> left side\n");
  EXPECT_EQ(reading("Put the blue block in the middle and stack the rest on it."),
            "blue block -> middle\nred block -> blue block\nyellow block -> red block\n"
            "green block -> yellow block\n");
  EXPECT_EQ(reading("Do not move the red block; put the green block on the top right corner."),
            "green block -> top right corner\n");
}

TEST(InstructionReading, PlacesBetweenBesideAndUnderObjects) {
  // world(): red on the left side, blue on the right side, yellow top side, green bottom side.
  EXPECT_EQ(reading("Place the green block between the red and the blue block."),
            "green block -> middle\n");
  EXPECT_EQ(reading("Put the green block to the left of the yellow block."),
            "green block -> top left corner\n");
  EXPECT_EQ(reading("Put the yellow block on the red block and the blue block under the red "
                    "block."),
            "yellow block -> red block\nred block -> blue block\n");
  EXPECT_EQ(reading("Place the yellow block between the top side and the blue block."),
            "error: I do not understand 'place the yellow block between the top side and the blue "
            "block'");
}

TEST(InstructionReading, ThemAfterAStackMovesTheStack) {
  EXPECT_EQ(reading("Put the red block on the blue block, and then put both of them on the "
                    "middle."),
            "red block -> blue block\nblue block -> middle\n");
  EXPECT_EQ(reading("Stack the blue block on the green block, then stack both on the red block."),
            "blue block -> green block\ngreen block -> red block\n");
}

TEST(InstructionReading, OneObjectPerSideOrCornerWithoutAQuantifierWord) {
  EXPECT_EQ(reading("Place each of the blocks on its own side."),
            "distinct: red block blue block yellow block green block among top side right side "
            "bottom side left side\n");
  EXPECT_EQ(reading("Put the red block on the middle; the others go on the corners."),
            "red block -> middle\ndistinct: blue block yellow block green block among top left "
            "corner top right corner bottom right corner bottom left corner\n");
}

TEST(InstructionReading, TowerLevelsSaidInOtherWords) {
  EXPECT_EQ(reading("Build a three-block tower on the left side: red bottom, blue middle, yellow "
                    "top."),
            "red block -> left side\nblue block -> red block\nyellow block -> blue block\n");
  EXPECT_EQ(reading("Stack the green block and the red block on the right side, the red one "
                    "underneath."),
            "red block -> right side\ngreen block -> red block\n");
  EXPECT_EQ(reading("Put all blocks except red and blue on the bottom side, stacked with green on "
                    "top."),
            "yellow block -> bottom side\ngreen block -> yellow block\n");
  EXPECT_EQ(reading("Arrange the red and green blocks in a column in the middle, with the green "
                    "one on the bottom."),
            "green block -> middle\nred block -> green block\n");
  EXPECT_EQ(reading("Move the green block to the left edge and then stack the red block on top."),
            "green block -> left side\nred block -> green block\n");
}

TEST(InstructionReading, GridPlacesBesideNamedPlacesAndObjects) {
  EXPECT_EQ(reading("Put the red block on the top left corner, the blue block on the corner to "
                    "its right, and the green block below the blue block."),
            "red block -> top left corner\nblue block -> top right corner\ngreen block -> right "
            "side\n");
  EXPECT_EQ(reading("Move the red block so that it sits on the bottom side."),
            "red block -> bottom side\n");
}

TEST(InstructionReading, AnObjectTheReadingLeavesOutMakesTheInstructionNotUnderstood) {
  EXPECT_EQ(reading("On the bottom side, place the red block, and on the top side, the blue "
                    "block."),
            "error: I do not understand 'place the red block on the bottom side, and on the top "
            "side, the blue block'");
  EXPECT_EQ(reading("Put the yellow block on the middle and the red and blue blocks on either "
                    "side of it."),
            "error: I do not understand 'put the yellow block on the middle and the red and blue "
            "blocks on either side of it'");
}

TEST(InstructionReading, APlaceNounOutsideEverySpotNamedIsNotUnderstood) {
  EXPECT_EQ(reading("Put the blue block on the inner side of the table."),
            "error: I do not understand 'put the blue block on the inner side of the table'");
  EXPECT_EQ(reading("Put the blue block on the topmost side and the red block on the left-hand "
                    "edge."),
            "blue block -> top side\nred block -> left side\n");
}

TEST(InstructionReading, ACornerByTheSideItIsOnAndItsEnd) {
  EXPECT_EQ(reading("Put the red block at the left end of the bottom side."),
            "red block -> bottom left corner\n");
  EXPECT_EQ(reading("Put the red block on the bottom side, to the right."),
            "red block -> bottom right corner\n");
  EXPECT_EQ(reading("Put the blue block in the top corner on the left."),
            "blue block -> top left corner\n");
}

TEST(InstructionReading, PlacesLeftToTheModelAreChosenAgainstTheWorld) {
  // world(): red on the left side, blue on the right side; every corner is free.
  EXPECT_EQ(reading("Put the red block and the blue block on opposite corners."),
            "red block -> top left corner\nblue block -> bottom right corner\n");
  EXPECT_EQ(reading("Put the blue block on a corner and the red block on the opposite corner."),
            "blue block -> top left corner\nred block -> bottom right corner\n");
  EXPECT_EQ(reading("Put the green block on the side adjacent to the top left corner."),
            "green block -> left side\n");
  EXPECT_EQ(reading("Put the green block on the corner adjacent to both the top side and the "
                    "right side."),
            "green block -> top right corner\n");
}

TEST(InstructionReading, PlacesFromTheLatestPlaceNamed) {
  EXPECT_EQ(reading("Put the yellow block on the top left corner and the green block on the "
                    "opposite one."),
            "yellow block -> top left corner\ngreen block -> bottom right corner\n");
  EXPECT_EQ(reading("Put the blue block on the top right corner and the red block on the next "
                    "corner to the left."),
            "blue block -> top right corner\nred block -> top left corner\n");
  EXPECT_EQ(reading("Move the blue block over to the bottom side and put the red block to the "
                    "right of the blue block."),
            "blue block -> bottom side\nred block -> bottom right corner\n");
  EXPECT_EQ(reading("Put the red block to the left of the middle."), "red block -> left side\n");
  // Two spots is the spot beside the spot beside it, not the spot beside it.
  EXPECT_EQ(reading("Place the blue block two spots to the left of the right side."),
            "blue block -> left side\n");
  EXPECT_EQ(reading("Place the blue block two spots to the left of the middle.")
                .rfind("error: I do not understand", 0),
            0u);
}

TEST(InstructionReading, AStackClauseWithACoordinatedPlacementAndToppings) {
  EXPECT_EQ(reading("Stack the red block on the blue block, and the green block on the top "
                    "side."),
            "red block -> blue block\ngreen block -> top side\n");
  EXPECT_EQ(reading("Put the green block at the centre and top it with the scarlet one."),
            "green block -> middle\nred block -> green block\n");
}

TEST(InstructionReading, NounsKnownForTheirColourNameTheColour) {
  EXPECT_EQ(reading("Put the lime cube on the top side and the tomato cube on it."),
            "green block -> top side\nred block -> green block\n");
  EXPECT_EQ(reading("Put the block the colour of a ripe banana on the middle."),
            "yellow block -> middle\n");
  EXPECT_EQ(reading("Put the wooden block on the middle."),
            "error: I do not understand 'wooden block'");
}

TEST(InstructionReading, TheStatedGoalReadsBackToTheSamePlacements) {
  const TextWorld w = world(
      "- red bowl: on living room table, top left corner. Reachable by robot1, robot2; graspable "
      "by robot1, robot2.\n");
  Lexicon lexicon;
  auto goal = parse_instruction(
      "Swap the red block and the blue block, put the yellow block in "
      "the red bowl and the others on separate corners.",
      w, lexicon);
  ASSERT_TRUE(goal) << goal.error().message;
  const std::string stated = stated_goal(*goal, w);
  EXPECT_EQ(stated.rfind("put the red block on the right side; put the blue block on the left "
                         "side; put the yellow block in the red bowl; put the green block on the ",
                         0),
            0u)
      << stated;
  auto again = parse_instruction(stated, w, lexicon);
  ASSERT_TRUE(again) << again.error().message;
  EXPECT_EQ(again->placements, resolve_goal(w, *goal));
}

TEST(InstructionReading, RowsColumnsAndTheCornerWhereTwoSidesMeet) {
  EXPECT_EQ(reading("Put the red block in the top row, in the middle."), "red block -> top side\n");
  EXPECT_EQ(reading("Put the red block at the bottom of the left column."),
            "red block -> bottom left corner\n");
  EXPECT_EQ(reading("Put the blue block at the right end of the middle row."),
            "blue block -> right side\n");
  EXPECT_EQ(reading("Put the green block in the corner where the top and right edges meet."),
            "green block -> top right corner\n");
  EXPECT_EQ(reading("Put the green block on the corner between the bottom side and the left side."),
            "green block -> bottom left corner\n");
  EXPECT_EQ(reading("Put the green block in the middle of the left edge."),
            "green block -> left side\n");
  EXPECT_EQ(reading("Put the green block on the side between the top left corner and the top "
                    "right corner."),
            "green block -> top side\n");
}

TEST(InstructionReading, CountedStepsAroundTheCorners) {
  EXPECT_EQ(reading("Put the red block on the second corner clockwise from the top left corner."),
            "red block -> bottom right corner\n");
  EXPECT_EQ(reading("Put the red block two corners counterclockwise from the top right corner."),
            "red block -> bottom left corner\n");
  EXPECT_EQ(reading("Put the red block on the top left corner and the blue block three corners "
                    "further clockwise."),
            "red block -> top left corner\nblue block -> bottom left corner\n");
  EXPECT_EQ(reading("Put the red block on the first corner counterclockwise from the bottom "
                    "right corner."),
            "red block -> top right corner\n");
}

TEST(InstructionReading, StepsInADirectionFromTheLatestPlace) {
  EXPECT_EQ(reading("Put the red block on the top left corner and the blue block one corner to "
                    "the right."),
            "red block -> top left corner\nblue block -> top right corner\n");
  EXPECT_EQ(reading("Put the red block on the top left corner and the blue block two spots down."),
            "red block -> top left corner\nblue block -> bottom left corner\n");
  EXPECT_EQ(reading("Put the green block two corners away from the top right corner."),
            "green block -> bottom left corner\n");
  EXPECT_EQ(reading("Put the green block in the middle of the right half of the table."),
            "green block -> right side\n");
}

TEST(InstructionReading, SpotsNearestToOrFarthestFromAPlace) {
  EXPECT_EQ(reading("Put the green block on the corner farthest from the top left corner."),
            "green block -> bottom right corner\n");
  // Two corners are nearest the yellow block's side: the model chooses a free one.
  EXPECT_EQ(reading("Put the red block on the corner closest to the yellow block."),
            "red block -> top left corner\n");
  EXPECT_EQ(reading("Put the green block on the side furthest away from the bottom right corner."),
            "green block -> top side\n");
}

TEST(InstructionReading, PlacesByLandmarkObjects) {
  EXPECT_EQ(reading("Put the green block in front of the yellow block."),
            "green block -> middle\n");
  EXPECT_EQ(reading("Put the red block behind the blue block."), "red block -> top right corner\n");
  EXPECT_EQ(reading("Put the green block just right of the red block."), "green block -> middle\n");
  // The other corner of the top side holds the bowl: the model chooses the free one.
  EXPECT_EQ(reading("Put the green block on the free corner of the top side.",
                    world(object("red bowl", "top left corner"))),
            "green block -> top right corner\n");
  EXPECT_EQ(reading("Put the blue block on the side the green block is on, and move the green "
                    "block to the middle."),
            "blue block -> bottom side\ngreen block -> middle\n");
  EXPECT_EQ(reading("Put the red block on the bottom left corner and the blue block on the corner "
                    "at the other end of the bottom side."),
            "red block -> bottom left corner\nblue block -> bottom right corner\n");
}

TEST(InstructionReading, TheRowOrColumnOfAnObject) {
  // The yellow block is on the top side.
  EXPECT_EQ(reading("Put the red block in the same row as the yellow block, on the right."),
            "red block -> top right corner\n");
  EXPECT_EQ(reading("Put the red block in the same column as the yellow block, at the bottom."),
            "red block -> bottom side\n");
  // "in line with" names no row or column: not read as a stack with the yellow block.
  EXPECT_EQ(reading("Put the red block in line with the yellow block, on the left side.")
                .rfind("error: I do not understand", 0),
            0u);
}

TEST(InstructionReading, APlaceThatCannotBeGroundedIsNotUnderstood) {
  // The yellow block is on a side: the spot opposite it is a side, not a corner.
  EXPECT_EQ(reading("Put the red block on the corner opposite the yellow block.")
                .rfind("error: I do not understand", 0),
            0u);
  // Parallel sides meet at no corner; a row without a place along it is no spot.
  EXPECT_EQ(reading("Put the red block on the corner where the top and bottom sides meet.")
                .rfind("error: I do not understand", 0),
            0u);
  EXPECT_EQ(reading("Put the red block in the top row.").rfind("error: I do not understand", 0),
            0u);
}

/// Environment A with the blue block on the red block on the left side, the yellow block on the
/// top side and the green block on the bottom side.
TextWorld world_with_a_stack() {
  const std::string text =
      "Environment A.\nAreas:\n" + kTable +
      "Robots:\n- robot1: robot arm at the living room table, base at (-0.35, -0.55) m, reach "
      "1.10 m. It can grasp objects of any colour.\nObjects:\n" +
      object("red block", "left side") +
      "- blue block: on red block. Reachable by robot1; graspable by robot1.\n" +
      object("yellow block", "top side") + object("green block", "bottom side");
  auto parsed = parse_world_text(text);
  EXPECT_TRUE(parsed) << (parsed ? "" : parsed.error().message);
  return *parsed;
}

TEST(InstructionReading, StacksAndWhatStandsOnAPlace) {
  // What stands on a spot is the support, not the spot (the blue block is on the right side).
  EXPECT_EQ(reading("Put the green block on top of the block on the right side."),
            "green block -> blue block\n");
  EXPECT_EQ(reading("Stack the yellow block on whichever block sits in the left side."),
            "yellow block -> red block\n");
  EXPECT_EQ(reading("Move the block on the top side to the middle."), "yellow block -> middle\n");
  // What stands beside an object (the blue block is right of the middle, which is empty).
  EXPECT_EQ(reading("Put the green block on the block to the right of the yellow block.")
                .rfind("error: I do not understand 'the block", 0),
            0u);
  EXPECT_EQ(reading("Put the yellow block on the block left of the blue block.",
                    world(object("red bowl", "middle"))),
            "yellow block -> red bowl\n");
  // A stack named by its place, or the world's one stack: its top is the support.
  const TextWorld stacked = world_with_a_stack();
  EXPECT_EQ(reading("Put the green block on the stack on the left side.", stacked),
            "green block -> blue block\n");
  EXPECT_EQ(reading("Put the yellow block on top of the tower.", stacked),
            "yellow block -> blue block\n");
  EXPECT_EQ(reading("Take the top block off the pile on the left side and put it on the middle.",
                    stacked),
            "blue block -> middle\n");
  // As a landmark the stack is where it stands.
  EXPECT_EQ(reading("Place the green block one spot to the right of the stack.", stacked),
            "green block -> middle\n");
  EXPECT_EQ(reading("Put the yellow block on the red block's stack.", stacked),
            "yellow block -> blue block\n");
  EXPECT_EQ(reading("Place the yellow block on the block sitting on the red block.", stacked),
            "yellow block -> blue block\n");
  EXPECT_EQ(reading("Put the yellow block on the block under the blue block.", stacked),
            "yellow block -> red block\n");
  EXPECT_EQ(reading("Put the yellow block on the block above the red block.", stacked),
            "yellow block -> blue block\n");
  EXPECT_EQ(reading("Put the green block on top of the left stack.", stacked),
            "green block -> blue block\n");
  EXPECT_EQ(reading("Put the green block beside the left stack, on its right.", stacked),
            "green block -> middle\n");
  // A stack the instruction builds, where its base stands.
  EXPECT_EQ(reading("Stack the blue block on the yellow block where it stands, and put the green "
                    "block on the side opposite the stack."),
            "blue block -> yellow block\ngreen block -> bottom side\n");
}

TEST(InstructionReading, AStackOrSupportThatCannotBeGroundedIsNotUnderstood) {
  // Nothing stands in the top left corner; the world has no stack.
  EXPECT_EQ(reading("Put the green block on the block in the top left corner."),
            "error: I do not understand 'the block in the top left corner'");
  EXPECT_EQ(
      reading("Put the green block on top of the tower.").rfind("error: I do not understand", 0),
      0u);
}

TEST(InstructionReading, OnePlaceSharedByTargetsInTwoAreas) {
  const std::string text =
      "Environment C.\nAreas:\n" + kTable + kKitchenAndRobots + object("red block", "left side") +
      "- blue block: on kitchen counter, middle. Reachable by robot3; graspable by robot3.\n";
  auto w = parse_world_text(text);
  ASSERT_TRUE(w) << w.error().message;
  Lexicon lexicon;
  for (const std::string instruction :
       {"Put the red block on the kitchen counter and the blue block on the living room table, "
        "both on the top right corner.",
        "Place the red block on the counter and the blue block on the table, each in the top right "
        "corner."}) {
    auto goal = parse_instruction(instruction, *w, lexicon);
    ASSERT_TRUE(goal) << goal.error().message;
    ASSERT_EQ(goal->placements.size(), 2u) << instruction;
    EXPECT_EQ(goal->placements[0].object, "red block");
    EXPECT_EQ(goal->placements[0].target.area, "kitchen counter") << instruction;
    EXPECT_EQ(goal->placements[0].target.name, "top right corner") << instruction;
    EXPECT_EQ(goal->placements[1].object, "blue block");
    EXPECT_EQ(goal->placements[1].target.area, "living room table") << instruction;
    EXPECT_EQ(goal->placements[1].target.name, "top right corner") << instruction;
  }
  // A placement to an area, then one to a spot of the other area: two placements (before, "put
  // A and B" on the spot).
  auto goal = parse_instruction(
      "Put the red block on the kitchen counter and the blue block on the bottom left corner of "
      "the living room table.",
      *w, lexicon);
  ASSERT_TRUE(goal) << goal.error().message;
  ASSERT_EQ(goal->placements.size(), 2u);
  EXPECT_EQ(goal->placements[0].object, "red block");
  EXPECT_EQ(goal->placements[0].target.kind, Target::Kind::room);
  EXPECT_EQ(goal->placements[0].target.name, "kitchen");
  EXPECT_EQ(goal->placements[1].object, "blue block");
  EXPECT_EQ(goal->placements[1].target.area, "living room table");
  EXPECT_EQ(goal->placements[1].target.name, "bottom left corner");
}

TEST(InstructionReading, ASideFollowedByAnotherWholeSpotIsTwoPlaces) {
  EXPECT_EQ(reading("Move the red block from the left side to the top right corner."),
            "red block -> top right corner\n");
  EXPECT_EQ(reading("Move the block on the right side to the top side."),
            "blue block -> top side\n");
  EXPECT_EQ(reading("Put the red block on the bottom side, to the right."),
            "red block -> bottom right corner\n");
}

TEST(InstructionReading, GridCellsByRowAndColumnWords) {
  EXPECT_EQ(reading("Put the red block on the bottom middle."), "red block -> bottom side\n");
  EXPECT_EQ(reading("Put the blue block on the centre-left square."), "blue block -> left side\n");
  EXPECT_EQ(reading("Put the green block at the top middle of the table."),
            "green block -> top side\n");
}

TEST(InstructionReading, AFreePlaceSaidAloneIsOneWhereNothingStands) {
  // Every side holds a block (the red block's own side is not empty): not grounded.
  EXPECT_EQ(reading("Put the red block on the empty side."),
            "error: I do not understand 'the empty side'");
  EXPECT_EQ(reading("Put the red block on a free corner."), "red block -> top left corner\n");
}

TEST(InstructionReading, ExchangesAndPlacesAsTheSubjectOfTheirClause) {
  EXPECT_EQ(reading("The red and blue blocks should change places."),
            "red block -> right side\nblue block -> left side\n");
  EXPECT_EQ(reading("The middle should get the yellow block."), "yellow block -> middle\n");
}

TEST(InstructionReading, NegationsAndExceptionsInOtherWords) {
  EXPECT_EQ(reading("Put the blocks that are neither red nor blue on the two top corners."),
            "distinct: yellow block green block among top left corner top right corner\n");
  EXPECT_EQ(reading("Put the block that is not red, blue or yellow in the middle."),
            "green block -> middle\n");
  // One block named where three are left: not grounded.
  EXPECT_EQ(reading("Put the block that is not red in the middle."),
            "error: I do not understand 'the block that is not red'");
  EXPECT_EQ(reading("Put all but the green block on different corners."),
            "distinct: red block blue block yellow block among top left corner top right corner "
            "bottom right corner bottom left corner\n");
  EXPECT_EQ(reading("Put the non-red blocks on separate corners."),
            "distinct: blue block yellow block green block among top left corner top right "
            "corner bottom right corner bottom left corner\n");
}

TEST(InstructionReading, ObjectsByWhereTheyAreNowAndWhatOccupiesAPlace) {
  EXPECT_EQ(reading("Move the block that is currently on the right side to the middle."),
            "blue block -> middle\n");
  EXPECT_EQ(reading("Put the red block on a free corner, then move the block that's located on "
                    "the top side to the middle."),
            "red block -> top left corner\nyellow block -> middle\n");
  EXPECT_EQ(reading("Move the yellow block to the middle and put the red block on the spot that "
                    "was occupied by the yellow block."),
            "yellow block -> middle\nred block -> top side\n");
}

TEST(InstructionReading, ObjectsByTheOutermostColumnOrTheSpotTheyAreNearest) {
  // Red on the left side and blue on the right side are alone in their columns.
  EXPECT_EQ(reading("Put the leftmost block on the top right corner."),
            "red block -> top right corner\n");
  EXPECT_EQ(reading("Move the block farthest to the right to the bottom left corner."),
            "blue block -> bottom left corner\n");
  // The one block whose stack stands nearest a spot (here on it).
  EXPECT_EQ(reading("Put the block closest to the right side in the middle."),
            "blue block -> middle\n");
  // Two blocks in the left column: no one block is the leftmost.
  const std::string tied =
      "Environment A.\nAreas:\n" + kTable +
      "Robots:\n- robot1: robot arm at the living room "
      "table, base at (-0.35, -0.55) m, reach 1.10 m. It can grasp objects of any colour.\n"
      "Objects:\n" +
      object("red block", "left side") + object("blue block", "top left corner") +
      object("yellow block", "middle") + object("green block", "bottom side");
  auto two_left = parse_world_text(tied);
  ASSERT_TRUE(two_left);
  EXPECT_EQ(reading("Put the leftmost block on the top right corner.", *two_left),
            "error: I do not understand 'the left block'");
  EXPECT_EQ(reading("Put the rightmost block on the top right corner.", *two_left),
            "error: I do not understand 'the right block'");
  // A block on the spot itself is nearest to it.
  EXPECT_EQ(reading("Put the block nearest to the top left corner on the bottom right corner.",
                    *two_left),
            "blue block -> bottom right corner\n");
  // The blue block and the yellow block are equally near the top side: not one block.
  EXPECT_EQ(reading("Put the block nearest to the top side on the bottom right corner.", *two_left)
                .rfind("error: I do not understand", 0),
            0u);
}

TEST(InstructionReading, ObjectsByWhatTheyLookLike) {
  EXPECT_EQ(reading("Put the block that looks like a banana on the top left corner."),
            "yellow block -> top left corner\n");
  EXPECT_EQ(reading("Put the block resembling the sky in the middle and the grass-like block "
                    "on it."),
            "blue block -> middle\ngreen block -> blue block\n");
  // A thing without a colour in the lexicon does not describe a block.
  EXPECT_EQ(reading("Put the block that looks like a chair on the left side.").rfind("error: ", 0),
            0u);
}

TEST(InstructionReading, LevelsAndStacksSaidInOtherWords) {
  EXPECT_EQ(reading("Build a tower in the middle: the green block at the bottom, the red block in "
                    "the middle and the blue block on top."),
            "green block -> middle\nred block -> green block\nblue block -> red block\n");
  EXPECT_EQ(reading("Put the red and yellow blocks on the top left corner, one on top of the "
                    "other, with the yellow one underneath."),
            "yellow block -> top left corner\nred block -> yellow block\n");
  EXPECT_EQ(reading("Stack the red and blue blocks in the middle with blue under red."),
            "blue block -> middle\nred block -> blue block\n");
  EXPECT_EQ(reading("Put the red block in the middle, with the blue block on top."),
            "red block -> middle\nblue block -> red block\n");
}

TEST(InstructionReading, WhatStaysWhatIsTakenUpAndCountedObjects) {
  EXPECT_EQ(reading("Put the red block on the top left corner. The blue block stays where it is."),
            "red block -> top left corner\n");
  EXPECT_EQ(reading("Put the red block on the top left corner, leaving the others where they are."),
            "red block -> top left corner\n");
  EXPECT_EQ(reading("Grab the four blocks and put them on different corners."),
            "distinct: red block blue block yellow block green block among top left corner top "
            "right corner bottom right corner bottom left corner\n");
  // Only an object phrase is taken up: "take A to S and put it on B" keeps its place words.
  EXPECT_EQ(reading("Take the red block to the middle and put it on the blue block."),
            "red block -> blue block\n");
  EXPECT_EQ(reading("Put the warm ones on the two left corners."),
            "distinct: red block yellow block among top left corner bottom left corner\n");
  // "a" is no colour (WordNet's noun "a" is a blood group with red cells in its gloss).
  EXPECT_EQ(reading("Put a block on the top left corner.").rfind("error: ", 0), 0u);
}

TEST(InstructionReading, ACornerGroupWithACoordinatedPlacementAfterIt) {
  EXPECT_EQ(reading("Put the red and blue blocks on different corners and the green block in the "
                    "middle."),
            "green block -> middle\ndistinct: red block blue block among top left corner top right "
            "corner bottom right corner bottom left corner\n");
}

TEST(InstructionReading, ReferencesToWhatTheTextPutsSomewhere) {
  const TextWorld w = world(
      "- green bowl: on living room table, top left corner. Reachable by robot1, robot2; "
      "graspable by robot1, robot2.\n- yellow bowl: on living room table, bottom right corner. "
      "Reachable by robot1, robot2; graspable by robot1, robot2.\n");
  EXPECT_EQ(reading("Put the red and blue blocks into the green and yellow bowls respectively.", w),
            "red block -> green bowl\nblue block -> yellow bowl\n");
  EXPECT_EQ(reading("Swap the red and blue blocks and put the green block on whichever of them "
                    "ends up on the left side."),
            "red block -> right side\nblue block -> left side\ngreen block -> blue block\n");
  EXPECT_EQ(reading("Put the red block on the top left corner and the green block on the corner "
                    "next to it along the left edge."),
            "red block -> top left corner\ngreen block -> bottom left corner\n");
  EXPECT_EQ(reading("Moving counterclockwise from the top right one, put the red, blue and green "
                    "blocks on the corners in that order."),
            "red block -> top right corner\nblue block -> top left corner\ngreen block -> bottom "
            "left corner\n");
}

TEST(SymbolicPlan, ABowlOnAShelfNoArmReachesComesToTheTableAndOffItsHandoverBeforeItIsFilled) {
  const std::string text = environment_b_text(
      object("red block", "bottom right corner") +
      "- blue block: on shelf, shelf left. No arm can reach it; a mobile robot must bring it.\n"
      "- red bowl: on shelf, shelf middle. No arm can reach it; a mobile robot must bring it.\n");
  auto w = parse_world_text(text);
  ASSERT_TRUE(w) << w.error().message;
  Lexicon lexicon;
  auto goal =
      parse_instruction("Put the red block and the blue block in the red bowl.", *w, lexicon);
  ASSERT_TRUE(goal) << goal.error().message;
  auto plan = derive_skill_list(*w, resolve_goal(*w, *goal));
  ASSERT_TRUE(plan);
  std::vector<std::string> skills;
  for (const auto& skill : *plan) skills.push_back(skill.text());
  // The bowl is brought first and leaves the handover spot, which the blue block's transport
  // needs, before the red block goes in.
  ASSERT_GE(skills.size(), 4u);
  EXPECT_EQ(skills[0], "transport(red bowl, living room table)");
  EXPECT_EQ(skills[1].rfind("pick_and_place(red bowl, ", 0), 0u) << skills[1];
  EXPECT_EQ(skills[1].find("handover"), std::string::npos) << skills[1];
  EXPECT_NE(std::find(skills.begin(), skills.end(), "pick_and_place(red block, red bowl)"),
            skills.end());
  EXPECT_NE(std::find(skills.begin(), skills.end(), "pick_and_place(blue block, red bowl)"),
            skills.end());
}

/// Environment A with two bowls in opposite corners and the four blocks around them.
TextWorld bowls_world() {
  const std::string text =
      "Environment A.\nAreas:\n" + kTable +
      "Robots:\n- robot1: robot arm at the living room table, base at (-0.35, -0.55) m, reach "
      "1.10 m. It can grasp objects of any colour.\n"
      "Objects:\n" +
      object("red bowl", "top left corner") + object("blue bowl", "bottom right corner") +
      object("red block", "top side") + object("blue block", "bottom side") +
      object("yellow block", "bottom left corner") + object("green block", "right side");
  auto parsed = parse_world_text(text);
  EXPECT_TRUE(parsed) << (parsed ? "" : parsed.error().message);
  return *parsed;
}

TEST(InstructionReading, ObjectsByTheirRelationToAnotherObject) {
  const TextWorld w = bowls_world();
  // Beside the red bowl only the top side holds a block.
  EXPECT_EQ(reading("Put the block next to the red bowl in the blue bowl.", w),
            "red block -> blue bowl\n");
  EXPECT_EQ(reading("Put the block opposite the red block on the top right corner.", w),
            "blue block -> top right corner\n");
  EXPECT_EQ(reading("Move the block farthest from the blue bowl into it.", w),
            "red block -> blue bowl\n");
  // "it" in the clause of the described block is the landmark, not the block itself.
  EXPECT_EQ(reading("The block closest to the red bowl goes into it.", w),
            "red block -> red bowl\n");
  EXPECT_EQ(reading("Put the block between the yellow block and the blue bowl on the top right "
                    "corner.",
                    w),
            "blue block -> top right corner\n");
  // The blue block and the green block are equally near the blue bowl: not one block.
  EXPECT_EQ(reading("Put the block nearest to the blue bowl in the red bowl.", w)
                .rfind("error: I do not understand", 0),
            0u);
  EXPECT_EQ(
      reading("Put the green block in the red bowl and the yellow block in the other one.", w),
      "green block -> red bowl\nyellow block -> blue bowl\n");
  EXPECT_EQ(reading("Put the yellow block in the bowl that isn't red.", w),
            "yellow block -> blue bowl\n");
  EXPECT_EQ(reading("Drop the blocks on the bottom corners into the red bowl.", w),
            "yellow block -> red bowl\n");
  EXPECT_EQ(reading("Put the block that has the same colour as the sky in the red bowl.", w),
            "blue block -> red bowl\n");
  // Where it stood when the instruction was given, not where the text puts something.
  EXPECT_EQ(reading("Move the green block to the top side and put the block that used to be on "
                    "the top side on the middle.",
                    w),
            "green block -> top side\nred block -> middle\n");
  // A corner holding a block, then the corner it goes to: two spots, not one.
  EXPECT_EQ(reading("Put the block in the bottom left corner on the top right corner.", w),
            "yellow block -> top right corner\n");
}

TEST(InstructionReading, PlacesNextToAnObjectAndTheOtherSpotOfAKind) {
  EXPECT_EQ(reading("Put the red block on the top left corner and the blue block on the other top "
                    "corner."),
            "red block -> top left corner\nblue block -> top right corner\n");
  // The red block stands on the left side.
  EXPECT_EQ(reading("Move the red block to the other side of the table."),
            "red block -> right side\n");
  EXPECT_EQ(reading("Put the red block on the opposite side from the yellow block."),
            "red block -> bottom side\n");
  // Beside the green block (bottom side): a free spot along its row or column.
  EXPECT_EQ(reading("Please set the yellow block down next to the green block."),
            "yellow block -> bottom left corner\n");
  EXPECT_EQ(reading("The yellow block should be placed beside the green block."),
            "yellow block -> bottom left corner\n");
}

TEST(InstructionReading, ObjectsByTheirOrderAlongARowTheTextIntroduces) {
  const std::string text =
      "Environment A.\nAreas:\n" + kTable +
      "Robots:\n- robot1: robot arm at the living room table, base at (-0.35, -0.55) m, reach "
      "1.10 m. It can grasp objects of any colour.\n"
      "Objects:\n" +
      object("blue block", "bottom left corner") + object("red block", "bottom side") +
      object("green block", "bottom right corner") + object("yellow block", "middle");
  auto w = parse_world_text(text);
  ASSERT_TRUE(w);
  EXPECT_EQ(reading("Along the bottom edge of the table there are three blocks in a row. Move the "
                    "second one from the left to the top side, and put the rightmost one on top "
                    "of it.",
                    *w),
            "red block -> top side\ngreen block -> red block\n");
  EXPECT_EQ(reading("Along the bottom side there are three blocks in a row. Put the first one "
                    "from the right on the top left corner.",
                    *w),
            "green block -> top left corner\n");
  // The count said is not the world's: not understood.
  EXPECT_EQ(reading("Along the bottom side there are two blocks in a row. Put the first one on "
                    "the top side.",
                    *w)
                .rfind("error: ", 0),
            0u);
}

TEST(InstructionReading, TowerLevelsListedInAnyOrder) {
  EXPECT_EQ(reading("Build a stack in the middle: the red block on top, the green block beneath "
                    "it, and the blue block at the very bottom."),
            "blue block -> middle\ngreen block -> blue block\nred block -> green block\n");
  EXPECT_EQ(reading("Stack every block on the top side, going from yellow at the base up through "
                    "green and red to blue at the top."),
            "yellow block -> top side\ngreen block -> yellow block\nred block -> green block\n"
            "blue block -> red block\n");
  EXPECT_EQ(reading("The blue block should end up on the middle, with the red block stacked on "
                    "it."),
            "blue block -> middle\nred block -> blue block\n");
  EXPECT_EQ(reading("Put the red block on top of the green block so that the two of them form a "
                    "tower on the top right corner."),
            "green block -> top right corner\nred block -> green block\n");
}

TEST(InstructionReading, FrontedPlacesBeforeAnyVerbAndClause) {
  EXPECT_EQ(reading("On the top right corner, set the blue block on the red block."),
            "blue block -> red block\nred block -> top right corner\n");
  // After "and", and only the first verb's objects go to the fronted place.
  EXPECT_EQ(reading("Put the red block on the left side, and in the middle stack the green block "
                    "on the yellow block."),
            "red block -> left side\nyellow block -> middle\ngreen block -> yellow block\n");
  EXPECT_EQ(reading("In the middle, place the red block and stack the green block on it."),
            "red block -> middle\ngreen block -> red block\n");
  EXPECT_EQ(reading("On the bottom side put the blue block with the yellow block on top of it."),
            "blue block -> bottom side\nyellow block -> blue block\n");
  // A place the relative places name only later in the reading.
  EXPECT_EQ(reading("In the corner diagonally across from the top left corner, place the green "
                    "block on the red block."),
            "green block -> red block\nred block -> bottom right corner\n");
}

TEST(InstructionReading, StacksSaidWithTheSubjectFirstOrAsAListThenOnIt) {
  EXPECT_EQ(reading("The yellow block goes on the top right corner with the blue block stacked "
                    "on it."),
            "yellow block -> top right corner\nblue block -> yellow block\n");
  // "it" is the first level when the stack's place ends the clause.
  EXPECT_EQ(reading("Heap the green block and then the red one on it on the bottom left corner."),
            "green block -> bottom left corner\nred block -> green block\n");
  EXPECT_EQ(reading("Using all four blocks, make a tower on the right side: yellow at the bottom, "
                    "then green, then blue, and red on top."),
            "yellow block -> right side\ngreen block -> yellow block\nblue block -> green block\n"
            "red block -> blue block\n");
}

TEST(InstructionReading, CoordinatedSubjectsAndCountedRemainders) {
  const TextWorld w = bowls_world();
  EXPECT_EQ(reading("The yellow block goes to the top right corner, and both the red and the "
                    "green block belong in the blue bowl.",
                    w),
            "yellow block -> top right corner\nred block -> blue bowl\ngreen block -> blue bowl\n");
  EXPECT_EQ(reading("Keep the yellow block where it is and send each of the other three blocks "
                    "to its own corner."),
            "distinct: red block blue block green block among top left corner top right corner "
            "bottom right corner bottom left corner\n");
  EXPECT_EQ(reading("Put the red block in the middle and the blue block on the top side, and "
                    "leave the other two blocks where they are."),
            "red block -> middle\nblue block -> top side\n");
  // A count that is not the number left is not guessed.
  EXPECT_EQ(reading("Put the red block in the middle and the other two blocks on the corners."),
            "error: I do not understand 'the other two blocks'");
}

TEST(InstructionReading, ExceptionsOrdersAndPlacesInOtherWords) {
  EXPECT_EQ(reading("Put the green block on whichever top corner is not the top left one."),
            "green block -> top right corner\n");
  EXPECT_EQ(reading("Set the warm blocks on the two left corners; the order doesn't matter."),
            "distinct: red block yellow block among top left corner bottom left corner\n");
  EXPECT_EQ(reading("Apart from the blue block, pile the blocks on the middle in alphabetical "
                    "order of their colours from the bottom."),
            "green block -> middle\nred block -> green block\nyellow block -> red block\n");
  EXPECT_EQ(reading("Move the block whose colour matches a lemon to the middle."),
            "yellow block -> middle\n");
  EXPECT_EQ(reading("Put the blue block and the green block on the top and bottom sides, "
                    "respectively."),
            "blue block -> top side\ngreen block -> bottom side\n");
  EXPECT_EQ(reading("Put the red block and the yellow block on the top left and bottom right "
                    "corners, respectively."),
            "red block -> top left corner\nyellow block -> bottom right corner\n");
}

TEST(InstructionReading, DigitsListsInThisOrderAndPairedPlaces) {
  EXPECT_EQ(
      reading("Stack all 4 blocks on the left side, bottom to top: blue, yellow, red, green."),
      "blue block -> left side\nyellow block -> blue block\nred block -> yellow block\n"
      "green block -> red block\n");
  EXPECT_EQ(reading("Lay the blocks out counterclockwise from the bottom right corner, in this "
                    "order: green, red, blue, yellow."),
            "green block -> bottom right corner\nred block -> top right corner\n"
            "blue block -> top left corner\nyellow block -> bottom left corner\n");
  // Two objects and two places without "respectively": one each, in the order said.
  EXPECT_EQ(reading("Move the green block and the red block to the top side and the middle."),
            "green block -> top side\nred block -> middle\n");
  EXPECT_EQ(reading("Set the blue block on the top left corner and the yellow block on the top "
                    "side, beside it."),
            "blue block -> top left corner\nyellow block -> top side\n");
}

TEST(InstructionReading, StackDescriptionsBowlsByPlaceAndTheOtherCorner) {
  EXPECT_EQ(reading("The green block should be at the bottom of a tower with the blue block above "
                    "it and the red block at the top, in the middle."),
            "green block -> middle\nblue block -> green block\nred block -> blue block\n");
  EXPECT_EQ(reading("Stack the blocks other than the red one on the right side, sorted "
                    "alphabetically by colour from the bottom."),
            "blue block -> right side\ngreen block -> blue block\nyellow block -> green block\n");
  EXPECT_EQ(reading("Put the red block on the top corner other than the top right one, and the "
                    "blue block on the corner directly below that."),
            "red block -> top left corner\nblue block -> bottom left corner\n");
  const TextWorld w = bowls_world();
  // The bowl the text has just put on the right side.
  EXPECT_EQ(reading("Move the blue bowl to the right side and put the yellow block into the right "
                    "bowl.",
                    w),
            "blue bowl -> right side\nyellow block -> blue bowl\n");
}

TEST(InstructionReading, NegatedOrdersStayOrAreNotUnderstood) {
  EXPECT_EQ(reading("Do not move the blue block; put the other blocks on three different corners."),
            "distinct: red block yellow block green block among top left corner top right corner "
            "bottom right corner bottom left corner\n");
  // What must not happen is no goal the model can plan for: said so, never dropped.
  EXPECT_TRUE(reading("Put the red block in the middle, but never put the green block on a corner.")
                  .starts_with("error: I do not understand 'never put the green block"));
  EXPECT_EQ(reading("The yellow block must not end up on the top side; move it to the middle."),
            "error: I do not understand 'must not end up on the top side'");
}

TEST(InstructionReading, InvertedSubjectsPilesOfAWithBAndTheBaseSaidLast) {
  EXPECT_EQ(reading("On the top right corner goes the green block, on the middle the red block."),
            "green block -> top right corner\nred block -> middle\n");
  EXPECT_EQ(reading("Build a tower of the yellow block with the red block on it."),
            "red block -> yellow block\n");
  EXPECT_EQ(reading("Stack the red block on the green block and the blue block on the red block, "
                    "with the green block on the top left corner."),
            "green block -> top left corner\nred block -> green block\nblue block -> red block\n");
  EXPECT_EQ(
      reading("Put the blue block on the top side, while the green block goes to the middle."),
      "blue block -> top side\ngreen block -> middle\n");
}

TEST(InstructionReading, PlacesByTheTablesSidesAndOneCornerFromAnother) {
  EXPECT_EQ(reading("Move the green block to the top side of the table and the red block to its "
                    "bottom side."),
            "green block -> top side\nred block -> bottom side\n");
  EXPECT_EQ(reading("Move the yellow block one corner counterclockwise from the top right corner."),
            "yellow block -> top left corner\n");
  EXPECT_EQ(reading("Move the yellow block one corner to the right of the bottom left corner."),
            "yellow block -> bottom right corner\n");
  EXPECT_EQ(reading("Put the blue block on the top right corner, which is opposite the bottom left "
                    "corner, and the red block on it."),
            "blue block -> top right corner\nred block -> blue block\n");
}

TEST(InstructionReading, ABareBowlAmongSeveralIsTheLatestNamedAndDropIn) {
  const TextWorld w = bowls_world();
  EXPECT_EQ(reading("Put the green block in the red bowl and slide the bowl to the middle.", w),
            "green block -> red bowl\nred bowl -> middle\n");
  EXPECT_EQ(reading("Move the blue bowl to the top side and drop the yellow and red blocks in.", w),
            "blue bowl -> top side\nyellow block -> blue bowl\nred block -> blue bowl\n");
  // Nothing named before: not guessed.
  EXPECT_TRUE(reading("Put the green block in the bowl.", w).starts_with("error: "));
}

TEST(InstructionReading, RowsAlongAnEdgeBetweenThemAndTowersFromSomeBlocks) {
  EXPECT_EQ(reading("Line up the green, blue and red blocks from right to left along the bottom "
                    "edge."),
            "green block -> bottom right corner\nblue block -> bottom side\nred block -> bottom "
            "left corner\n");
  // Two blocks do not fill a row of three spots: not guessed.
  EXPECT_TRUE(reading("Line up the green and blue blocks along the bottom edge.")
                  .starts_with("error: I do not understand"));
  EXPECT_EQ(reading("Put the red block on the top side and the blue block on the bottom side, then "
                    "set the green block halfway between them."),
            "red block -> top side\nblue block -> bottom side\ngreen block -> middle\n");
  EXPECT_EQ(reading("Build a tower on the left side out of the blocks other than the yellow one, "
                    "starting with green at the bottom, then red, and blue last."),
            "green block -> left side\nred block -> green block\nblue block -> red block\n");
}

TEST(InstructionReading, OrdersThatDoNotMatterAndBowlsByColourOrReference) {
  // A choice read without its objects is not understood (never an empty, "done" plan).
  EXPECT_TRUE(reading("Put the two on the top corners.").starts_with("error: "));
  EXPECT_EQ(
      reading("The two blocks of cool colours go on the left corners; which one goes on which "
              "corner doesn't matter."),
      "distinct: blue block green block among top left corner bottom left corner\n");
  const TextWorld w = bowls_world();
  EXPECT_EQ(reading("Sort the red and blue blocks into the bowls by colour.", w),
            reading("Put each of the red and blue blocks into the bowl of the same colour.", w));
  EXPECT_EQ(
      reading("Move the red bowl to the middle, then drop the green block into that bowl.", w),
      "red bowl -> middle\ngreen block -> red bowl\n");
  EXPECT_EQ(reading("Move the red bowl to the middle and put the green block where the red bowl "
                    "used to be.",
                    w),
            "red bowl -> middle\ngreen block -> top left corner\n");
  EXPECT_EQ(reading("The green and yellow blocks go to the top right and bottom right corners, in "
                    "that order."),
            "green block -> top right corner\nyellow block -> bottom right corner\n");
}

TEST(InstructionReading, ListMarkersPoliteOpenersAndAdverbsFrameTheOrder) {
  EXPECT_EQ(reading("1. Set the crimson cube in the top right corner. 2. Put the navy cube on it."),
            "red block -> top right corner\nblue block -> red block\n");
  EXPECT_EQ(reading("Go ahead and put the yellow block on the green block, and then set the red "
                    "block down on the top side!"),
            "yellow block -> green block\nred block -> top side\n");
  // Was read as four blocks on separate corners: "swiftly put" did not start a clause.
  EXPECT_EQ(reading("Neatly stack the yellow block on the green block in the middle, then swiftly "
                    "put the red and blue blocks on two separate corners."),
            "green block -> middle\nyellow block -> green block\ndistinct: red block blue block "
            "among top left corner top right corner bottom right corner bottom left corner\n");
  // "first" said after its clause is a sequence word, not a place ("above").
  EXPECT_EQ(reading("Put the green block on the top side first, and then put the red block on it."),
            "green block -> top side\nred block -> green block\n");
  // A polite frame does not make an unknown object known.
  EXPECT_TRUE(
      reading("Could you please put the purple block in the middle?").starts_with("error: "));
}

TEST(InstructionReading, LevelsSaidAgainstOtherLevels) {
  EXPECT_EQ(reading("Pile the blocks on the right side so that red is lowest, green is right above "
                    "red, blue is on the green one and yellow is highest."),
            "red block -> right side\ngreen block -> red block\nblue block -> green block\nyellow "
            "block -> blue block\n");
  EXPECT_EQ(reading("Make a pile in the middle so that the blue one is at the base, the red one "
                    "sits above the blue one and the green one is above the red one."),
            "blue block -> middle\nred block -> blue block\ngreen block -> red block\n");
  // Levels in parentheses: the middle level was read as the middle spot, all four stacked there.
  EXPECT_EQ(reading("Build a pile on the left side (green at the base, yellow in the middle, red "
                    "at the top) and put the blue block in the middle."),
            "green block -> left side\nyellow block -> green block\nred block -> yellow "
            "block\nblue block -> middle\n");
  // Levels listed from one end in a clause of their own.
  EXPECT_EQ(reading("Make a single pile on the bottom side; seen from top to bottom it should be "
                    "red, yellow, blue."),
            "blue block -> bottom side\nyellow block -> blue block\nred block -> yellow block\n");
  // Two orders fit: not understood, not one of them guessed.
  EXPECT_TRUE(reading("Stack the four blocks on the left side so that red is above blue and green "
                      "is above yellow.")
                  .starts_with("error: "));
}

TEST(InstructionReading, TheFinalSceneSaidOfPlacesAndStacks) {
  // Was read as the two blocks on two corners ("two" counted corners).
  EXPECT_EQ(reading("When you are finished, the bottom left corner should have a tower of two "
                    "blocks, green at the bottom and yellow on top."),
            "green block -> bottom left corner\nyellow block -> green block\n");
  EXPECT_EQ(reading("At the end, the blue block should be on the bottom right corner."),
            "blue block -> bottom right corner\n");
  EXPECT_EQ(reading("Once everything is finished, the left side should have the yellow block at "
                    "the bottom and the blue block on top."),
            "yellow block -> left side\nblue block -> yellow block\n");
  EXPECT_EQ(reading("I need a tower on the bottom side, green on the bottom and red on top, plus "
                    "the blue block in the middle."),
            "green block -> bottom side\nred block -> green block\nblue block -> middle\n");
}

TEST(InstructionReading, CountedOthersBeforeCornersInvertedSubjectsAndFrontedSpots) {
  EXPECT_EQ(
      reading("Put the red block in the middle and move the other three to separate corners."),
      "red block -> middle\ndistinct: blue block yellow block green block among top left "
      "corner top right corner bottom right corner bottom left corner\n");
  // The corner before the bottom right one going counterclockwise is the one after it clockwise.
  EXPECT_EQ(reading("Put the green block on the corner that comes just before the bottom right "
                    "corner going counterclockwise."),
            "green block -> bottom left corner\n");
  EXPECT_EQ(reading("Into the bowl go the blue and green blocks.",
                    world(object("red bowl", "top left corner"))),
            "blue block -> red bowl\ngreen block -> red bowl\n");
  EXPECT_EQ(reading("On the middle, the red block should rest on the blue block."),
            "blue block -> middle\nred block -> blue block\n");
  EXPECT_EQ(reading("Swap the yellow and green blocks around so each ends up where the other one "
                    "was."),
            "yellow block -> bottom side\ngreen block -> top side\n");
}

TEST(InstructionReading, AStackTheTextIntroducesAndLevelsSaidInASentenceOfTheirOwn) {
  const TextWorld stacked = world_with_a_stack();
  EXPECT_EQ(reading("There is a pile on the left side. Move its upper block to the middle and its "
                    "lowest block to the right side.",
                    stacked),
            "blue block -> middle\nred block -> right side\n");
  // A block standing alone has no bottom block of a stack.
  EXPECT_TRUE(
      reading("There is a tower on the top side; put its bottom block in the middle.", stacked)
          .starts_with("error: "));
  EXPECT_EQ(
      reading("Can you make a tower in the middle? The yellow one at the base, then green, and "
              "red on top."),
      "yellow block -> middle\ngreen block -> yellow block\nred block -> green block\n");
}

TEST(InstructionReading, TheFramingAndLevelRewritesLeaveOrdinarySentencesAsTheyWere) {
  // The verb "stack" builds no tower a sentence of levels could describe, and "at the bottom
  // side" is a place: each block goes where it is sent (was folded into one four-block tower).
  EXPECT_EQ(reading("Stack the green block on the yellow block. The red block at the bottom side, "
                    "the blue block at the top side."),
            "green block -> yellow block\nred block -> bottom side\nblue block -> top side\n");
  EXPECT_EQ(reading("Stack the red block on the green block; the blue block at the bottom right "
                    "corner, the yellow block on the left side."),
            "red block -> green block\nblue block -> bottom right corner\nyellow block -> left "
            "side\n");
  EXPECT_EQ(reading("Stack the blue block on the red block. The yellow block first goes to the top "
                    "side, and the green block to the left side."),
            "blue block -> red block\nyellow block -> top side\ngreen block -> left side\n");
  // Without a comma "plus" joins two objects, as "and" does.
  EXPECT_EQ(reading("Put the red block plus the blue block on the middle."),
            "red block -> middle\nblue block -> red block\n");
  // "that is all the way" is no closing, and "at the end of the table" no final scene: neither is
  // cut out of its sentence.
  EXPECT_TRUE(reading("Put the blue block in the corner that is all the way to the right, and the "
                      "red block on the middle.")
                  .starts_with("error: I do not understand 'put the blue block in the corner that "
                               "is all the way"));
  EXPECT_EQ(reading("At the end of the table, put the red block."),
            "error: the model did not understand 'at the end of the table'");
}

TEST(InstructionReading, QuestionsAboutTheSceneAreNoOrdersButRequestsSaidAsQuestionsAre) {
  // A question about where things are asks for nothing: not understood (was read as the order).
  EXPECT_TRUE(reading("Are the red and blue blocks on the left side?")
                  .starts_with("error: I do not understand 'are the red"));
  EXPECT_TRUE(reading("Have you put the red block on the middle?")
                  .starts_with("error: I do not understand 'have you put"));
  // Beside orders a question is dropped, and "it" after it is the object it names (the whole
  // instruction was not understood).
  EXPECT_EQ(reading("Does the green block sit on the middle? Then move it to the top side."),
            "green block -> top side\n");
  EXPECT_EQ(reading("Is the red block on the middle? Put it on the top left corner."),
            "red block -> top left corner\n");
  EXPECT_EQ(reading("Is the yellow block on the top side? Move the red block to the middle."),
            "red block -> middle\n");
  EXPECT_EQ(reading("Put the red block on the middle. Is the blue block on the left side? Stack it "
                    "on the red block."),
            "red block -> middle\nblue block -> red block\n");
  // Two questions in a row are both questions (the second was read as an order).
  EXPECT_TRUE(reading("Where is the green block? Is the red block on the left side?")
                  .starts_with("error: I do not understand 'where is the green block'"));
  // "have X on S?" is a causative order, not a question.
  EXPECT_EQ(reading("Put the red block on the middle. Have the green block on the top left "
                    "corner?"),
            "red block -> middle\ngreen block -> top left corner\n");
  // Requests said as questions, and a question that closes the order.
  EXPECT_EQ(reading("Is it possible to set the green block on the middle?"),
            "green block -> middle\n");
  EXPECT_EQ(reading("Do you mind stacking the blue block on the red block?"),
            "blue block -> red block\n");
  EXPECT_EQ(reading("How about moving the yellow block to the top right corner?"),
            "yellow block -> top right corner\n");
  EXPECT_EQ(reading("Set the green block on the middle. Does that make sense?"),
            "green block -> middle\n");
}

TEST(InstructionReading, TowerLevelsThenAnObjectWithAPlaceOfItsOwnAndItBeforeTheLevels) {
  // The third object has a place of its own: no third level (was the base of a three-block
  // tower moved to the top left corner, silently).
  EXPECT_EQ(reading("Put up a tower on the right side: the green block lowest, the yellow block "
                    "highest, and the red block in the top left corner."),
            "green block -> right side\nyellow block -> green block\nred block -> top left "
            "corner\n");
  // "with B on top of it": B on A (was A on B).
  EXPECT_EQ(reading("Stack the blue block on the bottom left corner with the green block on top of "
                    "it."),
            "blue block -> bottom left corner\ngreen block -> blue block\n");
  // "it" before the levels is the base (the lower block was left unplaced).
  EXPECT_EQ(reading("Set the yellow block on the top side, then pile the red and green blocks on "
                    "it, green first."),
            "yellow block -> top side\ngreen block -> yellow block\nred block -> green block\n");
}

TEST(InstructionReading, TakingAnotherObjectsSpotAndTheBowlsOfTheBlocksOwnColours) {
  EXPECT_EQ(reading("Let the green block take over the position of the red block, and move the "
                    "red block to the middle."),
            "green block -> left side\nred block -> middle\n");
  EXPECT_EQ(reading("Set the yellow block on the place that the blue block takes up."),
            "yellow block -> right side\n");
  const TextWorld w = world(
      "- red bowl: on living room table, top left corner. Reachable by robot1, robot2; graspable "
      "by robot1, robot2.\n- blue bowl: on living room table, middle. Reachable by robot1, "
      "robot2; graspable by robot1, robot2.\n- yellow bowl: on living room table, bottom right "
      "corner. Reachable by robot1, robot2; graspable by robot1, robot2.\n");
  // "the right-hand one" after "the left-hand bowl": the bowl on the right (not understood),
  // each by where the sentence puts the bowls.
  EXPECT_EQ(
      reading("Move the red bowl to the right side and the yellow bowl to the left side, then "
              "drop the green block into the left-hand bowl and the blue block into the "
              "right-hand one.",
              w),
      "red bowl -> right side\nyellow bowl -> left side\ngreen block -> yellow bowl\nblue "
      "block -> red bowl\n");
  // Only the blocks the clause names go into their bowls (the yellow block stays).
  EXPECT_EQ(reading("Drop the red and blue blocks into the bowls that have their colours.", w),
            "red block -> red bowl\nblue block -> blue bowl\n");
}

TEST(InstructionReading, AlphabeticalOrderOfColoursAndTheBlocksAsTheTargetOfAPlacement) {
  EXPECT_EQ(reading("Set the block whose colour comes last alphabetically on the middle, and "
                    "the one whose colour comes first in alphabetical order on it."),
            "yellow block -> middle\nblue block -> yellow block\n");
  // "the blocks on the corners" right after the verb: where they go, not those standing there.
  EXPECT_EQ(reading("Place the blocks on the corners in alphabetical order, going "
                    "counterclockwise from the bottom right corner."),
            "blue block -> bottom right corner\ngreen block -> top right corner\nred block -> top "
            "left corner\nyellow block -> bottom left corner\n");
  EXPECT_EQ(reading("Put the blocks on the sides."),
            "distinct: red block blue block yellow block green block among top side right side "
            "bottom side left side\n");
}

TEST(InstructionReading, CornersNamedByTheirEndAndOrdersThatSayWhoCarries) {
  EXPECT_EQ(reading("Put the red and yellow blocks on the two right corners, yellow at the top and "
                    "red at the bottom."),
            "yellow block -> top right corner\nred block -> bottom right corner\n");
  EXPECT_EQ(reading("Put the blue block on the middle, on the middle of the table."),
            "blue block -> middle\n");
  EXPECT_EQ(reading("Move the green block to the top side; use the robots for whatever is needed."),
            "green block -> top side\n");
}

TEST(InstructionReading, WhoCarriesIsDroppedButNeverAnOrderAnObjectOrAPlaceWithIt) {
  // The order after "use the robot arm to" is read (was dropped with the rest of the clause).
  EXPECT_EQ(reading("Put the red block on the middle, and use the robot arm to put the green block "
                    "on the top left corner."),
            "red block -> middle\ngreen block -> top left corner\n");
  const TextWorld bowl = world(object("red bowl", "top left corner"));
  EXPECT_EQ(reading("Put the red block on the middle, and use the mobile robot to carry the blue "
                    "block to the red bowl.",
                    bowl),
            "red block -> middle\nblue block -> red bowl\n");
  // An object the world does not have is still found (was dropped without an error).
  EXPECT_TRUE(reading("Put the red block in the red bowl, and use the robots to put the blue block "
                      "in the blue bowl.",
                      bowl)
                  .starts_with("error: the instruction mentions the blue bowl"));
  EXPECT_EQ(reading("Put the green block on the middle, using the robot arm."),
            "green block -> middle\n");
  EXPECT_EQ(reading("Put the yellow block on the left side; use the mobile robots if needed."),
            "yellow block -> left side\n");
}

/// The placements of a reading with their areas ("object -> area, spot"), and its choices.
std::string reading_in_areas(const std::string& instruction) {
  Lexicon lexicon;
  auto goal = parse_instruction(instruction, two_rooms(), lexicon);
  if (!goal) return "error: " + goal.error().message;
  std::string out = test_worlds::placement_lines(*goal);
  for (const auto& c : goal->choices) {
    out += "distinct:";
    for (const auto& o : c.objects) out += " " + o;
    out += " of " + c.area + "\n";
  }
  return out;
}

TEST(InstructionReading, AreasSaidByTheirRoomsAnyCornerOfAnAreaAndAPlaceSaidTwice) {
  // Any corner of the table: a corner of that area (was the living room, silently).
  EXPECT_EQ(reading_in_areas("Put the green block on any corner of the table in the living room."),
            "green block -> living room table, top left corner\n");
  EXPECT_EQ(reading_in_areas("Set the red block on the handover point of the counter in the "
                             "kitchen."),
            "red block -> kitchen counter, handover\n");
  EXPECT_EQ(reading_in_areas("In the kitchen, put the red and yellow blocks on different corners "
                             "of the counter."),
            "distinct: red block yellow block of kitchen counter\n");
  // "with X on S" after the room is a placement of its own (was one stack of all four).
  EXPECT_EQ(reading_in_areas("Take all the blocks to the kitchen, with the red block on the "
                             "middle of the counter."),
            "blue block -> kitchen\nyellow block -> kitchen\ngreen block -> kitchen\nred block "
            "-> kitchen counter, middle\n");
  EXPECT_EQ(reading_in_areas("Make a pile on the top side of the living-room table, with the blue "
                             "block on the green one."),
            "green block -> living room table, top side\nblue block -> green block\n");
  EXPECT_EQ(reading_in_areas("Put the yellow block on the top side, on the top side of the "
                             "kitchen counter."),
            "yellow block -> kitchen counter, top side\n");
  EXPECT_EQ(reading_in_areas("Bring the blue block to the middle of the living room table, "
                             "handing blocks across the rooms with the mobile robots as needed."),
            "blue block -> living room table, middle\n");
  // The stack after the carriers is kept (was lost), and a clause naming a block and a place
  // is not dropped (was read as the first placement alone).
  EXPECT_EQ(reading_in_areas("Move all the blocks to the kitchen counter, passing them between the "
                             "rooms with the mobile robots, and stack the red block on the blue "
                             "block."),
            "blue block -> kitchen\nyellow block -> kitchen\ngreen block -> kitchen\nred block "
            "-> blue block\n");
  EXPECT_TRUE(reading_in_areas("Put the red block on the middle of the kitchen counter, and carry "
                               "the blocks across the rooms so that the blue block ends on the top "
                               "left corner of the kitchen counter.")
                  .starts_with("error:"));
}

TEST(InstructionReading, APairTheTextIntroducesReferredToByItsOrder) {
  EXPECT_EQ(reading("Pick out the blocks that are the colours of a strawberry and of grass. Set "
                    "the second of them on the middle and the first one on the top side."),
            "green block -> middle\nred block -> top side\n");
  EXPECT_EQ(reading("There are the blue block and the yellow block; the latter goes on the left "
                    "side, the former on top of it."),
            "yellow block -> left side\nblue block -> yellow block\n");
  // Referred to by the second or the latter alone.
  EXPECT_EQ(reading("Find the red block and the green block. Put the latter on the middle."),
            "green block -> middle\n");
  EXPECT_EQ(reading("Look at the blue block and the red block. The second one goes on the top "
                    "side."),
            "red block -> top side\n");
  // "the first corner" is a place, not the first of the pair.
  EXPECT_EQ(reading("First put the red block on the first corner clockwise from the top right "
                    "corner."),
            "red block -> bottom right corner\n");
}

TEST(InstructionReading, APairThatEndsUpInARoomIsWhereItsBaseGoes) {
  // "the pair": the base of the stack the clause before builds (the clause was dropped, silent).
  EXPECT_EQ(reading_in_areas("Stack the yellow block on the red block, and let the pair end up "
                             "in the kitchen."),
            "yellow block -> red block\nred block -> kitchen\n");
  // A room something ends up in, said of nothing the model can name: not understood.
  EXPECT_TRUE(reading_in_areas("Put the red block on the middle of the table and make sure the "
                               "lot ends up in the kitchen.")
                  .starts_with("error: I do not understand 'make sure the lot ends up"));
}

TEST(InstructionReading, TheEleventhRoundsRewritesLeaveOrdinarySentencesAsTheyWere) {
  EXPECT_EQ(reading("Can you put the red block on the top side?"), "red block -> top side\n");
  EXPECT_EQ(reading("Put the blue block on the left side, thanks."), "blue block -> left side\n");
  EXPECT_EQ(reading("Build a tower on the middle with the red block at the bottom and the blue "
                    "block on top, and put the green block on the left side."),
            "red block -> middle\nblue block -> red block\ngreen block -> left side\n");
  // Two different places after a comma are a corner, not a place said twice.
  EXPECT_EQ(reading("Put the red block on the left side, on the top side."),
            "red block -> top left corner\n");
  // "the blocks on the sides" before another place are those standing there.
  EXPECT_EQ(reading("Move the blocks on the sides to the corners."),
            "distinct: red block blue block yellow block green block among top left corner top "
            "right corner bottom right corner bottom left corner\n");
  EXPECT_EQ(reading("Put the red block where the blue block is, and the blue block on the middle."),
            "red block -> right side\nblue block -> middle\n");
}

TEST(InstructionReading, AnObjectOnTopOfTheLevelsIsALevelAndAnAreaTheWorldLacksIsNotUnderstood) {
  // "the blue one on top of them in the middle" is the top level (was a second block on red).
  EXPECT_EQ(reading("Stack the red, yellow and blue blocks: red below, yellow above, and the blue "
                    "one on top of them in the middle."),
            "red block -> middle\nyellow block -> red block\nblue block -> yellow block\n");
  EXPECT_EQ(reading("Stack the red and blue blocks: red below, blue above, and the green block on "
                    "the left side."),
            "blue block -> red block\ngreen block -> left side\n");
  // Environment A has no kitchen counter (was a corner of the living room table).
  EXPECT_TRUE(
      reading("Put the blue block on a corner of the kitchen counter.").starts_with("error:"));
  EXPECT_TRUE(reading("Put the blue block on any corner of the counter.").starts_with("error:"));
  EXPECT_EQ(reading("Put the blue block on a corner."), "blue block -> top left corner\n");
  EXPECT_EQ(reading("Put the blue block on any corner of the table."),
            "blue block -> top left corner\n");
}

TEST(InstructionReading, ObjectsSaidByTheRoomOrTheAreaTheyAreIn) {
  // The blocks of a room or an area (were all four blocks, or not understood).
  EXPECT_EQ(reading_in_areas("Carry the blocks that are in the living room over to the kitchen "
                             "counter."),
            "red block -> kitchen\nyellow block -> kitchen\n");
  EXPECT_EQ(reading_in_areas("Move all the blocks on the kitchen counter to different corners of "
                             "the living room table."),
            "distinct: blue block green block of living room table\n");
  EXPECT_EQ(reading_in_areas("Everything that is currently on the table should go to the top "
                             "side and the left side of the counter, respectively."),
            "red block -> kitchen counter, top side\nyellow block -> kitchen counter, left side\n");
  // "the block" of an area holding two is not grounded; the place after a verb of placing with
  // no other place after it is the target.
  EXPECT_TRUE(reading_in_areas("Put the block sitting on the kitchen counter on the middle of the "
                               "table.")
                  .starts_with("error: I do not understand 'the block sitting on the kitchen"));
  EXPECT_EQ(reading_in_areas("Put all the blocks on the kitchen counter."),
            "red block -> kitchen\nblue block -> kitchen\nyellow block -> kitchen\ngreen block -> "
            "kitchen\n");
}

TEST(InstructionReading, OtherNamesOfTheRoomsAndLevelsSaidByOrdinals) {
  EXPECT_EQ(reading_in_areas("Set the yellow block on the bottom right corner of the sitting room "
                             "table."),
            "yellow block -> living room table, bottom right corner\n");
  EXPECT_EQ(reading_in_areas("Put the red block on the worktop's right side."),
            "red block -> kitchen counter, right side\n");
  // "the yellow one first" is the lowest level (WordNet had read "first" after "one" as above).
  EXPECT_EQ(reading("Build a pile on the top side: the yellow one first, the green one second and "
                    "the blue one last."),
            "yellow block -> top side\ngreen block -> yellow block\nblue block -> green block\n");
  // "the table, in the middle" after "the kitchen counter, on S": the table's middle (was on the
  // block put on the counter's).
  EXPECT_EQ(reading_in_areas("Put the blue block on the kitchen counter, on the top side, and the "
                             "red block on the table, on the top side."),
            "blue block -> kitchen counter, top side\nred block -> living room table, top side\n");
}

TEST(InstructionReading, ARoomFrontedInALaterClauseAndDoingTheSameWithOtherBlocks) {
  EXPECT_EQ(reading_in_areas("In the living room, set the blue block on the top left corner, and "
                             "in the kitchen, put the red block on the middle."),
            "blue block -> living room table, top left corner\nred block -> kitchen counter, "
            "middle\n");
  // The levels say the stack that is "the same".
  EXPECT_EQ(reading_in_areas("On the bottom side of the table, lay the green block down and pile "
                             "the blue block on it, and on the top side of the kitchen counter, do "
                             "the same with the red block at the bottom and the yellow one on "
                             "top."),
            "green block -> living room table, bottom side\nblue block -> green block\nred block "
            "-> kitchen counter, top side\nyellow block -> red block\n");
  // What is the same is not read otherwise: not understood (was read as other orders, silent).
  EXPECT_TRUE(reading("Stack the red block on the blue block, then do the same for the green and "
                      "yellow blocks.")
                  .starts_with("error: I do not understand 'do the same for"));
  EXPECT_EQ(reading("Put the green block on the top side and do the same with the red block on the "
                    "bottom side."),
            "green block -> top side\nred block -> bottom side\n");
  // A pair moved as a whole goes where its base goes (the move was dropped, silent).
  EXPECT_EQ(reading_in_areas("Stack the yellow block on the red block, then take them both over to "
                             "the kitchen."),
            "yellow block -> red block\nred block -> kitchen\n");
}

TEST(InstructionReading, PlacesBesideTheOneBowlAndTheNewTopOfATowerTheTextTookFrom) {
  const TextWorld w = world(object("yellow bowl", "top left corner"));
  // "the bowl" by where the text puts it (was not understood).
  EXPECT_EQ(reading("Set the yellow bowl down on the middle. After that, the red block goes to "
                    "the right of the bowl.",
                    w),
            "yellow bowl -> middle\nred block -> right side\n");
  // The top of the tower after the text moved its top away (was not understood).
  auto stacked = [](const std::string& name, const std::string& on) {
    return "- " + name + ": on " + on +
           ". Reachable by robot1, robot2; graspable by robot1, robot2.\n";
  };
  const TextWorld tower = environment_a(
      object("green block", "bottom right corner") + stacked("yellow block", "green block") +
      stacked("red block", "yellow block") + object("blue block", "left side"));
  EXPECT_EQ(reading("Lift the top block off the pile on the bottom right corner and set it on the "
                    "top side; then put the block that now sits on top of that pile on the middle.",
                    tower),
            "red block -> top side\nyellow block -> middle\n");
  // Named without being moved, the tower's top is not known to have changed: not understood.
  EXPECT_TRUE(
      reading("Look at the red block. Put the block on top of that pile on the middle.", tower)
          .starts_with("error:"));
}

TEST(InstructionReading, AStacksTwoLevelsAfterItsPlaceAPlaceEndingUpWithAStackAndWhoCarries) {
  EXPECT_EQ(reading("Build a pile on the top side, the blue block beneath the red block."),
            "blue block -> top side\nred block -> blue block\n");
  EXPECT_EQ(
      reading_in_areas("The bottom left corner of the table should end up with the blue block "
                       "resting on the green block."),
      "green block -> living room table, bottom left corner\nblue block -> green block\n");
  // A sentence that only says who carries asks for nothing (was not understood).
  EXPECT_EQ(reading_in_areas("Put the yellow block on the middle of the counter. Have the mobile "
                             "robots handle all the transport between the rooms."),
            "yellow block -> kitchen counter, middle\n");
  EXPECT_EQ(
      reading_in_areas("Put the blue block on the top side of the table. If any of them needs "
                       "to cross rooms, mobile1 may take it."),
      "blue block -> living room table, top side\n");
  // An order the robots are given is kept.
  EXPECT_EQ(reading_in_areas("Let the mobile robots do the carrying, and put the red block on the "
                             "left side of the counter."),
            "red block -> kitchen counter, left side\n");
}

TEST(InstructionReading, CornersOfTheAreaTheClauseSendsToAndTheTwelfthRoundsOrdinarySentences) {
  // "each to a different corner" after "to the living room table": that area's corners (were
  // the corners of no area, chosen in the kitchen).
  EXPECT_EQ(reading_in_areas("Bring the blue block and the green block over to the living room "
                             "table, each to a different corner."),
            "distinct: blue block green block of living room table\n");
  // "finish by V-ing" is a step; "just right of X" the spot beside it.
  EXPECT_EQ(reading("Put the yellow block on the bottom side, and finish by placing the red block "
                    "just right of the yellow block."),
            "yellow block -> bottom side\nred block -> bottom right corner\n");
  // "where the bowl was" read as the spot just said is that place once (was not understood).
  EXPECT_EQ(
      reading("Move the red bowl from the middle to the top left corner. After that the green "
              "block goes on the middle, where the bowl was.",
              world(object("red bowl", "middle"))),
      "red bowl -> top left corner\ngreen block -> middle\n");
  // A spot of an area Environment A lacks (was the table's spot, silently).
  EXPECT_TRUE(reading("Set the green block down on the bottom right corner of the kitchen counter.")
                  .starts_with("error: I do not understand 'the kitchen counter'"));
  EXPECT_EQ(reading("Set the green block down on the bottom right corner of the table."),
            "green block -> bottom right corner\n");
  // Sentences the round's rules must leave as they were.
  EXPECT_EQ(reading("Put all the blocks on the corners, red first, then blue, yellow and green."),
            reading("Put the blocks on the corners, red first, then blue, yellow and green."));
  EXPECT_EQ(reading_in_areas("Put all the blocks on the living room table, each on a different "
                             "corner."),
            "distinct: red block blue block yellow block green block of living room table\n");
  EXPECT_EQ(reading_in_areas("Stack the blocks in the kitchen, green at the bottom, then red, "
                             "yellow and blue."),
            "green block -> kitchen\nred block -> green block\nyellow block -> red block\nblue "
            "block -> yellow block\n");
  EXPECT_TRUE(reading("The blocks should end by the bowl.").starts_with("error:"));
  EXPECT_EQ(reading("Put the red block on the top side, then stack the blue block on it and move "
                    "the green block to the middle."),
            "red block -> top side\nblue block -> red block\ngreen block -> middle\n");
}

TEST(InstructionReading, SidesOfAnAreaTheOneBowlWhereTheTextPutsItAndItAfterAFrontedRoom) {
  // "the blocks" the model cannot name on different sides: not understood (was a crash).
  EXPECT_TRUE(reading("Put the blocks on different sides of the table.")
                  .starts_with("error: I do not understand"));
  EXPECT_EQ(reading("Put the four blocks on different sides of the table."),
            "distinct: red block blue block yellow block green block among top side right side "
            "bottom side left side\n");
  // The area of the sides, and of "a different corner" (were any area: claimed done).
  EXPECT_EQ(reading_in_areas("Place the blocks that are in the kitchen on different sides of the "
                             "living room table."),
            "distinct: blue block green block of living room table\n");
  EXPECT_EQ(reading_in_areas("Put the red block and the yellow block on different sides of the "
                             "kitchen counter."),
            "distinct: red block yellow block of kitchen counter\n");
  EXPECT_EQ(reading_in_areas("Put each block on a different corner of the living room table."),
            "distinct: red block blue block yellow block green block of living room table\n");
  // Sides no area qualifies, in a world of two areas: which area's is not said (was each
  // block's own area, chosen by the planner; instruction_areas_test.cpp).
  EXPECT_TRUE(
      reading_in_areas("Put the red and yellow blocks on different sides.").starts_with("error:"));
  // "the bowl" where the text puts it (was where it stands).
  const TextWorld w = world(object("blue bowl", "middle"));
  EXPECT_EQ(reading("Move the bowl to the top left corner, then put the red block to the right of "
                    "the bowl.",
                    w),
            "blue bowl -> top left corner\nred block -> top side\n");
  EXPECT_EQ(
      reading("Put the bowl on the bottom right corner, then put the yellow block on the spot "
              "to the left of the bowl.",
              w),
      "blue bowl -> bottom right corner\nyellow block -> bottom side\n");
  EXPECT_EQ(reading("Put the red block to the left of the bowl.", w), "red block -> left side\n");
  // "it" after a place beside an object may be either: not understood (was A's place).
  EXPECT_TRUE(reading("Put the yellow block to the right of the bowl and the green block to the "
                      "left of it.",
                      w)
                  .starts_with("error: I do not understand"));
  EXPECT_EQ(reading("Put the red block on the top left corner and the blue block to the right of "
                    "it."),
            "red block -> top left corner\nblue block -> top side\n");
  // "it" after a fronted room is the object of the clause before (was the room).
  EXPECT_EQ(reading_in_areas("Put the blue block on the middle of the kitchen counter, then in the "
                             "kitchen, put the red block on it."),
            "blue block -> kitchen counter, middle\nred block -> blue block\n");
  EXPECT_EQ(reading_in_areas("Put the blue block on the top left corner of the table, and then in "
                             "the kitchen, put the red block on the middle."),
            "blue block -> living room table, top left corner\nred block -> kitchen counter, "
            "middle\n");
  // "counter top" before a spot's "top left": the spot (was "the counter left corner").
  EXPECT_EQ(reading_in_areas("Put the red block on the kitchen counter top left corner."),
            "red block -> kitchen counter, top left corner\n");
  EXPECT_EQ(reading_in_areas("Put the red block on the middle of the counter top."),
            "red block -> kitchen counter, middle\n");
}

TEST(InstructionReading, ALaterMoveOfItOrOfAStackToARoomReplacesItsPlace) {
  // The later move replaces the earlier place (was dropped: the first places, silent).
  EXPECT_EQ(reading_in_areas("Put the yellow block on the red block on the top left corner of the "
                             "living room table and move the stack to the kitchen."),
            "yellow block -> red block\nred block -> kitchen\n");
  EXPECT_EQ(reading_in_areas("Put the red block on the top left corner of the table, then move it "
                             "to the kitchen."),
            "red block -> kitchen\n");
  EXPECT_EQ(reading_in_areas("Pick up the red and yellow blocks and carry them to the kitchen."),
            "red block -> kitchen\nyellow block -> kitchen\n");
  // "them" of objects that make no stack: not understood (was the first places, silent).
  EXPECT_TRUE(
      reading_in_areas("Put the red block and the yellow block on the kitchen counter, then "
                       "move them both to the living room table.")
          .starts_with("error: I do not understand 'move them both"));
  EXPECT_EQ(reading_in_areas("Stack the yellow block on the red block, then take them both over to "
                             "the kitchen."),
            "yellow block -> red block\nred block -> kitchen\n");
  EXPECT_EQ(reading_in_areas("Put the red block in the kitchen and the yellow block in the living "
                             "room."),
            "red block -> kitchen\nyellow block -> living room\n");
}

TEST(InstructionReading, ThemOfObjectsApartARoomBeforeItsSpotAndAFrontedRoomAfterThen) {
  // "them" of objects on two spots names no one thing: not understood (was the one placed last).
  EXPECT_TRUE(reading("Set the green block on the top side and the yellow block on the bottom "
                      "side, and then put the red block on them.")
                  .starts_with("error: I do not understand"));
  EXPECT_TRUE(reading("Put the blue block on the left side and the red block on the middle. "
                      "Afterwards shift them to the top side.")
                  .starts_with("error: I do not understand"));
  // Of a pair the reading stacked, "them" is that stack, as before.
  EXPECT_EQ(reading("Place the green block and the yellow block on the right side, then slide them "
                    "over to the left side."),
            "yellow block -> green block\ngreen block -> left side\n");
  // A support a dropped clause would have named: not understood (was an empty support).
  EXPECT_TRUE(reading("Keep the yellow block where it is and stack the green block on it.")
                  .starts_with("error: the model cannot tell what 'it' refers to"));
  // Objects sent to a room, one of them then to a spot there (the others were stacked on it).
  EXPECT_EQ(reading_in_areas("Carry the red block and the yellow block over to the kitchen, the "
                             "yellow one on the middle."),
            "red block -> kitchen\nyellow block -> kitchen counter, middle\n");
  EXPECT_EQ(reading_in_areas("Bring the yellow block to the kitchen, on the left side."),
            "yellow block -> kitchen counter, left side\n");
  // "with B on top of it" after an area (B was sent to the room beside A).
  EXPECT_EQ(reading_in_areas("Place the green block on the living room table, with the blue block "
                             "on top of it."),
            "green block -> living room\nblue block -> green block\n");
  // A room fronted after "then," or after "and then" without commas (was the area before).
  EXPECT_EQ(reading_in_areas("Put the yellow block on the counter and then, in the living room, "
                             "set the green block on the bottom side."),
            "yellow block -> kitchen\ngreen block -> living room table, bottom side\n");
  EXPECT_EQ(
      reading_in_areas("Move the green block to the living room and then in the kitchen place "
                       "the red block on the top side."),
      "green block -> living room\nred block -> kitchen counter, top side\n");
  // Ordinary sentences these rules leave as they were.
  EXPECT_EQ(reading_in_areas("Move the green block to the living room, then in the kitchen, put "
                             "the red block on it."),
            "green block -> living room\nred block -> green block\n");
  EXPECT_EQ(reading_in_areas("Put the red block in the kitchen on the blue block."),
            "red block -> blue block\n");
  EXPECT_EQ(reading_in_areas("Stack the red block on the yellow block, then take them both to the "
                             "kitchen."),
            "red block -> yellow block\nyellow block -> kitchen\n");
}

TEST(InstructionReading, LevelsListedFromTheTopDownAndLevelsNamedWithoutAWordOfTheirOwn) {
  // From the top down, a level after "then" is the next one down (was read upwards).
  EXPECT_EQ(reading("Pile all four blocks on the left side: the green block uppermost, the yellow "
                    "block beneath it, then the red block, and the blue block at the base."),
            "blue block -> left side\nred block -> blue block\nyellow block -> red block\n"
            "green block -> yellow block\n");
  EXPECT_EQ(reading("Make a tower in the middle with the blue block at the top, then the red "
                    "block, and the yellow block."),
            "yellow block -> middle\nred block -> yellow block\nblue block -> red block\n");
  // From the bottom up, as before, also with "with" between the levels.
  EXPECT_EQ(reading("Make a tower on the right side with the red block at the bottom, then the "
                    "green block, with the blue block on top."),
            "red block -> right side\ngreen block -> red block\nblue block -> green block\n");
  // Two levels, one without a word: the stack of the blocks the clause names, as before.
  EXPECT_EQ(reading("Stack the yellow block, the green block and the red block on the top side, "
                    "with the yellow block at the bottom, then the green block."),
            "yellow block -> top side\ngreen block -> yellow block\nred block -> green block\n");
}

TEST(InstructionReading, ColourClassesAsTheSubjectAndASentenceThatAsksForWhatWasSaid) {
  // "cool colours", "warm tones", "warm coloured blocks": the blocks of the class (were not read).
  EXPECT_EQ(reading("Cool colours belong on the left side and warm tones on the right side."),
            "blue block -> left side\ngreen block -> blue block\nred block -> right side\n"
            "yellow block -> red block\n");
  EXPECT_EQ(reading("Put the warm coloured blocks on the two top corners."),
            "distinct: red block yellow block among top left corner top right corner\n");
  // A later sentence asking for what was said adds nothing; "one per corner" after corners.
  EXPECT_EQ(reading("The cool blocks take the bottom corners. Set all the blocks out like this, "
                    "with one block on each corner."),
            "distinct: blue block green block among bottom right corner bottom left corner\n");
  EXPECT_EQ(reading("The red block belongs in the middle. Place them that way."),
            "red block -> middle\n");
  // Alone, or with "one per corner" after no corners, it is not understood; "move it that way"
  // (a direction) is not such a sentence.
  EXPECT_TRUE(reading("Lay the blocks out that way.").starts_with("error:"));
  EXPECT_TRUE(
      reading("The red block belongs in the middle. Place them that way, one block per corner.")
          .starts_with("error:"));
  EXPECT_TRUE(
      reading("Put the green block on the top side. Then move it that way.").starts_with("error:"));
}

TEST(InstructionReading, AnAreaLeftWithOnlyOneObjectOnIt) {
  // The others on that area must go elsewhere in the reading, else not understood (was read as
  // the one object's place alone, the others left there).
  EXPECT_EQ(reading_in_areas("Keep the counter with nothing but the green block on it, on the top "
                             "left corner, and carry the blue block into the living room."),
            "green block -> kitchen counter, top left corner\nblue block -> living room\n");
  EXPECT_TRUE(reading_in_areas("Leave only the green block on the counter.")
                  .starts_with("error: I do not understand 'leave only the green block"));
  EXPECT_EQ(
      reading_in_areas("Leave only the yellow block on the living room table and take the red "
                       "one to the kitchen, on the middle."),
      "yellow block -> living room\nred block -> kitchen counter, middle\n");
  EXPECT_EQ(reading_in_areas("Leave only the blue block on the kitchen counter, and put the green "
                             "block and the red block on different corners of the table."),
            "blue block -> kitchen\ndistinct: green block red block of living room table\n");
}

TEST(InstructionReading,
     BetweenTheObjectsOfEarlierClausesWhereAnObjectStartedAndThereAfterARelation) {
  // "between them" past the commas of its own clause: the objects of the clauses before (was the
  // clause's own two, not understood).
  EXPECT_EQ(
      reading("Set the green block on the top left corner and the red block on the top right "
              "corner, then stack the yellow block on the blue block up there, between them."),
      "green block -> top left corner\nred block -> top right corner\nblue block -> top "
      "side\nyellow block -> blue block\n");
  // Where an object started out: its spot in the world (was not understood).
  EXPECT_EQ(reading("Move the red block to the middle and set the green block where the red block "
                    "started out."),
            "red block -> middle\ngreen block -> left side\n");
  // "there" after a relative place is that place, not its landmark (was the landmark).
  EXPECT_EQ(reading("Put the blue block on the corner counterclockwise from the top right corner "
                    "and the yellow block there as well."),
            "blue block -> top left corner\nyellow block -> blue block\n");
  // A stack on a spot the reading already fills goes on what is there (were both on the spot).
  EXPECT_EQ(reading("Put the green block on the right side, then stack the red block and the blue "
                    "block there."),
            "green block -> right side\nred block -> green block\nblue block -> red block\n");
  // The block on a spot "now" after the text moved another one there: not read (not the moved one).
  EXPECT_TRUE(reading("Move the red block to the corner opposite the bottom right corner, and put "
                      "the block that is there now on the bottom side.",
                      world(object("blue bowl", "top left corner")))
                  .starts_with("error:"));
}

TEST(InstructionReading, AnAreasOwnSidesAfterItThatTableAnAddedSentenceWhoCarriesAndStacksCounted) {
  // "its left side" just after an area, of the object it places: the area's side (was the spot
  // left of that object).
  EXPECT_EQ(reading_in_areas("Both the green and yellow blocks go on the living room table, the "
                             "green one on its bottom side and the yellow one on its top side."),
            "green block -> living room table, bottom side\nyellow block -> living room table, top "
            "side\n");
  EXPECT_EQ(reading("Set the red block on the bottom side and the green block on its right side."),
            "red block -> bottom side\ngreen block -> bottom right corner\n");
  // "that counter's corner": the counter named before (was not understood).
  EXPECT_EQ(reading_in_areas("Take the blue block off the middle of the kitchen counter and put it "
                             "on that counter's top right corner."),
            "blue block -> kitchen counter, top right corner\n");
  // "Also, somewhere on the table, ...": a sentence framed by its area.
  EXPECT_EQ(reading_in_areas("Put the red block on the handover of the counter. Also, anywhere on "
                             "the living room table, stack the blue block on the green block."),
            "red block -> kitchen counter, handover\ngreen block -> living room\nblue block -> "
            "green block\n");
  // Who carries between the rooms, as a condition and a robot to use: asks for nothing more.
  EXPECT_EQ(reading_in_areas("Move the yellow block to the kitchen. If any block needs to travel "
                             "between rooms, have mobile1 take it."),
            "yellow block -> kitchen\n");
  // "Build two stacks." before the sentences that build them, counted (was not understood).
  EXPECT_EQ(
      reading_in_areas("Make two piles. In the kitchen, stack the red block on the blue "
                       "block. In the living room, stack the yellow block on the green block."),
      "blue block -> kitchen\nred block -> blue block\ngreen block -> living room\nyellow "
      "block -> green block\n");
  EXPECT_TRUE(reading_in_areas("Make three piles. Stack the red block on the blue block.")
                  .starts_with("error: I do not understand 'make three piles'"));
}

TEST(InstructionReading, TheListingOrderBesideLevelsThatSayTheirPlaceAndEverythingElse) {
  // Levels each with its word, listed "from the top": not reversed once more (was upside down).
  EXPECT_EQ(reading("Build a tower on the top side, listing them top to bottom: the blue block "
                    "highest, the red block under it, and the green block lowest."),
            "green block -> top side\nred block -> green block\nblue block -> red block\n");
  // A bare list "from the top" is still read downwards.
  EXPECT_EQ(reading("Pile the blocks on the middle from the top down: yellow, green, red, blue."),
            "blue block -> middle\nred block -> blue block\ngreen block -> red block\nyellow block "
            "-> green block\n");
  // "everything else": the blocks not named (was every block, the named one sent away too).
  EXPECT_EQ(reading_in_areas("Keep the blue block on the top side of the kitchen counter and move "
                             "everything else over to the living room."),
            "blue block -> kitchen counter, top side\nred block -> living room\nyellow block -> "
            "living room\ngreen block -> living room\n");
}

TEST(InstructionReading, AnAreaNamedByALastWordTwoAreasShare) {
  // Two tables: "the table" names neither; each is named by its whole name.
  std::string kitchen_table = kKitchenAndRobots;
  for (auto at = kitchen_table.find("kitchen counter"); at != std::string::npos;
       at = kitchen_table.find("kitchen counter", at))
    kitchen_table.replace(at, 15, "kitchen table");
  const std::string text = "Environment C.\nAreas:\n" + kTable + kitchen_table +
                           object("red block", "left side") +
                           "- blue block: on kitchen table, middle. Reachable by robot3; graspable "
                           "by robot3.\n";
  auto w = parse_world_text(text);
  ASSERT_TRUE(w) << w.error().message;
  Lexicon lexicon;
  auto read = [&](const std::string& instruction) {
    auto goal = parse_instruction(instruction, *w, lexicon);
    if (!goal) return "error: " + goal.error().message;
    std::string out;
    for (const auto& p : goal->placements)
      out += p.object + " -> " + p.target.area + ", " + p.target.name + "\n";
    return out;
  };
  // Was the last such area, silently.
  EXPECT_TRUE(read("Put the red block on the top left corner of the table.")
                  .starts_with("error: I do not understand"));
  EXPECT_EQ(read("Put the red block on the top left corner of the kitchen table."),
            "red block -> kitchen table, top left corner\n");
  EXPECT_EQ(read("Move the blue block to the living room table, in the middle."),
            "blue block -> living room table, middle\n");
  EXPECT_TRUE(read("Put the red block on the table.").starts_with("error:"));
}

TEST(InstructionReading, ABowlHoldingBlocksAtItsPlace) {
  const TextWorld w = world(object("yellow bowl", "middle"));
  // "holding X" after a bowl's place: X in the bowl (was not understood).
  EXPECT_EQ(
      reading("In the end the yellow bowl ought to sit on the top left corner, containing the "
              "green and blue blocks.",
              w),
      "yellow bowl -> top left corner\ngreen block -> yellow bowl\nblue block -> yellow "
      "bowl\n");
  // A bowl described by what it holds and then moved, and "holding" of something else: as before.
  EXPECT_EQ(reading("Move the yellow bowl holding the red block to the right side.", w),
            "yellow bowl -> right side\nred block -> yellow bowl\n");
  EXPECT_EQ(reading("The robot holding the green block should drop it into the bowl.", w),
            "green block -> yellow bowl\n");
}

TEST(InstructionReading, WhereABlockIsTakenFromIsNotItsTarget) {
  // A room or an area after "from", "off", "out of" is where the block is; the target is the
  // place after "to" (was the first room named, silently).
  EXPECT_EQ(reading_in_areas("Carry the yellow block from the living room over to the kitchen."),
            "yellow block -> kitchen\n");
  EXPECT_EQ(reading_in_areas("Take the green block from the kitchen counter to the living room "
                             "table."),
            "green block -> living room\n");
  EXPECT_EQ(reading_in_areas("Bring the blue block from the counter to the table."),
            "blue block -> living room\n");
  EXPECT_EQ(reading_in_areas("Lift the red block off the table and take it into the kitchen."),
            "red block -> kitchen\n");
  // Two rooms for one block, and a relation to a block with an area after it, not a spot: not
  // understood (were the first room, and the area with the relation dropped, silently).
  EXPECT_TRUE(reading_in_areas("Set the yellow block on the counter, then on the table.")
                  .starts_with("error:"));
  EXPECT_TRUE(reading_in_areas("Place the yellow block beside the blue block on the counter.")
                  .starts_with("error:"));
}

TEST(InstructionReading, BetweenThemAfterACommaPhraseWithAnObjectOfItsOwn) {
  // ", with C between them" after two placements: between the two placed (was only one of them
  // left, not understood).
  EXPECT_EQ(reading("Set the yellow block on the top side and the green block on the bottom side, "
                    "with the red block between them."),
            "yellow block -> top side\ngreen block -> bottom side\nred block -> middle\n");
  EXPECT_EQ(reading("Set the yellow block on the top side and the green block on the bottom side, "
                    "place the blue block between them."),
            "yellow block -> top side\ngreen block -> bottom side\nblue block -> middle\n");
}

TEST(InstructionReading, ATowerSaidAsPairsOfOneBlockOnAnother) {
  // "with A on B and C on A": the tower the pairs chain into, from its base up (was the first pair
  // upside down, A at the bottom).
  EXPECT_EQ(reading("Build a tower on the bottom right corner with the blue block on top of the "
                    "green block and the yellow block on the blue block."),
            "green block -> bottom right corner\nblue block -> green block\nyellow block -> blue "
            "block\n");
  // One pair alone, as before.
  EXPECT_EQ(reading("Make a pile on the middle with the red block on the blue block."),
            "blue block -> middle\nred block -> blue block\n");
}

TEST(InstructionReading, ASpotFromTheTopBeforeALevelListIsKept) {
  // "from the top left corner" in a sentence that also lists levels is a spot, not the order the
  // levels are listed in (was cut to "from", not understood).
  EXPECT_EQ(reading("Put the blue block on the corner clockwise from the top left corner, then "
                    "pile the red block and the yellow block on the bottom side with the red block "
                    "at the bottom and the yellow block on top."),
            "blue block -> top right corner\nred block -> bottom side\nyellow block -> red "
            "block\n");
}

TEST(InstructionReading, ThereAfterAPlaceRelativeToIt) {
  // "there" after "the corner opposite it" is that corner, not the spot "it" stands on (was the
  // landmark, silently).
  EXPECT_EQ(reading("Put the yellow block on the bottom right corner, the red block on the corner "
                    "opposite it, and the blue block there as well."),
            "yellow block -> bottom right corner\nred block -> top left corner\nblue block -> red "
            "block\n");
}

TEST(InstructionReading, LeaveOnlyOneBlockOnAnAreaTheTextPutsAnotherOn) {
  // Another block the same text puts on a spot of that area: not understood (was read, the
  // contradiction unseen); the error quotes the phrase, not the rest of the sentence.
  EXPECT_EQ(reading_in_areas("Keep only the yellow block on the living room table, carry the red "
                             "block to the kitchen and set the blue block on the left side of the "
                             "table."),
            "error: I do not understand 'keep only the yellow block on the living room table'");
}

TEST(InstructionReading, StackThemAfterBlocksThatMakeNoStack) {
  // "stack them" after two blocks sent to a room: not understood (was the block placed last
  // alone on the spot, no stack, silently).
  EXPECT_TRUE(reading_in_areas("Carry the red block and the yellow block over to the kitchen, "
                               "then stack them on the middle.")
                  .starts_with("error:"));
  // After a stack "them" is still that stack.
  EXPECT_EQ(reading_in_areas("Stack the red block on the yellow block, then take them both to the "
                             "kitchen."),
            "red block -> yellow block\nyellow block -> kitchen\n");
}

TEST(InstructionReading, PlacesSaidByWhereTheRobotsStand) {
  // The arms' bases are below the table (y < 0): the near edge is the bottom side, the one across
  // from them the top side (were not understood).
  EXPECT_EQ(reading("Put the yellow block on the edge closest to the robots."),
            "yellow block -> bottom side\n");
  EXPECT_EQ(reading("Set the red block down on the side facing away from the robots."),
            "red block -> top side\n");
  // Said again after the side it names: nothing more; a side it does not name is not understood.
  EXPECT_EQ(reading("Stack the blue block on the green block on the top side of the table, "
                    "opposite the robots."),
            "green block -> top side\nblue block -> green block\n");
  EXPECT_EQ(reading("Put the red block on the top side, nearest the robots."),
            "error: I do not understand 'the top side, nearest the robots'");
  // Other words about the robots are left as they were.
  EXPECT_TRUE(reading("Move the green block next to the robots.").starts_with("error:"));
}

TEST(InstructionReading, ABlockIntroducedByItsPlaceAndThenReferredTo) {
  // "there is a block on S. ... it": the block on S (was not understood).
  EXPECT_EQ(reading("There is a block on the top side. Move it to the bottom left corner."),
            "yellow block -> bottom left corner\n");
  EXPECT_EQ(reading("There's a block on the right side, and the red block goes on it."),
            "red block -> blue block\n");
  // Nothing stands there: not understood.
  EXPECT_EQ(reading("There is a block on the middle. Put it on the left side."),
            "error: I do not understand 'the block on the middle'");
}

TEST(InstructionReading, TheRightmostBlockOnTheTableWithABlockOnTheShelf) {
  // "... on the table": the blocks of the table's grid (was not understood while a block stood
  // on the shelf).
  const std::string text = environment_b_text(
      object("red block", "top left corner") + object("yellow block", "right side") +
      "- blue block: on shelf, shelf left. No arm can reach it; a mobile robot must bring it.\n");
  auto w = parse_world_text(text);
  ASSERT_TRUE(w) << w.error().message;
  EXPECT_EQ(reading("Take the rightmost block on the table and put it on the middle.", *w),
            "yellow block -> middle\n");
  EXPECT_EQ(reading("Put the leftmost block on the table onto the rightmost one.", *w),
            "red block -> yellow block\n");
  // Without "on the table" the shelf's block cannot be compared: not understood, as before.
  EXPECT_TRUE(reading("Put the rightmost block on the middle.", *w).starts_with("error:"));
}

TEST(InstructionReading, APurposeClauseThatSaysWhatTheNextClausesBuild) {
  EXPECT_EQ(reading("Place the green block in the middle so that it serves as the base of a stack, "
                    "then put the red block on it."),
            "green block -> middle\nred block -> green block\n");
  // Other purpose clauses are read as before.
  EXPECT_EQ(reading("Move the green block so that it is on the right side."),
            "green block -> right side\n");
}

TEST(InstructionReading, TakingOverTheSpotAnObjectIsSittingOn) {
  EXPECT_EQ(reading("Let the yellow block take over the side the red block is standing on at the "
                    "moment."),
            "yellow block -> left side\n");
  // The red block stands on a side, not a corner: not understood.
  EXPECT_TRUE(reading("The yellow block should occupy the corner that the red block is sitting on "
                      "now.")
                  .starts_with("error:"));
}

TEST(InstructionReading, ABlockLeftOutOfTheTower) {
  // After "all the blocks": the others (was not understood).
  EXPECT_EQ(reading("Pile all the blocks on the middle; the red block is not part of the tower."),
            "blue block -> middle\nyellow block -> blue block\ngreen block -> yellow block\n");
  EXPECT_EQ(reading("Build a stack on the bottom left corner without the blue one."),
            "red block -> bottom left corner\nyellow block -> red block\ngreen block -> yellow "
            "block\n");
  EXPECT_EQ(
      reading("Stack the yellow block on the green block, and leave the red block out of it."),
      "yellow block -> green block\n");
  // "the blocks" with the block left out: the others (was every block, silently).
  EXPECT_EQ(reading("Stack the blocks on the top side, but leave the green block out of it."),
            "red block -> top side\nblue block -> red block\nyellow block -> blue block\n");
  // No tower, the block also placed, or a set that may hold it: not understood.
  EXPECT_EQ(reading("Put the blue block on the middle. The red block is not part of it."),
            "error: I do not understand 'the red block is not part of it'");
  EXPECT_TRUE(reading("Stack the red block on the green block; the red block is not part of it.")
                  .starts_with("error:"));
  EXPECT_TRUE(reading("Stack the yellow block on the red block and the others on the middle. The "
                      "green block is not part of it.")
                  .starts_with("error:"));
  // Two exclusions, or one of a block the tower names: not understood (the first had dropped the
  // second, silently); an exclusion said with no tower at all: not understood.
  EXPECT_TRUE(reading("Make a stack without the red block and without the blue block.")
                  .starts_with("error:"));
  EXPECT_TRUE(reading("Build a tower of the red and blue blocks without the blue block.")
                  .starts_with("error:"));
  EXPECT_EQ(reading("The green block is not in the tower."),
            "error: I do not understand 'the green block is not in the tower'");
  // "without moving X" is no such exclusion.
  EXPECT_EQ(reading("Stack the red block on the blue block without moving the green block."),
            "red block -> blue block\n");
}

TEST(InstructionReading, ListsOfObjectsThatStayWhereTheyAre) {
  EXPECT_EQ(reading("Move the red block to the top left corner; the blue and green blocks can "
                    "remain where they are."),
            "red block -> top left corner\n");
  EXPECT_EQ(reading("Move the red block to the top left corner. The blue block and the green block "
                    "should stay where they are."),
            "red block -> top left corner\n");
  EXPECT_EQ(reading("Put the red block on the middle and keep the blue and green blocks where they "
                    "are."),
            "red block -> middle\n");
  // "the bowls themselves": the world's bowls.
  const TextWorld w = bowls_world();
  EXPECT_EQ(reading("Put the yellow block in the blue bowl. The bowls themselves remain where they "
                    "are.",
                    w),
            "yellow block -> blue bowl\n");
}

TEST(InstructionReading, TheLevelBetweenOfAStackOfThreeWhoseEndsAreSaid) {
  // Three blocks, the bottom and the top said: the third is between (was left out, silently).
  EXPECT_EQ(reading("Pile every block but the blue one on the top side with the green block on top "
                    "and the red block at the bottom."),
            "red block -> top side\nyellow block -> red block\ngreen block -> yellow block\n");
  EXPECT_EQ(reading("Stack the red, blue and green blocks on the middle, with the red block at the "
                    "bottom and the green block at the top."),
            "red block -> middle\nblue block -> red block\ngreen block -> blue block\n");
  // Two blocks: as before.
  EXPECT_EQ(reading("Build a tower on the left side with the green block at the bottom and the "
                    "yellow block on top."),
            "green block -> left side\nyellow block -> green block\n");
  // "move A, B and C to S and stack them there": a stack of them on S (was a cycle).
  EXPECT_EQ(reading("Move the red block, the blue block and the green block to the top side and "
                    "then pile them up."),
            "red block -> top side\nblue block -> red block\ngreen block -> blue block\n");
}

TEST(InstructionReading, AnOrderSaidInASentenceOfItsOwn) {
  EXPECT_EQ(reading("Stack the blocks on the middle. The order should be red, blue, yellow, green "
                    "from top to bottom."),
            "green block -> middle\nyellow block -> green block\nblue block -> yellow "
            "block\nred block -> blue block\n");
  // After a sentence that builds no stack, or one with an order of its own: not understood.
  EXPECT_TRUE(reading("Put the red block on the middle. From the top down, the order should be "
                      "green, yellow.")
                  .starts_with("error:"));
  EXPECT_TRUE(
      reading("Stack the blocks on the middle in the order of red, blue. From the top down, "
              "the order should be green, yellow.")
          .starts_with("error:"));
}

TEST(InstructionReading, AFrontedRelationBeforeTheSpotThatSaysWhere) {
  // "next to X, on S, ...": S, where it neighbours X (was not understood).
  EXPECT_EQ(reading("Next to the red block, on the top left corner, put the green block."),
            "green block -> top left corner\n");
  EXPECT_EQ(reading("Put the red block on the left side. Beside it, on the middle, set the yellow "
                    "block down."),
            "red block -> left side\nyellow block -> middle\n");
}

TEST(InstructionReading, ASentenceThatOnlySaysWhichRobotCarries) {
  // A sentence (or a clause after ";") that names robots and carrying and nothing to place asks
  // for nothing the goal does not (was not understood).
  EXPECT_EQ(reading_in_areas("Set the green block on the left side of the kitchen counter. "
                             "Mobile2 should handle any transport that is required."),
            "green block -> kitchen counter, left side\n");
  EXPECT_EQ(reading_in_areas("Put the blue block in the living room; any free robot may ferry "
                             "blocks from one room to the other."),
            "blue block -> living room\n");
  EXPECT_EQ(reading_in_areas("Leave the red block where it is and bring the yellow block to the "
                             "kitchen. Rely on mobile1 for carrying, if needed."),
            "yellow block -> kitchen\n");
  // A robot with an object, a target or a negation is an order or a constraint: not dropped.
  EXPECT_EQ(reading_in_areas("Put the blue block in the living room. Then mobile1 should carry the "
                             "green block to the living room."),
            "blue block -> living room\ngreen block -> living room\n");
  EXPECT_TRUE(reading_in_areas("Put the blue block in the living room. The robots must never carry "
                               "anything between the rooms.")
                  .starts_with("error:"));
  // Alone it orders nothing: not understood.
  EXPECT_TRUE(reading_in_areas("The mobile robots may carry blocks wherever it is needed.")
                  .starts_with("error:"));
}

TEST(InstructionReading, WhereAnObjectWasInAWorldOfTwoAreasAndASwapAcrossThem) {
  // "where X was" names X's spot in its own area (was the spot alone, which the plan filled in
  // the area the moved block stood in).
  EXPECT_EQ(reading_in_areas("Carry the blue block over to the living room, then set the green "
                             "block down where the blue block used to be."),
            "blue block -> living room\ngreen block -> kitchen counter, middle\n");
  EXPECT_EQ(reading_in_areas("Take the yellow block to the kitchen and put the red block on the "
                             "spot the yellow block started out on."),
            "yellow block -> kitchen\nred block -> living room table, top side\n");
  // Two blocks of two areas trade places: each to the other's spot in the other's area.
  EXPECT_EQ(reading_in_areas("Exchange the red block and the green block."),
            "red block -> kitchen counter, bottom side\ngreen block -> living room table, left "
            "side\n");
  // In a world of one area the spot alone, as before.
  EXPECT_EQ(reading("Exchange the red block and the green block."),
            "red block -> bottom side\ngreen block -> left side\n");
}

TEST(InstructionReading, AboveOrBelowWithASpotAfterIt) {
  // After the text put the landmark on a spot, "above it on S" is S when S lies that way in the
  // landmark's column (was the landmark stacked on the object, silently).
  EXPECT_EQ(reading("Set the green block on the top side, then the yellow block right below it, "
                    "on the middle."),
            "green block -> top side\nyellow block -> middle\n");
  EXPECT_EQ(reading("Place the red block in the middle and the blue block just over it on the top "
                    "side."),
            "red block -> middle\nblue block -> top side\n");
  // S in another direction: not understood.
  EXPECT_TRUE(reading("Place the red block in the middle and the blue block above it on the "
                      "bottom right corner.")
                  .starts_with("error: I do not understand 'above it on the bottom right corner'"));
  // A landmark the text does not place: the object goes on it, and the landmark on S (was upside
  // down).
  EXPECT_EQ(reading("Set the red block over the green block at the top left corner."),
            "red block -> green block\ngreen block -> top left corner\n");
  EXPECT_EQ(reading("Heap the yellow block above the blue block on the right side."),
            "blue block -> right side\nyellow block -> blue block\n");
  // "on top of" keeps its reading.
  EXPECT_EQ(reading("Put the yellow block on top of the red block on the bottom side."),
            "yellow block -> red block\nred block -> bottom side\n");
}

TEST(InstructionReading, TheOrderOfTheLevelsSaidInASentenceAfterTheStack) {
  // A sentence with the order and its direction after the stack's sentence lists its levels
  // (was not understood).
  EXPECT_EQ(reading("Heap the blue, green and red blocks on the bottom side. Going from the top "
                    "to the bottom, their order must be red, blue, green."),
            "green block -> bottom side\nblue block -> green block\nred block -> blue block\n");
  EXPECT_EQ(reading("Make one tower on the top side; the sequence has to be yellow, red, from the "
                    "base up."),
            "yellow block -> top side\nred block -> yellow block\n");
  // Without a direction, or after no stack, it stays not understood.
  EXPECT_TRUE(reading("Make one tower on the top side; the sequence has to be yellow, red.")
                  .starts_with("error:"));
  EXPECT_TRUE(reading("Move the yellow block to the top side. The order must be yellow, red, from "
                      "the bottom up.")
                  .starts_with("error:"));
}

TEST(InstructionReading, LevelsThatLeaveOutSomeOfTheStacksBlocks) {
  // The blocks the stack names besides the listed levels take the levels left free (was the
  // listed two alone, the third left out, silently).
  EXPECT_EQ(reading("Pile the yellow, red and green blocks on the top side, with the green block "
                    "lowest and the yellow block highest."),
            "green block -> top side\nred block -> green block\nyellow block -> red block\n");
  // "them" after a clause that moves the blocks there, and an exception (was no plan: each block
  // on another).
  EXPECT_EQ(reading("Carry every block but the yellow one over to the left side and pile them up "
                    "there, with the red block at the base and the green block on top."),
            "red block -> left side\nblue block -> red block\ngreen block -> blue block\n");
  // Several stacks fit the levels said: not understood (was the two named alone).
  EXPECT_TRUE(reading("Make a tower of all four blocks on the right side, with the blue block at "
                      "the top and the red block right below it.")
                  .starts_with("error: I do not understand"));
  // A tower with its bottom named on a spot the text fills already: not understood (was the
  // bottom on the block already there).
  EXPECT_TRUE(reading("Set the red block on the left side, then build a tower on the left side "
                      "with the blue block at the base.")
                  .starts_with("error: I do not understand"));
  EXPECT_EQ(reading("Set the red block on the left side, then stack the blue block and the green "
                    "block there."),
            "red block -> left side\nblue block -> red block\ngreen block -> blue block\n");
}

TEST(InstructionReading, ARoundOfCornersSaidOnceForTheCornersAfterIt) {
  // "going clockwise from there, ... the next corner ... the one after that": each the next
  // corner that way from the one before (was not understood).
  EXPECT_EQ(reading("Place the blue block on the top right corner and then, moving clockwise from "
                    "there, the yellow block on the next corner and the red block on the one "
                    "after it."),
            "blue block -> top right corner\nyellow block -> bottom right corner\nred block -> "
            "bottom left corner\n");
  // The way said with the first corner carries on to the next.
  EXPECT_EQ(reading("Set the red block on the bottom left corner, the green block on the next "
                    "corner clockwise, and the blue block on the following one."),
            "red block -> bottom left corner\ngreen block -> top left corner\nblue block -> top "
            "right corner\n");
  // Without a way round: not understood.
  EXPECT_TRUE(reading("Place the blue block on the top right corner and the yellow block on the "
                      "next corner.")
                  .starts_with("error:"));
}

TEST(InstructionReading, TheBlockThatIsThereNowAfterTheTextMovedAnotherThere) {
  // "the block that is there right now", sent on elsewhere after the text moved another block
  // there: the block standing there in the world (was not understood).
  EXPECT_EQ(reading("Move the red block to the side opposite the left side, and set the block that "
                    "is there right now on the top left corner."),
            "red block -> right side\nblue block -> top left corner\n");
  // Without "now" the block the text put there, as before.
  EXPECT_EQ(reading("Put the green block on the top right corner, then put the red block on the "
                    "block that is on the top right corner."),
            "green block -> top right corner\nred block -> green block\n");
}

TEST(InstructionReading, PhrasesAroundTheOrderThatAskForNothingMoreAndABlockIntroducedByItsPlace) {
  // A leading phrase that only says who carries (was not understood).
  EXPECT_EQ(reading_in_areas("With the help of mobile2 for the transport, bring the red block to "
                             "the kitchen."),
            "red block -> kitchen\n");
  // The number of towers said as what is needed, then checked.
  EXPECT_EQ(reading_in_areas("Two stacks are required. Stack the red block on the yellow block and "
                             "the green block on the blue block."),
            "red block -> yellow block\ngreen block -> blue block\n");
  EXPECT_TRUE(reading_in_areas("Two stacks are required. Stack the red block on the yellow block.")
                  .starts_with("error:"));
  // Several objects that may stay, and a block left out of the tower: nothing more.
  EXPECT_EQ(reading("Set the red block on the middle; the blue block and the green block may stay "
                    "where they are."),
            "red block -> middle\n");
  EXPECT_EQ(reading("Stack the yellow block on the blue block. The red block should be left out of "
                    "the tower."),
            "yellow block -> blue block\n");
  // The spot an object "is sitting on" (was not understood).
  EXPECT_EQ(reading("Move the blue block to the top side and put the green block on the side the "
                    "blue block is standing on now."),
            "blue block -> top side\ngreen block -> right side\n");
  // A block introduced by its place, then "it" (was not understood).
  EXPECT_EQ(reading("There is a block on the top side. Move it to the bottom left corner."),
            "yellow block -> bottom left corner\n");
  // A room fronted after ", and," frames its own clause only (was the clause before sent there).
  EXPECT_EQ(reading_in_areas("Put the yellow block on the left side of the kitchen counter, stack "
                             "the green block on it, and, in the living room, put the blue block "
                             "on the right side of the table."),
            "yellow block -> kitchen counter, left side\ngreen block -> yellow block\nblue block "
            "-> living room table, right side\n");
}

TEST(InstructionReading, ABlockPlacedElsewhereIsNoLevelOfTheStack) {
  // The stack's blocks are those of its own clause: a block the sentence places elsewhere keeps
  // its place (was made the level between, its own place lost).
  EXPECT_EQ(reading("Put the green block on the top left corner and stack the red block on the "
                    "blue block on the middle, with the blue block at the bottom and the red "
                    "block at the top."),
            "green block -> top left corner\nblue block -> middle\nred block -> blue block\n");
  // A later clause's own placement is no level either (the blue block was the level between).
  EXPECT_FALSE(reading("Stack the red block on the green block on the middle, and the blue block "
                       "on the top left corner, with green at the bottom and red at the top.")
                   .find("red block -> blue block") != std::string::npos);
}

TEST(InstructionReading, TheBowlsRewrittenOnlyInsideAWholeStayPhrase) {
  // "The bowls can stay, but move ...": the bowls are not a list that stays (was a bowl moved
  // into a bowl).
  EXPECT_EQ(reading("Put the green block in the red bowl. The bowls can stay, but move the blue "
                    "bowl to the top side.",
                    bowls_world()),
            "green block -> red bowl\nblue bowl -> top side\n");
}

TEST(InstructionReading, TheBlockOnASpotNowInALaterSentence) {
  // In a later sentence "the block that is on S now" is the block the text put there (was not
  // understood when nothing stood there in the world, or the world's block).
  EXPECT_EQ(reading("Put the red block on the middle. Then move the block that is on the middle "
                    "now to the top left corner."),
            "red block -> top left corner\n");
  EXPECT_EQ(reading("Put the red block on the top side. Then move the block that is on the top "
                    "side now to the middle."),
            "red block -> middle\n");
}
TEST(InstructionReading, AnOrderSentenceAfterAStackThatIsNotTheLastClauseOrSaysItsOwnLevels) {
  // The order is the stack's only when its clause ends the sentence and says no levels of its
  // own (was attached to the last clause: the stack built upside down, or the order ignored).
  EXPECT_TRUE(reading("Stack the red and green blocks on the top right corner, and put the blue "
                      "block on the top left corner. From the top down, the order should be red, "
                      "green.")
                  .starts_with("error:"));
  EXPECT_TRUE(reading("Stack the red block on the green block on the top right corner. From the "
                      "bottom up, the order is red, green.")
                  .starts_with("error:"));
  EXPECT_TRUE(reading("Stack the blocks on the middle with red at the bottom. From the top down, "
                      "the order should be red, green, blue, yellow.")
                  .starts_with("error:"));
  EXPECT_EQ(reading("Stack the red and green blocks on the top right corner. From the top down, "
                    "the order should be red, green."),
            "green block -> top right corner\nred block -> green block\n");
}

TEST(InstructionReading, ABlockLeftOutOfATowerOfAllTheBlocks) {
  // After "all the blocks" the block left out is not stacked (was stacked, the sentence
  // dropped); a tower that names it is a contradiction: not understood.
  EXPECT_EQ(reading("Stack all the blocks on the middle. The green block is not part of it."),
            "red block -> middle\nblue block -> red block\nyellow block -> blue block\n");
  EXPECT_TRUE(reading("Build a tower of the red, green and blue blocks on the middle. The green "
                      "block is not part of it.")
                  .starts_with("error:"));
}

TEST(InstructionReading, AListThatStaysNamingAnObjectTheTextMoves) {
  // A listed object the text moves: a contradiction, not understood (was the move, the list
  // dropped); one named only as a landmark or target stays.
  EXPECT_TRUE(reading("Put the red block on the middle; the blue block and the red block can stay "
                      "where they are.")
                  .starts_with("error:"));
  EXPECT_EQ(reading("Stack the yellow block on the red block; the red block and the blue block "
                    "stay where they are."),
            "yellow block -> red block\n");
}

TEST(InstructionReading, TheSpotAnObjectIsOnIsOfTheKindItsNounSays) {
  // The green block stands on the bottom side: "the corner" it is on names no corner (was the
  // bottom side, silently, for the widened verbs).
  EXPECT_TRUE(reading("Put the red block on the corner that the green block started out on.")
                  .starts_with("error:"));
  EXPECT_TRUE(reading("Put the red block on the corner that the green block is sitting on.")
                  .starts_with("error:"));
  EXPECT_EQ(reading("Put the red block on the side that the green block started out on."),
            "red block -> bottom side\n");
}

TEST(InstructionReading, ABlockIntroducedByItsPlaceIsNotAnItAfterAnotherObject) {
  // "it" after another object named in its sentence may be that object: not understood (was
  // the introduced block, silently).
  EXPECT_TRUE(reading("There is a block on the left side. Put the blue block on the middle and the "
                      "green block on it.")
                  .starts_with("error:"));
  EXPECT_TRUE(reading("There is a block on the left side. Put the blue block on the middle and "
                      "stack the green block on it.")
                  .starts_with("error:"));
}

TEST(InstructionReading, AnExclusionOrAStackOfThemThatSaysMoreAfterTheBlock) {
  // "without using X as the base" is no tower without X (was read so, silently).
  EXPECT_TRUE(reading("Build a tower on the middle without using the green block as the base.")
                  .starts_with("error:"));
  EXPECT_TRUE(
      reading("Build a tower on the middle without the green block on top.").starts_with("error:"));
  // "move A, B and C to S and stack them on D": D is not moved to S (was moved there).
  EXPECT_EQ(reading("Move the red block, the blue block and the green block to the middle and "
                    "stack them on the yellow block.")
                .find("yellow block -> middle"),
            std::string::npos);
}

TEST(InstructionReading, ASentenceOfCarryingThatNamesObjectsIsNotDropped) {
  // Objects said by a quantifier or a pronoun, or a target said by "across" or "its own room":
  // the sentence asks for more than who carries (was dropped, silently).
  EXPECT_NE(reading_in_areas("Put the red block on the middle of the kitchen counter. Mobile1 "
                             "should carry every other block over to its own room as well."),
            "red block -> kitchen counter, middle\n");
  EXPECT_NE(reading_in_areas("Put the red block on the middle of the kitchen counter. A mobile "
                             "robot should deliver it and the rest too."),
            "red block -> kitchen counter, middle\n");
}

TEST(InstructionReading, APurposeClauseAboutAnotherObject) {
  // The clause makes another object the base: not understood (was dropped, silently).
  EXPECT_TRUE(reading("Put the green block on the middle, so that the red block can be the base of "
                      "a tower.")
                  .starts_with("error:"));
  EXPECT_EQ(reading("Put the green block on the middle, so that the green block can be the base "
                    "of a tower."),
            "green block -> middle\n");
}

TEST(InstructionReading, AnAppositionByTheRobotsWhereTheArmsShareNoSide) {
  // The arms stand at two sides: which side is theirs is not known, and the apposition is left
  // as it was before its rule (was not understood).
  const std::string text =
      "Environment A.\nAreas:\n" + kTable +
      "Robots:\n- robot1: robot arm at the living room table, base at (-0.35, -0.55) m, reach "
      "1.10 m. It can grasp objects of any colour.\n- robot2: robot arm at the living room "
      "table, base at (0.35, 0.55) m, reach 1.10 m. It can grasp objects of any colour.\n"
      "Objects:\n" +
      object("red block", "left side") + object("green block", "bottom side");
  auto w = parse_world_text(text);
  ASSERT_TRUE(w);
  EXPECT_EQ(reading("Put the green block in the middle of the top side of the table, away from "
                    "the robots, and the red block in the middle of the bottom side.",
                    *w),
            reading("Put the green block in the middle of the top side of the table, away from "
                    "the robots, and the red block in the middle of the bottom side."));
}

TEST(InstructionReading, ARelationSaidWithItsSpotMustAgreeWithIt) {
  // "beside X, on S", "A beside X on S", "A on S, beside X": S where it lies one step along a
  // row or column from X's spot (where the text puts X, else where X is); elsewhere, or where X
  // is not placed, not understood (was S, the relation dropped unchecked).
  EXPECT_EQ(reading("Beside the blue block, on the top right corner, put the yellow block."),
            "yellow block -> top right corner\n");
  EXPECT_TRUE(reading("Beside the blue block, on the top left corner, put the yellow block.")
                  .starts_with("error:"));
  EXPECT_EQ(reading("Set the red block on the middle and the yellow block alongside it on the "
                    "bottom side."),
            "red block -> middle\nyellow block -> bottom side\n");
  EXPECT_TRUE(reading("Set the red block on the middle and the yellow block alongside it on the "
                      "bottom right corner.")
                  .starts_with("error:"));
  EXPECT_EQ(reading("Put the yellow block on the bottom left corner, next to the green block."),
            "yellow block -> bottom left corner\n");
  EXPECT_TRUE(reading("Put the yellow block on the bottom left corner, next to the blue block.")
                  .starts_with("error:"));
  EXPECT_TRUE(reading("Put the yellow block on the top side, next to it.").starts_with("error:"));
  // The spot of the landmark where the text has put it: the blue block goes to the top right
  // corner first.
  EXPECT_EQ(reading("Move the blue block to the top right corner, then put the red block on the "
                    "top side, beside it."),
            "blue block -> top right corner\nred block -> top side\n");
}

TEST(InstructionReading, AboveALandmarkTheTextDoesNotPlaceWithASpotAfterIt) {
  // The green block stands on the bottom side, below the middle in the table's plane: "over the
  // green block on the middle" may be the middle (the plane) or a stack there (not understood;
  // was the green block carried to the middle, silently).
  EXPECT_TRUE(
      reading("Set the yellow block over the green block on the middle.").starts_with("error:"));
  // The landmark on that spot already, a spot off its column, or a verb of stacking: the stack.
  EXPECT_EQ(reading("Set the yellow block over the green block on the bottom side."),
            "yellow block -> green block\ngreen block -> bottom side\n");
  EXPECT_EQ(reading("Set the yellow block over the green block on the left side."),
            "yellow block -> green block\ngreen block -> left side\n");
  EXPECT_EQ(reading("Pile the yellow block above the green block on the middle."),
            "green block -> middle\nyellow block -> green block\n");
}

TEST(InstructionReading, LevelsOfAStackBesideAPlacementOfItsOwn) {
  // The levels name the stack's blocks: they are the stack's, and the block placed on its own
  // goes where it is said, before the levels or after them (was one stack of all three blocks on
  // that block's place, silently).
  EXPECT_EQ(reading("Pile the yellow block on the blue block on the top right corner, and the red "
                    "block on the bottom left corner, with the blue one at the bottom and the "
                    "yellow one at the top."),
            "blue block -> top right corner\nyellow block -> blue block\nred block -> bottom left "
            "corner\n");
  EXPECT_EQ(
      reading("Build a tower of the yellow and blue blocks on the top right corner, with blue "
              "lowest, and the red block on the bottom left corner."),
      "blue block -> top right corner\nyellow block -> blue block\nred block -> bottom left "
      "corner\n");
  // A list of the stack's own blocks before the levels is no placement of its own.
  EXPECT_EQ(reading("Stack the blue block, the yellow block and the red block on the top right "
                    "corner, with blue at the bottom and red at the top."),
            "blue block -> top right corner\nyellow block -> blue block\nred block -> yellow "
            "block\n");
}

TEST(InstructionReading, ObjectsLeftWhereTheyAreThatTheTextMoves) {
  // "leave/keep ... where they are", "X remains where it is" of an object the text also moves:
  // not understood (was the move, the stay dropped silently).
  EXPECT_TRUE(reading("Set the yellow block on the bottom left corner, but keep the yellow and "
                      "green blocks where they are.")
                  .starts_with("error:"));
  EXPECT_TRUE(reading("Slide the green block to the middle and leave the green block alone.")
                  .starts_with("error:"));
  EXPECT_TRUE(reading("The green block remains where it is; carry the green block to the top left "
                      "corner.")
                  .starts_with("error:"));
  // The others stay, or the object that stays is a landmark: nothing to do for them.
  EXPECT_EQ(reading("Set the yellow block on the bottom left corner, but keep the red and green "
                    "blocks where they are."),
            "yellow block -> bottom left corner\n");
  EXPECT_EQ(reading("Leave the blue block where it is and set the red block on the blue block."),
            "red block -> blue block\n");
}

TEST(InstructionReading, WhatStaysSaidInOtherWays) {
  // "never touch A and B", "do not disturb the bowls (they are fine as they are)", "keep both
  // bowls where they are", "X's remaining where it is": nothing to do for them, checked against
  // the moves (were not understood).
  EXPECT_EQ(reading("Please never touch the yellow and green blocks, and put the red block on the "
                    "middle."),
            "red block -> middle\n");
  EXPECT_TRUE(reading("Never touch the yellow and green blocks, and put the green block on the "
                      "middle.")
                  .starts_with("error:"));
  const TextWorld bowls = world(
      "- red bowl: on living room table, top left corner. Reachable by robot1, robot2; "
      "graspable by robot1, robot2.\n- blue bowl: on living room table, middle. Reachable by "
      "robot1, robot2; graspable by robot1, robot2.\n");
  EXPECT_EQ(reading("Do not disturb the bowls (they are fine as they are), and put the red block "
                    "in the blue bowl.",
                    bowls),
            "red block -> blue bowl\n");
  EXPECT_EQ(
      reading("Keep both bowls where they are and put the green block in the blue bowl.", bowls),
      "green block -> blue bowl\n");
  EXPECT_EQ(reading("The yellow block's remaining where it is; move the red block to the bottom "
                    "right corner."),
            "red block -> bottom right corner\n");
  // Before the next clause: the object that stays does not go where that clause says (was read
  // so, silently).
  EXPECT_EQ(reading("The yellow block stays where it is, and the red block goes on the middle."),
            "red block -> middle\n");
  EXPECT_EQ(reading("The red and yellow blocks remain in place, and the blue block goes to the "
                    "bottom left corner."),
            "blue block -> bottom left corner\n");
}

TEST(InstructionReading, AFrontedPlaceBeforeAStackWithoutAVerb) {
  // "on S, A on B" as a clause of its own: the stack on S (was A on B where B stood, silently).
  EXPECT_EQ(reading("Two stacks: on the bottom right corner, the yellow block on the red block; on "
                    "the top left corner, the green block on the blue block."),
            "red block -> bottom right corner\nyellow block -> red block\nblue block -> top left "
            "corner\ngreen block -> blue block\n");
}

TEST(InstructionReading, EachOnADifferentCornerOfOneSide) {
  // "a different left corner": the corners of that side (were all four, silently).
  EXPECT_EQ(reading("The red block and the yellow block should each go to a different left "
                    "corner."),
            "distinct: red block yellow block among top left corner bottom left corner\n");
  EXPECT_TRUE(reading("The red, yellow and green blocks should each go to a different left corner.")
                  .starts_with("error:"));
  // A corner of the choice held by a block the goal does not name: that block is moved aside
  // and every block of the choice gets a corner (one was left where it was).
  const TextWorld w =
      environment_a(object("red block", "bottom right corner") + object("blue block", "top side") +
                    object("yellow block", "bottom left corner"));
  Lexicon lexicon;
  auto goal =
      parse_instruction("The red and blue blocks go on different bottom corners.", w, lexicon);
  ASSERT_TRUE(goal) << goal.error().message;
  const std::vector<Placement> placements = resolve_goal(w, *goal);
  ASSERT_EQ(placements.size(), 2u);
  EXPECT_EQ(placements[1].object, "blue block");
  EXPECT_EQ(placements[1].target.name, "bottom left corner");
}

TEST(InstructionReading, AfterItBetweenTheLevelsOfAStack) {
  // "A first, right after it B, then C, and D last": "after it" goes on up (B was left to the
  // order the blocks were named in, silently).
  EXPECT_EQ(reading("Pile every block on the middle, the yellow block first, right after it the "
                    "green block, then the red block, and the blue block last."),
            "yellow block -> middle\ngreen block -> yellow block\nred block -> green block\nblue "
            "block -> red block\n");
}

TEST(InstructionReading, ASpotOfAnAreaSaidByAPossessive) {
  // "the left side of its table": which area is not known (was another spot's area).
  EXPECT_TRUE(reading_in_areas("Put the green block on the middle of the kitchen counter and the "
                               "red block on the left side of its table.")
                  .starts_with("error:"));
  // "a corner of its own" is no area.
  EXPECT_FALSE(
      reading("Put the red and blue blocks each on a corner of its own.").starts_with("error:"));
}

TEST(InstructionReading, ASummaryOfTheClausesAfterIt) {
  // "bring all the blocks to AREA, A and B on ..., and C and D on ...": the area frames the
  // placements after it, its groups of corners that area's (was one stack of every block).
  EXPECT_EQ(reading_in_areas("Bring all the blocks to the kitchen counter, the green and yellow "
                             "ones on the two bottom corners, one each, and the red and blue ones "
                             "stacked in the middle with red at the bottom."),
            "red block -> kitchen counter, middle\nblue block -> red block\ndistinct: green block "
            "yellow block of kitchen counter\n");
}

TEST(InstructionReading, ARelationWithItsSpotOfAnotherArea) {
  // The landmark stands on the living room table, the spot is said of the kitchen counter: they
  // are not next to each other (was the counter's corner, silently).
  EXPECT_TRUE(reading_in_areas("Set the yellow block next to the red block on the top left corner "
                               "of the kitchen counter.")
                  .starts_with("error:"));
  EXPECT_EQ(reading_in_areas("Set the yellow block next to the blue block on the top side of the "
                             "kitchen counter."),
            "yellow block -> kitchen counter, top side\n");
}

TEST(InstructionReading, AStackSaidOverOrAboveItsBaseIsBuiltTheRightWayUp) {
  // "stack A over B", "pile A above it": A goes on B (was B on A, and the base's own place lost).
  EXPECT_EQ(reading("Pile the yellow block over the green one."), "yellow block -> green block\n");
  EXPECT_EQ(reading("Stack the red and yellow blocks atop the blue block."),
            "red block -> blue block\nyellow block -> red block\n");
  EXPECT_EQ(reading("Set the green block on the top side; then stack the blue block directly "
                    "above it."),
            "green block -> top side\nblue block -> green block\n");
  EXPECT_EQ(reading("Move the red block to the middle and pile the yellow block over it on the "
                    "middle."),
            "red block -> middle\nyellow block -> red block\n");
  // "under" the other way round, with or without the stack's place.
  EXPECT_EQ(reading("Stack the green block below the yellow one."),
            "yellow block -> green block\n");
  EXPECT_EQ(reading("Stack the blue block underneath the red block on the bottom side."),
            "blue block -> bottom side\nred block -> blue block\n");
}

TEST(InstructionReading, ItAfterAnExceptionIsTheBlockLeftOut) {
  // The block an exception names is the antecedent of the next "it" (was the last of the other
  // blocks, taken out of the tower, and the block left out never moved).
  const std::string tower =
      "red block -> middle\nblue block -> red block\nyellow block -> blue block\n";
  EXPECT_EQ(reading("Make a stack on the middle without the green block; then move it to the top "
                    "right corner."),
            tower + "green block -> top right corner\n");
  EXPECT_EQ(reading("Pile every block except the green one on the middle, and set it on the "
                    "right side."),
            tower + "green block -> right side\n");
  EXPECT_EQ(reading("Put all the blocks but the blue one on the middle, then put it on the top "
                    "side."),
            "red block -> middle\nyellow block -> red block\ngreen block -> yellow block\n"
            "blue block -> top side\n");
  // The block left out placed on a spot of its own is read (was not understood); on the tower's
  // own spot it is not understood.
  EXPECT_EQ(reading("Build a tower on the middle without the green block and put the green block "
                    "on the top right corner."),
            tower + "green block -> top right corner\n");
  EXPECT_TRUE(reading("Build a tower on the middle without the green block, then put it on the "
                      "middle.")
                  .starts_with("error:"));
  // After "is not part of it" the next "it" is the block left out: never another block.
  EXPECT_EQ(reading("Stack all the blocks on the middle. The green block is not part of it. "
                    "Move it to the top right corner.")
                .find("yellow block -> top right corner"),
            std::string::npos);
}

TEST(InstructionReading, ItAfterAnObjectNamedBesideAnIntroducedBlock) {
  // One object named before "it", the "it" no landmark: it may be that object, never silently
  // the block the text introduced (was the yellow block put on the green one).
  // "... and keep it there": whichever block "it" is, it stays; the order alone (sixteenth
  // round, instruction_misreadings_test.cpp; was not understood).
  EXPECT_EQ(reading("There's a block on the top side. Take the green block to the middle and "
                    "keep it there."),
            "green block -> middle\n");
  EXPECT_TRUE(reading("There is a block on the top side. If the red block is on the left side, "
                      "take it to the middle.")
                  .starts_with("error:"));
  // As a landmark, or with no object before it, "it" is still the block introduced.
  EXPECT_EQ(reading("There is a block on the top side. Set the red block beside it."),
            "red block -> top left corner\n");
  EXPECT_EQ(reading("There is a block on the top side. Stack the green block on it."),
            "green block -> yellow block\n");
  EXPECT_EQ(reading("There is a block on the top side. Take it to the middle."),
            "yellow block -> middle\n");
}

TEST(InstructionReading, ARoomFrontedInALaterClauseFramesItsOwnPronouns) {
  // "it" after the clause's own object: the room frames the clause (was the area of the clause
  // before, silently).
  EXPECT_EQ(reading_in_areas("Set the yellow block on the middle of the living room table, and "
                             "over in the kitchen, place the green block on the right side and "
                             "pile the blue block on it."),
            "yellow block -> living room table, middle\ngreen block -> kitchen counter, right "
            "side\nblue block -> green block\n");
  EXPECT_EQ(reading_in_areas("Put the red block on the top side of the living room table, then in "
                             "the kitchen move the green block to the top left corner and the "
                             "blue block next to it."),
            "red block -> living room table, top side\ngreen block -> kitchen counter, top left "
            "corner\nblue block -> kitchen counter, left side\n");
  // A room framing a stack on an object the text placed in it keeps that object's spot (was the
  // room alone); placed in the other room, not understood.
  EXPECT_EQ(reading_in_areas("Put the green block on the top side of the kitchen counter. In the "
                             "kitchen, stack the red block on it."),
            "green block -> kitchen counter, top side\nred block -> green block\n");
  EXPECT_TRUE(reading_in_areas("Put the green block on the top side of the kitchen counter. In "
                               "the living room, stack the red block on it.")
                  .starts_with("error:"));
}

TEST(InstructionReading, AMoveOutOfTheWayForAnotherBlockIsNotReadAsAStack) {
  // A move with no destination said for another block's sake: not understood (was the block
  // moved away put on the spot and the other on it).
  EXPECT_TRUE(reading("Shift the yellow block aside so that the blue block can go on the top "
                      "side.")
                  .starts_with("error:"));
  EXPECT_TRUE(reading("Take the yellow block off the top side, so the red block can be put there.")
                  .starts_with("error:"));
  EXPECT_TRUE(reading("Lift the yellow block so the green block can go on the top side.")
                  .starts_with("error:"));
  // A move with its own destination, or a purpose about the same block, is read as before.
  EXPECT_EQ(reading("Move the yellow block to the middle so that the red block can go on the top "
                    "side."),
            "yellow block -> middle\nred block -> top side\n");
}

TEST(InstructionReading, AnOrderSaidAfterASentenceOfTwoClausesOrWithABlockOfItsOwn) {
  // After a sentence of two clauses the order may be either's: not understood (was attached to
  // the last clause, one tower of all the blocks or the order reversed).
  EXPECT_TRUE(reading("Pile the green and yellow blocks on the top side and the red and blue "
                      "blocks on the bottom side. Going from the bottom up, the order is yellow, "
                      "green.")
                  .starts_with("error:"));
  EXPECT_TRUE(reading("Stack the red and yellow blocks on the middle, but set the blue block on "
                      "the left side. From the top down the order should be red, yellow.")
                  .starts_with("error:"));
  EXPECT_TRUE(reading("Stack the red and yellow blocks on the middle, the green block goes on the "
                      "right side. From the bottom up, the order is yellow, red.")
                  .starts_with("error:"));
  // A block in the order the stack's clause does not name: not understood (was added to it).
  EXPECT_TRUE(reading("Stack the green and yellow blocks on the middle. From the top down, the "
                      "order is yellow, green, red.")
                  .starts_with("error:"));
  // One clause, the order's blocks its own: read as before.
  EXPECT_EQ(reading("Stack the green block and the yellow block on the middle. From the top down, "
                    "the order is yellow, green."),
            "green block -> middle\nyellow block -> green block\n");
}

TEST(InstructionReading, ASentenceOfCarryingThatCountsOrSetsItsBlocksIsNotDropped) {
  // Blocks said by a set or a count, or a room by its robot: more than who carries (was dropped,
  // the first sentence read alone, silently).
  for (const char* second : {"Mobile2 should carry the remaining ones to the other room.",
                             "Then mobile2 should carry two more blocks to the other room.",
                             "Mobile1 should also carry one block to the other room.",
                             "Mobile2 should carry the other ones to its room."}) {
    EXPECT_TRUE(reading_in_areas(std::string("Put the yellow block on the top side of the kitchen "
                                             "counter. ") +
                                 second)
                    .starts_with("error:"))
        << second;
  }
  // Who carries alone is still dropped.
  EXPECT_EQ(reading_in_areas("Put the yellow block on the top side of the kitchen counter. Let "
                             "mobile1 carry blocks between the rooms."),
            "yellow block -> kitchen counter, top side\n");
}

TEST(InstructionReading, APurposeClauseOfATowerThatNoLaterClauseBuilds) {
  // A tower said to be built on the object, or a stack built elsewhere later: not understood
  // (was dropped, the tower never built or built elsewhere, silently).
  EXPECT_TRUE(reading("Set the blue block on the top side so that it becomes the bottom of a "
                      "stack of three blocks.")
                  .starts_with("error:"));
  EXPECT_TRUE(reading("Put the blue block on the top side so it can be the base of a tower, then "
                      "pile the red block on the green block.")
                  .starts_with("error:"));
  // Built on it later, or only made possible: dropped as before.
  EXPECT_EQ(reading("Put the blue block on the top side so that it is the base of a tower, and "
                    "stack the red block on it."),
            "blue block -> top side\nred block -> blue block\n");
  EXPECT_EQ(reading("Put the blue block on the top side so that it can be the base of a tower."),
            "blue block -> top side\n");
}

TEST(InstructionReading, AnAreaOrRoomTheWorldLacksIsNotUnderstoodNotReadAsAnotherPlace) {
  // Environment A has one table: the counter and the kitchen name nothing there (the second
  // placement was read as the bottom left corner).
  for (const std::string instruction :
       {"Set the red block on the top left corner, then the blue block on the top left corner of "
        "the counter.",
        "Fetch the red block from the kitchen and set it down in the middle."}) {
    EXPECT_EQ(reading(instruction).rfind("error: I do not understand", 0), 0u) << instruction;
  }
  // Environment B's shelf has handover spots, no corners (was read as the shelf's corner); its
  // blocks are not in a kitchen (were stacked in the middle).
  auto b = parse_world_text(
      environment_b_text(object("red block", "left side") + object("blue block", "right side")));
  ASSERT_TRUE(b) << b.error().message;
  for (const std::string instruction : {"Put the red block on the top left corner of the shelf.",
                                        "Move all the blocks in the kitchen to the middle."}) {
    EXPECT_EQ(reading(instruction, *b).rfind("error: I do not understand", 0), 0u) << instruction;
  }
}

TEST(InstructionReading, TheRobotsSideOfEachAreaInAWorldOfTwoRooms) {
  auto c = parse_world_text("Environment C.\nAreas:\n" + kTable + kKitchenAndRobots +
                            object("red block", "left side") +
                            "- blue block: on kitchen counter, middle. Reachable by robot3; "
                            "graspable by robot3.\n");
  ASSERT_TRUE(c) << c.error().message;
  Lexicon lexicon;
  // The living room's arm stands at the table's bottom side (was not understood: the kitchen's
  // arm, at x = 6 m, was taken for one at the table's right).
  auto goal = parse_instruction(
      "Slide the red block to the edge of the living room table nearest the robots.", *c, lexicon);
  ASSERT_TRUE(goal) << goal.error().message;
  ASSERT_EQ(goal->placements.size(), 1u);
  EXPECT_EQ(goal->placements[0].target.area, "living room table");
  EXPECT_EQ(goal->placements[0].target.name, "bottom side");
  // The counter stands off the origin: its robot's side is not said by the prompt.
  EXPECT_FALSE(parse_instruction(
      "Put the blue block on the side of the kitchen counter facing the robots.", *c, lexicon));
  // Opposite corners of the counter are the counter's (were of no area).
  goal = parse_instruction("Place the red and blue blocks on opposite corners of the counter.", *c,
                           lexicon);
  ASSERT_TRUE(goal) << goal.error().message;
  ASSERT_EQ(goal->placements.size(), 2u);
  EXPECT_EQ(goal->placements[0].target.area, "kitchen counter");
  EXPECT_EQ(goal->placements[1].target.area, "kitchen counter");
}

TEST(InstructionReading, WishWrappersAndClosingsAroundAnOrder) {
  EXPECT_EQ(reading("It would be lovely if the robots could stack the red block on the blue block "
                    "on the middle."),
            "blue block -> middle\nred block -> blue block\n");
  EXPECT_EQ(reading("It would be nice if the green block could end up on the top left corner."),
            "green block -> top left corner\n");
  EXPECT_EQ(reading("We need the green block moved to the right side, please."),
            "green block -> right side\n");
  EXPECT_EQ(reading("I'd love the red block and the blue block placed on the two top corners, one "
                    "on each."),
            "distinct: red block blue block among top left corner top right corner\n");
  EXPECT_EQ(reading("Put the red block on the left side, if you don't mind."),
            "red block -> left side\n");
  // A negation after the wrapper stays, and is not understood; a condition on the scene is no
  // closing.
  EXPECT_TRUE(reading("It would be great if the red block could not go on the middle.")
                  .starts_with("error:"));
  EXPECT_TRUE(
      reading("It would be great if you did not move the red block.").starts_with("error:"));
  EXPECT_TRUE(reading("Put the red block on the middle if the blue block is on the left side, "
                      "please.")
                  .starts_with("error:"));
}

TEST(InstructionReading, AFreeChoiceOfWhoGoesWhereSaidAfterThePlaces) {
  EXPECT_EQ(reading("Put the red block and the blue block on the two left corners, one on each; I "
                    "don't mind which one goes where."),
            "distinct: red block blue block among top left corner bottom left corner\n");
  EXPECT_EQ(reading("Put the red and yellow blocks on the two top corners, one on each, and it "
                    "doesn't matter which block goes on which corner."),
            "distinct: red block yellow block among top left corner top right corner\n");
  EXPECT_EQ(reading("Put the green block on a corner; which corner does not matter.")
                .starts_with("green block -> "),
            true);
  // Said before the places, it is not understood.
  EXPECT_TRUE(reading("It doesn't matter which corner the red block goes on, but put it on a "
                      "corner.")
                  .starts_with("error:"));
}

TEST(InstructionReading, PassiveSwapsAndPlacings) {
  EXPECT_EQ(reading("The blue block and the yellow block should be exchanged with one another."),
            "blue block -> top side\nyellow block -> right side\n");
  EXPECT_EQ(reading("The red block is to be swapped with the yellow block."),
            "red block -> top side\nyellow block -> left side\n");
  EXPECT_EQ(reading("The green block is to be placed on the bottom left corner, after which the "
                    "red block should go on the top right corner."),
            "green block -> bottom left corner\nred block -> top right corner\n");
  // A negated swap, and a causative one, are as before.
  EXPECT_TRUE(
      reading("The red block and the green block should not be swapped.").starts_with("error:"));
  EXPECT_EQ(reading("Have the red block and the green block trade places."),
            "red block -> bottom side\ngreen block -> left side\n");
}

TEST(InstructionReading, TemporalConnectivesBetweenClauses) {
  EXPECT_EQ(reading("Put the blue block on the middle; as soon as this is finished, put the red "
                    "block on the top left corner."),
            "blue block -> middle\nred block -> top left corner\n");
  EXPECT_EQ(reading("Put the blue block on the middle; once you are done with that, stack the "
                    "green block on it."),
            "blue block -> middle\ngreen block -> blue block\n");
  EXPECT_EQ(reading("First of all, put the red block on the bottom right corner, and only after "
                    "that put the blue block on the top right corner."),
            "red block -> bottom right corner\nblue block -> top right corner\n");
  // "to begin with" of the scene stays a time of the scene.
  EXPECT_EQ(reading("The red block is on the left side to begin with; move it to the middle."),
            "red block -> middle\n");
}

TEST(InstructionReading, AConditionThatRestatesTheTarget) {
  EXPECT_EQ(reading("Move the blue block to the top left corner unless it is already there."),
            "blue block -> top left corner\n");
  EXPECT_EQ(reading("Put the red block on the middle, if it is not there already."),
            "red block -> middle\n");
  // A condition before its clause, or on another place, is not understood.
  EXPECT_TRUE(reading("If it is not there already, put the red block on the middle.")
                  .starts_with("error:"));
  EXPECT_TRUE(reading("Put the red block on the middle if it is not on the left side already.")
                  .starts_with("error:"));
}

TEST(InstructionReading, ChainsOfLevelsAfterAClauseThatBuildsAStack) {
  EXPECT_EQ(reading("Stack the blocks on the left side so that red is on top of blue, which is on "
                    "top of green, which is on top of yellow."),
            "yellow block -> left side\ngreen block -> yellow block\nblue block -> green "
            "block\nred block -> blue block\n");
  EXPECT_EQ(reading("Make a tower on the middle with yellow beneath green, which is beneath red."),
            "yellow block -> middle\ngreen block -> yellow block\nred block -> green block\n");
  EXPECT_EQ(reading("Build a stack in the bottom left corner such that the blue block is below the "
                    "red block."),
            "blue block -> bottom left corner\nred block -> blue block\n");
  // Links of two relations are not one order.
  EXPECT_TRUE(reading("Build a tower on the middle so that red is under blue, which is on top of "
                      "green.")
                  .starts_with("error:"));
}

TEST(InstructionReading, ARoundOfCornersThatGoesOnFromThere) {
  EXPECT_EQ(reading("Put the green block on the bottom right corner. Then, going counterclockwise "
                    "from there, put the blue block, the red block and the yellow block."),
            "green block -> bottom right corner\nblue block -> top right corner\nred block -> top "
            "left corner\nyellow block -> bottom left corner\n");
  // A round that names the block already there starts with it, as before.
  EXPECT_EQ(reading("Put the green block on the top left corner. Going clockwise from there, put "
                    "the green block, the red block and the blue block."),
            "green block -> top left corner\nred block -> top right corner\nblue block -> bottom "
            "right corner\n");
}

TEST(InstructionReading, TheCornersOfAPairSaidByOneWordEach) {
  EXPECT_EQ(reading("Take the red block and the blue block and put them on the two top corners, "
                    "blue on the right one and red on the left one."),
            "blue block -> top right corner\nred block -> top left corner\n");
  // A word of the side's own axis names no corner of the two: not understood (was the two
  // blocks on any corners, silently).
  EXPECT_TRUE(reading("Put them on the two left corners, red on the left one and blue on the "
                      "bottom one.")
                  .starts_with("error:"));
}

TEST(InstructionReading, PlacesAndObjectsSaidByAnaphoraAndPlacementsAfterWith) {
  EXPECT_EQ(reading_in_areas("The blue block is to be carried to the living room and set on the "
                             "top right corner of the table there."),
            "blue block -> living room table, top right corner\n");
  EXPECT_EQ(reading_in_areas("Take the red block to the kitchen counter, with the yellow block on "
                             "its top side."),
            "red block -> kitchen\nyellow block -> kitchen counter, top side\n");
  // "with" and a block or "it" are levels of a stack, as before; "the other two corners" are no
  // blocks.
  EXPECT_EQ(reading("Put the red block on the top side, with the blue block on it."),
            "red block -> top side\nblue block -> red block\n");
  EXPECT_TRUE(reading("Put the other two corners free.").starts_with("error:"));
}

TEST(InstructionReading, AConditionOnWhereAnObjectIsIsNotReadAsAPlacement) {
  // Was the blue block placed on the left side, silently.
  EXPECT_EQ(reading("I'd like the red block put on the middle only if the blue block is on the "
                    "left side."),
            "error: I do not understand 'only if the blue block is on the left side'");
  EXPECT_TRUE(reading("Put the red block on the middle if the green block is not on the top side.")
                  .starts_with("error:"));
  // A description by the colour of a thing that has none leaves its clause not understood (the
  // rest was read alone, silently).
  EXPECT_TRUE(reading("It would be great if the block that is the colour of a chair could go on "
                      "the top left corner, with the yellow block stacked on top of it.")
                  .starts_with("error:"));
  // A condition that restates the target, and one on who carries, are as before.
  EXPECT_EQ(reading("Put the red block on the middle unless it is already there."),
            "red block -> middle\n");
}

TEST(InstructionReading, ThemAfterASentenceThatSaysWhereAListOfBlocksIs) {
  EXPECT_EQ(reading_in_areas("The red and yellow blocks are on the living room table at the "
                             "moment. Carry them to the kitchen."),
            "red block -> kitchen\nyellow block -> kitchen\n");
  // "them" after another object of its sentence is not taken for the list (as before).
  EXPECT_TRUE(reading_in_areas("The red and yellow blocks are on the table right now. Put the "
                               "blue block on the middle of the counter and stack them on it.")
                  .starts_with("error:"));
}

TEST(InstructionReading, AClauseAfterButWithASubjectOfItsOwnIsReadApart) {
  // "A is fine / can be left, but B goes to S": B alone goes to S (was one clause, A taken to S
  // and B stacked on it); a first clause the model does not read is not understood.
  EXPECT_EQ(reading("The red block is fine where it is, but move the blue block to the middle."),
            "blue block -> middle\n");
  EXPECT_EQ(reading("The red and blue blocks are fine where they are; the green block goes to "
                    "the middle."),
            "green block -> middle\n");
  EXPECT_EQ(reading("The red block and the blue block are fine where they are, and the green "
                    "block goes to the middle."),
            "green block -> middle\n");
  EXPECT_EQ(reading("The red and blue blocks are staying put, and the green block goes to the "
                    "middle."),
            "green block -> middle\n");
  EXPECT_TRUE(reading("The yellow block is fine, but the green block goes to the middle.")
                  .starts_with("error:"));
  EXPECT_TRUE(reading("The red block doesn't need to move, but the blue block goes to the middle.")
                  .starts_with("error:"));
  // Read as before: two orders joined by "but", and an exception with "but".
  EXPECT_EQ(reading("Put the red block on the left side, but the blue block goes on the right "
                    "side."),
            "red block -> left side\nblue block -> right side\n");
  EXPECT_EQ(reading("Stack every block but the blue block on the middle."),
            "red block -> middle\nyellow block -> red block\ngreen block -> yellow block\n");
}

}  // namespace
}  // namespace lipbench::llm::reference
