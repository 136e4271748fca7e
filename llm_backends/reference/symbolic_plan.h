#pragma once
// The reference model's own planning, on the world it read from the prompt: from a goal
// specification to a robot-agnostic skill list (what LiP-LLM's Algorithm 1 asks for), and from a
// skill list to its dependency edges (Algorithm 2).

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "llm_backends/reference/world_text.h"

namespace lipbench::llm::reference {

/// Where a goal wants an object: on a spot (area may be empty: the spot in the object's area, or
/// the only area that has it), on or in another object, or anywhere in a room.
struct Target {
  enum class Kind { spot, object, room } kind = Kind::spot;
  std::string area;
  std::string name;
  bool operator==(const Target&) const = default;
};

/// One required final placement.
struct Placement {
  std::string object;
  Target target;
  bool operator==(const Placement&) const = default;
};

/// "Each of these objects on a different one of these spots" (area may be empty).
struct DistinctChoice {
  std::vector<std::string> objects;
  std::vector<std::string> spots;
  std::string area;
};

/// What an instruction asks for, in the order it mentions things.
struct GoalSpec {
  std::vector<Placement> placements;
  std::vector<DistinctChoice> choices;
};

/// A skill as text parts: pick_and_place(object, target) or transport(object, area).
struct PlanSkill {
  bool transport = false;
  std::string object;
  std::string target;
  std::string text() const;
  bool operator==(const PlanSkill&) const = default;
};

/// Resolves distinct choices into placements: an object already on an allowed spot that no one
/// else needs keeps it, the others take free allowed spots in the listed order.
std::vector<Placement> resolve_goal(const TextWorld& world, const GoalSpec& goal);

/// A skill list that reaches every placement from the world, in the order of mention, moving
/// blockers out of the way and routing objects through handover spots and mobile robots when they
/// must change area. Each skill applied to `world` (a copy is advanced). Empty when nothing needs
/// to move; std::nullopt when the goal cannot be reached with the described robots.
std::optional<std::vector<PlanSkill>> derive_skill_list(const TextWorld& world,
                                                        const std::vector<Placement>& placements);

/// Applies one skill's final effect to the world (no precondition checks); false when the skill
/// names things the world does not have.
bool apply_skill(TextWorld& world, const PlanSkill& skill);

/// Parses "pick_and_place(a, b)" / "transport(a, b)"; nullopt for anything else.
std::optional<PlanSkill> parse_plan_skill(const std::string& text);

/// The dependency edges (0-based, from -> to) of a skill list executed from `world`: a skill
/// depends on the last earlier skill that moved its object, that moved its target object or put
/// it in place, that cleared its object or its target, that put something into the same bowl, or
/// that vacated its target spot.
std::vector<std::pair<std::size_t, std::size_t>> derive_dependencies(
    const TextWorld& world, const std::vector<PlanSkill>& skills);

/// True when the placement holds in the world.
bool placement_holds(const TextWorld& world, const Placement& placement);

}  // namespace lipbench::llm::reference
