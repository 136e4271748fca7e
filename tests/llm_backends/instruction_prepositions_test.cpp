// Tests of the reference model's reading of instructions (llm_backends/reference/instruction.h):
// prepositions, word order and areas (docs/reference-model.md, "Sixteenth round: places and people
// relative to robots", its last part): "put X over Y", an object said before its verb, an area as
// the subject of "should have", an area's possessive without the article. Each was read silently
// as another goal (or refused where a reading is plain). The sentences are written for the tests;
// none is one of the scenario suites'.

#include <gtest/gtest.h>

#include <string>

#include "llm_backends/reference/instruction.h"
#include "tests/llm_backends/instruction_worlds.h"

namespace lipbench::llm::reference {
namespace {

using test_worlds::reading;
using test_worlds::reading_in_areas;
using test_worlds::refused;

TEST(InstructionPrepositions, PutOneBlockOverAnotherIsOnTopOfIt) {
  // "put X over Y": X on Y, with the verb just before or earlier in a list (was refused, or with
  // a spot after it the two upside down).
  EXPECT_EQ(reading("Set the blue block over the red one."), "blue block -> red block\n");
  EXPECT_EQ(reading("Put green over yellow."), "green block -> yellow block\n");
  EXPECT_EQ(reading("Move the red block to the top right corner, then place the green block "
                    "right over it."),
            "red block -> top right corner\ngreen block -> red block\n");
  EXPECT_EQ(reading("Put blue over red in the middle."),
            "blue block -> red block\nred block -> middle\n");
  EXPECT_EQ(reading("Place the red block on the left side, and green over the yellow one on the "
                    "bottom left corner."),
            "red block -> left side\ngreen block -> yellow block\nyellow block -> bottom left "
            "corner\n");
  // With a spot after it, where the world's landmark stands below that spot in the table's
  // plane ("over" may be the plane's): not understood, as with the articles.
  EXPECT_TRUE(refused("Set yellow over green one in the middle."));
  EXPECT_TRUE(refused("Set the yellow block over the green block on the middle."));
  // Not a block under it ("over to", a bowl): as before.
  EXPECT_EQ(reading("Move the red block over to the middle."), "red block -> middle\n");
}

TEST(InstructionPrepositions, AnObjectSaidBeforeItsVerb) {
  // "..., and the blue block put to the middle": the block put there (was the blocks swapped).
  EXPECT_EQ(reading("Put the red block on the top left corner, and the green block move to the "
                    "right side."),
            "red block -> top left corner\ngreen block -> right side\n");
  EXPECT_EQ(reading("Stack the yellow block on the blue block, then the red one place on the "
                    "bottom right corner."),
            "yellow block -> blue block\nred block -> bottom right corner\n");
  // Without its article: "where green block stands".
  EXPECT_EQ(reading("Move yellow block to the place where red block is now, and the red block "
                    "put to middle of table."),
            "yellow block -> left side\nred block -> living room table, middle\n");
}

TEST(InstructionPrepositions, AnAreaAsTheSubjectOfShouldHave) {
  // "..., and the living room table should have X in the middle": that area's middle (was the
  // area named before).
  EXPECT_EQ(reading_in_areas("Put the blue block on the top side of the kitchen counter, and the "
                             "living room table should have the red block in the middle."),
            "blue block -> kitchen counter, top side\nred block -> living room table, middle\n");
  EXPECT_EQ(reading_in_areas("The living room table should have the yellow block on its right "
                             "side; the kitchen counter must hold the green block at the bottom "
                             "left corner."),
            "yellow block -> living room table, right side\ngreen block -> kitchen counter, "
            "bottom left corner\n");
}

TEST(InstructionPrepositions, AnAreasPossessiveWithoutItsArticle) {
  // "counter's left side" (terse): the counter's, not the area of the clause before.
  EXPECT_EQ(reading_in_areas("red on yellow in the living room; blue -> counter's top side"),
            "red block -> yellow block\nyellow block -> living room\nblue block -> kitchen "
            "counter, top side\n");
  EXPECT_EQ(reading_in_areas("Keep the yellow block in the living room and move green to "
                             "counter's bottom right corner."),
            reading_in_areas("Keep the yellow block in the living room and move green to the "
                             "bottom right corner of the kitchen counter."));
}

TEST(InstructionPrepositions, ARoomWithoutItsArticle) {
  // "from kitchen to living room" (a non-native writer): the rooms (was not understood).
  EXPECT_EQ(reading_in_areas("Carry blue block from kitchen to living room and set it on the "
                             "bottom side of the table."),
            "blue block -> living room table, bottom side\n");
  EXPECT_EQ(reading_in_areas("Take the red block into kitchen."), "red block -> kitchen\n");
}

TEST(InstructionPrepositions, TwoBlocksEitherSideOfOnePlace) {
  // "A to the left of it and B to the right of it": both beside the same place (was not
  // understood; "it" for B is not A's spot).
  EXPECT_EQ(reading("The blue block stays on the top side. Set the red block just to the left of "
                    "it and the green one to the right of it."),
            "blue block -> top side\nred block -> top left corner\ngreen block -> top right "
            "corner\n");
  EXPECT_EQ(reading("Put the yellow block on the bottom side, the blue block to the right of it, "
                    "and the red block directly to the left of it."),
            "yellow block -> bottom side\nblue block -> bottom right corner\nred block -> bottom "
            "left corner\n");
  // Both on the same side of it: not understood.
  EXPECT_TRUE(
      refused("Put the yellow block on the middle, the blue block to the left of it and "
              "the red block to the left of it."));
}

TEST(InstructionPrepositions, AStackOnASpotWhoseNameHasTopOrBottom) {
  // "stack A on B on the top side": B the base on that spot ("on the top" there is no level;
  // was A under B, silently).
  EXPECT_EQ(reading("Stack green on yellow on the top side."),
            "yellow block -> top side\ngreen block -> yellow block\n");
  EXPECT_EQ(reading("Pile blue on red at the bottom right corner."),
            "red block -> bottom right corner\nblue block -> red block\n");
}

TEST(InstructionPrepositions, ASpotBesideSomethingAlongASide) {
  // "directly to the right of the red block along the top edge": the spot beside it, which lies
  // on that side (was not understood); a spot off that side is not understood.
  const std::string red = "Put the red block on the top left corner. ";
  EXPECT_EQ(reading(red + "Set the blue block just to the right of the red block along the top "
                          "edge."),
            "red block -> top left corner\nblue block -> top side\n");
  EXPECT_EQ(reading("Move the red block to the bottom side. Then, directly to the left of it along "
                    "the bottom edge, stack yellow on green."),
            "red block -> bottom side\ngreen block -> bottom left corner\nyellow block -> green "
            "block\n");
  EXPECT_TRUE(refused(red + "Put the green block right below the red block along the top side."));
}

TEST(InstructionPrepositions, ABlockDirectlyBeneathAnother) {
  // "green block directly beneath the yellow one, in the middle": yellow on green there (was not
  // understood with "directly" or without the article).
  EXPECT_EQ(reading("Put the blue block right under the red block, on the top side."),
            "red block -> blue block\nblue block -> top side\n");
  EXPECT_EQ(reading("On the table: yellow block on the left side, and green block just beneath "
                    "the blue one, in the middle."),
            "yellow block -> left side\nblue block -> green block\ngreen block -> middle\n");
}

TEST(InstructionPrepositions, ThemOnAnAreaThenEachOnItsSide) {
  // "set them on the counter, red on its left side and yellow on its right side": each on that
  // area's spot (was not understood).
  EXPECT_EQ(reading_in_areas("Bring the blue and green blocks to the living room and place them "
                             "on the table, green on its top side and blue on its bottom side."),
            "green block -> living room table, top side\nblue block -> living room table, bottom "
            "side\n");
  EXPECT_EQ(reading_in_areas("Take the red and yellow blocks to the kitchen, then put them on the "
                             "counter, the yellow one on its right side and red on its left side."),
            "yellow block -> kitchen counter, right side\nred block -> kitchen counter, left "
            "side\n");
}

TEST(InstructionPrepositions, OverABlockWithAPlaceAfterItIsNotUnderstood) {
  // "over Y" followed by where to go is over in the plane's sense (was X on Y and Y moved there,
  // silently); "put X over Y" alone stays X on Y.
  EXPECT_TRUE(reading("Slide the green block over the yellow block to the bottom side.")
                  .starts_with("error:"));
  EXPECT_TRUE(
      reading("Move the red block over the blue block and onto the middle.").starts_with("error:"));
  EXPECT_TRUE(reading("Carry the yellow one over the green one, a bit to the right.")
                  .starts_with("error:"));
  EXPECT_EQ(reading("Put the red block over the blue block."), "red block -> blue block\n");
}

}  // namespace
}  // namespace lipbench::llm::reference
