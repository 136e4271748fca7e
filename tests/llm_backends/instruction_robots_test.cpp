// Tests of places, areas and robots said by the robots (llm_backends/reference/
// instruction_robots.cpp; docs/reference-model.md, "Sixteenth round: places and people relative
// to robots"): read from the arms' bases in the observation and the areas' grid, through the path
// of a planner run (ReferenceContext::goal_for on a full observation, whose reading sees the
// reading_world). The sentences are written for the tests.

#include <gtest/gtest.h>

#include <string>

#include "llm_backends/reference/formats.h"
#include "llm_backends/reference/instruction.h"

namespace lipbench::llm::reference {
namespace {

const std::string kGrid =
    "Spots: top left corner, top right corner, bottom left corner, bottom right corner, middle, "
    "top side, bottom side, left side, right side, handover (handover).\n";

/// An arm line as the harness writes it.
std::string arm(const std::string& name, const std::string& area, const std::string& x,
                const std::string& y) {
  return "- " + name + ": robot arm at the " + area + ", base at (" + x + ", " + y +
         ") m, reach 1.10 m. It can grasp objects of any colour.\n";
}

/// An object line on a spot of an area, reached and grasped by `arms`.
std::string object(const std::string& name, const std::string& area, const std::string& spot,
                   const std::string& arms) {
  return "- " + name + ": on " + area + ", " + spot + ". Reachable by " + arms + "; graspable by " +
         arms + ".\n";
}

/// Environment A's observation: robot1 and robot2 at the bottom of the living room table.
std::string environment_a(const std::string& objects) {
  return "Environment A.\nAreas:\n- living room table (in the living room). " + kGrid +
         "Robots:\n" + arm("robot1", "living room table", "-0.35", "-0.55") +
         arm("robot2", "living room table", "0.35", "-0.55") + "Objects:\n" + objects;
}

/// Environment B's: A's table and arms, a shelf and a mobile robot at the table.
std::string environment_b(const std::string& objects) {
  return "Environment B.\nAreas:\n- living room table (in the living room). " + kGrid +
         "- shelf (in the living room). Spots: shelf left (handover), shelf middle (handover), "
         "shelf right (handover), shelf bottom (handover).\nRobots:\n" +
         arm("robot1", "living room table", "-0.35", "-0.55") +
         arm("robot2", "living room table", "0.35", "-0.55") +
         "- mobile1: mobile robot at the living room table, carries up to 2 objects, carrying "
         "nothing. It moves objects between areas' handover spots.\nObjects:\n" +
         objects;
}

/// Environment C's: A's table and arms, a kitchen counter whose arm stands off the origin, two
/// mobile robots.
std::string environment_c(const std::string& objects) {
  return "Environment C.\nAreas:\n- living room table (in the living room). " + kGrid +
         "- kitchen counter (in the kitchen). " + kGrid + "Robots:\n" +
         arm("robot1", "living room table", "-0.35", "-0.55") +
         arm("robot2", "living room table", "0.35", "-0.55") +
         arm("robot3", "kitchen counter", "6.00", "-0.55") +
         "- mobile1: mobile robot at the living room table, carries up to 2 objects, carrying "
         "nothing. It moves objects between areas' handover spots.\n"
         "- mobile2: mobile robot at the kitchen counter, carries up to 2 objects, carrying "
         "nothing. It moves objects between areas' handover spots.\nObjects:\n" +
         objects;
}

/// A table whose two arms stand at its left and right sides (facing each other), and a third
/// arm on the bottom axis.
std::string facing_arms(const std::string& objects) {
  return "Environment F.\nAreas:\n- bench (in the lab). " + kGrid + "Robots:\n" +
         arm("left_arm", "bench", "-0.60", "0.10") + arm("right_arm", "bench", "0.60", "0.10") +
         arm("front_arm", "bench", "0.00", "-0.60") + "Objects:\n" + objects;
}

const std::string kTable = "living room table";
const std::string kBoth = "robot1, robot2";

/// The four blocks on A's table.
std::string blocks_a() {
  return object("red block", kTable, "top side", kBoth) +
         object("blue block", kTable, "middle", kBoth) +
         object("yellow block", kTable, "right side", kBoth) +
         object("green block", kTable, "left side", kBoth);
}

/// The placements of the reading of `instruction` in the observation, read as a planner run reads
/// it: the observation remembered by a ReferenceContext, then goal_for (its reading_world).
std::string reading(const std::string& instruction, const std::string& observation) {
  static const InstructionWords words;
  const ReferenceContext context(ReferenceNoise{}, words);
  const auto world = context.remembered_world(observation);
  if (!world) return "error: no world";
  const auto goal = context.goal_for(*world, instruction);
  if (!goal) return "error: " + goal.error().message;
  std::string out;
  for (const auto& p : goal->placements)
    out += p.object + " -> " + (p.target.area.empty() ? "" : p.target.area + ", ") + p.target.name +
           "\n";
  return out;
}

std::string in_a(const std::string& instruction) {
  return reading(instruction, environment_a(blocks_a()));
}

TEST(InstructionRobots, ARunsReadingSeesWhereTheArmsStand) {
  // The robots' side, read through goal_for with a full observation (was not understood in
  // runs: the reading's world had no arm bases).
  EXPECT_EQ(in_a("Move the blue block to the edge nearest the robots."),
            "blue block -> bottom side\n");
  EXPECT_EQ(in_a("Slide the red block over to the side of the table facing away from the robots."),
            "red block -> living room table, top side\n");
  // A mobile robot at the table is no arm standing at its origin (the reading saw it as one).
  EXPECT_EQ(reading("Put the blue block on the robots' side.",
                    environment_b(object("blue block", kTable, "middle", kBoth))),
            "blue block -> bottom side\n");
}

}  // namespace
}  // namespace lipbench::llm::reference
