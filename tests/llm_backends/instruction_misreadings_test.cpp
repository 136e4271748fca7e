// Tests of the reference model's reading of instructions (llm_backends/reference/instruction.h):
// sentences about stacks, levels, exceptions, pronouns, chains, conditions and choices that an
// earlier model read silently as another goal, or refused where a reading is plain. Each is now
// read right or refused with a clear error. The sentences are written for the tests; none is one
// of the scenario suites'.

#include <gtest/gtest.h>

#include <string>

#include "llm_backends/reference/instruction.h"
#include "tests/llm_backends/instruction_worlds.h"

namespace lipbench::llm::reference {
namespace {

using test_worlds::kKitchenAndRobots;
using test_worlds::kTable;
using test_worlds::on_table;
using test_worlds::reading;
using test_worlds::reading_in_areas;
using test_worlds::refused;
using test_worlds::two_rooms;

TEST(InstructionMisreadings, AnExceptionSaidAfterThePlaceOfTheClause) {
  // "stack the (other) blocks on S, apart from the yellow one": the exception after the place,
  // behind a comma (was the yellow block stacked with the others, silently).
  EXPECT_EQ(reading("Pile the blocks up on the bottom side, except for the blue one."),
            "red block -> bottom side\nyellow block -> red block\ngreen block -> yellow block\n");
  EXPECT_EQ(reading("Move all the blocks to the top right corner, other than the red and "
                    "green ones."),
            "blue block -> top right corner\nyellow block -> blue block\n");
  // "the other blocks" are also those named before.
  EXPECT_EQ(reading("Put the green block on the left side. Stack the remaining blocks on the "
                    "middle, besides the blue one."),
            "green block -> left side\nred block -> middle\nyellow block -> red block\n");
  // The excepted block placed by a relative clause after it.
  EXPECT_EQ(reading("Heap the blocks on the middle, aside from the red one, which goes on the top "
                    "side."),
            "blue block -> middle\nyellow block -> blue block\ngreen block -> yellow block\n"
            "red block -> top side\n");
}

TEST(InstructionMisreadings, AClauseAfterButThatPlacesOneOfTheBlocksOfAQuantifier) {
  // "stack the blocks on S, but put the red one on T": the red block is an exception to the
  // blocks (was the base of the others' stack, on T, silently).
  EXPECT_EQ(reading("Stack all of the blocks on the top side, but set the yellow one on the bottom "
                    "left corner."),
            "red block -> top side\nblue block -> red block\ngreen block -> blue block\n"
            "yellow block -> bottom left corner\n");
  EXPECT_EQ(reading("Pile every block on the middle, but the red block should go to the right "
                    "side."),
            "blue block -> middle\nyellow block -> blue block\ngreen block -> yellow block\n"
            "red block -> right side\n");
  EXPECT_EQ(reading("Put every block on the middle, but keep the green block where it is."),
            "red block -> middle\nblue block -> red block\nyellow block -> blue block\n");
  EXPECT_EQ(reading_in_areas("Stack the blocks on the middle of the counter, but carry the red one "
                             "to the top side of the table."),
            "blue block -> kitchen counter, middle\nyellow block -> blue block\n"
            "green block -> yellow block\nred block -> living room table, top side\n");
  // A level said after "but" is a level of the stack (was the red block left at the bottom).
  EXPECT_EQ(reading("Stack all the blocks on the left side, but place the red block on top."),
            "blue block -> left side\nyellow block -> blue block\ngreen block -> yellow block\n"
            "red block -> green block\n");
  EXPECT_EQ(reading("Heap the red, blue and yellow blocks on the middle, but the yellow block "
                    "should be at the bottom."),
            "yellow block -> middle\nred block -> yellow block\nblue block -> red block\n");
}

TEST(InstructionMisreadings, ThemInAConjunctionAfterASentenceThatSaysWhereAListIs) {
  // "move the red block and them to the kitchen": "them" is the list the scene sentence names
  // (was the red block alone, the list read as staying in its room, silently).
  EXPECT_EQ(reading_in_areas("The red and yellow blocks are on the table right now; take the "
                             "green block and them to the kitchen."),
            "green block -> kitchen\nred block -> kitchen\nyellow block -> kitchen\n");
  EXPECT_EQ(reading_in_areas("The blue and green blocks are on the counter at the moment. "
                             "Bring the yellow one and them to the living room."),
            "yellow block -> living room\nblue block -> living room\ngreen block -> living room\n");
}

TEST(InstructionMisreadings, LevelsThatAddABlockToTheStacksClause) {
  // "stack A and B on S, with B at the bottom, and C on top": A is a level too (was left out,
  // silently).
  EXPECT_EQ(reading("Stack the red and green blocks on the left side, with green at the bottom, "
                    "and the blue block on top."),
            "green block -> left side\nred block -> green block\nblue block -> red block\n");
  EXPECT_EQ(reading("Build a tower of the yellow and blue blocks on the middle, with the red "
                    "block lowest and the yellow block at the top."),
            "red block -> middle\nblue block -> red block\nyellow block -> blue block\n");
  // Two blocks the levels leave between them: which order is not said.
  EXPECT_TRUE(
      refused("Pile the yellow and blue blocks on the middle, with the red block at the "
              "bottom and the green block on top."));
}

TEST(InstructionMisreadings, ALevelOfABlockNeitherStackNorPlacementNames) {
  // "stack A on B on S, and C on T, with D on top": which of the two it tops is not said (was one
  // stack of all four on T, silently).
  EXPECT_TRUE(
      refused("Stack the red block on the blue block on the left side, and the yellow "
              "block on the right side, with the green block on top."));
  EXPECT_TRUE(
      refused("Pile the green block on the yellow block on the middle, and the red block "
              "on the top side, with the blue block at the bottom."));
  // A level of a block of the stack's clause is that stack's (as before).
  EXPECT_EQ(reading("Stack the red block on the blue block on the left side, and the yellow block "
                    "on the right side, with the blue block at the bottom."),
            "blue block -> left side\nred block -> blue block\nyellow block -> right side\n");
}

TEST(InstructionMisreadings, ALaterClauseThatPutsEachOfTheTwoOnItsCorner) {
  // "move A and B to S and then put them on the two top corners, B on the right one and A on the
  // left one": each on its corner (was A and B stacked on S and a free choice of any corners).
  EXPECT_EQ(reading("Stack the green block on the yellow block, then place them on the two left "
                    "corners, the yellow block on the top left corner and the green block on the "
                    "bottom left corner."),
            "yellow block -> top left corner\ngreen block -> bottom left corner\n");
  EXPECT_EQ(reading("Put the red and blue blocks on the left side, then move both onto the two "
                    "bottom corners, red on the left one and blue on the right one."),
            "red block -> bottom left corner\nblue block -> bottom right corner\n");
  // A corner off the side said is left to the grammar: not understood.
  EXPECT_TRUE(
      refused("Put the red and blue blocks on the left side, then move them onto the two "
              "bottom corners, the red block on the top left corner and the blue block "
              "on the bottom right corner."));
}

TEST(InstructionMisreadings, LevelsOfAStackOfASetTheQuantifiersName) {
  // "stack the other blocks on S, with green at the bottom and red on top": the set's blocks are
  // levels too (were the listed two alone, the others dropped, silently).
  EXPECT_EQ(reading("Leave the blue block where it is and stack the other blocks on the middle, "
                    "with green at the bottom and red on top."),
            "green block -> middle\nyellow block -> green block\nred block -> yellow block\n");
  EXPECT_EQ(reading("Set the yellow block on the bottom right corner. Pile the rest on the left "
                    "side, with the blue block lowest and the green block at the very top."),
            "yellow block -> bottom right corner\nblue block -> left side\n"
            "red block -> blue block\ngreen block -> red block\n");
  // Two blocks between the ends: which order is not said.
  EXPECT_TRUE(
      refused("Heap the blocks on the top side, with the yellow block at the bottom and "
              "the blue block on top."));
}

TEST(InstructionMisreadings, TheBlockThatIsThereNowPutOnTheBlockMovedThere) {
  // "move A to S, then put the block that is there now on it": what stands on S in the world goes
  // on A (was A on itself, the clause lost, silently).
  EXPECT_EQ(reading("Move the green block to the right side, then place the block that is there "
                    "now on top of it."),
            "green block -> right side\nblue block -> green block\n");
  EXPECT_EQ(reading("Put the yellow block on the left side and stack the block that is currently "
                    "there on it."),
            "yellow block -> left side\nred block -> yellow block\n");
  // Nothing there in the world, or said without "now": not understood.
  EXPECT_TRUE(
      refused("Move the blue block to the middle, then put the block that is there now on "
              "top of it."));
  EXPECT_TRUE(
      refused("Move the green block to the right side, then put the block that is there "
              "on it."));
}

TEST(InstructionMisreadings, OnThemAfterAStackIsOnItsTop) {
  // "..., then put C on top of them" after a stack of A and B: C on its top (was on its lowest
  // block, beside the one already there, silently).
  EXPECT_EQ(reading("Stack the red and green blocks on the middle, green at the bottom, then put "
                    "the blue block on top of them."),
            "green block -> middle\nred block -> green block\nblue block -> red block\n");
  EXPECT_EQ(reading("Place the yellow block on the top side and the blue block on it; afterwards "
                    "set the red block on them."),
            "yellow block -> top side\nblue block -> yellow block\nred block -> blue block\n");
}

TEST(InstructionMisreadings, APlacementWithTheBlockUnderIt) {
  // "put A on S with B under it": B on S, A on B (was not understood).
  EXPECT_EQ(reading("Set the yellow block on the bottom right corner, with the red block "
                    "directly beneath it."),
            "red block -> bottom right corner\nyellow block -> red block\n");
  EXPECT_EQ(reading_in_areas("Stand the green block on the left side of the table with the blue "
                             "block underneath it."),
            "blue block -> living room table, left side\ngreen block -> blue block\n");
}

TEST(InstructionMisreadings, AnIntroducedBlockLeftWhereItIs) {
  // "There is a block on S. Move A to T and leave it there.": whichever block "it" is, it stays;
  // the order alone (was not understood).
  EXPECT_EQ(reading("There is a block on the top side. Put the red block on the bottom left corner "
                    "and keep it there."),
            "red block -> bottom left corner\n");
  EXPECT_EQ(reading("There's a block on the left side. Carry the blue block to the middle, then "
                    "leave it where it is."),
            "blue block -> middle\n");
  // An "it" after a preposition is the introduced block, as before.
  EXPECT_EQ(reading("There is a block on the right side. Move it to the middle."),
            "blue block -> middle\n");
}

TEST(InstructionMisreadings, ABlockNotPartOfTheStackPlacedApart) {
  // "stack all the blocks on S; the green block is not part of it; it goes on T": the others on S
  // and the green block on T (was not understood).
  EXPECT_EQ(reading("Pile up every block on the bottom side. The yellow block is not part of the "
                    "pile; it goes on the top right corner."),
            "red block -> bottom side\nblue block -> red block\ngreen block -> blue block\n"
            "yellow block -> top right corner\n");
  EXPECT_EQ(reading("Stack the blocks on the middle. The red block isn't part of it; put it on the "
                    "left side."),
            "blue block -> middle\nyellow block -> blue block\ngreen block -> yellow block\n"
            "red block -> left side\n");
  // Placed on the stack's own spot: not understood, as before.
  EXPECT_TRUE(
      refused("Stack the blocks on the middle. The red block is not part of it; it goes on "
              "the middle."));
}

TEST(InstructionMisreadings, AFreeChoiceSaidBeforeThePlaces) {
  // "I don't mind which goes where; put A and B on different corners": the choice the places
  // leave open already (was not understood).
  EXPECT_EQ(reading("We don't care which one ends up where. Set the yellow and green blocks on "
                    "separate sides."),
            "distinct: yellow block green block among top side right side bottom side left side\n");
  EXPECT_EQ(reading("It does not matter which block goes where, just place the red and blue "
                    "blocks on the two top corners, one each."),
            "distinct: red block blue block among top left corner top right corner\n");
}

TEST(InstructionMisreadings, ANegatedWishTheNextClauseAnswers) {
  // "I don't want the red block on the left side; move it to the middle": the placement (was not
  // understood).
  EXPECT_EQ(reading("I don't want the green block on the bottom side any more; carry it to the top "
                    "right corner."),
            "green block -> top right corner\n");
  EXPECT_EQ(reading("We do not want the yellow block on the top side, so set it on the middle "
                    "instead."),
            "yellow block -> middle\n");
  // Alone, or answered by the same spot: not understood (the goal cannot say what must not be).
  EXPECT_TRUE(refused("I don't want the green block on the bottom side."));
  EXPECT_TRUE(
      refused("I don't want the green block on the bottom side; move it to the bottom "
              "side."));
}

TEST(InstructionMisreadings, AVerblessPlacementWithALevelOnTop) {
  // "red block in the middle, with the yellow one on top": put (was not understood).
  EXPECT_EQ(reading("Green block on the top left corner with the blue one on top."),
            "green block -> top left corner\nblue block -> green block\n");
  EXPECT_EQ(reading_in_areas("The yellow block goes on the middle of the counter, with the red "
                             "block on top; the blue block on the left side of the table."),
            "yellow block -> kitchen counter, middle\nred block -> yellow block\n"
            "blue block -> living room table, left side\n");
}

TEST(InstructionMisreadings, ASentenceOfLevelsAfterTheSentenceThatBuildsTheStack) {
  // "... in one tower on S. The blue one is at the base and the green one is on top; between
  // them, the yellow block sits on the red one.": the stack's levels (was not understood).
  EXPECT_EQ(reading("Build one pile of all the blocks on the bottom side. The red block is at the "
                    "bottom and the yellow block is on top; between them, the green block sits on "
                    "the blue block."),
            "red block -> bottom side\nblue block -> red block\ngreen block -> blue block\n"
            "yellow block -> green block\n");
  EXPECT_EQ(reading("Stack the red, blue and green blocks on the left side. The green block is at "
                    "the bottom, and the red block is on top."),
            "green block -> left side\nblue block -> green block\nred block -> blue block\n");
  // Levels that leave the order of two blocks open: not understood.
  EXPECT_TRUE(
      refused("Build one pile of all the blocks on the bottom side. The red block is at the "
              "bottom and the yellow block is on top."));
}

TEST(InstructionMisreadings, TheBlockOnTheHandoverOfAnArea) {
  // "the block waiting on the living room table's handover spot": the one object standing there
  // (was not understood).
  auto w = parse_world_text(
      "Environment C.\nAreas:\n" + kTable + kKitchenAndRobots +
      "- green block: on living room table, handover. Reachable by robot1; graspable by robot1.\n" +
      on_table("yellow block", "top side") +
      "- blue block: on kitchen counter, middle. Reachable by robot3; graspable by robot3.\n");
  ASSERT_TRUE(w) << w.error().message;
  EXPECT_EQ(reading("Take the block waiting on the handover of the living room table to the left "
                    "side of the counter.",
                    *w),
            "green block -> kitchen counter, left side\n");
  EXPECT_EQ(reading("The block at the living room table's handover point should be placed on the "
                    "middle of the table.",
                    *w),
            "green block -> living room table, middle\n");
  // Nothing on that handover: not understood.
  EXPECT_TRUE(
      refused("Move the block on the handover of the kitchen counter to the middle of the "
              "table.",
              *w));
}

TEST(InstructionMisreadings, ASummarysAreaAgainstALaterClausesArea) {
  // "gather all four blocks on the table, ..., and C and D on the two right corners of the
  // counter": the summary and the later clause disagree (was the later clause's area, silently).
  EXPECT_TRUE(
      refused("Bring all the blocks to the living room table, the yellow and blue ones "
              "stacked on the middle with blue on top, and the red and green ones on the "
              "two left corners of the kitchen counter, one each.",
              two_rooms()));
  EXPECT_TRUE(
      refused("Gather all four blocks on the kitchen counter, the red and green ones on "
              "the two top corners of the living room table, one each, and the yellow and "
              "blue ones stacked on the middle.",
              two_rooms()));
}

TEST(InstructionMisreadings, StackThemOnTopOfEachOtherAfterAMove) {
  // "put A, B and C on S and stack them on top of each other" ("on each other" once normalized):
  // a stack of them on S (was not understood).
  EXPECT_EQ(reading("Put the red block, the blue block and the yellow block on the left side and "
                    "stack them on top of each other."),
            "red block -> left side\nblue block -> red block\nyellow block -> blue block\n");
  EXPECT_EQ(reading("Move the green and yellow blocks to the bottom right corner and pile them on "
                    "each other."),
            "green block -> bottom right corner\nyellow block -> green block\n");
}

TEST(InstructionMisreadings, BlocksOnTheCornersAndAnotherOnASpot) {
  // "put A, B and C on the corners and D on S": the blocks before "corners" take the corners, one
  // each; the one after takes S (was one tower of all on S, silently).
  EXPECT_EQ(reading("Set every block but the blue one on the corners and the blue block on the "
                    "middle."),
            "blue block -> middle\ndistinct: red block yellow block green block among top left "
            "corner top right corner bottom right corner bottom left corner\n");
  EXPECT_EQ(reading("Put the red and green blocks in the corners, one block per corner, and the "
                    "yellow block on the right side."),
            "yellow block -> right side\ndistinct: red block green block among top left corner "
            "top right corner bottom right corner bottom left corner\n");
}

TEST(InstructionMisreadings, ARoundHeadedByItsStart) {
  // "Clockwise from X: A, B, C": the round from X (was not understood, or distinct corners once
  // "one block per corner" is read).
  EXPECT_EQ(reading("Counterclockwise starting at the bottom left corner: the green block, the "
                    "red block and the blue block."),
            "green block -> bottom left corner\nred block -> bottom right corner\nblue block -> "
            "top right corner\n");
  EXPECT_EQ(reading("Clockwise from the top left corner: yellow, green, red, blue, one per "
                    "corner."),
            "yellow block -> top left corner\ngreen block -> top right corner\nred block -> "
            "bottom right corner\nblue block -> bottom left corner\n");
}

TEST(InstructionMisreadings, TheOtherTwoAfterBareColours) {
  // "the other two" after blocks named by bare colours: the two not named (was not understood);
  // their colours said again in brackets are the same blocks, other colours are not understood.
  EXPECT_EQ(reading("Green on red on the middle. The other two blocks (blue, yellow) go to the "
                    "two bottom corners, one each."),
            "green block -> red block\nred block -> middle\ndistinct: blue block yellow block "
            "among bottom right corner bottom left corner\n");
  EXPECT_EQ(reading("Put blue on yellow on the right side; put the other two on the bottom "
                    "corners, one each."),
            "blue block -> yellow block\nyellow block -> right side\ndistinct: red block green "
            "block among bottom right corner bottom left corner\n");
  EXPECT_TRUE(
      refused("Red on the middle and green on the top side. The other two blocks (blue, "
              "red) go on the bottom corners, one each."));
}

TEST(InstructionMisreadings, OnEachOtherAndTwoBlocksOnTwoSpots) {
  // "put A and B on top of each other on S": a stack on S; "A and B go on S and T, A on T": A on
  // T and B on S (both were not understood); a block or spot said that is not one of the two is
  // not understood.
  EXPECT_EQ(reading("Pile the blue block and the green block on top of one another on the left "
                    "side, green at the bottom. The other two blocks should go to the top right "
                    "corner and the middle, with yellow in the middle."),
            "green block -> left side\nblue block -> green block\nyellow block -> middle\nred "
            "block -> top right corner\n");
  EXPECT_EQ(reading("Place the red and yellow blocks on each other in the bottom left corner. "
                    "The blue block and the green block go on the top side and the right side, "
                    "green on the top side."),
            "red block -> bottom left corner\nyellow block -> red block\ngreen block -> top "
            "side\nblue block -> right side\n");
  EXPECT_TRUE(
      refused("The red block and the blue block go on the top side and the left side, "
              "green on the top side."));
}

TEST(InstructionMisreadings, TowersOfACountAndAFrontedSpotOfAStack) {
  // "two towers of two": the number of stacks and each one's height, checked at the end; "on S,
  // A with B on top": the stack on S (was not understood).
  EXPECT_EQ(reading_in_areas("Two towers of two blocks. Stack red on blue on the left side of the "
                             "table and green on yellow on the right side of the counter."),
            "red block -> blue block\nblue block -> living room table, left side\ngreen block -> "
            "yellow block\nyellow block -> kitchen counter, right side\n");
  EXPECT_EQ(reading_in_areas("We need two towers of two. At the middle of the counter, red with "
                             "green on top; on the table's top side, yellow with blue on top."),
            "red block -> kitchen counter, middle\ngreen block -> red block\nyellow block -> "
            "living room table, top side\nblue block -> yellow block\n");
  EXPECT_TRUE(
      refused("Two towers of three. At the middle of the counter, the green block with "
              "the yellow block on top.",
              two_rooms()));
}

TEST(InstructionMisreadings, TheTowerAfterItsTopWasTakenAway) {
  // A tower of green, blue and yellow on the bottom right corner, red on the left side. "The
  // tower" as a target after the text moved its top: the block now on top (was on the block just
  // moved, silently).
  const std::string text =
      "Environment A.\nAreas:\n" + kTable +
      "Robots:\n- robot1: robot arm at the living room table, base at (-0.35, -0.55) m, reach "
      "1.10 m. It can grasp objects of any colour.\n- robot2: robot arm at the living room "
      "table, base at (0.35, -0.55) m, reach 1.10 m. It can grasp objects of any colour.\n"
      "Objects:\n" +
      on_table("red block", "left side") + on_table("green block", "bottom right corner") +
      "- blue block: on green block. Reachable by robot1, robot2; graspable by robot1, robot2.\n"
      "- yellow block: on blue block. Reachable by robot1, robot2; graspable by robot1, robot2.\n";
  auto tower = parse_world_text(text);
  ASSERT_TRUE(tower) << tower.error().message;
  EXPECT_EQ(reading("Move the top block of the tower to the top left corner, and put the red "
                    "block on the tower.",
                    *tower),
            "yellow block -> top left corner\nred block -> blue block\n");
  EXPECT_EQ(reading("Take the yellow block off and place it on the middle; then set the red block "
                    "onto the tower.",
                    *tower),
            "yellow block -> middle\nred block -> blue block\n");
  // With its top still there, the tower's top is the yellow block.
  EXPECT_EQ(reading("Put the red block on the tower.", *tower), "red block -> yellow block\n");
}

}  // namespace
}  // namespace lipbench::llm::reference
