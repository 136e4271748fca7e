// Tests of the reference model's reading of instructions (llm_backends/reference/instruction.h):
// stacks and levels said in the forms the fifteenth blind set showed misread (eighteenth round,
// read20e): a verbless placement without its article "with X stacked on it", a list of levels
// after a dash, "its side" after a colon that names the area, and a stack under a heading of
// its area and spot. The sentences are written for the tests; none is one of the scenario
// suites'.

#include <gtest/gtest.h>

#include <string>

#include "llm_backends/reference/instruction.h"
#include "tests/llm_backends/instruction_worlds.h"

namespace lipbench::llm::reference {
namespace {

using test_worlds::reading;
using test_worlds::reading_in_areas;

TEST(InstructionLevels, AVerblessPlacementWithoutItsArticleWithABlockStackedOnIt) {
  // "X block in S with Y stacked on it": X on S, Y on X (was Y on S and X on Y, silently).
  EXPECT_EQ(reading("Yellow block in the bottom right corner with the red block stacked on it, "
                    "and the green block in the top left corner."),
            "yellow block -> bottom right corner\nred block -> yellow block\n"
            "green block -> top left corner\n");
  EXPECT_EQ(reading("Green block in the middle with the blue block stacked on it."),
            "green block -> middle\nblue block -> green block\n");
  // With its article, as before.
  EXPECT_EQ(reading("The red block on the left side with the yellow block resting on top of it."),
            "red block -> left side\nyellow block -> red block\n");
}

TEST(InstructionLevels, BareColoursWithBlocksStackedOnIt) {
  // Bare colours, a verb, no article on the stacked block (each was the tower upside down).
  EXPECT_EQ(reading("Yellow in the bottom right corner with red stacked on it."),
            "yellow block -> bottom right corner\nred block -> yellow block\n");
  EXPECT_EQ(reading("Place green on the middle with blue block resting on it."),
            "green block -> middle\nblue block -> green block\n");
  // Two blocks stacked on it: each on the one before, in the order said.
  EXPECT_EQ(reading("The yellow block on the top side with the blue and green blocks stacked on "
                    "it."),
            "yellow block -> top side\nblue block -> yellow block\ngreen block -> blue block\n");
  EXPECT_EQ(reading("Put red on the left side with green and then yellow piled on top of it."),
            "red block -> left side\ngreen block -> red block\nyellow block -> green block\n");
}

TEST(InstructionLevels, ADashOpensAListOfLevels) {
  // The levels between the ends are in the order said (were in the colours' own order,
  // silently).
  EXPECT_EQ(reading("Stack the four blocks in the middle - blue at the bottom, then yellow, then "
                    "red, and green on top."),
            "blue block -> middle\nyellow block -> blue block\nred block -> yellow block\n"
            "green block -> red block\n");
  EXPECT_EQ(reading_in_areas("Stack all four blocks on the bottom side of the kitchen counter - "
                             "red at the bottom, then green, then yellow, and blue on top."),
            "red block -> kitchen counter, bottom side\ngreen block -> red block\n"
            "yellow block -> green block\nblue block -> yellow block\n");
  // A closing dash ends the list before the next clause.
  EXPECT_EQ(reading("Stack the red, blue and green blocks on the left side - red at the bottom, "
                    "then green, then blue - and put the yellow block in the middle."),
            "red block -> left side\ngreen block -> red block\nblue block -> green block\n"
            "yellow block -> middle\n");
  // A partial list after a dash names the lowest levels, the others follow (were in the order
  // the clause named the blocks, silently).
  EXPECT_EQ(reading("Stack the red, blue and green blocks on the left side - red at the bottom, "
                    "then green."),
            "red block -> left side\ngreen block -> red block\nblue block -> green block\n");
  EXPECT_EQ(reading("Pile the yellow, green and red blocks in the middle - green at the bottom, "
                    "then red - and put the blue block on the top side."),
            "green block -> middle\nred block -> green block\nyellow block -> red block\n"
            "blue block -> top side\n");
  EXPECT_EQ(reading("Pile the red, blue and yellow blocks on the top side - yellow at the bottom, "
                    "blue in the middle and red at the top."),
            "yellow block -> top side\nblue block -> yellow block\nred block -> blue block\n");
}

TEST(InstructionLevels, ItsSideAfterAColonThatNamesTheArea) {
  // "go to AREA: X on its left side": the area's side (was the spot beside an object: the
  // middle, silently, or not understood).
  EXPECT_EQ(
      reading_in_areas("Move the red block and the yellow block to the kitchen counter: "
                       "yellow on its right side and red on its left side."),
      "yellow block -> kitchen counter, right side\nred block -> kitchen counter, left side\n");
  EXPECT_EQ(reading_in_areas("The green and blue blocks go onto the living room table: blue on its "
                             "left side, green on its right side."),
            "blue block -> living room table, left side\n"
            "green block -> living room table, right side\n");
  // Its top and bottom sides, as before.
  EXPECT_EQ(reading_in_areas("The blue and green blocks go to the living room table: blue on its "
                             "top side and green on its bottom side."),
            "blue block -> living room table, top side\n"
            "green block -> living room table, bottom side\n");
}

TEST(InstructionLevels, AStackUnderAHeadingOfItsAreaAndSpot) {
  // "AREA, SPOT: X with Y on top": X on that spot of that area, Y on X (was not understood).
  EXPECT_EQ(reading_in_areas("Living room table, bottom left corner: yellow with blue on top."),
            "yellow block -> living room table, bottom left corner\nblue block -> yellow block\n");
  EXPECT_EQ(reading_in_areas("Kitchen counter, left side: blue with yellow on top."),
            "blue block -> kitchen counter, left side\nyellow block -> blue block\n");
  EXPECT_EQ(reading_in_areas("Living room table, middle: the green block with the red one on it."),
            "green block -> living room table, middle\nred block -> green block\n");
  EXPECT_EQ(reading_in_areas("On the kitchen counter, middle: the red block, with the green one "
                             "stacked on it. Blue block to the top side of the living room table."),
            "red block -> kitchen counter, middle\ngreen block -> red block\n"
            "blue block -> living room table, top side\n");
}

}  // namespace
}  // namespace lipbench::llm::reference
