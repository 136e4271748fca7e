#include "scenarios/min_steps_round.h"

#include <algorithm>
#include <array>
#include <bitset>
#include <cmath>
#include <cstring>
#include <deque>
#include <functional>
#include <limits>
#include <set>
#include <span>
#include <stdexcept>
#include <unordered_map>
#include <unordered_set>

#include "harness/rules.h"
#include "harness/simulator.h"

namespace lipbench::min_steps_detail {

Expansion RoundModel::expand(const Code& c) const {
  Expansion e;
  const WorldState state = m_.decode(c);
  const int n = m_.objects();
  std::array<bool, kSlots> clear{};
  clear.fill(true);
  std::array<int, kSlots> inside{};
  std::uint64_t occupied = 0;
  for (int i = 0; i < n; ++i) {
    const int code = c[static_cast<std::size_t>(i)];
    if (is_object(code)) {
      clear[static_cast<std::size_t>(code - kOnObject)] = false;
      ++inside[static_cast<std::size_t>(code - kOnObject)];
    }
    if (is_spot(code)) occupied |= 1ull << code;
  }
  e.choices.resize(static_cast<std::size_t>(m_.robot_count()));
  const Environment& env = m_.env();
  for (int r = 0; r < m_.arms(); ++r) {
    const ArmSpec& arm = m_.arm(r);
    const int area = m_.arm_area(r);
    for (int o = 0; o < n; ++o) {
      const int code = c[static_cast<std::size_t>(o)];
      // Quick necessary conditions; check_skill_preconditions decides.
      if (is_robot(code) || !clear[static_cast<std::size_t>(o)] || m_.area_of(c, o) != area) {
        continue;
      }
      auto consider = [&](const std::string& target, int dest) {
        Skill skill = Skill::pick_and_place(m_.object_name(o), target);
        if (!check_skill_preconditions(env, state, arm.name, skill)) return;
        auto after = apply_skill_effect(env, state, arm.name, skill);
        if (!after) return;
        Move mv;
        mv.robot = r;
        mv.skill = skill;
        mv.object = o;
        mv.origin = code;
        mv.dest = m_.location_code(after->objects.at(m_.object_name(o)));
        if (mv.dest != dest) throw std::logic_error("apply_skill_effect disagrees with target");
        mv.dest_area = area;
        if (is_spot(code) && m_.spot(code).handover) mv.origin_handover = code;
        if (is_spot(dest) && m_.spot(dest).handover) mv.target_handover = dest;
        ArmPath path = make_arm_path(env, arm, arm_waypoints(env, state, arm, skill));
        mv.t_pick = path.grasp_done();
        mv.t_place = path.release_done();
        mv.path = static_cast<int>(e.paths.size());
        e.paths.push_back(path);
        e.choices[static_cast<std::size_t>(r)].push_back(static_cast<int>(e.moves.size()));
        e.moves.push_back(std::move(mv));
      };
      for (int s : m_.area_spots(area)) {
        if (!(occupied & (1ull << s))) consider(m_.spot(s).name, s);
      }
      if (m_.spec(o).kind == ObjectKind::bowl) continue;
      for (int t = 0; t < n; ++t) {
        if (t == o || is_robot(c[static_cast<std::size_t>(t)])) continue;
        if (m_.area_of(c, t) != area) continue;
        if (m_.spec(t).kind == ObjectKind::block && !clear[static_cast<std::size_t>(t)]) continue;
        if (m_.spec(t).kind == ObjectKind::bowl &&
            inside[static_cast<std::size_t>(t)] >= env.physics.bowl_capacity) {
          continue;
        }
        consider(m_.object_name(t), kOnObject + t);
      }
    }
  }
  for (int k = 0; k < m_.mobiles(); ++k) {
    const int r = m_.mobile_robot(k);
    const MobileSpec& mobile = env.mobiles[static_cast<std::size_t>(k)];
    const int here = c[static_cast<std::size_t>(n + k)];
    const MotionLimits limits{mobile.max_speed, mobile.max_acceleration};
    for (int o = 0; o < n; ++o) {
      const int code = c[static_cast<std::size_t>(o)];
      const bool tray = code == kOnRobot + r;
      const bool handover = is_spot(code) && m_.spot(code).handover;
      if (!tray && !(handover && clear[static_cast<std::size_t>(o)])) continue;
      for (int b = 0; b < m_.areas(); ++b) {
        Skill skill = Skill::transport(m_.object_name(o), m_.area_name(b));
        if (!check_skill_preconditions(env, state, mobile.name, skill)) continue;
        Move mv;
        mv.robot = r;
        mv.skill = skill;
        mv.object = o;
        mv.transport = true;
        mv.origin = code;
        mv.dest_area = b;
        if (handover) mv.origin_handover = code;
        auto drive = [&](int from, int to) {
          return trapezoid_duration(*env.travel_distance(m_.area_name(from), m_.area_name(to)),
                                    limits);
        };
        if (tray) {
          mv.t_pick = 0;
          mv.t_place = drive(here, b) + env.physics.load_time;
        } else {
          const int source = m_.spot(code).area;
          mv.t_pick = drive(here, source) + env.physics.load_time;
          mv.t_place = mv.t_pick + drive(source, b) + env.physics.load_time;
        }
        e.choices[static_cast<std::size_t>(r)].push_back(static_cast<int>(e.moves.size()));
        e.moves.push_back(std::move(mv));
      }
    }
  }
  return e;
}

Reject RoundModel::compose(const Code& c, const Expansion& e, const std::vector<int>& action,
                           Code& child) const {
  child = c;
  const int n = m_.objects();
  std::uint32_t moved = 0, target_blocks = 0;
  std::uint64_t target_spots = 0;
  bool any_transport = false;
  for (int index : action) {
    const Move& mv = e.moves[static_cast<std::size_t>(index)];
    const std::uint32_t bit = 1u << mv.object;
    if ((moved & bit) || (target_blocks & bit)) return Reject::interference;
    moved |= bit;
    if (mv.transport) {
      any_transport = true;
      continue;
    }
    if (is_object(mv.dest)) {
      const int t = mv.dest - kOnObject;
      if (moved & (1u << t)) return Reject::interference;
      if (m_.spec(t).kind == ObjectKind::block) {
        if (target_blocks & (1u << t)) return Reject::interference;
        target_blocks |= 1u << t;
      }
    } else {
      if (target_spots & (1ull << mv.dest)) return Reject::interference;
      target_spots |= 1ull << mv.dest;
    }
  }
  // Placing onto an object that another skill of the round moves.
  for (int index : action) {
    const Move& mv = e.moves[static_cast<std::size_t>(index)];
    if (!mv.transport && is_object(mv.dest) && (moved & (1u << (mv.dest - kOnObject)))) {
      return Reject::interference;
    }
  }
  for (int index : action) {
    const Move& mv = e.moves[static_cast<std::size_t>(index)];
    if (!mv.transport)
      child[static_cast<std::size_t>(mv.object)] = static_cast<std::uint8_t>(mv.dest);
  }
  if (!any_transport) return Reject::none;

  // Handover spots over the round, in the simulator's event order.
  struct Event {
    double time;
    int kind;  // 0 free spot, 1 occupy spot, 2 unload into area
    int spot;
    int move;
  };
  std::array<Event, 2 * kSlots> storage;
  std::size_t count = 0;
  for (int index : action) {
    const Move& mv = e.moves[static_cast<std::size_t>(index)];
    if (mv.origin_handover >= 0) storage[count++] = {mv.t_pick, 0, mv.origin_handover, index};
    if (!mv.transport && mv.target_handover >= 0) {
      storage[count++] = {mv.t_place, 1, mv.target_handover, index};
    }
    if (mv.transport) storage[count++] = {mv.t_place, 2, mv.dest_area, index};
  }
  const auto events = std::span<Event>(storage.data(), count);
  std::sort(events.begin(), events.end(),
            [](const Event& a, const Event& b) { return a.time < b.time; });
  // Events on one area's handover spots that coincide have no defined order.
  auto event_area = [&](const Event& ev) { return ev.kind == 2 ? ev.spot : m_.spot(ev.spot).area; };
  for (std::size_t i = 0; i < events.size(); ++i) {
    for (std::size_t j = i + 1; j < events.size() && events[j].time - events[i].time < 1e-6; ++j) {
      if (event_area(events[i]) == event_area(events[j])) return Reject::tie;
    }
  }
  std::uint64_t occupied = 0;
  for (int i = 0; i < n; ++i) {
    const int code = c[static_cast<std::size_t>(i)];
    if (is_spot(code)) occupied |= 1ull << code;
  }
  for (const Event& ev : events) {
    const Move& mv = e.moves[static_cast<std::size_t>(ev.move)];
    if (ev.kind == 0) {
      occupied &= ~(1ull << ev.spot);
    } else if (ev.kind == 1) {
      if (occupied & (1ull << ev.spot)) return Reject::handover;
      occupied |= 1ull << ev.spot;
    } else {
      int slot = -1;
      for (int h : m_.handovers(ev.spot)) {
        if (!(occupied & (1ull << h))) {
          slot = h;
          break;
        }
      }
      if (slot < 0) return Reject::handover;
      occupied |= 1ull << slot;
      child[static_cast<std::size_t>(mv.object)] = static_cast<std::uint8_t>(slot);
      const int k = mv.robot - m_.arms();
      child[static_cast<std::size_t>(n + k)] = static_cast<std::uint8_t>(mv.dest_area);
    }
  }
  return Reject::none;
}

bool RoundModel::collides(const Expansion& e, const std::vector<int>& action) const {
  for (std::size_t i = 0; i < action.size(); ++i) {
    const Move& a = e.moves[static_cast<std::size_t>(action[i])];
    if (a.transport) continue;
    for (std::size_t j = i + 1; j < action.size(); ++j) {
      const Move& b = e.moves[static_cast<std::size_t>(action[j])];
      if (b.transport || a.dest_area != b.dest_area) continue;
      if (pair_collides(e.paths[static_cast<std::size_t>(a.path)],
                        e.paths[static_cast<std::size_t>(b.path)])) {
        return true;
      }
    }
  }
  return false;
}

bool RoundModel::pair_collides(const ArmPath& a, const ArmPath& b) const {
  std::array<std::int64_t, 18> key{};
  const Eigen::Vector3d* points[6] = {&a.home, &a.grasp, &a.place, &b.home, &b.grasp, &b.place};
  for (int p = 0; p < 6; ++p) {
    for (int k = 0; k < 3; ++k) {
      key[static_cast<std::size_t>(3 * p + k)] = std::llround((*points[p])[k] * 1e7);
    }
  }
  auto it = cache_.find(key);
  if (it != cache_.end()) return it->second;
  ++checks_;
  const bool hit = paths_collide(a, b, m_.env().physics.safety_distance);
  cache_.emplace(key, hit);
  return hit;
}

}  // namespace lipbench::min_steps_detail
