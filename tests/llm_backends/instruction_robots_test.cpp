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

/// A bench whose arms stand at its left and right sides, facing each other across its middle,
/// and a third on the axis below its bottom side.
std::string facing_arms(const std::string& objects) {
  return "Environment F.\nAreas:\n- bench (in the lab). " + kGrid + "Robots:\n" +
         arm("unit1", "bench", "-0.60", "0.00") + arm("unit2", "bench", "0.60", "0.00") +
         arm("unit3", "bench", "0.00", "-0.60") + "Objects:\n" + objects;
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

std::string in_c(const std::string& instruction) {
  return reading(instruction,
                 environment_c(object("red block", kTable, "top side", kBoth) +
                               object("blue block", "kitchen counter", "middle", "robot3") +
                               object("yellow block", "kitchen counter", "left side", "robot3") +
                               object("green block", kTable, "middle", kBoth)));
}

std::string on_bench(const std::string& instruction) {
  const std::string all = "unit1, unit2, unit3";
  return reading(instruction, facing_arms(object("red block", "bench", "top side", all) +
                                          object("blue block", "bench", "middle", all)));
}

TEST(InstructionRobots, TheCornerOrSideNearestARobotFromItsBase) {
  // robot1 stands at the bottom left of A's table, robot2 at the bottom right.
  EXPECT_EQ(in_a("Set the blue block down on the corner closest to robot1."),
            "blue block -> living room table, bottom left corner\n");
  EXPECT_EQ(in_a("Place the green block in the corner directly in front of robot2."),
            "green block -> living room table, bottom right corner\n");
  EXPECT_EQ(in_a("Move the red block to the corner near robot2."),
            "red block -> living room table, bottom right corner\n");
  EXPECT_EQ(in_a("Push the yellow block to the side nearest to robot1."),
            "yellow block -> living room table, bottom side\n");
  // With the area said: it must be the robot's.
  EXPECT_EQ(in_a("Put the blue block on the corner of the table that is closest to robot2."),
            "blue block -> living room table, bottom right corner\n");
  // On the bench, the arms stand at its left and right sides.
  EXPECT_EQ(on_bench("Put the blue block on the side nearest unit2."),
            "blue block -> bench, right side\n");
  EXPECT_EQ(on_bench("Put the red block on the edge right in front of unit3."),
            "red block -> bench, bottom side\n");
}

TEST(InstructionRobots, ThePlaceAcrossTheTableFromARobotOrFarthestFromIt) {
  EXPECT_EQ(in_a("Take the green block to the corner across the table from robot2."),
            "green block -> living room table, top right corner\n");
  EXPECT_EQ(in_a("Put the blue block on the corner farthest from robot1."),
            "blue block -> living room table, top right corner\n");
  EXPECT_EQ(in_a("Put the yellow block on the side opposite robot1."),
            "yellow block -> living room table, top side\n");
  // Words said before the corner must fit it ("right" is no part of the corner across from
  // robot1); the one said again as an apposition is checked, not read twice.
  EXPECT_EQ(in_a("Put the blue block in the left corner, the one across the table from robot1."),
            "blue block -> living room table, top left corner\n");
  EXPECT_EQ(in_a("Put the blue block in the right corner, the one across the table from robot1."),
            "error: I do not understand 'the top right corner, the one across the table from "
            "robot1'");
  EXPECT_EQ(on_bench("Slide the blue block to the side across from unit1."),
            "blue block -> bench, right side\n");
}

TEST(InstructionRobots, APlaceByARobotThatIsNotOneSpotIsNotUnderstood) {
  // unit3 stands on the bench's axis: no corner is nearer to it than another.
  EXPECT_EQ(on_bench("Put the blue block on the corner nearest unit3."),
            "error: I do not understand 'the corner nearest unit3'");
  // robot3 stands at a counter off the origin, whose position the prompt does not give.
  EXPECT_EQ(in_c("Put the yellow block on the corner nearest robot3."),
            "error: I do not understand 'the corner nearest robot3'");
  // A mobile robot stands at no side of an area.
  EXPECT_EQ(in_c("Put the red block on the side closest to mobile1."),
            "error: I do not understand 'the side closest to mobile1'");
  // Another area than the robot's.
  EXPECT_EQ(in_c("Put the red block on the corner of the counter nearest robot1."),
            "error: I do not understand 'the corner of the counter nearest robot1'");
  // No corner or side said: which spot is not known.
  EXPECT_EQ(in_a("Put the blue block right in front of robot1."),
            "error: I do not understand 'right below robot1'");
  // A robot's side where another arm stands at it too (both arms stand at A's bottom side).
  EXPECT_EQ(in_a("Put the blue block on robot1's side."),
            "error: I do not understand 'robot1's side'");
}

TEST(InstructionRobots, TheCornerByTheRobotsWhereTheirArmsAgreeOnIt) {
  // A's two arms give two corners: the words before the corner must choose one.
  EXPECT_EQ(in_a("Put the yellow block on the corner closest to the robots."),
            "error: I do not understand 'the corner closest to the robots'");
  EXPECT_EQ(in_a("Put the yellow block on the left corner nearest the robots."),
            "yellow block -> living room table, bottom left corner\n");
  EXPECT_EQ(in_a("Move the green block to the right corner across the table from the arms."),
            "green block -> living room table, top right corner\n");
  // One arm: "the robot" is it.
  const std::string desk = "Environment S.\nAreas:\n- desk (in the study). " + kGrid + "Robots:\n" +
                           arm("solo", "desk", "0.30", "-0.60") + "Objects:\n" +
                           object("red block", "desk", "middle", "solo");
  EXPECT_EQ(reading("Put the red block on the corner nearest the robot.", desk),
            "red block -> desk, bottom right corner\n");
  EXPECT_EQ(reading("Put the red block in the corner farthest from the arm.", desk),
            "red block -> desk, top left corner\n");
  EXPECT_EQ(in_a("Put the red block on the corner nearest the robot."),
            "error: I do not understand 'the corner nearest the robot'");
}

TEST(InstructionRobots, TheSpotBetweenTwoArms) {
  // A's arms stand at the bottom, left and right of its axis: the bottom side is between them.
  EXPECT_EQ(in_a("Put the green block on the near edge, right between the two arms."),
            "green block -> living room table, bottom side\n");
  EXPECT_EQ(in_a("Set the red block down between robot1 and robot2."),
            "red block -> living room table, bottom side\n");
  // Facing each other across the bench, the middle is between them.
  EXPECT_EQ(on_bench("Place the red block midway between unit1 and unit2."),
            "red block -> bench, middle\n");
  // A kind said that is not that spot, or arms not at one side or on one line: not understood.
  EXPECT_EQ(in_a("Put the green block on the corner between the two arms."),
            "error: I do not understand 'the corner between the two'");
  EXPECT_EQ(on_bench("Put the red block between unit1 and unit3."),
            "error: I do not understand 'between unit1 and unit3'");
}

TEST(InstructionRobots, TheAreaARobotWorksAt) {
  EXPECT_EQ(in_c("Stack the red block on the blue block where robot3 works."),
            "blue block -> kitchen\nred block -> blue block\n");
  EXPECT_EQ(in_c("Take the green block over to robot3's area."), "green block -> kitchen\n");
  EXPECT_EQ(in_c("Put the green block on the middle of robot3's counter."),
            "green block -> kitchen counter, middle\n");
  EXPECT_EQ(in_c("Bring the yellow block to the table that robot1 and robot2 share and put it on "
                 "its top side."),
            "yellow block -> living room table, top side\n");
  // The possessive after a robot is named: its area.
  EXPECT_EQ(in_c("robot3 should set the red block on the bottom left corner of its counter."),
            "red block -> kitchen counter, bottom left corner\n");
  EXPECT_EQ(in_c("Put the yellow block where the kitchen robot works, on the right side of its "
                 "counter."),
            "yellow block -> kitchen counter, right side\n");
  EXPECT_EQ(in_c("robot3 should put the red block in its area."), "red block -> kitchen\n");
  EXPECT_EQ(in_c("Put the green block on the middle of the counter that robot3 works at."),
            "green block -> kitchen counter, middle\n");
  // Words before the robots that name no place are not an area ("the red block robot1 uses").
  EXPECT_EQ(in_c("Put the red block robot1 uses on the middle of the counter."),
            in_c("Put the red block on the middle of the counter."));
  // A robot of another area, a mobile robot, robots of two areas: not understood.
  EXPECT_EQ(in_c("Put the red block on the middle of robot1's counter."),
            "error: I do not understand 'robot1's counter'");
  EXPECT_EQ(in_c("Put the red block where mobile1 works."),
            "error: I do not understand 'where mobile1 works'");
  EXPECT_EQ(in_c("Put the red block on the middle of the table robot1 and robot3 share."),
            "error: I do not understand 'the table robot1 and robot3 share'");
}

TEST(InstructionRobots, ARobotAddressedIsReadAsTheOrderItIsGiven) {
  EXPECT_EQ(in_a("robot1, put the red block on the middle."),
            in_a("Put the red block on the middle."));
  EXPECT_EQ(in_a("Robot2: stack the green block on the blue block."),
            "green block -> blue block\n");
  EXPECT_EQ(in_a("Hey robot2 and robot1, move the yellow block to the top right corner."),
            "yellow block -> top right corner\n");
  EXPECT_EQ(in_a("Swap the red and green blocks, robot2."), in_a("Swap the red and green blocks."));
  // A robot's name written apart ("Robot 1", "robot-2") is the world's name.
  EXPECT_EQ(in_a("Robot 1, put the red block on the middle."),
            in_a("Put the red block on the middle."));
  EXPECT_EQ(in_a("Put the blue block on the corner nearest Robot-2."),
            "blue block -> living room table, bottom right corner\n");
  // A robot as the subject of its own verb is no address.
  EXPECT_EQ(in_a("robot1 should put the red block on the middle."),
            in_a("Put the red block on the middle."));
}

TEST(InstructionRobots, ARobotsAreaAsAWholePlaceWhereEveryArmSharesItIsNotUnderstood) {
  // In Environment A both arms stand at the living room table: "where robot2 is" or "robot2's
  // area" as a place is where every block already is (was the living room, a goal met by doing
  // nothing); the spot by the robot is not said.
  EXPECT_TRUE(in_a("Put the red block where robot2 is.").starts_with("error:"));
  EXPECT_TRUE(in_a("Move the green block over to where robot1 stands.").starts_with("error:"));
  EXPECT_TRUE(in_a("Place the blue block in robot2's area.").starts_with("error:"));
  // A spot of that area is still read, and in Environment C the area of one robot of two is.
  EXPECT_EQ(in_a("Put the red block on the top left corner of robot1's table."),
            in_a("Put the red block on the top left corner of the living room table."));
  EXPECT_EQ(in_c("Stack the red block on the blue block where robot3 works."),
            in_c("Stack the red block on the blue block on the kitchen counter."));
}

}  // namespace
}  // namespace lipbench::llm::reference
