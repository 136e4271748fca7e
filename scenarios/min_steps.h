#pragma once
// Minimal step counts l_i for SPL: an exact search over joint actions in sync mode (every robot
// does one skill or stays each round) with the robot constraint in force. Rounds are predicted by a
// logical model that uses the simulator's rules (check_skill_preconditions, apply_skill_effect,
// arm_waypoints) and closed-form trapezoid motion for the timing of handovers and for arm-arm
// proximity; every plan found is executed by the simulator (execute_plan, sync) and rejected when
// the simulator disagrees. docs/minimal-steps.md describes the model, the heuristic and the proofs.

#include <map>
#include <optional>
#include <string>

#include "harness/goal.h"
#include "harness/plan.h"
#include "harness/skill.h"
#include "harness/world.h"
#include "util/result.h"

namespace lipbench {

/// Options of compute_min_steps.
struct MinStepsOptions {
  /// Rounds beyond which the search gives up and reports the trial unsolvable.
  int max_steps = 12;
  /// true: iterative-deepening A* with an admissible lower bound; false: plain breadth-first
  /// search over every joint action (brute force, exponential; for small cases and tests).
  bool use_heuristic = true;
  /// States expanded (over all iterations) before the search gives up with an error.
  long max_expansions = 3'000'000;
  /// Wall-clock seconds of one search before it gives up with an error "search gave up after
  /// N s / M states expanded ...". Well above the slowest shipped trial; what it bounds is an
  /// absurd scenario that the static checks of the environment reader do not catch.
  double max_seconds = 300.0;
  /// Plans the simulator may reject before the search gives up with an error.
  int max_simulator_rejections = 64;
  /// IDA* only: leave out, before they are composed, the joint actions whose child is provably
  /// above the bound (docs/minimal-steps.md, "Search"). The search, its plan and its expansions
  /// are the same either way; only fewer joint actions are evaluated.
  bool prune_joint_actions = true;
};

/// The minimal step count of a trial and how it was obtained.
struct MinStepsResult {
  int steps = 0;        ///< l_i: the fewest sync rounds after which the goal holds
  Plan plan;            ///< a plan of exactly `steps` rounds that the simulator executes to success
  int lower_bound = 0;  ///< the heuristic's bound at step 0 (0 for breadth-first)
  long expanded = 0;    ///< states expanded
  long joint_actions = 0;        ///< joint actions evaluated
  int simulator_rejections = 0;  ///< plans the simulator disagreed with, rejected
  std::string method;            ///< e.g. "ida*: bound 3 from 2, 41 states expanded, ..."
};

/// Predicts one sync round with the search's model: the state after every skill of the round has
/// ended, or why the round fails (a precondition, two skills that interfere, a transport that
/// finds no free handover spot, two arms that would come within the safety distance). Robots
/// left out stay.
Result<WorldState> predict_sync_round(const Environment& env, const WorldState& state,
                                      const std::map<std::string, Skill>& skills);

/// The search's admissible lower bound on the rounds from `state` to the goal; std::nullopt when
/// the goal cannot be reached (an object no robot can move where it must go).
std::optional<int> min_steps_lower_bound(const Environment& env, const WorldState& state,
                                         const Goal& goal);

/// Computes the minimal number of sync rounds from `initial` to a state satisfying `goal` in
/// `env` (whose arms carry the constraint), with a reference plan of that length verified in the
/// simulator. An error when the goal already holds, when no plan within options.max_steps exists
/// (unsolvable), or when a search limit is hit. Throws std::invalid_argument when the environment
/// is larger than the search's state encoding (16 objects and mobile robots, 250 locations).
Result<MinStepsResult> compute_min_steps(const Environment& env, const WorldState& initial,
                                         const Goal& goal, const MinStepsOptions& options = {});

}  // namespace lipbench
