#pragma once
// The reference model's reading of an observation text (docs/observation-format.md): areas and
// spots, robots, and where every object is. It parses text only; it shares no code or types with
// the harness, exactly as a language model would only see the prompt.

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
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
  double reach = 0;  ///< an arm's reach [m]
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

/// The fields of a robot-arm line "- NAME: robot arm at the AREA, base at (X, Y) m, reach D m"
/// and `after_reach` (views into the line), and where the text after `after_reach` starts.
struct ArmLine {
  std::string_view name, area, base_x, base_y;
  std::size_t rest = 0;
  std::string_view reach;
  /// The arm as a TextRobot (base and reach in m; allowed colours left empty, for the caller to
  /// read).
  TextRobot robot() const {
    return TextRobot{std::string(name),
                     true,
                     std::string(area),
                     {},
                     std::stod(std::string(base_x)),
                     std::stod(std::string(base_y)),
                     0,
                     std::stod(std::string(reach))};
  }
};

/// Reads a robot-arm line whose text after `after_reach` satisfies `rest_reads(position)`; each
/// part is as long as the rest allows (the area runs to the last ", base at (" that fits), as a
/// greedy regular expression reads it. std::nullopt for any other line.
std::optional<ArmLine> read_arm_line(std::string_view line, std::string_view after_reach,
                                     const std::function<bool(std::size_t)>& rest_reads);

/// Parses the observation text. Lines it does not recognise are ignored; a text without the
/// "Objects:" section is an error.
Result<TextWorld> parse_world_text(const std::string& text);

/// The things an observation text lists, the measure of its size for context_load: the spots of
/// every area line (its handover spots among them), the lines of its Robots section and those of
/// its Objects section. Counted from the text, not from what parse_world_text understands of it:
/// a RoCo speaker's private view, whose other arms' lines say no colours, lists as many things as
/// the full observation of the same state.
std::size_t world_entities(std::string_view observation);

}  // namespace lipbench::llm::reference
