#pragma once
// The minimal-step search's compact world state: a state code per world state, and the
// environment indexed by number (Model). Internal to scenarios/min_steps.cpp and its parts.

#include <array>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "harness/world.h"

namespace lipbench::min_steps_detail {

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

inline bool is_spot(int code) { return code < kOnObject; }
inline bool is_object(int code) { return code >= kOnObject && code < kOnRobot; }
inline bool is_robot(int code) { return code >= kOnRobot; }

struct SpotInfo {
  int area = 0;
  std::string name;
  bool handover = false;
};

/// The environment indexed for the search: objects, spots, areas and robots by number.
class Model {
 public:
  explicit Model(const Environment& env);

  const Environment& env() const { return env_; }
  int objects() const { return static_cast<int>(names_.size()); }
  int mobiles() const { return static_cast<int>(env_.mobiles.size()); }
  int arms() const { return static_cast<int>(env_.arms.size()); }
  int areas() const { return static_cast<int>(areas_.size()); }
  const std::string& object_name(int i) const { return names_[static_cast<std::size_t>(i)]; }
  const ObjectSpec& spec(int i) const { return *specs_[static_cast<std::size_t>(i)]; }
  const SpotInfo& spot(int code) const { return spots_[static_cast<std::size_t>(code)]; }
  int spot_count() const { return static_cast<int>(spots_.size()); }
  const std::vector<int>& area_spots(int a) const;
  const std::vector<int>& handovers(int a) const;
  const std::string& area_name(int a) const { return areas_[static_cast<std::size_t>(a)]; }
  const std::string& robot_name(int r) const { return robots_[static_cast<std::size_t>(r)]; }
  int robot_count() const { return static_cast<int>(robots_.size()); }
  /// The area an arm works on; -1 for mobile robots.
  int arm_area(int r) const { return robot_area_[static_cast<std::size_t>(r)]; }
  const ArmSpec& arm(int r) const { return env_.arms[static_cast<std::size_t>(r)]; }
  int mobile_robot(int k) const { return arms() + k; }

  int area_index(const std::string& name) const;
  int object_index(const std::string& name) const;
  int robot_index(const std::string& name) const;
  int spot_code(const std::string& area, const std::string& spot) const;
  int location_code(const Location& where) const;
  Location location(int code) const;

  Code encode(const WorldState& state) const;
  WorldState decode(const Code& c) const;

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

}  // namespace lipbench::min_steps_detail
