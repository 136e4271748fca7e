// Places and areas said by the robots (docs/reference-model.md, "Sixteenth round: places and
// people relative to robots"): the corner or side nearest a robot, across the table from it or
// farthest from it, the spot between two arms, the area a robot works at ("where robot3 works",
// "robot3's area", "the table robot1 and robot2 share", "its counter" after a robot), a robot
// named by its room ("the kitchen robot"), and a robot addressed ("robot1, put ..."). Read from
// the arms' bases in the world the prompt describes and the areas' grid; a place that is not one
// spot (a tie, an arm off the grid, a mobile robot) is marked ungrounded: not understood.

#include <algorithm>
#include <cctype>
#include <cmath>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "llm_backends/reference/instruction_names.h"
#include "llm_backends/reference/instruction_parts.h"

namespace lipbench::llm::reference::reading {
namespace {

/// Offsets below this [m] are on an axis: a base at x = 0 is neither left nor right.
constexpr double kOnAxis = 1e-6;

int sign_of(double v) { return v < -kOnAxis ? -1 : v > kOnAxis ? 1 : 0; }

/// The robot of that name when it is an arm at a grid area centred at the world's origin (it
/// stands within its reach of the origin, as arms_side takes it: the prompt gives no area
/// positions); nullptr for a mobile robot, a robot the world lacks, or an arm off the origin.
const TextRobot* standing_arm(const TextWorld& world, const std::string& name) {
  const TextRobot* robot = world.robot(name);
  if (!robot || !robot->arm) return nullptr;
  const TextArea* area = world.area(robot->area);
  if (!area || !is_grid_area(*area)) return nullptr;
  if (std::hypot(robot->base_x, robot->base_y) > robot->reach) return nullptr;
  return robot;
}

/// How a place relates to a robot: the one nearest it, the one across the table from it (the
/// same side of the table's other half, seen from the robot), the one farthest from it.
enum class Toward { nearest, across, farthest };

/// The relation words after normalization ("in front of" is "below", "near" is "bottom").
Toward toward_of(const std::string& words) {
  for (const char* w : {"across", "opposite"})
    if (words.find(w) != std::string::npos) return Toward::across;
  for (const char* w : {"farthest", "furthest", "away", "most distant"})
    if (words.find(w) != std::string::npos) return Toward::farthest;
  return Toward::nearest;
}

/// The spot of a kind ("corner", "side") that relates so to the robot, or empty where that is not
/// one spot: a base on an axis has no nearest corner; one as far along x as along y no side.
std::string spot_by_robot(const TextRobot& robot, const std::string& kind, Toward toward) {
  const int sx = sign_of(robot.base_x), sy = sign_of(robot.base_y);
  const double ax = std::abs(robot.base_x), ay = std::abs(robot.base_y);
  // The axis the robot faces the area along: that of its larger offset.
  const int axis = ay > ax + kOnAxis ? 'y' : ax > ay + kOnAxis ? 'x' : 0;
  if (kind == "corner") {
    if (sx == 0 || sy == 0) return "";
    if (toward == Toward::nearest) return spot_at(sx, sy);
    if (toward == Toward::farthest) return spot_at(-sx, -sy);
    if (axis == 0) return "";
    return axis == 'y' ? spot_at(sx, -sy) : spot_at(-sx, sy);
  }
  if (kind == "side") {
    if (axis == 0) return "";
    const int flip = toward == Toward::nearest ? 1 : -1;
    return axis == 'y' ? spot_at(0, flip * sy) : spot_at(flip * sx, 0);
  }
  return "";
}

/// True when every word of `said` ("left", "top left", "") is a word of the spot's name.
bool says_part_of(const std::string& said, const std::string& spot) {
  std::size_t at = 0;
  while (at < said.size()) {
    const std::size_t end = std::min(said.find(' ', at), said.size());
    if (end > at && !names_spot(spot, said.substr(at, end - at))) return false;
    at = end + 1;
  }
  return true;
}

/// The spot named "the <kind>" with the area of the robots, as the grammar reads it.
std::string spot_of_area(const std::string& spot, const std::string& area) {
  return "the " + spot + " of the " + area;
}

/// The relations to a robot a place may be said by (normalized words).
const std::string kNearRobot =
    "nearest(?: to)?|closest(?: to)?|next to|beside|below|bottom|facing|in front of|"
    "(?:on|at) the side of";
const std::string kAcrossRobot =
    "across(?: the (?:{last}|top))? from|(?:diagonally )?opposite(?: to| from| of)?|"
    "farthest from|furthest from|(?:top )?away from|most distant from|facing away from";

/// "the corner nearest robot2", "the left corner, the one across the table from robot1", "the
/// top side, which is farthest from robot3": the spot of the kind said, from the robot's base.
/// The words said before the kind ("left", "bottom") must name a part of that spot, the area
/// said must be the robot's; otherwise, and where the place is not one spot, not understood.
std::string resolve_spots_by_robot(std::string s, const TextWorld& world, const WorldNames& names) {
  static const NamedPattern place(
      "\\bthe ((?:(?:top|bottom) )?(?:(?:left|right) )?)(corner|side|edge|spot|place|position|one)"
      "((?: of the (?:{areas}))?),? (?:(?:the one|one|which is|that is|that lies|lying|that "
      "sits|sitting|the one that is) )?(?:right |just |directly |immediately |closest |nearest "
      ")?(" +
      kNearRobot + "|" + kAcrossRobot + ") (?:the )?({robots})\\b");
  std::smatch m;
  for (int guard = 0; guard < 6 && std::regex_search(s, m, place(names)); ++guard) {
    const TextRobot* robot = standing_arm(world, m[5].str());
    std::string kind = m[2].str() == "edge" ? "side" : m[2].str();
    // "the one", "the spot": a corner or a side as the words before say; none said: not known.
    const std::string said = trimmed(m[1].str());
    if (kind != "corner" && kind != "side") {
      const bool both = said.find(' ') != std::string::npos;
      kind = both ? "corner" : "";
    }
    std::string spot =
        robot && !kind.empty() ? spot_by_robot(*robot, kind, toward_of(m[4].str())) : std::string();
    const std::string area =
        m[3].matched && m[3].length() > 0
            ? area_named(world, m[3].str().substr(std::string(" of the ").size()))
            : std::string();
    if (!spot.empty() && (!says_part_of(said, spot) || (!area.empty() && area != robot->area)))
      spot.clear();
    s = m.prefix().str() + (spot.empty() ? ungrounded(m.str()) : spot_of_area(spot, robot->area)) +
        m.suffix().str();
  }
  return s;
}

/// "the corner nearest the robots", "the left corner nearest the robots", "the corner across from
/// the arm": the one corner that the arms of the area said (else of every grid area) give and the
/// words before it fit, where each arm stands at the origin; "the robot", "the arm" only where
/// there is one. Arms that give different corners (A's two arms at the bottom left and bottom
/// right), an arm off the origin, none: not understood. (Sides by "the robots"
/// are resolve_robot_sides'.)
std::string resolve_corners_by_the_robots(std::string s, const TextWorld& world,
                                          const WorldNames& names) {
  if (!contains_any(s, {" robot", " arm"})) return s;
  static const NamedPattern place(
      "\\bthe ((?:(?:top|bottom) )?(?:(?:left|right) )?)corner((?: of the ({areas}))?),? "
      "(?:(?:the one|one|which is|that is|the one that is) )?(?:right |just |directly "
      "|immediately )?(" +
      kNearRobot + "|" + kAcrossRobot + ") the (robots|arms|robot arms|robot|arm)\\b");
  std::smatch m;
  for (int guard = 0; guard < 4 && std::regex_search(s, m, place(names)); ++guard) {
    const std::string area = m[3].matched ? area_named(world, m[3].str()) : "";
    std::set<std::string> corners;
    std::string at;
    int arms = 0;
    bool all_stand = true;
    for (const auto& r : world.robots) {
      const TextArea* a = world.area(r.area);
      if (!r.arm || !a || !is_grid_area(*a) || (!area.empty() && r.area != area)) continue;
      ++arms;
      const TextRobot* standing = standing_arm(world, r.name);
      if (!standing) {
        all_stand = false;
        continue;
      }
      // The words said before the corner narrow it ("the left corner nearest the robots").
      const std::string corner = spot_by_robot(*standing, "corner", toward_of(m[4].str()));
      if (corner.empty()) all_stand = false;
      if (says_part_of(m[1].str(), corner)) corners.insert(corner);
      at = r.area;
    }
    const bool one = m[5] == "robot" || m[5] == "arm";
    const std::string spot =
        all_stand && corners.size() == 1 && (!one || arms == 1) ? *corners.begin() : "";
    s = m.prefix().str() + (spot.empty() ? ungrounded(m.str()) : spot_of_area(spot, at)) +
        m.suffix().str();
  }
  return s;
}

/// The arms a phrase of "between" names: two robots by name, or "the two arms" (the world's two
/// standing arms, or those of the area said); empty unless they are two arms that stand at one
/// grid area centred at the origin.
std::vector<const TextRobot*> arms_between(const TextWorld& world, const std::ssub_match& first,
                                           const std::ssub_match& second, const std::string& area) {
  std::vector<const TextRobot*> arms;
  if (first.matched) {
    arms = {standing_arm(world, first.str()), standing_arm(world, second.str())};
  } else {
    for (const auto& r : world.robots) {
      if (r.arm && (area.empty() || r.area == area)) arms.push_back(standing_arm(world, r.name));
    }
  }
  if (arms.size() != 2 || !arms[0] || !arms[1] || arms[0] == arms[1] ||
      arms[0]->area != arms[1]->area)
    return {};
  return arms;
}

/// The spot of the grid between two arms: the side both stand at, where the middle of their
/// bases lies on the axis through that side ("the bottom side" between arms at the bottom left
/// and the bottom right); the middle, where they stand at opposite sides on one line through the
/// origin; empty otherwise (which spot of the side is not known without the grid's size).
std::string spot_between(const TextRobot& a, const TextRobot& b) {
  const std::string side_a = spot_by_robot(a, "side", Toward::nearest);
  const std::string side_b = spot_by_robot(b, "side", Toward::nearest);
  const auto ga = grid_of(side_a), gb = grid_of(side_b);
  if (!ga || !gb) return "";
  const double mx = (a.base_x + b.base_x) / 2, my = (a.base_y + b.base_y) / 2;
  if (side_a == side_b) return sign_of(ga->x != 0 ? my : mx) == 0 ? side_a : "";
  if (ga->x == -gb->x && ga->y == -gb->y)
    return sign_of(mx) == 0 && sign_of(my) == 0 ? "middle" : "";
  return "";
}

/// "the bottom side, right between the two arms", "the spot between robot1 and robot2", "put it
/// right between the arms": the spot of the grid at the middle of the two arms' bases (the bottom
/// side where both stand at the bottom; the middle where they face each other). A kind said
/// (corner, side) or words before it must fit that spot; otherwise not understood.
std::string resolve_between_arms(std::string s, const TextWorld& world, const WorldNames& names) {
  if (!contains_any(s, {"between"})) return s;
  static const NamedPattern between(
      "(?:\\bthe ((?:(?:top|bottom|left|right) )?)(corner|side|spot|place|position|one|middle)"
      "((?: of the (?:{areas}))?),? (?:(?:the one|one|which is|that is|that lies|lying|that "
      "sits|sitting) )?|\\b(on |in |at |to )?)(?:right |just |directly |exactly |halfway |midway "
      ")?(?:in )?between (?:(?:the )?(?:two |both )?(?:robot )?(?:arms|robots)(?: of the "
      "({areas}))?|({robots}) and ({robots}))\\b");
  std::smatch m;
  for (int guard = 0; guard < 4 && std::regex_search(s, m, between(names)); ++guard) {
    const std::string area_said =
        m[3].length() > 0 ? area_named(world, m[3].str().substr(std::string(" of the ").size()))
        : m[5].matched    ? area_named(world, m[5].str())
                          : std::string();
    const auto arms = arms_between(world, m[6], m[7], area_said);
    std::string spot;
    if (!arms.empty() && (area_said.empty() || area_said == arms[0]->area)) {
      spot = spot_between(*arms[0], *arms[1]);
      const std::string kind = m[2].str();
      if (const auto g = grid_of(spot);
          g && (((kind == "corner" || kind == "side") && !is_kind(kind, *g)) ||
                (kind == "middle" && spot != "middle") || !says_part_of(m[1].str(), spot)))
        spot.clear();
    }
    const std::string with =
        spot.empty()   ? ungrounded(m.str())
        : m[2].matched ? spot_of_area(spot, arms[0]->area)
                       : (m[4].matched ? m[4].str() : "on ") + spot_of_area(spot, arms[0]->area);
    s = m.prefix().str() + with + m.suffix().str();
  }
  return s;
}

/// "the kitchen robot", "the kitchen arm": the only arm of an area of that room, by its name (the
/// rest of the reading reads places by robot names); a room of no arm or of several: not
/// understood.
std::string resolve_robots_by_room(std::string s, const TextWorld& world, const WorldNames& names) {
  if (!contains_any(s, {" robot", " arm"})) return s;
  static const NamedPattern by_room("\\bthe ({rooms}|{areas}) (?:robot arm|robot|arm)(?!s)\\b");
  std::smatch m;
  for (int guard = 0; guard < 4 && std::regex_search(s, m, by_room(names)); ++guard) {
    const std::string said = m[1].str();
    const std::string area = area_named(world, said);
    std::string only;
    int count = 0;
    for (const auto& r : world.robots) {
      const TextArea* a = world.area(r.area);
      if (!r.arm || !a || (a->room != said && a->name != area)) continue;
      only = r.name;
      ++count;
    }
    s = m.prefix().str() + (count == 1 ? only : ungrounded(m.str())) + m.suffix().str();
  }
  return s;
}

/// True when every arm of the world stands at one area: there a robot's area as a whole place
/// ("where robot2 is", "in robot2's area") is where every block already is, and the writer means
/// a spot by the robot, which the phrase does not name.
bool one_work_area(const TextWorld& world) {
  std::string area;
  for (const auto& r : world.robots) {
    if (!r.arm) continue;
    if (!area.empty() && r.area != area) return false;
    area = r.area;
  }
  return true;
}

/// The area a robot works at where it is an arm at a grid area; empty otherwise.
std::string area_of_arm(const TextWorld& world, const std::string& name) {
  const TextRobot* robot = world.robot(name);
  if (!robot || !robot->arm) return "";
  const TextArea* area = world.area(robot->area);
  return area && is_grid_area(*area) ? area->name : "";
}

/// Words for a robot's place of work ("robot3's area").
const std::set<std::string> kWorkWords{"area",         "workspace", "work area",   "working area",
                                       "work surface", "station",   "workstation", "zone",
                                       "space",        "surface"};

/// True when the word ("table", "counter", "kitchen counter", "area") may name the area: one of
/// the words for a robot's place of work, or a name of that area.
bool names_work_area(const TextWorld& world, const std::string& word, const std::string& area) {
  return kWorkWords.count(word) || area_named(world, word) == area;
}

/// A part of an area said by a robot: "robot1's half of the table", "the part of the table where
/// robot1 is", "the half nearest robot2". A half (part, section, quarter) holds several spots,
/// and which is not said: not understood (was the robot's whole area, silently).
std::string mark_parts_by_robot(std::string s, const WorldNames& names) {
  if (!contains_any(s,
                    {"half", "halves", "part", "portion", "section", "quarter", "region", "zone"}))
    return s;
  static const NamedPattern part(
      "\\b(?:the )?(?:{robots}) ?'s? (?:own )?(?:half|halves|part|portion|section|quarter|region|"
      "zone)\\b(?: of the [a-z]+(?: [a-z]+){0,2})?|\\bthe (?:[a-z]+ )?(?:half|part|portion|"
      "section|quarter|region|zone)\\b[^.;,]*?\\b(?:{robots})\\b");
  std::smatch m;
  if (std::regex_search(s, m, part(names)))
    s = m.prefix().str() + ungrounded(m.str()) + m.suffix().str();
  return s;
}

/// Areas said by their robots: "where robot3 works" (on that area; with the spot said after it,
/// "where robot3 works, in the middle of its counter", that spot of the area), "robot3's area",
/// "robot1's table", "the area of robot3", "the table robot1 and robot2 share", and "its
/// counter" after a robot was named; each as "the <area>". A robot that works at no grid area
/// (a mobile robot), robots of different areas, or an area word that names another area: not
/// understood.
std::string resolve_areas_by_robot(std::string s, const TextWorld& world, const WorldNames& names) {
  // "its counter", "their table" after a robot was named: the area of the latest robot named
  // before it, where the word names that area (else left: the possessive is not understood).
  if (contains_any(s, {"its ", "their "})) {
    static const NamedPattern robot_named("\\b({robots})\\b");
    static const Regex possessive(R"(\b(its|their) ([a-z]+(?: [a-z]+)?)\b)");
    std::string out;
    std::size_t from = 0;
    for (RegexIterator it(s.begin(), s.end(), possessive), e; it != e; ++it) {
      const auto at = static_cast<std::size_t>(it->position());
      if (at < from) continue;
      const std::string before = s.substr(0, at);
      std::string latest;
      for (RegexIterator r(before.begin(), before.end(), robot_named(names)), re; r != re; ++r)
        latest = r->str(1);
      if (latest.empty()) continue;
      const std::string area = area_of_arm(world, latest);
      std::string word = (*it)[2].str();
      if (area.empty()) continue;
      if (!names_work_area(world, word, area)) {
        word = word.substr(0, word.find(' '));
        if (!names_work_area(world, word, area)) continue;
      }
      out += s.substr(from, at - from) + "the " + area;
      from = at + (*it)[1].length() + 1 + word.size();
    }
    out += s.substr(from);
    s = std::move(out);
  }
  // "where robot3 works[, in the middle of its counter]".
  static const NamedPattern where_works(
      "\\b(?:(?:over|right|up|out|back|down) )?(?:(?:at|to|on|in|onto|into|by) )?where "
      "({robots}) (?:works|is working|operates|stands|sits|is stationed|is(?! [a-z]+ing\\b)|lives|"
      "does its work|is based)\\b(?:,? (?:on|in|at) the (" +
      kSpotAlternatives + ")(?: of (?:its|the|the robot's) ([a-z]+(?: [a-z]+)?))?\\b)?");
  std::smatch m;
  for (int guard = 0; guard < 4 && std::regex_search(s, m, where_works(names)); ++guard) {
    const std::string area = area_of_arm(world, m[1].str());
    const bool fits = !area.empty() &&
                      (!m[3].matched || names_work_area(world, m[3].str(), area)) &&
                      (m[2].matched || !one_work_area(world));
    const std::string with = !fits          ? ungrounded(m.str())
                             : m[2].matched ? "on " + spot_of_area(m[2].str(), area)
                                            : "on the " + area;
    s = m.prefix().str() + with + m.suffix().str();
  }
  // "robot3's area", "robot1's table", "robot3's own kitchen counter", "the area of robot3".
  static const NamedPattern possessed(
      "\\b(?:the )?({robots}) ?'s? (?:own )?|\\bthe (?:area|workspace|work area|station|"
      "workstation|zone) of ({robots})\\b");
  // What may follow the possessive: a word of a place of work, or a name of an area.
  std::vector<std::string> heads(kWorkWords.begin(), kWorkWords.end());
  for (const auto& a : world.areas) {
    heads.push_back(a.name);
    heads.push_back(a.name.substr(a.name.rfind(' ') + 1));
  }
  std::sort(heads.begin(), heads.end(),
            [](const std::string& a, const std::string& b) { return a.size() > b.size(); });
  std::string out;
  std::size_t from = 0;
  for (RegexIterator it(s.begin(), s.end(), possessed(names)), e; it != e; ++it) {
    const auto& p = *it;
    const auto at = static_cast<std::size_t>(p.position());
    if (at < from) continue;
    std::size_t end = at + static_cast<std::size_t>(p.length());
    std::string word;
    if (p[1].matched) {
      for (const auto& head : heads) {
        if (s.compare(end, head.size(), head) == 0 &&
            (end + head.size() == s.size() ||
             !std::isalpha(static_cast<unsigned char>(s[end + head.size()])))) {
          word = head;
          break;
        }
      }
      if (word.empty()) continue;
      end += word.size();
    }
    const std::string robot = p[1].matched ? p[1].str() : p[2].str();
    const std::string area = area_of_arm(world, robot);
    out += s.substr(from, at - from);
    // The area as a whole place, not the area of a spot said before it ("the middle of robot1's
    // table"), in a world with one work area: not understood (one_work_area).
    const bool whole_place = !std::string_view(s).substr(0, at).ends_with("of ");
    out += !area.empty() && (word.empty() || names_work_area(world, word, area)) &&
                   !(whole_place && one_work_area(world))
               ? "the " + area
               : ungrounded(s.substr(at, end - at));
    from = end;
  }
  out += s.substr(from);
  s = std::move(out);
  // "the table robot1 and robot2 share", "the counter that robot3 works at".
  static const NamedPattern shared(
      "\\bthe ([a-z]+(?: (?!that\\b|which\\b)[a-z]+)?) (?:that |which )?(({robots})(?:(?:,| and|, "
      "and) (?:{robots}))*) "
      "(?:share|shares|use|uses|work at|works at|work on|works on|stand at|stands at|operate "
      "at|operates at|serve|serves|are at|is at)\\b");
  for (auto start = s.cbegin(); std::regex_search(start, s.cend(), m, shared(names));) {
    // Words that name no place of work ("the red block robot1 uses") are left to the reading.
    const std::string word = m[1].str();
    if (!kWorkWords.count(word) && area_named(world, word).empty()) {
      start = m[0].second;
      continue;
    }
    std::string area;
    bool one = true;
    static const Regex robot_name(R"([a-z_]+[0-9]*)");
    for (RegexIterator it(m[2].first, m[2].second, robot_name), e; it != e; ++it) {
      if (it->str() == "and") continue;
      const std::string own = area_of_arm(world, it->str());
      if (own.empty() || (!area.empty() && own != area)) one = false;
      area = own;
    }
    const bool fits = one && !area.empty() && names_work_area(world, word, area);
    const std::string with = fits ? "the " + area : ungrounded(m.str());
    const auto at = m[0].first - s.cbegin();
    s = std::string(s.cbegin(), m[0].first) + with + std::string(m[0].second, s.cend());
    start = s.cbegin() + at + static_cast<long>(with.size());
  }
  return s;
}

/// "robot1's side", "the side of robot1": the side the robot stands at, where it is that
/// robot's alone (no other arm of its area stands at it); "robot1's corner": the corner nearest
/// it. Otherwise not understood.
std::string resolve_sides_of_a_robot(std::string s, const TextWorld& world,
                                     const WorldNames& names) {
  static const NamedPattern side_of(
      "\\b(?:the )?({robots}) ?'s? (?:own )?(side|edge|corner|end)\\b|\\bthe "
      "(side|edge|corner|end) "
      "of ({robots})\\b");
  // A side or corner of a robot said with a direction ("robot2's left side", "the right side
  // of robot1", "robot1's top left corner"): the robot's own left or the table's is not known,
  // nor which spot is near that side of the robot (was the table's side, silently).
  static const NamedPattern directed(
      "\\b(?:the )?(?:{robots}) ?'s? (?:own )?(?:(?:very|far|top|bottom|left|right|front|back|"
      "near|upper|lower)[ -])+(?:hand )?(?:side|edge|corner|end|half|part)s?\\b|\\bthe "
      "(?:(?:very|far|top|bottom|left|right|front|back|near|upper|lower)[ -])+(?:hand )?(?:side|"
      "edge|corner|end|half|part)s? of (?:the )?(?:{robots})\\b");
  std::smatch m;
  if (std::regex_search(s, m, directed(names)))
    s = m.prefix().str() + ungrounded(m.str()) + m.suffix().str();
  for (int guard = 0; guard < 4 && std::regex_search(s, m, side_of(names)); ++guard) {
    const std::string name = m[1].matched ? m[1].str() : m[4].str();
    const std::string head = m[1].matched ? m[2].str() : m[3].str();
    const TextRobot* robot = standing_arm(world, name);
    std::string spot;
    if (robot && head == "corner") spot = spot_by_robot(*robot, "corner", Toward::nearest);
    if (robot && head != "corner") {
      spot = spot_by_robot(*robot, "side", Toward::nearest);
      for (const auto& r : world.robots) {
        const TextRobot* other = r.name == name ? nullptr : standing_arm(world, r.name);
        if (other && other->area == robot->area &&
            spot_by_robot(*other, "side", Toward::nearest) == spot)
          spot.clear();
      }
    }
    s = m.prefix().str() + (spot.empty() ? ungrounded(m.str()) : spot_of_area(spot, robot->area)) +
        m.suffix().str();
  }
  return s;
}

/// A relation to a robot left after the places above ("put it right below robot1", "across the
/// table from robot2" with no corner or side said): which spot is not known.
std::string mark_places_by_robot_left(std::string s, const WorldNames& names) {
  static const NamedPattern left("(?:\\b(?:right |just |directly |immediately )?(?:" + kNearRobot +
                                 "|" + kAcrossRobot + ")) (?:the )?({robots})\\b");
  std::smatch m;
  if (std::regex_search(s, m, left(names)))
    s = m.prefix().str() + ungrounded(m.str()) + m.suffix().str();
  return s;
}

/// A robot addressed: "robot1, put ...", "hey robot2 and robot1: stack ...", "... on the middle,
/// robot1." The order is read as "have robot1 put ..." is (the goal names no robot): the address
/// is dropped. A name before a verb of its own ("robot1, robot2 should ...") is no address.
std::string without_robots_addressed(std::string s, const WorldNames& names) {
  static const NamedPattern address(
      "(^|[.;:!?] )(?:(?:hey|hi|ok|okay|now|so|alright|all right),? )?(?:{robots})(?:(?:,| and|, "
      "and|,? &) (?:{robots}))*(?:,|:| -| \xe2\x80\x94| \xe2\x80\x93) "
      "(?!(?:should|will|must|can|could|may|might|would|shall|is|are|was|were|has|have|had|does|"
      "do|did|and|or|then|works|stands|holds|carries|grasps|reaches)\\b)");
  static const NamedPattern closing(", (?:{robots})(?:(?:,| and|, and) (?:{robots}))*(?=[.;!?]|$)");
  s = std::regex_replace(s, address(names), "$1");
  return std::regex_replace(s, closing(names), "");
}

/// A robot's name of a word and a number written apart ("robot 1", "Robot-2", "mobile #1"), as
/// the world writes it ("robot1").
std::string with_robot_names_joined(std::string s, const TextWorld& world) {
  // One pattern for every name, built once (was a regex per robot per call): a word and a number
  // written apart, joined where the world has a robot of that name.
  static const Regex apart(R"(\b([a-z]+)(?: |-| #|#| number )([0-9]+)\b)");
  bool any = false;
  for (const auto& r : world.robots) {
    const auto digits = r.name.find_first_of("0123456789");
    if (digits == std::string::npos || digits == 0 ||
        r.name.find_first_not_of("0123456789", digits) != std::string::npos)
      continue;
    const std::string word = r.name.substr(0, digits);
    if (contains_any(s, {word + " ", word + "-"})) any = true;
  }
  if (!any) return s;
  return replaced_each(s, apart, [&](const std::smatch& m) {
    const std::string name = m[1].str() + m[2].str();
    return world.robot(name) ? name : m.str();
  });
}

}  // namespace

std::string resolve_robot_places(std::string s, const TextWorld& world) {
  if (world.robots.empty()) return s;
  const WorldNames names = world_names(world);
  s = with_robot_names_joined(std::move(s), world);
  s = resolve_robots_by_room(std::move(s), world, names);
  s = resolve_between_arms(std::move(s), world, names);
  s = resolve_corners_by_the_robots(std::move(s), world, names);
  static const NamedPattern any_robot("\\b(?:{robots})\\b");
  if (!has(s, any_robot(names))) return s;
  s = without_robots_addressed(std::move(s), names);
  s = mark_parts_by_robot(std::move(s), names);
  s = resolve_areas_by_robot(std::move(s), world, names);
  s = resolve_sides_of_a_robot(std::move(s), world, names);
  s = resolve_spots_by_robot(std::move(s), world, names);
  return mark_places_by_robot_left(std::move(s), names);
}

}  // namespace lipbench::llm::reference::reading
