#pragma once
// The parts of the reference model's reading of instructions (instruction.h) that its files share:
// the canonical vocabulary's constants and pattern helpers, the world-dependent semantic layer
// (instruction_places.cpp: relative places, references, quantifiers), and the clause grammar's
// pieces (instruction_clauses.cpp: mentions, clause splitting, fixed patterns). Internal to
// llm_backends/reference; documented in docs/reference-model.md.

#include <algorithm>
#include <optional>
#include <regex>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "llm_backends/reference/world_text.h"
#include "util/regex.h"
#include "util/strings.h"

namespace lipbench::llm::reference::reading {

/// What surrounds the clauses of an instruction and is dropped from their ends.
inline constexpr std::string_view kSeparators = " ,";

/// `s` without leading and trailing separators, as a string.
inline std::string trimmed(std::string_view s) { return std::string(trim(s, kSeparators)); }

/// The four colours of the domain's objects.
inline const std::vector<std::string> kColours{"red", "blue", "yellow", "green"};
/// Corners clockwise as seen from above ("top" is the far side of the table).
inline const std::vector<std::string> kRing{"top left corner", "top right corner",
                                            "bottom right corner", "bottom left corner"};
/// Regex alternatives for the canonical spot names and object names.
inline const std::string kSpotAlternatives =
    "(?:top|bottom) (?:left|right) corner|(?:top|bottom|left|right) side|middle";
inline const std::string kObjectAlternatives = "(?:red|blue|yellow|green) (?:block|bowl)|bowl";

/// True when the text contains one of the needles (or there are none): a literal prefilter that
/// spares a regex search that cannot match.
inline bool contains_any(const std::string& text, const std::vector<std::string>& needles) {
  if (needles.empty()) return true;
  for (const auto& n : needles) {
    if (text.find(n) != std::string::npos) return true;
  }
  return false;
}

/// A compiled pattern, what its matches are replaced by (std::regex_replace format), and literal
/// needles of which every match contains one (empty: no prefilter).
struct Rewrite {
  Regex pattern;
  std::string with;
  std::vector<std::string> needles = {};
};

/// The text with every match of `pattern` replaced by `with` (std::regex_replace's format); the
/// text as it is when it holds none of the needles (none: always tried).
inline std::string rewritten(const std::string& text, const Regex& pattern, const std::string& with,
                             const std::vector<std::string>& needles = {}) {
  if (!contains_any(text, needles)) return text;
  return std::regex_replace(text, pattern, with);
}

/// The text with every match of the rewrite's pattern replaced.
inline std::string rewritten(const std::string& text, const Rewrite& rewrite) {
  return rewritten(text, rewrite.pattern, rewrite.with, rewrite.needles);
}

/// The text with every match of the pattern replaced by what `with` makes of the match (one
/// pass, left to right: a replacement is never searched again).
template <typename F>
std::string replaced_each(const std::string& s, const Regex& pattern, F&& with) {
  std::string out;
  auto at = s.cbegin();
  for (RegexIterator it(s.begin(), s.end(), pattern), e; it != e; ++it) {
    out.append(at, (*it)[0].first);
    out += with(*it);
    at = (*it)[0].second;
  }
  out.append(at, s.cend());
  return out;
}

/// True when the pattern matches somewhere in the text.
inline bool has(const std::string& text, const Regex& pattern) {
  return std::regex_search(text, pattern);
}

/// std::regex_search, skipped (false) when the text contains none of the needles.
inline bool search(const std::string& text, std::smatch& match, const Regex& pattern,
                   const std::vector<std::string>& needles) {
  return contains_any(text, needles) && std::regex_search(text, match, pattern);
}

/// A phrase the semantic layer cannot ground in the world ("the block on the left side" where
/// nothing stands), marked in the text so that the reading fails with "I do not understand
/// '<phrase>'" instead of reading the words some other way.
inline std::string ungrounded(const std::string& phrase) { return "\x01" + phrase + "\x02"; }

/// A phrase the discourse rewrites (run before the lexical pass, whose questions are phrases
/// marked ungrounded and dropped) find not understood: marked with other bytes, which
/// with_unresolved_corrections turns into ungrounded marks after the lexical pass.
inline std::string ungrounded_later(const std::string& phrase) { return "\x03" + phrase + "\x04"; }

/// The first phrase of the text marked ungrounded, or empty.
inline std::string ungrounded_phrase(const std::string& text) {
  const auto open = text.find('\x01');
  if (open == std::string::npos) return "";
  const auto close = text.find('\x02', open);
  std::string phrase =
      text.substr(open + 1, close == std::string::npos ? std::string::npos : close - open - 1);
  // A phrase marked again by a later rewrite holds the inner marks: they are not words.
  phrase.erase(std::remove(phrase.begin(), phrase.end(), '\x01'), phrase.end());
  return phrase;
}

/// The area a phrase names among the area names: an area's name, or the last word of exactly one
/// of them ("counter"); empty for anything else (in a world of two tables "table" names none).
std::string area_named(const std::vector<std::string>& areas, const std::string& phrase);

/// area_named over the world's areas.
std::string area_named(const TextWorld& world, const std::string& phrase);

/// "the red block and the yellow block" for a list of colours and a kind.
std::string spelled_list(const std::vector<std::string>& colours, const std::string& kind);

// --- The grid of a table's spots (instruction_grid.cpp) ---

/// A spot of the 3 x 3 table grid: x is -1 (left), 0, 1 (right); y is -1 (bottom), 0, 1 (top).
struct GridSpot {
  int x, y;
};

/// The cell of a spot name of the grid; std::nullopt for other spots (handover, shelf spots).
std::optional<GridSpot> grid_of(const std::string& spot);

/// The spot name of a cell (x, y in -1..1).
std::string spot_at(int x, int y);

/// True when the spot is of the kind a head noun names: corner, side, or any spot.
bool is_kind(const std::string& head, const GridSpot& g);

/// The spot a relation (left, right, above, below, opposite, clockwise, counterclockwise) leads
/// to from `from`: the first spot of the head's kind in the direction, the reflection through the
/// middle for "opposite" (none when it is not of the head's kind), or the next corner around the
/// ring; std::nullopt when there is none.
std::optional<std::string> related_spot(const std::string& head, const std::string& relation,
                                        const std::string& from);

/// The relation a phrase names: left, right, above, below, opposite, clockwise,
/// counterclockwise.
std::string relation_of(const std::string& phrase);

/// The spot the text before `at` puts an object on ("the blue block on S", "the blue block goes
/// on S"), or empty.
std::string spot_put_in_text(const std::string& text, std::size_t at, const std::string& object,
                             const TextWorld& world);

/// Where an object is meant to be: the spot the text before `at` puts it on, else its spot in
/// the world (an object in a stack or a bowl: that of the stack's base); empty when neither is
/// known.
std::string spot_of_object(const std::string& text, std::size_t at, const std::string& object,
                           const TextWorld& world);

/// The only bowl of the world, or empty.
std::string only_bowl(const TextWorld& world);

/// The object standing on `spot` (of `area`; of any area when empty), or empty.
std::string occupant_of(const TextWorld& world, const std::string& area, const std::string& spot);

/// The spot the object stands on in the world, or empty.
std::string spot_in_world(const TextWorld& world, const std::string& object);
/// The spot an object stands on as a phrase ("the middle"), with its area where another area of
/// the world has a spot of that name ("the middle of the living room table"); empty when it
/// stands on no spot.
std::string spot_phrase(const TextWorld& world, const std::string& object);

/// True when the text names the spot as a whole word.
bool names_spot(const std::string& text, const std::string& spot);

/// The spot an instruction that leaves the choice to the model gets ("a corner", "the side
/// adjacent to the top left corner"): the one the object already stands on, else one no object
/// stands on and the text names nowhere else, else one the text does not name, else the first.
/// `in`: the area the spot is of (empty: the object's own area).
std::string chosen_spot(const std::vector<std::string>& candidates, const std::string& object,
                        const std::string& text, const TextWorld& world,
                        const std::string& in = "");

/// The latest object named in the text, "the bowl" as the world's only bowl; empty when none.
std::string latest_object(const std::string& text, const TextWorld& world);

/// The spot a reference denotes: a spot, an object (where the text before `at` puts it, else
/// where it is; "bowl" the only bowl), "it"/"that" (the latest spot named before `at`, else where
/// the latest object named is); empty when none.
std::string referenced_spot(const std::string& text, std::size_t at, const std::string& ref,
                            const TextWorld& world);

/// The spots of a head's kind adjacent to a spot of the grid: those one step away along a row or
/// column, else diagonally (the corners around the middle), else the next corners around the
/// ring (a corner's neighbouring corners).
std::vector<std::string> adjacent_spots(const std::string& head, const std::string& from);

/// Grid descriptions rewritten to the spot they denote: rows and columns ("the top row, in the
/// middle", "the bottom of the left column"), the corner of two sides ("the corner where the top
/// and left sides meet"), the middle of a side, counted steps around the corners ("the second
/// corner clockwise from X", "two corners counterclockwise from it"), and the spot of a kind
/// nearest to or farthest from a place or object (ties chosen against the world). A description
/// that cannot be grounded is left as it is (the residue check reports it).
std::string resolve_grid_descriptions(std::string s, const TextWorld& world);

// --- The semantic layer (instruction_places.cpp) ---

/// "the green one(s)": the object of that colour the world has, when it has one; after "in" a
/// bowl of that colour; else the kind of the latest object of that colour named before (else of
/// the latest object named, else a block).
std::string resolve_ones(const std::string& text, const TextWorld& world);

/// Relational descriptions of places and sets rewritten to what they denote in the world:
/// relative places, bowls by place, exceptions and quantifiers, swaps, "where X is now", ....
std::string resolve_places(std::string s, const TextWorld& world);

// --- The scene around an order (instruction_scene.cpp) ---

/// Phrases read before the semantic layer: places said by where the robots stand ("the edge
/// nearest the robots"), a block introduced by its place ("there is a block on S. Move it ..."),
/// purpose clauses that restate a tower, "take over the corner that X is sitting on", blocks left
/// out of a tower ("the green block is not part of it", "a tower without the green block"), a
/// fronted relation before the spot that says where ("next to the bowl, on the top side, ...", put
/// after the order's object for resolve_places to check), an
/// order said in a sentence of its own, and the level between of a stack of three whose bottom and
/// top are said. What cannot be grounded is marked ungrounded.
/// A statement of the present state ("Now: A: S, ...", "Currently A is on S."): dropped when the
/// world agrees, not understood when it does not. Run first by the parser.
std::string resolve_present_state(std::string s, const TextWorld& world);
/// A relative clause after an object that says where it is now ("the red block, which is under
/// the blue block, ..."), checked against the world: dropped, or not understood where false.
std::string resolve_describing_clauses(std::string s, const TextWorld& world);

std::string resolve_scene_phrases(std::string s, const TextWorld& world);

/// Places, areas and robots said by the robots, from the arms' bases and the areas' grid
/// (instruction_robots.cpp): "the corner nearest robot2", "the left corner, the one across the
/// table from robot1", "the bottom side, right between the two arms", "where robot3 works",
/// "robot3's area", "the table robot1 and robot2 share", "its counter" after a robot, "the kitchen
/// robot", "robot1's side". A place that is not one spot (a tie, an arm off the grid, a mobile
/// robot) is marked ungrounded. Run first by resolve_scene_phrases.
std::string resolve_robot_places(std::string s, const TextWorld& world);

/// The text without the matches of a rewrite of objects that stay where they are ("leave the red
/// and blue blocks where they are"; the match's group 1 kept); a match one of whose colours the
/// rest of the text names as an object, not after a preposition (an object it moves, or may), is
/// marked ungrounded: not understood.
std::string without_stays(std::string s, const Rewrite& stay);

/// After the semantic layer: lists of objects that stay where they are ("the yellow block and
/// the green block can stay where they are", "the bowls themselves stay where they are"), which
/// add nothing to the goal.
std::string resolve_kept_in_place(std::string s, const TextWorld& world);

// --- The clause grammar's pieces (instruction_clauses.cpp) ---

/// A spot named in a text: where its mention ends and the area that qualifies it ("of the
/// kitchen counter"; "table" and "counter" as written; empty when none).
struct SpotMatch {
  std::size_t end;
  std::string area;
};

/// The names of one world's spots and areas, for scanning instructions (plain scans, built once
/// per parse).
struct WorldPatterns {
  /// Every spot name of the world, longest first, each once.
  std::vector<std::string> spots;
  /// The names of the world's areas.
  std::vector<std::string> areas;
  /// What may qualify a spot after "of the" / "on the": the areas' names, and each last word
  /// that names one area alone ("counter").
  std::vector<std::string> qualifiers;
  /// Each room of exactly one area with that area ("kitchen", "kitchen counter").
  std::vector<std::pair<std::string, std::string>> room_areas;

  explicit WorldPatterns(const TextWorld& world);

  /// The mention of `spot` at `at` in `text` as a whole word, with its qualifying area if one
  /// follows; std::nullopt when the spot is not named there.
  std::optional<SpotMatch> spot_at(const std::string& text, std::size_t at,
                                   const std::string& spot) const;
};

/// Gives every unqualified spot of a sentence the area of the nearest qualified spot after it
/// ("the bottom left corner and ... the bottom right corner of the living room table"), else
/// before, else `default_area`, else the area the sentence names on its own, else the only area
/// of the room it names ("move the blue block to the kitchen and put it on the top side").
std::string qualify_areas(const std::string& sentence, const WorldPatterns& patterns,
                          const std::string& default_area);

/// A thing mentioned in a clause.
struct Mention {
  enum class Kind { object, spot, room, pronoun } kind;
  std::string value;
  std::string area;  ///< spots: the area it is qualified by
  std::size_t position;
  std::size_t end;
  bool after_preposition = false;  ///< directly after on/in/to/at (a target)
};

/// The objects, spots, rooms and pronouns a clause mentions, in order.
std::vector<Mention> find_mentions(const std::string& clause, const TextWorld& world,
                                   const WorldPatterns& patterns);

/// The sentences of a text (split at '.' and ';').
std::vector<std::string> split_sentences(const std::string& text);

/// The clauses of a sentence: split at joiners followed by a verb or, after a clause that names
/// its place, by a subject ("..., and the yellow block ends up in the kitchen").
std::vector<std::string> split_clauses(const std::string& sentence);

/// The fixed patterns of the clause grammar, compiled once.
struct Grammar {
  const Regex around{R"(\b(counterclockwise|clockwise)\b)"};
  const Regex counterclockwise{R"(\bcounterclockwise\b)"};
  const Regex distinct{
      R"(\b(different|separate|distinct|own|two|one on each|one in each|one (?:block |cube |object )?per|one each)\b)"};
  const Regex corners{R"(\bcorners?\b)"};
  const Regex plural_corners{R"(\bcorners\b)"};
  const Regex sides{
      R"(\b(?:sides\b|own side\b|(?:a |their |its )?(?:different|separate|distinct) sides?\b))"};
  const Regex room_verb{R"(\b(keep|ends? up|stays?|remain|bring|move|carry|take)\b)"};
  const Regex matching{
      R"(\b(same colours?|matching|matches|match|its colours?|its own colours?|their colours?|their own colours?|corresponding)\b)"};
  const Regex bowls{R"(\bbowls?\b)"};
  const Regex stacking{R"(\b(stack|stacks|stacked|tower|pile|piled|heap|column)\b)"};
  const Regex respectively{R"(\brespectively\b)"};
  const Regex tower_levels{
      R"(\b(order of|at the (base|bottom)|with the|with (red|blue|yellow|green)|(red|blue|yellow|green) (block )?(first|lowest|last|at the bottom|at the base|on the bottom))\b(?! (?:side|left|right|corner)))"};
  // A level after an object ("blue on the top"), not a spot ("red on blue on the top side": blue
  // is the base, the stack on the top side; was red under blue).
  const Regex level_word{
      R"(^ (at|on) (the )?(bottom|base|top)\b(?! (?:left|right|side|corner|edge|of)\b))"};
  const Regex alphabetical{R"(\balphabetical\b)"};
  const Regex reverse{
      R"(\b(?:reverse|reversed|inverse|inverted|backward|backwards) order\b|\bopposite order\b)"};
  const Regex top_down{R"(\bfrom the top\b|\btop to bottom\b)"};
  const Regex top_or_bottom_corners{R"(\b(top|bottom|left|right) corners\b)"};
  const Regex corner_group{
      R"(\b(?:different|separate|distinct|own|two|three|the|four)? ?(?:(top|bottom|left|right) )?corners\b)"};
  const Regex from_top{R"(\b(top|last) (?:to|down to) (?:the )?(bottom|first)\b)"};
  /// Words of relations and quantifiers the grammar reads only inside the phrases it resolves;
  /// left over in a clause, they mean the model did not understand it.
  const Regex operators{
      R"(\b(opposite|adjacent|diagonal|diagonally|beneath|under|underneath|between|behind|near|nearest|beside|next to|except|unless|without|not|nor|across|left of|right of|above|below|clockwise after|other|remaining|farthest|furthest|closest|most distant|facing|meets?|same row|same column|in line with|(?:top|bottom|middle|front|back|first|second|third|last) row|(?:left|right|middle)(?: side| hand side)? column|empty)\b)"};
  const Regex tower_words{
      R"(\b(above it|below it|on it|under it|beneath it|on top|at the top|above that|on that)\b)"};
  const Regex spots_of_area{R"(\b(?:corners?|sides?) of the ([a-z ]+?)(?:$|,| and| in the))"};
};

/// The fixed patterns of the clause grammar, compiled once.
const Grammar& grammar();

/// The first "<modifier> block/bowl" whose modifier the model does not know (a colour other than
/// the four, a size, a material), or empty.
std::string unknown_objects(const std::string& text);

// --- Writers' styles around an order (instruction_styles.cpp) ---

/// The lower-case text with the wrappers and connectives of writers' styles in the grammar's words
/// (before the lexical pass): wishes ("it would be great if X could ...", "I'd like X moved to
/// S"), closings (", please", "if you don't mind"), a free choice of who goes where, passive
/// swaps and placings ("A and B are to be swapped", "A is to be moved to S"), temporal
/// connectives ("after which", "once that is done", "and only then", "to begin with"), a
/// condition that restates the target ("if it is not there already") and "the counter there".
/// Words it does not know are left as they are.
std::string without_writers_wrappers(std::string s);

/// The text with a chain of levels after a clause that builds a stack ("so that green is under
/// blue, which is under red") as that clause's list of levels ("from the bottom up: green, blue,
/// red"); a chain whose links mix "under" and "on" is left as it is.
std::string with_chained_levels(std::string s);

/// The text with a condition on where an object is ("only if the blue block is on S") and a
/// description by the colour of a thing that has none left marked ungrounded (not understood).
std::string with_unread_conditions_marked(std::string s);

/// The text with ", with A on S (and B on T)" after a clause as placements of their own ("and put
/// A on S and B on T"); a "with" phrase that names no spot is left to the grammar.
std::string with_placements_after_with(std::string s);

/// The text with "them" after a sentence of the scene that names a list of blocks ("the yellow and
/// green blocks are on the table right now; move them to the counter") as that list.
std::string with_them_of_a_described_list(std::string s);

/// The text with a round of corners said to go on "from there" after a clause that puts an object
/// on that corner, and naming other objects, as a round that starts at the next corner that way.
std::string with_round_from_there(std::string s);

/// The text with "put them on the two left corners, red on the top one and blue on the bottom one"
/// as each object on its corner; words that name no corner of those two are left as they are.
std::string with_corners_of_a_pair(std::string s);

// --- Discourse around the task (instruction_discourse.cpp) ---

/// The lower-case text (before every other rewrite) without what writers say around the orders:
/// a title line before the line that heads the goal, sentences of context that name nothing to
/// place, corrections of a place or object said just before ("- sorry, i mean S", "actually
/// make that S", "no wait, the other way round") as the corrected text, time clauses that ask
/// nothing ("before you build anything,", "once both are down," as "then") and purposes the
/// places already say ("so that the middle is free"). What a correction cannot replace is marked
/// ungrounded by with_unresolved_corrections (not understood).
std::string without_discourse(std::string s);

/// The text (after the lexical pass) with the markers of a correction that without_discourse left
/// unresolved ("- sorry, i mean ...", "make that ...", "no wait, ...") and a purpose of a free
/// spot whose clause gives no place ("move A so that the middle is free") marked ungrounded: not
/// understood, naming the phrase.
std::string with_unresolved_corrections(std::string s);

// --- Writers' surface forms (instruction_surface.cpp) ---

/// The lower-case text without the marks and phrases of writers' surface forms that ask for
/// nothing (before every other rewrite): quotes around words, emoticons, "pls" (please), "the
/// left hand corner" (the left corner), "far-left", lettered list markers ("A.", "ii."), openers
/// ("ok so,", "please,"), and sentences or phrases that only greet or thank ("Hi there!", "many
/// thanks", "(thanks in advance)"). A text of such phrases alone is kept as it is (not understood).
std::string without_surface_marks(std::string s);

/// The text (after the lexical pass) with a contrast said as an aside ("the green block, not the
/// red one, on S") as the object named first, "object: place" and "place: object" pairs as
/// placements, an arrow between two orders as "then", a bare colour before "on top" as that
/// object ("then blue on top"), the object a second verb drops ("take A and put on S") as "it"
/// and "<spot> of counter" as "of the counter".
std::string with_surface_grammar(std::string s);

}  // namespace lipbench::llm::reference::reading
