// The world's own names in the reading's patterns (instruction_names.h).

#include "llm_backends/reference/instruction_names.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>
#include <string_view>

#include "llm_backends/reference/instruction_parts.h"

namespace lipbench::llm::reference::reading {
namespace {

/// `s` with the characters special to ECMAScript patterns escaped.
std::string escaped(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (std::string_view("\\^$.|?*+()[]{}").find(c) != std::string_view::npos) out += '\\';
    out += c;
  }
  return out;
}

/// The names, longest first (stable), escaped and joined; a class that matches nothing when none.
std::string alternatives(std::vector<std::string> names) {
  std::stable_sort(names.begin(), names.end(),
                   [](const std::string& a, const std::string& b) { return a.size() > b.size(); });
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : "|") + escaped(n);
  return out.empty() ? "[^\\s\\S]" : out;
}

/// Adds `name` to `names` unless it is there.
void add_once(std::vector<std::string>& names, const std::string& name) {
  if (!name.empty() && std::find(names.begin(), names.end(), name) == names.end())
    names.push_back(name);
}

}  // namespace

bool is_grid_area(const TextArea& area) {
  return std::any_of(area.spots.begin(), area.spots.end(),
                     [](const std::string& s) { return grid_of(s).has_value(); });
}

WorldNames world_names(const TextWorld& world) {
  std::vector<std::string> all_names;
  for (const auto& a : world.areas) all_names.push_back(a.name);
  // Each area's name, and its last word where that names it alone.
  const auto names_of = [&](const TextArea& a, std::vector<std::string>& full,
                            std::vector<std::string>& last) {
    add_once(full, a.name);
    if (const auto space = a.name.rfind(' '); space == std::string::npos)
      add_once(last, a.name);
    else if (const std::string word = a.name.substr(space + 1);
             area_named(all_names, word) == a.name)
      add_once(last, word);
  };
  std::vector<std::string> full, last, every, every_last, rooms;
  for (const auto& a : world.areas) {
    names_of(a, every, every_last);
    add_once(rooms, a.room);
    if (is_grid_area(a)) names_of(a, full, last);
  }
  WorldNames names;
  names.last = alternatives(last);
  for (const auto& l : last) add_once(full, l);
  names.areas = alternatives(full);
  for (const auto& l : every_last) add_once(every, l);
  names.all = alternatives(every);
  names.rooms = alternatives(rooms);
  std::vector<std::string> robots;
  for (const auto& r : world.robots) add_once(robots, r.name);
  // In name order: the views of one world list its robots in different orders (a RoCo speaker's
  // own line first), and share the compiled patterns.
  std::sort(robots.begin(), robots.end());
  names.robots = alternatives(robots);
  names.key =
      names.areas + '\n' + names.last + '\n' + names.all + '\n' + names.rooms + '\n' + names.robots;
  return names;
}

bool ends_with_area_word(const std::string& text, const TextWorld& world) {
  const auto ends_with_last_word = [&](const std::string& name) {
    const std::string word = name.substr(name.rfind(' ') + 1) + " ";
    return !name.empty() && text.ends_with(word);
  };
  return std::any_of(world.areas.begin(), world.areas.end(), [&](const TextArea& a) {
    return is_grid_area(a) && (ends_with_last_word(a.name) || ends_with_last_word(a.room));
  });
}

std::string arms_side(const TextWorld& world, const std::string& area) {
  std::string side;
  for (const auto& r : world.robots) {
    if (!r.arm || r.area != area) continue;
    // An arm out of reach of the origin does not stand at an area centred there.
    if (std::hypot(r.base_x, r.base_y) > r.reach) return "";
    std::string own;
    if (std::abs(r.base_y) > std::abs(r.base_x))
      own = r.base_y < 0 ? "bottom" : "top";
    else if (std::abs(r.base_x) > std::abs(r.base_y))
      own = r.base_x < 0 ? "left" : "right";
    if (own.empty() || (!side.empty() && own != side)) return "";
    side = own;
  }
  return side;
}

std::string arms_side(const TextWorld& world) {
  std::string side;
  bool any = false;
  for (const auto& a : world.areas) {
    if (!is_grid_area(a) || !world.area_has_arm(a.name)) continue;
    const std::string own = arms_side(world, a.name);
    if (own.empty() || (any && own != side)) return "";
    side = own;
    any = true;
  }
  return side;
}

std::string absent_area_phrase(const std::string& text, const TextWorld& world) {
  static const Regex of_the(R"(\b(corner|side|middle|handover) of the ([a-z]+)\b)");
  // What may follow a room named on its own ("the left side of the kitchen, ...").
  static const std::set<std::string> after_room{
      "and",     "with",    "in",    "on",       "to",     "at",      "from",         "there",
      "then",    "that",    "which", "so",       "should", "must",    "is",           "are",
      "for",     "where",   "while", "but",      "or",     "as",      "by",           "near",
      "nearest", "closest", "next",  "opposite", "across", "without", "respectively", "facing",
      "put",     "place",   "set",   "stack",    "build",  "move"};
  const auto whole_at = [&](std::size_t at, const std::string& word) {
    return text.compare(at, word.size(), word) == 0 &&
           (at + word.size() == text.size() ||
            !std::isalpha(static_cast<unsigned char>(text[at + word.size()])));
  };
  const auto word_at = [&](std::size_t at) {
    std::size_t end = at;
    while (end < text.size() && std::isalpha(static_cast<unsigned char>(text[end]))) ++end;
    return text.substr(at, end - at);
  };
  for (RegexIterator it(text.begin(), text.end(), of_the), e; it != e; ++it) {
    // The head may end the name of a spot off the grid ("the shelf middle of the shelf").
    const std::size_t head_end = static_cast<std::size_t>(it->position(1) + it->length(1));
    const auto ends_spot_name = [&](const TextArea& a) {
      return std::any_of(a.spots.begin(), a.spots.end(), [&](const std::string& spot) {
        return !grid_of(spot) && spot.size() > (*it)[1].length() && head_end >= spot.size() &&
               text.compare(head_end - spot.size(), spot.size(), spot) == 0 &&
               (head_end == spot.size() ||
                !std::isalpha(static_cast<unsigned char>(text[head_end - spot.size() - 1])));
      });
    };
    if (std::any_of(world.areas.begin(), world.areas.end(), ends_spot_name)) continue;
    const std::size_t at = static_cast<std::size_t>(it->position(2));
    const std::string first = (*it)[2].str();
    const TextArea* area = nullptr;
    for (const auto& a : world.areas) {
      if (whole_at(at, a.name)) area = &a;
    }
    if (!area) area = world.area(area_named(world, first));
    // An area named, of the kind of spot said (a rack of handover spots has no corner).
    if (area) {
      // Any area may have handover spots (a spot "handover" of a grid area is one too).
      if ((*it)[1] == "handover" || is_grid_area(*area)) continue;
      return it->str() + text.substr(at + first.size(), area->name.size() - first.size());
    }
    // A room's name before another noun ("the kitchen table") names no area of the world; other
    // words are left to the rest of the reading (in a world of one table, "the side of the
    // board" is the table's).
    std::string noun;
    for (const auto& a : world.areas) {
      if (a.room.empty() || !whole_at(at, a.room)) continue;
      const std::size_t next = at + a.room.size();
      const std::string after = next < text.size() && text[next] == ' ' ? word_at(next + 1) : "";
      if (!after.empty() && !after_room.count(after)) noun = " " + after;
    }
    if (noun.empty()) continue;
    const std::size_t end = text.find(noun, at) + noun.size();
    return it->str() +
           text.substr(it->position() + it->length(), end - it->position() - it->length());
  }
  return "";
}

std::string absent_place_noun(const std::string& text, const TextWorld& world) {
  static const std::vector<std::string> nouns{"table", "counter", "kitchen", "shelf"};
  if (!contains_any(text, nouns)) return "";
  // Where the world's names stand in the text.
  std::vector<bool> named(text.size(), false);
  const auto mark = [&](const std::string& name) {
    if (name.empty()) return;
    for (auto at = text.find(name); at != std::string::npos; at = text.find(name, at + 1)) {
      const bool starts = at == 0 || !std::isalpha(static_cast<unsigned char>(text[at - 1]));
      const std::size_t end = at + name.size();
      const bool ends = end == text.size() || !std::isalpha(static_cast<unsigned char>(text[end]));
      if (starts && ends) std::fill(named.begin() + at, named.begin() + end, true);
    }
  };
  std::vector<std::string> all;
  for (const auto& a : world.areas) all.push_back(a.name);
  for (const auto& a : world.areas) {
    mark(a.name);
    mark(a.room);
    if (const auto space = a.name.rfind(' '); space != std::string::npos) {
      const std::string last = a.name.substr(space + 1);
      if (area_named(all, last) == a.name) mark(last);
    }
  }
  for (const auto& noun : nouns) {
    for (auto at = text.find(noun); at != std::string::npos; at = text.find(noun, at + 1)) {
      const std::size_t end = at + noun.size();
      if ((at > 0 && std::isalpha(static_cast<unsigned char>(text[at - 1]))) ||
          (end < text.size() && std::isalpha(static_cast<unsigned char>(text[end]))) || named[at])
        continue;
      // The phrase from its "the" ("the kitchen counter"), when one comes just before.
      const auto the = text.rfind("the ", at);
      const bool near = the != std::string::npos && text.find_first_of(",.;", the) > at &&
                        std::count(text.begin() + the, text.begin() + at, ' ') <= 3;
      return text.substr(near ? the : at, end - (near ? the : at));
    }
  }
  return "";
}

const Regex& NamedPattern::operator()(const WorldNames& names) const {
  std::lock_guard lock(mutex_);
  auto& compiled = compiled_[names.key];
  if (!compiled) {
    std::string text = pattern_;
    for (const auto& [hole, with] :
         {std::pair<std::string, const std::string*>{"{areas}", &names.areas},
          {"{last}", &names.last},
          {"{all}", &names.all},
          {"{rooms}", &names.rooms},
          {"{robots}", &names.robots}}) {
      for (auto at = text.find(hole); at != std::string::npos;
           at = text.find(hole, at + with->size()))
        text.replace(at, hole.size(), *with);
    }
    compiled = std::make_unique<const Regex>(text);
  }
  return *compiled;
}

}  // namespace lipbench::llm::reference::reading
