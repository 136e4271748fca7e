#pragma once
// The world's own names in the reading's patterns (docs/reference-model.md, "Fifteenth round:
// names from the world"): the areas and rooms an instruction may name are those of the world the
// prompt describes, never those of the shipped environments. Internal to llm_backends/reference.

#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "llm_backends/reference/world_text.h"
#include "util/regex.h"

namespace lipbench::llm::reference::reading {

/// How an instruction may name the world's areas with the spots of the table grid (its "grid
/// areas"; a shelf of handover spots is not one) and their rooms, as regex alternatives.
struct WorldNames {
  /// The grid areas' names, longest first, then each one's last word where it names that area
  /// alone among all the world's areas ("counter"); regex-escaped and joined by '|'. A pattern
  /// that never matches when the world has no grid area.
  std::string areas;
  /// The short names alone: those last words, and the names of one word.
  std::string last;
  /// As `areas`, over every area of the world (a shelf of handover spots too).
  std::string all;
  /// The rooms of the world's areas, longest first, escaped and joined (never matches when none).
  std::string rooms;
  /// The names of the world's robots, longest first, escaped and joined (never matches when none).
  std::string robots;
  /// The alternatives above, joined: what a NamedPattern's compiled patterns are kept by.
  std::string key;
};

/// The names of the world (WorldNames); cheap, a few strings per area.
WorldNames world_names(const TextWorld& world);

/// The side of an area its arms stand at ("bottom", "top", "left", "right"), from the bases of
/// the arms that serve the area: each arm's side is the axis of its larger offset from the
/// world's origin, taken as the area's centre only when every such arm stands within its reach of
/// it (the prompt gives no area positions; an area off the origin, as a second room's counter,
/// has no side said). Empty when the area has no arm, the arms stand on different sides, or the
/// area lies off the origin.
std::string arms_side(const TextWorld& world, const std::string& area);

/// The side every grid area with arms shares (arms_side), or empty when they differ, one has
/// none, or no grid area has arms: where the robots stand when the text names no area.
std::string arms_side(const TextWorld& world);

/// True when the area has a spot of the 3 x 3 table grid (a shelf of handover spots has none).
bool is_grid_area(const TextArea& area);

/// True when the text ends with the last word of a grid area's name or of its room's, and a space
/// ("... the table ", "... in the kitchen ").
bool ends_with_area_word(const std::string& text, const TextWorld& world);

/// The first "<corner|side|middle|handover> of the W" of the text whose W names an area of the
/// world without spots of the grid ("the top left corner of the shelf" of handover spots; any
/// area may have a handover), or
/// a room of it before another noun ("the middle of the kitchen table" where the kitchen has a
/// counter), as "corner of the shelf"; empty when there is none. Other words after "of the" are
/// left to the rest of the reading (absent_place_noun refuses the nouns of other worlds' areas).
std::string absent_area_phrase(const std::string& text, const TextWorld& world);

/// The first "the [W] N" of the text whose N is a noun of furniture or rooms the reading's
/// patterns once took for granted ("table", "counter", "kitchen", "shelf") and which is no part
/// of a name of the world's areas or rooms there ("the kitchen" in a world of one room, "the
/// counter" in one of a workbench), as "the kitchen counter"; empty when there is none. Such a
/// phrase names nothing in the world: not understood, never read as some other place.
std::string absent_place_noun(const std::string& text, const TextWorld& world);

/// A pattern that holds the world's names: "{areas}", "{last}", "{all}", "{rooms}" and
/// "{robots}" in its text stand for WorldNames' alternatives. Compiled once per distinct set of
/// names, on first use (thread-safe; the compiled patterns live as long as this object).
class NamedPattern {
 public:
  explicit NamedPattern(std::string pattern) : pattern_(std::move(pattern)) {}

  /// The pattern with `names` in it.
  const Regex& operator()(const WorldNames& names) const;

 private:
  std::string pattern_;
  mutable std::mutex mutex_;
  mutable std::map<std::string, std::unique_ptr<const Regex>> compiled_;
};

}  // namespace lipbench::llm::reference::reading
