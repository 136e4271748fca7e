#include "llm_backends/reference/symbolic_plan.h"
#include "util/regex.h"

#include <algorithm>
#include <functional>
#include <map>
#include <regex>
#include <set>

namespace lipbench::llm::reference {

std::string PlanSkill::text() const {
  return (transport ? "transport(" : "pick_and_place(") + object + ", " + target + ")";
}

std::optional<PlanSkill> parse_plan_skill(const std::string& text) {
  static const Regex pattern(
      R"(^\s*(pick_and_place|transport)\(\s*([^,()]+?)\s*,\s*([^,()]+?)\s*\)\s*$)");
  std::smatch m;
  if (!std::regex_match(text, m, pattern)) return std::nullopt;
  return PlanSkill{m[1] == "transport", m[2], m[3]};
}

namespace {

bool has_spot(const TextArea& area, const std::string& spot) {
  return std::find(area.spots.begin(), area.spots.end(), spot) != area.spots.end();
}

bool is_handover(const TextWorld& world, const std::string& area, const std::string& spot) {
  const TextArea* a = world.area(area);
  return a && std::find(a->handovers.begin(), a->handovers.end(), spot) != a->handovers.end();
}

std::optional<std::string> free_handover(const TextWorld& world, const std::string& area) {
  const TextArea* a = world.area(area);
  if (!a) return std::nullopt;
  for (const auto& h : a->handovers) {
    if (!world.at_spot(area, h)) return h;
  }
  return std::nullopt;
}

/// The area a spot target means for an object: the given one, else the object's own area when it
/// has the spot and an arm, else the first area with an arm that has the spot.
std::string spot_area(const TextWorld& world, const std::string& object, const Target& target) {
  if (!target.area.empty()) return target.area;
  const std::string here = world.area_of(object);
  if (const TextArea* a = world.area(here);
      a && has_spot(*a, target.name) && world.area_has_arm(here)) {
    return here;
  }
  for (const auto& a : world.areas) {
    if (has_spot(a, target.name) && world.area_has_arm(a.name)) return a.name;
  }
  return here;
}

/// The area to which an object must travel to satisfy a target.
std::string destination_area(const TextWorld& world, const std::string& object,
                             const Target& target) {
  switch (target.kind) {
    case Target::Kind::spot:
      return spot_area(world, object, target);
    case Target::Kind::object:
      return world.area_of(target.name);
    case Target::Kind::room: {
      const std::string here = world.area_of(object);
      std::string fallback;
      for (const auto& a : world.areas) {
        if (a.room != target.name) continue;
        if (a.name == here) return here;
        if (fallback.empty() || (world.area_has_arm(a.name) && !world.area_has_arm(fallback))) {
          fallback = a.name;
        }
      }
      return fallback;
    }
  }
  return "";
}

}  // namespace

bool placement_holds(const TextWorld& world, const Placement& p) {
  const TextObject* o = world.object(p.object);
  if (!o) return false;
  switch (p.target.kind) {
    case Target::Kind::spot:
      return o->location.kind == TextLocation::Kind::spot && o->location.name == p.target.name &&
             o->location.area == spot_area(world, p.object, p.target);
    case Target::Kind::object:
      return o->location.kind == TextLocation::Kind::object && o->location.name == p.target.name;
    case Target::Kind::room: {
      if (o->location.kind == TextLocation::Kind::robot) return false;
      const TextArea* a = world.area(world.area_of(p.object));
      return a && a->room == p.target.name;
    }
  }
  return false;
}

bool apply_skill(TextWorld& world, const PlanSkill& skill) {
  TextObject* o = world.object(skill.object);
  if (!o) return false;
  if (skill.transport) {
    if (!world.area(skill.target)) return false;
    auto h = free_handover(world, skill.target);
    if (!h) return false;
    o->location = {TextLocation::Kind::spot, skill.target, *h};
    return true;
  }
  if (world.object(skill.target)) {
    o->location = {TextLocation::Kind::object, "", skill.target};
    return true;
  }
  const std::string area = world.area_of(skill.object);
  const TextArea* a = world.area(area);
  if (!a || !has_spot(*a, skill.target)) return false;
  o->location = {TextLocation::Kind::spot, area, skill.target};
  return true;
}

namespace {

/// True when the placements give the object a target.
bool placed_somewhere(const std::vector<Placement>& placements, const std::string& object) {
  return std::any_of(placements.begin(), placements.end(),
                     [&](const Placement& p) { return p.object == object; });
}

}  // namespace

std::vector<Placement> resolve_goal(const TextWorld& world, const GoalSpec& goal) {
  std::vector<Placement> placements = goal.placements;
  std::set<std::string> taken;
  for (const auto& p : placements) {
    if (p.target.kind == Target::Kind::spot) taken.insert(p.target.name);
  }
  for (const auto& choice : goal.choices) {
    std::vector<std::string> unplaced;
    for (const auto& object : choice.objects) {
      const TextObject* o = world.object(object);
      bool kept = false;
      if (o && o->location.kind == TextLocation::Kind::spot &&
          std::find(choice.spots.begin(), choice.spots.end(), o->location.name) !=
              choice.spots.end() &&
          !taken.count(o->location.name) &&
          (choice.area.empty() || o->location.area == choice.area)) {
        taken.insert(o->location.name);
        placements.push_back({object, {Target::Kind::spot, o->location.area, o->location.name}});
        kept = true;
      }
      if (!kept) unplaced.push_back(object);
    }
    for (const auto& object : unplaced) {
      // A free spot first; else one an object the goal does not name stands on (the plan moves
      // it aside), so that every object of the choice gets a spot (was left where it was).
      for (int pass = 0; pass < 2 && !placed_somewhere(placements, object); ++pass)
        for (const auto& spot : choice.spots) {
          if (taken.count(spot)) continue;
          Target t{Target::Kind::spot, choice.area, spot};
          auto occupant = world.at_spot(spot_area(world, object, t), spot);
          // The occupant leaves when the goal moves it, or when it belongs to a choice that does
          // not allow this spot.
          bool occupant_leaves =
              occupant &&
              (std::any_of(placements.begin(), placements.end(),
                           [&](const Placement& p) { return p.object == *occupant; }) ||
               std::any_of(goal.choices.begin(), goal.choices.end(), [&](const DistinctChoice& c) {
                 return std::find(c.objects.begin(), c.objects.end(), *occupant) !=
                            c.objects.end() &&
                        std::find(c.spots.begin(), c.spots.end(), spot) == c.spots.end();
               }));
          const bool bystander =
              occupant && pass == 1 &&
              std::none_of(goal.choices.begin(), goal.choices.end(), [&](const DistinctChoice& c) {
                return std::find(c.objects.begin(), c.objects.end(), *occupant) != c.objects.end();
              });
          if (occupant && !occupant_leaves && !bystander) continue;
          taken.insert(spot);
          placements.push_back({object, t});
          break;
        }
    }
  }
  return placements;
}

std::optional<std::vector<PlanSkill>> derive_skill_list(const TextWorld& initial,
                                                        const std::vector<Placement>& placements) {
  TextWorld world = initial;
  std::vector<PlanSkill> out;
  std::map<std::string, Target> target_of;
  std::set<std::string> goal_spots;
  for (const auto& p : placements) {
    target_of[p.object] = p.target;
    if (p.target.kind == Target::Kind::spot) goal_spots.insert(p.target.name);
  }
  const bool have_mobile = std::any_of(world.robots.begin(), world.robots.end(),
                                       [](const TextRobot& r) { return !r.arm; });
  bool ok = true;
  auto emit = [&](PlanSkill skill) {
    if (!apply_skill(world, skill)) {
      ok = false;
      return;
    }
    out.push_back(std::move(skill));
  };
  auto holds = [&](const std::string& object) {
    auto it = target_of.find(object);
    return it == target_of.end() || placement_holds(world, {object, it->second});
  };

  std::function<void(const std::string&, int)> achieve;
  std::function<void(const std::string&, int)> relocate;
  std::function<void(const std::string&, int, const std::string&)> clear_top;

  // Moves `object` to a free, non-goal, non-handover spot of its area.
  relocate = [&](const std::string& object, int depth) {
    if (!ok || depth > 24) {
      ok = false;
      return;
    }
    clear_top(object, depth + 1, "");
    const std::string area = world.area_of(object);
    const TextArea* a = world.area(area);
    if (!a || !world.area_has_arm(area)) {
      ok = false;
      return;
    }
    for (int pass = 0; pass < 2; ++pass) {
      for (const auto& spot : a->spots) {
        if (is_handover(world, area, spot) || world.at_spot(area, spot)) continue;
        if (pass == 0 && goal_spots.count(spot)) continue;
        emit({false, object, spot});
        return;
      }
    }
    ok = false;
  };

  // Removes whatever rests on `object` (other than `keep`).
  clear_top = [&](const std::string& object, int depth, const std::string& keep) {
    for (const auto& above : world.on_top_of(object)) {
      if (!ok) return;
      if (above == keep) continue;
      auto it = target_of.find(above);
      if (it != target_of.end() &&
          !(it->second.kind == Target::Kind::object && it->second.name == object)) {
        achieve(above, depth + 1);
      }
      const TextObject* still = world.object(above);
      if (still && still->location.kind == TextLocation::Kind::object &&
          still->location.name == object) {
        relocate(above, depth + 1);
      }
    }
  };

  // Brings `object` to area `dest` by a mobile robot when it is elsewhere (or on a robot): to a
  // handover spot of its area first, then transported; clears the handover spots on the way.
  std::function<void(const std::string&, const std::string&, int)> carry =
      [&](const std::string& object, const std::string& dest, int depth) {
        const std::string source = world.area_of(object);
        const TextObject* o = world.object(object);
        if (!o || (source == dest && o->location.kind != TextLocation::Kind::robot)) return;
        if (!have_mobile) {
          ok = false;
          return;
        }
        bool loadable = o->location.kind == TextLocation::Kind::robot ||
                        (o->location.kind == TextLocation::Kind::spot &&
                         is_handover(world, o->location.area, o->location.name));
        if (!loadable) {
          auto h = free_handover(world, source);
          if (!h) {
            const TextArea* a = world.area(source);
            if (a && !a->handovers.empty()) {
              if (auto occupant = world.at_spot(source, a->handovers.front()))
                relocate(*occupant, depth + 1);
            }
            h = free_handover(world, source);
          }
          if (!h || !ok) {
            ok = false;
            return;
          }
          emit({false, object, *h});
        }
        if (!free_handover(world, dest)) {
          const TextArea* a = world.area(dest);
          if (a && !a->handovers.empty()) {
            if (auto occupant = world.at_spot(dest, a->handovers.front()))
              relocate(*occupant, depth + 1);
          }
        }
        emit({true, object, dest});
      };

  std::set<std::string> in_progress;
  achieve = [&](const std::string& object, int depth) {
    if (!ok || holds(object)) return;
    if (in_progress.count(object)) {
      relocate(object, depth + 1);  // a cycle of wanted places: park this one first
      return;
    }
    in_progress.insert(object);
    struct Done {
      std::set<std::string>& set;
      std::string name;
      ~Done() { set.erase(name); }
    } done{in_progress, object};
    if (depth > 24) {
      ok = false;
      return;
    }
    const Target target = target_of.at(object);
    if (target.kind == Target::Kind::object) {
      if (target_of.count(target.name)) achieve(target.name, depth + 1);
      const TextObject* support = world.object(target.name);
      bool bowl = support && support->name.size() > 4 && support->name.ends_with("bowl");
      if (!bowl) clear_top(target.name, depth + 1, "");
    }
    clear_top(object, depth + 1, "");
    if (!ok || holds(object)) return;

    // A support in an area no arm works at (a bowl on the shelf) comes first to an area with an
    // arm: the object's own, else the first; nothing can be put on it where it is.
    if (target.kind == Target::Kind::object && !target_of.count(target.name) && have_mobile) {
      const std::string support_area = world.area_of(target.name);
      if (!support_area.empty() && !world.area_has_arm(support_area)) {
        std::string to = world.area_has_arm(world.area_of(object)) ? world.area_of(object) : "";
        for (const auto& a : world.areas) {
          if (to.empty() && world.area_has_arm(a.name)) to = a.name;
        }
        if (!to.empty()) carry(target.name, to, depth + 1);
        if (!ok) return;
      }
    }
    // A support without a place of its own that stands empty on a handover spot (a bowl a mobile
    // robot brought) moves off it before anything goes on it: once filled it can no longer be
    // moved, and later transports need the spot.
    if (target.kind == Target::Kind::object && !target_of.count(target.name)) {
      const TextObject* support = world.object(target.name);
      if (support && support->location.kind == TextLocation::Kind::spot &&
          is_handover(world, support->location.area, support->location.name) &&
          world.on_top_of(target.name).empty() && world.area_has_arm(support->location.area))
        relocate(target.name, depth + 1);
      if (!ok) return;
    }
    std::string dest = destination_area(world, object, target);
    if (dest.empty()) {
      ok = false;
      return;
    }
    carry(object, dest, depth);
    if (!ok || holds(object)) return;
    if (target.kind == Target::Kind::spot) {
      const std::string area = spot_area(world, object, target);
      if (auto occupant = world.at_spot(area, target.name); occupant && *occupant != object) {
        // An occupant whose wanted place rests on an object being placed now ("stack the red
        // block, which stands in the middle, on the blue block in the middle") is parked, not
        // placed: placing it would put it on a support that still has to move.
        bool rests_on_pending = false;
        std::string below = *occupant;
        for (std::size_t steps = 0; steps <= target_of.size() && !rests_on_pending; ++steps) {
          auto it = target_of.find(below);
          if (it == target_of.end() || it->second.kind != Target::Kind::object) break;
          below = it->second.name;
          rests_on_pending = below == object || in_progress.count(below) > 0;
        }
        if (target_of.count(*occupant) && !rests_on_pending) achieve(*occupant, depth + 1);
        if (auto still = world.at_spot(area, target.name); still && *still != object)
          relocate(*still, depth + 1);
      }
    }
    if (!ok) return;
    emit({false, object, target.name});
  };

  for (int pass = 0; pass < 4 && ok; ++pass) {
    bool all = true;
    for (const auto& p : placements) {
      achieve(p.object, 0);
      if (!ok) break;
    }
    for (const auto& p : placements) all = all && holds(p.object);
    if (all) break;
  }
  for (const auto& p : placements) {
    if (!holds(p.object)) ok = false;
  }
  if (!ok) return std::nullopt;
  return out;
}

std::vector<std::pair<std::size_t, std::size_t>> derive_dependencies(
    const TextWorld& initial, const std::vector<PlanSkill>& skills) {
  TextWorld world = initial;
  std::map<std::string, std::size_t> last_move, last_clear, last_fill;
  std::map<std::pair<std::string, std::string>, std::size_t> last_vacate;
  std::set<std::pair<std::size_t, std::size_t>> edges;
  auto depend = [&](std::size_t j, const auto& map, const auto& key) {
    auto it = map.find(key);
    if (it != map.end() && it->second != j) edges.insert({it->second, j});
  };
  for (std::size_t j = 0; j < skills.size(); ++j) {
    const PlanSkill& s = skills[j];
    const TextObject* o = world.object(s.object);
    if (!o) continue;
    depend(j, last_move, s.object);
    depend(j, last_clear, s.object);
    if (s.transport) {
      if (auto h = free_handover(world, s.target)) depend(j, last_vacate, std::pair{s.target, *h});
    } else if (world.object(s.target)) {
      depend(j, last_move, s.target);
      depend(j, last_clear, s.target);
      depend(j, last_fill, s.target);  // two arms reaching into one bowl at once would collide
      if (s.target.ends_with("bowl")) last_fill[s.target] = j;
    } else {
      depend(j, last_vacate, std::pair{world.area_of(s.object), s.target});
    }
    const TextLocation origin = o->location;
    if (!apply_skill(world, s)) continue;
    if (origin.kind == TextLocation::Kind::spot) last_vacate[{origin.area, origin.name}] = j;
    if (origin.kind == TextLocation::Kind::object) last_clear[origin.name] = j;
    last_move[s.object] = j;
  }
  return {edges.begin(), edges.end()};
}

}  // namespace lipbench::llm::reference
