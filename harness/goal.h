#pragma once
// Formal goals of instructions: a conjunction of atoms over the final world state (an object on a
// spot or on another object, stacking order, in a bowl, any distinct choice among spots, ordered
// placement around an area's corners, the room an object ends in), their JSON form (documented in
// docs/scenario-format.md), a structural contradiction check and the goal checker.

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

/// What binding a goal needs besides the environment: each area's corners in clockwise order
/// (for clockwise and counterclockwise atoms), and where the goal came from for error messages.
struct GoalContext {
  const Environment& env;
  const std::map<std::string, std::vector<std::string>>& clockwise_rings;
  std::string source;  ///< file name, first part of error messages
  std::string path;    ///< JSON path of the goal array, e.g. "instructions[3].goal"
};

/// Parses and binds the JSON form of a goal (an array of atoms, see docs/scenario-format.md)
/// against the environment. Errors name the file and the JSON path of the field, e.g.
/// "g2.json: instructions[6].goal[1].on[0]: unknown object 'purple block'".
Result<Goal> parse_goal(const nlohmann::json& goal, const GoalContext& context);

/// The JSON form of a bound goal (area-qualified spots; clockwise atoms keep their start spot).
nlohmann::json goal_to_json(const Goal& goal);

/// Checks a bound goal for requirements that no world state can meet together: one object on two
/// places, two objects on one spot or one block, a support cycle, a stack top that must also
/// carry something, a block on a block that must be in a bowl, rooms that disagree with spots,
/// distinct spots that cannot all be taken. The error names `source` and the atom's path.
Status<> check_goal_consistency(const Goal& goal, const Environment& env,
                                const std::string& source);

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
