#pragma once
// The minimal-step search's goal compiled onto state codes, and its admissible lower bound
// (docs/minimal-steps.md, "Heuristic").

#include <array>
#include <bitset>
#include <cstdint>
#include <vector>

#include "harness/goal.h"
#include "scenarios/min_steps_state.h"

namespace lipbench::min_steps_detail {

struct CompiledAtom {
  GoalKind kind = GoalKind::on_spot;
  std::vector<int> objects;
  std::vector<int> spots;
  int support = -1;
  std::uint32_t room_areas = 0;
};

/// What the goal asks of one object, over all atoms.
struct Domain {
  bool constrained = false;
  bool has_direct = false;
  std::bitset<kOnRobot> direct;  ///< allowed direct location codes
  bool has_room = false;
  std::uint32_t room_areas = 0;  ///< allowed resting areas
  int fixed_spot = -1;
  int fixed_support = -1;
  std::uint32_t final_areas = 0;  ///< areas it may end in
  /// Rounds from each abstract position to the goal: index 2a (area a, not on a handover
  /// spot), 2a + 1 (area a, on a handover spot), 2A (on a mobile robot's tray).
  std::vector<int> dist;
  bool handover_final_in[32] = {};  ///< arriving on area a's handover spot satisfies it

  /// Whether standing directly at location `code` meets the object's direct atoms: always
  /// without one, never on a robot (`direct` holds spot and support codes only).
  bool allows_direct(int code) const {
    return !has_direct || (!is_robot(code) && direct[static_cast<std::size_t>(code)]);
  }
};

class Heuristic {
 public:
  Heuristic(const Model& model, const Goal& goal);

  const std::vector<CompiledAtom>& atoms() const { return atoms_; }

  bool satisfied(const Code& c) const;

  /// The lower bound; kInfinity when unreachable.
  int operator()(const Code& c) const { return evaluate(c, nullptr); }

  /// A lower bound on evaluate() of every state in which object i stands directly at `code`, a
  /// spot or a mobile robot's tray, whatever the other objects do: 0 when that location satisfies
  /// i's own requirement (sat), else its chain distance from there (evaluate's final_round[i] is
  /// at least that). Both depend on `code` alone: the base of an object on a spot is that spot,
  /// and on a tray it has none; abstract_position is the spot's area and kind, or the tray.
  int placement_bound(int i, int code) const;

  /// The lower bound; kInfinity when unreachable. `work` (optional) receives the sum of the
  /// objects' chain lengths, a tie-breaker for ordering children (not a bound).
  int evaluate(const Code& c, int* work) const;

 private:
  /// A lower bound on the round in which object i ends on its fixed `spot`, which another object
  /// holds now: an arm needs the spot free at the start of its round (the occupant, under
  /// `occupant_above` objects, left in an earlier round), a transport's unload only at its time
  /// (the occupant may leave in the same round), so handover spots allow one round less.
  int occupied_spot_round(const Code& c, int i, int spot, int occupant_above,
                          int object_above) const;

  /// Handover occupancy. Count "spot states" at round starts (a handover spot at the start of a
  /// round is free or holds one object). An object that leaves an area by transport stands on one
  /// of its handover spots at the start of the transport's round; if an arm must first put it
  /// there, that spot was free at the start of the placing round (an earlier round). An object
  /// that arrives and must then be moved by an arm stands on one at the start of that arm move's
  /// round. These states are pairwise distinct (two arms never place onto one spot in a round), so
  /// the uses released at or after round r need count = uses + free states, all within round
  /// starts [a, L - t] where a is r (or r - 1 when one needs a free state first) and t the least
  /// work that must follow one of them (an arm move at the destination after an outgoing
  /// transport). With H spots: L >= a - 1 + ceil(count / H) + t.
  int handover_bound(const Code& c, const std::array<bool, kSlots>& need,
                     const std::array<int, kSlots>& above) const;

  Domain& dom(int i) { return domains_[static_cast<std::size_t>(i)]; }
  const Domain& dom(int i) const { return domains_[static_cast<std::size_t>(i)]; }

  void restrict_direct(int object, const std::bitset<kOnRobot>& allowed);
  std::bitset<kOnRobot> one(int code) const;

  void compile_atom(const GoalAtom& a);

  /// Whether the object's own location satisfies what the goal asks of it.
  bool sat(const Code& c, int i) const;

  int abstract_position(const Code& c, int i) const;

  /// Rounds from each abstract position to the goal: arm moves within an area (when an arm there
  /// may grasp the object) and transports between handover spots.
  void compute_distances(int i);

  const Model& m_;
  std::vector<Domain> domains_;
  std::vector<CompiledAtom> atoms_;
  std::vector<int> clear_tops_;
  std::vector<std::uint64_t> grasp_;
  std::vector<std::uint64_t> area_arms_;  ///< per area: the arms working there
  std::uint32_t all_areas_ = 0;
};

}  // namespace lipbench::min_steps_detail
