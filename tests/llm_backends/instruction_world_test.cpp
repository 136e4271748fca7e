// Tests of the reference model's reading of instructions (llm_backends/reference/instruction.h) in
// a world of its own: a workshop whose areas, rooms, robots and layout are none of the shipped
// environments' (a workbench in the garage with its arms on its left side, a sorting desk in the
// office far from the origin, a rack of handover spots). The same kinds of sentences read as they
// do in Environments A, B and C, by the world's own names; a name of the shipped environments
// names nothing here and is not understood. The sentences are written for the tests.

#include <gtest/gtest.h>

#include <string>

#include "llm_backends/reference/instruction.h"
#include "tests/llm_backends/instruction_worlds.h"

namespace lipbench::llm::reference {
namespace {

const std::string kGrid =
    "Spots: top left corner, top right corner, bottom left corner, bottom right corner, middle, "
    "top side, bottom side, left side, right side, handover (handover).\n";

/// An object line on a spot of an area, reached and grasped by `arms`.
std::string object(const std::string& name, const std::string& area, const std::string& spot,
                   const std::string& arms) {
  return "- " + name + ": on " + area + ", " + spot + ". Reachable by " + arms + "; graspable by " +
         arms + ".\n";
}

/// The workshop with the given object lines: two arms stand at the workbench's left side (bases
/// at x = -0.55 m), a third serves the sorting desk, which stands off the origin.
TextWorld workshop(const std::string& objects) {
  const std::string text =
      "Environment W.\nAreas:\n- workbench (in the garage). " + kGrid +
      "- sorting desk (in the office). " + kGrid +
      "- parts rack (in the garage). Spots: rack upper (handover), rack lower (handover).\n"
      "Robots:\n- arm_a: robot arm at the workbench, base at (-0.55, -0.30) m, reach 1.10 m. It "
      "can grasp objects of any colour.\n- arm_b: robot arm at the workbench, base at (-0.55, "
      "0.30) m, reach 1.10 m. It can grasp objects of any colour.\n- arm_c: robot arm at the "
      "sorting desk, base at (4.00, 3.45) m, reach 1.10 m. It can grasp objects of any colour.\n"
      "- cart: mobile robot at the workbench, carries up to 2 objects, carrying nothing. It moves "
      "objects between areas' handover spots.\nObjects:\n" +
      objects;
  return test_worlds::parsed_world(text);
}

/// The four blocks: red and blue on the workbench's corners, yellow on the desk, green on the
/// workbench's middle.
TextWorld world() {
  return workshop(object("red block", "workbench", "top left corner", "arm_a, arm_b") +
                  object("blue block", "workbench", "bottom right corner", "arm_a, arm_b") +
                  object("yellow block", "sorting desk", "middle", "arm_c") +
                  object("green block", "workbench", "middle", "arm_a, arm_b"));
}

/// The reading of an instruction in the workshop (test_worlds::reading).
std::string reading(const std::string& instruction, const TextWorld& w = world()) {
  return test_worlds::reading(instruction, w);
}

TEST(InstructionInAnotherWorld, SpotsOfTheWorldsAreasByTheirNamesAndLastWords) {
  EXPECT_EQ(reading("Set the red block down on the top right corner of the sorting desk and the "
                    "blue block on the middle of the workbench."),
            "red block -> sorting desk, top right corner\nblue block -> workbench, middle\n");
  EXPECT_EQ(reading("Slide the blue block over to the left side of the desk."),
            "blue block -> sorting desk, left side\n");
  EXPECT_EQ(reading("On the sorting desk, place the red block on the bottom side."),
            "red block -> sorting desk, bottom side\n");
  // The corners stay of the area said after them (were of no area, as of the counter in C).
  EXPECT_EQ(reading("Place the red and blue blocks on opposite corners of the desk."),
            "red block -> sorting desk, top left corner\n"
            "blue block -> sorting desk, bottom right corner\n");
  // A corner of the workbench no block stands on.
  EXPECT_EQ(reading("Put the yellow block on any corner of the workbench."),
            "yellow block -> workbench, top right corner\n");
  EXPECT_EQ(reading("Take the yellow block off the desk and set it on the bottom side of the "
                    "workbench."),
            "yellow block -> workbench, bottom side\n");
}

TEST(InstructionInAnotherWorld, TheRobotsSideOfAnAreaFromTheArmsThatServeIt) {
  // The workbench's arms stand at its left side.
  EXPECT_EQ(reading("Move the blue block to the edge of the workbench closest to the robots."),
            "blue block -> workbench, left side\n");
  EXPECT_EQ(reading("Move the blue block to the side of the workbench away from the robots."),
            "blue block -> workbench, right side\n");
  // The desk's arm stands far from the origin: where it stands around the desk is not said.
  EXPECT_EQ(reading("Put the yellow block on the side of the desk nearest the robots."),
            "error: I do not understand 'the side nearest the robots'");
  // Without an area, the two areas' robots do not share a side.
  EXPECT_EQ(reading("Put the blue block on the robots' side."),
            "error: I do not understand 'the robots ' side'");
}

TEST(InstructionInAnotherWorld, RoomsAndTheAreaThatIsItsRoomsOnlyOne) {
  EXPECT_EQ(reading("Take the blue block to the office."), "blue block -> office\n");
  EXPECT_EQ(reading("Carry the yellow block into the garage."), "yellow block -> garage\n");
  // The sorting desk is the office's only area: bringing blocks to it brings them to the office.
  EXPECT_EQ(reading("Move all the blocks on the workbench to the sorting desk."),
            "red block -> office\nblue block -> office\ngreen block -> office\n");
  EXPECT_EQ(reading("Send every block in the garage to the office."),
            "red block -> office\nblue block -> office\ngreen block -> office\n");
}

TEST(InstructionInAnotherWorld, NamesOfOtherWorldsNameNothingHere) {
  for (const std::string instruction :
       {"Put the blue block on the left side of the table.",
        "Put the blue block on the left side of the kitchen counter.",
        "Put the blue block on the middle of the living room table.",
        "Move the blue block to the kitchen.", "Move all the blocks on the table to the desk.",
        "Put the red block on the top side of the garage table.",
        // The rack has handover spots, no corner.
        "Put the green block on the top left corner of the parts rack."}) {
    EXPECT_EQ(reading(instruction).rfind("error: I do not understand", 0), 0u) << instruction;
  }
}

}  // namespace
}  // namespace lipbench::llm::reference
