#pragma once
// The minimal-step search's round model: the valid skills of every robot in a state
// (Expansion) and the prediction of one sync round of a joint action (RoundModel).

#include <array>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "harness/skill.h"
#include "scenarios/min_steps_arm_path.h"
#include "scenarios/min_steps_state.h"

namespace lipbench::min_steps_detail {

struct Move {
  int robot = 0;
  Skill skill;
  int object = 0;
  bool transport = false;
  int origin = 0;            ///< location code at the round's start
  int dest = 0;              ///< arm: the object's location code after the skill
  int dest_area = 0;         ///< transport: destination area
  int origin_handover = -1;  ///< spot code when the object starts on a handover spot
  int target_handover = -1;  ///< arm: spot code when the target is a handover spot
  double t_pick = 0;         ///< arm: grasp done; transport: load done (0 from the tray)
  double t_place = 0;        ///< arm: release done; transport: unload done
  int path = -1;             ///< arm: index into the expansion's paths
};

/// The valid skills of every robot in one state.
struct Expansion {
  std::vector<Move> moves;
  std::vector<std::vector<int>> choices;  ///< per robot: move indices (stay is implicit)
  std::vector<ArmPath> paths;
};

/// Why a joint action is rejected, or none.
enum class Reject { none, interference, handover, tie, collision };

class RoundModel {
 public:
  explicit RoundModel(const Model& model) : m_(model) {}

  /// Every robot's valid skills in the state (check_skill_preconditions), with their effects
  /// (apply_skill_effect) and timings.
  Expansion expand(const Code& c) const;

  /// The child state of a joint action (move indices, one per acting robot), without the
  /// collision check; Reject::none on success.
  Reject compose(const Code& c, const Expansion& e, const std::vector<int>& action,
                 Code& child) const;

  /// True when two arm skills of the action on the same area come too close.
  bool collides(const Expansion& e, const std::vector<int>& action) const;

  long collision_checks() const { return checks_; }

 private:
  bool pair_collides(const ArmPath& a, const ArmPath& b) const;

  struct KeyHash {
    std::size_t operator()(const std::array<std::int64_t, 18>& k) const {
      std::uint64_t h = 1469598103934665603ull;
      for (auto v : k) h = (h ^ static_cast<std::uint64_t>(v)) * 1099511628211ull;
      return static_cast<std::size_t>(h);
    }
  };
  const Model& m_;
  mutable std::unordered_map<std::array<std::int64_t, 18>, bool, KeyHash> cache_;
  mutable long checks_ = 0;
};

}  // namespace lipbench::min_steps_detail
