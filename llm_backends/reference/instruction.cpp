#include "llm_backends/reference/instruction.h"
#include "util/strings.h"

#include <algorithm>
#include <cstring>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <utility>

namespace lipbench::llm::reference {

namespace {

/// What surrounds the clauses of an instruction and is dropped from their ends.
constexpr std::string_view kSeparators = " ,";

/// `s` without leading and trailing separators, as a string.
std::string trimmed(std::string_view s) { return std::string(trim(s, kSeparators)); }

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

/// Place words and spellings (upper/lower, edge, centre, onto, ...), applied in order after the
/// lexical pass.
const std::vector<Rewrite>& place_words() {
  static const std::vector<Rewrite> table{
      {std::regex(R"(\b(anticlockwise|counter clockwise|counter-clockwise|widdershins)\b)"),
       "counterclockwise"},
      // Compass points as seen on the table's plan (north is the far side) and -most forms.
      {std::regex(R"(\b(?:north|northern)[- ]?(?:west|western)\b)"), "top left"},
      {std::regex(R"(\b(?:north|northern)[- ]?(?:east|eastern)\b)"), "top right"},
      {std::regex(R"(\b(?:south|southern)[- ]?(?:west|western)\b)"), "bottom left"},
      {std::regex(R"(\b(?:south|southern)[- ]?(?:east|eastern)\b)"), "bottom right"},
      {std::regex(R"(\b(?:north|northern|northmost)\b)"), "top"},
      {std::regex(R"(\b(?:south|southern|southmost)\b)"), "bottom"},
      {std::regex(R"(\b(?:west|western|westmost|leftmost|left-most)\b)"), "left"},
      {std::regex(R"(\b(?:east|eastern|eastmost|rightmost|right-most)\b)"), "right"},
      // A move by one spot in a direction: "one place to the left", "a square up".
      {std::regex(
           R"(\b(?:one|a|1|a single) (?:spot|place|position|square|step|space|cell)(?: over)? (?:to the |towards the |in the direction of the )?(left|right|up|down|upward|upwards|downward|downwards|forward|forwards|back|backward|backwards)\b)"),
       "one step $1"},
      {std::regex(R"(\bcolou?r(ed|s)?\b)"), "colour$1"},
      {std::regex(R"(\b(?:far|extreme|very) (left|right)\b)"), "$1"},
      {std::regex(R"(\bback (to|in|into|on|onto|at|where)\b)"), "$1"},
      {std::regex(R"(\b(upper|far|rear|back)\b)"), "top"},
      {std::regex(R"(\b(lower|near|front)\b)"), "bottom"},
      {std::regex(R"(\b(top|bottom)-(left|right)\b)"), "$1 $2"},
      {std::regex(R"(\b(left|right) (top|bottom)\b)"), "$2 $1"},
      {std::regex(R"(\b(top|bottom) (left|right) (edge|corners?|angle|spot|end)\b)"),
       "$1 $2 corner"},
      {std::regex(R"(\b(top|bottom) (left|right)\b(?! corner))"), "$1 $2 corner"},
      {std::regex(R"(\b(top|bottom|left|right) (edge|end|border)\b)"), "$1 side"},
      {std::regex(R"(\b(top|bottom|left|right)-hand side\b)"), "$1 side"},
      {std::regex(R"(\b(centre|center|central|centered|centred)\b)"), "middle"},
      {std::regex(R"(\b(onto|on to|on top of|atop|upon)\b)"), "on"},
      // "the top of the table", "the left of the kitchen counter": its sides.
      {std::regex(
           R"(\bthe (top|bottom|left|right) of the ((?:living room |kitchen )?(?:table|counter))\b)"),
       "the $1 side of the $2"},
      // "to its right", "on their left": the spot beside the object just named.
      {std::regex(R"(\b(?:to|on|at) (?:the )?(?:its|their) (left|right)(?: side)?\b)"),
       "on the spot to the $1 of it"},
      // A bare side: "on the left", "to the right" (not "to the left of", "the left corner").
      {std::regex(
           R"(\b(on|at|to|in|towards|toward) the (left|right)\b(?!(?: |-)(?:side|corner|corners|hand|of|edge|end|border|bottom|top))(?!-))"),
       "$1 the $2 side"},
      {std::regex(R"(\b(inside|into|within)\b)"), "in"},
      // Wishes and checks are the instruction itself: "make sure that A is on S", "I want A on S".
      {std::regex(
           R"((^|[.;:] |, then |, and |, )(?:please )?(?:make sure|ensure|see to it|i want|i would like|i'd like|we want|we need|i need|arrange it so|arrange things so)(?: that)? )"),
       "$1"},
      // "both" before a place: the objects go there together ("A and B both on the top side").
      {std::regex(
           R"(\b(?:the )?(?:two )?corners,? (?:that are |which are |that lie |lying )?(?:both )?(?:on|at|along|of) the (top|bottom|left|right) (?:side|edge)\b)"),
       "the two $1 corners"},
      {std::regex(R"(\b(corners?),? both (?:on|at|along) the (top|bottom|left|right) side\b)"),
       "$2 $1"},
      // The objects just named together: "put both of them on the middle", "stack both on X".
      {std::regex(
           R"(\b(put|place|stack|move|set|pile|bring|carry|take) (?:both of them|the two of them|both(?! (?:the|of the|red|blue|yellow|green|blocks|bowls)\b)|the pair|the stack|the tower|the pile|the whole stack|the whole tower|all of them)\b)"),
       "$1 them"},
      {std::regex(R"(\bboth (on|in|at) )"), "$1 "},
      // Possessives of areas: "the kitchen counter's top right corner".
      {std::regex(
           R"(\bthe ((?:living room |kitchen )?(?:table|counter))'s ((?:top|bottom) (?:left|right) corner|(?:top|bottom|left|right) side|middle|handover)\b)"),
       "the $2 of the $1"},
      // Sequence words are clause joiners: "first", "next", "finally", "after that".
      {std::regex(
           R"((^|[.;:] )(?:first|firstly|first of all|second|secondly|third|thirdly|fourth|next(?! to\b)|finally|lastly|last|then|afterwards|after that|after this|subsequently|to begin|to begin with|to start|to start with|start by|begin by|in the end|to finish|at last)(?:,)? )"),
       "$1"},
      {std::regex(
           R"(,? (?:and )?(?:next(?! to\b)|finally|lastly|afterwards|after that|after this|subsequently|once that is done|when that is done|once you have done that|once this is done|when you are done|having done that|after doing that|in the end|to finish|second|secondly|third|thirdly),? )"),
       ", then "},
  };
  return table;
}

/// The words that are clause boundaries, after which a verb starts a clause.
bool is_boundary(const std::string& token) {
  static const std::set<std::string> words{",",    ";",      ":",       ".",     "and",
                                           "then", "next",   "finally", "first", "also",
                                           "now",  "please", "lastly"};
  return words.count(token) > 0;
}

/// The verbs the clause grammar knows by name; other verbs are rewritten to one of these by the
/// action their WordNet senses name.
const std::set<std::string>& grammar_verbs() {
  static const std::set<std::string> verbs{
      "put",   "place",    "stack", "move",  "set",      "bring", "arrange", "pile",
      "build", "transfer", "carry", "drop",  "position", "take",  "make",    "keep",
      "leave", "swap",     "fill",  "empty", "gather",   "return"};
  return verbs;
}

std::string canonical_verb(Action action) {
  switch (action) {
    case Action::place:
      return "put";
    case Action::stack:
      return "stack";
    case Action::swap:
      return "swap";
    case Action::fill:
      return "fill";
    case Action::empty:
      return "empty";
    case Action::gather:
      return "gather";
    case Action::arrange:
      return "arrange";
    case Action::none:
      break;
  }
  return "";
}

/// Splits lower-case text into words (with inner hyphens and apostrophes) and punctuation.
std::vector<std::string> tokens_of(const std::string& text) {
  static const std::regex token(R"([a-z0-9]+(?:['-][a-z0-9]+)*|[^a-z0-9\s])");
  std::vector<std::string> out;
  for (std::sregex_iterator it(text.begin(), text.end(), token), e; it != e; ++it)
    out.push_back(it->str());
  return out;
}

std::string joined(const std::vector<std::string>& tokens) {
  std::string out;
  for (const auto& t : tokens) {
    const bool tight = t == "," || t == "." || t == ";" || t == ":" || t == "?" || t == "!";
    if (!out.empty() && !tight) out += ' ';
    out += t;
  }
  return out;
}

/// "the red block and the yellow block" for a list of colours and a kind.
std::string spelled_list(const std::vector<std::string>& colours, const std::string& kind) {
  std::string out;
  for (std::size_t i = 0; i < colours.size(); ++i) {
    out += (i == 0                    ? ""
            : i + 1 == colours.size() ? " and "
                                      : ", ") +
           ("the " + colours[i] + " " + kind);
  }
  return out;
}

/// The nouns of places after which a relation word may follow ("the corner opposite ...").
bool is_place_head(const std::string& token) {
  static const std::set<std::string> heads{"corner",   "side",   "spot",  "place",
                                           "position", "square", "point", "one"};
  return heads.count(token) > 0;
}

/// The relation words the semantic layer reads as they are (not rewritten from WordNet).
const std::set<std::string>& relation_words_read() {
  static const std::set<std::string> words{
      "opposite",     "diagonal",    "diagonally", "below",     "under",
      "beneath",      "underneath",  "above",      "over",      "behind",
      "left",         "right",       "across",     "adjacent",  "next",
      "beside",       "alongside",   "near",       "front",     "top",
      "bottom",       "up",          "down",       "clockwise", "counterclockwise",
      "after",        "before",      "that",       "which",     "directly",
      "immediately",  "just",        "to",         "of",        "from",
      "on",           "in",          "at",         "is",        "lies",
      "sits",         "follows",     "following",  "the",       "and",
      "neighbouring", "neighboring", "nearest"};
  return words;
}

/// The lexical pass: descriptions by the colour of a thing, colour terms, colour classes,
/// object nouns and verbs, each looked up in the lexicon.
std::string lexical_pass(const std::string& lowered, const Lexicon& lexicon) {
  std::string s = lowered;
  std::smatch m;
  // "the block that is (has, shares) the colour of (a) lemon", "the block with the colour of
  // grass", "the block coloured like the sky".
  static const std::regex described(
      R"(\b(?:the|a|an) ([a-z]+) (?:that|which) (?:is|has|shares|matches|is in) (?:the )?colou?r of (?:the |a |an |ripe |fresh |clear )?([a-z]+)\b|\b(?:the|a|an) ([a-z]+) (?:with|of|in|having|sharing|matching)? ?the colou?r of (?:the |a |an |ripe |fresh |clear )?([a-z]+)\b|\b(?:the|a|an) ([a-z]+) colou?red like (?:the |a |an )?([a-z]+)\b)");
  std::string out;
  while (std::regex_search(s, m, described)) {
    int noun = m[1].matched ? 1 : m[3].matched ? 3 : 5;
    std::string colour = lexicon.colour_of_thing(m[noun + 1]);
    out += m.prefix().str();
    out += colour.empty() ? m.str() : "the " + colour + " " + m[noun].str();
    s = m.suffix().str();
  }
  s = out + s;

  std::vector<std::string> tokens = tokens_of(s);
  std::vector<std::string> result;
  for (std::size_t i = 0; i < tokens.size(); ++i) {
    const std::string& t = tokens[i];
    if (!std::isalpha(static_cast<unsigned char>(t[0]))) {
      result.push_back(t);
      continue;
    }
    // Words of places and orders keep their meaning whatever other senses WordNet gives them
    // ("lower" is also "low", whose synset holds "blue" in the sense "depressed").
    static const std::set<std::string> place_words_kept{
        "top",    "bottom",  "left",    "right", "side",  "sides",   "corner", "corners",
        "middle", "upper",   "lower",   "far",   "near",  "edge",    "edges",  "centre",
        "center", "table",   "counter", "base",  "front", "back",    "rear",   "order",
        "end",    "kitchen", "living",  "room",  "shelf", "handover"};
    if (place_words_kept.count(t)) {
      result.push_back(t);
      continue;
    }
    const bool clause_start = result.empty() || is_boundary(result.back());
    // Verbs at the start of a clause.
    if (clause_start && !grammar_verbs().count(t)) {
      if (std::string verb = canonical_verb(lexicon.action_of(t)); !verb.empty()) {
        result.push_back(verb);
        continue;
      }
    }
    // Colour temperature before a plural noun: "the warm blocks", "the cool-coloured cubes".
    std::string base = t;
    for (const char* suffix : {"-coloured", "-colored", "-colour", "-color"}) {
      if (base.ends_with(suffix)) base.resize(base.size() - std::string(suffix).size());
    }
    const std::string next = i + 1 < tokens.size() ? tokens[i + 1] : "";
    const std::string next_kind = next.empty() ? "" : lexicon.kind_of(next);
    if (!next_kind.empty()) {
      // "the warm blocks", and with a quantifier also in the singular: "every cool block".
      const auto colours = lexicon.colour_class(base);
      static const std::set<std::string> quantifiers{"every", "each", "all", "both", "any"};
      const bool quantified = !result.empty() && quantifiers.count(result.back());
      if (!colours.empty() && (next.ends_with("s") || quantified)) {
        if (!result.empty() && (result.back() == "the" || quantified)) result.pop_back();
        result.push_back(spelled_list(colours, next_kind));
        ++i;
        continue;
      }
    }
    if (std::string colour = lexicon.colour_of(t); !colour.empty()) {
      result.push_back(colour);
      continue;
    }
    // A word WordNet lacks, before an object noun, by its stem ("viridian").
    if (!next_kind.empty()) {
      if (std::string colour = lexicon.colour_by_stem(t); !colour.empty()) {
        result.push_back(colour);
        continue;
      }
    }
    // A spatial word after a place noun, by the relation WordNet relates it to ("the corner
    // kitty-corner to X" -> "the corner opposite to X", "the side underneath" -> "below").
    if (!result.empty() && is_place_head(result.back()) && !relation_words_read().count(t)) {
      if (std::string relation = lexicon.relation_of(t);
          !relation.empty() && relation != "adjacent") {
        result.push_back(relation);
        continue;
      }
    }
    if (std::string kind = lexicon.kind_of(t); !kind.empty()) {
      const bool plural = t.size() > 3 && t.ends_with("s") && !t.ends_with("ss");
      result.push_back(kind + (plural ? "s" : ""));
      continue;
    }
    result.push_back(t);
  }
  return joined(result);
}

/// "the green one(s)": the object of that colour the world has, when it has one; after "in" a
/// bowl of that colour; else the kind of the latest object of that colour named before (else of
/// the latest object named, else a block).
std::string resolve_ones(const std::string& text, const TextWorld& world) {
  static const std::regex one(R"(\b(red|blue|yellow|green) (ones?)\b)");
  static const std::regex object(R"(\b(red|blue|yellow|green)? ?(block|bowl)s?\b)");
  std::string out;
  std::size_t last = 0;
  for (std::sregex_iterator it(text.begin(), text.end(), one), e; it != e; ++it) {
    const auto at = static_cast<std::size_t>(it->position(0));
    const std::string before = text.substr(0, at);
    const std::string colour = (*it)[1];
    std::string kind, same_colour_kind;
    for (std::sregex_iterator o(before.begin(), before.end(), object), oe; o != oe; ++o) {
      kind = (*o)[2];
      if ((*o)[1] == colour) same_colour_kind = (*o)[2];
    }
    if (!same_colour_kind.empty()) kind = same_colour_kind;
    const bool has_block = world.object(colour + " block") != nullptr;
    const bool has_bowl = world.object(colour + " bowl") != nullptr;
    if (has_block != has_bowl) kind = has_block ? "block" : "bowl";
    if (has_bowl && (before.ends_with(" in the ") || before.ends_with(" into the "))) kind = "bowl";
    if (kind.empty()) kind = "block";
    out += text.substr(last, at - last) + colour + " " + kind + ((*it)[2] == "ones" ? "s" : "");
    last = at + static_cast<std::size_t>(it->length(0));
  }
  return out + text.substr(last);
}

/// "stack the yellow block on the red block after putting the red block in the middle" ->
/// "put the red block in the middle, then stack the yellow block on the red block": clauses
/// introduced by after/once + gerund happen first; before + gerund keeps the order.
std::string reorder_after_clauses(const std::string& text, const Lexicon& lexicon) {
  static const std::regex after(R"(([^.;]+?),? (after|once|before) ([a-z]+ing) ([^.;]+))");
  std::smatch m;
  std::string s = text;
  std::string out;
  while (std::regex_search(s, m, after)) {
    const std::string verb = canonical_verb(lexicon.action_of(m[3]));
    out += m.prefix().str();
    if (verb.empty()) {
      out += m.str();
    } else if (m[2] == "before") {
      out += m[1].str() + ", then " + verb + " " + m[4].str();
    } else {
      // The clause that moves first cannot refer to a place named after it: "there" becomes
      // the place the main clause names ("move B to S after putting A there").
      static const std::regex spot(
          R"(\b(?:top|bottom) (?:left|right) corner|\b(?:top|bottom|left|right) side|\bmiddle)");
      static const std::regex there(R"(\bthere\b)");
      std::string first = m[4].str();
      std::smatch place;
      const std::string main = m[1].str();
      if (std::regex_search(first, there) && std::regex_search(main, place, spot))
        first = std::regex_replace(first, there, "on the " + place.str());
      out += verb + " " + first + ", then " + main;
    }
    s = m.suffix().str();
  }
  return out + s;
}

/// "the red block and the blue block" for colours.
std::string spelled_blocks(const std::vector<std::string>& colours) {
  return spelled_list(colours, "block");
}

/// The blocks present other than those of the excluded colours, as an English list.
std::string blocks_except(const TextWorld& world, const std::vector<std::string>& excluded) {
  std::vector<std::string> colours;
  for (const auto& c : kColours) {
    if (std::find(excluded.begin(), excluded.end(), c) == excluded.end() &&
        world.object(c + " block"))
      colours.push_back(c);
  }
  return spelled_blocks(colours);
}

/// A spot of the 3 x 3 table grid: x is -1 (left), 0, 1 (right); y is -1 (bottom), 0, 1 (top).
struct GridSpot {
  int x, y;
};

std::optional<GridSpot> grid_of(const std::string& spot) {
  static const std::map<std::string, GridSpot> grid{
      {"top left corner", {-1, 1}},     {"top side", {0, 1}},     {"top right corner", {1, 1}},
      {"left side", {-1, 0}},           {"middle", {0, 0}},       {"right side", {1, 0}},
      {"bottom left corner", {-1, -1}}, {"bottom side", {0, -1}}, {"bottom right corner", {1, -1}}};
  auto it = grid.find(spot);
  if (it == grid.end()) return std::nullopt;
  return it->second;
}

std::string spot_at(int x, int y) {
  static const char* names[3][3] = {{"bottom left corner", "left side", "top left corner"},
                                    {"bottom side", "middle", "top side"},
                                    {"bottom right corner", "right side", "top right corner"}};
  return names[x + 1][y + 1];
}

/// True when the spot is of the kind a head noun names: corner, side, or any spot.
bool is_kind(const std::string& head, const GridSpot& g) {
  if (head == "corner") return g.x != 0 && g.y != 0;
  if (head == "side") return (g.x == 0) != (g.y == 0);
  return true;
}

/// The spot a relation leads to from `from`: the first spot of the head's kind in the direction,
/// the reflection through the middle for "opposite", or the next corner around the ring.
std::optional<std::string> related_spot(const std::string& head, const std::string& relation,
                                        const std::string& from) {
  auto g = grid_of(from);
  if (!g) return std::nullopt;
  if (relation == "clockwise" || relation == "counterclockwise") {
    auto it = std::find(kRing.begin(), kRing.end(), from);
    if (it == kRing.end()) return std::nullopt;
    const long step = relation == "clockwise" ? 1 : 3;
    return kRing[static_cast<std::size_t>((it - kRing.begin() + step) % 4)];
  }
  if (relation == "opposite") {
    GridSpot r{-g->x, -g->y};
    if (r.x == g->x && r.y == g->y) return std::nullopt;
    return spot_at(r.x, r.y);
  }
  int dx = 0, dy = 0;
  if (relation == "left") dx = -1;
  if (relation == "right") dx = 1;
  if (relation == "above") dy = 1;
  if (relation == "below") dy = -1;
  if (dx == 0 && dy == 0) return std::nullopt;
  for (int x = g->x + dx, y = g->y + dy; x >= -1 && x <= 1 && y >= -1 && y <= 1; x += dx, y += dy) {
    if (is_kind(head, {x, y})) return spot_at(x, y);
  }
  return std::nullopt;
}

/// The relation a phrase names: left, right, above, below, opposite, clockwise,
/// counterclockwise.
std::string relation_of(const std::string& phrase) {
  if (phrase.find("counterclockwise") != std::string::npos) return "counterclockwise";
  if (phrase.find("clockwise") != std::string::npos) return "clockwise";
  if (phrase.find("left") != std::string::npos) return "left";
  if (phrase.find("right") != std::string::npos) return "right";
  if (phrase.find("above") != std::string::npos || phrase.find("over") != std::string::npos ||
      phrase.find("behind") != std::string::npos)
    return "above";
  if (phrase.find("below") != std::string::npos || phrase.find("under") != std::string::npos ||
      phrase.find("beneath") != std::string::npos || phrase.find("in front") != std::string::npos)
    return "below";
  return "opposite";
}

const std::string kSpotAlternatives =
    "(?:top|bottom) (?:left|right) corner|(?:top|bottom|left|right) side|middle";
const std::string kObjectAlternatives = "(?:red|blue|yellow|green) (?:block|bowl)|bowl";

/// Where an object is meant to be: the spot the text before `at` puts it on, else its spot in
/// the world; empty when neither is known.
std::string spot_of_object(const std::string& text, std::size_t at, const std::string& object,
                           const TextWorld& world) {
  static const std::regex put_there("\\bthe (" + kObjectAlternatives + ") (?:on|in|at|to) the (" +
                                    kSpotAlternatives + ")\\b");
  std::string before = text.substr(0, at), spot;
  for (std::sregex_iterator it(before.begin(), before.end(), put_there), e; it != e; ++it) {
    if ((*it)[1] == object) spot = (*it)[2];
  }
  if (!spot.empty()) return spot;
  if (const TextObject* o = world.object(object); o && o->location.kind == TextLocation::Kind::spot)
    return o->location.name;
  return "";
}

/// The only bowl of the world, or empty.
std::string only_bowl(const TextWorld& world) {
  std::string bowl;
  int count = 0;
  for (const auto& o : world.objects) {
    if (o.name.ends_with("bowl")) {
      bowl = o.name;
      ++count;
    }
  }
  return count == 1 ? bowl : "";
}

/// Relative places ("the corner to the left of the top right corner", "the side opposite it",
/// "the next corner clockwise from X", "the corner that follows X clockwise", "the corner
/// opposite the bowl"), rewritten to the spot they denote. A reference may be a spot, "it" (the
/// latest spot named before) or an object (where the text puts it, else where it is).
std::string resolve_relative_places(std::string s, const TextWorld& world) {
  static const std::string head =
      R"((corner|side|spot|place|position|square|point)(?: of the table)?)";
  static const std::string reference =
      "(?:the )?(" + kSpotAlternatives + "|" + kObjectAlternatives + "|it)";
  static const std::regex relative(
      R"(\bthe (?:next |adjacent |neighbouring |neighboring )?)" + head +
      R"( (?:that is |which is |that lies |lying |that comes |which comes |that sits )?(?:directly |right |just |immediately |diagonally |one )?(?:next )?((?:to the |on the |at the )?(?:left|right) of|above|over|below|under|beneath|underneath|behind|in front of|(?:diagonally )?opposite(?: to| of| from)?|(?:diagonally )?across from|diagonal to|(?:counterclockwise|clockwise) (?:after|from|of|to)|(?:counterclockwise|clockwise)(?: next)? (?:after|from|of|to)) )" +
      reference + R"(\b)");
  static const std::regex follows(
      R"(\bthe (?:next )?(corner|side|spot) (?:that follows|following|after|that comes after|which follows) )" +
      reference + R"( (?:going |moving |when going |if you go )?(clockwise|counterclockwise)\b)");
  static const std::regex next_around(
      R"(\bthe (?:next )?(clockwise|counterclockwise) (corner) (?:after|from) )" + reference +
      R"(\b)");
  static const std::regex last_spot("\\b(" + kSpotAlternatives + ")\\b");
  auto referent = [&](const std::string& text, std::size_t at, const std::string& ref) {
    if (grid_of(ref)) return ref;
    if (ref == "it") {
      std::string before = text.substr(0, at), spot;
      for (std::sregex_iterator it(before.begin(), before.end(), last_spot), e; it != e; ++it)
        spot = (*it)[1];
      return spot;
    }
    std::string object = ref == "bowl" ? only_bowl(world) : ref;
    return object.empty() ? std::string() : spot_of_object(text, at, object, world);
  };
  std::smatch m;
  for (int guard = 0; guard < 16; ++guard) {
    std::optional<std::string> spot;
    if (std::regex_search(s, m, relative)) {
      std::string from = referent(s, static_cast<std::size_t>(m.position(0)), m[3]);
      spot = from.empty() ? std::nullopt : related_spot(m[1], relation_of(m[2]), from);
    } else if (std::regex_search(s, m, follows)) {
      std::string from = referent(s, static_cast<std::size_t>(m.position(0)), m[2]);
      spot = from.empty() ? std::nullopt : related_spot(m[1], m[3], from);
    } else if (std::regex_search(s, m, next_around)) {
      std::string from = referent(s, static_cast<std::size_t>(m.position(0)), m[3]);
      spot = from.empty() ? std::nullopt : related_spot(m[2], m[1], from);
    } else {
      break;
    }
    if (!spot) break;  // left as it is: the residue check reports it
    s = m.prefix().str() + "the " + *spot + m.suffix().str();
  }
  return s;
}

/// References to bowls by place ("the bowl that is on the top left corner"), by exclusion ("the
/// other bowl") and blocks by the colour of a bowl ("the block of the same colour as the bowl").
std::string resolve_object_references(std::string s, const TextWorld& world) {
  std::smatch m;
  static const std::regex bowl_at(
      "\\bthe bowl (?:that is |which is |that stands |that sits |standing |sitting |lying "
      ")?(?:on|at|in) the (" +
      kSpotAlternatives + ")\\b");
  for (int guard = 0; guard < 8 && std::regex_search(s, m, bowl_at); ++guard) {
    // The bowl the text puts on that spot before, else the bowl standing there now.
    static const std::regex named("\\bthe ((?:red|blue|yellow|green) bowl) (?:on|in|at|to) the (" +
                                  kSpotAlternatives + ")\\b");
    std::string before = m.prefix().str(), bowl;
    for (std::sregex_iterator it(before.begin(), before.end(), named), e; it != e; ++it) {
      if ((*it)[2] == m[1].str()) bowl = (*it)[1];
    }
    if (bowl.empty()) {
      for (const auto& o : world.objects) {
        if (o.name.ends_with("bowl") && o.location.kind == TextLocation::Kind::spot &&
            o.location.name == m[1].str())
          bowl = o.name;
      }
    }
    if (bowl.empty()) break;
    s = m.prefix().str() + "the " + bowl + m.suffix().str();
  }
  static const std::regex other_bowl(R"(\bthe other bowl\b)");
  static const std::regex named_bowl(R"(\b(red|blue|yellow|green) bowl\b)");
  while (std::regex_search(s, m, other_bowl)) {
    std::string before = m.prefix().str(), last;
    for (std::sregex_iterator it(before.begin(), before.end(), named_bowl), e; it != e; ++it)
      last = it->str();
    std::vector<std::string> others;
    for (const auto& o : world.objects) {
      if (o.name.ends_with("bowl") && o.name != last) others.push_back(o.name);
    }
    if (last.empty() || others.size() != 1) break;
    s = m.prefix().str() + "the " + others[0] + m.suffix().str();
  }
  static const std::regex same_as_bowl(
      R"(\bthe block (?:of|with|in|that has|that is) the same colour as the ((red|blue|yellow|green) bowl|bowl)\b|\bthe block (?:that )?match(?:es|ing) the ((red|blue|yellow|green) bowl|bowl)\b)");
  while (std::regex_search(s, m, same_as_bowl)) {
    std::string bowl = m[1].matched ? m[1].str() : m[3].str();
    if (bowl == "bowl") bowl = only_bowl(world);
    if (bowl.empty()) break;
    s = m.prefix().str() + "the " + bowl.substr(0, bowl.find(' ')) + " block" + m.suffix().str();
  }
  return s;
}

/// "between A and B" (spots or objects, "between the red and the blue block"): the spot of the
/// grid halfway between their spots, when there is one; left as it is otherwise (not understood).
std::string resolve_between(std::string s, const TextWorld& world) {
  static const std::regex between(
      "\\bbetween (?:the )?((?:red|blue|yellow|green)(?: (?:block|bowl))?|" + kSpotAlternatives +
      ") and (?:the )?(" + kObjectAlternatives + "|" + kSpotAlternatives + ")s?\\b");
  std::smatch m;
  for (int guard = 0; guard < 8 && std::regex_search(s, m, between); ++guard) {
    std::string a = m[1], b = m[2];
    const std::size_t at = static_cast<std::size_t>(m.position(0));
    auto spot_of = [&](const std::string& ref) {
      if (grid_of(ref)) return ref;
      std::string object = ref;
      if (object.find(' ') == std::string::npos) object += b.substr(b.find(' '));
      if (object == "bowl") object = only_bowl(world);
      return spot_of_object(s, at, object, world);
    };
    auto ga = grid_of(spot_of(a)), gb = grid_of(spot_of(b));
    if (!ga || !gb || (ga->x + gb->x) % 2 != 0 || (ga->y + gb->y) % 2 != 0) break;
    const int x = (ga->x + gb->x) / 2, y = (ga->y + gb->y) / 2;
    if ((x == ga->x && y == ga->y) || (x == gb->x && y == gb->y)) break;
    s = m.prefix().str() + "on the " + spot_at(x, y) + m.suffix().str();
  }
  return s;
}

/// Places relative to where an object is: "the red block one step left" (the spot next to it in
/// that direction) and "the red block ... the opposite corner/side" (its reflection through the
/// middle), from where the text puts the object before, else where it is.
std::string resolve_moves(std::string s, const TextWorld& world) {
  std::smatch m;
  static const std::regex step(
      "\\bthe (" + kObjectAlternatives +
      R"() one step (left|right|up|down|upward|upwards|downward|downwards|forward|forwards|back|backward|backwards)\b)");
  for (int guard = 0; guard < 8 && std::regex_search(s, m, step); ++guard) {
    const std::string from =
        spot_of_object(s, static_cast<std::size_t>(m.position(0)), m[1], world);
    const std::string direction = m[2];
    const std::string relation = direction == "left" || direction == "right" ? direction
                                 : direction.starts_with("up") || direction.starts_with("forward")
                                     ? "above"
                                     : "below";
    auto spot = from.empty() ? std::nullopt : related_spot("spot", relation, from);
    if (!spot) break;  // left as it is: "step" is not understood
    s = m.prefix().str() + "the " + m[1].str() + " to the " + *spot + m.suffix().str();
  }
  static const std::regex opposite(
      R"(\bthe opposite (corner|side|spot|place|position|end)\b(?! (?:of|to|from|across)\b))");
  static const std::regex named_object("\\b(" + kObjectAlternatives + ")\\b");
  for (int guard = 0; guard < 8 && std::regex_search(s, m, opposite); ++guard) {
    const std::string before = m.prefix().str();
    std::string object;
    for (std::sregex_iterator it(before.begin(), before.end(), named_object), e; it != e; ++it)
      object = (*it)[1];
    if (object == "bowl") object = only_bowl(world);
    const std::string from = object.empty() ? "" : spot_of_object(s, before.size(), object, world);
    auto spot = from.empty() ? std::nullopt : related_spot(m[1], "opposite", from);
    if (!spot) break;
    s = before + "the " + *spot + m.suffix().str();
  }
  return s;
}

/// Words that refer to the latest spot named before them: "that corner", "the same side",
/// "this spot", "there" (not "there is", not "the table there"), rewritten to that spot.
std::string resolve_spot_pronouns(std::string s) {
  static const std::regex pronoun(
      R"(\b(?:that|this|the same) (?:corner|side|spot|place|position|square)\b|\bthere\b)");
  static const std::regex last_spot("\\b(" + kSpotAlternatives + ")\\b");
  std::smatch m;
  std::size_t from = 0;
  for (int guard = 0; guard < 8; ++guard) {
    const std::string rest = s.substr(from);
    if (!std::regex_search(rest, m, pronoun)) break;
    const std::size_t at = from + static_cast<std::size_t>(m.position(0));
    const std::size_t end = at + static_cast<std::size_t>(m.length(0));
    const std::string before = s.substr(0, at), after = s.substr(end);
    from = end;
    if (m.str() == "there" &&
        (before.ends_with("table ") || before.ends_with("counter ") || before.ends_with("room ") ||
         before.ends_with("kitchen ") || after.starts_with(" is") || after.starts_with(" are")))
      continue;
    std::string spot;
    for (std::sregex_iterator it(before.begin(), before.end(), last_spot), e; it != e; ++it)
      spot = (*it)[1];
    if (spot.empty()) continue;
    const std::string with = m.str() == "there" ? "on the " + spot : "the " + spot;
    s = before + with + after;
    from = before.size() + with.size();
  }
  return s;
}

/// Relational descriptions of places and sets, rewritten to what they denote.
std::string resolve_places(std::string s, const TextWorld& world) {
  std::smatch m;
  // Fronted places: "into the green bowl put the blue block" -> "put the blue block in the green
  // bowl".
  static const std::regex fronted(
      R"((^|[.;:] |, then |, )(in|on) the ((?:red|blue|yellow|green) (?:block|bowl)|bowl|(?:top|bottom) (?:left|right) corner|(?:top|bottom|left|right) side|middle),? (put|place|set|drop|stack) ([^.;,]+))");
  s = std::regex_replace(s, fronted, "$1$4 $5 $2 the $3");
  // "fill the bowl with A and B" -> "put A and B in the bowl".
  static const std::regex fill(
      R"(\bfill (the (?:(?:red|blue|yellow|green) )?bowl|it) (?:up )?with ([^.;]+?)(?=$|[.;]|, then |, and (?:put|stack|place|move|set)\b))");
  s = std::regex_replace(s, fill, "put $2 in $1");
  static const std::regex not_corner(
      R"(\bthe (top|bottom) corner that is not the \1 (left|right) corner\b)");
  while (std::regex_search(s, m, not_corner)) {
    s = m.prefix().str() + "the " + m[1].str() + " " + (m[2] == "left" ? "right" : "left") +
        " corner" + m.suffix().str();
  }
  // "put B under A": A goes on B.
  static const Rewrite under_object{
      std::regex(
          R"(\bthe ((?:red|blue|yellow|green) (?:block|bowl)) (?:under|beneath|below|underneath) the ((?:red|blue|yellow|green) block)\b)"),
      "the $2 on the $1"};
  s = rewritten(s, under_object);
  // "to the left of the blue block": the spot beside where the block is (or goes).
  static const Rewrite beside_object{
      std::regex(
          R"(\b(?:to|on|at) the (left|right) (?:hand side )?of the ((?:red|blue|yellow|green) (?:block|bowl))\b)"),
      "on the spot to the $1 of the $2"};
  s = rewritten(s, beside_object);
  s = resolve_between(s, world);
  // "do not move the red block", "leave the blue block alone": nothing to do for it.
  static const Rewrite untouched{
      std::regex(
          R"((?:,? (?:and |but )?)?\b(?:do not|don't|dont|never|please do not|without) (?:move|moving|touch|touching|disturb|disturbing|shift|shifting|pick up|picking up) the (?:red|blue|yellow|green) (?:block|bowl)(?: at all)?\b)"),
      ""};
  s = rewritten(s, untouched);
  // ", which should be in the middle": a placement of the object just named.
  static const std::regex which_goes(
      R"(,? (?:which|that) (?:should |must |has to |needs to |is to |will |shall |ought to )?(?:be placed |be put |be set |be |go |goes |stand |sit |end up |ends up |stay |stays |remain |remains |lie )(on|in|at) )");
  static const std::regex named_object(R"(\b(?:red|blue|yellow|green) (?:block|bowl)\b)");
  for (int guard = 0; guard < 8 && std::regex_search(s, m, which_goes); ++guard) {
    const std::string before = m.prefix().str();
    std::string last;
    for (std::sregex_iterator it(before.begin(), before.end(), named_object), e; it != e; ++it)
      last = it->str();
    if (last.empty()) break;
    s = before + ", and put the " + last + " " + m[1].str() + " " + m.suffix().str();
  }
  // "switch the red and blue blocks": two objects named in one phrase.
  static const Rewrite pair_of{
      std::regex(
          R"(\b(swap|exchange|switch|trade|interchange)(?: the (?:positions|places|spots|locations) of)? the (red|blue|yellow|green) and (?:the )?(red|blue|yellow|green) (block|bowl)s\b)"),
      "$1 the $2 $4 and the $3 $4"};
  s = rewritten(s, pair_of);
  static const std::regex where_now(
      R"(\b(?:(?:to |on |at |in )?the (?:one|corner|side|spot|place|position|square) )?(?:where|in which|on which|at which) the ((?:red|blue|yellow|green) (?:block|bowl)) (?:is|sits|stands|lies|was|currently is|currently sits|currently stands|is now|is right now|is at the moment|is standing|is sitting)(?: now| currently| right now| at the moment| at present)?\b)");
  while (std::regex_search(s, m, where_now)) {
    const TextObject* o = world.object(m[1]);
    std::string place =
        o && o->location.kind == TextLocation::Kind::spot ? "the " + o->location.name : "its place";
    s = m.prefix().str() + place + m.suffix().str();
  }
  s = resolve_object_references(s, world);
  s = resolve_spot_pronouns(s);
  s = resolve_moves(s, world);
  s = resolve_relative_places(s, world);
  static const std::regex swap(
      R"(\b(?:swap|exchange|switch|trade|interchange)(?: the (?:positions|places|spots|locations) of)? the ((?:red|blue|yellow|green) (?:block|bowl)) (?:and|with) the ((?:red|blue|yellow|green) (?:block|bowl))(?:'s)?(?: (?:positions|places|spots|locations))?\b)");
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
      R"(\b(?:every|each|all the|all|the|all of the) blocks? (?:that|which) (?:is not|are not|isn't|aren't) (?:coloured )?(red|blue|yellow|green)\b)");
  while (std::regex_search(s, m, every_not))
    s = m.prefix().str() + blocks_except(world, {m[1]}) + m.suffix().str();
  // Exceptions: "all the blocks except the blue one", "every block but the red block", also with
  // words between ("bring all the blocks to the kitchen except the green one, which ...").
  static const std::regex except(
      R"(\b(?:all|each|every|both)(?: of)?(?: the)?(?: four| other)? blocks?((?: [^,.;]*?)?) (?:except|but|apart from|save|other than|besides|excluding|not including|aside from) (?:for )?the ((?:red|blue|yellow|green)(?:(?:,| and|, and) (?:the )?(?:red|blue|yellow|green))*) (?:block|blocks|one|ones)(,? (?:which|that|who) )?)");
  static const std::regex colour_word(R"(red|blue|yellow|green)");
  while (std::regex_search(s, m, except)) {
    std::vector<std::string> excluded;
    const std::string listed = m[2];
    for (std::sregex_iterator it(listed.begin(), listed.end(), colour_word), e; it != e; ++it)
      excluded.push_back(it->str());
    std::string rest = m[3].matched ? ", and " + spelled_blocks(excluded) + " " : "";
    s = m.prefix().str() + blocks_except(world, excluded) + m[1].str() + rest + m.suffix().str();
  }
  static const std::regex other_than(
      R"(\bthe (?:three |two )?blocks other than the (red|blue|yellow|green) (?:one|block)\b)");
  while (std::regex_search(s, m, other_than))
    s = m.prefix().str() + blocks_except(world, {m[1]}) + m.suffix().str();
  // "the other blocks", "the remaining blocks", "the rest of the blocks": those not named before.
  static const std::regex others(
      R"(\b(?:the |all the |all )?(?:two |three )?(?:other|remaining|rest of the|leftover) blocks\b|\bthe rest(?: of them)?\b|\bthe others\b|\bthe other ones\b)");
  // Blocks named before, also in lists: "the red and blue blocks".
  static const std::regex named_blocks(
      R"(\b((?:(?:red|blue|yellow|green)(?:, and |, | and | ))*(?:red|blue|yellow|green)) blocks?\b)");
  while (std::regex_search(s, m, others)) {
    std::vector<std::string> named;
    const std::string before = m.prefix().str();
    for (std::sregex_iterator it(before.begin(), before.end(), named_blocks), e; it != e; ++it) {
      const std::string list = (*it)[1];
      for (std::sregex_iterator c(list.begin(), list.end(), colour_word), ce; c != ce; ++c)
        named.push_back(c->str());
    }
    s = m.prefix().str() + blocks_except(world, named) + m.suffix().str();
  }
  static const std::regex all_blocks(
      R"(\b(?:all|each|every one|both) (?:the |four |of the |of )*blocks\b|\b(?:every|each) (?:single )?block\b(?! (?:of|that|which)\b)|\bevery(?:thing| object| one of them)\b|\bthe blocks\b(?= (?:in|on) (?:the|it)\b))");
  s = std::regex_replace(s, all_blocks, blocks_except(world, {}));
  // "leave the red block where it is": nothing to do for it.
  static const Rewrite leave{
      std::regex(
          R"(,? ?(?:and )?(?:leave|keep) the (?:red|blue|yellow|green) (?:block|bowl) (?:where it is|in place|where it stands|as it is|as is|untouched|alone|be|unmoved|where it was)\b)"),
      ""};
  // "next to it on the top side", "beside the red block on the left side": the spot says where.
  static const Rewrite beside_it{
      std::regex(
          R"(\b(?:beside|next to|alongside|adjacent to|close to|near|by) (?:it|them|that|the (?:(?:red|blue|yellow|green) )?(?:block|bowl)),? (on|at|in) )"),
      "$1 "};
  s = rewritten(s, leave);
  s = rewritten(s, beside_it);
  // Take-from phrases name where an object is, not where it goes.
  static const Rewrite from{
      std::regex(
          R"(\b(?:from|out of|off) (?:it|them|the (?:(?:red|blue|yellow|green) )?(?:bowl|block|shelf)|the (?:top|bottom) (?:left|right) corner|the (?:top|bottom|left|right) side|the middle)\b)"),
      ""};
  static const Rewrite start_from{
      std::regex(R"(\b(starting|beginning|start|begin|counting|going) (?:from|at|with|on) )"),
      "$1 at "};
  s = rewritten(s, start_from);
  s = rewritten(s, from);
  return s;
}

/// The patterns that name the spots and areas of one world, compiled once per parse.
struct WorldPatterns {
  /// For qualify_areas: any spot (longest first), optionally followed by "of/on the <area>";
  /// only for worlds with two areas or more.
  std::optional<std::regex> qualified_spot;
  /// For find_mentions: each spot (longest first) with its optional "of/on the <area>" suffix.
  std::vector<std::pair<std::string, std::regex>> spot_mentions;
  /// The names of the world's areas.
  std::vector<std::string> areas;

  explicit WorldPatterns(const TextWorld& world) {
    std::vector<std::string> spots;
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
    qualified_spot.emplace("\\b(" + spot_alt + ")\\b( (?:of|on) the (" + area_alt +
                           "|table|counter))?");
  }
};

/// Gives every unqualified spot of a sentence the area of the nearest qualified spot after it
/// ("the bottom left corner and ... the bottom right corner of the living room table"), else
/// before.
std::string qualify_areas(const std::string& sentence, const WorldPatterns& patterns,
                          const std::string& default_area) {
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
    std::string area = default_area;
    for (std::size_t j = i + 1; j < hits.size() && area.empty(); ++j) area = hits[j].area;
    for (std::size_t j = i; j-- > 0 && area.empty();) area = hits[j].area;
    // Else the area the sentence names on its own, the nearest before the spot, else after it
    // ("move the green block to the kitchen counter and put it on the middle").
    std::size_t best_before = std::string::npos, best_after = std::string::npos;
    std::string before_area, after_area;
    for (const auto& a : patterns.areas) {
      if (!area.empty()) break;
      for (auto at = sentence.find(a); at != std::string::npos; at = sentence.find(a, at + 1)) {
        if (at < hits[i].end && (best_before == std::string::npos || at > best_before)) {
          best_before = at;
          before_area = a;
        } else if (at >= hits[i].end && at < best_after) {
          best_after = at;
          after_area = a;
        }
      }
    }
    if (area.empty()) area = before_area.empty() ? after_area : before_area;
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
      R"(^(put|place|stack|move|set|bring|arrange|pile|build|transfer|carry|drop|position|take|make|keep|leave|swap|fill|empty|gather|return|line)\b)");
  // A clause with its own subject: "..., and the yellow block ends up in the kitchen".
  static const std::regex subject(
      R"(^(?:the )?(?:(?:red|blue|yellow|green) (?:block|bowl)|it) (?:goes|go|ends?|should|must|is|are|stays?|remains?|needs?|has|have|belongs?|sits?|will|can|shall|wants?|gets?)\b)");
  static const std::regex place_phrase(R"( (?:on|in|to|at) )");
  static const std::regex joiner(
      R"((?:,\s*|\s+)(?:and\s+then|then|and|after that|finally|also)\s+|,\s+)");
  std::vector<std::string> clauses;
  std::size_t start = 0;
  for (std::sregex_iterator it(sentence.begin(), sentence.end(), joiner), end; it != end; ++it) {
    std::size_t after = static_cast<std::size_t>(it->position(0) + it->length(0));
    std::string rest = sentence.substr(after);
    // A subject starts a clause only after a clause that has its place already ("put A on S and
    // B goes ..."), not inside a coordinated subject ("both A and B are ...").
    const std::string segment =
        " " + sentence.substr(start, static_cast<std::size_t>(it->position(0)) - start) + " ";
    const bool has_place = std::regex_search(segment, place_phrase);
    if (std::regex_search(rest, verbs) || (has_place && std::regex_search(rest, subject))) {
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
  const std::regex distinct{
      R"(\b(different|separate|distinct|own|two|one on each|one in each|one per|one each)\b)"};
  const std::regex corners{R"(\bcorners?\b)"};
  const std::regex plural_corners{R"(\bcorners\b)"};
  const std::regex sides{
      R"(\b(?:sides\b|own side\b|(?:a |their |its )?(?:different|separate|distinct) sides?\b))"};
  const std::regex room_verb{R"(\b(keep|ends? up|stays?|remain|bring|move|carry|take)\b)"};
  const std::regex matching{
      R"(\b(same colour|matching|matches|match|its colour|its own colour|their colour|their own colour|corresponding)\b)"};
  const std::regex bowls{R"(\bbowls?\b)"};
  const std::regex stacking{R"(\b(stack|stacks|stacked|tower|pile|piled|heap)\b)"};
  const std::regex respectively{R"(\brespectively\b)"};
  const std::regex tower_levels{
      R"(\b(order of|at the (base|bottom)|with the|with (red|blue|yellow|green)|(red|blue|yellow|green) (block )?(first|lowest|last|at the bottom|at the base|on the bottom))\b(?! (?:side|left|right|corner)))"};
  const std::regex level_word{R"(^ (at|on) (the )?(bottom|base|top)\b)"};
  const std::regex alphabetical{R"(\balphabetical\b)"};
  const std::regex top_down{R"(\bfrom the top\b|\btop to bottom\b)"};
  const std::regex top_or_bottom_corners{R"(\b(top|bottom|left|right) corners\b)"};
  const std::regex corner_group{
      R"(\b(?:different|separate|distinct|own|two|three|the|four)? ?(?:(top|bottom|left|right) )?corners\b)"};
  const std::regex from_top{R"(\b(top|last) (?:to|down to) (?:the )?(bottom|first)\b)"};
  /// Words of relations and quantifiers the grammar reads only inside the phrases it resolves;
  /// left over in a clause, they mean the model did not understand it.
  const std::regex operators{
      R"(\b(opposite|adjacent|diagonal|diagonally|beneath|under|underneath|between|behind|near|nearest|beside|next to|except|unless|without|not|nor|across|left of|right of|above|below|clockwise after|other|remaining|farthest|closest|empty)\b)"};
  const std::regex tower_words{
      R"(\b(above it|below it|on it|under it|beneath it|on top|at the top|above that|on that)\b)"};
  const std::regex corners_of_area{R"(corners of the ([a-z ]+?)(?:$|,| and))"};
};

const Grammar& grammar() {
  static const Grammar patterns;
  return patterns;
}

/// The first "<modifier> block/bowl" whose modifier the model does not know (a colour other than
/// the four, a size, a material), or empty.
std::string unknown_objects(const std::string& text) {
  static const std::set<std::string> modifiers{
      "red",       "blue",   "yellow",     "green",      "the",
      "a",         "an",     "each",       "every",      "all",
      "both",      "any",    "no",         "other",      "another",
      "remaining", "same",   "last",       "first",      "second",
      "third",     "fourth", "single",     "only",       "one",
      "two",       "three",  "four",       "that",       "this",
      "these",     "those",  "which",      "its",        "their",
      "and",       "or",     "of",         "in",         "on",
      "to",        "from",   "at",         "with",       "per",
      "by",        "into",   "onto",       "put",        "place",
      "stack",     "move",   "set",        "drop",       "bring",
      "take",      "fill",   "empty",      "gather",     "arrange",
      "swap",      "keep",   "leave",      "carry",      "transfer",
      "position",  "pile",   "build",      "make",       "return",
      "line",      "is",     "are",        "be",         "top",
      "bottom",    "lowest", "highest",    "upper",      "lower",
      "next",      "then",   "coloured",   "colour",     "like",
      "as",        "up",     "down",       "over",       "under",
      "above",     "below",  "nearest",    "lone",       "existing",
      "whole",     "entire", "individual", "respective", "corresponding",
      "matching",  "former", "latter",     "left",       "right",
      "middle",    "side",   "corner",     "it",         "them",
      "they",      "for",    "so",         "not",        "but",
      "except",    "than",   "what",       "where",      "when",
      "whose",     "new",    "base"};
  static const std::regex object(R"(\b([a-z]+(?:-[a-z]+)*) (?:blocks?|bowls?)\b)");
  for (std::sregex_iterator it(text.begin(), text.end(), object), e; it != e; ++it) {
    if (!modifiers.count((*it)[1])) return it->str();
  }
  return "";
}

class InstructionParser {
 public:
  explicit InstructionParser(const TextWorld& world) : world_(world), patterns_(world) {}

  Result<GoalSpec> parse(const std::string& text) {
    std::string s = resolve_places(resolve_ones(text, world_), world_);
    if (auto unknown = unknown_objects(s); !unknown.empty())
      return fail("I do not understand '" + unknown + "'");
    for (std::string sentence : split_sentences(s)) {
      std::string area;
      sentence = without_fronted_area(trimmed(sentence), area);
      sentence = qualify_areas(sentence, patterns_, area);
      // "HEAD: BODY". A stack's levels after a colon describe the stack ("heap the blocks in the
      // middle: the blue one at the base, ..."); otherwise the head is a summary ("empty the
      // bowl: put ...", "line up the blocks: ...") that counts only when the model reads it.
      if (auto colon = sentence.find(':'); colon != std::string::npos) {
        const std::string head = trimmed(sentence.substr(0, colon));
        const std::string body = trimmed(sentence.substr(colon + 1));
        if (has(head, grammar().stacking) && !has(body, grammar().stacking)) {
          sentence = head + " with " + body;
        } else {
          GoalSpec before = goal_;
          std::string before_last = last_placed_;
          bool read = true;
          for (const auto& clause : split_clauses(head))
            read = read && static_cast<bool>(interpret(clause));
          held_.clear();
          unused_hold_clause_.clear();
          if (!read) {
            goal_ = before;
            last_placed_ = before_last;
          }
          sentence = body;
        }
      }
      for (const auto& clause : split_clauses(sentence)) {
        if (auto st = interpret(clause); !st) return Unexpected<Error>{st.error()};
      }
    }
    if (!unused_hold_clause_.empty())
      return fail("the model did not understand '" + unused_hold_clause_ + "'");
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

  /// place() on a spot the instruction names for the object (not one a pattern assigns).
  void place_on_named_spot(const std::string& object, Target target) {
    auto& ps = goal_.placements;
    {
      // A spot the reading already puts another object on: on top of what goes there ("put A on
      // S and B there too", "A and B both on S").
      auto same_spot = [&](const Placement& p) {
        return p.object != object && p.target.kind == Target::Kind::spot &&
               p.target.name == target.name &&
               (p.target.area.empty() || target.area.empty() || p.target.area == target.area);
      };
      if (auto it = std::find_if(ps.begin(), ps.end(), same_spot); it != ps.end()) {
        std::string top = it->object;
        for (std::size_t steps = 0, moved = 1; moved && steps <= ps.size(); ++steps) {
          moved = 0;
          for (const auto& p : ps) {
            if (p.object != object && p.target.kind == Target::Kind::object &&
                p.target.name == top) {
              top = p.object;
              moved = 1;
              break;
            }
          }
        }
        target = {Target::Kind::object, "", top};
      }
    }
    place(object, target);
  }

  void chain(const std::vector<std::string>& order, std::optional<Target> base) {
    if (order.empty()) return;
    if (base) place(order[0], *base);
    for (std::size_t i = 1; i < order.size(); ++i)
      place(order[i], {Target::Kind::object, "", order[i - 1]});
    last_placed_ = order.front();
  }

  std::string resolve(const Mention& m) const {
    if (m.kind != Mention::Kind::pronoun) return m.value;
    // "them" after a stack is the stack: it moves by its lowest object.
    return m.value == "them" ? base_of(last_placed_) : last_placed_;
  }

  /// The lowest object of the stack the reading puts `object` in (not below a bowl).
  std::string base_of(std::string object) const {
    for (std::size_t steps = 0; steps < goal_.placements.size(); ++steps) {
      auto it = std::find_if(goal_.placements.begin(), goal_.placements.end(),
                             [&](const Placement& p) { return p.object == object; });
      if (it == goal_.placements.end() || it->target.kind != Target::Kind::object ||
          it->target.name.ends_with("bowl"))
        break;
      object = it->target.name;
    }
    return object;
  }

  /// What a mention names; a pronoun right after a clause that only took objects up names them
  /// ("pick up the red and blue blocks and stack them ...").
  std::vector<std::string> resolve_all(const Mention& m) {
    if (m.kind == Mention::Kind::pronoun && !incoming_held_.empty()) {
      unused_hold_clause_.clear();
      return m.value == "them" ? incoming_held_ : std::vector<std::string>{incoming_held_.back()};
    }
    return {resolve(m)};
  }

  Target spot_target(const Mention& m) const { return {Target::Kind::spot, m.area, m.value}; }

  /// A sentence that starts with the area or room it is about ("On the living room table, put
  /// ...", "In the kitchen, ..."): the sentence without it, and in `area` the area its spots
  /// are of. A sentence that names no spot gets the place at its end ("..., in the kitchen").
  std::string without_fronted_area(const std::string& sentence, std::string& area) const {
    for (const char* preposition : {"on the ", "at the ", "in the ", "for the ", "over at the "}) {
      if (!sentence.starts_with(preposition)) continue;
      const std::string rest = sentence.substr(std::strlen(preposition));
      for (const auto& a : world_.areas) {
        for (const std::string& name : {a.name, a.room}) {
          if (name.empty() || !rest.starts_with(name)) continue;
          std::size_t end = name.size();
          if (rest.compare(end, 1, ",") == 0) ++end;
          std::string body = trimmed(rest.substr(end));
          if (body.empty()) return sentence;  // the whole sentence is the phrase
          bool names_spot = false;
          for (const auto& [spot, re] : patterns_.spot_mentions) {
            (void)re;
            names_spot = names_spot || body.find(spot) != std::string::npos;
          }
          if (!names_spot) return body + " in the " + a.room;
          // A room names the area of its only table; two areas in a room: no default.
          std::string only;
          int count = 0;
          for (const auto& other : world_.areas) {
            if (name == a.name ? other.name == a.name : other.room == a.room) {
              only = other.name;
              ++count;
            }
          }
          if (count == 1) area = only;
          return body;
        }
      }
    }
    return sentence;
  }

  Status<> interpret(const std::string& clause) {
    incoming_held_ = std::exchange(held_, {});
    // Relations and quantifiers left over (not resolved to places or objects): not understood.
    const std::string residue = std::regex_replace(clause, grammar().tower_words, "");
    if (has(residue, grammar().operators)) return fail("I do not understand '" + clause + "'");
    std::vector<Mention> mentions = find_mentions(clause, world_, patterns_);
    for (const auto& m : mentions) {
      if (m.kind == Mention::Kind::object && !world_.object(m.value)) {
        return fail("the instruction mentions the " + m.value +
                    ", which is not in the environment");
      }
      const bool object_before =
          std::any_of(mentions.begin(), mentions.end(), [&](const Mention& o) {
            return o.kind == Mention::Kind::object && o.position < m.position;
          });
      if (m.kind == Mention::Kind::pronoun && last_placed_.empty() && !object_before &&
          incoming_held_.empty() && !describes_tower(clause)) {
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

    const bool several = objects.size() >= 2 && spots.empty();
    if ((has(clause, grammar().distinct) || several) && has(clause, grammar().sides) &&
        !has(clause, grammar().corners)) {
      // "each block on its own side", "the blocks on the sides": one object per side.
      std::vector<std::string> names;
      for (const auto* o : objects) names.push_back(o->value);
      goal_.choices.push_back(
          {names, {"top side", "right side", "bottom side", "left side"}, std::string()});
      last_placed_ = names.back();
      return Ok{};
    }
    if ((has(clause, grammar().distinct) || (several && has(clause, grammar().plural_corners))) &&
        has(clause, grammar().corners)) {
      std::string area;
      std::smatch m;
      if (std::regex_search(clause, m, grammar().corners_of_area)) {
        for (const auto& a : world_.areas) {
          if (a.name == trim(m[1].str(), kSeparators) ||
              a.name.ends_with(trim(m[1].str(), kSeparators)))
            area = a.name;
        }
      }
      // Each "corners" phrase takes the objects named before it (and after the previous one):
      // "the cool blocks on the two left corners and the warm blocks on the two right corners".
      std::size_t from = 0;
      std::vector<std::string> names;
      for (std::sregex_iterator g(clause.begin(), clause.end(), grammar().corner_group), e; g != e;
           ++g) {
        const auto at = static_cast<std::size_t>(g->position(0));
        std::vector<std::string> group;
        for (const auto* o : objects) {
          if (o->position >= from && o->position < at) group.push_back(o->value);
        }
        from = at + static_cast<std::size_t>(g->length(0));
        if (group.empty()) continue;
        std::vector<std::string> corners = kRing;
        if ((*g)[1].matched) {
          const std::string side = (*g)[1];
          corners.clear();
          for (const auto& c : kRing) {
            if (c.find(side) != std::string::npos) corners.push_back(c);
          }
        }
        goal_.choices.push_back({group, corners, area});
        names.insert(names.end(), group.begin(), group.end());
      }
      if (names.empty()) {
        for (const auto* o : objects) names.push_back(o->value);
        goal_.choices.push_back({names, kRing, area});
      }
      if (!names.empty()) last_placed_ = names.back();
      return Ok{};
    }

    if (room && spots.empty() && !has(clause, grammar().stacking) &&
        std::none_of(objects.begin(), objects.end(),
                     [](const Mention* o) { return o->after_preposition; })) {
      // Each room takes the objects named before it; objects after the last room take that one.
      std::vector<std::string> pending;
      std::string last_room;
      for (const auto& m : mentions) {
        if (m.kind == Mention::Kind::object) pending.push_back(m.value);
        if (m.kind != Mention::Kind::room) continue;
        for (const auto& o : pending) place(o, {Target::Kind::room, "", m.value});
        pending.clear();
        last_room = m.value;
      }
      for (const auto& o : pending) place(o, {Target::Kind::room, "", last_room});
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

    if (has(clause, grammar().stacking)) {
      // "pile the green block on it and the red block on the green block": pairs, not a list.
      const auto targets = std::count_if(mentions.begin(), mentions.end(), [](const Mention& m) {
        return m.kind != Mention::Kind::spot && m.kind != Mention::Kind::room &&
               m.after_preposition;
      });
      if (targets >= 2 && !describes_tower(clause)) return interpret_puts(clause, mentions);
      return interpret_stack(clause, mentions);
    }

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
    support_.clear();
    bool placed_any = false;
    for (const auto& m : mentions) {
      if (m.kind == Mention::Kind::room) continue;
      bool target = m.kind == Mention::Kind::spot || (m.after_preposition && !pending.empty());
      if (!target) {
        if (m.kind == Mention::Kind::object || m.kind == Mention::Kind::pronoun) {
          for (const auto& o : resolve_all(m)) pending.push_back(o);
        }
        continue;
      }
      if (pending.empty()) {
        // "put A on B in the top right corner": B stands on that spot.
        if (m.kind == Mention::Kind::spot && !support_.empty())
          place_on_named_spot(support_, spot_target(m));
        support_.clear();
        continue;
      }
      support_.clear();
      if (m.kind == Mention::Kind::spot) {
        // "the bowl on the left side": a spot naming where a bowl is (or goes) picks that bowl.
        place_on_named_spot(pending[0], spot_target(m));
        for (std::size_t i = 1; i < pending.size(); ++i)
          place(pending[i], {Target::Kind::object, "", pending[i - 1]});
        last_placed_ = pending[0];
      } else {
        std::string support = resolve(m);
        for (const auto& p : pending) {
          if (p != support) place(p, {Target::Kind::object, "", support});
        }
        support_ = support;
        last_placed_ = support.ends_with("bowl") ? support : pending.back();
      }
      placed_any = true;
      pending.clear();
    }
    if (!placed_any && !pending.empty() && held_.empty()) {
      // "pick up the green block (and put it on ...)": objects the next clause refers back to.
      held_ = pending;
      unused_hold_clause_ = clause;
      return Ok{};
    }
    if (!placed_any) return fail("the model did not understand '" + clause + "'");
    return Ok{};
  }

  /// The colours the clause calls the top level ("red at the top", "red last").
  static std::set<std::string> top_levels(const std::string& clause) {
    static const std::regex top(
        R"(\b(red|blue|yellow|green) (?:block |one )?(?:at the top|on top|last|highest|uppermost|at the end)\b(?! (?:side|left|right|corner)))");
    std::set<std::string> colours;
    for (std::sregex_iterator it(clause.begin(), clause.end(), top), e; it != e; ++it)
      colours.insert((*it)[1]);
    return colours;
  }

  /// The colours the clause calls the bottom level ("green first", "blue lowest").
  static std::set<std::string> bottom_levels(const std::string& clause) {
    static const std::regex bottom(
        R"(\b(red|blue|yellow|green) (?:block |one )?(?:first|lowest|at the bottom|at the base|on the bottom)\b(?! (?:side|left|right|corner)))");
    std::set<std::string> colours;
    for (std::sregex_iterator it(clause.begin(), clause.end(), bottom), e; it != e; ++it)
      colours.insert((*it)[1]);
    return colours;
  }

  static bool is_top_level(const std::string& clause, const std::string& object) {
    return top_levels(clause).count(object.substr(0, object.find(' '))) > 0;
  }

  /// The order with the objects the clause calls first/lowest moved to the bottom and those it
  /// calls last/highest moved to the top.
  static std::vector<std::string> with_explicit_ends(const std::string& clause,
                                                     std::vector<std::string> order) {
    const auto bottom = bottom_levels(clause), top = top_levels(clause);
    for (const auto& o : std::vector<std::string>(order)) {
      const std::string colour = o.substr(0, o.find(' '));
      if (bottom.count(colour)) {
        order.erase(std::find(order.begin(), order.end(), o));
        order.insert(order.begin(), o);
      } else if (top.count(colour)) {
        order.erase(std::find(order.begin(), order.end(), o));
        order.push_back(o);
      }
    }
    return order;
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
        for (const auto& o : resolve_all(m)) order.push_back(o);
      }
    }
    auto at = clause.find("order of");
    if (at == std::string::npos) at = clause.find(" with ");
    if (at != std::string::npos) {
      std::vector<std::string> listed;
      for (const auto& m : mentions) {
        if (m.kind == Mention::Kind::object && m.position > at) listed.push_back(m.value);
      }
      // A partial list ("with red at the bottom") names the lowest levels; the others follow in
      // the order they were named. A level named "at the top" or "last" goes last.
      if (!listed.empty() && clause.find("order of") != std::string::npos) {
        order = listed;  // "in the order of x, y": exactly these levels
      } else if (!listed.empty()) {
        std::vector<std::string> rest;
        for (const auto& o : order) {
          if (std::find(listed.begin(), listed.end(), o) == listed.end()) rest.push_back(o);
        }
        std::vector<std::string> merged = listed;
        if (!rest.empty() && listed.size() == 1 && is_top_level(clause, listed[0])) {
          merged = rest;
          merged.push_back(listed[0]);
        } else {
          merged.insert(merged.end(), rest.begin(), rest.end());
        }
        order = merged;
      }
    }
    // "green first and yellow last", "blue lowest": explicit first and last levels.
    order = with_explicit_ends(clause, order);
    std::vector<std::string> unique;
    for (const auto& o : order) {
      if (std::find(unique.begin(), unique.end(), o) == unique.end()) unique.push_back(o);
    }
    order = unique;
    if (has(clause, grammar().alphabetical)) std::sort(order.begin(), order.end());
    if (has(clause, grammar().top_down) || has(clause, grammar().from_top))
      std::reverse(order.begin(), order.end());
    const Mention* room = nullptr;
    for (const auto& m : mentions) {
      if (m.kind == Mention::Kind::room) room = &m;
    }
    if (!base_spot && room) base_spot = Target{Target::Kind::room, "", room->value};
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
  std::string support_;  ///< the object the latest target of interpret_puts named, if it was one
  std::vector<std::string> held_;           ///< objects the latest clause took up, unplaced
  std::vector<std::string> incoming_held_;  ///< held_ of the clause before the current one
  std::string unused_hold_clause_;          ///< a clause whose objects no later clause placed
};

}  // namespace

std::string normalize_instruction(const std::string& text, const Lexicon& lexicon) {
  std::string s;
  for (char c : text) s += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  // Typographic apostrophes and dashes as ASCII.
  for (auto [from, to] : {std::pair<std::string, std::string>{"\xe2\x80\x99", "'"},
                          {"\xe2\x80\x93", "-"},
                          {"\xe2\x80\x94", ", "}}) {
    for (auto at = s.find(from); at != std::string::npos; at = s.find(from, at))
      s.replace(at, from.size(), to);
  }
  s = lexical_pass(s, lexicon);
  for (const auto& rewrite : place_words()) s = rewritten(s, rewrite);
  s = reorder_after_clauses(s, lexicon);
  static const Rewrite spaces{std::regex(R"(\s+)"), " "};
  static const Rewrite space_before_punctuation{std::regex(R"( ([,.;:]))"), "$1"};
  s = rewritten(s, spaces);
  s = rewritten(s, space_before_punctuation);
  return trimmed(s);
}

Result<GoalSpec> parse_normalized_instruction(const std::string& normalized,
                                              const TextWorld& world) {
  return InstructionParser(world).parse(normalized);
}

Result<GoalSpec> parse_instruction(const std::string& text, const TextWorld& world,
                                   const Lexicon& lexicon) {
  return parse_normalized_instruction(normalize_instruction(text, lexicon), world);
}

}  // namespace lipbench::llm::reference
