#pragma once
// Skills: the predefined skill set Π that planners choose from, as text the LLM can score.

#include <string>
#include <string_view>
#include <vector>

#include "harness/world.h"
#include "util/result.h"

namespace lipbench {

/// The four skill kinds of DESIGN.md.
enum class SkillKind { pick_and_place, transport, stay, done };

/// One skill. `object` and `target` are empty for stay() and done(); for transport the target is
/// an area name; for pick_and_place it is a spot name (in the arm's area) or an object name.
struct Skill {
  SkillKind kind = SkillKind::stay;
  std::string object;
  std::string target;

  bool operator==(const Skill&) const = default;
  auto operator<=>(const Skill&) const = default;

  static Skill stay() { return {SkillKind::stay, "", ""}; }
  static Skill done() { return {SkillKind::done, "", ""}; }
  static Skill pick_and_place(std::string object, std::string target) {
    return {SkillKind::pick_and_place, std::move(object), std::move(target)};
  }
  static Skill transport(std::string object, std::string area) {
    return {SkillKind::transport, std::move(object), std::move(area)};
  }
  /// True for stay() and done(), which move nothing.
  bool is_idle() const { return kind == SkillKind::stay || kind == SkillKind::done; }
};

/// Canonical text: "pick_and_place(red block, middle)", "transport(red block, shelf)", "stay()".
std::string to_string(const Skill& skill);

/// Parses a skill string; whitespace around names and arguments is ignored. A malformed string is
/// an error that says which forms were expected. Names are not checked against an environment.
Result<Skill> parse_skill(std::string_view text);

/// Checks that the skill names objects, spots and areas that exist in the environment (a spot
/// name may belong to any area). The error names the unknown word.
Status<> check_skill_names(const Environment& env, const Skill& skill);

/// The whole skill set Π of an environment, in a fixed order: every pick_and_place of an object
/// onto a spot that some arm reaches or onto another object (blocks onto blocks and bowls, bowls
/// onto spots only), every transport of an object to an area when the environment has mobile
/// robots, then stay() and done().
std::vector<Skill> enumerate_skill_set(const Environment& env);

}  // namespace lipbench
