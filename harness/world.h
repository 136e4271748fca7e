#pragma once
// The world model: areas with named spots, objects (blocks and bowls), arm and mobile robots, and
// the mutable state of where every object is. Lengths are metres, speeds m/s, times seconds.

#include <Eigen/Core>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace lipbench {

/// The four object colours of the paper's environments.
enum class Colour { red, blue, yellow, green };
/// Blocks can be stacked and placed in bowls; bowls hold blocks.
enum class ObjectKind { block, bowl };

/// "red", "blue", ... for a colour.
std::string to_string(Colour colour);
/// Parses a colour name; std::nullopt when it is not one of the four.
std::optional<Colour> parse_colour(const std::string& name);
/// "block" or "bowl".
std::string to_string(ObjectKind kind);

/// A named place on an area's surface where one object (or one stack) can stand.
struct Spot {
  std::string name;          ///< e.g. "top left corner", unique within its area
  Eigen::Vector2d position;  ///< world x, y of the spot centre [m]
  bool handover = false;     ///< mobile robots load and unload here
};

/// A table-like surface (living room table, shelf, kitchen counter) in a room.
struct Area {
  std::string name;           ///< e.g. "living room table", unique in the environment
  std::string room;           ///< e.g. "living room", "kitchen"
  double surface_height = 0;  ///< z of the surface [m]
  std::vector<Spot> spots;
};

/// A graspable object; its name is "<colour> <kind>".
struct ObjectSpec {
  Colour colour;
  ObjectKind kind;
  std::string name() const { return to_string(colour) + " " + to_string(kind); }
};

/// A fixed manipulator arm standing at one area.
struct ArmSpec {
  std::string name;                     ///< robot1, robot2, robot3
  std::string area;                     ///< the area it works on
  Eigen::Vector3d base;                 ///< base position [m]
  Eigen::Vector3d home;                 ///< end-effector rest position between skills [m]
  double reach = 1.0;                   ///< horizontal reach radius from the base [m]
  double max_speed = 0.5;               ///< end-effector speed bound [m/s]
  double max_acceleration = 1.0;        ///< end-effector acceleration bound [m/s^2]
  std::vector<Colour> allowed_colours;  ///< colours it may grasp; all four when unconstrained
};

/// A mobile robot that carries objects between areas' handover spots.
struct MobileSpec {
  std::string name;               ///< mobile1, mobile2
  std::string start_area;         ///< where it stands at time 0
  int capacity = 2;               ///< objects its tray holds at once
  double max_speed = 0.8;         ///< base speed bound [m/s]
  double max_acceleration = 0.5;  ///< base acceleration bound [m/s^2]
};

/// An undirected path between two areas that mobile robots drive along.
struct AreaLink {
  std::string from;
  std::string to;
  double length = 0;  ///< path length [m]
};

/// Timing and geometry constants shared by every robot of an environment.
struct PhysicalParameters {
  double block_height = 0.05;     ///< [m]
  double bowl_height = 0.06;      ///< [m]; blocks in a bowl rest 0.01 m above its base
  int bowl_capacity = 4;          ///< blocks one bowl holds
  double grasp_time = 0.5;        ///< dwell to close the gripper [s]
  double release_time = 0.5;      ///< dwell to open the gripper [s]
  double load_time = 1.0;         ///< mobile robot loading or unloading one object [s]
  double safety_distance = 0.12;  ///< two busy arms' end effectors closer than this collide [m]
};

/// A static environment: what exists and where the fixed things are.
struct Environment {
  std::string name;  ///< "A", "B", "C"
  std::vector<Area> areas;
  std::vector<ArmSpec> arms;
  std::vector<MobileSpec> mobiles;
  std::vector<AreaLink> links;
  std::vector<ObjectSpec> objects;
  PhysicalParameters physics;

  /// The area with this name, or nullptr.
  const Area* find_area(const std::string& name) const;
  /// The arm with this name, or nullptr.
  const ArmSpec* find_arm(const std::string& name) const;
  /// The mobile robot with this name, or nullptr.
  const MobileSpec* find_mobile(const std::string& name) const;
  /// The object with this name, or nullptr.
  const ObjectSpec* find_object(const std::string& name) const;
  /// Names of all robots, arms first, in declaration order.
  std::vector<std::string> robot_names() const;
  /// Shortest driving distance between two areas [m]; std::nullopt when not connected.
  std::optional<double> travel_distance(const std::string& from, const std::string& to) const;
};

/// Where an object is: on a spot, on (or in) another object, or on a robot.
struct OnSpot {
  std::string area;
  std::string spot;
  bool operator==(const OnSpot&) const = default;
};
struct OnObject {
  std::string support;  ///< a block (stacked on it) or a bowl (inside it)
  bool operator==(const OnObject&) const = default;
};
struct OnRobot {
  std::string robot;  ///< held by an arm mid-skill, or on a mobile robot's tray
  bool operator==(const OnRobot&) const = default;
};
using Location = std::variant<OnSpot, OnObject, OnRobot>;

/// The mutable state: object locations and mobile robot positions. Value type.
struct WorldState {
  std::map<std::string, Location> objects;         ///< every object of the environment
  std::map<std::string, std::string> mobile_area;  ///< mobile robot -> area it stands at

  bool operator==(const WorldState&) const = default;

  /// Objects resting directly on `object` (stacked on a block, or inside a bowl).
  std::vector<std::string> objects_on(const std::string& object) const;
  /// True when nothing rests on the object.
  bool is_clear(const std::string& object) const;
  /// The object standing directly on the spot (the bottom of its stack), if any.
  std::optional<std::string> object_at_spot(const std::string& area, const std::string& spot) const;
  /// The spot at the bottom of the object's stack; std::nullopt when it is on a robot.
  std::optional<OnSpot> base_spot(const std::string& object) const;
  /// Objects on the robot (an arm's held object or a mobile robot's tray).
  std::vector<std::string> objects_on_robot(const std::string& robot) const;
  /// Objects from the bottom of the object's stack up to the object itself.
  std::vector<std::string> stack_below(const std::string& object) const;
};

/// Human-readable location, e.g. "on living room table, top left corner", "on red block",
/// "in green bowl", "on mobile1".
std::string describe_location(const Environment& env, const WorldState& state,
                              const Location& location);

/// Geometry derived from the environment and a state.
class Geometry {
 public:
  explicit Geometry(const Environment& env) : env_(env) {}

  /// World position of a spot's surface centre; throws std::out_of_range for unknown names.
  Eigen::Vector3d spot_position(const std::string& area, const std::string& spot) const;
  /// Position of the object's top centre; std::nullopt when it is on a robot.
  std::optional<Eigen::Vector3d> object_top(const WorldState& state,
                                            const std::string& object) const;
  /// Position of the object's bottom centre; std::nullopt when it is on a robot.
  std::optional<Eigen::Vector3d> object_bottom(const WorldState& state,
                                               const std::string& object) const;
  /// Height of an object [m].
  double height(const std::string& object) const;
  /// The area an object is in: that of its stack's spot, or of the mobile robot carrying it.
  std::optional<std::string> object_area(const WorldState& state, const std::string& object) const;
  /// True when the arm's base is within reach (horizontally) of the point and it is in its area.
  bool arm_reaches(const ArmSpec& arm, const std::string& area, const Eigen::Vector3d& point) const;

 private:
  const Environment& env_;
};

}  // namespace lipbench
