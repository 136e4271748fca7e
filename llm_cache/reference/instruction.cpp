#include "llm_cache/reference/instruction.h"

#include <algorithm>
#include <map>
#include <regex>
#include <set>
#include <sstream>

namespace lipbench::llm::reference {

namespace {

const std::vector<std::string> kColours{"red", "blue", "yellow", "green"};
const std::vector<std::string> kClockwiseRing{"top left corner", "top right corner",
                                              "bottom right corner", "bottom left corner"};

/// Synonym rewrites applied in order on the lower-cased text (whole words).
const std::vector<std::pair<std::string, std::string>>& lexicon() {
  static const std::vector<std::pair<std::string, std::string>> table{
      {R"(\b(cubes|boxes|bricks|pieces|blocks)\b)", "blocks"},
      {R"(\b(cube|box|brick|piece)\b)", "block"},
      {R"(\b(dishes|basins|containers)\b)", "bowls"},
      {R"(\b(dish|basin|container)\b)", "bowl"},
      {R"(\b(anticlockwise|counter clockwise|counter-clockwise)\b)", "counterclockwise"},
      {R"(\b(upper|far|back)\b)", "top"},
      {R"(\b(lower|near|front)\b)", "bottom"},
      {R"(\b(left-hand|lefthand)\b)", "left"},
      {R"(\b(right-hand|righthand)\b)", "right"},
      {R"(\b(top|bottom)-(left|right)\b)", "$1 $2"},
      {R"(\b(left|right) (top|bottom)\b)", "$2 $1"},
      {R"(\b(top|bottom) (left|right) (edge|corners?|angle|spot|end)\b)", "$1 $2 corner"},
      {R"(\b(top|bottom) (left|right)\b(?! corner))", "$1 $2 corner"},
      {R"(\b(centre|center|central|centre point|center point)\b)", "middle"},
      {R"(\bmiddle of the (table|counter|kitchen counter|living room table)\b)", "middle"},
      {R"(\b(colour|color)ed\b)", "coloured"},
      {R"(\b(onto|on to|on top of|atop|over)\b)", "on"},
      {R"(\b(inside|into)\b)", "in"},
  };
  return table;
}

std::string trim(std::string s) {
  auto b = s.find_first_not_of(" ,");
  if (b == std::string::npos) return "";
  auto e = s.find_last_not_of(" ,");
  return s.substr(b, e - b + 1);
}

bool contains_word(const std::string& text, const std::string& word) {
  return std::regex_search(text, std::regex("\\b" + word + "\\b"));
}

/// A mention of a thing in a clause, at a character position.
struct Mention {
  enum class Kind { object, spot, area, room } kind;
  std::string value;
  std::string area;  ///< for spots qualified by an area ("kitchen counter's middle")
  std::size_t position;
};

class Reader {
 public:
  Reader(const TextWorld& world) : world_(world) {
    for (const auto& area : world.areas) {
      for (const auto& spot : area.spots) spots_.insert(spot);
      rooms_.insert(area.room);
    }
  }

  /// Objects, spots, areas and rooms mentioned in the clause, in order of position.
  std::vector<Mention> mentions(const std::string& clause) const {
    std::vector<Mention> found;
    std::vector<bool> used(clause.size(), false);
    auto claim = [&](std::size_t at, std::size_t len) {
      for (std::size_t i = at; i < at + len && i < used.size(); ++i) {
        if (used[i]) return false;
      }
      for (std::size_t i = at; i < at + len && i < used.size(); ++i) used[i] = true;
      return true;
    };
    // Colour lists sharing one kind word: "red, yellow, and green blocks".
    static const std::regex colour_list(
        R"(\b((?:(?:red|blue|yellow|green)(?:\s*,\s*|\s+))*(?:(?:and|or)\s+)?(?:red|blue|yellow|green))\s+(block|bowl)s?\b)");
    for (std::sregex_iterator it(clause.begin(), clause.end(), colour_list), end; it != end; ++it) {
      const auto& m = *it;
      std::size_t at = static_cast<std::size_t>(m.position(0));
      if (!claim(at, static_cast<std::size_t>(m.length(0)))) continue;
      std::string colours = m[1];
      std::string kind = m[2];
      static const std::regex colour(R"(red|blue|yellow|green)");
      for (std::sregex_iterator c(colours.begin(), colours.end(), colour), e; c != e; ++c) {
        found.push_back({Mention::Kind::object, c->str() + " " + kind, "",
                         at + static_cast<std::size_t>(c->position(0))});
      }
    }
    // Bare colour lists ("in the order of red, blue, yellow") mean blocks.
    static const std::regex bare(R"(\b(red|blue|yellow|green)\b)");
    for (std::sregex_iterator it(clause.begin(), clause.end(), bare), end; it != end; ++it) {
      std::size_t at = static_cast<std::size_t>(it->position(0));
      if (!claim(at, static_cast<std::size_t>(it->length(0)))) continue;
      found.push_back({Mention::Kind::object, it->str() + " block", "", at});
    }
    // Areas (with possessive spots), then spots, rooms.
    std::vector<std::string> areas;
    for (const auto& a : world_.areas) areas.push_back(a.name);
    std::sort(areas.begin(), areas.end(), [](auto& a, auto& b) { return a.size() > b.size(); });
    for (const auto& area : areas) {
      for (auto at = clause.find(area); at != std::string::npos; at = clause.find(area, at + 1)) {
        if (claim(at, area.size())) found.push_back({Mention::Kind::area, area, "", at});
      }
    }
    std::vector<std::string> spot_names(spots_.begin(), spots_.end());
    std::sort(spot_names.begin(), spot_names.end(), [](auto& a, auto& b) { return a.size() > b.size(); });
    for (const auto& spot : spot_names) {
      for (auto at = clause.find(spot); at != std::string::npos; at = clause.find(spot, at + 1)) {
        bool word_start = at == 0 || !std::isalpha(static_cast<unsigned char>(clause[at - 1]));
        bool word_end = at + spot.size() >= clause.size() ||
                        !std::isalpha(static_cast<unsigned char>(clause[at + spot.size()]));
        if (word_start && word_end && claim(at, spot.size())) {
          found.push_back({Mention::Kind::spot, spot, "", at});
        }
      }
    }
    for (const auto& room : rooms_) {
      for (auto at = clause.find(room); at != std::string::npos; at = clause.find(room, at + 1)) {
        if (claim(at, room.size())) found.push_back({Mention::Kind::room, room, "", at});
      }
    }
    // Bare area words: "the table", "the counter", "the shelf".
    for (const auto& a : world_.areas) {
      std::string last = a.name.substr(a.name.rfind(' ') + 1);
      std::regex word("\\b" + last + "\\b");
      for (std::sregex_iterator it(clause.begin(), clause.end(), word), end; it != end; ++it) {
        std::size_t at = static_cast<std::size_t>(it->position(0));
        if (claim(at, last.size())) found.push_back({Mention::Kind::area, a.name, "", at});
      }
    }
    std::sort(found.begin(), found.end(), [](const Mention& a, const Mention& b) { return a.position < b.position; });
    // "kitchen counter's middle", "the middle of the kitchen counter": qualify spots by areas.
    for (std::size_t i = 0; i + 1 < found.size(); ++i) {
      if (found[i].kind == Mention::Kind::area && found[i + 1].kind == Mention::Kind::spot) {
        std::string between = clause.substr(found[i].position + found[i].value.size(),
                                            found[i + 1].position - found[i].position - found[i].value.size());
        if (trim(between) == "'s" || trim(between).empty()) found[i + 1].area = found[i].value;
      }
      if (found[i].kind == Mention::Kind::spot && found[i + 1].kind == Mention::Kind::area) {
        std::string between = clause.substr(found[i].position + found[i].value.size(),
                                            found[i + 1].position - found[i].position - found[i].value.size());
        std::string t = trim(between);
        if (t == "of the" || t == "on the" || t == "of" || t == "on") found[i].area = found[i + 1].value;
      }
    }
    return found;
  }

  bool object_exists(const std::string& name) const { return world_.object(name) != nullptr; }
  const TextWorld& world() const { return world_; }

 private:
  const TextWorld& world_;
  std::set<std::string> spots_;
  std::set<std::string> rooms_;
};

std::vector<std::string> split_clauses(const std::string& text) {
  static const std::regex verbs(
      R"(\b(put|place|stack|move|set|bring|arrange|pile|build|transfer|carry|drop|leave|line|position|take|make|then|and then|finally|also|after that)\b)");
  std::vector<std::string> sentences;
  std::string current;
  for (char c : text) {
    if (c == '.' || c == ';') {
      sentences.push_back(current);
      current.clear();
    } else {
      current += c;
    }
  }
  sentences.push_back(current);
  std::vector<std::string> clauses;
  static const std::regex joiner(R"((?:,\s*|\s+)(?:and\s+then|then|and|after that|finally|also)\s+)");
  for (const auto& sentence : sentences) {
    std::string s = sentence;
    std::size_t start = 0;
    for (std::sregex_iterator it(s.begin(), s.end(), joiner), end; it != end; ++it) {
      std::size_t after = static_cast<std::size_t>(it->position(0) + it->length(0));
      std::string rest = s.substr(after);
      std::smatch v;
      if (std::regex_search(rest, v, verbs) && v.position(0) == 0) {
        clauses.push_back(s.substr(start, static_cast<std::size_t>(it->position(0)) - start));
        start = after;
      }
    }
    clauses.push_back(s.substr(start));
  }
  std::vector<std::string> nonempty;
  for (auto& c : clauses) {
    c = trim(c);
    if (!c.empty()) nonempty.push_back(c);
  }
  return nonempty;
}

std::string opposite_corner(const std::string& corner) {
  static const std::map<std::string, std::string> opposite{
      {"top left corner", "bottom right corner"},
      {"top right corner", "bottom left corner"},
      {"bottom left corner", "top right corner"},
      {"bottom right corner", "top left corner"},
  };
  auto it = opposite.find(corner);
  return it == opposite.end() ? "" : it->second;
}

}  // namespace

std::string normalize_instruction(const std::string& text) {
  std::string s;
  for (char c : text) s += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (const auto& [pattern, replacement] : lexicon()) {
    s = std::regex_replace(s, std::regex(pattern), replacement);
  }
  s = std::regex_replace(s, std::regex(R"(\s+)"), " ");
  return trim(s);
}

Result<GoalSpec> parse_instruction(const std::string& text, const TextWorld& world) {
  const std::string normalized = normalize_instruction(text);
  Reader reader(world);
  GoalSpec goal;
  std::map<std::string, std::string> placed_spot;  // object -> spot chosen in this instruction
  auto add = [&](const std::string& object, Target target) {
    goal.placements.erase(std::remove_if(goal.placements.begin(), goal.placements.end(),
                                         [&](const Placement& p) { return p.object == object; }),
                          goal.placements.end());
    if (target.kind == Target::Kind::spot) placed_spot[object] = target.name;
    goal.placements.push_back({object, std::move(target)});
  };
  auto all_of_kind = [&](const std::string& kind) {
    std::vector<std::string> names;
    for (const auto& o : world.objects) {
      if (o.name.ends_with(kind)) names.push_back(o.name);
    }
    return names;
  };

  for (const std::string& clause : split_clauses(normalized)) {
    std::vector<Mention> mentions = reader.mentions(clause);
    std::vector<std::string> objects;
    for (const auto& m : mentions) {
      if (m.kind == Mention::Kind::object) objects.push_back(m.value);
    }
    for (const auto& o : objects) {
      if (!reader.object_exists(o)) return fail("the instruction mentions " + o + ", which is not in the environment");
    }
    auto first_after = [&](std::size_t position, Mention::Kind kind) -> const Mention* {
      for (const auto& m : mentions) {
        if (m.position > position && m.kind == kind) return &m;
      }
      return nullptr;
    };
    auto last_spot = [&]() -> const Mention* {
      const Mention* found = nullptr;
      for (const auto& m : mentions) {
        if (m.kind == Mention::Kind::spot) found = &m;
      }
      return found;
    };
    const bool reverse = contains_word(clause, "top to bottom") || contains_word(clause, "from the top");

    // Ordered placement around the corners.
    if (contains_word(clause, "clockwise") || contains_word(clause, "counterclockwise")) {
      const Mention* start = last_spot();
      if (!start || objects.empty()) return fail("clockwise placement without a starting corner: '" + clause + "'");
      auto it = std::find(kClockwiseRing.begin(), kClockwiseRing.end(), start->value);
      if (it == kClockwiseRing.end()) return fail("'" + start->value + "' is not a corner to go around from");
      int index = static_cast<int>(it - kClockwiseRing.begin());
      int step = contains_word(clause, "counterclockwise") ? 3 : 1;
      for (const auto& o : objects) {
        add(o, {Target::Kind::spot, start->area, kClockwiseRing[static_cast<std::size_t>(index)]});
        index = (index + step) % 4;
      }
      continue;
    }

    // Stacks.
    if (std::regex_search(clause, std::regex(R"(\b(stack|stacks|stacked|tower|pile|piled)\b)"))) {
      std::vector<std::string> order = objects;
      const Mention* spot = last_spot();
      std::optional<std::string> base_object;
      // "stack the red block on the blue block": the object after "on" is the base.
      static const std::regex on_object(R"(\bon (?:the )?((?:red|blue|yellow|green) block)\b)");
      std::smatch m;
      if (!spot && std::regex_search(clause, m, on_object)) base_object = m[1].str();
      if (base_object) order.erase(std::remove(order.begin(), order.end(), *base_object), order.end());
      if (order.empty()) return fail("a stack without blocks: '" + clause + "'");
      if (reverse) std::reverse(order.begin(), order.end());
      if (base_object) {
        add(order[0], {Target::Kind::object, "", *base_object});
      } else if (spot) {
        add(order[0], {Target::Kind::spot, spot->area, spot->value});
      } else if (order.size() < 2) {
        return fail("a stack without a place: '" + clause + "'");
      }
      for (std::size_t i = 1; i < order.size(); ++i) add(order[i], {Target::Kind::object, "", order[i - 1]});
      continue;
    }

    // Different corners.
    if (std::regex_search(clause, std::regex(R"(\b(different|separate|distinct|own|each|individual)\b)")) &&
        contains_word(clause, "corners?")) {
      if (objects.empty() && contains_word(clause, "blocks")) objects = all_of_kind("block");
      goal.choices.push_back({objects, kClockwiseRing, ""});
      continue;
    }

    // Bowls: "in the bowl", "in the green bowl", "in the bowls of the same colour".
    if (std::regex_search(clause, std::regex(R"(\bin (?:the |a |its |their )?(?:(?:red|blue|yellow|green) )?bowls?\b)"))) {
      std::vector<std::string> blocks, bowls;
      for (const auto& o : objects) (o.ends_with("bowl") ? bowls : blocks).push_back(o);
      if (blocks.empty() && contains_word(clause, "blocks")) blocks = all_of_kind("block");
      if (std::regex_search(clause, std::regex(R"(\b(same|matching|corresponding) (colou?r|coloured)?)"))) {
        for (const auto& b : blocks) {
          std::string bowl = b.substr(0, b.find(' ')) + " bowl";
          if (!world.object(bowl)) return fail("there is no " + bowl + " for the " + b);
          add(b, {Target::Kind::object, "", bowl});
        }
        continue;
      }
      if (bowls.empty()) {
        auto present = all_of_kind("bowl");
        if (present.size() != 1) return fail("which bowl is meant in '" + clause + "'?");
        bowls = present;
      }
      for (const auto& b : blocks) add(b, {Target::Kind::object, "", bowls.back()});
      continue;
    }

    // Opposite corners: "the corner opposite to the red block" / "opposite the top left corner".
    if (contains_word(clause, "opposite")) {
      std::size_t at = clause.find("opposite");
      std::string reference_corner;
      const Mention* ref_spot = first_after(at, Mention::Kind::spot);
      const Mention* ref_object = first_after(at, Mention::Kind::object);
      if (ref_object && (!ref_spot || ref_object->position < ref_spot->position)) {
        const std::string& other = ref_object->value;
        if (placed_spot.count(other)) {
          reference_corner = placed_spot[other];
        } else if (const TextObject* o = world.object(other); o && o->location.kind == TextLocation::Kind::spot) {
          reference_corner = o->location.name;
        }
      } else if (ref_spot) {
        reference_corner = ref_spot->value;
      }
      std::string corner = opposite_corner(reference_corner);
      if (corner.empty()) return fail("no corner is opposite to what '" + clause + "' refers to");
      for (const auto& o : objects) {
        if (ref_object && o == ref_object->value) continue;
        add(o, {Target::Kind::spot, "", corner});
      }
      continue;
    }

    // Rooms and areas: "bring the red block to the kitchen".
    const Mention* target_spot = last_spot();
    if (!target_spot) {
      const Mention* room = nullptr;
      const Mention* area = nullptr;
      for (const auto& m : mentions) {
        if (m.kind == Mention::Kind::room) room = &m;
        if (m.kind == Mention::Kind::area) area = &m;
      }
      std::vector<std::string> movers;
      for (const auto& o : objects) movers.push_back(o);
      if (room || area) {
        if (movers.empty()) return fail("nothing to move in '" + clause + "'");
        for (const auto& o : movers) {
          if (room) {
            add(o, {Target::Kind::room, "", room->value});
          } else {
            const TextArea* a = world.area(area->value);
            add(o, {Target::Kind::room, "", a ? a->room : area->value});
          }
        }
        continue;
      }
      // "put the red block on the blue block".
      static const std::regex on_object(R"(\bon (?:the )?((?:red|blue|yellow|green) (?:block|bowl))\b)");
      std::smatch m;
      if (std::regex_search(clause, m, on_object) && objects.size() >= 2) {
        std::string support = m[1];
        for (const auto& o : objects) {
          if (o != support) add(o, {Target::Kind::object, "", support});
        }
        continue;
      }
      return fail("the model did not understand '" + clause + "'");
    }
    std::vector<std::string> movers;
    for (const auto& m : mentions) {
      if (m.kind == Mention::Kind::object && m.position < target_spot->position) movers.push_back(m.value);
    }
    if (movers.empty()) movers = objects;
    if (movers.empty()) return fail("nothing to move in '" + clause + "'");
    if (movers.size() > 1) {
      // Several objects to one spot: the first on the spot, the rest stacked in order.
      add(movers[0], {Target::Kind::spot, target_spot->area, target_spot->value});
      for (std::size_t i = 1; i < movers.size(); ++i) add(movers[i], {Target::Kind::object, "", movers[i - 1]});
      continue;
    }
    add(movers[0], {Target::Kind::spot, target_spot->area, target_spot->value});
  }
  if (goal.placements.empty() && goal.choices.empty()) return fail("the instruction asks for nothing the model understood");
  return goal;
}

}  // namespace lipbench::llm::reference
