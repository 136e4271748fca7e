#include "llm_backends/reference/instruction.h"
#include "util/strings.h"

#include <algorithm>
#include <map>
#include <optional>
#include <regex>
#include <set>

namespace lipbench::llm::reference {

namespace {

/// What surrounds the clauses of an instruction and is dropped from their ends.
constexpr std::string_view kSeparators = " ,";

const std::vector<std::string> kColours{"red", "blue", "yellow", "green"};
/// Corners clockwise as seen from above ("top" is the far side of the table).
const std::vector<std::string> kRing{"top left corner", "top right corner", "bottom right corner",
                                     "bottom left corner"};

/// A compiled pattern and what its matches are replaced by (std::regex_replace format).
struct Rewrite {
  std::regex pattern;
  std::string with;
};

std::string rewritten(const std::string& text, const Rewrite& rewrite) {
  return std::regex_replace(text, rewrite.pattern, rewrite.with);
}

/// True when the pattern matches somewhere in the text.
bool has(const std::string& text, const std::regex& pattern) {
  return std::regex_search(text, pattern);
}

/// Word-level synonyms (block/cube/box, upper/lower, edge, centre, ...), applied in order.
const std::vector<Rewrite>& lexicon() {
  static const std::vector<Rewrite> table{
      {std::regex(R"(\b(cubes|boxes|bricks|pieces|blocks)\b)"), "blocks"},
      {std::regex(R"(\b(cube|box|brick|piece)\b)"), "block"},
      {std::regex(R"(\b(dishes|basins|containers)\b)"), "bowls"},
      {std::regex(R"(\b(dish|basin|container)\b)"), "bowl"},
      {std::regex(R"(\b(anticlockwise|counter clockwise|counter-clockwise)\b)"),
       "counterclockwise"},
      {std::regex(R"(\bcolou?r(ed)?\b)"), "colour$1"},
      {std::regex(R"(\b(upper|far)\b)"), "top"},
      {std::regex(R"(\blower\b)"), "bottom"},
      {std::regex(R"(\b(top|bottom)-(left|right)\b)"), "$1 $2"},
      {std::regex(R"(\b(left|right) (top|bottom)\b)"), "$2 $1"},
      {std::regex(R"(\b(top|bottom) (left|right) (edge|corners?|angle|spot|end)\b)"),
       "$1 $2 corner"},
      {std::regex(R"(\b(top|bottom) (left|right)\b(?! corner))"), "$1 $2 corner"},
      {std::regex(R"(\b(top|bottom|left|right) edge\b)"), "$1 side"},
      {std::regex(R"(\b(centre|center|central)\b)"), "middle"},
      {std::regex(R"(\b(onto|on to|on top of|atop)\b)"), "on"},
      {std::regex(R"(\b(inside|into)\b)"), "in"},
      {std::regex(R"(\bthe (red|blue|yellow|green) one\b)"), "the $1 block"},
  };
  return table;
}

/// Descriptions of colours by familiar things (Group 3): "the block that is the colour of the sky".
std::string resolve_colour_descriptions(std::string s) {
  static const std::vector<Rewrite> rewrites = [] {
    const std::vector<std::pair<std::string, std::string>> things{
        {"sky|sea|ocean|water", "blue"},
        {"banana|lemon|sun|sunflower", "yellow"},
        {"grass|leaf|leaves|frog|forest", "green"},
        {"strawberry|fire|blood|tomato|cherry", "red"}};
    std::vector<Rewrite> out;
    for (const auto& [words, colour] : things) {
      out.push_back({std::regex(R"(\bthe block that is the colour of (?:the |a |an )?(?:)" + words +
                                R"()\b)"),
                     "the " + colour + " block"});
    }
    out.push_back({std::regex(R"(\b(?:the )?warm-colour(?:ed)? blocks\b)"),
                   "the red block and the yellow block"});
    out.push_back({std::regex(R"(\b(?:the )?cool-colour(?:ed)? blocks\b)"),
                   "the blue block and the green block"});
    return out;
  }();
  for (const auto& rewrite : rewrites) s = rewritten(s, rewrite);
  return s;
}

/// The blocks other than `excluded`, as an English list of the blocks present.
std::string blocks_except(const TextWorld& world, const std::string& excluded) {
  std::vector<std::string> names;
  for (const auto& c : kColours) {
    if (c != excluded && world.object(c + " block")) names.push_back("the " + c + " block");
  }
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    out += (i == 0 ? "" : i + 1 == names.size() ? " and " : ", ") + names[i];
  }
  return out;
}

std::string corner_after(const std::string& corner, int step) {
  auto it = std::find(kRing.begin(), kRing.end(), corner);
  if (it == kRing.end()) return corner;
  return kRing[static_cast<std::size_t>((it - kRing.begin() + step + 4) % 4)];
}

std::string opposite_of(const std::string& spot) {
  static const std::map<std::string, std::string> opposite{
      {"top left corner", "bottom right corner"},
      {"top right corner", "bottom left corner"},
      {"bottom left corner", "top right corner"},
      {"bottom right corner", "top left corner"},
      {"left side", "right side"},
      {"right side", "left side"},
      {"top side", "bottom side"},
      {"bottom side", "top side"}};
  auto it = opposite.find(spot);
  return it == opposite.end() ? spot : it->second;
}

/// Relational descriptions of places (Group 3), rewritten to the place they denote.
std::string resolve_places(std::string s, const TextWorld& world) {
  std::smatch m;
  static const std::regex opposite_corner(
      R"(\bthe (corner|side of the table|side) (?:diagonally )?opposite (?:to )?the ((?:top|bottom) (?:left|right) corner|(?:top|bottom|left|right) side)\b)");
  while (std::regex_search(s, m, opposite_corner)) {
    s = m.prefix().str() + "the " + opposite_of(m[2]) + m.suffix().str();
  }
  static const std::regex after(
      R"(\bthe corner that comes (clockwise|counterclockwise) after the ((?:top|bottom) (?:left|right) corner)\b)");
  while (std::regex_search(s, m, after)) {
    s = m.prefix().str() + "the " + corner_after(m[2], m[1] == "clockwise" ? 1 : -1) +
        m.suffix().str();
  }
  static const std::regex beside(
      R"(\bthe corner to the (left|right) of the (top|bottom) (left|right) corner\b)");
  while (std::regex_search(s, m, beside)) {
    s = m.prefix().str() + "the " + m[2].str() + " " + m[1].str() + " corner" + m.suffix().str();
  }
  static const std::regex not_corner(
      R"(\bthe (top|bottom) corner that is not the \1 (left|right) corner\b)");
  while (std::regex_search(s, m, not_corner)) {
    s = m.prefix().str() + "the " + m[1].str() + " " + (m[2] == "left" ? "right" : "left") +
        " corner" + m.suffix().str();
  }
  static const std::regex where_now(
      R"(\bwhere the ((?:red|blue|yellow|green) (?:block|bowl)) is(?: now)?\b)");
  while (std::regex_search(s, m, where_now)) {
    const TextObject* o = world.object(m[1]);
    std::string place =
        o && o->location.kind == TextLocation::Kind::spot ? "the " + o->location.name : "its place";
    s = m.prefix().str() + place + m.suffix().str();
  }
  static const std::regex swap(
      R"(\bswap the positions of the ((?:red|blue|yellow|green) (?:block|bowl)) and the ((?:red|blue|yellow|green) (?:block|bowl))\b)");
  while (std::regex_search(s, m, swap)) {
    const TextObject* a = world.object(m[1]);
    const TextObject* b = world.object(m[2]);
    if (!a || !b || a->location.kind != TextLocation::Kind::spot ||
        b->location.kind != TextLocation::Kind::spot)
      break;
    s = m.prefix().str() + "put the " + m[1].str() + " on the " + b->location.name + " and the " +
        m[2].str() + " on the " + a->location.name + m.suffix().str();
  }
  static const std::regex every_not(
      R"(\b(?:every|each|all the) blocks? that (?:is|are) not (red|blue|yellow|green)\b)");
  while (std::regex_search(s, m, every_not))
    s = m.prefix().str() + blocks_except(world, m[1]) + m.suffix().str();
  static const std::regex other_than(
      R"(\bthe (?:three |two )?blocks other than the (red|blue|yellow|green) (?:one|block)\b)");
  while (std::regex_search(s, m, other_than))
    s = m.prefix().str() + blocks_except(world, m[1]) + m.suffix().str();
  static const std::regex all_blocks(
      R"(\ball (?:the |four |of the )*blocks\b|\bthe blocks\b(?= (?:in|on) (?:the|it)\b))");
  s = std::regex_replace(s, all_blocks, blocks_except(world, ""));
  // "leave the red block where it is": nothing to do for it.
  static const Rewrite leave{
      std::regex(
          R"(,? ?(?:and )?(?:leave|keep) the (?:red|blue|yellow|green) (?:block|bowl) where it is\b)"),
      ""};
  static const Rewrite beside_it{std::regex(R"(\bbeside it (on|at) )"), "$1 "};
  s = rewritten(s, leave);
  s = rewritten(s, beside_it);
  return s;
}

/// The patterns that name the spots and areas of one world, compiled once per parse.
struct WorldPatterns {
  /// For qualify_areas: any spot (longest first), optionally followed by "of/on the <area>";
  /// only for worlds with two areas or more.
  std::optional<std::regex> qualified_spot;
  /// For find_mentions: each spot (longest first) with its optional "of/on the <area>" suffix.
  std::vector<std::pair<std::string, std::regex>> spot_mentions;

  explicit WorldPatterns(const TextWorld& world) {
    std::vector<std::string> spots, areas;
    for (const auto& a : world.areas) {
      areas.push_back(a.name);
      for (const auto& s : a.spots) spots.push_back(s);
    }
    std::sort(spots.begin(), spots.end(), [](auto& a, auto& b) { return a.size() > b.size(); });
    std::string area_alt;
    for (const auto& a : areas) area_alt += (area_alt.empty() ? "" : "|") + a;
    for (const auto& spot : spots) {
      spot_mentions.emplace_back(spot, std::regex("\\b" + spot + "\\b(?: (?:of|on) the (" +
                                                  area_alt + "|table|counter))?"));
    }
    if (areas.size() < 2) return;
    spots.erase(std::unique(spots.begin(), spots.end()), spots.end());
    std::string spot_alt;
    for (const auto& s : spots) spot_alt += (spot_alt.empty() ? "" : "|") + s;
    qualified_spot.emplace("\\b(" + spot_alt + ")\\b( (?:of|on) the (" + area_alt + "))?");
  }
};

/// Gives every unqualified spot of a sentence the area of the nearest qualified spot after it
/// ("the bottom left corner and ... the bottom right corner of the living room table"), else
/// before.
std::string qualify_areas(const std::string& sentence, const WorldPatterns& patterns) {
  if (!patterns.qualified_spot) return sentence;
  const std::regex& spot_re = *patterns.qualified_spot;
  struct Hit {
    std::size_t end;
    std::string area;
  };
  std::vector<Hit> hits;
  for (std::sregex_iterator it(sentence.begin(), sentence.end(), spot_re), e; it != e; ++it) {
    hits.push_back({static_cast<std::size_t>(it->position(0) + it->length(0)),
                    (*it)[3].matched ? (*it)[3].str() : ""});
  }
  std::string out = sentence;
  for (std::size_t i = hits.size(); i-- > 0;) {
    if (!hits[i].area.empty()) continue;
    std::string area;
    for (std::size_t j = i + 1; j < hits.size() && area.empty(); ++j) area = hits[j].area;
    for (std::size_t j = i; j-- > 0 && area.empty();) area = hits[j].area;
    if (!area.empty()) out.insert(hits[i].end, " of the " + area);
  }
  return out;
}

/// A thing mentioned in a clause.
struct Mention {
  enum class Kind { object, spot, room, pronoun } kind;
  std::string value;
  std::string area;  ///< spots: the area it is qualified by
  std::size_t position;
  std::size_t end;
  bool after_preposition = false;  ///< directly after on/in/to/at (a target)
};

std::vector<Mention> find_mentions(const std::string& clause, const TextWorld& world,
                                   const WorldPatterns& patterns) {
  std::vector<Mention> found;
  std::vector<bool> used(clause.size() + 1, false);
  auto claim = [&](std::size_t at, std::size_t len) {
    for (std::size_t i = at; i < at + len; ++i) {
      if (used[i]) return false;
    }
    for (std::size_t i = at; i < at + len; ++i) used[i] = true;
    return true;
  };
  std::vector<std::string> areas;
  std::set<std::string> rooms;
  for (const auto& a : world.areas) {
    areas.push_back(a.name);
    rooms.insert(a.room);
  }
  for (const auto& [spot, re] : patterns.spot_mentions) {
    for (std::sregex_iterator it(clause.begin(), clause.end(), re), e; it != e; ++it) {
      auto at = static_cast<std::size_t>(it->position(0));
      auto len = static_cast<std::size_t>(it->length(0));
      if (!claim(at, len)) continue;
      std::string area = (*it)[1].matched ? (*it)[1].str() : "";
      if (area == "table" || area == "counter") {
        for (const auto& a : areas) {
          if (a.ends_with(area)) area = a;
        }
      }
      found.push_back({Mention::Kind::spot, spot, area, at, at + len});
    }
  }
  static const std::regex colour_list(
      R"(\b((?:(?:red|blue|yellow|green)(?:\s*,\s*(?:and\s+)?|\s+and\s+|\s+))*(?:red|blue|yellow|green))\s+(block|bowl)s?\b)");
  for (std::sregex_iterator it(clause.begin(), clause.end(), colour_list), e; it != e; ++it) {
    auto at = static_cast<std::size_t>(it->position(0));
    if (!claim(at, static_cast<std::size_t>(it->length(0)))) continue;
    const std::string colours = (*it)[1];
    static const std::regex colour(R"(red|blue|yellow|green)");
    for (std::sregex_iterator c(colours.begin(), colours.end(), colour), ce; c != ce; ++c) {
      auto p = at + static_cast<std::size_t>(c->position(0));
      found.push_back(
          {Mention::Kind::object, c->str() + " " + (*it)[2].str(), "", p, p + c->length(0)});
    }
  }
  static const std::regex bare(R"(\b(red|blue|yellow|green)\b)");
  for (std::sregex_iterator it(clause.begin(), clause.end(), bare), e; it != e; ++it) {
    auto at = static_cast<std::size_t>(it->position(0));
    if (claim(at, static_cast<std::size_t>(it->length(0)))) {
      found.push_back({Mention::Kind::object, it->str() + " block", "", at, at + it->length(0)});
    }
  }
  static const std::regex bowl_word(R"(\b(?:the |a )?bowl\b)");
  for (std::sregex_iterator it(clause.begin(), clause.end(), bowl_word), e; it != e; ++it) {
    auto at = static_cast<std::size_t>(it->position(0));
    std::vector<std::string> bowls;
    for (const auto& o : world.objects) {
      if (o.name.ends_with("bowl")) bowls.push_back(o.name);
    }
    if (bowls.size() == 1 && claim(at, static_cast<std::size_t>(it->length(0)))) {
      found.push_back({Mention::Kind::object, bowls[0], "", at, at + it->length(0)});
    }
  }
  for (const auto& room : rooms) {
    for (auto at = clause.find(room); at != std::string::npos; at = clause.find(room, at + 1)) {
      if (claim(at, room.size()))
        found.push_back({Mention::Kind::room, room, "", at, at + room.size()});
    }
  }
  static const std::regex pronoun(R"(\b(it|them)\b)");
  for (std::sregex_iterator it(clause.begin(), clause.end(), pronoun), e; it != e; ++it) {
    auto at = static_cast<std::size_t>(it->position(0));
    if (claim(at, static_cast<std::size_t>(it->length(0)))) {
      found.push_back({Mention::Kind::pronoun, it->str(), "", at, at + it->length(0)});
    }
  }
  std::sort(found.begin(), found.end(),
            [](const Mention& a, const Mention& b) { return a.position < b.position; });
  static const std::regex preposition(R"(\b(on|in|to|at|onto)\s+(?:the\s+|a\s+)?$)");
  for (auto& m : found) {
    std::string before = clause.substr(0, m.position);
    m.after_preposition = std::regex_search(before, preposition);
  }
  return found;
}

std::vector<std::string> split_sentences(const std::string& text) {
  std::vector<std::string> out;
  std::string current;
  for (char c : text) {
    if (c == '.' || c == ';') {
      out.push_back(current);
      current.clear();
    } else {
      current += c;
    }
  }
  out.push_back(current);
  return out;
}

std::vector<std::string> split_clauses(const std::string& sentence) {
  static const std::regex verbs(
      R"(^(put|place|stack|move|set|bring|arrange|pile|build|transfer|carry|drop|position|take|make|keep|leave|swap)\b)");
  static const std::regex joiner(
      R"((?:,\s*|\s+)(?:and\s+then|then|and|after that|finally|also)\s+|,\s+)");
  std::vector<std::string> clauses;
  std::size_t start = 0;
  for (std::sregex_iterator it(sentence.begin(), sentence.end(), joiner), end; it != end; ++it) {
    std::size_t after = static_cast<std::size_t>(it->position(0) + it->length(0));
    std::string rest = sentence.substr(after);
    if (std::regex_search(rest, verbs)) {
      clauses.push_back(sentence.substr(start, static_cast<std::size_t>(it->position(0)) - start));
      start = after;
    }
  }
  clauses.push_back(sentence.substr(start));
  std::vector<std::string> nonempty;
  for (auto& c : clauses) {
    c = std::string(trim(c, kSeparators));
    if (!c.empty()) nonempty.push_back(c);
  }
  return nonempty;
}

/// The fixed patterns of the clause grammar, compiled once.
struct Grammar {
  const std::regex around{R"(\b(counterclockwise|clockwise)\b)"};
  const std::regex counterclockwise{R"(\bcounterclockwise\b)"};
  const std::regex distinct{R"(\b(different|separate|distinct|own|two)\b)"};
  const std::regex corners{R"(\bcorners?\b)"};
  const std::regex room_verb{R"(\b(keep|ends? up|stays?|remain|bring|move|carry|take)\b)"};
  const std::regex matching{R"(\b(same colour|matching)\b)"};
  const std::regex bowls{R"(\bbowls?\b)"};
  const std::regex stacking{R"(\b(stack|stacks|stacked|tower|pile|piled)\b)"};
  const std::regex respectively{R"(\brespectively\b)"};
  const std::regex tower_levels{R"(\b(order of|at the (base|bottom)|with the)\b)"};
  const std::regex level_word{R"(^ (at|on) (the )?(bottom|base|top)\b)"};
  const std::regex alphabetical{R"(\balphabetical\b)"};
  const std::regex top_down{R"(\bfrom the top\b|\btop to bottom\b)"};
  const std::regex top_or_bottom_corners{R"(\b(top|bottom) corners\b)"};
  const std::regex corners_of_area{R"(corners of the ([a-z ]+?)(?:$|,| and))"};
};

const Grammar& grammar() {
  static const Grammar patterns;
  return patterns;
}

class InstructionParser {
 public:
  explicit InstructionParser(const TextWorld& world) : world_(world), patterns_(world) {}

  Result<GoalSpec> parse(const std::string& text) {
    std::string s = normalize_instruction(text);
    s = resolve_colour_descriptions(s);
    s = resolve_places(s, world_);
    for (std::string sentence : split_sentences(s)) {
      sentence = qualify_areas(std::string(trim(sentence, kSeparators)), patterns_);
      for (const auto& clause : split_clauses(sentence)) {
        if (auto st = interpret(clause); !st) return Unexpected<Error>{st.error()};
      }
    }
    if (goal_.placements.empty() && goal_.choices.empty()) {
      return fail("the instruction asks for nothing the model understood");
    }
    return goal_;
  }

 private:
  void place(const std::string& object, Target target) {
    auto& ps = goal_.placements;
    ps.erase(std::remove_if(ps.begin(), ps.end(),
                            [&](const Placement& p) { return p.object == object; }),
             ps.end());
    ps.push_back({object, target});
    last_placed_ = object;
  }

  void chain(const std::vector<std::string>& order, std::optional<Target> base) {
    if (order.empty()) return;
    if (base) place(order[0], *base);
    for (std::size_t i = 1; i < order.size(); ++i)
      place(order[i], {Target::Kind::object, "", order[i - 1]});
    last_placed_ = order.front();
  }

  std::string resolve(const Mention& m) const {
    return m.kind == Mention::Kind::pronoun ? last_placed_ : m.value;
  }

  Target spot_target(const Mention& m) const { return {Target::Kind::spot, m.area, m.value}; }

  Status<> interpret(const std::string& clause) {
    std::vector<Mention> mentions = find_mentions(clause, world_, patterns_);
    for (const auto& m : mentions) {
      if (m.kind == Mention::Kind::object && !world_.object(m.value)) {
        return fail("the instruction mentions the " + m.value +
                    ", which is not in the environment");
      }
      if (m.kind == Mention::Kind::pronoun && last_placed_.empty() && !describes_tower(clause)) {
        return fail("the model cannot tell what 'it' refers to in '" + clause + "'");
      }
    }
    std::vector<const Mention*> objects, spots;
    const Mention* room = nullptr;
    for (const auto& m : mentions) {
      if (m.kind == Mention::Kind::object) objects.push_back(&m);
      if (m.kind == Mention::Kind::spot) spots.push_back(&m);
      if (m.kind == Mention::Kind::room) room = &m;
    }

    if (has(clause, grammar().around)) {
      if (spots.empty() || objects.empty())
        return fail("clockwise placement without a start: '" + clause + "'");
      const Mention* start = spots.back();
      auto it = std::find(kRing.begin(), kRing.end(), start->value);
      if (it == kRing.end())
        return fail("'" + start->value + "' is not a corner to go around from");
      int index = static_cast<int>(it - kRing.begin());
      int step = has(clause, grammar().counterclockwise) ? 3 : 1;
      for (const auto* o : objects) {
        place(o->value, {Target::Kind::spot, start->area, kRing[static_cast<std::size_t>(index)]});
        index = (index + step) % 4;
      }
      return Ok{};
    }

    if (has(clause, grammar().distinct) && has(clause, grammar().corners)) {
      std::vector<std::string> corners = kRing;
      std::smatch m;
      if (std::regex_search(clause, m, grammar().top_or_bottom_corners)) {
        corners.clear();
        for (const auto& c : kRing) {
          if (c.rfind(m[1].str(), 0) == 0) corners.push_back(c);
        }
      }
      std::string area;
      if (std::regex_search(clause, m, grammar().corners_of_area)) {
        for (const auto& a : world_.areas) {
          if (a.name == trim(m[1].str(), kSeparators) || a.name.ends_with(trim(m[1].str(), kSeparators))) area = a.name;
        }
      }
      std::vector<std::string> names;
      for (const auto* o : objects) names.push_back(o->value);
      goal_.choices.push_back({names, corners, area});
      if (!names.empty()) last_placed_ = names.back();
      return Ok{};
    }

    if (room && has(clause, grammar().room_verb) && spots.empty()) {
      for (const auto* o : objects) place(o->value, {Target::Kind::room, "", room->value});
      return Ok{};
    }

    if (has(clause, grammar().matching) && has(clause, grammar().bowls)) {
      for (const auto& o : world_.objects) {
        if (!o.name.ends_with("block")) continue;
        std::string bowl = o.name.substr(0, o.name.find(' ')) + " bowl";
        if (world_.object(bowl)) place(o.name, {Target::Kind::object, "", bowl});
      }
      return Ok{};
    }

    if (has(clause, grammar().stacking)) return interpret_stack(clause, mentions);

    if (has(clause, grammar().respectively)) {
      std::vector<std::string> movers;
      for (const auto* o : objects) movers.push_back(o->value);
      if (movers.size() != spots.size())
        return fail("'respectively' pairs unequal lists in '" + clause + "'");
      for (std::size_t i = 0; i < movers.size(); ++i) place(movers[i], spot_target(*spots[i]));
      return Ok{};
    }
    return interpret_puts(clause, mentions);
  }

  /// "put A on S1 and B on S2", "put A and B in the bowl", "put B in it", "set A on S, place B on
  /// it".
  Status<> interpret_puts(const std::string& clause, const std::vector<Mention>& mentions) {
    std::vector<std::string> pending;
    bool placed_any = false;
    for (const auto& m : mentions) {
      if (m.kind == Mention::Kind::room) continue;
      bool target = m.kind == Mention::Kind::spot || (m.after_preposition && !pending.empty());
      if (!target) {
        if (m.kind == Mention::Kind::object || m.kind == Mention::Kind::pronoun)
          pending.push_back(resolve(m));
        continue;
      }
      if (pending.empty()) continue;
      if (m.kind == Mention::Kind::spot) {
        // "the bowl on the left side": a spot naming where a bowl is (or goes) picks that bowl.
        place(pending[0], spot_target(m));
        for (std::size_t i = 1; i < pending.size(); ++i)
          place(pending[i], {Target::Kind::object, "", pending[i - 1]});
        last_placed_ = pending[0];
      } else {
        std::string support = resolve(m);
        for (const auto& p : pending) {
          if (p != support) place(p, {Target::Kind::object, "", support});
        }
        last_placed_ = support.ends_with("bowl") ? support : pending.back();
      }
      placed_any = true;
      pending.clear();
    }
    if (!placed_any) return fail("the model did not understand '" + clause + "'");
    return Ok{};
  }

  /// True for a tower described by its levels ("green at the base, yellow on it, red at the top"),
  /// in which "it" means the level below and adds nothing to the order.
  static bool describes_tower(const std::string& clause) {
    return has(clause, grammar().tower_levels);
  }

  /// Stacks: "stack A on B [on S]", "stack A and then C on B", "stack the blocks in the order of
  /// x, y on S", "build a tower on S with A at the bottom, then B, then C on top".
  Status<> interpret_stack(const std::string& clause, const std::vector<Mention>& mentions) {
    std::vector<std::string> order;
    std::optional<std::string> base_object;
    std::optional<Target> base_spot;
    for (const auto& m : mentions) {
      if (m.kind == Mention::Kind::pronoun && describes_tower(clause)) continue;
      if (m.kind == Mention::Kind::spot) {
        base_spot = spot_target(m);
      } else if ((m.kind == Mention::Kind::object || m.kind == Mention::Kind::pronoun) &&
                 m.after_preposition && !has(clause.substr(m.end, 14), grammar().level_word)) {
        base_object = resolve(m);
      } else if (m.kind == Mention::Kind::object || m.kind == Mention::Kind::pronoun) {
        order.push_back(resolve(m));
      }
    }
    auto at = clause.find("order of");
    if (at == std::string::npos) at = clause.find(" with ");
    if (at != std::string::npos) {
      std::vector<std::string> listed;
      for (const auto& m : mentions) {
        if (m.kind == Mention::Kind::object && m.position > at) listed.push_back(m.value);
      }
      if (!listed.empty()) order = listed;
    }
    std::vector<std::string> unique;
    for (const auto& o : order) {
      if (std::find(unique.begin(), unique.end(), o) == unique.end()) unique.push_back(o);
    }
    order = unique;
    if (has(clause, grammar().alphabetical)) std::sort(order.begin(), order.end());
    if (has(clause, grammar().top_down)) std::reverse(order.begin(), order.end());
    if (base_object) {
      order.erase(std::remove(order.begin(), order.end(), *base_object), order.end());
      if (order.empty()) return fail("a stack without blocks in '" + clause + "'");
      if (base_spot) place(*base_object, *base_spot);
      place(order[0], {Target::Kind::object, "", *base_object});
      for (std::size_t i = 1; i < order.size(); ++i)
        place(order[i], {Target::Kind::object, "", order[i - 1]});
      last_placed_ = order.back();
      return Ok{};
    }
    if (order.empty()) return fail("a stack without blocks in '" + clause + "'");
    if (!base_spot && order.size() < 2) return fail("a stack without a place in '" + clause + "'");
    chain(order, base_spot);
    last_placed_ = order.back();
    return Ok{};
  }

  const TextWorld& world_;
  WorldPatterns patterns_;
  GoalSpec goal_;
  std::string last_placed_;
};

}  // namespace

std::string normalize_instruction(const std::string& text) {
  std::string s;
  for (char c : text) s += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (const auto& rewrite : lexicon()) s = rewritten(s, rewrite);
  static const Rewrite middle_of{
      std::regex(R"(\bmiddle of the (table|counter|kitchen counter|living room table)\b)"),
      "middle of the $1"};
  static const Rewrite spaces{std::regex(R"(\s+)"), " "};
  s = rewritten(s, middle_of);
  s = rewritten(s, spaces);
  return std::string(trim(s, kSeparators));
}

Result<GoalSpec> parse_instruction(const std::string& text, const TextWorld& world) {
  return InstructionParser(world).parse(text);
}

}  // namespace lipbench::llm::reference
