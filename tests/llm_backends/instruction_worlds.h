// Worlds and a reading's text shared by the tests of the reference model's reading of
// instructions: Environment A (two arms at the living room table) and Environment C (the living
// room table and the kitchen counter), with the four blocks placed as each function says.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "llm_backends/reference/instruction.h"

namespace lipbench::llm::reference::test_worlds {

/// The living room table's area line, with its nine spots and its handover.
inline const std::string kTable =
    "- living room table (in the living room). Spots: top left corner, top right corner, bottom "
    "left corner, bottom right corner, middle, top side, bottom side, left side, right side, "
    "handover (handover).\n";

/// The kitchen counter's area line, the robots of Environment C (robot1 at the table, robot3 at
/// the counter) and the heading of the objects.
inline const std::string kKitchenAndRobots =
    "- kitchen counter (in the kitchen). Spots: top left corner, top right corner, bottom left "
    "corner, bottom right corner, middle, top side, bottom side, left side, right side, handover "
    "(handover).\nRobots:\n- robot1: robot arm at the living room table, base at (-0.35, -0.55) "
    "m, reach 1.10 m. It can grasp objects of any colour.\n- robot3: robot arm at the kitchen "
    "counter, base at (6.00, -0.55) m, reach 1.10 m. It can grasp objects of any colour.\n"
    "Objects:\n";

/// An object line: `name` on a spot of the living room table, reached by robot1 and robot2.
inline std::string on_table(const std::string& name, const std::string& spot) {
  return "- " + name + ": on living room table, " + spot +
         ". Reachable by robot1, robot2; graspable by robot1, robot2.\n";
}

/// An object line: `name` on a spot of the kitchen counter, reached by robot3.
inline std::string on_counter(const std::string& name, const std::string& spot) {
  return "- " + name + ": on kitchen counter, " + spot +
         ". Reachable by robot3; graspable by robot3.\n";
}

/// The world a text describes (a failed parse fails the test).
inline TextWorld parsed_world(const std::string& text) {
  auto parsed = parse_world_text(text);
  EXPECT_TRUE(parsed) << (parsed ? "" : parsed.error().message);
  return parsed ? *parsed : TextWorld{};
}

/// Environment A (two arms at the living room table) with the objects of the given object lines.
inline TextWorld environment_a(const std::string& objects) {
  return parsed_world(
      "Environment A.\nAreas:\n" + kTable +
      "Robots:\n- robot1: robot arm at the living room table, base at (-0.35, -0.55) m, reach "
      "1.10 m. It can grasp objects of any colour.\n- robot2: robot arm at the living room "
      "table, base at (0.35, -0.55) m, reach 1.10 m. It can grasp objects of any colour.\n"
      "Objects:\n" +
      objects);
}

/// Environment A: red on the left side, blue on the right side, yellow on the top side, green on
/// the bottom side.
inline TextWorld table_world() {
  return environment_a(on_table("red block", "left side") + on_table("blue block", "right side") +
                       on_table("yellow block", "top side") +
                       on_table("green block", "bottom side"));
}

/// Environment C: red and yellow on the living room table (left and top side), blue and green on
/// the kitchen counter (middle and bottom side).
inline TextWorld two_rooms() {
  return parsed_world("Environment C.\nAreas:\n" + kTable + kKitchenAndRobots +
                      on_table("red block", "left side") + on_table("yellow block", "top side") +
                      on_counter("blue block", "middle") +
                      on_counter("green block", "bottom side"));
}

/// A goal's placements as "object -> [area, ]target" lines, in order.
inline std::string placement_lines(const GoalSpec& goal) {
  std::string out;
  for (const auto& p : goal.placements)
    out += p.object + " -> " + (p.target.area.empty() ? "" : p.target.area + ", ") + p.target.name +
           "\n";
  return out;
}

/// A reading as "object -> [area, ]target" lines in order, then its choices as "distinct: A B
/// among S T [of AREA]" lines; "error: MESSAGE" when the instruction is not read.
inline std::string reading(const std::string& instruction, const TextWorld& world = table_world()) {
  Lexicon lexicon;
  auto goal = parse_instruction(instruction, world, lexicon);
  if (!goal) return "error: " + goal.error().message;
  std::string out = placement_lines(*goal);
  for (const auto& c : goal->choices) {
    out += "distinct:";
    for (const auto& o : c.objects) out += " " + o;
    out += " among";
    for (const auto& s : c.spots) out += " " + s;
    out += c.area.empty() ? "\n" : " of " + c.area + "\n";
  }
  return out;
}

/// The reading of an instruction in Environment C (two_rooms).
inline std::string reading_in_areas(const std::string& instruction) {
  return reading(instruction, two_rooms());
}

/// True when the instruction is not read in the world.
inline bool refused(const std::string& instruction, const TextWorld& world = table_world()) {
  return reading(instruction, world).starts_with("error:");
}

}  // namespace lipbench::llm::reference::test_worlds
