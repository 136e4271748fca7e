// Tests of the reference model's reading of clauses and verbs (llm_backends/reference/
// instruction*.cpp): a block left out of a stack with its own place after a comma, words of
// exception the lexicon took for verbs, a verbless first clause before "then" or an arrow, a
// particle before the object of a verb of placing, and a condition on a handover between robots.
// The sentences are written for the tests; none is one of the scenario suites'.

#include <gtest/gtest.h>

#include <string>

#include "llm_backends/reference/instruction.h"
#include "tests/llm_backends/instruction_worlds.h"

namespace lipbench::llm::reference {
namespace {

using test_worlds::kKitchenAndRobots;
using test_worlds::kTable;
using test_worlds::on_counter;
using test_worlds::on_table;
using test_worlds::reading;
using test_worlds::reading_in_areas;
using test_worlds::refused;

/// Environment C with its two mobile robots, and the objects of the given object lines.
TextWorld with_mobiles(const std::string& objects, const std::string& on_mobile1 = "nothing",
                       const std::string& on_mobile2 = "nothing") {
  std::string robots = kKitchenAndRobots;
  robots.replace(robots.find("Objects:\n"), 9,
                 "- mobile1: mobile robot at the living room table, carries up to 2 objects, "
                 "carrying " +
                     on_mobile1 +
                     ". It moves objects between areas' handover spots.\n- mobile2: mobile robot "
                     "at the kitchen counter, carries up to 2 objects, carrying " +
                     on_mobile2 + ". It moves objects between areas' handover spots.\nObjects:\n");
  return test_worlds::parsed_world("Environment C.\nAreas:\n" + kTable + robots + objects);
}

TEST(InstructionClauses, ABlockNotPartOfTheStackWithItsOwnPlaceAfterAComma) {
  // As after a semicolon: the others stacked, the block left out on its own place (was not
  // understood).
  EXPECT_EQ(reading("Build a tower of all the blocks on the middle. The green block is not part of "
                    "it, it goes on the left side."),
            reading("Build a tower of all the blocks on the middle. The green block is not part of "
                    "it; it goes on the left side."));
  EXPECT_EQ(reading("Build a tower of all the blocks on the middle. The green block is not part of "
                    "it, it goes on the left side."),
            "red block -> middle\nblue block -> red block\nyellow block -> blue block\n"
            "green block -> left side\n");
  EXPECT_EQ(reading("Stack every block on the top side. The red block isn't part of it, put it on "
                    "the bottom left corner instead."),
            "blue block -> top side\nyellow block -> blue block\ngreen block -> yellow block\n"
            "red block -> bottom left corner\n");
  // On the stack's own spot: still not understood.
  EXPECT_TRUE(
      refused("Build a tower of all the blocks on the middle. The green block is not part "
              "of it, it goes on the middle."));
}

TEST(InstructionClauses, WordsOfExceptionTheLexiconTookForVerbsReadAsExcept) {
  // "excluding" and "barring" were read as verbs of placing ("..., put the red and green ones, on
  // the middle": all four stacked, silently, or not understood).
  EXPECT_EQ(reading("Stack all the blocks, excluding the red and green ones, on the middle."),
            "blue block -> middle\nyellow block -> blue block\n");
  EXPECT_EQ(reading("Stack all the blocks on the top side, barring the green one."),
            "red block -> top side\nblue block -> red block\nyellow block -> blue block\n");
  // "excepting" and "omitting" were not known as exceptions (the block was stacked too).
  EXPECT_EQ(reading("Move every block excepting red to the bottom side."),
            "blue block -> bottom side\nyellow block -> blue block\ngreen block -> yellow block\n");
  EXPECT_EQ(reading("Pile up all the blocks on the left side, omitting the yellow one."),
            reading("Pile up all the blocks on the left side, except the yellow one."));
  EXPECT_EQ(reading("Excluding the blue block, move all the blocks to the right side."),
            "red block -> right side\nyellow block -> red block\ngreen block -> yellow block\n");
  // An exception of nothing the clause quantifies: not understood.
  EXPECT_TRUE(refused("Put the red block on the middle, excluding the blue block."));
}

TEST(InstructionClauses, AVerblessFirstClauseBeforeThenOrAnArrow) {
  // A bare object in the sentence's first clause, then a bare colour or a block without its
  // article on top: on the first (was not understood).
  EXPECT_EQ(reading("Red block to middle, then blue on top"),
            "red block -> middle\nblue block -> red block\n");
  EXPECT_EQ(reading("green on the top right corner -> yellow block on top"),
            "green block -> top right corner\nyellow block -> green block\n");
  EXPECT_EQ(reading("yellow -> left side -> red on top."),
            "yellow block -> left side\nred block -> yellow block\n");
  EXPECT_EQ(reading("Put blue on the bottom side, then green on top."),
            "blue block -> bottom side\ngreen block -> blue block\n");
  // A list of levels is not a first clause of placing ("green at the bottom, then blue, and
  // yellow on top" after a heading or alone): left to the grammar, as before.
  EXPECT_TRUE(refused("green at the bottom, then blue, and yellow on top"));
  EXPECT_EQ(reading("Stack a tower on the right side, blue at the bottom, green in the middle and "
                    "red on top."),
            "blue block -> right side\ngreen block -> blue block\nred block -> green block\n");
}

TEST(InstructionClauses, AParticleBeforeTheObjectOfAVerbOfPlacing) {
  // "drop off A at S", "set down A on S": as "drop A off at S" (was not understood).
  EXPECT_EQ(reading("Drop off the red block at the middle."), "red block -> middle\n");
  EXPECT_EQ(reading("Please set down the blue block on the top left corner and drop off the green "
                    "one at the right side."),
            "blue block -> top left corner\ngreen block -> right side\n");
  EXPECT_EQ(reading("Drop the yellow block off at the bottom side."),
            "yellow block -> bottom side\n");
  EXPECT_EQ(reading("Set the red block down at the top side."), "red block -> top side\n");
  EXPECT_EQ(reading_in_areas("Lay down the yellow block on the kitchen counter's middle."),
            "yellow block -> kitchen counter, middle\n");
}

TEST(InstructionClauses, AConditionOnAHandoverIsCheckedAgainstTheWorldAndTheReading) {
  // Red and yellow on the living room table, blue and green on the kitchen counter.
  const TextWorld c =
      with_mobiles(on_table("red block", "left side") + on_table("yellow block", "top side") +
                   on_counter("blue block", "middle") + on_counter("green block", "bottom side"));
  // Borne out: the block starts off the recipient's area and the reading puts it there.
  EXPECT_EQ(reading("Once mobile1 has handed the red block to robot3, put it on the middle of the "
                    "kitchen counter.",
                    c),
            "red block -> kitchen counter, middle\n");
  EXPECT_EQ(reading("After the yellow block has been passed over to robot3 in the kitchen, set it "
                    "on the kitchen counter's top side.",
                    c),
            "yellow block -> kitchen counter, top side\n");
  EXPECT_EQ(reading("When mobile2 hands the green block to robot1, robot1 should put it on the "
                    "left side of the living room table.",
                    c),
            "green block -> living room table, left side\n");
  // The reading puts the block elsewhere (was read without the condition, silently).
  EXPECT_TRUE(
      refused("Once mobile1 has handed the red block to robot3, put it on the middle of the "
              "living room table.",
              c));
  // The block already stands on the recipient's area: no handover is needed.
  EXPECT_TRUE(
      refused("Once mobile1 has handed the blue block to robot3, put it on the middle of "
              "the kitchen counter.",
              c));
  // The recipient said against the room said, or a mobile robot (where it goes is not said).
  EXPECT_TRUE(
      refused("Once mobile1 has handed the red block to robot3 in the living room, put it "
              "on the middle of the kitchen counter.",
              c));
  EXPECT_TRUE(
      refused("After robot1 has passed the yellow block to mobile1, put it on the top side "
              "of the kitchen counter.",
              c));

  // A block on a mobile robot: handed by that one, not by the other.
  const TextWorld carried =
      with_mobiles(on_table("red block", "left side") + on_counter("green block", "bottom side") +
                       "- blue block: on mobile2. No arm can reach it; a mobile robot must bring "
                       "it.\n",
                   "nothing", "blue block");
  EXPECT_EQ(reading("After mobile2 has handed the blue block over to robot3, put it on the top "
                    "side of the kitchen counter.",
                    carried),
            "blue block -> kitchen counter, top side\n");
  EXPECT_TRUE(
      refused("After mobile1 has handed the blue block over to robot3, put it on the top "
              "side of the kitchen counter.",
              carried));
}

TEST(InstructionClauses, RobotNamesWrittenApartAreJoinedByTheWorldsNames) {
  // One pattern for every robot's name (was a regex per robot per call): only the world's names.
  EXPECT_EQ(reading_in_areas("Robot number 3 should put the red block on the middle of the "
                             "kitchen counter."),
            "red block -> kitchen counter, middle\n");
  EXPECT_EQ(reading_in_areas("Robot-1, move the green block to the right side of the living room "
                             "table."),
            "green block -> living room table, right side\n");
  EXPECT_TRUE(reading_in_areas("Put the red block on robot 7's side.").starts_with("error:"));
}

}  // namespace
}  // namespace lipbench::llm::reference
