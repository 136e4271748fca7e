#pragma once
// The reference model's reading of an observation text (docs/observation-format.md): areas and
// spots, robots, and where every object is. It parses text only; it shares no code or types with
// the harness, exactly as a language model would only see the prompt.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "util/result.h"

namespace lipbench::llm::reference {

/// An area with its room and spots; `handovers` lists the spots marked "(handover)".
struct TextArea {
  std::string name;
  std::string room;
  std::vector<std::string> spots;
  std::vector<std::string> handovers;
};

/// A robot as described: an arm (area, allowed colours; empty = any) or a mobile robot.
struct TextRobot {
  std::string name;
  bool arm = true;
  std::string area;
  std::vector<std::string> allowed_colours;  ///< empty: any colour
  double base_x = 0, base_y = 0;
  int capacity = 0;
};

/// Where an object is: on a spot of an area, on (or in) another object, or on a robot.
struct TextLocation {
  enum class Kind { spot, object, robot } kind = Kind::spot;
  std::string area;
  std::string name;  ///< the spot, the supporting object or the robot
  bool operator==(const TextLocation&) const = default;
};

/// An object line: its location and which arms reach and may grasp it.
struct TextObject {
  std::string name;  ///< "red block"
  TextLocation location;
  std::vector<std::string> reachable_by;
  std::vector<std::string> graspable_by;
};

/// The whole described world, in text order.
struct TextWorld {
  std::vector<TextArea> areas;
  std::vector<TextRobot> robots;
  std::vector<TextObject> objects;

  const TextArea* area(const std::string& name) const;
  const TextObject* object(const std::string& name) const;
  TextObject* object(const std::string& name);
  const TextRobot* robot(const std::string& name) const;
  /// The area of an object's stack or of the robot carrying it; empty when unknown.
  std::string area_of(const std::string& object) const;
  /// The object standing directly on a spot, if any.
  std::optional<std::string> at_spot(const std::string& area, const std::string& spot) const;
  /// Objects resting directly on `object`.
  std::vector<std::string> on_top_of(const std::string& object) const;
  /// True when some arm stands at the area.
  bool area_has_arm(const std::string& area) const;
};

/// Parses the observation text. Lines it does not recognise are ignored; a text without the
/// "Objects:" section is an error.
Result<TextWorld> parse_world_text(const std::string& text);

}  // namespace lipbench::llm::reference
