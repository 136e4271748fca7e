#include "harness/goal.h"
#include "util/strings.h"

#include <algorithm>
#include <functional>
#include <optional>
#include <set>

namespace lipbench {

std::string to_string(GoalKind kind) {
  switch (kind) {
    case GoalKind::on_spot:
      return "on_spot";
    case GoalKind::on_object:
      return "on_object";
    case GoalKind::in_bowl:
      return "in_bowl";
    case GoalKind::stack:
      return "stack";
    case GoalKind::distinct_spots:
      return "distinct_spots";
    case GoalKind::clockwise:
      return "clockwise";
    case GoalKind::counterclockwise:
      return "counterclockwise";
    case GoalKind::in_room:
      return "in_room";
  }
  return "";
}

std::string spot_text(const std::string& area, const std::string& spot) {
  return area + ", " + spot;
}

std::string describe(const GoalAtom& a) {
  switch (a.kind) {
    case GoalKind::on_spot:
      return a.objects[0] + " on " + spot_text(a.area, a.spots[0]);
    case GoalKind::on_object:
      return a.objects[0] + " on " + a.support;
    case GoalKind::in_bowl:
      return a.objects[0] + " in " + a.support;
    case GoalKind::stack:
      return "stack " + join(a.objects) + " (bottom to top)" +
             (a.spots.empty() ? "" : " on " + spot_text(a.area, a.spots[0]));
    case GoalKind::distinct_spots:
      return join(a.objects) + " on different spots among " + join(a.spots) + " of " + a.area;
    case GoalKind::clockwise:
    case GoalKind::counterclockwise: {
      std::vector<std::string> parts;
      for (std::size_t i = 0; i < a.objects.size(); ++i) {
        parts.push_back(a.objects[i] + " on " + a.spots[i]);
      }
      return join(a.objects) + " " + to_string(a.kind) + " from " + a.spots[0] + " of " + a.area +
             " (" + join(parts) + ")";
    }
    case GoalKind::in_room:
      return a.objects[0] + " in the " + a.room;
  }
  return "";
}

std::string describe(const Goal& goal) {
  std::vector<std::string> parts;
  for (const auto& a : goal.atoms) parts.push_back(describe(a));
  return join(parts, "; ");
}

namespace {

/// Why `object` is not directly at `want`, or std::nullopt when it is.
std::optional<std::string> mismatch(const Environment& env, const WorldState& state,
                                    const std::string& object, const Location& want) {
  auto it = state.objects.find(object);
  if (it == state.objects.end()) return object + " is not in the world";
  if (it->second == want) return std::nullopt;
  return object + " is " + describe_location(env, state, it->second);
}

std::optional<std::string> check_atom(const Environment& env, const WorldState& state,
                                      const GoalAtom& a) {
  switch (a.kind) {
    case GoalKind::on_spot:
      return mismatch(env, state, a.objects[0], OnSpot{a.area, a.spots[0]});
    case GoalKind::on_object:
    case GoalKind::in_bowl:
      return mismatch(env, state, a.objects[0], OnObject{a.support});
    case GoalKind::clockwise:
    case GoalKind::counterclockwise:
      for (std::size_t i = 0; i < a.objects.size(); ++i) {
        if (auto why = mismatch(env, state, a.objects[i], OnSpot{a.area, a.spots[i]})) return why;
      }
      return std::nullopt;
    case GoalKind::stack: {
      const std::string& bottom = a.objects[0];
      auto it = state.objects.find(bottom);
      if (it == state.objects.end()) return bottom + " is not in the world";
      if (!a.spots.empty()) {
        if (auto why = mismatch(env, state, bottom, OnSpot{a.area, a.spots[0]})) return why;
      } else if (!std::holds_alternative<OnSpot>(it->second)) {
        return bottom + " is " + describe_location(env, state, it->second) +
               ", not directly on a spot";
      }
      for (std::size_t i = 1; i < a.objects.size(); ++i) {
        if (auto why = mismatch(env, state, a.objects[i], OnObject{a.objects[i - 1]})) return why;
      }
      auto above = state.objects_on(a.objects.back());
      if (!above.empty()) return above.front() + " is on " + a.objects.back();
      return std::nullopt;
    }
    case GoalKind::distinct_spots: {
      std::set<std::string> used;
      for (const auto& object : a.objects) {
        auto it = state.objects.find(object);
        if (it == state.objects.end()) return object + " is not in the world";
        const auto* spot = std::get_if<OnSpot>(&it->second);
        bool in_set = spot && spot->area == a.area &&
                      std::find(a.spots.begin(), a.spots.end(), spot->spot) != a.spots.end();
        if (!in_set) return object + " is " + describe_location(env, state, it->second);
        if (!used.insert(spot->spot).second) return object + " shares " + spot->spot;
      }
      return std::nullopt;
    }
    case GoalKind::in_room: {
      const std::string& object = a.objects[0];
      auto it = state.objects.find(object);
      if (it == state.objects.end()) return object + " is not in the world";
      auto base = state.base_spot(object);
      if (!base) return object + " is " + describe_location(env, state, it->second);
      const Area* area = env.find_area(base->area);
      if (area && area->room == a.room) return std::nullopt;
      return object + " is in the " + (area ? area->room : base->area) + " (" +
             describe_location(env, state, it->second) + ")";
    }
  }
  return std::nullopt;
}

}  // namespace

GoalCheck evaluate(const Goal& goal, const Environment& env, const WorldState& state) {
  GoalCheck check;
  for (const auto& atom : goal.atoms) {
    if (auto why = check_atom(env, state, atom)) {
      check.unsatisfied.push_back(describe(atom) + ": " + *why);
    }
  }
  check.satisfied = check.unsatisfied.empty();
  return check;
}

}  // namespace lipbench
