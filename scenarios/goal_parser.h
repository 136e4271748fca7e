#pragma once
// The JSON form of goals (documented in docs/scenario-format.md): parsing and binding against an
// environment, writing it back, and a structural contradiction check.

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "harness/goal.h"
#include "harness/world.h"
#include "util/result.h"

namespace lipbench {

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

}  // namespace lipbench
