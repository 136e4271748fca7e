#pragma once
// The rules of the world shared by the simulator and by planning-time searches: the preconditions
// of a skill in a state, the final effect of a completed skill, and where an arm's end effector
// goes to grasp and to place.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "harness/skill.h"
#include "harness/world.h"
#include "util/result.h"

namespace lipbench {

/// Checks the start preconditions of `skill` for `robot` in `state`: the robot kind can do it;
/// the object is reachable, clear, of an allowed colour and not held by another robot or on a
/// tray; the target is reachable and free (a spot), clear (a block) or not full (a bowl); a mobile
/// robot holds the object or can fetch it from a handover spot and has room. The error is a
/// readable reason. stay() and done() always pass. Throws std::logic_error for an unknown robot.
Status<> check_skill_preconditions(const Environment& env, const WorldState& state,
                                   const std::string& robot, const Skill& skill);

/// The state after `robot` has completed `skill`, started in `state`, with nothing else happening
/// meanwhile; requires the skill's preconditions to hold (check_skill_preconditions). A
/// pick_and_place leaves the object on the target spot of the arm's area, or on (in) the target
/// object; a transport leaves the object on the first free handover spot of the destination, in
/// the area's declaration order (as the simulator unloads), and the mobile robot at the
/// destination; stay() and done() change nothing. The error says why the skill would fail at its
/// end (no free handover spot at the destination).
Result<WorldState> apply_skill_effect(const Environment& env, const WorldState& state,
                                      const std::string& robot, const Skill& skill);

/// The first handover spot of `area` (declaration order) on which no object stands in `state`;
/// std::nullopt when all are taken or the area has none. Throws std::out_of_range for an unknown
/// area.
std::optional<std::string> free_handover_spot(const Environment& env, const WorldState& state,
                                              const std::string& area);

/// End-effector positions of a pick_and_place [m]: the object's top (grasp) and where the
/// object's top will be once placed (place). Requires the skill's preconditions to hold.
struct ArmWaypoints {
  Eigen::Vector3d grasp;
  Eigen::Vector3d place;
};
ArmWaypoints arm_waypoints(const Environment& env, const WorldState& state, const ArmSpec& arm,
                           const Skill& skill);

/// One leg of an arm's pick_and_place: a rest-to-rest straight move to `to`, then `dwell` seconds
/// in place, after which the gripper closes (grasp) or opens (release).
struct ArmLeg {
  enum class Action { none, grasp, release };
  Eigen::Vector3d to;
  double dwell = 0;  ///< [s]
  Action action = Action::none;
};

/// The end-effector route of a pick_and_place from the arm's home, shared by the simulator and
/// the minimal-step search: rise to the arm's travel height, over the object, down to grasp, up,
/// over the place point, down to release, up, back home. The travel height is the home's height
/// (raised to 0.1 m above the grasp or place point when a stack is taller), so arms with homes at
/// different heights pass over each other and collide only when they work at the same place.
std::vector<ArmLeg> arm_route(const Environment& env, const ArmSpec& arm, const ArmWaypoints& points);

}  // namespace lipbench
