// Tests of the reference model's reading of instructions (llm_backends/reference/instruction.h):
// words from the lexicon, the semantic layer (sequence words, exceptions, relative places,
// pronouns, bowl references) and honest failure. The sentences here are written for the tests;
// none is one of the scenario suites'.

#include "llm_backends/reference/instruction.h"

#include <gtest/gtest.h>

#include <string>

namespace lipbench::llm::reference {
namespace {

const std::string kTable =
    "- living room table (in the living room). Spots: top left corner, top right corner, bottom "
    "left corner, bottom right corner, middle, top side, bottom side, left side, right side, "
    "handover (handover).\n";

std::string object(const std::string& name, const std::string& spot) {
  return "- " + name + ": on living room table, " + spot +
         ". Reachable by robot1, robot2; graspable by robot1, robot2.\n";
}

/// Environment A with the four blocks on the sides and optionally a bowl.
TextWorld world(const std::string& extra = "") {
  const std::string text =
      "Environment A.\nAreas:\n" + kTable +
      "Robots:\n- robot1: robot arm at the living room table, base at (-0.35, -0.55) m, reach "
      "1.10 m. It can grasp objects of any colour.\n- robot2: robot arm at the living room "
      "table, base at (0.35, -0.55) m, reach 1.10 m. It can grasp objects of any colour.\n"
      "Objects:\n" +
      object("red block", "left side") + object("blue block", "right side") +
      object("yellow block", "top side") + object("green block", "bottom side") + extra;
  auto parsed = parse_world_text(text);
  EXPECT_TRUE(parsed) << (parsed ? "" : parsed.error().message);
  return *parsed;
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

}  // namespace
}  // namespace lipbench::llm::reference
