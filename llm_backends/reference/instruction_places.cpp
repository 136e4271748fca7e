// The semantic layer of the reference model's reading (instruction_parts.h): places on the 3 x 3
// grid of a table's spots, references to objects and spots, quantifiers and exceptions, resolved
// against the world the model read from the prompt.

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <map>
#include <optional>
#include <set>

#include "llm_backends/reference/instruction_names.h"
#include "llm_backends/reference/instruction_parts.h"
#include "util/regex.h"

namespace lipbench::llm::reference::reading {

std::string area_named(const std::vector<std::string>& areas, const std::string& phrase) {
  std::string found;
  for (const auto& a : areas) {
    if (a == phrase) return a;
    const auto space = a.rfind(' ');
    if (space != std::string::npos && a.compare(space + 1, std::string::npos, phrase) == 0) {
      if (!found.empty()) return "";
      found = a;
    }
  }
  return found;
}

std::string area_named(const TextWorld& world, const std::string& phrase) {
  std::vector<std::string> areas;
  for (const auto& a : world.areas) areas.push_back(a.name);
  return area_named(areas, phrase);
}

namespace {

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

/// Relative places ("the corner to the left of the top right corner", "the side opposite it",
/// "the next corner clockwise from X", "the corner that follows X clockwise", "the corner
/// opposite the bowl"), rewritten to the spot they denote. A reference may be a spot, "it" (the
/// latest spot named before) or an object (where the text puts it, else where it is).
std::string resolve_relative_places(std::string s, const TextWorld& world,
                                    const WorldNames& names) {
  static const std::string head =
      R"((corner|side|spot|place|position|square|point)(?: of the (?:{last}))?)";
  static const std::string reference =
      "(?:the )?(" + kSpotAlternatives + "|" + kObjectAlternatives + "|it|that)";
  static const NamedPattern relative_of(
      R"(\bthe (?:next |adjacent |neighbouring |neighboring )?)" + head +
      R"( (?:that is |which is |that lies |lying |that comes |which comes |that sits )?(?:directly |right |just |immediately |diagonally |one )?(?:next )?((?:to the |on the |at the )?(?:left|right) of|above|over|below|under|beneath|underneath|behind|in front of|(?:diagonally )?opposite(?: to| of| from)?|(?:diagonally )?across(?: the (?:{last}))? from|facing|diagonal to|(?:counterclockwise|clockwise) (?:after|from|of|to)|(?:counterclockwise|clockwise)(?: next)? (?:after|from|of|to)) )" +
      reference + R"(\b)");
  static const Regex follows(
      R"(\bthe (?:next )?(corner|side|spot) (?:that follows|following|after|that comes after|which follows) )" +
      reference + R"( (?:going |moving |when going |if you go )?(clockwise|counterclockwise)\b)");
  static const Regex next_around(
      R"(\bthe (?:next )?(clockwise|counterclockwise) (corner) (?:after|from) )" + reference +
      R"(\b)");
  auto referent = [&](const std::string& text, std::size_t at, const std::string& ref) {
    return referenced_spot(text, at, ref, world);
  };
  const Regex& relative = relative_of(names);
  std::smatch m;
  for (int guard = 0; guard < 16; ++guard) {
    std::optional<std::string> spot;
    if (search(s, m, relative,
               {"left of", "right of", "above", "over", "below", "under", "beneath", "behind",
                "front", "opposite", "across", "facing", "diagonal", "clockwise"})) {
      std::string from = referent(s, static_cast<std::size_t>(m.position(0)), m[3]);
      spot = from.empty() ? std::nullopt : related_spot(m[1], relation_of(m[2]), from);
    } else if (search(s, m, follows, {"follow", "after"})) {
      std::string from = referent(s, static_cast<std::size_t>(m.position(0)), m[2]);
      spot = from.empty() ? std::nullopt : related_spot(m[1], m[3], from);
    } else if (search(s, m, next_around, {"clockwise"})) {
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

/// Places the instruction leaves to the model's choice, chosen against the world (chosen_spot):
/// "the red and blue blocks on opposite corners" (a pair of opposite corners), "the red block on
/// a corner", "the side adjacent to the top left corner" (also "adjacent to both X and Y", "...
/// on the top side").
std::string resolve_choices(std::string s, const TextWorld& world, const WorldNames& names) {
  std::smatch m;
  static const std::string opposite_corners =
      R"((on|in|at|to) (?:two |a pair of |the |a |any )?(?:diagonally |mutually )?opposite corners\b( of the (?:{areas}))?)";
  static const NamedPattern pair_opposite_of("\\bthe (" + kObjectAlternatives + ") and (?:the )?(" +
                                             kObjectAlternatives + ") " + opposite_corners);
  static const NamedPattern list_opposite_of(
      R"(\bthe (red|blue|yellow|green) and (?:the )?(red|blue|yellow|green) (block|bowl)s )" +
      opposite_corners);
  const Regex& pair_opposite = pair_opposite_of(names);
  const Regex& list_opposite = list_opposite_of(names);
  for (int guard = 0; guard < 4; ++guard) {
    // The area the corners are of, said after both ("... of the counter").
    std::string a, b, preposition, of;
    if (search(s, m, pair_opposite, {"opposite corners"})) {
      a = m[1];
      b = m[2];
      preposition = m[3];
      of = m[4];
    } else if (search(s, m, list_opposite, {"opposite corners"})) {
      a = m[1].str() + " " + m[3].str();
      b = m[2].str() + " " + m[3].str();
      preposition = m[4];
      of = m[5];
    } else {
      break;
    }
    // The first object keeps its corner, else the second does; else a free pair the text does
    // not name.
    std::string first = chosen_spot({spot_in_world(world, a)}, a, "", world);
    auto opposite = [](const std::string& c) { return related_spot("corner", "opposite", c); };
    if (!grid_of(first) || !is_kind("corner", *grid_of(first))) {
      first.clear();
      if (const std::string at_b = spot_in_world(world, b);
          grid_of(at_b) && is_kind("corner", *grid_of(at_b)))
        first = *opposite(at_b);
    }
    if (first.empty()) {
      std::vector<std::string> free;
      for (const auto& c : kRing) {
        if (occupant_of(world, "", *opposite(c)).empty() && !names_spot(s, *opposite(c)))
          free.push_back(c);
      }
      first = chosen_spot(free.empty() ? kRing : free, a, s, world);
    }
    s = m.prefix().str() + "the " + a + " " + preposition + " the " + first + of + " and the " + b +
        " " + preposition + " the " + *opposite(first) + of + m.suffix().str();
  }
  // "the red block on a corner (and the blue block on the opposite corner)", "... on any corner
  // of the kitchen counter" (a spot of that area, chosen against what stands there).
  static const NamedPattern any_spot_of(
      "\\bthe (" + kObjectAlternatives +
      R"() (on|in|at|to) (?:a|any|one|some|any one|one of the|any of the) (corner|side)s?\b( of the (?:{areas})\b)?(?! of\b| (?:clockwise|counterclockwise|adjacent|next|beside|neighbouring|neighboring|bordering|touching|alongside|that|which|opposite|diagonal|diagonally|left|right|above|below|across)\b))");
  const Regex& any_spot = any_spot_of(names);
  for (int guard = 0; guard < 4 && search(s, m, any_spot, {" a ", " any ", " one ", " some "});
       ++guard) {
    std::vector<std::string> candidates;
    for (const auto& spot :
         {"top left corner", "top side", "top right corner", "left side", "right side",
          "bottom left corner", "bottom side", "bottom right corner"}) {
      if (is_kind(m[3], *grid_of(spot))) candidates.push_back(spot);
    }
    const std::string of = m[4];
    const std::string area =
        of.empty() ? "" : area_named(world, of.substr(std::strlen(" of the ")));
    // An area the world does not have ("a corner of the kitchen counter" with no kitchen) is
    // not understood, never a corner of another area.
    if (!of.empty() && area.empty()) {
      s = m.prefix().str() + ungrounded(m[0].str()) + m.suffix().str();
      break;
    }
    const std::string spot = chosen_spot(candidates, m[1], s, world, area);
    s = m.prefix().str() + "the " + m[1].str() + " " + m[2].str() + " the " + spot + of +
        m.suffix().str();
  }
  static const Regex adjacent(
      "\\b(?:the|a|an|any|either|one) (corner|side|spot|place|position)s? (?:that is |which is "
      "|that lies |lying |that sits "
      ")?(?:directly |immediately |right |just )?(?:adjacent to|next to|beside|neighbouring|"
      "neighboring|bordering|touching|alongside|that borders|that touches|which borders) (?:both "
      ")?(?:the )?(" +
      kSpotAlternatives + "|" + kObjectAlternatives + "|it)(?: and (?:the )?(" + kSpotAlternatives +
      "))?(?: (?:on|at|along|towards|toward) the (top|bottom|left|right)(?: side)?)?\\b");
  for (int guard = 0; guard < 4 && search(s, m, adjacent,
                                          {"adjacent", "next to", "beside", "neighbo", "border",
                                           "touch", "alongside"});
       ++guard) {
    const std::string before = m.prefix().str();
    std::string from = m[2];
    if (from == "it") {
      // "it": the latest place named, else where the latest object named is or goes.
      from = referenced_spot(s, before.size(), from, world);
    } else if (!grid_of(from)) {
      std::string object = from;
      if (object == "bowl") object = only_bowl(world);
      from = object.empty() ? "" : spot_of_object(s, before.size(), object, world);
    }
    std::vector<std::string> candidates = adjacent_spots(m[1], from);
    if (m[3].matched) {
      const auto also = adjacent_spots(m[1], m[3]);
      std::erase_if(candidates, [&](const std::string& c) {
        return std::find(also.begin(), also.end(), c) == also.end();
      });
    }
    if (m[4].matched) {
      const std::string side = m[4];
      std::erase_if(candidates,
                    [&](const std::string& c) { return c.find(side) == std::string::npos; });
    }
    if (candidates.empty()) break;  // left as it is: the residue check reports it
    const std::string spot = chosen_spot(candidates, latest_object(before, world), s, world);
    s = before + "the " + spot + m.suffix().str();
  }
  return s;
}

/// References to bowls by place ("the bowl that is on the top left corner"), by exclusion ("the
/// other bowl") and blocks by the colour of a bowl ("the block of the same colour as the bowl").
std::string resolve_object_references(std::string s, const TextWorld& world) {
  std::smatch m;
  static const Regex bowl_at(
      "\\bthe bowl (?:that is |which is |that stands |that sits |standing |sitting |lying "
      ")?(?:on|at|in) the (" +
      kSpotAlternatives + ")\\b");
  for (int guard = 0; guard < 8 && search(s, m, bowl_at, {"the bowl "}); ++guard) {
    // The bowl the text puts on that spot before, else the bowl standing there now.
    static const Regex named("\\bthe ((?:red|blue|yellow|green) bowl) (?:on|in|at|to) the (" +
                             kSpotAlternatives + ")\\b");
    std::string before = m.prefix().str(), bowl;
    for (RegexIterator it(before.begin(), before.end(), named), e; it != e; ++it) {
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
  // "the other bowl", "the other one" (of the kind of the latest object named): the one object
  // of that kind left when the world has two and the text named one before.
  static const Regex other_bowl(R"(\bthe other (bowl|one)\b)");
  static const Regex named_object(R"(\b(?:red|blue|yellow|green) (bowl|block)\b)");
  for (int guard = 0; guard < 4 && search(s, m, other_bowl, {"other bowl", "other one"}); ++guard) {
    std::string before = m.prefix().str(), last;
    // "in the other one": a bowl (what a block goes in).
    std::string kind =
        m[1] == "bowl" || before.ends_with(" in ") || before.ends_with(" into ") ? "bowl" : "";
    for (RegexIterator it(before.begin(), before.end(), named_object), e; it != e; ++it) {
      if (kind.empty() || kind == (*it)[1].str()) last = it->str();
    }
    if (kind.empty()) kind = last.empty() ? "" : last.substr(last.rfind(' ') + 1);
    std::vector<std::string> others;
    for (const auto& o : world.objects) {
      if (!kind.empty() && o.name.ends_with(" " + kind) && o.name != last) others.push_back(o.name);
    }
    if (last.empty() || others.size() != 1 || !world.object(last)) break;
    s = m.prefix().str() + "the " + others[0] + m.suffix().str();
  }
  // "put A in the green bowl and move the bowl to S": in a world of several bowls a bare "the
  // bowl" (no description after it) is the latest bowl the text named.
  static const Rewrite that_bowl{
      Regex(R"(\b(?:that|this|the same|this same|that same) bowl\b)"), "the bowl", {" bowl"}};
  s = rewritten(s, that_bowl);
  static const Regex bare_bowl(
      R"(\bthe bowl\b(?! (?:that|which|on|in|at|of|whose|with|nearest|closest|farthest|furthest|next|beside|by|opposite|across|between|near|standing|sitting|lying|placed|located|you|where|to the (?:left|right) of)\b))");
  std::size_t bowls = 0;
  for (const auto& o : world.objects) bowls += o.name.ends_with(" bowl");
  for (int guard = 0; bowls > 1 && guard < 4 && search(s, m, bare_bowl, {"the bowl"}); ++guard) {
    static const Regex named_bowl(R"(\b(?:red|blue|yellow|green) bowl\b)");
    const std::string before = m.prefix().str();
    std::string last;
    for (RegexIterator it(before.begin(), before.end(), named_bowl), e; it != e; ++it)
      last = it->str();
    if (last.empty() || !world.object(last)) break;
    s = before + "the " + last + m.suffix().str();
  }
  // "the bowl that is not red": the one bowl of another colour; not grounded when several are.
  static const Regex bowl_not(
      R"(\bthe bowl (?:that|which) (?:is not|isn't) (?:the )?(red|blue|yellow|green)(?: one)?\b)");
  for (int guard = 0; guard < 4 && search(s, m, bowl_not, {"not", "n't"}); ++guard) {
    std::vector<std::string> others;
    for (const auto& o : world.objects) {
      if (o.name.ends_with(" bowl") && o.name != m[1].str() + " bowl") others.push_back(o.name);
    }
    s = m.prefix().str() + (others.size() == 1 ? "the " + others[0] : ungrounded(m.str())) +
        m.suffix().str();
  }
  // "put the red block and the green block in the bowl whose colour is different from its own"
  // ("each block ..."): each block in the one bowl of another colour; not grounded when a block
  // has none or several.
  static const Regex other_colour_bowl(
      R"(\b((?:the (?:red|blue|yellow|green) block(?:,| and|, and) )*the (?:red|blue|yellow|green) block|each block|every block|each of the blocks|all the blocks|all blocks|both blocks|the blocks) (in|into) the bowl (?:whose colour is (?:different from|not) (?:its own|that of the block|the block's)|of (?:a|another|the other) (?:different )?colour|(?:that|which) (?:does not|doesn't) match (?:its|their|the block's) colou?r|(?:that|which) is not (?:its|the same) colour|not matching its colour|with a different colour)\b)");
  static const Regex block_colour(R"(\b(red|blue|yellow|green) block\b)");
  for (int guard = 0; guard < 4 && search(s, m, other_colour_bowl, {" bowl "}); ++guard) {
    // A quantifier ("each block", "the blocks") names every block of the world.
    const std::string said = m[1];
    const std::string list =
        std::regex_search(said, block_colour) ? said : blocks_except(world, {});
    std::string placed;
    bool grounded = true;
    for (RegexIterator it(list.begin(), list.end(), block_colour), e; it != e; ++it) {
      std::vector<std::string> bowls;
      for (const auto& o : world.objects) {
        if (o.name.ends_with(" bowl") && !o.name.starts_with((*it)[1].str() + " "))
          bowls.push_back(o.name);
      }
      if (bowls.size() != 1) grounded = false;
      if (!placed.empty()) placed += " and ";
      placed += "the " + it->str() + " in the " + (bowls.empty() ? "" : bowls.front());
    }
    s = m.prefix().str() + (grounded ? placed : ungrounded(m.str())) + m.suffix().str();
    if (!grounded) break;
  }
  static const Regex same_as_bowl(
      R"(\bthe block (?:of|with|in|that has|that is) the same colour as the ((red|blue|yellow|green) bowl|bowl)\b|\bthe block (?:that )?match(?:es|ing) the ((red|blue|yellow|green) bowl|bowl)\b)");
  while (search(s, m, same_as_bowl, {"same colour", "match"})) {
    std::string bowl = m[1].matched ? m[1].str() : m[3].str();
    if (bowl == "bowl") bowl = only_bowl(world);
    if (bowl.empty()) break;
    s = m.prefix().str() + "the " + bowl.substr(0, bowl.find(' ')) + " block" + m.suffix().str();
  }
  return s;
}

/// "between A and B" (spots or objects, "between the red and the blue block"): the spot of the
/// grid halfway between their spots, when there is one; left as it is otherwise (not understood).
std::string top_at_spot(const TextWorld& world, const std::string& spot, std::string& rest);
const TextObject* base_of(const TextWorld& world, const std::string& object);

std::string resolve_between(std::string s, const TextWorld& world) {
  std::smatch m;
  // "between the two bowls" where the world has two: between them.
  static const Regex two_bowls(R"(\bbetween (?:the two|both(?: the)?|the) bowls\b)");
  if (search(s, m, two_bowls, {"bowls"})) {
    std::vector<std::string> bowls;
    for (const auto& o : world.objects) {
      if (o.name.ends_with(" bowl")) bowls.push_back(o.name);
    }
    if (bowls.size() == 2)
      s = m.prefix().str() + "between the " + bowls[0] + " and the " + bowls[1] + m.suffix().str();
  }
  // "halfway between them", "between the two" (after two objects): between the two objects
  // the text named last.
  static const Rewrite halfway{
      Regex(R"(\b(?:halfway|midway|exactly|right|directly|just) between\b)"),
      "between",
      {"between"}};
  s = rewritten(s, halfway);
  static const Regex between_them(
      R"(\bbetween (?:the two|them|those two|these two|them both|the pair)\b(?! (?:bowls|blocks|corners|sides|of)\b))");
  for (int guard = 0; guard < 2 && search(s, m, between_them, {"between"}); ++guard) {
    static const Regex named("\\b(?:" + kObjectAlternatives + ")\\b");
    // Not the objects of the clause of "between" ("then place the green block between them",
    // ", with the yellow block between them"); a phrase naming no object after a comma ("then
    // stack A on B in the middle, between them") is of the clause before the comma, which starts
    // at the last sentence joiner.
    static const Regex phrase_start(R"((?:^|[.;,]|\band\b|\bthen\b)[^.;,]*$)");
    static const Regex clause_start(
        R"((?:^|[.;]|\band\b|\bthen\b)(?:(?!\band\b|\bthen\b)[^.;])*$)");
    const std::string prefix = m.prefix().str();
    std::string before = prefix;
    std::smatch c;
    if (std::regex_search(prefix, c, phrase_start)) {
      const std::string phrase = c.str();
      before = c.prefix().str();
      if (!std::regex_search(phrase, named) && std::regex_search(prefix, c, clause_start))
        before = c.prefix().str();
    }
    std::vector<std::string> objects;
    for (RegexIterator it(before.begin(), before.end(), named), e; it != e; ++it) {
      std::erase(objects, it->str());
      objects.push_back(it->str());
    }
    if (objects.size() < 2) {
      s = m.prefix().str() + ungrounded(m.str()) + m.suffix().str();
      break;
    }
    s = m.prefix().str() + "between the " + objects[objects.size() - 2] + " and the " +
        objects.back() + m.suffix().str();
  }
  static const Regex between("\\bbetween (?:the )?((?:red|blue|yellow|green)(?: (?:block|bowl))?|" +
                             kSpotAlternatives + ") and (?:the )?(" + kObjectAlternatives + "|" +
                             kSpotAlternatives + ")s?\\b");
  for (int guard = 0; guard < 8 && search(s, m, between, {"between"}); ++guard) {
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
    // "the block (that sits) between A and B": what stands on that spot.
    static const Regex described(
        R"(\bthe (block|cube|one|object|bowl)(?: that is| which is| that sits| that stands| sitting| standing| lying| placed)?(?: right| directly| exactly)? $)");
    std::smatch d;
    const std::string before = m.prefix().str();
    if (std::regex_search(before, d, described)) {
      std::string rest;
      std::string found = top_at_spot(world, spot_at(x, y), rest);
      if (d[1] == "bowl") {
        const TextObject* base = base_of(world, found);
        found = base && base->name.ends_with(" bowl") ? base->name : "";
      } else if (!found.ends_with(" block")) {
        found.clear();
      }
      s = d.prefix().str() + (found.empty() ? ungrounded(d.str() + m.str()) : "the " + found) +
          m.suffix().str();
      continue;
    }
    s = before + "on the " + spot_at(x, y) + m.suffix().str();
  }
  return s;
}

/// Places relative to where an object is: "the red block one step left" (the spot next to it in
/// that direction) and "the red block ... the opposite corner/side" (its reflection through the
/// middle), from where the text puts the object before, else where it is.
std::string resolve_moves(std::string s, const TextWorld& world) {
  std::smatch m;
  static const Regex step(
      "\\bthe (" + kObjectAlternatives +
      R"() one step (left|right|up|down|upward|upwards|downward|downwards|forward|forwards|back|backward|backwards)\b)");
  for (int guard = 0; guard < 8 && search(s, m, step, {"one step"}); ++guard) {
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
  // "the opposite one": of the kind of the latest spot named.
  static const Regex opposite_one(R"(\bthe opposite one\b)");
  static const Regex spot_kind(R"(\b(corner|side)\b)");
  for (int guard = 0; guard < 4 && search(s, m, opposite_one, {"opposite one"}); ++guard) {
    const std::string before = m.prefix().str();
    std::string kind = "spot";
    for (RegexIterator it(before.begin(), before.end(), spot_kind), e; it != e; ++it)
      kind = (*it)[1];
    s = before + "the opposite " + kind + m.suffix().str();
  }
  static const Regex opposite(
      R"(\bthe opposite (corner|side|spot|place|position|end)\b(?! (?:of|to|from|across)\b))");
  static const Regex named_object("\\b(" + kObjectAlternatives + ")\\b");
  static const Regex last_spot("\\b(" + kSpotAlternatives + ")\\b");
  for (int guard = 0; guard < 8 && search(s, m, opposite, {"the opposite "}); ++guard) {
    const std::string before = m.prefix().str();
    // The opposite of the latest spot the sentence names ("the yellow block on the top left
    // corner and the green block on the opposite one"), else of where the latest object named is
    // ("move the bowl to the opposite corner").
    const std::string sentence = before.substr(before.find_last_of(".;") + 1);
    std::string from;
    for (RegexIterator it(sentence.begin(), sentence.end(), last_spot), e; it != e; ++it)
      from = (*it)[1];
    std::string object;
    for (RegexIterator it(before.begin(), before.end(), named_object), e; it != e; ++it)
      object = (*it)[1];
    if (object == "bowl") object = only_bowl(world);
    if (from.empty() && !object.empty()) from = spot_of_object(s, before.size(), object, world);
    auto spot = from.empty() ? std::nullopt : related_spot(m[1], "opposite", from);
    if (!spot) break;
    s = before + "the " + *spot + m.suffix().str();
  }
  return s;
}

/// The object at the top of the stack `object` is in (the object itself when nothing rests on it).
std::string top_of(const TextWorld& world, std::string object) {
  for (int guard = 0; guard < 8 && !object.empty(); ++guard) {
    const auto above = world.on_top_of(object);
    if (above.size() != 1) break;
    object = above.front();
  }
  return object;
}

/// What stands on a spot, by the words after its mention: the area "of the AREA" qualifies it
/// (then `rest` starts after that phrase); the top of the stack standing there, or empty when
/// nothing stands there, or when no area is named and spots of two areas hold something.
std::string top_at_spot(const TextWorld& world, const std::string& spot, std::string& rest) {
  std::string area;
  auto qualified_by = [&](const std::string& words) {
    const std::string phrase = " of the " + words;
    return rest.starts_with(phrase) &&
           (rest.size() == phrase.size() ||
            !std::isalpha(static_cast<unsigned char>(rest[phrase.size()])));
  };
  for (const auto& a : world.areas) {
    const auto space = a.name.rfind(' ');
    const std::string last = space == std::string::npos ? a.name : a.name.substr(space + 1);
    for (const std::string& words : {a.name, last}) {
      if (area.empty() && qualified_by(words) && area_named(world, words) == a.name) {
        area = a.name;
        rest = rest.substr(8 + words.size());
      }
    }
  }
  std::string base;
  for (const auto& a : world.areas) {
    if (!area.empty() && a.name != area) continue;
    const std::string here = occupant_of(world, a.name, spot);
    if (here.empty()) continue;
    if (!base.empty()) return "";
    base = here;
  }
  return top_of(world, base);
}

/// A verb of moving just before "the " at the end of a text ("... move the ", "take off the ").
const Regex& taking_verb() {
  static const Regex verb(
      R"(\b(?:take|lift|remove|move|put|place|set|pick up|grab|get|shift|transfer|carry|bring|unstack) (?:off )?the $)");
  return verb;
}

/// True when `before` takes `object` away with a verb of moving ("move the yellow block",
/// "take off the yellow block"): the object is no longer where the world has it.
bool taken_before(const std::string& before, const std::string& object) {
  const std::string named = "the " + object;
  for (std::size_t at = before.find(named); at != std::string::npos;
       at = before.find(named, at + 1)) {
    const std::size_t end = at + named.size();
    if (end < before.size() && std::isalpha(static_cast<unsigned char>(before[end]))) continue;
    if (has(before.substr(0, at + 4), taking_verb())) return true;
  }
  return false;
}

/// The one stack of the world (an object on a spot with another resting on it): its base, or
/// empty when there is none or more than one.
std::string only_stack_base(const TextWorld& world) {
  std::string base;
  for (const auto& o : world.objects) {
    if (o.location.kind != TextLocation::Kind::spot || world.on_top_of(o.name).empty()) continue;
    if (!base.empty()) return "";
    base = o.name;
  }
  return base;
}

/// The one candidate with the highest score among those offered; empty when none was offered or
/// two share the highest score (the reading cannot tell which one is meant).
class UniqueBest {
 public:
  /// Offers `name` with `score`.
  void offer(int score, const std::string& name) {
    if (count_ == 0 || score > score_) {
      score_ = score;
      name_ = name;
      count_ = 1;
    } else if (score == score_) {
      ++count_;
    }
  }
  /// The one best name, or "".
  std::string name() const { return count_ == 1 ? name_ : ""; }

 private:
  int score_ = 0;
  int count_ = 0;
  std::string name_;
};

/// The one block whose stack stands on the spot of the grid that `score` rates highest; empty
/// when two blocks share the best score, or a block stands off the grid or on another area
/// (then their places cannot be compared). `grid_only`: blocks off the grid (on a shelf) are left
/// out instead.
std::string block_by_grid_score(const TextWorld& world,
                                const std::function<int(const GridSpot&)>& score,
                                bool grid_only = false) {
  std::string area;
  UniqueBest best;
  for (const auto& o : world.objects) {
    if (!o.name.ends_with(" block")) continue;
    const TextObject* base = &o;
    for (int depth = 0; base && base->location.kind == TextLocation::Kind::object && depth < 16;
         ++depth)
      base = world.object(base->location.name);
    const auto g = base && base->location.kind == TextLocation::Kind::spot
                       ? grid_of(base->location.name)
                       : std::nullopt;
    if (!g && grid_only) continue;
    if (!g || (!area.empty() && base->location.area != area)) return "";
    area = base->location.area;
    best.offer(score(*g), o.name);
  }
  return best.name();
}

/// The base object of an object's stack (the object itself when it stands on a spot).
const TextObject* base_of(const TextWorld& world, const std::string& object) {
  const TextObject* o = world.object(object);
  for (int depth = 0; o && o->location.kind == TextLocation::Kind::object && depth < 16; ++depth)
    o = world.object(o->location.name);
  return o;
}

/// The one object of a kind (blocks: the top of a stack; bowls: the bowl itself) that stands,
/// in the area where `landmark` is, in the relation a phrase names to the spot `from`: "next to",
/// "beside", "adjacent to", "alongside" (a spot one step along a row or column), "opposite",
/// "across from" (the reflection through the middle), "nearest", "closest to" (the least
/// distance), "farthest from" (the greatest). Objects of the landmark's own stack are left out;
/// empty when no object or several fit (then the phrase is not grounded).
std::string object_by_relation(const TextWorld& world, const std::string& kind,
                               const std::string& relation, const std::string& from,
                               const std::string& landmark) {
  const auto at = grid_of(from);
  const TextObject* landmark_base = base_of(world, landmark);
  if (!at || !landmark_base) return "";
  // The area of the spot: the landmark's own, else the one area that has a spot of that name
  // (the text may move the landmark there from a shelf or a robot).
  std::string area;
  for (const auto& a : world.areas) {
    const bool has_spot = std::any_of(a.spots.begin(), a.spots.end(),
                                      [&](const std::string& spot) { return spot == from; });
    if (!has_spot) continue;
    if (a.name == landmark_base->location.area) {
      area = a.name;
      break;
    }
    area = area.empty() ? a.name : "\x01";
  }
  if (area.empty() || area == "\x01") return "";
  const bool nearest = relation.starts_with("near") || relation.starts_with("close");
  const bool farthest = relation.starts_with("far") || relation.starts_with("fur");
  const bool opposite = relation.find("opposite") != std::string::npos ||
                        relation.find("across") != std::string::npos;
  UniqueBest best;
  for (const auto& o : world.objects) {
    const TextObject* base = base_of(world, o.name);
    if (!base || base == landmark_base || base->location.kind != TextLocation::Kind::spot ||
        base->location.area != area)
      continue;
    // Blocks by the top of their stack (what can be taken), a bowl by itself.
    if (kind == "bowl" ? !(o.name.ends_with(" bowl") && base == &o)
                       : !(o.name.ends_with(" block") && top_of(world, o.name) == o.name))
      continue;
    const auto g = grid_of(base->location.name);
    if (!g) continue;
    const int dx = g->x - at->x, dy = g->y - at->y;
    int score = 0;
    if (nearest || farthest) {
      score = (nearest ? -1 : 1) * (dx * dx + dy * dy);
    } else if (opposite) {
      if (g->x != -at->x || g->y != -at->y) continue;
    } else if (std::abs(dx) + std::abs(dy) != 1) {
      continue;
    }
    best.offer(score, o.name);
  }
  return best.name();
}

/// "The block next to the red bowl", "the bowl nearest (to) it", "the block across from the
/// green block": the one object of that kind in that relation to where the landmark is (it: the
/// latest object named before); not grounded when none or several are. With `defer_unplaced` a
/// phrase whose landmark the text puts on a place not yet resolved ("the red bowl on the side
/// opposite X, then ... the block nearest to the red bowl") is left for a later call. A pronoun
/// "it" later in the same clause is the landmark ("the block closest to the bowl goes into it":
/// a clause's object is not its own subject).
std::string resolve_related_objects(std::string s, const TextWorld& world, bool defer_unplaced) {
  if (!contains_any(
          s, {"the block ", "the cube ", "the bowl ", "the one ", "the object ", "the thing "}))
    return s;
  static const Regex related_object(
      R"(\bthe (block|cube|bowl|one|object|thing)(?: that is| which is| that sits| that stands| sitting| standing| lying)?(?: directly| just| immediately| right)? (next to|beside|adjacent to|alongside|nearest to|nearest|closest to|farthest from|furthest from|farthest away from|furthest away from|opposite to|opposite|(?:diagonally |directly )?across from|diagonally opposite(?: to)?) (?:the ((?:red|blue|yellow|green) (?:block|bowl))|(it))\b)");
  static const Regex unresolved_place(
      R"(\b(?:on|in|at|to|onto|into) the (?:corner|side|spot|place|position|square)\b)");
  static const Regex clause_object(
      R"(\b(?:red|blue|yellow|green) (?:block|bowl)\b|[.;,]|\band\b|\bthen\b)");
  static const Regex pronoun(R"(\bit\b)");
  std::smatch m;
  std::size_t from_at = 0;
  for (int guard = 0; guard < 8; ++guard) {
    const std::string tail = s.substr(from_at);
    if (!contains_any(tail, {"next to", "beside", "adjacent", "alongside", "nearest", "closest",
                             "farthest", "furthest", "opposite", "across"}) ||
        !std::regex_search(tail, m, related_object))
      break;
    const std::size_t at = from_at + static_cast<std::size_t>(m.position(0));
    const std::string before = s.substr(0, at);
    const std::string landmark = m[3].matched ? m[3].str() : latest_object(before, world);
    if (defer_unplaced && !landmark.empty()) {
      // The landmark put on a place phrase that later passes resolve: leave it for then.
      const Regex placed("\\bthe " + landmark +
                         "(?: [a-z]+){0,3} (?:on|in|at|to|onto|into) the "
                         "(?:corner|side|spot|place|position|square)\\b");
      if (std::regex_search(before, placed) && std::regex_search(before, unresolved_place)) {
        from_at = at + m.length(0);
        continue;
      }
    }
    const std::string from = landmark.empty() ? "" : spot_of_object(s, at, landmark, world);
    const std::string kind = m[1] == "bowl" ? "bowl" : "block";
    const std::string found =
        from.empty() ? "" : object_by_relation(world, kind, m[2], from, landmark);
    std::string rest = s.substr(at + m.length(0));
    if (!found.empty()) {
      // "it" before any other object, a comma or a joiner: the landmark.
      std::smatch p, o;
      const bool has_pronoun = std::regex_search(rest, p, pronoun);
      const bool other_first = std::regex_search(rest, o, clause_object) &&
                               (!has_pronoun || o.position(0) < p.position(0));
      if (has_pronoun && !other_first && m[3].matched)
        rest = p.prefix().str() + "the " + landmark + p.suffix().str();
    }
    const std::string with = found.empty() ? ungrounded(m.str()) : "the " + found;
    s = before + with + rest;
    from_at = before.size() + with.size();
  }
  return s;
}

/// The colours of the blocks a stack's clause names that its list of levels does not: `before` is
/// the text up to the list, `after` the rest of its sentence; the blocks are those named after
/// the clause's last verb of stacking ("stack the red, green and blue blocks on S"), or, when
/// that verb takes "them", those named before it in its sentence ("move A, B and C to S and
/// stack them there"); "all the blocks" are the world's. A block named again after the list
/// ("..., and the blue one on top of them") is left to what says it there. A listed colour the
/// clause does not name is a level the list adds. Empty when the clause names no block; nullopt
/// when they are said with an exception not yet read ("every block but the red one").
std::optional<std::vector<std::string>> unlisted_levels(const std::string& before,
                                                        const std::string& after,
                                                        const std::vector<std::string>& listed,
                                                        const TextWorld& world) {
  static const Regex stacking(R"(\b(?:stack|pile|heap|tower|build)[a-z]*\b)");
  static const Regex colour_word(
      R"(\b(red|blue|yellow|green)\b(?= (?:block|bowl|one)s?\b|,| and\b| or\b))");
  const auto boundary = before.find_last_of(".;:");
  const std::string sentence = before.substr(boundary == std::string::npos ? 0 : boundary + 1);
  std::size_t verb = std::string::npos, verb_end = 0;
  for (RegexIterator it(sentence.begin(), sentence.end(), stacking), e; it != e; ++it) {
    verb = static_cast<std::size_t>(it->position(0));
    verb_end = verb + static_cast<std::size_t>(it->length(0));
  }
  if (verb == std::string::npos) return std::vector<std::string>{};
  std::string named = sentence.substr(verb_end);
  static const Regex takes_them(R"(^ (?:them|those|these|all of them|them all)\b)");
  if (has(named, takes_them)) named = sentence.substr(0, verb);
  // The stack's clause ends at the next clause joiner: a block a later clause places ("..., and
  // the blue block on the top side") has a place of its own.
  static const Regex joiner(R"((?:, and|, then| and then|, while|, but)\b)");
  if (std::smatch j; std::regex_search(named, j, joiner))
    named = named.substr(0, static_cast<std::size_t>(j.position(0)));
  std::vector<std::string> colours;
  static const Regex quantified(
      R"(\b(?:all|every|each|both)\b(?: (?:the|of|of the|four|three|two))* blocks?\b)");
  static const Regex exception(
      R"(\b(?:except|but|apart from|save|other than|besides|excluding|not including|aside from|other)\b)");
  // "stack the blocks (the other blocks, the rest) on S, with green at the bottom and red on
  // top": the blocks are the world's, or those not named before, once the quantifiers are read
  // (were the listed levels alone, the others dropped, silently).
  static const Regex set_not_read(
      R"(\bthe (?:(?:other|remaining|leftover) )?(?:(?:two|three|four) )?blocks\b|\bthe (?:others|rest)\b|\bthe (?:other|remaining) ones\b)");
  if (has(named, set_not_read)) return std::nullopt;
  if (has(named, quantified)) {
    if (has(named, exception)) return std::nullopt;
    for (const auto& c : kColours) {
      if (world.object(c + " block")) colours.push_back(c);
    }
  }
  for (RegexIterator it(named.begin(), named.end(), colour_word), e; it != e; ++it) {
    if (std::find(colours.begin(), colours.end(), (*it)[1].str()) == colours.end())
      colours.push_back((*it)[1]);
  }
  // A listed level the clause does not name ("stack the red and green blocks on S, with green at
  // the bottom, and the blue block on top") is a block the levels add: the clause's blocks are
  // levels still (the red block was left out, silently).
  const std::string rest = after.substr(0, after.find_first_of(".;"));
  std::vector<std::string> extra;
  for (const auto& c : colours) {
    const auto again = rest.find(c);
    if (std::find(listed.begin(), listed.end(), c) == listed.end() && again == std::string::npos)
      extra.push_back(c);
  }
  return extra;
}

/// A placement of its own coordinated with a stack whose levels are said ("stack the red block on
/// the green block on S, and the blue block on T, with green at the bottom and red at the top";
/// "stack the red and green blocks on S, with green at the bottom, and the blue block on T"):
/// said as a sentence of its own after the levels, which are the stack's (were read as the levels
/// of one stack of all three blocks on T, or on S). Only where the levels name the stack's blocks
/// alone and the placed block is neither a level nor in the stack's clause.
std::string placements_beside_levels(std::string s) {
  if (!contains_any(s, {" with ", ", ", " - "})) return s;
  // A clause of stacking that ends with its place.
  static const std::string stack_clause =
      "((?:^|[.;] )(?:[^.;]*? )?(?:stack|pile|heap|build|make|put together|erect|assemble)"
      "\\b[^.;]*? "
      "(?:on|in|at|onto) the (?:" +
      kSpotAlternatives + "|(?:(?:red|blue|yellow|green) )?(?:block|bowl))(?: of the [a-z ]+?)?)";
  static const std::string placed =
      "((?:,? and |, | - and | -,? and )(the (red|blue|yellow|green) (?:block|one)) "
      "(?:on|in|at|onto) the (?:" +
      kSpotAlternatives + "|(?:(?:red|blue|yellow|green) )?bowl)(?: of the [a-z ]+?)?)";
  static const std::string levels =
      R"(((?:,? with |, | - )[^.;]*?\b(?:bottom|base|top|lowest|highest|first|last|underneath|beneath|under|below|above)\b[^.;]*?))";
  // The placement before the levels, or after them.
  static const Regex before_levels(stack_clause + placed + levels + "(?=$|[.;])");
  // After the levels, the placement may end with a clause of its own ("..., where it is seen").
  static const Regex after_levels(stack_clause + levels + placed +
                                  "(?=$|[.;]|, (?:where|so|which|as)\\b)");
  static const Regex colour(R"(\b(?:red|blue|yellow|green)\b)");
  // Each colour as a whole word, built once (was a regex per colour per match).
  static const std::map<std::string, Regex> colour_word = [] {
    std::map<std::string, Regex> words;
    for (const char* c : {"red", "blue", "yellow", "green"})
      words.emplace(c, Regex(std::string("\\b") + c + "\\b"));
    return words;
  }();
  std::smatch m;
  for (int form = 0; form < 2; ++form) {
    const Regex& pattern = form == 0 ? before_levels : after_levels;
    if (!std::regex_search(s, m, pattern)) continue;
    const std::string clause = m[1].str();
    const std::string said = form == 0 ? m[5].str() : m[2].str();
    const std::string own = form == 0 ? m[3].str() : m[4].str();
    const std::string which = form == 0 ? m[4].str() : m[5].str();
    const std::string placement = form == 0 ? m[2].str() : m[3].str();
    bool levels_of_the_stack = has(said, colour);
    // A stack whose clause names no block ("build a two-block stack on S - blue below, green
    // above - and the red block on T"): the levels name its blocks.
    const bool unnamed_stack = !has(clause, colour);
    for (RegexIterator it(said.begin(), said.end(), colour), e; it != e; ++it)
      levels_of_the_stack =
          levels_of_the_stack && (unnamed_stack || has(clause, colour_word.at(it->str())));
    // A level of a block neither the stack's clause nor the placement names ("stack A on B on S,
    // and C on T, with D on top"): which stack it tops is not said (was one stack of all four).
    bool outside = false;
    for (RegexIterator it(said.begin(), said.end(), colour), e; it != e; ++it) {
      const Regex& named = colour_word.at(it->str());
      outside = outside || (!has(clause, named) && !has(placement, named));
    }
    if (form == 0 && outside) {
      s = m.prefix().str() + clause + placement + ungrounded(said) + m.suffix().str();
      continue;
    }
    const Regex& placed_colour = colour_word.at(which);
    if (!levels_of_the_stack || has(clause, placed_colour) || has(said, placed_colour)) continue;
    const auto joiner = placement.find(own);
    s = m.prefix().str() + clause + said + "; " + placement.substr(joiner) + m.suffix().str();
  }
  return s;
}

/// The levels of a tower said as a list in any order, each with its level ("...: the blue block
/// on top, the red block beneath it, and the yellow block at the very bottom", "with the green
/// block at the top, the blue block in between and the red block at the bottom", "with the blue
/// block underneath and the red block above it"), also as comparisons with other levels ("so that
/// green is lowest, blue is above green and red is above blue", "red below, blue above"), and
/// "from green at the base up through yellow and red to blue at the top": rewritten to "in the
/// order of x, y, z" (bottom to top) when one order of the levels fits every level word; left as
/// it is otherwise. The blocks the stack's clause names besides the listed ones are levels too
/// (unlisted_levels); when several orders fit them the list is not understood. Until
/// `quantifiers_read` a list whose stack's blocks a quantifier with an exception names is left
/// for later.
std::string resolve_level_lists(std::string s, const TextWorld& world, bool quantifiers_read) {
  if (!contains_any(s, {"stack", "tower", "pile", "heap", "column"})) return s;
  s = placements_beside_levels(std::move(s));
  std::smatch m;
  static const std::string colour = R"((?:the )?(?:red|blue|yellow|green)(?: block| one)?)";
  // "green is lowest", "the yellow one should be above the green one".
  static const std::string copula =
      R"((?:(?:is|sits|stands|rests|goes|comes|should be|must be|will be|ends up|should end up|should sit|should go) )?)";
  // A level relative to a level named by its colour comes first: "above the green one" is not
  // "above" followed by other words.
  static const std::string level =
      R"((?:(?:right |directly |just |immediately )?(?:above|over|on|beneath|under|below|underneath) (?:the )?(red|blue|yellow|green)(?: block| one)?|on top of it|on top of that|on top|at the very top|at the top|on the top|uppermost|highest|topmost|in between|in the middle|between them|at the very bottom|at the bottom|at the base|on the bottom|lowest|(?:right |directly |just )?(?:beneath|under|below|underneath) (?:it|that)|underneath|(?:right |directly |just )?(?:above|over|on) (?:it|that)|above|below))";
  // Not the start of a spot ("should be on the top right corner").
  static const std::string not_a_spot = R"((?! (?:left|right|side|corner|of)\b))";
  static const std::string item = colour + " " + copula + level + not_a_spot;
  // A later level named without a word of its own ("..., the red block under it, then the blue
  // block, and ..."): the next level on in the direction the list goes.
  // A closing dash ends the list too ("on S - red at the bottom, then green, then blue - and ...").
  static const std::string list_goes_on = R"((?=,|$| and\b| then\b| - ))";
  static const std::string bare = colour + list_goes_on;
  static const std::string joiner = R"((?:,? and then |, then |,? and |,? with |, | then ))";
  // A dash opens the list as a colon does ("stack them on S - green at the bottom, then blue,
  // then red, and yellow on top"; the levels between its ends were in the colours' own order).
  static const Regex level_list("(: | - |,? with |,? so that |,? such that |, )(" + item +
                                "(?:" + joiner + "(?:" + item + "|" + bare + ")){1,3})\\b");
  static const Regex one_item("(?:the )?(red|blue|yellow|green)(?: block| one)?(?: " + copula +
                              "(" + level + ")" + not_a_spot + "|" + list_goes_on + ")");
  for (int guard = 0;
       guard < 4 && search(s, m, level_list, {" with ", ": ", " - ", " that ", ", "}); ++guard) {
    // Each item's colour and what its level word says: 'T' top, 'B' bottom, 'M' between, 'u'
    // right above the item `refs` names (the item before, or the one of the colour named), 'd'
    // right below it.
    std::vector<std::string> colours, named;
    std::string levels;
    const std::string list = m[2];
    bool goes_on = true, any_bare = false;
    for (RegexIterator it(list.begin(), list.end(), one_item), e; it != e; ++it) {
      std::string word(" ");
      word += (*it)[2].str();
      colours.push_back((*it)[1]);
      named.push_back((*it)[3].matched ? (*it)[3].str() : "");
      if (!(*it)[2].matched) {
        // Down after a top or a level under the one before, up after a bottom or one above.
        const char before = levels.empty() ? ' ' : levels.back();
        goes_on = goes_on && std::string("TdBu").find(before) != std::string::npos;
        levels += before == 'T' || before == 'd' ? 'd' : 'u';
        any_bare = true;
        continue;
      }
      const bool relative = word.ends_with(" it") || word.ends_with(" that") || (*it)[3].matched;
      const bool up =
          word.find("top") != std::string::npos || word.find("above") != std::string::npos ||
          word.find("over") != std::string::npos || word.find("upper") != std::string::npos ||
          word.find("high") != std::string::npos ||
          (word.find(" on ") == 0 && word.find("bottom") == std::string::npos);
      const bool middle =
          word.find("between") != std::string::npos || word.find("middle") != std::string::npos;
      levels += middle ? 'M' : relative ? (up ? 'u' : 'd') : up ? 'T' : 'B';
    }
    const int n = static_cast<int>(colours.size());
    std::set<std::string> distinct(colours.begin(), colours.end());
    // A level without a word of its own continues a list of three levels or more only.
    if (distinct.size() != colours.size() || !goes_on || (any_bare && n < 3)) break;
    // The item each relative level is said against: the one before, or the one named.
    std::vector<int> refs(colours.size(), -1);
    bool grounded = true;
    for (int i = 0; i < n; ++i) {
      if (named[i].empty()) {
        refs[i] = i - 1;
        continue;
      }
      const auto at = std::find(colours.begin(), colours.end(), named[i]);
      grounded = grounded && at != colours.end() && at - colours.begin() != i;
      refs[i] = static_cast<int>(at - colours.begin());
    }
    if (!grounded) break;  // a level said against a block the list does not name
    // The blocks the stack's clause names besides the listed ones ("stack the red, green and
    // blue blocks ... with blue at the bottom and red at the top", "... and stack them there"):
    // levels too, each at a level the list leaves free.
    const auto unlisted = unlisted_levels(m.prefix().str(), m.suffix().str(), colours, world);
    if (!unlisted && !quantifiers_read) break;  // read once the quantifier names the blocks
    const std::vector<std::string> extra = unlisted.value_or(std::vector<std::string>{});
    const int all = n + static_cast<int>(extra.size());
    // After a bare comma the levels are the stack's own only when they are more than its ends
    // ("..., blue at the bottom and yellow at the top" may leave a block between them).
    const bool bare_comma = m[1].str() == ", ";
    if (extra.empty() && bare_comma && n < 3 && levels.find_first_of("Mud") == std::string::npos)
      break;
    std::vector<int> order(static_cast<std::size_t>(all));
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
    std::vector<int> found;
    int fits = 0;
    do {
      // order[k] is the item at level k (0 = bottom); height[i] the level of item i (the
      // unlisted blocks are the items from n on).
      std::vector<int> height(order.size());
      for (int k = 0; k < all; ++k) height[order[k]] = k;
      bool ok = true;
      for (int i = 0; i < n && ok; ++i) {
        switch (levels[i]) {
          case 'T':
            ok = height[i] == all - 1;
            break;
          case 'B':
            ok = height[i] == 0;
            break;
          case 'M':
            ok = height[i] != 0 && height[i] != all - 1;
            break;
          case 'u':
            ok = refs[i] >= 0 && height[i] == height[refs[i]] + 1;
            break;
          default:
            ok = refs[i] >= 0 && height[i] == height[refs[i]] - 1;
            break;
        }
      }
      if (ok) {
        ++fits;
        found = order;
      }
    } while (std::next_permutation(order.begin(), order.end()));
    if (fits != 1 && !extra.empty()) {
      // The named blocks fit several stacks: which is not said.
      s = m.prefix().str() + m[1].str() + ungrounded(m[2].str()) + m.suffix().str();
      break;
    }
    if (fits != 1) break;  // left as it is
    std::string spelled;
    for (std::size_t k = 0; k < found.size(); ++k) {
      const auto item = static_cast<std::size_t>(found[k]);
      spelled +=
          (k ? ", " : "") + (item < colours.size() ? colours[item] : extra[item - colours.size()]);
    }
    // An object said after the levels with a place of its own ("...: red below, blue above, and
    // the green block on the left side") is a placement of its own, not another level; its own
    // first place phrase must be that place ("the blue one on them in the middle" is a level).
    static const Regex separate_placement(
        R"(^(?:,? and |, )(?=(?:the )?(?:red|blue|yellow|green) (?:block|bowl|one)\b(?:(?! (?:on|in|at|to|onto|into|of|above|below|under|beneath|over|atop|with|them|it)\b) [^ .;:,]+)*? (?:on|in|at|to) the (?:)" +
        kSpotAlternatives + R"(|(?:(?:red|blue|yellow|green) )?bowl)\b))");
    std::string rest = m.suffix().str();
    if (std::smatch after; std::regex_search(rest, after, separate_placement))
      rest = "; " + after.suffix().str();
    // The levels say where each goes: the order they are listed in ("naming them from the
    // top: ...") says nothing more, and is not read as a reversal of these levels ("from the
    // top right corner" is a spot).
    std::string before = m.prefix().str();
    const auto sentence_at = before.find_last_of(".;");
    static const Rewrite listing_order{
        Regex(
            R"((?:,? (?:naming|listing|counting|going|said|named|listed|given) (?:them |the levels |the blocks )?)?\b(?:from the top(?: down)?|(?:from )?top to bottom)\b)" +
            not_a_spot),
        "",
        {"top"}};
    if (sentence_at == std::string::npos)
      before = rewritten(before, listing_order);
    else
      before = before.substr(0, sentence_at + 1) +
               rewritten(before.substr(sentence_at + 1), listing_order);
    s = before + " in the order of " + spelled + rest;
  }
  static const Regex from_base_up(
      R"(\b(?:,? (?:going|running|ordered|arranged|put|arrange|stack|place) )?from (?:the )?(red|blue|yellow|green)(?: block| one)? (?:at the (?:base|bottom)|on the bottom)(?:,)? (?:up |upward |upwards )?(?:through|via|past) ((?:the )?(?:red|blue|yellow|green)(?: block| one)?(?:(?:,| and|, and) (?:the )?(?:red|blue|yellow|green)(?: block| one)?)*),? (?:up |upward |upwards )?to (?:the )?(red|blue|yellow|green)(?: block| one)?(?: at the top| on top)?\b)");
  static const Regex colour_word(R"(\b(red|blue|yellow|green)\b)");
  if (search(s, m, from_base_up, {"from "})) {
    std::string spelled = m[1].str();
    const std::string middle = m[2];
    for (RegexIterator it(middle.begin(), middle.end(), colour_word), e; it != e; ++it)
      spelled += ", " + it->str();
    spelled += ", " + m[3].str();
    s = m.prefix().str() + " in the order of " + spelled + m.suffix().str();
  }
  return s;
}

/// The objects said by the area or room they are in, in a world of several areas: "the blocks
/// (that are) in the kitchen", "all the blocks on the living room table", "everything that is on
/// the counter", "the block sitting on the kitchen counter" (the one block there), rewritten to
/// the blocks there (a block on a robot is in the room of the robot's area, not on the area).
/// Right after a verb of placing with no other place after it in the clause the place is the
/// target ("move the blocks to the kitchen", "put all the blocks on the kitchen counter"). A
/// phrase that finds no block there (or several for "the block") is marked ungrounded.
std::string resolve_objects_by_area(std::string s, const TextWorld& world,
                                    const WorldNames& names) {
  if (world.areas.size() < 2 ||
      !contains_any(s, {"blocks ", "cubes ", "ones ", "the block ", "the cube ", "every", "each ",
                        "whatever ", "all of them "}))
    return s;
  static const NamedPattern by_area_of(
      R"(\b(?:(all (?:of )?the|the|all|every|each|any|both(?: of)?(?: the)?) (blocks|cubes|ones|objects|things|block|cube|object|thing)|(everything|whatever|all of them))(?: (?:that|which) (?:are|is|sit|sits|stand|stands|lie|lies|rest|rests|are sitting|is sitting|are standing|is standing|are lying|is lying)| sitting| standing| lying| resting| placed| located)?(?: currently| now| right now| at the moment| at present)? (on|in|at|off|from|off of) the ({areas}|{rooms})\b(?!'s| (?:side|corner|handover|middle|top|bottom|left|right)\b))");
  static const Regex placing_verb(
      R"(\b(?:put|place|set|position|arrange|lay|distribute|spread|stand|line up|move|bring|take|carry|transport|send|get|shift|transfer|gather|collect|stack|pile|keep|leave|have)(?: (?:all|both|each|every one))? $)");
  static const Regex later_target(
      R"(^[^.;,]*?\b(?:on|in|to|into|onto|at|over to|across to) (?:the (?!order\b|same\b|end\b|following\b|bottom\b(?! (?:side|left|right)\b)|top\b(?! (?:side|left|right)\b))|(?:a|an|one|two|three|different|separate|its|their|any|each|distinct) (?:different |separate |free |empty |other )?(?:corners?|sides?|spots?|places?|positions?|squares?|bowls?)\b))");
  // "take the blocks off the counter and put them on S": the blocks are put on S.
  static const Regex taken_off(R"(\b(?:take|remove|lift|pick up|grab|get|clear) $)");
  static const Regex then_put(
      R"(^,? and (?:then )?((?:put|place|set|move|bring|carry|stack|arrange|lay) )(?:them|it|those|these)\b)");
  std::smatch m;
  std::size_t next = 0;
  const Regex& by_area = by_area_of(names);
  for (int guard = 0;
       guard < 4 && next < s.size() &&
       std::regex_search(s.cbegin() + static_cast<std::ptrdiff_t>(next), s.cend(), m, by_area);
       ++guard) {
    const std::size_t at = next + static_cast<std::size_t>(m.position(0));
    const bool source = m[4] != "on" && m[4] != "in" && m[4] != "at";
    if (!source && has(s.substr(0, at), placing_verb) && !has(m.suffix().str(), later_target)) {
      next = at + static_cast<std::size_t>(m.length(0));
      continue;
    }
    const std::string where = m[5];
    const bool room = std::none_of(world.areas.begin(), world.areas.end(),
                                   [&](const TextArea& a) { return a.name == where; }) &&
                      std::any_of(world.areas.begin(), world.areas.end(),
                                  [&](const TextArea& a) { return a.room == where; });
    const std::string area = room ? "" : area_named(world, where);
    std::vector<std::string> colours;
    for (const auto& c : kColours) {
      const TextObject* o = world.object(c + " block");
      if (!o) continue;
      const TextObject* base = base_of(world, o->name);
      if (!base) continue;
      if (room) {
        const TextArea* a = world.area(world.area_of(o->name));
        if (a && a->room == where) colours.push_back(c);
      } else if (base->location.kind == TextLocation::Kind::spot && base->location.area == area) {
        colours.push_back(c);
      }
    }
    const bool one = m[1] == "the" && !m[2].str().ends_with("s");
    // "both blocks on the table": the blocks there, which must be exactly two.
    const bool both = m[1].str().starts_with("both");
    const bool grounded = !colours.empty() && (room || !area.empty()) &&
                          (!one || colours.size() == 1) && (!both || colours.size() == 2);
    const std::string with = grounded ? spelled_blocks(colours) : ungrounded(m.str());
    std::string before = s.substr(0, at), after = m.suffix().str();
    if (std::smatch put;
        grounded && source && has(before, taken_off) && std::regex_search(after, put, then_put)) {
      before = std::regex_replace(before, taken_off, "") + put[1].str();
      after = put.suffix().str();
    }
    s = before + with + after;
    next = before.size() + with.size();
  }
  return s;
}

/// Stacks and piles and what is on them, rewritten to the objects they are in the world: "the
/// block on the right side", "whichever block sits in the top left corner", "the stack in the
/// middle", "the top block of the pile on the left side" (the object at the top of what stands
/// there), and, where the text builds no stack, "the stack" / "the tower" after a preposition
/// (the world's one stack: its top after "on" or "onto", its base as a landmark: "opposite the
/// stack"). A phrase that cannot be grounded (nothing stands there, two areas hold something
/// there, no stack or several) is marked ungrounded: not understood.
/// "the block on the top left corner", "whatever is in the middle", "the block that is on S now":
/// the object standing there (the top of its stack), or the object the text put there before
/// (not one it then sends back, nor one said "now" and sent on elsewhere); not grounded when
/// nothing is there.
std::string resolve_objects_on_spots(std::string s, const TextWorld& world) {
  std::smatch m;
  static const std::string where =
      R"((?: (?:that|which))?(?: (?:sits|stands|is|lies|rests|sitting|standing|lying|resting|is sitting|is standing|is currently|is now|now|currently|was|used to be|was sitting|was standing|was lying|had been|is still|still|originally|started|started out|starts|starts out|began))? (?:on|in|at) the ()" +
      kSpotAlternatives + R"()\b(?: now| currently| at the moment| right now| at present)?)";
  static const Regex on_spot(
      R"(\b(?:(?:the|whichever|whatever) (?:top )?(?:block|cube|object|one|thing|stack|tower|pile|heap)(?: of blocks)?|whatever|what))" +
      where);
  std::size_t from = 0;
  for (int guard = 0; guard < 8; ++guard) {
    const std::string tail = s.substr(from);
    if (!std::regex_search(tail, m, on_spot)) break;
    std::string rest = m.suffix().str();
    std::string top = top_at_spot(world, m[1], rest);
    // "the one on the left side" after the text puts a bowl (block) there: that object, when
    // the head does not say otherwise; what stands there now otherwise.
    const std::string said = m.str();
    const std::string head_kind = said.find("block") != std::string::npos ? "block" : "";
    // Past forms ("the block that was in the middle") name what stood there when the
    // instruction was given.
    static const Regex past(R"(\b(?:was|used to be|had been|originally|started|began)\b)");
    if ((said.starts_with("the one ") || said.starts_with("the block ")) &&
        !std::regex_search(said, past)) {
      static const Regex placed(
          "\\bthe ((?:red|blue|yellow|green) (block|bowl)) (?:on|in|at|to) the (" +
          kSpotAlternatives + ")\\b");
      const std::string before = s.substr(0, from) + m.prefix().str();
      std::string named;
      std::size_t named_end = 0;
      for (RegexIterator it(before.begin(), before.end(), placed), e; it != e; ++it) {
        if ((*it)[3] == m[1].str() && (head_kind.empty() || (*it)[2] == head_kind)) {
          named = (*it)[1];
          named_end = static_cast<std::size_t>(it->position(0) + it->length(0));
        }
      }
      // A block the text moved there from a spot this clause sends it back to is not meant ("move
      // the block on S to T, and the block on T to S": a swap): what stands there now is.
      const TextObject* moved = named.empty() ? nullptr : world.object(named);
      static const Regex sent_to(R"(^ (?:on|in|at|to|into|onto) the ([a-z ]+?)(?=$|[.;,]| and\b))");
      std::smatch to;
      const bool back = moved && head_kind == "block" && !top.empty() &&
                        moved->location.kind == TextLocation::Kind::spot &&
                        std::regex_search(rest, to, sent_to) && to[1] == moved->location.name;
      // "the block that is there now" sent on elsewhere by its clause, after the text put another
      // there ("move A to S, and put the block that is there now on T"): what stands there in
      // the world is meant, not A taken on again.
      static const Regex now_said(R"(\b(?:now|currently|at the moment|right now|at present)\b)");
      // Without "now" which of the two is meant is not said: not grounded (was the block the text
      // put there, taken on again). Only in the sentence of the placement and with a block there
      // in the world; otherwise the block the text put there, as before.
      const bool same_sentence =
          before.find_first_of(".;", named_end) == std::string::npos && !top.empty();
      const bool sent_on = moved && !back && same_sentence && top != named &&
                           std::regex_search(rest, to, sent_to) && to[1] != m[1].str();
      if (sent_on &&
          ((!head_kind.empty() && !top.ends_with(" " + head_kind)) || !has(said, now_said)))
        top.clear();
      // "move A to S, then put the block that is there now on it": what stands on S in the world
      // goes on A (was A on itself, the clause lost, silently); said without "now", or with
      // nothing there in the world, not grounded.
      static const Regex onto_it(R"(^ (?:on|onto|on top of|atop|upon) (?:it|that)\b)");
      const bool onto_placed = moved && !back && !sent_on && std::regex_search(rest, onto_it) &&
                               before.find_first_of(".;", named_end) == std::string::npos;
      if (onto_placed && (top.empty() || top == named || !has(said, now_said) ||
                          (!head_kind.empty() && !top.ends_with(" " + head_kind))))
        top.clear();
      if (!named.empty() && !back && !sent_on && !onto_placed &&
          rest.size() == m.suffix().str().size())
        top = named;
    }
    const std::string with = top.empty() ? ungrounded(m.str()) : "the " + top;
    const std::string before = s.substr(0, from) + m.prefix().str();
    s = before + with + rest;
    from = before.size() + with.size();
  }
  return s;
}

std::string resolve_stacks(std::string s, const TextWorld& world, const WorldNames& names) {
  if (!contains_any(s, {"the block ",   "the cube ",   "the object ",  "the one ",   "the thing ",
                        "whichever ",   "whatever ",   "what ",        "stack",      "tower",
                        "pile",         "heap",        "middle block", "middle one", "centre block",
                        "center block", "left block",  "right block",  "left cube",  "right cube",
                        "the bowl ",    "the blocks ", "the cubes ",   "the ones ",  "the only "}))
    return s;
  std::smatch m;
  // "the left stack", "the top right pile": the stack on that spot; not where the word is the
  // verb after a fronted place ("in the middle stack the green block on ...").
  static const Regex stack_by_spot(
      R"(\bthe ((?:top|bottom) (?:left|right)|left|right|top|bottom|middle) (stack|pile|tower|heap)\b(?! (?:the|all|both|them|it|each|every)\b))");
  while (search(s, m, stack_by_spot, {"stack", "pile", "tower", "heap"})) {
    const std::string where = m[1];
    const std::string spot = where == "middle"                      ? "middle"
                             : where.find(' ') != std::string::npos ? where + " corner"
                                                                    : where + " side";
    s = m.prefix().str() + "the " + m[2].str() + " on the " + spot + m.suffix().str();
  }
  static const Regex stack_by_spot_name("\\bthe (" + kSpotAlternatives +
                                        ") (stack|pile|tower|heap)\\b(?! "
                                        "(?:the|all|both|them|it|each|every)\\b)");
  while (search(s, m, stack_by_spot_name, {"stack", "pile", "tower", "heap"}))
    s = m.prefix().str() + "the " + m[2].str() + " on the " + m[1].str() + m.suffix().str();
  // "the red block's stack": the stack the red block is in; "the block (sitting) on the red
  // block": what rests on it.
  static const Regex stack_of(
      R"(\bthe ((?:red|blue|yellow|green) block)'s (?:stack|pile|tower|heap)\b)");
  while (search(s, m, stack_of, {"'s "}))
    s = m.prefix().str() + "the " + top_of(world, m[1]) + m.suffix().str();
  // "the leftmost block" (the lexical pass makes it "the left block"), "the block farthest to
  // the right": the one block whose stack stands in the outermost column; "the block nearest
  // (to) the top left corner": the one whose stack stands nearest that spot of the grid.
  // "... on the table" counts the blocks on the table's grid only (a block on the shelf is not
  // on it).
  static const NamedPattern extreme_block_of(
      R"(\bthe (?:(left|right) (?:block|cube)|(?:block|cube|one)(?: that is| which is)? (?:farthest|furthest|most) (?:to the )?(left|right)(?: side)?)\b( (?:on|of) the (?:{areas})\b)?)");
  const Regex& extreme_block = extreme_block_of(names);
  bool on_table = false;
  for (int guard = 0; guard < 4 && search(s, m, extreme_block,
                                          {"left block", "right block", "left cube", "right cube",
                                           "left", "right"});
       ++guard) {
    const int sign = (m[1].matched ? m[1].str() : m[2].str()) == "left" ? -1 : 1;
    // A later one ("..., and stack it on the rightmost one") is of the same blocks.
    on_table = on_table || m[3].matched;
    const std::string best = block_by_grid_score(
        world, [sign](const GridSpot& g) { return sign * g.x; }, on_table);
    s = m.prefix().str() + (best.empty() ? ungrounded(m.str()) : "the " + best) + m.suffix().str();
  }
  static const Regex nearest_block(
      R"(\bthe (?:block|cube|one)(?: that is| which is)? (?:nearest|closest) (?:to )?the ()" +
      kSpotAlternatives + R"()\b)");
  for (int guard = 0; guard < 4 && search(s, m, nearest_block, {"nearest", "closest"}); ++guard) {
    const auto to = grid_of(m[1]);
    const std::string best = to ? block_by_grid_score(world,
                                                      [&to](const GridSpot& g) {
                                                        return -((g.x - to->x) * (g.x - to->x) +
                                                                 (g.y - to->y) * (g.y - to->y));
                                                      })
                                : "";
    s = m.prefix().str() + (best.empty() ? ungrounded(m.str()) : "the " + best) + m.suffix().str();
  }
  // "the only block that (currently) sits on a corner (of the table)": the one block standing on
  // a spot of that kind; not grounded when none or several do.
  static const NamedPattern only_block_at_kind_of(
      R"(\bthe only (?:block|cube|one)(?: that| which)?(?: is)?(?: currently| now)?(?: (?:sits|sitting|stands|standing|lies|lying|rests|resting|is|placed))? (?:on|in|at) (?:a|any|one of the) (?:(top|bottom|left|right) )?(corner|side)s?(?: of the (?:{last}))?\b)");
  const Regex& only_block_at_kind = only_block_at_kind_of(names);
  for (int guard = 0; guard < 4 && search(s, m, only_block_at_kind, {"only "}); ++guard) {
    const std::string side = m[1].matched ? m[1].str() : "";
    std::vector<std::string> found;
    for (const auto& c : kColours) {
      const TextObject* o = world.object(c + " block");
      if (!o || o->location.kind != TextLocation::Kind::spot) continue;
      const auto g = grid_of(o->location.name);
      if (!g || !is_kind(m[2], *g)) continue;
      if (!side.empty() && o->location.name.find(side) == std::string::npos) continue;
      found.push_back(top_of(world, o->name));
    }
    s = m.prefix().str() + (found.size() == 1 ? "the " + found.front() : ungrounded(m.str())) +
        m.suffix().str();
  }
  // "the blocks (that are) on the bottom corners", "the blocks in the corners", "the blocks on
  // the sides": every block standing on a spot of that kind; not grounded when none does or a
  // stack stands there (which of its blocks is meant is not said).
  static const Regex blocks_at_kind(
      R"(\b(?:all )?(?:of )?the (?:two |three )?(?:blocks|cubes|ones)(?: that are| which are| sitting| standing| lying| currently| now)? (?:on|in|at) (?:the |all the )?(?:two |four )?(?:(top|bottom|left|right) )?(corners|sides)\b(?! of\b))");
  // Right after a verb of placing with no other place after it in the clause ("put the blocks
  // on the corners", "... on the four corners in alphabetical order"), the place is the target.
  static const Regex placing_verb(
      R"(\b(?:put|place|set|position|arrange|lay|distribute|spread|stand|line up) $)");
  static const Regex later_target(R"(^[^.;]*?\b(?:on|in|to|into|onto|at) the\b)");
  // A place after a comma and a block or a word of distribution is that block's own ("put the
  // blocks in the corners, one block per corner, red in the top left one"): not a later target of
  // the blocks (was the blocks read as those standing on corners, silently).
  static const Regex own_placement(
      R"(, *(?:(?:one (?:block |cube )?(?:per|on each|in each|to each|for each) (?:corner|side)|each (?:one )?(?:on|in) (?:a |its own |their own )?(?:different |separate )?(?:corner|side)),? *)?(?:with |and )?(?:the )?(?:red|blue|yellow|green)\b.*)");
  std::size_t next = 0;
  for (int guard = 0; guard < 4 && next < s.size() && contains_any(s, {"corners", "sides"}) &&
                      std::regex_search(s.cbegin() + static_cast<std::ptrdiff_t>(next), s.cend(), m,
                                        blocks_at_kind);
       ++guard) {
    const std::size_t at = next + static_cast<std::size_t>(m.position(0));
    if (has(s.substr(0, at), placing_verb) &&
        !has(std::regex_replace(m.suffix().str(), own_placement, ""), later_target)) {
      next = at + static_cast<std::size_t>(m.length(0));
      continue;
    }
    const std::string side = m[1].matched ? m[1].str() : "";
    const std::string head = m[2] == "corners" ? "corner" : "side";
    std::vector<std::string> colours;
    bool stacked = false;
    std::string area;
    for (const auto& c : kColours) {
      const TextObject* o = world.object(c + " block");
      if (!o || o->location.kind != TextLocation::Kind::spot) continue;
      const auto g = grid_of(o->location.name);
      if (!g || !is_kind(head, *g)) continue;
      if (!side.empty() && o->location.name.find(side) == std::string::npos) continue;
      if (!area.empty() && o->location.area != area) {
        colours.clear();
        break;
      }
      area = o->location.area;
      stacked = stacked || !world.on_top_of(o->name).empty();
      colours.push_back(c);
    }
    const std::string with =
        colours.empty() || stacked ? ungrounded(m.str()) : spelled_blocks(colours);
    s = s.substr(0, at) + with + m.suffix().str();
    next = at + with.size();
  }
  s = resolve_related_objects(s, world, true);
  // "the block to the right of the red block", "the one behind it": what stands on the spot in
  // that direction from the object's spot; "on the middle block": the block in the middle.
  static const Regex beside_object(
      R"(\bthe (?:block|cube|object|one|thing)(?: that is| which is| sitting| standing)?(?: directly| just| immediately| right)? (?:(?:to the |on the )?(left|right) of|(behind|in front of|below|under|beneath|underneath|above|over)) the ((?:red|blue|yellow|green) (?:block|bowl))\b)");
  for (int guard = 0; guard < 4 && search(s, m, beside_object,
                                          {"left of", "right of", "behind", "front of", "below",
                                           "under", "beneath", "above", "over"});
       ++guard) {
    const std::string said = m[2].str();
    const TextObject* reference = world.object(m[3]);
    if (reference && (said == "below" || said == "under" || said == "beneath" ||
                      said == "underneath" || said == "above" || said == "over")) {
      // In a stack "below" and "above" are the levels next to it; on the table the spot.
      const bool down = said != "above" && said != "over";
      const auto above = world.on_top_of(m[3]);
      std::string level;
      if (down && reference->location.kind == TextLocation::Kind::object)
        level = reference->location.name;
      if (!down && above.size() == 1) level = above.front();
      if (!level.empty() || !world.on_top_of(m[3]).empty() ||
          reference->location.kind == TextLocation::Kind::object) {
        s = m.prefix().str() + (level.empty() ? ungrounded(m.str()) : "the " + level) +
            m.suffix().str();
        continue;
      }
    }
    const std::string relation = m[1].matched            ? m[1].str()
                                 : said == "behind"      ? "above"
                                 : said == "in front of" ? "below"
                                 : said == "over"        ? "above"
                                 : said == "under" || said == "beneath" || said == "underneath"
                                     ? "below"
                                     : said;
    const std::string from =
        spot_of_object(s, static_cast<std::size_t>(m.position(0)), m[3], world);
    const auto spot = from.empty() ? std::nullopt : related_spot("spot", relation, from);
    std::string top;
    if (spot) {
      std::string none;
      top = top_at_spot(world, *spot, none);
    }
    s = m.prefix().str() + (top.empty() ? ungrounded(m.str()) : "the " + top) + m.suffix().str();
  }
  static const Rewrite middle_block{
      Regex(R"(\b(on|onto|on top of) the (?:middle|centre|center) (?:block|one|cube)\b)"),
      "$1 the block in the middle",
      {"middle ", "centre ", "center "}};
  s = rewritten(s, middle_block);
  static const Regex resting_on(
      R"(\bthe (?:block|cube|object|one|thing)(?: (?:that|which))?(?: (?:sits|stands|is|lies|rests|sitting|standing|lying|resting|is sitting|is standing|is resting))? on (?:top of )?the ((?:red|blue|yellow|green) block)\b)");
  for (int guard = 0; guard < 4 && search(s, m, resting_on, {" on "}); ++guard) {
    const auto above = world.on_top_of(m[1]);
    s = m.prefix().str() + (above.size() == 1 ? "the " + above.front() : ungrounded(m.str())) +
        m.suffix().str();
  }
  s = resolve_objects_on_spots(s, world);
  // "the top block of / off the red block": the top of the red block's stack.
  static const Regex top_block(
      R"(\bthe (?:top|uppermost|highest) (?:block|cube|one|object) (?:of|from|off|on) the ((?:red|blue|yellow|green) (?:block|bowl))\b)");
  while (search(s, m, top_block, {"top ", "uppermost", "highest"}))
    s = m.prefix().str() + "the " + top_of(world, m[1]) + m.suffix().str();
  // "the bottom block of the red block" (also "of the stack on S", whose top it is): the base of
  // that stack; not grounded when the block stands alone.
  static const Regex bottom_block(
      R"(\bthe (?:bottom|lowest|bottommost|base) (?:block|cube|one|object) (?:of|from|in) the ((?:red|blue|yellow|green) block)\b)");
  for (int guard = 0; guard < 4 && search(s, m, bottom_block, {"bottom ", "lowest", "base "});
       ++guard) {
    const TextObject* base = base_of(world, m[1]);
    const bool alone = base && base->name == m[1].str() && world.on_top_of(m[1]).empty();
    if (!base || alone) {
      s = m.prefix().str() + ungrounded(m.str()) + m.suffix().str();
      break;
    }
    s = m.prefix().str() + "the " + base->name + m.suffix().str();
  }
  // "the top block of the stack", where the text builds none: the top of the world's one stack.
  static const Regex top_of_the_stack(
      R"(\bthe (?:top|uppermost|highest) (?:block|cube|one|object) (?:of|from|off|on) the (?:stack|tower|pile|heap)\b)");
  if (search(s, m, top_of_the_stack, {"top ", "uppermost", "highest"})) {
    const std::string base = only_stack_base(world);
    s = m.prefix().str() + (base.empty() ? ungrounded(m.str()) : "the " + top_of(world, base)) +
        m.suffix().str();
  }
  // "the stack" after a preposition, where the text builds none: the world's one stack.
  static const Regex built(
      R"(\b(?:red|blue|yellow|green) (?:block|bowl) on (?:top of )?(?:the (?:red|blue|yellow|green) block|it)\b|\b(?:stack|pile|heap)\b)");
  static const Regex the_stack(
      R"(\b(on top of|onto|on|opposite|across from|next to|beside|near|behind|in front of|left of|right of|from|facing|above|below) the (?:stack|tower|pile|heap)\b(?! of\b))");
  for (int guard = 0; guard < 4 && search(s, m, the_stack, {"stack", "tower", "pile", "heap"});
       ++guard) {
    const std::string before = m.prefix().str();
    const std::string on = m[1];
    const bool target = on == "on top of" || on == "onto" || on == "on";
    if (std::regex_search(before, built)) {
      // The text's own stack: "on the stack" is read further on (on what was put last); as a
      // landmark it is where the support of the latest "A on B" stands.
      static const Regex support(
          R"(\b(?:red|blue|yellow|green) (?:block|bowl) on (?:top of )?the ((?:red|blue|yellow|green) block)\b)");
      std::string base;
      for (RegexIterator it(before.begin(), before.end(), support), e; it != e; ++it)
        base = (*it)[1];
      if (target || base.empty()) break;
      s = before + on + " the " + base + m.suffix().str();
      continue;
    }
    const std::string base = only_stack_base(world);
    // As a target, the top of what is left of the tower: a top the text has already taken away
    // ("move the top block of the tower to S, and put A on the tower": on the block below it).
    std::string top = base.empty() ? "" : top_of(world, base);
    while (!top.empty() && taken_before(before, top)) {
      const TextObject* block = world.object(top);
      top = block && block->location.kind == TextLocation::Kind::object ? block->location.name : "";
    }
    if (base.empty() || (target && top.empty())) {
      s = before + ungrounded(m.str()) + m.suffix().str();
      continue;
    }
    s = before + (target ? "on" : on) + " the " + (target ? top : base) + m.suffix().str();
  }
  // "the tower (itself) should not move", "the tower stays where it is" as the subject of its
  // clause: the world's one tower, what is left of it where the text took its top away, stays,
  // which asks nothing; the first "it" after it, before any other block is named, is that tower's
  // top ("..., and the red block goes on top of it"; was the block taken away). No one tower in
  // the world: not grounded.
  static const Regex tower_stays(
      R"((^|[.;] |, |,? and )the (?:stack|tower|pile|heap)(?: itself)? (?:(?:should|must|will|is to|has to|needs to|ought to|can) )?(?:(?:(?:should|must|will|does|do) not|(?:should|must)n't|doesn't|won't|never) (?:move|be moved|be touched|change)|(?:stay|stays|remain|remains)(?: (?:where it is|where it stands|in place|put|as it is|there|unchanged|untouched))?)(?:,? (?:and|but|while|then) (?=[a-z])|(?=$|[.;])))");
  static const Regex on_it(R"(\b(?:on top of|onto|on|atop) it\b)");
  for (int guard = 0; guard < 4 && search(s, m, tower_stays, {"stack", "tower", "pile", "heap"});
       ++guard) {
    const std::string before = m.prefix().str();
    // The text's own stack ("stack A on B; the stack stays there"): left as it is.
    if (std::regex_search(before, built)) break;
    const std::string base = only_stack_base(world);
    std::string top = base.empty() ? "" : top_of(world, base);
    while (!top.empty() && taken_before(before, top)) {
      const TextObject* block = world.object(top);
      top = block && block->location.kind == TextLocation::Kind::object ? block->location.name : "";
    }
    if (top.empty()) {
      s = before + m[1].str() + ungrounded(m.str().substr(m[1].length())) + m.suffix().str();
      continue;
    }
    // The first "it" after the phrase, where it is "on (top of) it".
    std::string after = m.suffix().str();
    static const Regex it(R"(\bit\b)");
    std::smatch first, on;
    static const Regex object(R"(\b(?:red|blue|yellow|green) (?:block|bowl|one)\b)");
    const auto objects_before = [&](const std::smatch& at) {
      const std::string head = at.prefix().str();
      return std::distance(RegexIterator(head.begin(), head.end(), object), RegexIterator());
    };
    // Only the block put on it named before it ("..., put A on S and B on it": "it" is A).
    if (std::regex_search(after, first, it) && std::regex_search(after, on, on_it) &&
        on.position(0) + on.length(0) == first.position(0) + first.length(0) &&
        objects_before(on) <= 1)
      after = on.prefix().str() + "on the " + top + on.suffix().str();
    const std::string lead = m[1].str() == ", " || m[1].str().ends_with("and ") ? "" : m[1].str();
    s = before + lead + after;
  }
  // "the block that is now on top of that tower" after the text took the tower's top away: what
  // the object the text moved last before it stood on (not grounded when the object named last
  // is not taken by a verb of moving, or stood on nothing).
  static const Regex now_on_top(
      R"(\b(?:the|whatever|whichever) (?:block|cube|one)(?: (?:that|which))?(?: now)?(?: (?:is|sits|stands|rests|lies|put))?(?: now)? (?:on|at the top of) (?:that|this) (?:tower|stack|pile|heap)\b)");
  static const Regex named_object(R"(\b(?:red|blue|yellow|green) (?:block|bowl)\b)");
  for (int guard = 0; guard < 4 && search(s, m, now_on_top,
                                          {"that tower", "that stack", "that pile", "that heap",
                                           "this tower", "this stack", "this pile", "this heap"});
       ++guard) {
    const std::string before = m.prefix().str();
    std::string last;
    bool moved = false;
    for (RegexIterator it(before.begin(), before.end(), named_object), e; it != e; ++it) {
      last = it->str();
      moved = has(before.substr(0, static_cast<std::size_t>(it->position(0))), taking_verb());
    }
    const TextObject* taken = last.empty() ? nullptr : world.object(last);
    const bool stood_on = moved && taken && taken->location.kind == TextLocation::Kind::object;
    s = before + (stood_on ? "the " + taken->location.name : ungrounded(m.str())) +
        m.suffix().str();
  }
  return s;
}

/// "Put A on the table and B on the counter, (both|each) on the S": one place phrase after two
/// targets in two areas is each target's spot in its own area ("A on the S of the table and B on
/// the S of the counter"). Only after a comma or with both/each/respectively; the areas must be
/// two different areas of the world.
std::string resolve_shared_places(std::string s, const TextWorld& world) {
  if (world.areas.size() < 2 || s.find(" and the ") == std::string::npos) return s;
  static const Regex shared(
      R"(\bthe ((?:red|blue|yellow|green) (?:block|bowl)) (?:on|onto|to|in|into) the ([a-z]+(?: [a-z]+){0,2}?) and the ((?:red|blue|yellow|green) (?:block|bowl)) (?:on|onto|to|in|into) the ([a-z]+(?: [a-z]+){0,2}?)(?:,(?: both| each| respectively)?| both| each| respectively) (?:on|in|at|onto|to) the ()" +
      kSpotAlternatives + R"()\b)");
  std::smatch m;
  for (int guard = 0; guard < 4 && std::regex_search(s, m, shared); ++guard) {
    const std::string first = area_named(world, m[2]), second = area_named(world, m[4]);
    if (first.empty() || second.empty() || first == second) break;
    s = m.prefix().str() + "the " + m[1].str() + " on the " + m[5].str() + " of the " + first +
        " and the " + m[3].str() + " on the " + m[5].str() + " of the " + second + m.suffix().str();
  }
  // "put A on the kitchen counter (in the kitchen) and B on S ...": two placements, the first to
  // an area or a room (not "put A and B" on what follows).
  static const Regex area_then_object(
      R"(\bthe (?:red|blue|yellow|green) (?:block|bowl) (?:on|onto|to|in|into) the ([a-z]+(?: [a-z]+){0,2}?)( and)( the (?:red|blue|yellow|green) (?:block|bowl) (?:on|onto|to|in|into) the ))");
  std::size_t from = 0;
  for (int guard = 0; guard < 4; ++guard) {
    const std::string tail = s.substr(from);
    if (!std::regex_search(tail, m, area_then_object)) break;
    const std::string named = m[1];
    const bool is_room = std::any_of(world.areas.begin(), world.areas.end(),
                                     [&](const TextArea& a) { return a.room == named; });
    const auto and_at = from + static_cast<std::size_t>(m.position(2));
    from = and_at + static_cast<std::size_t>(m.length(2));
    if (area_named(world, named).empty() && !is_room) continue;
    s = s.substr(0, and_at) + ", and put" + s.substr(and_at + 4);
    from = and_at + 9;
  }
  return s;
}

/// Words that refer to the latest spot named before them: "that corner", "the same side",
/// "this spot", "there" (not "there is", not "the table there"), rewritten to that spot. With
/// `defer_landmarks`, one whose latest spot is the landmark of a relative place ("to the corner
/// opposite the S, and ... there", "on S, B on the corner opposite it, and C there") is left for a
/// later call, once that place is resolved.
std::string resolve_spot_pronouns(std::string s, const TextWorld& world, bool defer_landmarks) {
  static const Regex pronoun(
      R"(\b(?:that|this|the same) (?:corner|side|spot|place|position|square)\b|\bthere\b)");
  static const Regex last_spot("\\b(" + kSpotAlternatives + ")\\b");
  std::smatch m;
  std::size_t from = 0;
  for (int guard = 0; guard < 8; ++guard) {
    const std::string rest = s.substr(from);
    if (!std::regex_search(rest, m, pronoun)) break;
    const std::size_t at = from + static_cast<std::size_t>(m.position(0));
    const std::size_t end = at + static_cast<std::size_t>(m.length(0));
    const std::string before = s.substr(0, at), after = s.substr(end);
    from = end;
    if (m.str() == "there" && (ends_with_area_word(before, world) || after.starts_with(" is") ||
                               after.starts_with(" are")))
      continue;
    std::string spot;
    std::size_t spot_at = 0;
    for (RegexIterator it(before.begin(), before.end(), last_spot), e; it != e; ++it) {
      spot = (*it)[1];
      spot_at = static_cast<std::size_t>(it->position(0));
    }
    static const Regex landmark(
        R"(\b(?:opposite|across from|next to|adjacent to|beside|clockwise|counterclockwise|left of|right of|above|below|diagonal to|nearest|closest|farthest|furthest)(?: to| from| of)? the $)");
    // Also a relative place said of "it" after the spot ("..., B on the corner opposite it, and C
    // there"): its landmark is that spot's object.
    static const Regex of_it(
        R"(\b(?:opposite|across from|next to|adjacent to|beside|clockwise|counterclockwise|left of|right of|above|below|diagonal to|nearest|closest|farthest|furthest)(?: to| from| of)? it\b)");
    if (defer_landmarks && !spot.empty() &&
        (has(before.substr(0, spot_at), landmark) || has(before.substr(spot_at), of_it)))
      continue;
    if (spot.empty() && m.str() == "there") {
      // No spot named before: where the latest object something goes on or in stands ("put A on
      // the B block, and C on the corner clockwise from there").
      static const Regex target_object(
          R"(\b(?:on|onto|in|into) (?:top of )?the ((?:red|blue|yellow|green) (?:block|bowl))\b)");
      std::string object;
      for (RegexIterator it(before.begin(), before.end(), target_object), e; it != e; ++it)
        object = (*it)[1];
      if (!object.empty()) spot = spot_of_object(s, at, object, world);
    }
    if (spot.empty()) continue;
    // "there" is a place ("on the S"), but after "from" or "of" it names the spot itself ("the
    // first corner clockwise from there").
    const bool place = m.str() == "there" && !before.ends_with("from ") && !before.ends_with("of ");
    const std::string with = place ? "on the " + spot : "the " + spot;
    s = before + with + after;
    from = before.size() + with.size();
  }
  return s;
}

/// "... to the left of the bowl along the bottom edge" once the relation is read: a spot on that
/// side is that spot; another (the middle, a spot of another side) is not understood.
std::string along_a_side(std::string s) {
  static const Regex along_side("\\b((?:on|in|at) the (" + kSpotAlternatives +
                                "))( of the [a-z ]+?)? along the (top|bottom|left|right) "
                                "(?:side|edge)\\b(?! of\\b)");
  if (contains_any(s, {"along the "})) {
    std::string out;
    std::size_t from = 0;
    for (RegexIterator it(s.begin(), s.end(), along_side), e; it != e; ++it) {
      const auto& m = *it;
      const std::string spot = m[2].str();
      const std::string side = m[4].str();
      const bool on_it = spot.find(side + " ") != std::string::npos;
      out += s.substr(from, static_cast<std::size_t>(m.position(0)) - from) +
             (on_it ? m[1].str() + m[3].str() : ungrounded(m.str()));
      from = static_cast<std::size_t>(m.position(0) + m.length(0));
    }
    s = out + s.substr(from);
  }
  return s;
}

/// Fronted places: "into the green bowl put the blue block" -> "put the blue block in the green
/// bowl", "..., and on the left side stack A on B" -> "..., and stack A on B on the left side".
/// The place goes after the objects of the first verb only: "in the middle, put A and stack B on
/// it" puts A there; "..., put A with B on it" keeps the with-phrase after the place.
std::string unfronted_places(const std::string& s, const WorldNames& names) {
  static const NamedPattern fronted(
      R"((^|[.;:] |, then |, and then |, and |, | and )(in|on|at) the ((?:red|blue|yellow|green) (?:block|bowl)|bowl|(?:top|bottom) (?:left|right) corner|(?:top|bottom|left|right) side|middle)( of the (?:{areas}))?,? (put|place|set|drop|stack|build|make|pile|erect|assemble) ([^.;,]+?)(?=$|[.;,]| (?:and |and then |then )?(?:put|place|set|drop|stack|build|make|pile|erect|assemble|move)\b| with | so that | such that ))");
  if (!contains_any(s, {"in the ", "on the ", "at the "})) return s;
  return std::regex_replace(s, fronted(names), "$1$5 $6 $2 the $3$4");
}

/// The spot of a landmark phrase of a relation ("it", "that", "the red block", "the bowl": the
/// latest object of that kind named before `at`, else the world's only one), as
/// referenced_spot finds it; empty when it is not known.
std::string landmark_spot(const std::string& text, std::size_t at, const std::string& phrase,
                          const TextWorld& world) {
  std::string ref = phrase.starts_with("the ") ? phrase.substr(4) : phrase;
  if (ref == "block" || ref == "bowl") {
    const Regex kind("\\b(?:red|blue|yellow|green) " + ref + "\\b");
    const std::string before = text.substr(0, at);
    std::string latest;
    for (RegexIterator it(before.begin(), before.end(), kind), e; it != e; ++it) latest = it->str();
    if (latest.empty() && ref == "block") return "";
    if (!latest.empty()) ref = latest;
  }
  // "the yellow block next to it": "it" is not the object the relation places.
  if (ref == "it" || ref == "that") {
    static const Regex placed("\\bthe (?:" + kObjectAlternatives +
                              ")(?: (?!and\\b|then\\b|the\\b)[a-z]+){0,2} $");
    std::smatch m;
    const std::string before = text.substr(0, at);
    if (std::regex_search(before, m, placed))
      return referenced_spot(m.prefix().str(), static_cast<std::size_t>(m.position(0)), ref, world);
  }
  return referenced_spot(text, at, ref, world);
}

/// "next to it on the top side", "beside the red block on the left side": the spot says where,
/// and the relation must agree with it: the spot one step along a row or column from the
/// landmark's spot (where the text puts it, else where it stands); else, or where that spot is
/// not known, the phrase is not understood (was the spot, whatever the landmark). "next to them"
/// is dropped as before (each match of `pattern`, tried where one of `needles` occurs), and so is
/// a relation before something other than a spot of the grid.
std::string beside_landmark_then_spot(const std::string& text, const TextWorld& world,
                                      const Regex& pattern,
                                      const std::vector<std::string>& needles) {
  if (!contains_any(text, needles)) return text;
  static const Regex spot_after("^the (" + kSpotAlternatives + ")\\b");
  static const Regex landmark_of(R"(^\S+(?: to)? (it|them|that|the [a-z ]+?),? (?:on|at|in) $)");
  std::string out;
  std::string rest = text;
  std::smatch m;
  while (std::regex_search(rest, m, pattern)) {
    const std::string before = out + m.prefix().str();
    const std::string after = m.suffix().str();
    std::smatch spot, landmark;
    std::string with = m[1].str() + " ";
    const std::string said = m.str();
    if (std::regex_search(after, spot, spot_after) &&
        std::regex_match(said, landmark, landmark_of) && landmark[1] != "them") {
      const auto from =
          grid_of(landmark_spot(before + said + after, before.size(), landmark[1].str(), world));
      const auto to = grid_of(spot[1].str());
      // A landmark that stands on another area than the one the spot is said of ("beside the
      // blue block on the top left corner of the kitchen counter", the blue block on the table).
      static const Regex of_area(R"(^ of the ([a-z]+)(?: ([a-z]+))?(?: ([a-z]+))?)");
      std::smatch area;
      const std::string object =
          landmark[1].str().starts_with("the ") ? landmark[1].str().substr(4) : std::string();
      const TextObject* o = object.empty() ? nullptr : world.object(object);
      const std::string tail = after.substr(static_cast<std::size_t>(spot.length(0)));
      bool other_area = false;
      if (o && o->location.kind == TextLocation::Kind::spot &&
          spot_put_in_text(before, before.size(), object, world).empty() &&
          std::regex_search(tail, area, of_area)) {
        // The longest run of the words after "of the" that names an area of the world.
        std::string named;
        for (std::size_t n = 3; n >= 1 && named.empty(); --n) {
          std::string words = area[1].str();
          for (std::size_t k = 2; k <= n && area[k].matched; ++k) words += " " + area[k].str();
          if (n == 1 || area[n].matched) named = area_named(world, words);
        }
        other_area = !named.empty() && named != o->location.area;
      }
      if (!from || !to || std::abs(from->x - to->x) + std::abs(from->y - to->y) != 1 || other_area)
        with = ungrounded(said + spot.str());
    }
    out = before + with;
    rest =
        with.starts_with("\x01") ? after.substr(static_cast<std::size_t>(spot.length(0))) : after;
  }
  return out + rest;
}

}  // namespace

/// "Gather all four blocks on the living room table, the red and blue ones stacked on S, and the
/// others on T": a summary of the clauses after it, which place each of its blocks; read as the
/// area framing them ("on the living room table, ...", its groups of corners or sides that
/// area's; was one stack of all the blocks). Only
/// where the area is the world's and every block of the summary is named again after it.
std::string summaries_before_their_placements(std::string s, const TextWorld& world) {
  if (!contains_any(s, {", the "})) return s;
  static const Regex summary(
      R"((^|[.;] )(?:gather|collect|bring|put|move|place|set|carry|take|get) ((?:the (?:red|blue|yellow|green) block(?:,| and|, and) )+the (?:red|blue|yellow|green) block) (?:together )?(?:on|onto|to|at|in) the ([a-z]+(?: [a-z]+){0,2}), (?=the ))");
  static const Regex colour(R"(\b(?:red|blue|yellow|green)\b)");
  std::smatch m;
  if (!std::regex_search(s, m, summary) || area_named(world, m[3].str()).empty()) return s;
  const std::string rest = m.suffix().str().substr(0, m.suffix().str().find_first_of(".;"));
  const std::string list = m[2].str();
  for (RegexIterator it(list.begin(), list.end(), colour), e; it != e; ++it) {
    if (!has(rest, Regex("\\b" + it->str() + "\\b"))) return s;
  }
  // A later clause's spot of another area ("gather all four blocks on the living room table, ...,
  // and the yellow and green ones on the two right corners of the kitchen counter"): the summary
  // and that clause disagree; not understood (was the later clause's area, silently).
  const std::string area = area_named(world, m[3].str());
  static const Regex of_area(R"(\bof the ([a-z]+(?: [a-z]+){0,2}))");
  for (RegexIterator it(rest.begin(), rest.end(), of_area), e; it != e; ++it) {
    const std::string named = (*it)[1];
    for (std::size_t end = named.size(); end != std::string::npos && end > 0;
         end = named.rfind(' ', end - 1)) {
      const std::string other = area_named(world, named.substr(0, end));
      if (other.empty()) continue;
      if (other != area)
        return m.prefix().str() + m[1].str() + ungrounded(m.str().substr(m[1].length())) +
               m.suffix().str();
      break;
    }
  }
  // Groups of corners or sides named after it are the area's too ("on the two right corners").
  static const Regex group(R"(\b(corners|sides)\b(?! of the\b))");
  const std::string after = m.suffix().str();
  const std::size_t end = std::min(after.size(), after.find_first_of(".;"));
  return m.prefix().str() + m[1].str() + "on the " + m[3].str() + ", " +
         std::regex_replace(after.substr(0, end), group, "$1 of the " + m[3].str()) +
         after.substr(end);
}

/// Relational descriptions of places and sets, rewritten to what they denote.
std::string resolve_places(std::string s, const TextWorld& world) {
  const WorldNames names = world_names(world);
  std::smatch m;
  // A placement said without a verb of placing ("red block in the middle, with the yellow one on
  // top", "the red block goes on S with the yellow block at the top"): "put" (was not understood).
  // Also before a coordinated placement ("..., with the yellow one on top, and the blue block on
  // T": was the yellow block on T and the blue one on it, silently).
  static const Regex verbless_with_top(
      R"((^|[.;:] )(?:the )?((?:red|blue|yellow|green) block) (?:(?:goes|should go|must go|is to go|will go) )?((?:in|on|at|onto|to) the [^.;,]*?,? with the (?:red|blue|yellow|green) block (?:on top|at the top|on the top|at the very top)\b)(?=$|[.;]|,? (?:and|then)\b))");
  if (contains_any(s, {" with the "}))
    s = std::regex_replace(s, verbless_with_top, "$1put the $2 $3");
  // "the red block on the middle with the green block on top should end up on the left side": a
  // stack that is to move, said by where its base stands and what is on top. Where the world has
  // the block on that place, the place describes it: the stack moves (was the green block moved
  // alone, the red one put on the first place, silently); elsewhere not understood. Two places for
  // one stack after a verb ("put A on S with B on top on T") are not understood either.
  static const Regex moving_stack(
      R"((^|[.;:,] )((?:the )?(?:red|blue|yellow|green) block) (?:(?:that is|which is|now|currently|standing|sitting) )?(?:on|in|at) the ([^.;,]+?),? (with the (?:red|blue|yellow|green) block (?:on top|on it|on top of it|(?:stacked|sitting|standing|resting) on (?:top of )?it)) ((?:(?:should|must|will|needs to|has to|is to|ought to) )?(?:end up|ends up|go|goes|be moved|be put|be placed|be set|move|moves|be) (?:on|in|at|to|onto|into) the ))");
  if (contains_any(s, {" with "}))
    s = replaced_each(s, moving_stack, [&](const std::smatch& m) {
      const std::string object = m[2].str().starts_with("the ") ? m[2].str().substr(4) : m[2].str();
      const std::string place = m[3].str();
      const TextObject* o = world.object(object);
      const bool there =
          o && o->location.kind == TextLocation::Kind::spot &&
          (place == o->location.name || place.starts_with(o->location.name + " of the "));
      if (!there) return m[1].str() + ungrounded(m.str().substr(m[1].length()));
      static const Regex level(R"(^(with the [a-z]+ block) .*$)");
      return m[1].str() + "the " + object + " " +
             std::regex_replace(m[4].str(), level, "$1 on top") + " " + m[5].str();
    });
  static const Regex stack_between_places(
      R"(\b(?:put|place|set|move|stack|stand) the (?:red|blue|yellow|green) block (?:on|in|at) the [^.;,]+?,? with the (?:red|blue|yellow|green) block (?:on top|on it|on top of it),? (?:on|in|at|to|onto|into) the [a-z ]+)");
  if (std::smatch two; search(s, two, stack_between_places, {" with "}))
    s = two.prefix().str() + ungrounded(two.str()) + two.suffix().str();
  // "the block whose colour comes first in alphabetical order", "the one whose colour comes
  // last": of the world's blocks, by the names of their colours.
  if (contains_any(s, {"alphabetical"})) {
    static const Regex by_name(
        R"(\b(?:the (?:block|one)|whichever block) (?:whose|with the) colou?r(?: name)? (?:comes |is |goes )?(first|last)(?: (?:in alphabetical order(?: of (?:their|the|its) colou?rs?)?|alphabetically))?\b)");
    std::vector<std::string> names;
    for (const auto& c : kColours) {
      if (world.object(c + " block")) names.push_back(c);
    }
    std::sort(names.begin(), names.end());
    for (int guard = 0; guard < 4 && !names.empty() && std::regex_search(s, m, by_name); ++guard)
      s = m.prefix().str() + "the " + (m[1] == "first" ? names.front() : names.back()) + " block" +
          m.suffix().str();
  }
  // "line up the red, yellow and blue blocks from left to right along the top side": three
  // blocks on the three spots of that row (column), in the order said (left to right, top to
  // bottom unless said); another count or a direction across the row is not understood.
  static const NamedPattern along_edge_of(
      R"(\b(?:put|place|set|arrange|lay|position|line)(?: up| out)? (the (?:(?:red|blue|yellow|green)(?: block)?(?:,|, and| and) (?:the )?)+(?:red|blue|yellow|green) blocks?)(?: (from (?:left to right|right to left|top to bottom|bottom to top)))? (?:along|across|down|on|in|at) the (top|bottom|left|right) (?:side|edge|row|column)(?: of the (?:{last}))?(?: (from (?:left to right|right to left|top to bottom|bottom to top)))?)");
  const Regex& along_edge = along_edge_of(names);
  for (int guard = 0; guard < 2 && search(s, m, along_edge, {"along", "across", "down", " from "});
       ++guard) {
    const std::string side = m[3], list = m[1];
    const std::string direction = m[2].matched ? m[2].str() : m[4].matched ? m[4].str() : "";
    const bool row = side == "top" || side == "bottom";
    const bool said_along = direction.empty() || (row ? direction.find("left") != std::string::npos
                                                      : direction.find("top") != std::string::npos);
    const bool backwards = direction == "from right to left" || direction == "from bottom to top";
    static const Regex colour(R"(\b(?:red|blue|yellow|green)\b)");
    std::vector<std::string> colours;
    for (RegexIterator it(list.begin(), list.end(), colour), e; it != e; ++it)
      colours.push_back(it->str());
    // Along a row from the left, along a column from the top.
    std::vector<std::string> spots =
        row ? std::vector<std::string>{side + " left corner", side + " side",
                                       side + " right corner"}
            : std::vector<std::string>{"top " + side + " corner", side + " side",
                                       "bottom " + side + " corner"};
    if (backwards) std::reverse(spots.begin(), spots.end());
    if (colours.size() != 3 || !said_along) {
      s = m.prefix().str() + ungrounded(m.str()) + m.suffix().str();
      break;
    }
    s = m.prefix().str() + "put the " + colours[0] + " block on the " + spots[0] + ", the " +
        colours[1] + " block on the " + spots[1] + " and the " + colours[2] + " block on the " +
        spots[2] + m.suffix().str();
  }
  // "Along the bottom edge there are three blocks in a row. Move the second one from the left
  // ... and the rightmost one ...": the blocks standing on that row (column) of the grid, by
  // their order along it (from the left, from the top unless said). The count must be the
  // world's; else the sentence is left as it is (not understood).
  static const NamedPattern row_of_blocks(
      R"((^|[.;:] )(?:along|on|in|at) the (top|bottom|left|right) (?:side|row|column)(?: of the (?:{last}))?,? there (?:are|stand|sit|lie) (two|three) blocks(?: in a (?:row|line|column))?(?:[.;]|$) ?)");
  if (search(s, m, row_of_blocks(names), {"there "})) {
    const std::string side = m[2];
    const bool row = side == "top" || side == "bottom";
    const int fixed = side == "left" || side == "bottom" ? -1 : 1;
    std::vector<std::string> line;  // along the row from the left, along the column from the top
    for (int k = 0; k < 3; ++k) {
      const std::string spot = row ? spot_at(k - 1, fixed) : spot_at(fixed, 1 - k);
      std::string rest;
      const std::string top = top_at_spot(world, spot, rest);
      if (!top.empty()) line.push_back(top);
    }
    const std::size_t said = m[3] == "two" ? 2 : 3;
    if (line.size() == said) {
      std::string text = m.prefix().str() + m[1].str() + m.suffix().str();
      static const Regex ordinal(
          R"(\bthe (first|second|third|last|middle|left|right|top|bottom) (?:one|block)(?: of them)?(?: from the (left|right|top|bottom))?\b)");
      std::smatch o;
      std::size_t from = m.prefix().length() + m[1].length();
      for (int guard = 0; guard < 6; ++guard) {
        const std::string tail = text.substr(from);
        if (!std::regex_search(tail, o, ordinal)) break;
        const std::string word = o[1];
        const bool reversed = o[2].matched && (o[2] == "right" || o[2] == "bottom");
        int index = word == "first"                     ? 0
                    : word == "second"                  ? 1
                    : word == "third"                   ? 2
                    : word == "middle"                  ? (line.size() == 3 ? 1 : -1)
                    : word == "last"                    ? static_cast<int>(line.size()) - 1
                    : (word == "left" || word == "top") ? 0
                                                        : static_cast<int>(line.size()) - 1;
        const bool end_word =
            word == "left" || word == "right" || word == "top" || word == "bottom";
        if (end_word && (row != (word == "left" || word == "right"))) index = -1;
        if (reversed && !end_word && index >= 0) index = static_cast<int>(line.size()) - 1 - index;
        const std::size_t at = from + static_cast<std::size_t>(o.position(0));
        const std::string with = index >= 0 && index < static_cast<int>(line.size())
                                     ? "the " + line[static_cast<std::size_t>(index)]
                                     : ungrounded(o.str());
        text = text.substr(0, at) + with + text.substr(at + o.length(0));
        from = at + with.size();
      }
      s = text;
    }
  }
  // "on the kitchen counter, on its two bottom corners": the corners of the counter; "the
  // kitchen counter should get the blue block on its bottom side": put it on the counter's.
  static const std::string areas = R"(({areas}))";
  static const NamedPattern its_spot_after_area_of(
      "\\b(?:on|in|at|to|onto) the " + areas +
      ",? (on|in|at|onto) its ([^,.;]+?)(?=,|[.;]| and\\b| in either\\b| in any\\b|$)");
  const Regex& its_spot_after_area = its_spot_after_area_of(names);
  for (int guard = 0; guard < 4 && search(s, m, its_spot_after_area, {" its "}); ++guard)
    s = m.prefix().str() + m[2].str() + " the " + m[3].str() + " of the " + m[1].str() +
        m.suffix().str();
  static const NamedPattern area_as_subject_of(
      "(^|[.;:] |, )the " + areas +
      " (?:(?:should|must|needs to|has to|is to|will|ought to) "
      ")?(?:get|receive|hold|have|take|gets|receives|holds|takes|be given|end up with) ([^.;]*)");
  const Regex& area_as_subject = area_as_subject_of(names);
  for (int guard = 0; guard < 4 && search(s, m, area_as_subject,
                                          {" get", " receive", " hold", " have", " take", " given",
                                           " end up with"});
       ++guard) {
    std::string rest = m[3];
    static const Regex its_spot("\\bits (" + kSpotAlternatives + ")\\b");
    if (!std::regex_search(rest, its_spot)) break;  // left as it is: not understood
    rest = std::regex_replace(rest, its_spot, "the $1 of the " + m[2].str());
    s = m.prefix().str() + m[1].str() + "put " + rest + m.suffix().str();
  }
  // "bring all four blocks into the kitchen and put them on different corners of the counter":
  // the placement on an area of that room says where they go.
  static const NamedPattern into_room_and_put_of(
      R"(\b(?:bring|move|take|carry|transport|get|send) ([^.;,]+?) (?:to|into|in) the ({rooms}),? and (?:then )?(put|place|set|arrange|lay|stack|line) (?:them|it) ([^.;]*))");
  if (search(s, m, into_room_and_put_of(names), {" and "})) {
    const std::string rest = m[4];
    bool names_area = false;
    for (const auto& a : world.areas) {
      const auto space = a.name.rfind(' ');
      const std::string last = space == std::string::npos ? a.name : a.name.substr(space + 1);
      if (a.room == m[2].str() &&
          (rest.find(a.name) != std::string::npos || rest.find("the " + last) != std::string::npos))
        names_area = true;
    }
    if (names_area)
      s = m.prefix().str() + m[3].str() + " " + m[1].str() + " " + rest + m.suffix().str();
  }
  // "the corner you reach by going clockwise from X": the next corner clockwise from X.
  static const Rewrite reached_by_going{
      Regex(
          R"(\bthe (corner|side) (?:that )?(?:you|one|we|i) (?:reach|get to|come to|arrive at|hit|meet)(?: next| first)? (?:by |when |if you |after )?(?:going|moving|turning|stepping|walking|travelling|traveling|heading)(?: one (?:step|corner))? (clockwise|counterclockwise),? (?:starting at|starting from|from|after) )"),
      "the next $1 $2 from ",
      {" reach", " get to", " come to", " arrive", " hit", " meet"}};
  s = rewritten(s, reached_by_going);
  // "one step left of X" is the spot beside X, not a step from the latest place; "between the two
  // bottom corners" names them.
  static const Rewrite one_step_beside{
      Regex(
          R"(\b(?:to |on |at )?one (?:step|spot|place|position|square|cell) (?:to the )?(left|right) of\b)"),
      "to the $1 of",
      {"one "}};
  s = rewritten(s, one_step_beside);
  static const Rewrite two_corners_of_a_side{Regex(R"(\bbetween the two (top|bottom) corners\b)"),
                                             "between the $1 left corner and the $1 right corner",
                                             {"two "}};
  static const Rewrite two_corners_of_an_end{Regex(R"(\bbetween the two (left|right) corners\b)"),
                                             "between the top $1 corner and the bottom $1 corner",
                                             {"two "}};
  s = rewritten(rewritten(s, two_corners_of_a_side), two_corners_of_an_end);
  // "stack A on B where it stands": on B, wherever B is.
  static const Rewrite where_it_stands{
      Regex(
          R"(\b((?:on|onto) (?:top of )?the (?:red|blue|yellow|green) (?:block|bowl)),? (?:where|in the place where|right where|just where) (?:it|they) (?:stands?|is|are|sits?|lies|lie|rests?)(?: now| currently| already)?\b)"),
      "$1",
      {"where "}};
  s = rewritten(s, where_it_stands);
  // "the block (that is) in the green bowl": the block the bowl holds; not understood when it
  // holds none or several.
  static const Regex in_bowl(
      R"(\b(?:the|a|an|one) (?:block|one|object|thing|cube)(?: (?:that|which))?(?: (?:is|sits|lies|rests|is sitting|is lying|sitting|lying|resting))?(?: (?:now|currently|still))? (?:in|inside) the ((?:(?:red|blue|yellow|green) )?bowl)\b)");
  for (int guard = 0; guard < 4 && search(s, m, in_bowl, {" bowl"}); ++guard) {
    const std::string bowl = m[1] == "bowl" ? only_bowl(world) : m[1].str();
    std::vector<std::string> held;
    if (!bowl.empty()) held = world.on_top_of(bowl);
    s = m.prefix().str() + (held.size() == 1 ? "the " + held.front() : ungrounded(m.str())) +
        m.suffix().str();
  }
  // "take the four blocks and arrange them ...", "grab the red block and put it ...": the
  // objects the verb takes up are what the next verb acts on.
  static const Rewrite take_and{
      Regex(
          R"(\b(?:take|grab|get|fetch|lift|pick) (?:up )?((?:the|all the|all|both|both the) (?:(?:red|blue|yellow|green|four|three|two)(?:,| and|, and)? (?:the )?|(?:block|bowl),? (?:and )?the )*(?:blocks?|bowls?|cubes?)) (?:up )?and (?:then )?(put|place|set|arrange|stack|move|pile|line) (?:them|it)\b)"),
      "$2 $1",
      {" and "}};
  s = rewritten(s, take_and);
  // "the four blocks" where the world has four: all of them.
  static const Regex counted_blocks(R"(\bthe (two|three|four) blocks\b)");
  if (search(s, m, counted_blocks, {"two", "three", "four"})) {
    std::size_t blocks = 0;
    for (const auto& c : kColours) blocks += world.object(c + " block") != nullptr;
    const std::size_t said = m[1] == "two" ? 2 : m[1] == "three" ? 3 : 4;
    if (said == blocks) s = m.prefix().str() + "all the blocks" + m.suffix().str();
  }
  // "the other top corner", "the other corner of the left side": the corner of that side the
  // text has not named last (it must have named one of the two).
  static const Regex other_corner_of_side(
      R"(\bthe other (?:(top|bottom|left|right) corner|corner (?:on|of|along|at) the (top|bottom|left|right) (?:side|edge))\b)");
  for (int guard = 0; guard < 4 && search(s, m, other_corner_of_side, {"other "}); ++guard) {
    const std::string side = m[1].matched ? m[1].str() : m[2].str();
    const bool row = side == "top" || side == "bottom";
    const std::string first = row ? side + " left corner" : "top " + side + " corner";
    const std::string second = row ? side + " right corner" : "bottom " + side + " corner";
    const std::string before = m.prefix().str();
    const auto a = before.rfind(first), b = before.rfind(second);
    bool named_first = a != std::string::npos && (b == std::string::npos || a > b);
    bool named_second = b != std::string::npos && !named_first;
    if (!named_first && !named_second) {
      // Else the corner the object just named stands on: "move the red bowl to the other top
      // corner".
      const std::string here = spot_in_world(world, latest_object(before, world));
      named_first = here == first;
      named_second = here == second;
    }
    if (!named_first && !named_second) break;  // left as it is: not understood
    s = before + "the " + (named_first ? second : first) + m.suffix().str();
  }
  // "the other side (of the table)": the side opposite the latest side named, else opposite
  // the side the object just named stands on.
  static const NamedPattern other_side_of(R"(\bthe other side(?: of the (?:{last}))?\b(?! of\b))");
  const Regex& other_side = other_side_of(names);
  for (int guard = 0; guard < 4 && search(s, m, other_side, {"other side"}); ++guard) {
    const std::string before = m.prefix().str();
    static const Regex side_named(R"(\b(top|bottom|left|right) side\b)");
    std::string last;
    for (RegexIterator it(before.begin(), before.end(), side_named), e; it != e; ++it)
      last = it->str();
    if (last.empty()) last = spot_in_world(world, latest_object(before, world));
    const auto g = grid_of(last);
    if (!g || !is_kind("side", *g)) break;  // left as it is: not understood
    s = before + "the " + spot_at(-g->x, -g->y) + m.suffix().str();
  }
  s = resolve_grid_descriptions(s, world);
  s = resolve_shared_places(s, world);
  s = resolve_objects_by_area(s, world, names);
  s = resolve_stacks(s, world, names);
  s = unfronted_places(along_a_side(std::move(s)), names);
  // "fill the bowl with A and B" -> "put A and B in the bowl".
  static const Regex fill(
      R"(\bfill (the (?:(?:red|blue|yellow|green) )?bowl|it) (?:up )?with ([^.;]+?)(?=$|[.;]|, then |, and (?:put|stack|place|move|set)\b))");
  if (s.find("fill") != std::string::npos) s = std::regex_replace(s, fill, "put $2 in $1");
  // "top it (off) with the red block", "cap the tower with B", "crown it with B": B goes on it.
  static const Rewrite top_with{
      Regex("\\b(?:top|cap|crown|finish|complete)(?: off)? (it|them|the (?:" + kObjectAlternatives +
            "|stack|tower|pile)) (?:off )?with (the (?:" + kObjectAlternatives + "))\\b"),
      "put $2 on $1",
      {" with "}};
  s = rewritten(s, top_with);
  // "put A on S, and B on top": B goes on what the clause before put there. Also before a
  // coordinated clause: "then B on top, then C on top" is C on B (each elliptical "on top" is on
  // the block placed just before; was every level on A, silently), and "..., and B on top, and C
  // on T" is B on A and C on T (was B on T and C on B). A bare comma joins the same way ("put A
  // on S, B on top, then C on top": C on B, was C on A, silently). With its verb too ("..., then
  // put B on top, then C on B": B on A; was B dropped, silently, or not understood).
  static const Rewrite and_on_top{
      Regex("((?:,? (?:and|then|and then)|,) (?:(?:put|place|set|move) )?the (?:" +
            kObjectAlternatives + ")) on top(?= *(?:$|[.;,])| (?:and|then)\\b)"),
      "$1 on it",
      {" on top"}};
  if (!contains_any(s, {"stack", "tower", "pile", "heap", "column", " with "}))
    s = rewritten(s, and_on_top);
  // "the blue block should end up on the left side, with the green block stacked on it": the
  // green block goes on the blue one (also where the text says "stack").
  // Verbless and without its article too ("blue block in the top left corner with the green block
  // stacked on it, and ...": was the green block on the corner and the blue one on it).
  static const Rewrite with_stacked_on_it{
      Regex("\\b((?:(?:put|place|set|move|stand|leave) (?:the )?(?:" + kObjectAlternatives +
            "|red|blue|yellow|green)|(?:the )?(?:" + kObjectAlternatives +
            "|red|blue|yellow|green)(?: (?:should|must|needs to|has to|will|is to|ought to))?(?: (?:end "
            "up|ends up|be|is|go|goes|stand|stands|sit|sits|rest|rests|belong|belongs|be "
            "placed|be put|be set|is placed|is put|is set))?) (?:on|in|at|to) the [^,.;]+?),? with "
            "((?:the )?(?:red|blue|yellow|green)(?: block| one)?) "
            "(?:stacked|piled|placed|sitting|resting|standing|set|put|lying) on (?:top of "
            ")?(?:it|that)\\b"),
      "$1, and $2 on it",
      {" with "}};
  s = rewritten(s, with_stacked_on_it);
  // "... with the green and red blocks stacked on it": each on the one before, in the order said
  // (was the first of them on the place and the object on the last, silently).
  static const Rewrite with_two_stacked_on_it{
      Regex("\\b((?:(?:put|place|set|move|stand|leave) (?:the )?(?:" + kObjectAlternatives +
            "|red|blue|yellow|green)|(?:the )?(?:" + kObjectAlternatives +
            "|red|blue|yellow|green)) (?:on|in|at|to) the [^,.;]+?),? with (?:the )?"
            "(red|blue|yellow|green)(?: block| one)? and (?:then )?(?:the )?(red|blue|yellow|green)"
            "(?: block| one)?(?: blocks| ones)? (?:stacked|piled|placed|sitting|resting|standing|set|"
            "put) on (?:top of )?(?:it|that)\\b"),
      "$1, and the $2 block on it, and the $3 block on it",
      {" with "}};
  s = rewritten(s, with_two_stacked_on_it);
  // "put A on B so that the two of them form a tower on S", ", forming a tower on S": a stack of
  // A on B on S.
  static const Rewrite form_a_tower{
      Regex(
          R"(\b(?:put|stack|place|set|pile) (the (?:red|blue|yellow|green) block) on (?:top of )?(the (?:red|blue|yellow|green) block),? (?:(?:so that|so|such that) (?:the two of them|the two|they|both of them|both|these two|together they) (?:form|make|build|become|make up|create)|(?:forming|making|building|to form|to make|to build)) (?:a|one) (?:tower|stack|pile)( (?:on|in|at) the ))"),
      "stack $1 on $2$3",
      {"tower", "stack", "pile"}};
  s = rewritten(s, form_a_tower);
  // "stack A and then B on it in the middle": "it" is A, the stack's first level, when the place
  // of the stack ends the clause.
  static const Rewrite first_level_then_on_it{
      Regex(
          R"(\b(?:stack|pile|put|place|set|heap) (the (?:red|blue|yellow|green) block),? (?:and then|and|then|followed by) (the (?:red|blue|yellow|green) block) on it ((?:in|on|at) the [^,.;]+?)(?= *(?:$|[.;,])))"),
      "put $1 $3 and then $2 on it",
      {" on it "}};
  s = rewritten(s, first_level_then_on_it);
  // "put A and B on the kitchen counter with B on A": A goes to the area, B on A.
  static const NamedPattern pair_on_area_with_stack(
      R"(\b(put|place|set|move|bring|take) (the (?:red|blue|yellow|green) block) and (the (?:red|blue|yellow|green) block) (on|to|onto|in) the ({areas}),? with \3 (?:stacked |piled |placed |sitting )?on (?:top of )?\2)");
  s = rewritten(s, pair_on_area_with_stack(names), "$1 $2 $4 the $5, and put $3 on $2", {" with "});
  // "put A in the middle, with B on top (of it)": B goes on A (one object placed; a stack's
  // "with B on top" orders its levels instead).
  static const Rewrite with_on_top{
      Regex("\\b((?:put|place|set|move|stand|leave) the (?:" + kObjectAlternatives +
            ") (?:on|in|at) the [^,.;]+?),? with (the (?:red|blue|yellow|green) block) on "
            "(?:top(?: of it)?|it)(?= *(?:$|[.;,]))"),
      "$1, and $2 on it",
      {" with "}};
  if (!contains_any(s, {"stack", "tower", "pile", "heap", "column"})) s = rewritten(s, with_on_top);
  // "move A to S and then stack B on top": B goes on what the clause before put there.
  static const Rewrite stack_on_top{Regex("\\b(?:stack|pile|set|place|put) (the (?:" +
                                          kObjectAlternatives + ")) on top(?= *(?:$|[.;]))"),
                                    "put $1 on it",
                                    {" on top"}};
  s = rewritten(s, stack_on_top);
  static const Rewrite on_the_stack{
      Regex(R"(\bon (?:the )?(?:stack|tower|pile)\b)"), "on it", {"stack", "tower", "pile"}};
  if (contains_any(s, {"put ", "place "})) s = rewritten(s, on_the_stack);
  static const Regex not_corner(
      R"(\bthe (top|bottom) corner that is not the \1 (left|right) corner\b)");
  while (search(s, m, not_corner, {"that is not"})) {
    s = m.prefix().str() + "the " + m[1].str() + " " + (m[2] == "left" ? "right" : "left") +
        " corner" + m.suffix().str();
  }
  // "put A and B on S, one on top of the other": a stack of them on S.
  static const Rewrite one_on_the_other{
      Regex(
          R"(\b(?:put|place|set|move|stand|arrange) ((?:the (?:red|blue|yellow|green) block(?:,| and|, and) )+the (?:red|blue|yellow|green) block|the (?:red|blue|yellow|green)(?:(?:,| and|, and) (?:red|blue|yellow|green))+ blocks) ((?:on|in|at) the [^,.;]+?),? (?:with )?(?:one|each) (?:on top of|on|above|over) (?:the other|another)\b)"),
      "stack $1 $2",
      {"the other", "another"}};
  s = rewritten(s, one_on_the_other);
  // "put A and B on top of each other (on S)": a stack of them (on S); its order is said apart
  // ("red at the bottom") or is the order named.
  static const Rewrite on_each_other{
      Regex(
          R"(\b(?:put|place|set|move|stand|stack|pile|arrange) ((?:the (?:red|blue|yellow|green) block(?:,| and|, and) )+the (?:red|blue|yellow|green) block|the (?:red|blue|yellow|green)(?:(?:,| and|, and) (?:red|blue|yellow|green))+ blocks) (?:on|onto|upon) (?:top of )?(?:each other|one another)\b)"),
      "stack $1",
      {"each other", "one another"}};
  s = rewritten(s, on_each_other);
  s = resolve_level_lists(s, world, false);
  // "line up three blocks along the left edge, from top to bottom: red, then green, then blue":
  // the three spots along that side of the grid, in the order said.
  static const NamedPattern along_an_edge_of(
      R"(\b(?:arrange|put|place|set|lay|line)(?: up| out)? (?:the |all )?(?:three |3 )?(?:blocks|ones)(?: in a (?:row|line|column))? along the (left|right|top|bottom) side(?: of the (?:{last}))?,? (?:going |running )?from (?:the )?(top|bottom|left|right) to (?:the )?(top|bottom|left|right)(?::|,)? (?:the )?(red|blue|yellow|green)(?: block| one)?(?:,? (?:then|and then|and|followed by) (?:the )?|, )(red|blue|yellow|green)(?: block| one)?(?:,? (?:then|and then|and|followed by) (?:the )?|, )(red|blue|yellow|green)(?: block| one)?\b)");
  if (search(s, m, along_an_edge_of(names), {"along the "})) {
    const std::string side = m[1], from = m[2], to = m[3];
    const bool column = side == "left" || side == "right";
    const bool along = column
                           ? (from == "top" && to == "bottom") || (from == "bottom" && to == "top")
                           : (from == "left" && to == "right") || (from == "right" && to == "left");
    if (along) {
      const int fixed = side == "left" || side == "bottom" ? -1 : 1;
      const int start = from == "top" || from == "right" ? 1 : -1;
      std::string spelled;
      for (int k = 0; k < 3; ++k) {
        const int step = start - start * k;  // start, 0, -start
        const std::string spot = column ? spot_at(fixed, step) : spot_at(step, fixed);
        spelled += std::string(k == 0   ? ""
                               : k == 1 ? ", "
                                        : " and ") +
                   "the " + m[4 + k].str() + " block on the " + spot;
      }
      s = m.prefix().str() + "put " + spelled + m.suffix().str();
    }
  }
  // "put B under A": A goes on B.
  // Levels of a tower said as "red bottom, blue middle, yellow top", "the red one underneath".
  if (contains_any(s, {"stack", "tower", "pile", "heap", "column"})) {
    // "with green under yellow", "with blue on red": two levels said by their relation (not the
    // first pair of several: "with green on yellow and red on green", interpret_stack).
    static const Rewrite with_under{
        Regex(
            R"(\bwith (?:the )?(red|blue|yellow|green)(?: block| one)? (?:under|beneath|underneath|below) (?:the )?(red|blue|yellow|green)(?: block| one)?\b(?! block\b| one\b)(?!,? (?:and )?(?:the )?(?:red|blue|yellow|green)\b))"),
        "with $1 at the bottom and $2 at the top",
        {"under", "beneath", "below"}};
    static const Rewrite with_over{
        Regex(
            R"(\bwith (?:the )?(red|blue|yellow|green)(?: block| one)? (?:on top of|on|over|above) (?:the )?(red|blue|yellow|green)(?: block| one)?\b(?! block\b| one\b)(?!,? (?:and )?(?:the )?(?:red|blue|yellow|green)\b))"),
        "with $2 at the bottom and $1 at the top",
        {" on ", "over", "above"}};
    s = rewritten(rewritten(s, with_under), with_over);
    // "the blue block at the bottom, the green block in the middle and the red block on top":
    // the middle level of a list of levels, not the middle spot.
    static const Rewrite middle_of_levels{
        Regex(
            R"(\b(at the (?:bottom|base)|first|lowest)(,| and|, and) the ((?:red|blue|yellow|green)(?: block| one)?) (?:in the middle|in between|between them|second)\b(?! of\b))"),
        "$1$2 the $3",
        {"middle", "between", "second"}};
    s = rewritten(s, middle_of_levels);
    // "two towers: one on S with green at the bottom and yellow at the top, and one on T ...":
    // each "one" is a stack of its two levels.
    static const Rewrite one_tower{
        Regex(
            R"(\bone (on|in|at) the ([^,;:]+?),? with (red|blue|yellow|green)(?: block)? at the (?:bottom|base) and (red|blue|yellow|green)(?: block)? at the top\b)"),
        "stack the $4 block on the $3 block $1 the $2",
        {"one "}};
    s = rewritten(s, one_tower);
    static const Rewrite bottom_level{
        Regex(
            R"(\b(red|blue|yellow|green)(?: block| one)? (?:bottom|lowest|underneath|beneath|below|under|at the base|base)\b(?! (?:left|right|side|corner|of|the|it)\b))"),
        "$1 at the bottom"};
    static const Rewrite top_level{
        Regex(
            R"(\b(red|blue|yellow|green)(?: block| one)? (?:top|highest|above|over|on the top|at the very top)\b(?! (?:left|right|side|corner|of|the|it)\b))"),
        "$1 at the top"};
    static const Rewrite middle_level{
        Regex(R"(\b(red|blue|yellow|green)(?: one)? middle\b(?! of\b))"), "$1"};
    s = rewritten(rewritten(rewritten(s, bottom_level), top_level), middle_level);
  }
  // "put B under A", "B directly beneath A" (also without the article): A goes on B; "B below
  // A": the spot below A's.
  static const Rewrite under_object{
      Regex(
          R"(\b(?:the )?((?:red|blue|yellow|green) (?:block|bowl)) (?:(?:directly|right|just|immediately) )?(?:under|beneath|underneath) the ((?:red|blue|yellow|green) block)\b)"),
      "the $2 on the $1",
      {"under", "beneath"}};
  s = rewritten(s, under_object);
  static const Rewrite below_object{
      Regex(
          R"(\bthe ((?:red|blue|yellow|green) (?:block|bowl)) below the ((?:red|blue|yellow|green) (?:block|bowl))\b)"),
      "the $1 on the spot below the $2",
      {"below"}};
  s = rewritten(s, below_object);
  // "A behind B", "A just left of B": the spot in that direction from B.
  static const Rewrite behind_object{
      Regex(
          R"(\bthe ((?:red|blue|yellow|green) (?:block|bowl)) (?:directly |just |right |immediately )?behind the ((?:red|blue|yellow|green) (?:block|bowl))\b)"),
      "the $1 on the spot behind the $2",
      {"behind"}};
  s = rewritten(s, behind_object);
  static const Rewrite just_beside_object{
      Regex(
          R"(\bthe ((?:red|blue|yellow|green) (?:block|bowl)) (?:directly |just |right |immediately )?(left|right) of the ((?:red|blue|yellow|green) (?:block|bowl))\b)"),
      "the $1 to the $2 of the $3",
      {"left of", "right of"}};
  s = rewritten(s, just_beside_object);
  static const Rewrite beside_named_object{
      Regex(
          R"(\bthe ((?:red|blue|yellow|green) (?:block|bowl)) to the (left|right) of the ((?:red|blue|yellow|green) (?:block|bowl))\b)"),
      "the $1 on the spot $2 of the $3",
      {"left of", "right of"}};
  s = rewritten(s, beside_named_object);
  // "whichever corner is ...": the corner that is.
  static const Rewrite whichever{
      Regex(R"(\b(?:whichever|whatever|which) (corner|side|spot) (?:is|lies)\b)"),
      "the $1 that is",
      {"whichever", "whatever", "which"}};
  s = rewritten(s, whichever);
  // "move the red block so that it sits on S": the place is the red block's.
  static const Rewrite so_that{
      Regex(
          R"(\b(?:so that|so) (?:it|they|each one|each|every one|each of them|all of them) (?:sits?|is|are|ends? up|stands?|lies|lie|rests?|goes|go)\b)"),
      "",
      {"so"}};
  s = rewritten(s, so_that);
  // "in the spot left of the blue block": the spot beside it.
  static const Rewrite spot_beside_object{
      Regex(
          R"(\b(?:on|in|at|to|onto) the (?:spot|place|position|square) (?:to the |just |directly |immediately )?(left|right) of the ((?:red|blue|yellow|green) (?:block|bowl)|bowl)\b)"),
      "to the $1 of the $2",
      {"left of", "right of"}};
  s = rewritten(s, spot_beside_object);
  // "to the left of the blue block": the spot beside where the block is (or goes); "the bowl"
  // of a world with one bowl also by the place the text gives it.
  static const Rewrite beside_object{
      Regex(
          R"(\b(?:(?:to|on|at) the |(?:just|directly|immediately) (?:to the )?)(left|right) (?:hand side )?of the ((?:red|blue|yellow|green) (?:block|bowl)|bowl)\b)"),
      "on the spot to the $1 of the $2",
      {"left of", "right of", "hand side of"}};
  s = rewritten(s, beside_object);
  // "to the right of it", "to the left of the middle": the spot beside that place.
  static const Regex beside_place(
      "\\b(?:(?:directly|just|immediately|right) )?(?:to|on|at) the (left|right) (?:hand side )?of "
      "(?:it|them|that|(the (?:" +
      kSpotAlternatives + ")))\\b");
  // Each phrase once, from where the one before ended ("on the spot to the left of it" holds "to
  // the left of it" again: searched from the start, the first was rewritten four times and a
  // second, "and B to the right of it", never).
  std::size_t beside_from = 0;
  std::string beside_it_side;
  for (int guard = 0; guard < 4; ++guard) {
    const std::string beside_rest = s.substr(beside_from);
    if (!search(beside_rest, m, beside_place, {"left of", "right of", "hand side of"})) break;
    const std::string beside_before = s.substr(0, beside_from) + m.prefix().str();
    // "two spots to the left of X" is not the spot beside X: left as it is (not understood).
    static const Regex counted(R"((?:two|three|2|3) (?:spots|places|positions|squares|steps) $)");
    if (std::regex_search(beside_before, counted)) break;
    // "A to the right of the bowl and B to the left of it": "it" may be the bowl or A; with no
    // spot named since the place beside an object, left as it is (not understood).
    if (!m[2].matched) {
      static const Regex beside_an_object(
          "\\bon the spot to the (?:left|right) of the (?:" + kObjectAlternatives + ")\\b");
      static const Regex spot_named("\\b(?:" + kSpotAlternatives + ")\\b");
      const std::string& before = beside_before;
      std::size_t after = std::string::npos;
      for (RegexIterator it(before.begin(), before.end(), beside_an_object), e; it != e; ++it)
        after = static_cast<std::size_t>(it->position(0) + it->length(0));
      if (after != std::string::npos && !std::regex_search(before.substr(after), spot_named)) break;
    }
    // "A to the left of it and B to the right of it": both beside the same place, and "it" is
    // the latest place named, A's: B two spots over from A's, the other way (the same way
    // again, or more than one step, is not understood).
    static const Regex next_item(
        R"(^(?:,|,? and)(?: then)? (?:(?:put|place|set|move|stand) )?(?:the )?(?:red|blue|yellow|green)(?: block| one)?(?: (?:directly|just|immediately|right|exactly))? $)");
    std::string with =
        "on the spot to the " + m[1].str() + " of " + (m[2].matched ? m[2].str() : "it");
    if (!m[2].matched && !beside_it_side.empty() && beside_from <= beside_before.size() &&
        std::regex_search(beside_before.substr(beside_from), next_item)) {
      with = beside_it_side == m[1].str() ? ungrounded(m.str())
                                          : "on the spot to the " + m[1].str() +
                                                " of the spot to the " + m[1].str() + " of it";
      beside_it_side.clear();
    } else {
      beside_it_side = m[2].matched ? "" : m[1].str();
    }
    s = beside_before + with + m.suffix().str();
    beside_from = beside_before.size() + with.size();
  }
  s = resolve_between(s, world);
  // "do not move the red block", "leave the blue block alone": nothing to do for it.
  static const Rewrite untouched{
      Regex(
          R"((?:,? (?:and |but )?)?\b(?:do not|don't|dont|never|please do not|without) (?:move|moving|touch|touching|disturb|disturbing|shift|shifting|pick up|picking up) the (?:red|blue|yellow|green) (?:block|bowl)(?: at all)?\b)"),
      "",
      {"not ", "don't", "dont", "never", "without"}};
  s = rewritten(s, untouched);
  // ", which should be in the middle": a placement of the object just named.
  static const Regex which_goes(
      R"(,? (?:which|that) (?:should |must |has to |needs to |is to |will |shall |ought to )?(?:be placed |be put |be set |be |go |goes |stand |sit |end up |ends up |stay |stays |remain |remains |lie )(on|in|at) )");
  static const Regex named_object(R"(\b(?:red|blue|yellow|green) (?:block|bowl)\b)");
  for (int guard = 0; guard < 8 && search(s, m, which_goes, {"which ", "that "}); ++guard) {
    const std::string before = m.prefix().str();
    std::string last;
    for (RegexIterator it(before.begin(), before.end(), named_object), e; it != e; ++it)
      last = it->str();
    if (last.empty()) break;
    s = before + ", and put the " + last + " " + m[1].str() + " " + m.suffix().str();
  }
  // "switch the red and blue blocks": two objects named in one phrase.
  static const Rewrite pair_of{
      Regex(
          R"(\b(swap|exchange|switch|trade|interchange)(?: the (?:positions|places|spots|locations) of)? the (red|blue|yellow|green) and (?:the )?(red|blue|yellow|green) (block|bowl)s\b)"),
      "$1 the $2 $4 and the $3 $4",
      {"swap", "exchange", "switch", "trade", "interchange"}};
  s = rewritten(s, pair_of);
  // "the corner occupied by the green block", "the green block's spot": where it is.
  static const Rewrite occupied_by{
      Regex(
          R"(\bthe (?:corner|side|spot|place|position|square)(?: that is| which is| that was| which was)?(?: currently| now| previously| before| first)? (?:occupied|taken|held|filled) by the ((?:red|blue|yellow|green) (?:block|bowl))\b)"),
      "the spot where the $1 is",
      {"occupied", "taken", "held", "filled"}};
  s = rewritten(s, occupied_by);
  static const Rewrite possessive_spot{
      Regex(
          R"(\bthe ((?:red|blue|yellow|green) (?:block|bowl))'s (?:current )?(?:corner|side|spot|place|position|square|location)\b)"),
      "the spot where the $1 is",
      {"'s "}};
  s = rewritten(s, possessive_spot);
  // "move A to S and put B where that block (it) was": where the object named before B was (a
  // place said by an object's earlier place, which where_now reads; was not understood), when
  // exactly one other object is named before B.
  static const Regex where_that_was(
      R"(\b(?:where|in the (?:spot|place|position) where) (?:that block|that one|that cube|it|this block|the first block|the first one) (?:was|stood|used to be|used to stand|sat|started|started out|began|was before|was at first|originally was|had been)\b)");
  for (int guard = 0; guard < 2 && search(s, m, where_that_was, {"where"}); ++guard) {
    const std::string before = m.prefix().str();
    std::vector<std::string> named;
    for (RegexIterator it(before.begin(), before.end(), named_object), e; it != e; ++it)
      named.push_back(it->str());
    // The one other object named before B; with two or more ("move A onto C and put B where
    // that block was") which one is meant is not said (was the last named, silently, even where
    // that one had not moved).
    std::string referent;
    for (const auto& name : named) {
      if (name == named.back() || name == referent) continue;
      if (!referent.empty()) {
        referent.clear();
        break;
      }
      referent = name;
    }
    const std::string said = m.str();
    const std::string verb = said.substr(said.rfind(' ') + 1);
    s = before + (referent.empty() ? ungrounded(said) : "where the " + referent + " " + verb) +
        m.suffix().str();
    if (referent.empty()) break;
  }
  // The article may be missing (a non-native writer): "where blue block is now".
  static const Regex where_now(
      R"(\b(?:(?:to |on |at |in )?the (?:one|corner|side|spot|place|position|square) )?(?:where|in which|on which|at which) (?:the |(?=(?:red|blue|yellow|green) (?:block|bowl)\b))((?:red|blue|yellow|green) (?:block|bowl)|bowl) (?:is|sits|stands|lies|used to be|used to stand|stood|was standing|was sitting|originally was|originally stood|was|currently is|currently sits|currently stands|is now|is right now|is at the moment|is standing|is sitting|started out|started off|started|starts|began|first stood|first was)(?: now| currently| right now| at the moment| at present| before| originally| at first| at the start| out| off)?\b)");
  while (search(s, m, where_now, {"where", "which"})) {
    // "where the bowl used to be": the world's one bowl.
    std::string named = m[1];
    if (named == "bowl") {
      for (const auto& o : world.objects)
        if (o.name.ends_with(" bowl")) named = named == "bowl" ? o.name : "";
    }
    std::string place = spot_phrase(world, named);
    if (place.empty()) place = "its place";
    s = m.prefix().str() + place + m.suffix().str();
  }
  s = resolve_object_references(s, world);
  // "the block that is there (now)": "there" is its spot only once the pronouns are read.
  const bool there = s.find(" there") != std::string::npos;
  s = resolve_spot_pronouns(s, world, true);
  if (there) s = resolve_objects_on_spots(s, world);
  s = resolve_choices(s, world, names);
  s = resolve_moves(s, world);
  s = resolve_relative_places(s, world, names);
  s = resolve_spot_pronouns(s, world, false);
  if (there) s = resolve_objects_on_spots(s, world);
  s = resolve_related_objects(s, world, false);
  // A fronted place the relative places above have just named ("in the corner across from X,
  // place A on B").
  s = unfronted_places(along_a_side(std::move(s)), names);
  static const Regex swap(
      R"(\b(?:swap|exchange|switch|trade|interchange)(?: the (?:positions|places|spots|locations) of)? the ((?:red|blue|yellow|green) (?:block|bowl)) (?:and|with) the ((?:red|blue|yellow|green) (?:block|bowl))(?:'s)?(?: (?:positions|places|spots|locations))?\b)");
  while (search(s, m, swap, {"swap", "exchange", "switch", "trade", "interchange"})) {
    const TextObject* a = world.object(m[1]);
    const TextObject* b = world.object(m[2]);
    if (!a || !b || a->location.kind != TextLocation::Kind::spot ||
        b->location.kind != TextLocation::Kind::spot)
      break;
    s = m.prefix().str() + "put the " + m[1].str() + " on " + spot_phrase(world, b->name) +
        " and the " + m[2].str() + " on " + spot_phrase(world, a->name) + m.suffix().str();
  }
  // "whichever of them ends up in the middle" (after a swap or placements): the object the text
  // puts there.
  static const Regex whichever_of(
      "\\bwhichever (?:one )?of (?:them|the two|these|those|the pair)(?: two)? (?:ends up|end "
      "up|is|will be|lands|sits|stands|goes|is now) (?:on|in|at) the (" +
      kSpotAlternatives + ")\\b");
  for (int guard = 0; guard < 4 && search(s, m, whichever_of, {"whichever"}); ++guard) {
    static const Regex placed(
        "\\bthe ((?:red|blue|yellow|green) (?:block|bowl)) (?:on|in|at|to) the (" +
        kSpotAlternatives + ")\\b");
    const std::string before = m.prefix().str();
    std::string named;
    for (RegexIterator it(before.begin(), before.end(), placed), e; it != e; ++it) {
      if ((*it)[2] == m[1].str()) named = (*it)[1];
    }
    s = before + (named.empty() ? ungrounded(m.str()) : "the " + named) + m.suffix().str();
  }
  static const Regex every_not(
      R"(\b(?:every|each|all the|all|the|all of the) (?:two |three )?blocks? (?:that|which) (?:is not|are not|isn't|aren't) (?:coloured )?((?:red|blue|yellow|green)(?:(?:,| or|, or| and|, and| nor) (?:red|blue|yellow|green))*)\b)");
  static const Regex colour_word(R"(red|blue|yellow|green)");
  for (int guard = 0; guard < 4 && search(s, m, every_not, {"not", "n't"}); ++guard) {
    std::vector<std::string> excluded;
    const std::string listed = m[1];
    for (RegexIterator it(listed.begin(), listed.end(), colour_word), e; it != e; ++it)
      excluded.push_back(it->str());
    // "the block that is not red" names one block: with several left it is not grounded.
    const std::string said = m.str();
    const bool one = said.starts_with("the block ");
    std::size_t left = 0;
    for (const auto& c : kColours) {
      if (world.object(c + " block") &&
          std::find(excluded.begin(), excluded.end(), c) == excluded.end())
        ++left;
    }
    s = m.prefix().str() + (one && left != 1 ? ungrounded(said) : blocks_except(world, excluded)) +
        m.suffix().str();
  }
  // An exception said after the clause's place, behind a comma ("stack the blocks on S, apart
  // from the yellow one", "move the other blocks to the kitchen, except the red one"): the blocks
  // that quantifier names without it (the excepted block was read as one of them, silently). "the
  // other blocks" are those not named before either. Not "but" alone (", but the red one goes on
  // T" is a clause of its own, below).
  static const Regex late_exception(
      R"(\b((?:all|each|every|both)(?: of)?(?: the)?(?: four)?( other| remaining)? blocks?|the( other| remaining)? blocks)\b([^,.;]*?),? (?:except|apart from|save|other than|besides|excluding|not including|aside from|but not) (?:for )?(?:the )?((?:red|blue|yellow|green)(?:(?:,| and|, and) (?:the )?(?:red|blue|yellow|green))*)(?: (?:block|blocks|one|ones))?\b(,? (?:which|that|who) )?(?=$|[.;,]))");
  while (search(s, m, late_exception,
                {"except", "apart", "save", "other than", "besides", "excluding", "not including",
                 "aside", "but not"})) {
    std::vector<std::string> excluded;
    const std::string listed = m[5];
    for (RegexIterator it(listed.begin(), listed.end(), colour_word), e; it != e; ++it)
      excluded.push_back(it->str());
    if (m[2].matched || m[3].matched) {
      static const Regex named_before(
          R"(\b((?:(?:red|blue|yellow|green)(?:, and |, | and | ))*(?:red|blue|yellow|green)) (?:blocks?|ones?)\b)");
      const std::string before = m.prefix().str();
      for (RegexIterator it(before.begin(), before.end(), named_before), e; it != e; ++it) {
        const std::string list = (*it)[1];
        for (RegexIterator c(list.begin(), list.end(), colour_word), ce; c != ce; ++c)
          excluded.push_back(c->str());
      }
    }
    std::vector<std::string> excepted;
    for (RegexIterator it(listed.begin(), listed.end(), colour_word), e; it != e; ++it)
      excepted.push_back(it->str());
    const std::string rest = m[6].matched ? ", and " + spelled_blocks(excepted) + " " : "";
    s = m.prefix().str() + blocks_except(world, excluded) + m[4].str() + rest + m.suffix().str();
  }
  // "the block (waiting) on the handover of the living room table": the one object standing on
  // that area's handover spot in the world (was not understood); none or several: not grounded.
  if (contains_any(s, {" handover of the "})) {
    static const Regex on_handover(
        R"(\bthe (?:block|one|object|thing|cube) (?:on|at|in) the handover(?: spot| point)? of the ([a-z]+(?: [a-z]+)*))");
    std::size_t from = 0;
    for (int guard = 0; guard < 4 && std::regex_search(s.cbegin() + static_cast<long>(from),
                                                       s.cend(), m, on_handover);
         ++guard) {
      const std::string said = m[1];
      const TextArea* area = nullptr;
      std::size_t named_end = 0;
      for (const auto& a : world.areas) {
        if ((said == a.name || said.starts_with(a.name + " ")) && a.name.size() > named_end) {
          area = &a;
          named_end = a.name.size();
        }
      }
      if (!area) break;
      std::vector<std::string> there;
      for (const auto& o : world.objects) {
        if (o.location.kind == TextLocation::Kind::spot && o.location.area == area->name &&
            o.location.name == "handover")
          there.push_back(o.name);
      }
      const auto start = from + static_cast<std::size_t>(m.position(0));
      const std::size_t length = static_cast<std::size_t>(m.length(0)) - (said.size() - named_end);
      const std::string phrase = s.substr(start, length);
      const std::string with = there.size() == 1 ? "the " + there[0] : ungrounded(phrase);
      s = s.substr(0, start) + with + s.substr(start + length);
      from = start + with.size();
    }
  }
  // A sentence of levels alone after the sentence that builds the stack ("... in one tower on S.
  // The blue one is at the base and the green one is on top; between them, the yellow block sits
  // on the red one."): that stack's levels, said after it (was not understood). "between them, A
  // sits on B" is B between the two and A right on it.
  static const std::string level_item =
      "the (?:red|blue|yellow|green) block (?:is|sits|stands|rests|goes|should be|will be|must be) "
      "(?:at the (?:very )?(?:base|bottom|top)|on (?:the )?top|on the bottom|lowest|highest|in "
      "between|in the middle|(?:right |directly )?(?:above|on|under|below|beneath) (?:the "
      "(?:red|blue|yellow|green) block|it|that))(?! (?:side|left|right|corner|of)\\b)";
  static const Regex levels_after(
      "(\\b(?:tower|stack|pile|heap)\\b[^.;]*?)\\. (" + level_item + "(?:(?:,? and |, |; )" +
      level_item +
      ")*)(?:(?:; |,? and |, )between (?:them|the (?:red|blue|yellow|green) block and "
      "the (?:red|blue|yellow|green) block),? (the (?:red|blue|yellow|green) block) (?:sits|is|"
      "stands|rests|goes) on (?:top of )?(the (?:red|blue|yellow|green) block))?(?=$|\\.)");
  if (search(s, m, levels_after, {" block is ", " block sits ", " block stands "})) {
    std::string items = std::regex_replace(m[2].str(), Regex("; "), ", ");
    if (m[3].matched)
      items += ", " + m[4].str() + " is in between and " + m[3].str() + " is on " + m[4].str();
    s = m.prefix().str() + m[1].str() + ", " + items + m.suffix().str();
  }
  // "put A on S with B under it": B on S and A on B (was not understood).
  static const Regex with_under_it(
      "\\b(put|place|set|move|stack|stand|bring) (the (?:red|blue|yellow|green) block) "
      "((?:on|onto|in|"
      "at|to) the (?:" +
      kSpotAlternatives +
      ")(?: of the [a-z ]+?)?),? with (the (?:red|blue|yellow|green) block) (?:right |directly "
      "|just )?(?:under|beneath|underneath|below) it\\b(?=$|[.;,]| and\\b| then\\b)");
  for (int guard = 0; guard < 2 && search(s, m, with_under_it, {" it"}); ++guard)
    s = m.prefix().str() + m[1].str() + " " + m[4].str() + " " + m[3].str() + " and " + m[2].str() +
        " on it" + m.suffix().str();
  // "stack all the blocks on S, but put the red one on top": a level of the stack (was the red
  // block kept at the bottom, silently), said as one ("with the red block on top").
  static const Regex but_level(
      R"(\b((?:stack|pile|heap|tower|build)[^.;]*?),? but (?:(?:put|place|set|have|keep) )?(the (?:red|blue|yellow|green) block) (?:(?:goes|should go|is|should be|sits|ends up|should end up|must be|must go) )?(on top|on it|at the top|on the top|at the very top|at the bottom|at the very bottom|at the base|on the bottom|lowest|highest)\b(?! (?:side|left|right|corner|of)\b))");
  // ("on top" is "on it" here, the stack's top.)
  for (int guard = 0; guard < 2 && search(s, m, but_level, {"but "}); ++guard)
    s = m.prefix().str() + m[1].str() + ", with " + m[2].str() + " " +
        (m[3] == "on it" ? std::string("on top") : m[3].str()) + m.suffix().str();
  // "stack the blocks on S, but put the red one on T", "move all the blocks to the kitchen, but
  // the green block goes on S": the block the clause after "but" places is an exception to the
  // quantifier before it (was one of its blocks, and the others stacked on it, silently).
  static const Regex but_places(
      R"(\b((?:all|each|every|both)(?: of)?(?: the)?(?: four)? blocks?|the blocks)\b([^,.;]*?),? but (?:(?:then |please )?(?:put|place|set|move|bring|take|carry|leave|keep|stack|lay|stand) )?the (red|blue|yellow|green) block\b(?=(?: (?:goes|should go|must go|will go|is to go|can go|belongs|ends up|should end up|stays|should stay|can stay|remains))? (?:(?:on|onto|in|into|to|at) the (?!(?:red|blue|yellow|green) (?:block|one)|top(?! (?:side|left|right))|bottom(?! (?:side|left|right))|base)|where it is|alone|in place|aside|out of)))");
  for (int guard = 0; guard < 2 && search(s, m, but_places, {"but "}); ++guard) {
    const std::string clause = m[2];
    // Only after a clause that says where the blocks go.
    static const Regex place_said(R"(\b(?:on|onto|in|into|to|at) (?:the|it)\b)");
    if (!has(clause, place_said)) break;
    const std::string tail =
        m.str().substr(static_cast<std::size_t>(m.position(2) - m.position(0)) + clause.size());
    const auto comma = tail.find("but ");
    s = m.prefix().str() + blocks_except(world, {m[3]}) + clause + ", and " +
        tail.substr(comma + 4) + m.suffix().str();
  }
  // Exceptions: "all the blocks except the blue one", "every block but the red block", also with
  // words between ("bring all the blocks to the kitchen except the green one, which ...").
  static const Regex except(
      R"(\b(?:all|each|every|both)(?: of)?(?: the)?(?: (four|three|two)| other)? blocks?((?: [^,.;]*?)?) (?:except|but|apart from|save|other than|besides|excluding|not including|aside from) (?:for )?(?:the )?((?:red|blue|yellow|green)(?:(?:,| and|, and) (?:the )?(?:red|blue|yellow|green))*)(?: (?:block|blocks|one|ones))?\b(,? (?:which|that|who) )?)");
  while (search(s, m, except,
                {"except", "but", "apart", "save", "other than", "besides", "excluding",
                 "not including", "aside"})) {
    std::vector<std::string> excluded;
    const std::string listed = m[3];
    for (RegexIterator it(listed.begin(), listed.end(), colour_word), e; it != e; ++it)
      excluded.push_back(it->str());
    // A count said with the blocks ("all three blocks other than the blue one") counts those left
    // ("both ... except" two); a count the world does not give is not understood.
    std::size_t left = 0;
    for (const auto& c : kColours) {
      if (world.object(c + " block") &&
          std::find(excluded.begin(), excluded.end(), c) == excluded.end())
        ++left;
    }
    const std::string count = m[1];
    const std::size_t said = count == "four" ? 4 : count == "three" ? 3 : count == "two" ? 2 : 0;
    if (said != 0 && said != left && !(count == "four" && left + excluded.size() == 4)) {
      s = m.prefix().str() + ungrounded(m.str()) + m.suffix().str();
      break;
    }
    std::string rest = m[4].matched ? ", and " + spelled_blocks(excluded) + " " : "";
    s = m.prefix().str() + blocks_except(world, excluded) + m[2].str() + rest + m.suffix().str();
  }
  static const Regex other_than(
      R"(\bthe (?:three |two )?blocks other than the (red|blue|yellow|green) (?:one|block)\b)");
  while (search(s, m, other_than, {"other than"}))
    s = m.prefix().str() + blocks_except(world, {m[1]}) + m.suffix().str();
  // "the other blocks", "the remaining blocks", "the rest of the blocks": those not named before.
  // A count said with them ("the other three blocks", "the two remaining blocks") must be the
  // number left, else the phrase is not understood.
  static const Regex others(
      R"(\b(?:the |all the |all )?(two |three )?(?:other|remaining|rest of the|leftover) blocks\b|\b(?:the |all the |all )?(?:other|remaining|leftover) (two|three) (?:blocks|ones)\b|\b(?:each|every) (?:other|remaining) block\b|\bthe rest(?: of them)?\b|\bthe others\b|\bthe (?:other|remaining|leftover) ones\b)");
  // Blocks named before, also in lists: "the red and blue blocks".
  static const Regex named_blocks(
      R"(\b((?:(?:red|blue|yellow|green)(?:, and |, | and | ))*(?:red|blue|yellow|green)) blocks?\b)");
  while (search(s, m, others, {"other", "remaining", "rest", "leftover"})) {
    std::vector<std::string> named;
    const std::string before = m.prefix().str();
    for (RegexIterator it(before.begin(), before.end(), named_blocks), e; it != e; ++it) {
      const std::string list = (*it)[1];
      for (RegexIterator c(list.begin(), list.end(), colour_word), ce; c != ce; ++c)
        named.push_back(c->str());
    }
    const std::string count = m[1].matched ? trimmed(m[1].str()) : m[2].str();
    std::size_t left = 0;
    for (const auto& c : kColours)
      left += world.object(c + " block") != nullptr &&
              std::find(named.begin(), named.end(), c) == named.end();
    const std::size_t wanted = count == "two" ? 2u : 3u;
    if (!count.empty() && left != wanted) {
      // A count that the blocks named by bare colours match ("yellow on blue ...; the other two
      // blocks", "bring the red and the blue ones ...; leave the other two"): those are the
      // ones named (a colour said of a bowl is not).
      static const Regex bare_colour(
          R"(\b(red|blue|yellow|green)\b(?! bowls?\b|, (?:red|blue|yellow|green) bowls?\b))");
      std::vector<std::string> said = named;
      for (RegexIterator it(before.begin(), before.end(), bare_colour), e; it != e; ++it)
        said.push_back((*it)[1].str());
      std::size_t unsaid = 0;
      for (const auto& c : kColours)
        unsaid += world.object(c + " block") != nullptr &&
                  std::find(said.begin(), said.end(), c) == said.end();
      if (unsaid != wanted) {
        s = m.prefix().str() + ungrounded(m.str()) + m.suffix().str();
        break;
      }
      named = said;
    }
    // "the other two blocks (red, green)": the colours said again in brackets are the same
    // blocks (were read as two more).
    std::string after = m.suffix().str();
    static const Regex restated(
        R"(^ *\( *((?:red|blue|yellow|green)(?:(?: *,| and|, and) (?:red|blue|yellow|green))*) *\))");
    if (std::smatch r; std::regex_search(after, r, restated)) {
      std::vector<std::string> colours;
      const std::string list = r[1];
      for (RegexIterator c(list.begin(), list.end(), colour_word), ce; c != ce; ++c)
        colours.push_back(c->str());
      std::vector<std::string> others;
      for (const auto& c : kColours) {
        if (world.object(c + " block") && std::find(named.begin(), named.end(), c) == named.end())
          others.push_back(c);
      }
      std::sort(colours.begin(), colours.end());
      std::sort(others.begin(), others.end());
      if (colours != others) {  // other blocks than those left: not understood
        s = m.prefix().str() + ungrounded(m.str()) + m.suffix().str();
        break;
      }
      after = r.suffix().str();
    }
    s = m.prefix().str() + blocks_except(world, named) + after;
  }
  // "each of the red block, the blue block and ..." (after "each of the others"): the list.
  static const Rewrite each_of_list{
      Regex(
          R"(\b(?:each|every one|all|both) of (the (?:red|blue|yellow|green) block(?:(?:,| and|, and) the (?:red|blue|yellow|green) block)+)\b)"),
      "$1",
      {" of the "}};
  s = rewritten(s, each_of_list);
  // "the blue block and the green block go on the top side and the bottom side, blue on the top
  // side": the block said with one of the two spots takes it, the other block the other spot.
  static const std::string spot =
      R"(the (?:(?:top|bottom|left|right) side|(?:top|bottom) (?:left|right) corner|middle))";
  static const Regex two_on_two(
      R"(\b(?:(put|place|set|move|stand) )?the (red|blue|yellow|green) block and the (red|blue|yellow|green) block (?:(?:should |must |will |can )?(?:go|goes|be|are|belong)(?: on| in| at| to)?|on|in|at|to|onto) ()" +
      spot + ") and (" + spot +
      R"(),? (?:with )?(?:the )?(red|blue|yellow|green)(?: block| one)? (?:on|in|at|goes on|goes to|going on|takes|gets) ()" +
      spot + R"()(?= *(?:$|[.;])))");
  while (search(s, m, two_on_two, {" and the "})) {
    const std::string first = m[2], second = m[3], said = m[6];
    const std::string a = m[4], b = m[5], at = m[7];
    if ((said != first && said != second) || (at != a && at != b) || a == b) {
      s = m.prefix().str() + ungrounded(m.str()) + m.suffix().str();
      break;
    }
    const std::string other = said == first ? second : first;
    const std::string other_spot = at == a ? b : a;
    s = m.prefix().str() + "put the " + said + " block on " + at + " and the " + other +
        " block on " + other_spot + m.suffix().str();
  }
  // "both blocks", "both of the blocks": "the blocks", which must be exactly two: the world's
  // blocks where it has two (in a world of four they were all four, silently, whatever the
  // writer counted); else not understood, in the writer's words. ("both blocks on the table" in
  // a world of several areas is the blocks there, two of them: resolve_objects_by_area.)
  // (One already marked, by resolve_objects_by_area, is left as it is.)
  static const Regex both_blocks(R"((\x01?)\bboth (?:the |of the |of )*(?:two )?blocks\b)");
  if (contains_any(s, {"both"})) {
    std::size_t blocks = 0;
    for (const auto& c : kColours) blocks += world.object(c + " block") ? 1 : 0;
    const std::string all = blocks_except(world, {});
    s = replaced_each(s, both_blocks, [&](const std::smatch& b) {
      if (b[1].length() > 0) return b.str();
      return blocks == 2 ? all : ungrounded(b.str());
    });
  }
  static const Regex all_blocks(
      R"(\b(?:all|each|every one) (?:the |four |of the |of )*blocks\b|\b(?:every|each) (?:single )?block\b(?! (?:of|that|which)\b)|\bevery(?:thing| object| one of them)\b|\bthe blocks\b(?= (?:in|on) (?:the|it)\b))");
  if (contains_any(s, {"all", "each", "every", "the blocks"}))
    s = std::regex_replace(s, all_blocks, blocks_except(world, {}));
  // Levels of a stack whose blocks a quantifier named, now that they are the world's blocks.
  s = resolve_level_lists(s, world, true);
  // "leave the red block where it is": nothing to do for it.
  // ", and leave the other two blocks where they are": nothing to do for them.
  static const Rewrite leave_others{
      Regex(
          R"(,? ?(?:and )?(?:leave|keep) (?:the other (?:two |three )?(?:blocks|ones|bowls)|the others|the rest|the remaining (?:two |three )?(?:blocks|ones)|everything else|all the other blocks) (?:where they are|in place|where they stand|as they are|as is|untouched|alone|unmoved|where they were|in their places)\b)"),
      "",
      {"leave", "keep"}};
  s = rewritten(s, leave_others);
  static const Rewrite leave{
      Regex(
          R"(()(?:,? ?(?:and )?)(?:leave|keep) the (?:red|blue|yellow|green) (?:block|bowl) (?:where it is|in place|where it stands|as it is|as is|untouched|alone|be|unmoved|where it was)\b)"),
      "",
      {"leave", "keep"}};
  // "leave the blue block and the yellow block where they are" (also what "the other two
  // blocks" above became): nothing to do for them.
  static const Rewrite leave_list{
      Regex(
          R"(()(?:,? ?(?:and )?)(?:leave|keep) (?:both )?(?:the (?:red|blue|yellow|green) (?:block|bowl)(?:,| and|, and) )+the (?:red|blue|yellow|green) (?:block|bowl) (?:where they are|in place|where they stand|as they are|as is|untouched|alone|unmoved|where they were|in their places)\b)"),
      "",
      {"leave", "keep"}};
  // "leave both bowls where they are", "keep the bowls in place": the world's bowls (not
  // understood in a world of fewer than two).
  static const Regex leave_bowls(
      R"(\b(leave|keep) (?:both |all )?(?:the )?(?:two |three )?bowls(?: themselves)?(?= (?:where they are|in place|where they stand|as they are|as is|untouched|alone|unmoved|where they were|in their places)\b))");
  if (search(s, m, leave_bowls, {"bowls"})) {
    std::vector<std::string> bowls;
    for (const auto& o : world.objects) {
      if (o.name.ends_with(" bowl")) bowls.push_back(o.name.substr(0, o.name.size() - 5));
    }
    s = m.prefix().str() + m[1].str() + " " +
        (bowls.size() >= 2 ? spelled_list(bowls, "bowl") : ungrounded("the bowls")) +
        m.suffix().str();
  }
  s = without_stays(s, leave_list);
  // "next to it on the top side", "beside the red block on the left side": the spot says where
  // (an area or a room does not: "next to the green block on the counter").
  static const NamedPattern beside_it(
      R"(\b(?:beside|next to|alongside|adjacent to|close to|near|by) (?:it|them|that|the (?:(?:red|blue|yellow|green) )?(?:block|bowl)),? (on|at|in) (?!the (?:{all}|{rooms})\b(?!'s| (?:{last})\b)))");
  s = without_stays(s, leave);
  // "the blue block stays where it is", also before the next clause (", and the yellow block
  // goes ..."; was read as the blue block going where the next clause puts the yellow one):
  // nothing to do for it.
  // "the bowl (itself) stays where it is" after an order that named one bowl: that bowl (the
  // colour of the one object of its kind the text named before; else left, not understood).
  static const Regex bare_stays(
      R"((^|[.;:] |,? (?:and |while |but )?)the (block|bowl)(?= itself| (?:stays|remains|should stay|should remain|must stay|must remain|is to stay|will stay|can stay|stays put|is staying)\b))");
  if (contains_any(s, {"stay", "remain"})) {
    s = replaced_each(s, bare_stays, [&](const std::smatch& b) {
      const std::string before(s.cbegin(), b[0].first);
      const Regex named("\\b(red|blue|yellow|green) " + b[2].str() + "\\b");
      std::set<std::string> colours;
      for (RegexIterator it(before.begin(), before.end(), named), e; it != e; ++it)
        colours.insert((*it)[1].str());
      if (colours.size() != 1 || !world.object(*colours.begin() + " " + b[2].str())) return b.str();
      return b[1].str() + "the " + *colours.begin() + " " + b[2].str();
    });
  }
  static const Rewrite stays{
      Regex(
          R"((^|[.;:] |,? (?:and |while |but )?)the (?:red|blue|yellow|green) (?:block|bowl)(?: itself)? (?:stays|remains|should stay|should remain|must stay|must remain|is to stay|is to remain|will stay|can stay|is left|should be left|must be left|is to be left|stays put|remains put|is staying|is remaining|is staying put|is fine where it is|is fine as it is)(?: where it is| in place| as it is| where it stands| unmoved| untouched| alone| in its place| where it was)?(?: (?:right )?now| for now| at the moment| at present| currently)?(?:(?= *(?:$|[.;]))|,? (?:and then|and|but|while|then) (?=[a-z])))"),
      "$1",
      {"stay", "remain", "left", "fine"}};
  s = without_stays(s, stays);
  s = beside_landmark_then_spot(
      s, world, beside_it(names),
      {"beside", "next to", "alongside", "adjacent", "close to", "near", "by "});
  // "put the green block next to the blue block" with no spot after it: a spot one step from
  // the landmark along a row or column, the model's choice among them (chosen_spot).
  static const Regex next_to_object(
      R"(\b((?:red|blue|yellow|green) (?:block|bowl)|it)((?: down)?(?: to be| should be| must be| has to be| needs to be| is to be| will be| can be| goes| should go| must go| go| ends up| should end up)?(?: placed| put| set| moved| positioned| standing| sitting)?(?: down)?(?: right| directly| just| immediately| somewhere)?) (?:next to|beside|alongside|adjacent to|close to|near) (?:the ((?:red|blue|yellow|green) (?:block|bowl))|(it))\b(?!,? (?:on|in|at|of) the\b))");
  for (int guard = 0;
       guard < 4 && search(s, m, next_to_object,
                           {"next to", "beside", "alongside", "adjacent", "close to", "near"});
       ++guard) {
    const std::size_t at = static_cast<std::size_t>(m.position(0));
    const std::string before = s.substr(0, at);
    const std::string placed = m[1] == "it" ? latest_object(before, world) : m[1].str();
    const std::string landmark = m[3].matched ? m[3].str() : latest_object(before, world);
    const std::string from =
        landmark.empty() || landmark == placed ? "" : spot_of_object(s, at, landmark, world);
    std::vector<std::string> candidates;
    if (grid_of(from)) {
      for (const auto& c : adjacent_spots("spot", from)) {
        const auto g = grid_of(c);
        const auto f = grid_of(from);
        if (std::abs(g->x - f->x) + std::abs(g->y - f->y) == 1) candidates.push_back(c);
      }
    }
    const std::string spot = candidates.empty() ? "" : chosen_spot(candidates, placed, s, world);
    s = before + m[1].str() + m[2].str() +
        (spot.empty() ? " " + ungrounded(m.str().substr(m[1].length() + m[2].length() + 1))
                      : " on the " + spot) +
        m.suffix().str();
  }
  // Take-from phrases name where an object is, not where it goes: also a room or an area
  // ("move it from the table to the kitchen"), and a spot with the area it is of.
  static const NamedPattern from(
      R"(\b(?:from|out of|off) (?:it|them|the (?:(?:red|blue|yellow|green) )?(?:bowl|block)|(?:the (?:top|bottom) (?:left|right) corner|the (?:top|bottom|left|right) side|the middle)(?: of the (?:{areas}))?|the (?:{all}|{rooms})(?!'s| (?:{last})\b))\b)");
  static const Rewrite start_from{
      Regex(R"(\b(starting|beginning|start|begin|counting|going) (?:from|at|with|on) )"),
      "$1 at ",
      {"start", "begin", "counting", "going"}};
  s = rewritten(s, start_from);
  // "counterclockwise from the top right corner": where the round starts, not a source.
  static const Rewrite around_from{
      Regex(
          R"(\b(clockwise|counterclockwise),? from (the (?:top|bottom) (?:left|right) corner)\b)"),
      "$1 starting at $2",
      {"clockwise"}};
  s = rewritten(s, around_from);
  s = rewritten(s, from(names), "", {"from", "out of", "off "});
  // "yellow over green one in middle": the objects and the spot with their articles, read below.
  static const Regex bare_over_then_spot(
      "\\b(?:the )?(red|blue|yellow|green)(?: block)? ((?:right |directly |just |immediately "
      "|straight )?over) (?:the )?(red|blue|yellow|green)(?: block)?,? (on|in|at|onto) (?:the )?(" +
      kSpotAlternatives + ")\\b");
  if (contains_any(s, {" over "}))
    s = std::regex_replace(s, bare_over_then_spot, "the $1 block $2 the $3 block $4 the $5");
  // "the red block directly above it on the top side", after the text put "it" on a spot: a
  // relation upwards or downwards with a spot after it is said in the plane of the table seen
  // from above; the spot is the place when it lies in that direction from the landmark's spot,
  // in its column ("above" the landmark's own spot: on the landmark); in any other direction the
  // phrase is not understood (was a stack, the landmark on the object, silently). A landmark the
  // text names and puts nowhere is stacked on: "the yellow block over the green block on the
  // middle" is the yellow block on the green block, there (was upside down).
  static const Regex relation_then_spot(
      "\\b(the (?:" + kObjectAlternatives +
      "))(,? (?:directly |right |just |immediately |straight )?(above|over|below|under|beneath|"
      "underneath) (it|the (?:" +
      kObjectAlternatives + ")),? )((?:on|in|at|onto) the (" + kSpotAlternatives + ")\\b)");
  static const Regex stacking_verb(R"(\b(?:stack|pile|heap|build|tower)\b[^.;,]*$)");
  {
    std::string out;
    std::string rest = s;
    while (search(rest, m, relation_then_spot,
                  {" above ", " over ", " below ", " under ", " beneath ", " underneath "})) {
      const std::string before = out + m.prefix().str();
      const std::string landmark =
          m[4] == "it" ? latest_object(before, world) : m[4].str().substr(4);
      const std::string said =
          landmark.empty() ? "" : spot_put_in_text(before, before.size(), landmark, world);
      const bool up = m[3] == "above" || m[3] == "over";
      std::string with = m.str();
      if (!said.empty() && !has(before, stacking_verb)) {
        const auto from = grid_of(said);
        const auto to = grid_of(m[6]);
        const int dy = up ? 1 : -1;
        if (from && to && to->x == from->x && (to->y - from->y) * dy > 0)
          with = m[1].str() + " " + m[5].str();
        else if (from && to && to->x == from->x && to->y == from->y && up)
          with = m[1].str() + " on " + m[4].str() + " " + m[5].str();
        else
          with = m[1].str() + " " + ungrounded(trimmed(m[2].str()) + " " + m[5].str());
      } else if (up && said.empty() && m[4] != "it" && world.object(landmark)) {
        // Where the landmark stands below the spot in the plane of the table ("the red block
        // above the blue block on the top side", the blue block on the bottom side), the plane's
        // sense fits as well as the stack's: which is meant is not said (after a verb of
        // stacking, the stack).
        const auto from = grid_of(spot_of_object("", 0, landmark, world));
        const auto to = grid_of(m[6]);
        const bool plane =
            from && to && to->x == from->x && to->y > from->y && !has(before, stacking_verb);
        with = plane ? m[1].str() + " " + ungrounded(trimmed(m[2].str()) + " " + m[5].str())
                     : m[1].str() + " on " + m[4].str() + " " + m[5].str();
      }
      out += m.prefix().str() + with;
      rest = m.suffix().str();
    }
    s = out + rest;
  }
  // A place said again after a comma ("directly to its right, on the top side of the table",
  // once the relation is read; "on the top side, where the bowl was" once that is read as the
  // same spot): the same place once.
  static const NamedPattern said_again(
      "\\b((?:on|in|at) the (" + kSpotAlternatives +
      ")),? (?:(?:on|in|at) )?the \\2((?: of the (?:{areas}))?)\\b");
  s = rewritten(s, said_again(names), "$1$3", {", on the ", ", in the ", ", at the ", ", the "});
  s = along_a_side(std::move(s));
  return summaries_before_their_placements(s, world);
}

/// "the green one(s)": the object of that colour the world has, when it has one; after "in" a
/// bowl of that colour; else the kind of the latest object of that colour named before (else of
/// the latest object named, else a block).
std::string resolve_ones(const std::string& text, const TextWorld& world) {
  static const Regex one(R"(\b(red|blue|yellow|green) (ones?)\b)");
  static const Regex object(R"(\b(red|blue|yellow|green)? ?(block|bowl)s?\b)");
  std::string out;
  std::size_t last = 0;
  for (RegexIterator it(text.begin(), text.end(), one), e; it != e; ++it) {
    const auto at = static_cast<std::size_t>(it->position(0));
    const std::string before = text.substr(0, at);
    const std::string colour = (*it)[1];
    std::string kind, same_colour_kind;
    for (RegexIterator o(before.begin(), before.end(), object), oe; o != oe; ++o) {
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

}  // namespace lipbench::llm::reference::reading
