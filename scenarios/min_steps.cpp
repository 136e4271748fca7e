#include "scenarios/min_steps.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <bitset>
#include <chrono>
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

#include "harness/motion.h"
#include "harness/rules.h"
#include "harness/simulator.h"

namespace lipbench {

namespace {

constexpr int kSlots = 16;     // objects + mobile robots in one state code
constexpr int kMaxSpots = 64;  // spots over all areas
constexpr int kInfinity = 1 << 20;

/// A world state in compact form: slot i < n is object i's location code (spot code, kMaxSpots +
/// object index for "on that object", 2 * kMaxSpots + robot index for "on that robot"); slot
/// n + k is mobile robot k's area index. Unused slots are 0.
using Code = std::array<std::uint8_t, kSlots>;

struct CodeHash {
  std::size_t operator()(const Code& c) const {
    std::uint64_t a, b;
    std::memcpy(&a, c.data(), 8);
    std::memcpy(&b, c.data() + 8, 8);
    std::uint64_t h = a * 0x9E3779B97F4A7C15ull;
    h ^= b + 0x632BE59BD9B4E019ull + (h << 6) + (h >> 2);
    return static_cast<std::size_t>(h ^ (h >> 31));
  }
};

constexpr int kOnObject = kMaxSpots;
constexpr int kOnRobot = 2 * kMaxSpots;

bool is_spot(int code) { return code < kOnObject; }
bool is_object(int code) { return code >= kOnObject && code < kOnRobot; }
bool is_robot(int code) { return code >= kOnRobot; }

struct SpotInfo {
  int area = 0;
  std::string name;
  bool handover = false;
};

/// The environment indexed for the search: objects, spots, areas and robots by number.
class Model {
 public:
  explicit Model(const Environment& env) : env_(env) {
    for (const auto& o : env.objects) {
      names_.push_back(o.name());
      specs_.push_back(&o);
    }
    for (std::size_t a = 0; a < env.areas.size(); ++a) {
      const Area& area = env.areas[a];
      areas_.push_back(area.name);
      area_spots_.emplace_back();
      area_handovers_.emplace_back();
      for (const auto& s : area.spots) {
        const int code = static_cast<int>(spots_.size());
        spots_.push_back({static_cast<int>(a), s.name, s.handover});
        area_spots_.back().push_back(code);
        if (s.handover) area_handovers_.back().push_back(code);
      }
    }
    for (const auto& arm : env.arms) {
      robots_.push_back(arm.name);
      robot_area_.push_back(area_index(arm.area));
    }
    for (const auto& mobile : env.mobiles) {
      robots_.push_back(mobile.name);
      robot_area_.push_back(-1);
    }
    if (static_cast<int>(spots_.size()) > kMaxSpots ||
        names_.size() + env.mobiles.size() > static_cast<std::size_t>(kSlots) ||
        robots_.size() > 64) {
      throw std::invalid_argument(
          "environment " + env.name +
          " is larger than the minimal-step search encodes (64 spots, 16 objects and mobiles)");
    }
  }

  const Environment& env() const { return env_; }
  int objects() const { return static_cast<int>(names_.size()); }
  int mobiles() const { return static_cast<int>(env_.mobiles.size()); }
  int arms() const { return static_cast<int>(env_.arms.size()); }
  int areas() const { return static_cast<int>(areas_.size()); }
  const std::string& object_name(int i) const { return names_[static_cast<std::size_t>(i)]; }
  const ObjectSpec& spec(int i) const { return *specs_[static_cast<std::size_t>(i)]; }
  const SpotInfo& spot(int code) const { return spots_[static_cast<std::size_t>(code)]; }
  int spot_count() const { return static_cast<int>(spots_.size()); }
  const std::vector<int>& area_spots(int a) const {
    return area_spots_[static_cast<std::size_t>(a)];
  }
  const std::vector<int>& handovers(int a) const {
    return area_handovers_[static_cast<std::size_t>(a)];
  }
  const std::string& area_name(int a) const { return areas_[static_cast<std::size_t>(a)]; }
  const std::string& robot_name(int r) const { return robots_[static_cast<std::size_t>(r)]; }
  int robot_count() const { return static_cast<int>(robots_.size()); }
  /// The area an arm works on; -1 for mobile robots.
  int arm_area(int r) const { return robot_area_[static_cast<std::size_t>(r)]; }
  const ArmSpec& arm(int r) const { return env_.arms[static_cast<std::size_t>(r)]; }
  int mobile_robot(int k) const { return arms() + k; }

  int area_index(const std::string& name) const {
    for (int a = 0; a < areas(); ++a) {
      if (areas_[static_cast<std::size_t>(a)] == name) return a;
    }
    throw std::logic_error("unknown area '" + name + "'");
  }
  int object_index(const std::string& name) const {
    for (int i = 0; i < objects(); ++i) {
      if (names_[static_cast<std::size_t>(i)] == name) return i;
    }
    throw std::logic_error("unknown object '" + name + "'");
  }
  int robot_index(const std::string& name) const {
    for (int r = 0; r < robot_count(); ++r) {
      if (robots_[static_cast<std::size_t>(r)] == name) return r;
    }
    throw std::logic_error("unknown robot '" + name + "'");
  }
  int spot_code(const std::string& area, const std::string& spot) const {
    const int a = area_index(area);
    for (int code : area_spots(a)) {
      if (spots_[static_cast<std::size_t>(code)].name == spot) return code;
    }
    throw std::logic_error("unknown spot '" + spot + "' on " + area);
  }
  int location_code(const Location& where) const {
    if (const auto* s = std::get_if<OnSpot>(&where)) return spot_code(s->area, s->spot);
    if (const auto* o = std::get_if<OnObject>(&where)) return kOnObject + object_index(o->support);
    return kOnRobot + robot_index(std::get<OnRobot>(where).robot);
  }
  Location location(int code) const {
    if (is_spot(code)) {
      const SpotInfo& s = spot(code);
      return OnSpot{area_name(s.area), s.name};
    }
    if (is_object(code)) return OnObject{object_name(code - kOnObject)};
    return OnRobot{robot_name(code - kOnRobot)};
  }

  Code encode(const WorldState& state) const {
    Code c{};
    for (int i = 0; i < objects(); ++i) {
      c[static_cast<std::size_t>(i)] =
          static_cast<std::uint8_t>(location_code(state.objects.at(object_name(i))));
    }
    for (int k = 0; k < mobiles(); ++k) {
      const std::string& name = env_.mobiles[static_cast<std::size_t>(k)].name;
      auto it = state.mobile_area.find(name);
      const std::string& area = it == state.mobile_area.end()
                                    ? env_.mobiles[static_cast<std::size_t>(k)].start_area
                                    : it->second;
      c[static_cast<std::size_t>(objects() + k)] = static_cast<std::uint8_t>(area_index(area));
    }
    return c;
  }
  WorldState decode(const Code& c) const {
    WorldState state;
    for (int i = 0; i < objects(); ++i) {
      state.objects[object_name(i)] = location(c[static_cast<std::size_t>(i)]);
    }
    for (int k = 0; k < mobiles(); ++k) {
      state.mobile_area[env_.mobiles[static_cast<std::size_t>(k)].name] =
          area_name(c[static_cast<std::size_t>(objects() + k)]);
    }
    return state;
  }

  /// The spot code at the bottom of the object's stack; -1 when it (or its stack) is on a robot.
  int base_spot(const Code& c, int object) const {
    int code = c[static_cast<std::size_t>(object)];
    for (int guard = 0; guard <= objects() && is_object(code); ++guard) {
      code = c[static_cast<std::size_t>(code - kOnObject)];
    }
    return is_spot(code) ? code : -1;
  }
  /// The area the object is in: its stack's spot's area or, on a mobile robot, that robot's area.
  int area_of(const Code& c, int object) const {
    int code = c[static_cast<std::size_t>(object)];
    for (int guard = 0; guard <= objects() && is_object(code); ++guard) {
      code = c[static_cast<std::size_t>(code - kOnObject)];
    }
    if (is_spot(code)) return spot(code).area;
    const int r = code - kOnRobot;
    if (r >= arms()) return c[static_cast<std::size_t>(objects() + r - arms())];
    return arm_area(r);
  }

 private:
  const Environment& env_;
  std::vector<std::string> names_;
  std::vector<const ObjectSpec*> specs_;
  std::vector<SpotInfo> spots_;
  std::vector<std::string> areas_;
  std::vector<std::vector<int>> area_spots_;
  std::vector<std::vector<int>> area_handovers_;
  std::vector<std::string> robots_;
  std::vector<int> robot_area_;
};

// ---------------------------------------------------------------------------------------------
// Arm motion in closed form: the legs of arm_route (harness/rules.h), as the simulator moves.

struct ArmPath {
  Eigen::Vector3d home, grasp, place;
  MotionLimits limits;
  /// One leg: a straight trapezoid move, then a dwell. The constants of trapezoid_progress
  /// (harness/motion.cpp) are computed once, by the same expressions, so position() returns
  /// exactly what from + (to - from) * (trapezoid_progress(len, limits, t) / len) returns.
  struct Piece {
    Eigen::Vector3d from, to;
    double move = 0;   ///< [s] trapezoid duration of from -> to
    double dwell = 0;  ///< [s] at `to` afterwards
    double len = 0, total = 0, a = 0, peak = 0, ramp = 0, ramp_distance = 0, cruise_end = 0;

    Piece(const Eigen::Vector3d& from_, const Eigen::Vector3d& to_, MotionLimits limits,
          double dwell_)
        : from(from_), to(to_), dwell(dwell_) {
      len = (to - from).norm();
      move = trapezoid_duration(len, limits);
      total = move;
      a = limits.max_acceleration;
      peak = std::min(limits.max_speed, std::sqrt(len * a));
      ramp = peak / a;
      ramp_distance = 0.5 * a * ramp * ramp;
      cruise_end = total - ramp;
    }
    double progress(double t) const {
      if (t <= 0) return 0;
      if (t >= total) return len;
      if (t <= ramp) return 0.5 * a * t * t;
      if (t <= cruise_end) return ramp_distance + peak * (t - ramp);
      const double left = total - t;
      return len - 0.5 * a * left * left;
    }
    Eigen::Vector3d position(double t) const {
      if (len <= 0) return to;
      return from + (to - from) * (progress(t) / len);
    }
  };
  std::vector<Piece> pieces;  ///< the legs of arm_route (harness/rules.h)
  double t_grasp_done = 0, t_release_done = 0, t_end = 0;

  double grasp_done() const { return t_grasp_done; }
  double release_done() const { return t_release_done; }
  double end() const { return t_end; }

  Eigen::Vector3d at(double t) const {
    for (const Piece& piece : pieces) {
      if (t < piece.move) return piece.position(t);
      t -= piece.move;
      if (t < piece.dwell) return piece.to;
      t -= piece.dwell;
    }
    return home;
  }
};

ArmPath make_arm_path(const Environment& env, const ArmSpec& arm, const ArmWaypoints& points) {
  ArmPath p;
  p.home = arm.home;
  p.grasp = points.grasp;
  p.place = points.place;
  p.limits = {arm.max_speed, arm.max_acceleration};
  Eigen::Vector3d from = arm.home;
  double t = 0;
  for (const ArmLeg& leg : arm_route(env, arm, points)) {
    ArmPath::Piece piece(from, leg.to, p.limits, leg.dwell);
    t += piece.move + piece.dwell;
    if (leg.action == ArmLeg::Action::grasp) p.t_grasp_done = t;
    if (leg.action == ArmLeg::Action::release) p.t_release_done = t;
    p.pieces.push_back(piece);
    from = leg.to;
  }
  p.t_end = t;
  return p;
}

/// True when the two end effectors come closer than `safety` [m] while both skills run: sampled
/// every 2 ms, with every local minimum near the threshold refined by golden-section search.
bool paths_collide(const ArmPath& a, const ArmPath& b, double safety) {
  const double horizon = std::min(a.end(), b.end());
  auto dist = [&](double t) { return (a.at(t) - b.at(t)).norm(); };
  constexpr double dt = 0.002;
  const int n = static_cast<int>(std::ceil(horizon / dt));
  double prev2 = std::numeric_limits<double>::infinity();
  double prev = dist(0);
  if (prev < safety) return true;
  for (int i = 1; i <= n; ++i) {
    const double t = std::min(horizon, i * dt);
    const double d = dist(t);
    if (d < safety) return true;
    // prev at t - dt is a local minimum: refine on [t - 2 dt, t].
    if (prev <= prev2 && prev <= d && prev < safety + 0.05) {
      double lo = std::max(0.0, t - 2 * dt), hi = t;
      const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
      double x1 = hi - phi * (hi - lo), x2 = lo + phi * (hi - lo);
      double f1 = dist(x1), f2 = dist(x2);
      for (int k = 0; k < 40; ++k) {
        if (f1 < f2) {
          hi = x2;
          x2 = x1;
          f2 = f1;
          x1 = hi - phi * (hi - lo);
          f1 = dist(x1);
        } else {
          lo = x1;
          x1 = x2;
          f1 = f2;
          x2 = lo + phi * (hi - lo);
          f2 = dist(x2);
        }
      }
      if (std::min(f1, f2) < safety) return true;
    }
    prev2 = prev;
    prev = d;
  }
  return false;
}

// ---------------------------------------------------------------------------------------------
// One robot's skill in a state, with what the round model needs.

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

// ---------------------------------------------------------------------------------------------
// The goal compiled onto codes, and the admissible lower bound.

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
};

class Search;

class Heuristic {
 public:
  Heuristic(const Model& model, const Goal& goal) : m_(model) {
    const int n = m_.objects();
    domains_.resize(static_cast<std::size_t>(n));
    all_areas_ = m_.areas() >= 32 ? 0xffffffffu : ((1u << m_.areas()) - 1u);
    for (const auto& a : goal.atoms) compile_atom(a);
    for (int i = 0; i < n; ++i) {
      Domain& d = dom(i);
      d.final_areas = all_areas_;
    }
    // Final areas, following supports (acyclic in a consistent goal; bounded by n anyway).
    for (int pass = 0; pass <= n; ++pass) {
      for (int i = 0; i < n; ++i) {
        Domain& d = dom(i);
        std::uint32_t areas = all_areas_;
        if (d.has_direct) {
          areas = 0;
          for (int code = 0; code < m_.spot_count(); ++code) {
            if (d.direct[static_cast<std::size_t>(code)]) areas |= 1u << m_.spot(code).area;
          }
          for (int p = 0; p < n; ++p) {
            if (d.direct[static_cast<std::size_t>(kOnObject + p)]) areas |= dom(p).final_areas;
          }
        }
        if (d.has_room) areas &= d.room_areas;
        d.final_areas = areas;
      }
    }
    for (int i = 0; i < n; ++i) compute_distances(i);
    area_arms_.assign(static_cast<std::size_t>(m_.areas()), 0);
    for (int r = 0; r < m_.arms(); ++r)
      area_arms_[static_cast<std::size_t>(m_.arm_area(r))] |= 1ull << r;
    if (m_.areas() > 8) {
      throw std::invalid_argument("the minimal-step search handles at most 8 areas");
    }
    // Which arms may grasp each object, per area.
    grasp_.assign(static_cast<std::size_t>(n), 0);
    for (int i = 0; i < n; ++i) {
      for (int r = 0; r < m_.arms(); ++r) {
        const auto& allowed = m_.arm(r).allowed_colours;
        if (std::find(allowed.begin(), allowed.end(), m_.spec(i).colour) != allowed.end()) {
          grasp_[static_cast<std::size_t>(i)] |= 1ull << r;
        }
      }
    }
  }

  const std::vector<CompiledAtom>& atoms() const { return atoms_; }

  bool satisfied(const Code& c) const {
    for (const auto& a : atoms_) {
      switch (a.kind) {
        case GoalKind::on_spot:
        case GoalKind::clockwise:
        case GoalKind::counterclockwise:
          for (std::size_t i = 0; i < a.objects.size(); ++i) {
            if (c[static_cast<std::size_t>(a.objects[i])] != a.spots[i]) return false;
          }
          break;
        case GoalKind::on_object:
        case GoalKind::in_bowl:
          if (c[static_cast<std::size_t>(a.objects[0])] != kOnObject + a.support) return false;
          break;
        case GoalKind::stack: {
          const int bottom = c[static_cast<std::size_t>(a.objects[0])];
          if (!a.spots.empty() ? bottom != a.spots[0] : !is_spot(bottom)) return false;
          for (std::size_t i = 1; i < a.objects.size(); ++i) {
            if (c[static_cast<std::size_t>(a.objects[i])] != kOnObject + a.objects[i - 1]) {
              return false;
            }
          }
          const int top = kOnObject + a.objects.back();
          for (int i = 0; i < m_.objects(); ++i) {
            if (c[static_cast<std::size_t>(i)] == top) return false;
          }
          break;
        }
        case GoalKind::distinct_spots: {
          std::uint64_t used = 0;
          for (int o : a.objects) {
            const int code = c[static_cast<std::size_t>(o)];
            if (!is_spot(code) ||
                std::find(a.spots.begin(), a.spots.end(), code) == a.spots.end()) {
              return false;
            }
            if (used & (1ull << code)) return false;
            used |= 1ull << code;
          }
          break;
        }
        case GoalKind::in_room: {
          const int base = m_.base_spot(c, a.objects[0]);
          if (base < 0 || !(a.room_areas & (1u << m_.spot(base).area))) return false;
          break;
        }
      }
    }
    return true;
  }

  /// The lower bound; kInfinity when unreachable.
  int operator()(const Code& c) const { return evaluate(c, nullptr); }

  /// A lower bound on evaluate() of every state in which object i stands directly at `code`, a
  /// spot or a mobile robot's tray, whatever the other objects do: 0 when that location satisfies
  /// i's own requirement (sat), else its chain distance from there (evaluate's final_round[i] is
  /// at least that). Both depend on `code` alone: the base of an object on a spot is that spot,
  /// and on a tray it has none; abstract_position is the spot's area and kind, or the tray.
  int placement_bound(int i, int code) const {
    const Domain& d = dom(i);
    if (!d.constrained) return 0;
    bool ok = !d.has_direct || d.direct[static_cast<std::size_t>(code)];
    if (ok && d.has_room) {
      ok = is_spot(code) && (d.room_areas & (1u << m_.spot(code).area));
    }
    if (ok) return 0;
    const int pos =
        is_robot(code) ? 2 * m_.areas() : 2 * m_.spot(code).area + (m_.spot(code).handover ? 1 : 0);
    return d.dist[static_cast<std::size_t>(pos)];
  }

  /// The lower bound; kInfinity when unreachable. `work` (optional) receives the sum of the
  /// objects' chain lengths, a tie-breaker for ordering children (not a bound).
  int evaluate(const Code& c, int* work) const {
    const int n = m_.objects();
    std::array<int, kSlots> above{};
    std::array<int, kSlots> on_top{};  // a block's single occupant, or -1
    std::array<int, kMaxSpots> at_spot{};
    on_top.fill(-1);
    at_spot.fill(-1);
    for (int i = 0; i < n; ++i) {
      const int code = c[static_cast<std::size_t>(i)];
      if (is_spot(code)) at_spot[static_cast<std::size_t>(code)] = i;
      if (is_object(code)) on_top[static_cast<std::size_t>(code - kOnObject)] = i;
      int cur = code;
      for (int guard = 0; guard < n && is_object(cur); ++guard) {
        ++above[static_cast<std::size_t>(cur - kOnObject)];
        cur = c[static_cast<std::size_t>(cur - kOnObject)];
      }
    }
    std::array<bool, kSlots> need{};
    std::array<int, kSlots> earliest{};  // extra lower bounds on the final placement round
    for (int i = 0; i < n; ++i) need[static_cast<std::size_t>(i)] = !sat(c, i);
    for (int i = 0; i < n; ++i) {
      const Domain& d = dom(i);
      const int code = c[static_cast<std::size_t>(i)];
      if (d.fixed_spot >= 0 && code != d.fixed_spot) {
        const int w = at_spot[static_cast<std::size_t>(d.fixed_spot)];
        if (w >= 0 && w != i) {
          need[static_cast<std::size_t>(w)] = true;
          earliest[static_cast<std::size_t>(i)] = std::max(earliest[static_cast<std::size_t>(i)],
                                                           above[static_cast<std::size_t>(w)] + 2);
        }
      }
      if (d.fixed_support >= 0 && code != kOnObject + d.fixed_support &&
          m_.spec(d.fixed_support).kind == ObjectKind::block) {
        const int w = on_top[static_cast<std::size_t>(d.fixed_support)];
        if (w >= 0 && w != i) {
          need[static_cast<std::size_t>(w)] = true;
          earliest[static_cast<std::size_t>(i)] = std::max(earliest[static_cast<std::size_t>(i)],
                                                           above[static_cast<std::size_t>(w)] + 2);
        }
      }
    }
    for (int top : clear_tops_) {
      const int w = on_top[static_cast<std::size_t>(top)];
      if (w >= 0) need[static_cast<std::size_t>(w)] = true;
    }
    // Everything above an object that must move must move too.
    for (bool changed = true; changed;) {
      changed = false;
      for (int i = 0; i < n; ++i) {
        const int code = c[static_cast<std::size_t>(i)];
        if (!need[static_cast<std::size_t>(i)] && is_object(code) &&
            need[static_cast<std::size_t>(code - kOnObject)]) {
          need[static_cast<std::size_t>(i)] = true;
          changed = true;
        }
      }
    }

    // Critical path over per-object chains and support dependencies (supports are acyclic in a
    // consistent goal; n passes settle every chain).
    std::array<int, kSlots> final_round{};
    for (int i = 0; i < n; ++i) {
      if (!need[static_cast<std::size_t>(i)]) continue;
      int chain = 1;
      if (!sat(c, i)) {
        chain = dom(i).dist[static_cast<std::size_t>(abstract_position(c, i))];
        if (chain >= kInfinity) return kInfinity;
      }
      final_round[static_cast<std::size_t>(i)] = std::max(
          above[static_cast<std::size_t>(i)] + chain, earliest[static_cast<std::size_t>(i)]);
    }
    for (int pass = 0; pass < n; ++pass) {
      bool changed = false;
      for (int i = 0; i < n; ++i) {
        const int support = dom(i).fixed_support;
        if (!need[static_cast<std::size_t>(i)] || support < 0 ||
            !need[static_cast<std::size_t>(support)]) {
          continue;
        }
        const int value = final_round[static_cast<std::size_t>(support)] + 1;
        if (value > final_round[static_cast<std::size_t>(i)]) {
          final_round[static_cast<std::size_t>(i)] = value;
          changed = true;
        }
      }
      if (!changed) break;
    }
    int bound = 0;
    int total = 0;
    for (int i = 0; i < n; ++i) {
      bound = std::max(bound, final_round[static_cast<std::size_t>(i)]);
      total += final_round[static_cast<std::size_t>(i)];
    }
    if (work) *work = total;

    // Arm work per area and transports.
    constexpr int kMaxAreas = 8;
    std::array<std::array<std::uint64_t, kSlots * 2>, kMaxAreas> arm_jobs;
    std::array<int, kMaxAreas> job_count{};
    auto add_job = [&](int area, std::uint64_t allowed) {
      arm_jobs[static_cast<std::size_t>(area)]
              [static_cast<std::size_t>(job_count[static_cast<std::size_t>(area)]++)] = allowed;
    };
    int transports = 0, min_pre = kInfinity, min_post = kInfinity;
    for (int i = 0; i < n; ++i) {
      if (!need[static_cast<std::size_t>(i)]) continue;
      const Domain& d = dom(i);
      const int code = c[static_cast<std::size_t>(i)];
      const bool tray = is_robot(code);
      const bool on_handover = is_spot(code) && m_.spot(code).handover;
      const int cur = m_.area_of(c, i);
      const bool stays = !tray && (d.final_areas & (1u << cur));
      const bool only_here = stays && d.final_areas == (1u << cur);
      if (!tray && (!on_handover || only_here)) {
        add_job(cur, grasp_[static_cast<std::size_t>(i)]);
      }
      if (!stays && d.constrained) {
        ++transports;
        min_pre = std::min(min_pre, (tray || on_handover) ? 0 : 1);
        int post = 0;
        if (__builtin_popcount(d.final_areas) == 1) {
          const int dest = __builtin_ctz(d.final_areas);
          if (!d.handover_final_in[dest]) {
            post = 1;
            add_job(dest, grasp_[static_cast<std::size_t>(i)]);
          }
        }
        min_post = std::min(min_post, post);
      }
    }
    if (transports > 0) {
      if (m_.mobiles() == 0) return kInfinity;
      bound = std::max(bound, min_pre + (transports + m_.mobiles() - 1) / m_.mobiles() + min_post);
    }
    bound = std::max(bound, handover_bound(c, need, above));
    for (int a = 0; a < m_.areas(); ++a) {
      const int jobs = job_count[static_cast<std::size_t>(a)];
      if (jobs == 0) continue;
      const std::uint64_t arms = area_arms_[static_cast<std::size_t>(a)];
      const int k = __builtin_popcountll(arms);
      if (k == 0) return kInfinity;
      std::array<int, 64> exclusive{};
      for (int j = 0; j < jobs; ++j) {
        const std::uint64_t here =
            arm_jobs[static_cast<std::size_t>(a)][static_cast<std::size_t>(j)] & arms;
        if (here == 0) return kInfinity;
        if (__builtin_popcountll(here) == 1) {
          bound = std::max(bound, ++exclusive[static_cast<std::size_t>(__builtin_ctzll(here))]);
        }
      }
      bound = std::max(bound, (jobs + k - 1) / k);
    }
    return bound;
  }

 private:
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
                     const std::array<int, kSlots>& above) const {
    struct Use {
      int release;  ///< earliest round start with the object on the spot
      bool free_first;
      int tail;
    };
    int bound = 0;
    for (int x = 0; x < m_.areas() && x < 32; ++x) {
      const int spots = static_cast<int>(m_.handovers(x).size());
      if (spots == 0) continue;
      std::array<Use, kSlots> uses_storage;
      int used = 0;
      for (int i = 0; i < m_.objects(); ++i) {
        if (!need[static_cast<std::size_t>(i)]) continue;
        const Domain& d = dom(i);
        if (!d.constrained) continue;
        const int code = c[static_cast<std::size_t>(i)];
        const bool tray = is_robot(code);
        const bool on_handover = is_spot(code) && m_.spot(code).handover;
        const int cur = m_.area_of(c, i);
        const std::uint32_t bit = 1u << x;
        if (!tray && cur == x && !(d.final_areas & bit)) {
          int tail = 0;
          if (__builtin_popcount(d.final_areas) == 1) {
            const int dest = __builtin_ctz(d.final_areas);
            if (dest < 32 && !d.handover_final_in[dest]) tail = 1;
          }
          if (on_handover) {
            uses_storage[static_cast<std::size_t>(used++)] = {1, false, tail};
          } else {
            uses_storage[static_cast<std::size_t>(used++)] = {
                above[static_cast<std::size_t>(i)] + 2, true, tail};
          }
        } else if (d.final_areas == bit && (tray || cur != x) && !d.handover_final_in[x]) {
          const int release = (tray || on_handover) ? 2 : above[static_cast<std::size_t>(i)] + 3;
          uses_storage[static_cast<std::size_t>(used++)] = {release, false, 0};
        }
      }
      if (used == 0) continue;
      const auto uses = std::span<Use>(uses_storage.data(), static_cast<std::size_t>(used));
      std::sort(uses.begin(), uses.end(),
                [](const Use& a, const Use& b) { return a.release < b.release; });
      // Every subset of uses gives a bound; take those released at or after each round start,
      // once over all uses and once over the uses that must be followed by more work.
      for (int only_tails = 0; only_tails < 2; ++only_tails) {
        int tail = kInfinity, count = 0;
        bool free_first = false;
        for (std::size_t k = uses.size(); k-- > 0;) {
          if (only_tails && uses[k].tail == 0) continue;
          tail = std::min(tail, uses[k].tail);
          count += uses[k].free_first ? 2 : 1;
          free_first = free_first || uses[k].free_first;
          const int start = uses[k].release - (free_first ? 1 : 0);
          bound = std::max(bound, start - 1 + (count + spots - 1) / spots + tail);
        }
      }
    }
    return bound;
  }

  Domain& dom(int i) { return domains_[static_cast<std::size_t>(i)]; }
  const Domain& dom(int i) const { return domains_[static_cast<std::size_t>(i)]; }

  void restrict_direct(int object, const std::bitset<kOnRobot>& allowed) {
    Domain& d = dom(object);
    d.constrained = true;
    d.direct = d.has_direct ? (d.direct & allowed) : allowed;
    d.has_direct = true;
  }
  std::bitset<kOnRobot> one(int code) const {
    std::bitset<kOnRobot> b;
    b.set(static_cast<std::size_t>(code));
    return b;
  }

  void compile_atom(const GoalAtom& a) {
    CompiledAtom c;
    c.kind = a.kind;
    for (const auto& o : a.objects) c.objects.push_back(m_.object_index(o));
    for (const auto& s : a.spots) c.spots.push_back(m_.spot_code(a.area, s));
    if (!a.support.empty()) c.support = m_.object_index(a.support);
    if (!a.room.empty()) {
      for (int i = 0; i < m_.areas(); ++i) {
        if (m_.env().areas[static_cast<std::size_t>(i)].room == a.room) c.room_areas |= 1u << i;
      }
    }
    switch (a.kind) {
      case GoalKind::on_spot:
      case GoalKind::clockwise:
      case GoalKind::counterclockwise:
        for (std::size_t i = 0; i < c.objects.size(); ++i) {
          restrict_direct(c.objects[i], one(c.spots[i]));
          dom(c.objects[i]).fixed_spot = c.spots[i];
        }
        break;
      case GoalKind::on_object:
      case GoalKind::in_bowl:
        restrict_direct(c.objects[0], one(kOnObject + c.support));
        dom(c.objects[0]).fixed_support = c.support;
        break;
      case GoalKind::stack: {
        if (!c.spots.empty()) {
          restrict_direct(c.objects[0], one(c.spots[0]));
          dom(c.objects[0]).fixed_spot = c.spots[0];
        } else {
          std::bitset<kOnRobot> spots;
          for (int s = 0; s < m_.spot_count(); ++s) spots.set(static_cast<std::size_t>(s));
          restrict_direct(c.objects[0], spots);
        }
        for (std::size_t i = 1; i < c.objects.size(); ++i) {
          restrict_direct(c.objects[i], one(kOnObject + c.objects[i - 1]));
          dom(c.objects[i]).fixed_support = c.objects[i - 1];
        }
        clear_tops_.push_back(c.objects.back());
        break;
      }
      case GoalKind::distinct_spots: {
        std::bitset<kOnRobot> spots;
        for (int s : c.spots) spots.set(static_cast<std::size_t>(s));
        for (int o : c.objects) restrict_direct(o, spots);
        break;
      }
      case GoalKind::in_room: {
        Domain& d = dom(c.objects[0]);
        d.constrained = true;
        d.room_areas = d.has_room ? (d.room_areas & c.room_areas) : c.room_areas;
        d.has_room = true;
        break;
      }
    }
    atoms_.push_back(std::move(c));
  }

  /// Whether the object's own location satisfies what the goal asks of it.
  bool sat(const Code& c, int i) const {
    const Domain& d = dom(i);
    if (!d.constrained) return true;
    const int code = c[static_cast<std::size_t>(i)];
    if (d.has_direct && !d.direct[static_cast<std::size_t>(code)]) return false;
    if (d.has_room) {
      const int base = m_.base_spot(c, i);
      if (base < 0 || !(d.room_areas & (1u << m_.spot(base).area))) return false;
    }
    return true;
  }

  int abstract_position(const Code& c, int i) const {
    const int code = c[static_cast<std::size_t>(i)];
    if (is_robot(code)) return 2 * m_.areas();
    const int area = m_.area_of(c, i);
    const bool handover = is_spot(code) && m_.spot(code).handover;
    return 2 * area + (handover ? 1 : 0);
  }

  /// Rounds from each abstract position to the goal: arm moves within an area (when an arm there
  /// may grasp the object) and transports between handover spots.
  void compute_distances(int i) {
    Domain& d = dom(i);
    const int areas = m_.areas();
    const int nodes = 2 * areas + 1;
    std::vector<bool> arm_can(static_cast<std::size_t>(areas), false);
    for (int r = 0; r < m_.arms(); ++r) {
      const auto& allowed = m_.arm(r).allowed_colours;
      if (std::find(allowed.begin(), allowed.end(), m_.spec(i).colour) != allowed.end()) {
        arm_can[static_cast<std::size_t>(m_.arm_area(r))] = true;
      }
    }
    // Arriving on area a's handover spot by transport satisfies the object.
    for (int a = 0; a < areas && a < 32; ++a) {
      bool ok = false;
      if (d.has_direct) {
        for (int h : m_.handovers(a)) ok = ok || d.direct[static_cast<std::size_t>(h)];
      } else {
        ok = !m_.handovers(a).empty();
      }
      if (d.has_room && !(d.room_areas & (1u << a))) ok = false;
      if (!d.constrained) ok = !m_.handovers(a).empty();
      d.handover_final_in[a] = ok;
    }
    std::vector<int> dist(static_cast<std::size_t>(nodes), kInfinity);
    bool transports = m_.mobiles() > 0;
    for (int iter = 0; iter <= nodes + 1; ++iter) {
      for (int node = 0; node < nodes; ++node) {
        int best = dist[static_cast<std::size_t>(node)];
        const bool tray = node == 2 * areas;
        const int a = node / 2;
        const bool handover = !tray && (node % 2 == 1);
        if (!tray && arm_can[static_cast<std::size_t>(a)]) {
          if (d.final_areas & (1u << a)) best = std::min(best, 1);
          best = std::min(best, 1 + dist[static_cast<std::size_t>(2 * a)]);
          if (!m_.handovers(a).empty()) {
            best = std::min(best, 1 + dist[static_cast<std::size_t>(2 * a + 1)]);
          }
        }
        if (transports && (tray || handover)) {
          for (int b = 0; b < areas; ++b) {
            if (!tray && b == a) continue;
            if (m_.handovers(b).empty()) continue;
            if (!tray && !m_.env().travel_distance(m_.area_name(a), m_.area_name(b))) continue;
            if (b < 32 && d.handover_final_in[b]) best = std::min(best, 1);
            best = std::min(best, 1 + dist[static_cast<std::size_t>(2 * b + 1)]);
          }
        }
        dist[static_cast<std::size_t>(node)] = best;
      }
    }
    d.dist = dist;
  }

  const Model& m_;
  std::vector<Domain> domains_;
  std::vector<CompiledAtom> atoms_;
  std::vector<int> clear_tops_;
  std::vector<std::uint64_t> grasp_;
  std::vector<std::uint64_t> area_arms_;  ///< per area: the arms working there
  std::uint32_t all_areas_ = 0;
};

// ---------------------------------------------------------------------------------------------
// The round model.

/// Why a joint action is rejected, or none.
enum class Reject { none, interference, handover, tie, collision };

class RoundModel {
 public:
  explicit RoundModel(const Model& model) : m_(model) {}

  /// Every robot's valid skills in the state (check_skill_preconditions), with their effects
  /// (apply_skill_effect) and timings.
  Expansion expand(const Code& c) const {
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

  /// The child state of a joint action (move indices, one per acting robot), without the
  /// collision check; Reject::none on success.
  Reject compose(const Code& c, const Expansion& e, const std::vector<int>& action,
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
    auto event_area = [&](const Event& ev) {
      return ev.kind == 2 ? ev.spot : m_.spot(ev.spot).area;
    };
    for (std::size_t i = 0; i < events.size(); ++i) {
      for (std::size_t j = i + 1; j < events.size() && events[j].time - events[i].time < 1e-6;
           ++j) {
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

  /// True when two arm skills of the action on the same area come too close.
  bool collides(const Expansion& e, const std::vector<int>& action) const {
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

  long collision_checks() const { return checks_; }

 private:
  bool pair_collides(const ArmPath& a, const ArmPath& b) const {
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

/// The per-robot move lists a joint action is drawn from, and the objects every joint action must
/// move (see Search::filter).
struct JointChoices {
  std::vector<std::vector<int>> choices;  ///< per robot: move indices (stay is implicit)
  std::uint32_t must = 0;                 ///< objects that every enumerated action moves
  std::vector<std::uint32_t> movable;     ///< per robot r: objects robots r.. can move
};

/// Calls f(action) for every joint action with at least one acting robot: one move or stay per
/// robot, in robot order, that moves every object of `j.must`. Combinations that move one object
/// twice (interference) are skipped.
template <typename F>
void for_each_joint(const Expansion& e, const JointChoices& j, F&& f) {
  std::vector<int> action;
  action.reserve(j.choices.size());
  auto rec = [&](auto&& self, std::size_t r, std::uint32_t moved) -> void {
    if (j.must & ~moved & ~j.movable[r]) return;  // a must-move object no later robot can move
    if (r == j.choices.size()) {
      if (!action.empty()) f(action);
      return;
    }
    self(self, r + 1, moved);  // stay
    for (int index : j.choices[r]) {
      const std::uint32_t bit = 1u << e.moves[static_cast<std::size_t>(index)].object;
      if (moved & bit) continue;
      action.push_back(index);
      self(self, r + 1, moved | bit);
      action.pop_back();
    }
  };
  rec(rec, 0, 0);
}

std::map<std::string, Skill> to_step(const Model& m, const Expansion& e,
                                     const std::vector<int>& action) {
  std::map<std::string, Skill> step;
  for (int index : action) {
    const Move& mv = e.moves[static_cast<std::size_t>(index)];
    step[m.robot_name(mv.robot)] = mv.skill;
  }
  return step;
}

/// A step as canonical text, for the forbidden set.
std::string step_key(const std::map<std::string, Skill>& step) {
  std::string key;
  for (const auto& [robot, skill] : step) key += robot + "=" + to_string(skill) + ";";
  return key;
}

struct PathStep {
  Code state;                           ///< before the step
  std::map<std::string, Skill> skills;  ///< the step
};

/// The search proper: iterative-deepening A* with a transposition table, or breadth-first.
class Search {
 public:
  Search(const Environment& env, const WorldState& initial, const Goal& goal,
         const MinStepsOptions& options)
      : env_(env),
        initial_(initial),
        goal_(goal),
        options_(options),
        model_(env),
        rounds_(model_),
        h_(model_, goal) {
    // Two mobile robots with the same capacity and motion limits are interchangeable: the goal
    // never names robots, so renaming them maps plans to plans of the same length.
    const auto& mobiles = env.mobiles;
    swap_mobiles_ = options.use_heuristic && mobiles.size() == 2 &&
                    mobiles[0].capacity == mobiles[1].capacity &&
                    mobiles[0].max_speed == mobiles[1].max_speed &&
                    mobiles[0].max_acceleration == mobiles[1].max_acceleration;
  }

  Result<MinStepsResult> run() {
    const Code root = model_.encode(initial_);
    if (h_.satisfied(root)) return fail("the goal already holds at step 0");
    const int h0 = options_.use_heuristic ? h_(root) : 0;
    if (h0 >= kInfinity)
      return fail("unsolvable: an object cannot be brought where the goal needs it");
    MinStepsResult result;
    result.lower_bound = h0;
    const auto started = std::chrono::steady_clock::now();
    while (true) {
      std::optional<std::vector<PathStep>> found;
      if (options_.use_heuristic) {
        found = ida(root, h0);
      } else {
        found = bfs(root);
      }
      if (!found) {
        if (limit_hit_) return fail(limit_hit_message_);
        return fail("unsolvable: no plan of at most " + std::to_string(options_.max_steps) +
                    " rounds reaches the goal");
      }
      Plan plan;
      for (const auto& step : *found) plan.steps.push_back(step.skills);
      auto rejected_at = verify(plan, *found);
      if (!rejected_at) {
        result.steps = static_cast<int>(plan.steps.size());
        result.plan = std::move(plan);
        break;
      }
      ++rejections_;
      if (rejections_ > options_.max_simulator_rejections) {
        return fail("the simulator rejected " + std::to_string(rejections_) +
                    " plans of the search; giving up");
      }
      const PathStep& bad = (*found)[static_cast<std::size_t>(*rejected_at)];
      forbidden_.insert({bad.state, step_key(bad.skills)});
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    result.expanded = expanded_;
    result.joint_actions = evaluated_;
    result.simulator_rejections = rejections_;
    result.method = fmt::format(
        "{}: {} rounds{}; {} states expanded, {} joint actions evaluated, {} arm-pair proximity "
        "checks; {} plan{} rejected by the simulator; reference plan verified with execute_plan "
        "(sync); {:.3f} s",
        options_.use_heuristic ? "ida*" : "bfs", result.steps,
        options_.use_heuristic ? fmt::format(" (lower bound at step 0: {})", h0) : "", expanded_,
        evaluated_, rounds_.collision_checks(), rejections_, rejections_ == 1 ? "" : "s", seconds);
    return result;
  }

 private:
  static constexpr std::size_t kDropped = static_cast<std::size_t>(-1);

  /// The key of a state for the transposition table and for merging children: the state itself,
  /// or the smaller of it and its image with the two mobile robots swapped.
  Code key(const Code& c) const {
    if (!swap_mobiles_) return c;
    Code swapped = c;
    const int n = model_.objects();
    std::swap(swapped[static_cast<std::size_t>(n)], swapped[static_cast<std::size_t>(n + 1)]);
    const int a = kOnRobot + model_.mobile_robot(0), b = kOnRobot + model_.mobile_robot(1);
    for (int i = 0; i < n; ++i) {
      auto& slot = swapped[static_cast<std::size_t>(i)];
      if (slot == a) {
        slot = static_cast<std::uint8_t>(b);
      } else if (slot == b) {
        slot = static_cast<std::uint8_t>(a);
      }
    }
    return std::min(c, swapped);
  }

  struct Child {
    Code code;
    int h = 0;
    int work = 0;                           ///< tie-breaker: remaining per-object work
    std::vector<std::vector<int>> actions;  ///< joint actions that lead here
  };

  /// The joint actions worth enumerating for children(c, e, max_h): exactly those whose child
  /// can have a lower bound of at most max_h (the others' children are dropped by children()
  /// anyway). An object that stands directly on a spot or a tray keeps its location when no skill
  /// moves it, so when its placement_bound there exceeds max_h, every action that leaves it
  /// unmoved is dropped: it must move. An arm move that puts it onto a spot, or a transport that
  /// unloads it onto any handover spot of the destination, with a placement_bound above max_h
  /// there, makes every child that contains it dropped: the move is left out. The enumeration
  /// order of the remaining actions is unchanged, so the search is the same one.
  JointChoices filter(const Code& c, const Expansion& e, int max_h) const {
    JointChoices j;
    j.choices = e.choices;
    j.movable.assign(j.choices.size() + 1, 0);
    if (!options_.use_heuristic || !options_.prune_joint_actions || max_h >= kInfinity) return j;
    for (int i = 0; i < model_.objects(); ++i) {
      const int code = c[static_cast<std::size_t>(i)];
      if (!is_object(code) && h_.placement_bound(i, code) > max_h) j.must |= 1u << i;
    }
    for (auto& list : j.choices) {
      std::erase_if(list, [&](int index) {
        const Move& mv = e.moves[static_cast<std::size_t>(index)];
        if (!mv.transport)
          return is_spot(mv.dest) && h_.placement_bound(mv.object, mv.dest) > max_h;
        for (int h : model_.handovers(mv.dest_area)) {
          if (h_.placement_bound(mv.object, h) <= max_h) return false;
        }
        return true;
      });
    }
    for (std::size_t r = j.choices.size(); r-- > 0;) {
      j.movable[r] = j.movable[r + 1];
      for (int index : j.choices[r])
        j.movable[r] |= 1u << e.moves[static_cast<std::size_t>(index)].object;
    }
    return j;
  }

  /// Children of a state (deduplicated), each with its lower bound and the joint actions.
  std::vector<Child> children(const Code& c, const Expansion& e, int max_h) {
    std::vector<Child> out;
    std::unordered_map<Code, std::size_t, CodeHash> index;
    Code child;
    for_each_joint(e, filter(c, e, max_h), [&](const std::vector<int>& action) {
      ++evaluated_;
      if (rounds_.compose(c, e, action, child) != Reject::none) return;
      if (child == c) return;
      const Code k = key(child);
      auto it = index.find(k);
      if (it != index.end()) {
        if (it->second != kDropped) out[it->second].actions.push_back(action);
        return;
      }
      int work = 0;
      const int h = options_.use_heuristic ? h_.evaluate(child, &work) : 0;
      if (h > max_h) {
        index.emplace(k, kDropped);
        return;
      }
      index.emplace(k, out.size());
      out.push_back({child, h, work, {action}});
    });
    return out;
  }

  /// The first joint action to `child` that is allowed and collision-free, if any.
  std::optional<std::vector<int>> usable_action(const Code& from, const Expansion& e,
                                                const Child& child) {
    for (const auto& action : child.actions) {
      if (!forbidden_.empty() && forbidden_.count({from, step_key(to_step(model_, e, action))})) {
        continue;
      }
      if (rounds_.collides(e, action)) continue;
      return action;
    }
    return std::nullopt;
  }

  bool over_limit() {
    // The clock is read every 4096 expansions: cheap, and a few milliseconds late at most.
    const bool out_of_states = expanded_ >= options_.max_expansions;
    const bool out_of_time =
        (expanded_ & 4095) == 0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count() >
            options_.max_seconds;
    if (!out_of_states && !out_of_time) return false;
    limit_hit_ = true;
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
    limit_hit_message_ = fmt::format(
        "search gave up after {:.1f} s / {} states expanded without a verified plan (budget: "
        "{} states, {:.0f} s per trial)",
        seconds, expanded_, options_.max_expansions, options_.max_seconds);
    return true;
  }

  std::optional<std::vector<PathStep>> ida(const Code& root, int h0) {
    for (int bound = h0; bound <= options_.max_steps; ++bound) {
      std::vector<PathStep> path;
      if (dfs(root, 0, bound, path)) return path;
      if (limit_hit_) return std::nullopt;
    }
    return std::nullopt;
  }

  bool dfs(const Code& c, int g, int bound, std::vector<PathStep>& path) {
    if (h_.satisfied(c)) return true;
    const int budget = bound - g;
    const Code k = key(c);
    auto known = tt_.find(k);
    if (known != tt_.end() && known->second >= budget) return false;
    if (budget <= 0 || over_limit()) return false;
    ++expanded_;
    const Expansion e = rounds_.expand(c);
    std::vector<Child> kids = children(c, e, budget - 1);
    std::stable_sort(kids.begin(), kids.end(), [](const Child& a, const Child& b) {
      return a.h != b.h ? a.h < b.h : a.work < b.work;
    });
    for (const Child& kid : kids) {
      auto action = usable_action(c, e, kid);
      if (!action) continue;
      path.push_back({c, to_step(model_, e, *action)});
      if (dfs(kid.code, g + 1, bound, path)) return true;
      path.pop_back();
      if (limit_hit_) return false;
    }
    tt_[k] = std::max(known != tt_.end() ? known->second : 0, budget);
    return false;
  }

  std::optional<std::vector<PathStep>> bfs(const Code& root) {
    struct Parent {
      Code from;
      std::map<std::string, Skill> step;
    };
    std::unordered_map<Code, Parent, CodeHash> parent;
    parent.emplace(root, Parent{root, {}});
    std::vector<Code> frontier{root};
    for (int depth = 0; depth < options_.max_steps && !frontier.empty(); ++depth) {
      std::vector<Code> next;
      for (const Code& c : frontier) {
        if (over_limit()) return std::nullopt;
        ++expanded_;
        const Expansion e = rounds_.expand(c);
        for (const Child& kid : children(c, e, kInfinity)) {
          if (parent.count(kid.code)) continue;
          auto action = usable_action(c, e, kid);
          if (!action) continue;
          parent.emplace(kid.code, Parent{c, to_step(model_, e, *action)});
          if (h_.satisfied(kid.code)) {
            std::vector<PathStep> path;
            for (Code at = kid.code; !(at == root);) {
              const Parent& p = parent.at(at);
              path.push_back({p.from, p.step});
              at = p.from;
            }
            std::reverse(path.begin(), path.end());
            return path;
          }
          next.push_back(kid.code);
        }
      }
      frontier.swap(next);
    }
    return std::nullopt;
  }

  /// Executes the plan in the simulator; the index of the first step where the simulator and the
  /// model disagree, or std::nullopt when the plan succeeds with the goal in exactly its length.
  std::optional<int> verify(const Plan& plan, const std::vector<PathStep>& path) {
    ExecutionResult run = execute_plan(env_, initial_, plan, ExecutionMode::sync);
    if (run.success && evaluate(goal_, env_, run.final_state).satisfied &&
        run.steps == static_cast<int>(plan.steps.size())) {
      return std::nullopt;
    }
    if (run.failure) {
      for (const auto& entry : run.timeline) {
        if (!entry.succeeded) return entry.step - 1;
      }
    }
    // Replay round by round to find where the states part.
    Simulator sim(env_, initial_);
    for (std::size_t i = 0; i < plan.steps.size(); ++i) {
      sim.run_round(plan.steps[i], static_cast<int>(i) + 1);
      const Code expected = i + 1 < path.size() ? path[i + 1].state : Code{};
      if (i + 1 < path.size() && !(model_.encode(sim.state()) == expected)) {
        return static_cast<int>(i);
      }
    }
    return static_cast<int>(plan.steps.size()) - 1;
  }

  struct ForbiddenHash {
    std::size_t operator()(const std::pair<Code, std::string>& k) const {
      return CodeHash{}(k.first) ^ std::hash<std::string>{}(k.second);
    }
  };

  const Environment& env_;
  const WorldState& initial_;
  const Goal& goal_;
  MinStepsOptions options_;
  Model model_;
  RoundModel rounds_;
  Heuristic h_;
  bool swap_mobiles_ = false;
  std::unordered_map<Code, int, CodeHash> tt_;
  std::unordered_set<std::pair<Code, std::string>, ForbiddenHash> forbidden_;
  long expanded_ = 0;
  long evaluated_ = 0;
  int rejections_ = 0;
  bool limit_hit_ = false;
  std::string limit_hit_message_;
  std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
};

}  // namespace

Result<WorldState> predict_sync_round(const Environment& env, const WorldState& state,
                                      const std::map<std::string, Skill>& skills) {
  Model model(env);
  RoundModel rounds(model);
  const Code c = model.encode(state);
  const Expansion e = rounds.expand(c);
  std::vector<int> action;
  for (const auto& [robot, skill] : skills) {
    if (skill.is_idle()) continue;
    const int r = model.robot_index(robot);
    int found = -1;
    for (int index : e.choices[static_cast<std::size_t>(r)]) {
      if (e.moves[static_cast<std::size_t>(index)].skill == skill) found = index;
    }
    if (found < 0) {
      auto why = check_skill_preconditions(env, state, robot, skill);
      return fail(robot + " " + to_string(skill) + ": " +
                  (why ? std::string("not applicable") : why.error().message));
    }
    action.push_back(found);
  }
  std::sort(action.begin(), action.end(), [&](int a, int b) {
    return e.moves[static_cast<std::size_t>(a)].robot < e.moves[static_cast<std::size_t>(b)].robot;
  });
  Code child;
  switch (rounds.compose(c, e, action, child)) {
    case Reject::none:
      break;
    case Reject::interference:
      return fail("two skills of the round interfere (same object, or one's target is moved)");
    case Reject::handover:
      return fail("a handover spot is not free when needed");
    case Reject::tie:
      return fail("two handover events coincide; their order is undefined");
    case Reject::collision:
      return fail("two arms come within the safety distance");
  }
  if (rounds.collides(e, action)) return fail("two arms come within the safety distance");
  return model.decode(child);
}

std::optional<int> min_steps_lower_bound(const Environment& env, const WorldState& state,
                                         const Goal& goal) {
  Model model(env);
  Heuristic h(model, goal);
  const int value = h(model.encode(state));
  if (value >= kInfinity) return std::nullopt;
  return value;
}

Result<MinStepsResult> compute_min_steps(const Environment& env, const WorldState& initial,
                                         const Goal& goal, const MinStepsOptions& options) {
  Search search(env, initial, goal, options);
  return search.run();
}

}  // namespace lipbench
