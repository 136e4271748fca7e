// Tests of the reference model's reading of instructions (llm_backends/reference/instruction.h):
// elliptical chains, stacks, towers and corners that an earlier model read silently as another
// goal, or refused where a reading is plain. Each is now read right or refused with a clear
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
using test_worlds::reading_in_areas;
using test_worlds::refused;

/// Environment A with the yellow block on the top left corner (red on the left side, blue on the
/// right side, green on the bottom side).
TextWorld yellow_in_a_corner() {
  return environment_a(on_table("red block", "left side") + on_table("blue block", "right side") +
                       on_table("yellow block", "top left corner") +
                       on_table("green block", "bottom side"));
}

TEST(InstructionChains, AFrontedPlaceBeforeAChainOfTwo) {
  // "On S, red on blue." as a sentence of its own: the stack's place (was red on blue, the place
  // dropped, silently).
  EXPECT_EQ(reading("On the bottom side, yellow on red."),
            "red block -> bottom side\nyellow block -> red block\n");
  EXPECT_EQ(reading("At the top right corner, the green one on top of the blue one."),
            "blue block -> top right corner\ngreen block -> blue block\n");
  // Two such sentences after a heading: each stack on its own place.
  EXPECT_EQ(reading("Two stacks: on the middle, blue on green; on the left side, red on yellow."),
            "green block -> middle\nblue block -> green block\nyellow block -> left side\n"
            "red block -> yellow block\n");
  // Two chains after one fronted place: which stands there is not said (was both chains without
  // the place, silently).
  EXPECT_TRUE(refused("On the bottom side, red on yellow and blue on green."));
  EXPECT_TRUE(
      refused("In the middle, the green block on the red block and the blue one on the "
              "yellow one."));
  // With a verb it was read, and stays so.
  EXPECT_EQ(reading("On the top side, put green on red."),
            "green block -> red block\nred block -> top side\n");
}

TEST(InstructionChains, EachEllipticalOnTopIsOnTheBlockPlacedJustBefore) {
  // "then B on top, then C on top": C on B (was every level on the first block, silently).
  EXPECT_EQ(reading("Set the yellow block on the bottom left corner, then the red one on top, then "
                    "the green one on top."),
            "yellow block -> bottom left corner\nred block -> yellow block\n"
            "green block -> red block\n");
  EXPECT_EQ(
      reading(
          "Put the blue block in the middle, then yellow on top, then red on top, then green on "
          "top."),
      "blue block -> middle\nyellow block -> blue block\nred block -> yellow block\n"
      "green block -> red block\n");
  // A bare comma joins the same way: "put A on S, B on top, then C on top" is C on B (was C on
  // A, silently).
  EXPECT_EQ(reading("Put the green block on the top side, red on top, then blue on top."),
            "green block -> top side\nred block -> green block\nblue block -> red block\n");
  EXPECT_EQ(reading("Place the yellow block on the right side, the blue one on top, the red one on "
                    "top."),
            "yellow block -> right side\nblue block -> yellow block\nred block -> blue block\n");
  // "..., and B on top, and C on T": B on A and C on T (was B on T and C on B).
  EXPECT_EQ(reading("Place the green block on the right side, and the blue one on top, and the red "
                    "block on the top side."),
            "green block -> right side\nblue block -> green block\nred block -> top side\n");
  // A block of the chain with another on it, placed again elsewhere: whether what is on it goes
  // along is not said (was it moved with it, silently).
  EXPECT_EQ(reading("Put the red block on the middle, then the blue one on top, then the green one "
                    "on top, and the blue one on the top side."),
            "error: I do not understand where the blue block goes in 'put the red block on the "
            "middle, then the blue one on top, then the green one on top, and the blue one on the "
            "top side.'");
  EXPECT_TRUE(
      refused("Put the yellow block on the left side, then the green one on top, then the "
              "red one on top, and the green one on the right side."));
  // A block placed after the chain, not one of it, is read as before.
  EXPECT_EQ(reading("Put the red block on the middle, then the blue one on top, then the green one "
                    "on top, and the yellow one on the top side."),
            "red block -> middle\nblue block -> red block\ngreen block -> blue block\n"
            "yellow block -> top side\n");
}

TEST(InstructionChains, ALevelSaidOfTheBlockAChainPutsAnotherOnIsNotUnderstood) {
  // "stack red on blue on the top": whether "the top" is a level or a place is not said (was blue
  // read as the top level, on red, silently).
  EXPECT_TRUE(refused("stack yellow on green on the top"));
  EXPECT_TRUE(refused("Stack the blue block on the red block on top."));
  EXPECT_TRUE(refused("Pile green on yellow at the top."));
  // With the side said it is a place, as before.
  EXPECT_EQ(reading("Stack yellow on green on the top side."),
            "green block -> top side\nyellow block -> green block\n");
  EXPECT_EQ(reading("Stack the blue block on the red block on the left side."),
            "red block -> left side\nblue block -> red block\n");
}

TEST(InstructionChains, ACoordinatedPlacementAfterAVerblessWithOnTop) {
  // "A in S, with B on top, and C on T" (was B on T and C on B, silently).
  EXPECT_EQ(
      reading("The red block in the middle, with the yellow one on top, and the blue block on "
              "the left side."),
      "red block -> middle\nyellow block -> red block\nblue block -> left side\n");
  EXPECT_EQ(
      reading("The green block on the top right corner, with the blue block on top, then the "
              "red block on the bottom side."),
      "green block -> top right corner\nblue block -> green block\nred block -> bottom side\n");
}

TEST(InstructionChains, AStackThatIsToMove) {
  // "the blue block on the right side with the green block on top should end up on S": where the
  // world has the blue block there, the stack moves (was the green block moved alone, silently).
  EXPECT_EQ(reading("The blue block on the right side with the green block on top should end up on "
                    "the left side."),
            "blue block -> left side\ngreen block -> blue block\n");
  EXPECT_EQ(reading("The red block on the left side with the yellow block on it must go to the top "
                    "right corner."),
            "red block -> top right corner\nyellow block -> red block\n");
  // Elsewhere, the first place is not a description: not understood.
  EXPECT_TRUE(
      refused("The red block on the middle with the green block on top should end up on the "
              "left side."));
  EXPECT_TRUE(
      refused("The yellow block in the bottom left corner with the blue block on top should "
              "go to the middle."));
  // Two places for one stack after a verb: not understood.
  EXPECT_TRUE(
      refused("Put the red block on the middle with the green block on top on the left "
              "side."));
  EXPECT_TRUE(
      refused("Place the blue block in the top left corner, with the yellow block on it, "
              "on the bottom side."));
}

TEST(InstructionChains, TheBlocksOnTheCornersWithOneOfThemNamed) {
  // "one block in each corner (side)" is every block on its own corner (side) (was the clause
  // dropped before a placement after it, silently, and not understood alone).
  EXPECT_EQ(reading("Put one block in each corner, red in the top right corner."),
            reading("Put the blocks in the corners, one block per corner, red in the top right "
                    "one."));
  EXPECT_EQ(reading("Place a block on every side."),
            reading("Put the blocks on the sides, one block per side."));
  // "put the blocks in the corners, one block per corner, red in the top left one": every block on
  // its own corner, red's the one named (was the blocks read as those standing on corners, the
  // others dropped, silently).
  EXPECT_EQ(reading("Put the blocks in the corners, one block per corner, red in the top left one.",
                    yellow_in_a_corner()),
            "red block -> top left corner\ndistinct: blue block yellow block green block among top "
            "right corner bottom right corner bottom left corner\n");
  EXPECT_EQ(reading("Place the blocks on the corners, the green one on the bottom right corner.",
                    yellow_in_a_corner()),
            "green block -> bottom right corner\ndistinct: red block blue block yellow block among "
            "top left corner top right corner bottom left corner\n");
  EXPECT_EQ(
      reading("Put the blocks in the corners, one block per corner, red in the top left one."),
      "red block -> top left corner\ndistinct: blue block yellow block green block among top "
      "right corner bottom right corner bottom left corner\n");
  // A block named again after the blocks on the sides: on that side, the others one per side
  // (was the block twice in the choice, its place dropped, silently; then not understood; now
  // read, InstructionLists.TheBlocksOnTheSidesWithSomeOfThemNamed).
  EXPECT_EQ(reading("Put the blocks on the sides, red on the left one."),
            "red block -> left side\ndistinct: blue block yellow block green block among top "
            "side right side bottom side\n");
  EXPECT_EQ(reading("Spread the yellow, green, blue and red blocks over the sides, blue on the top "
                    "one."),
            "blue block -> top side\ndistinct: yellow block green block red block among right side "
            "bottom side left side\n");
  // The blocks standing on corners, with a target of their own, are read as before.
  EXPECT_EQ(reading("Put the blocks in the corners on the middle.", yellow_in_a_corner()),
            "yellow block -> middle\n");
}

/// Environment A with a tower of green, blue and yellow (from the bottom) on the bottom right
/// corner and the red block on the top side.
TextWorld a_tower() {
  return environment_a(
      on_table("green block", "bottom right corner") +
      "- blue block: on green block. Reachable by robot1, robot2; graspable by robot1, robot2.\n"
      "- yellow block: on blue block. Reachable by robot1, robot2; graspable by robot1, robot2.\n" +
      on_table("red block", "top side"));
}

TEST(InstructionChains, ATowerThatStaysAfterItsTopWasTakenOff) {
  // "take the top one off the tower" ("off" was read as "below"), then "the tower (itself) should
  // not move / stays where it is": what is left of it stays, and "it" after it is its top now
  // (was not understood).
  EXPECT_EQ(reading("Lift the top one off the tower and set it on the middle. The tower itself "
                    "must not be moved, and the red block goes on top of it.",
                    a_tower()),
            "yellow block -> middle\nred block -> blue block\n");
  EXPECT_EQ(reading("Remove the top block from the stack and put it on the left side; the stack "
                    "remains where it is. Place the red block on it.",
                    a_tower()),
            "yellow block -> left side\nred block -> blue block\n");
  // "it" after another block was named is that block, as before.
  EXPECT_EQ(reading("The tower should not move. Put the red block on the left side and the "
                    "yellow block on it.",
                    a_tower()),
            "red block -> left side\nyellow block -> red block\n");
  // The text's own stack, or no tower in the world: not understood.
  EXPECT_TRUE(
      refused("Stack the green block on the red block. The stack must not move; put the "
              "blue block on it."));
  EXPECT_TRUE(
      refused("Take the top one off the tower and put it on the middle. The tower stays "
              "where it is, and the green block goes on it."));
}

}  // namespace
}  // namespace lipbench::llm::reference
