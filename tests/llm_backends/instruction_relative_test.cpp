// Tests of the reference model's reading of instructions (llm_backends/reference/instruction.h):
// objects and places said relative to the world and to each other (docs/reference-model.md,
// "Seventeenth round: objects and places relative to the world and to each other"): a stack of
// unnamed blocks with its levels in an aside and a placement after it, a spot said with a noun of
// its area or room before it, swaps of bare colours and a swap's gloss, counted exceptions, a
// place said by where another object was, and a free choice of "which of its two corners". The
// sentences are written for the tests; none is one of the scenario suites'.

#include <gtest/gtest.h>

#include <string>

#include "llm_backends/reference/instruction.h"
#include "tests/llm_backends/instruction_worlds.h"

namespace lipbench::llm::reference {
namespace {

using test_worlds::reading;
using test_worlds::reading_in_areas;
using test_worlds::refused;

TEST(InstructionRelative, UnnamedStackWithLevelsInAnAsideThenAPlacement) {
  // "a stack on S - A below, B above - and C on T": the stack of A and B on S, C on T (was one
  // chain of all three, C between them, on T).
  EXPECT_EQ(reading("We want a two-block tower on the left side - yellow below, red above - and "
                    "the blue block on the middle."),
            "yellow block -> left side\nred block -> yellow block\nblue block -> middle\n");
  EXPECT_EQ(reading("Build a pile in the top right corner, green at the bottom, blue on top, and "
                    "the red block on the bottom side, where we can reach it."),
            "green block -> top right corner\nblue block -> green block\nred block -> bottom "
            "side\n");
  EXPECT_EQ(reading("Today we need a stack on the right side (red below, yellow above) and the "
                    "green block in the middle."),
            "red block -> right side\nyellow block -> red block\ngreen block -> middle\n");
}

TEST(InstructionRelative, ASpotWithItsAreaOrRoomBeforeIt) {
  // A noun WordNet makes a kind of a room, or an area's name, before a spot: that area's spot
  // (was the spot of the object's own area, silently).
  EXPECT_EQ(reading_in_areas("Yellow to kitchenette centre."),
            "yellow block -> kitchen counter, middle\n");
  EXPECT_EQ(reading_in_areas("Put the red block on the kitchenette top left corner."),
            "red block -> kitchen counter, top left corner\n");
  EXPECT_EQ(reading_in_areas("Move the yellow block to the counter middle."),
            "yellow block -> kitchen counter, middle\n");
  EXPECT_EQ(reading_in_areas("Put the green block on the table bottom side."),
            "green block -> living room table, bottom side\n");
}

TEST(InstructionRelative, SwapsOfBareColoursAndTheirGlosses) {
  // Colours alone as the swapped blocks, and a gloss of the swap after it (were not understood).
  EXPECT_EQ(reading("Swap red and blue."), "red block -> right side\nblue block -> left side\n");
  EXPECT_EQ(reading("Yellow and green should trade places, thanks."),
            "yellow block -> bottom side\ngreen block -> top side\n");
  EXPECT_EQ(reading("Swap the red block and the yellow block - each one ends up exactly where the "
                    "other one started."),
            "red block -> top side\nyellow block -> left side\n");
  EXPECT_EQ(reading("Exchange the blue block with the green block. Both of them should end up "
                    "where the other one is now."),
            "blue block -> bottom side\ngreen block -> right side\n");
  // The gloss without a swap before it asks for nothing said: not understood, as before.
  EXPECT_TRUE(
      refused("Put the red block on the middle. Each one ends up where the other one "
              "started."));
}

TEST(InstructionRelative, CountedExceptions) {
  // "both blocks" in a world of four: which two is not said (were all four, silently).
  EXPECT_TRUE(refused("Move both blocks to the top side."));
  EXPECT_TRUE(refused("Put both of the blocks on the left side, the red one first."));
  // "all three blocks other than X": the blocks but X, where the count is theirs; another count is
  // not understood (was not understood, or the count ignored).
  EXPECT_EQ(reading_in_areas("All three blocks other than the yellow one need to end up in the "
                             "kitchen."),
            "red block -> kitchen\nblue block -> kitchen\ngreen block -> kitchen\n");
  EXPECT_EQ(reading_in_areas("Move all two blocks except the red and green ones to the kitchen."),
            "blue block -> kitchen\nyellow block -> kitchen\n");
  EXPECT_TRUE(
      refused("Move all two blocks except the blue one to the middle.", test_worlds::two_rooms()));
  EXPECT_TRUE(refused("Bring all three blocks except the red and blue ones to the kitchen.",
                      test_worlds::two_rooms()));
}

TEST(InstructionRelative, APlaceSaidByWhereAnotherObjectWas) {
  // "move A to S and put B where that block (it) was": where A was (was not understood).
  EXPECT_EQ(reading("Move the red block to the middle and put the green block where it was."),
            "red block -> middle\ngreen block -> left side\n");
  EXPECT_EQ(reading("Take the block on the right side to the top left corner, then set the yellow "
                    "block where that one stood."),
            "blue block -> top left corner\nyellow block -> right side\n");
  // No other object named before: not understood.
  EXPECT_TRUE(refused("Put the green block where it was."));
  // Two other objects named before: which one is meant is not said (was the last named, even
  // one that had not moved).
  EXPECT_TRUE(
      refused("Move the red block onto the blue block and put the yellow block where that "
              "block was."));
  EXPECT_TRUE(
      refused("Stack the green block on the yellow one, then put the blue block where it "
              "stood."));
}

TEST(InstructionRelative, WhichOfItsTwoCornersIsFree) {
  // "...; which block goes on which of its two corners doesn't matter": what "the two corners"
  // leaves open already (was not understood).
  EXPECT_EQ(reading("Put red and green on the two top corners; which block sits on which of the "
                    "two corners doesn't matter."),
            "distinct: red block green block among top left corner top right corner\n");
  EXPECT_EQ(reading("The yellow block and the blue block go on the two right corners, and which "
                    "one goes on which of its corners does not matter."),
            "distinct: yellow block blue block among top right corner bottom right corner\n");
}

TEST(InstructionRelative, VerblessPlacementsToASideSaidByItsWord) {
  // "red bowl right, blue bowl left": each on that side, in a list of two or more (was not
  // understood); a side word after a verb of motion alone is not read as a side.
  EXPECT_EQ(reading("Yellow block left, green block right."),
            "yellow block -> left side\ngreen block -> right side\n");
  EXPECT_EQ(
      reading("Put the blue block in the middle, the red cube top and the green cube bottom."),
      "blue block -> middle\nred block -> top side\ngreen block -> bottom side\n");
  EXPECT_TRUE(refused("Move the yellow block left."));
}

TEST(InstructionRelative, NextBeforeANounIsNotAJoiner) {
  // "the next experiment": an adjective (was "the, then experiment"); "the next corner" keeps its
  // relative reading and "..., next the green block on it" is still a joiner.
  Lexicon lexicon;
  EXPECT_EQ(normalize_instruction("For the next experiment, put red on the middle.", lexicon),
            "for the following experiment, put red on the middle.");
  EXPECT_EQ(normalize_instruction("Our next trial needs blue on the top side.", lexicon),
            "our following trial needs blue on the top side.");
  EXPECT_EQ(reading("Put the red block on the middle, next the green block on it."),
            "red block -> middle\ngreen block -> red block\n");
}

}  // namespace
}  // namespace lipbench::llm::reference
