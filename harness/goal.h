#pragma once
// Formal goals of instructions: a conjunction of atoms over the final world state (an object on a
// spot or on another object, stacking order, in a bowl, any distinct choice among spots, ordered
// placement around an area's corners, the room an object ends in), their readable rendering and
// the goal checker. Parsing the JSON form and the consistency check are in scenarios/goal_parser.h.

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "harness/world.h"
#include "util/result.h"

namespace lipbench {

/// The kinds of goal atoms.
enum class GoalKind {
  on_spot,           ///< objects[0] rests directly on spots[0] of area
  on_object,         ///< objects[0] rests directly on the block `support`
  in_bowl,           ///< objects[0] rests directly in the bowl `support`
  stack,             ///< objects bottom to top form a tower; bottom directly on a spot (spots[0]
                     ///< of area when given), each on the previous, nothing on the top
  distinct_spots,    ///< every object directly on one of `spots` of area (pairwise different)
  clockwise,         ///< objects[i] directly on spots[i]: consecutive corners clockwise
  counterclockwise,  ///< as clockwise, counterclockwise
  in_room,           ///< objects[0] rests (not on a robot) on an area of `room`
};

/// "on_spot", "stack", ... (the names used in docs, not the JSON keys).
std::string to_string(GoalKind kind);

/// One atom of a goal. Names are bound to an environment: every object exists in it and every
/// area-qualified spot exists on its area.
struct GoalAtom {
  GoalKind kind = GoalKind::on_spot;
  std::vector<std::string> objects;  ///< constrained objects; see GoalKind for their roles
  std::string area;                  ///< area of `spots` (empty when spots is empty)
  std::vector<std::string> spots;    ///< see GoalKind; for (counter)clockwise one per object,
                                     ///< resolved from the area's corner ring, spots[0] the start
  std::string support;               ///< on_object: a block; in_bowl: a bowl
  std::string room;                  ///< in_room
  std::string path;                  ///< JSON path in its file, e.g. "instructions[3].goal[1]"
};

/// A conjunction of atoms; satisfied when every atom holds.
struct Goal {
  std::vector<GoalAtom> atoms;
};

/// A spot as goal renderings and messages name it: "living room table, middle".
std::string spot_text(const std::string& area, const std::string& spot);

/// A readable rendering of one atom, e.g. "red block on living room table, middle".
std::string describe(const GoalAtom& atom);
/// The atoms' renderings joined with "; ".
std::string describe(const Goal& goal);

/// The outcome of checking a goal on a state.
struct GoalCheck {
  bool satisfied = false;
  /// One line per atom that does not hold: the atom's rendering, a colon and why, e.g.
  /// "red block on living room table, middle: it is on living room table, left side".
  std::vector<std::string> unsatisfied;
};

/// Evaluates every atom of the goal on the state. Objects missing from the state make their atoms
/// unsatisfied.
GoalCheck evaluate(const Goal& goal, const Environment& env, const WorldState& state);

}  // namespace lipbench
