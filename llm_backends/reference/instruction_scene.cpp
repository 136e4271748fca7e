// The scene around an order (docs/reference-model.md, "Fourteenth round, Environments A and B"):
// places said by where the robots stand, a block introduced by its place ("there is a block on
// S"), a purpose clause, a place taken over from another object, what stays out of a tower or
// where it is, an order said on its own and the level a stack's ends imply. Each rewrite is
// grounded in the world or marks its phrase ungrounded.

#include <string>
#include <vector>

#include "llm_backends/reference/instruction_names.h"
#include "llm_backends/reference/instruction_parts.h"

namespace lipbench::llm::reference::reading {
namespace {

const std::string kObject = "the (?:red|blue|yellow|green) (?:block|bowl)";

/// The side across the table from a side.
std::string opposite_side(const std::string& side) {
  if (side == "bottom") return "top";
  if (side == "top") return "bottom";
  if (side == "left") return "right";
  return side == "right" ? "left" : "";
}

/// Places said by where the robots stand: "the edge nearest the robots" (the side they stand
/// at), "the side across from the robots" (the one opposite), and the same words as an
/// apposition after a side that says it again (", across from the robots,"): dropped when it
/// agrees, not understood when it does not.
std::string resolve_robot_sides(std::string s, const TextWorld& world) {
  if (!contains_any(s, {"robots"})) return s;
  static const std::string near_words =
      "(nearest(?: to)?|closest to|next to|by|beside|facing|in front of|on the side of)";
  static const std::string far_words =
      "(across from|opposite(?: to)?|furthest from|farthest from|away from|facing away from|"
      "far from|on the far side from)";
  static const NamedPattern apposition(
      "\\bthe (top|bottom|left|right) side((?: of the ({areas}))?),? "
      "(?:which is |that is |the one |the side |the one that is |the side that is )?(?:" +
      near_words + "|" + far_words + ") the robots\\b,?");
  static const NamedPattern place(
      "\\bthe (?:side|edge)((?: of the ({areas}))?),? "
      "(?:that is |which is |the one )?(?:" +
      near_words + "|" + far_words + ") the robots\\b");
  static const Regex possessive(R"(\bthe robots ?'? ?(?:own )?(?:side|edge)\b)");
  const WorldNames names = world_names(world);
  // Where the robots of the area named stand, or those of every area when none is named.
  const auto near_of = [&](const std::ssub_match& area) {
    return area.matched ? arms_side(world, area_named(world, area.str())) : arms_side(world);
  };
  std::smatch m;
  for (int guard = 0; guard < 4 && std::regex_search(s, m, apposition(names)); ++guard) {
    const std::string near = near_of(m[3]);
    const std::string said = m[4].matched ? near : opposite_side(near);
    // Where the world does not say where the arms stand (a planner's prompt gives no bases), the
    // apposition is left as it is, as before.
    if (said.empty()) break;
    const std::string with = said != m[1].str() ? ungrounded(m.str())
                                                : "the " + m[1].str() + " side" + m[2].str() +
                                                      (m.str().back() == ',' ? "," : "");
    s = m.prefix().str() + with + m.suffix().str();
  }
  for (int guard = 0; guard < 4 && std::regex_search(s, m, place(names)); ++guard) {
    const std::string near = near_of(m[2]);
    const std::string said = m[3].matched ? near : opposite_side(near);
    s = m.prefix().str() +
        (said.empty() ? ungrounded(m.str()) : "the " + said + " side" + m[1].str()) +
        m.suffix().str();
  }
  const std::string near = arms_side(world);
  for (int guard = 0; guard < 4 && std::regex_search(s, m, possessive); ++guard)
    s = m.prefix().str() + (near.empty() ? ungrounded(m.str()) : "the " + near + " side") +
        m.suffix().str();
  return s;
}

/// A purpose clause that says what the next clauses build ("so that it can be the base of a
/// tower", "so it serves as the bottom of the stack"): it adds nothing to the order.
std::string drop_purpose_clauses(std::string s) {
  if (!contains_any(s, {"so "})) return s;
  static const Regex purpose(
      "(,? (?:so that|so|in order that)) (it|" + kObject +
      R"() (?:(?:can|will|could|would|may|is to|is going to) )?(?:be|is|become|becomes|serve as|serves as|act as|acts as|form|forms|make|makes) (?:the|a) (?:base|bottom|foundation|first level|lowest level|support) (?:of|for) (?:a|the|another|its) (?:tower|stack|pile|heap)\b)");
  std::smatch m;
  for (int guard = 0; guard < 4 && std::regex_search(s, m, purpose); ++guard) {
    // The subject is the object its clause places ("it", or that object by name); another object
    // made the base says more than the order: not understood.
    const std::string before = m.prefix().str();
    const auto clause = before.find_last_of(".;");
    const std::string own = before.substr(clause == std::string::npos ? 0 : clause + 1);
    const bool placed = m[2] == "it" || own.find(m[2].str()) != std::string::npos;
    // A later clause builds on it: on "it", on the object, or on its clause's spot ("so that it
    // is the base of a tower of three blocks" with nothing stacked after it says more than the
    // order: not understood; was dropped, the tower never built).
    static const Regex object_in(R"(\bthe (?:red|blue|yellow|green) (?:block|bowl)\b)");
    std::string base = m[2] == "it" ? "" : m[2].str();
    for (RegexIterator it(own.begin(), own.end(), object_in), e; it != e; ++it) {
      if (base.empty() || m[2] == "it") base = it->str();
    }
    std::smatch spot;
    static const Regex spot_in("\\b(?:on|in|at|to) (the (?:" + kSpotAlternatives + "))\\b");
    const bool has_spot = std::regex_search(own, spot, spot_in);
    const std::string later = m.suffix().str();
    static const Regex on_it(R"(\b(?:on|onto|atop|on top of) it\b|\bon top\b)");
    const bool built_on = has(later, on_it) ||
                          (!base.empty() && later.find("on " + base) != std::string::npos) ||
                          (has_spot && later.find(spot[1].str()) != std::string::npos);
    // "so that it can be the base of a tower" with no stack said later only makes the tower
    // possible: dropped as before; with a stack built elsewhere later, which is the tower is not
    // known.
    static const Regex can(R"(^ (?:it|the [a-z]+ (?:block|bowl)) (?:can|could|may)\b)");
    static const Regex stacks_later(
        R"(\b(?:stack|stacks|pile|piles|build|tower)\b|\bon the (?:red|blue|yellow|green) (?:block|one)\b)");
    const bool kept =
        built_on || (has(m.str().substr(m[1].length()), can) && !has(later, stacks_later));
    const std::string with =
        placed && kept ? "" : ungrounded(trimmed(m.str().substr(m[1].length())));
    s = before + with + m.suffix().str();
    if (!placed || !kept) break;
  }
  return s;
}

/// "move the green block away (off S, out of the way) so that the red block can go on S": a move
/// with no destination, said for a purpose; the goal cannot say "elsewhere": not understood (was
/// the moved block on S and the other on it, silently).
std::string mark_moves_out_of_the_way(std::string s) {
  if (!contains_any(s, {"so ", "in order", "to make", "to free", "to clear"})) return s;
  static const std::string purpose =
      ",? (?:so that|so|in order that|in order for|to make (?:room|space)|to free|to clear)\\b";
  static const Rewrite out_of_the_way{
      Regex("\\b(?:move|take|shift|get|push|slide|lift|pick up|put|set|place) " + kObject +
            "(?: up)? (?:away|aside|out of the way|elsewhere|off(?: of)? the (?:" +
            kSpotAlternatives + ")|away from the (?:" + kSpotAlternatives + "))\\b" + purpose +
            "[^.;]*"),
      "\x01$&\x02",
      {"away", "aside", "out of the way", "elsewhere", "off"}};
  // The same with no direction at all ("lift the green block so that the red block can go on
  // S", the verb read as "put"): the object says no place of its own, another object's follows.
  static const Rewrite no_place{
      Regex("\\b(?:put|move|take|gather up|pick up|lift|grab|remove) the (red|blue|yellow|green) "
            "(?:block|bowl)(?: up)?,? (?:so that|so|in order that|in order for) the "
            "(?!\\1\\b)(?:red|blue|yellow|green) (?:block|bowl)\\b[^.;]*"),
      "\x01$&\x02",
      {"so ", "in order"}};
  return rewritten(rewritten(s, out_of_the_way), no_place);
}

/// "take over the corner that the blue block is sitting on now": go to the spot it stands on,
/// said in the words the grid reads ("the corner that the blue block is on", which checks the
/// noun's kind against that spot).
std::string resolve_taken_places(std::string s, const TextWorld& world) {
  if (!contains_any(s, {" sitting ", " standing ", " resting ", " lying ", " sat ", " stood ",
                        "take over", "takes over", "occupy", "claim"}))
    return s;
  static const Regex taken(
      "\\b(?:(take over|takes over|take|takes|occupy|occupies|claim|claims|fill|fills) )?the "
      "(corner|side|spot|place|position|square) (?:that |which )?(" +
      kObject +
      R"() (?:is|was) (?:sitting|standing|resting|lying|sat|stood|placed|located|positioned) (?:on|in|at)(?: (?:now|currently|right now|at the moment|at present|at the start))?\b)");
  std::smatch m;
  for (int guard = 0; guard < 4 && std::regex_search(s, m, taken); ++guard) {
    const std::string spot = spot_in_world(world, m[3].str().substr(4));
    const auto g = grid_of(spot);
    // The noun's kind is checked where the grid reads "the corner that X is on".
    const bool fits = g.has_value();
    const std::string verb =
        m[1].matched ? (m[1].str().ends_with("s") ? "goes to " : "go to ") : "";
    s = m.prefix().str() +
        (fits ? verb + "the " + m[2].str() + " that " + m[3].str() + " is on"
              : ungrounded(m.str())) +
        m.suffix().str();
  }
  return s;
}

/// The colour of a "the X block/one" phrase's object.
std::string colour_of(const std::string& phrase) {
  for (const auto& c : kColours) {
    if (phrase.find(c) != std::string::npos) return c;
  }
  return "";
}

/// True when `text` names the object as a whole phrase.
bool names_object(const std::string& text, const std::string& object) {
  for (auto at = text.find(object); at != std::string::npos; at = text.find(object, at + 1)) {
    const std::size_t end = at + object.size();
    if ((at == 0 || text[at - 1] == ' ') &&
        (end == text.size() || !std::isalpha(static_cast<unsigned char>(text[end]))))
      return true;
  }
  return false;
}

/// "it" after an exception ("a tower without the green block, and put it on S", "all the blocks
/// except the green one ..., then move it to S", "the green block is not part of it; it goes on
/// S"): the block the exception names, when no other object is named between them (was the last
/// of the other blocks once the exception is spelled out, silently).
std::string with_excepted_block_as_it(std::string s) {
  if (!contains_any(s, {"without", "except", "but ", "apart from", "other than", "besides",
                        "excluding", "save ", "part of", "included", " out"}))
    return s;
  static const std::string kBlock = "the (?:red|blue|yellow|green)(?: block| one)";
  static const Regex exception(
      "\\b(?:(?:tower|stack|pile|heap)\\b[^.;]*? without (?:using |including )?|(?:all|every|"
      "each|other|remaining)\\b[^.;]*? (?:except(?: for)?|but(?: not)?|apart from|other than|"
      "besides|excluding|save) )(" +
      kBlock + ")|(?:^|[.;:] |,? (?:and|but|while) |, )(" + kBlock +
      ") (?:is not|isn't|is no|will not be|won't be|should not be|must not be|is not to be) (?:a "
      ")?(?:part of|included in|used in|in) (?:it|this|that|the (?:tower|stack|pile|heap))\\b");
  // The rest up to the first "it", in a later clause, with no colour, "them" or "they" before
  // it ("put all blocks except the green one in it", "with green on top, yellow under it": not
  // the block left out).
  static const Regex next_it(R"(^((?:(?!\b(?:red|blue|yellow|green|them|they|it)\b)[^])*?)\bit\b)");
  static const Regex later_clause(R"([.;,]| and | then )");
  std::smatch m;
  std::string out;
  while (search(s, m, exception, {" the "})) {
    const std::string block = m[1].matched ? m[1].str() : m[2].str();
    std::string rest = m.suffix().str();
    std::smatch it;
    if (std::regex_search(rest, it, next_it) && has(it[1].str(), later_clause))
      rest = it[1].str() + "the " + colour_of(block) + " block" + it.suffix().str();
    out += m.prefix().str() + m.str();
    s = rest;
  }
  return out + s;
}

/// A block left out of the tower the text builds ("the green block is not part of it", "leave
/// the red block out of the stack", "build a tower without the green block"). After "every block"
/// or "all the blocks", or a tower that names no blocks, the tower is of the others; where the
/// text names no block quantifier the sentence adds nothing; where it also places the block it is
/// not understood.
std::string resolve_left_out_blocks(std::string s, const TextWorld& world) {
  s = with_excepted_block_as_it(std::move(s));
  // "the green block is not part of it, it goes on S": the block's own place said after a comma,
  // as after a semicolon (was not understood). The clause after the comma is one whose subject is
  // the block ("it", once read as the block, or the block named) and whose verb is one of going,
  // or an order to place it.
  static const std::string kOwnPlaceAfterComma =
      ", (?:and |but |so |instead )?(?:(?:it|the (?:red|blue|yellow|green) (?:block|one)) "
      "(?:instead )?(?:goes|should go|must go|belongs|is to go|will go|needs to go|has to go|can "
      "go|should be put|should be placed|is to be put)|(?:put|place|set|move|carry|bring|take) "
      "(?:it|the (?:red|blue|yellow|green) (?:block|one)))\\b";
  if (!contains_any(s, {"part of", " out", "without", "included", "not in "})) return s;
  static const Regex left_out(
      "(^|[.;:] |,? (?:and|but|while) |, )(?:(the (?:red|blue|yellow|green) block) (?:is not|isn't|"
      "is no|will not be|won't be|should not be|must not be|does not form|doesn't form|is not to "
      "be|"
      "should stay|stays|is kept|is left|should be left|should be kept|is to be left|must stay|is "
      "to stay|has no) (?:a )?(?:part of|included "
      "in|"
      "used in|in|out of|place in|part in) |leave (the (?:red|blue|yellow|green) block) out of |"
      "(?:and )?leave (the (?:red|blue|yellow|green) block) out)(it|this|that|the "
      "(?:tower|stack|pile|"
      "heap)|$|(?=[.;]))(?: at all)?(?= *(?:$|[.;]|" +
      kOwnPlaceAfterComma + "))");
  static const Regex without(
      R"(\b(build|make|stack|form|create|assemble|put together|erect|pile) (a|one|the) (tower|stack|pile|heap)((?: [^,.;]*?)?) without (?:using |including )?(the (?:red|blue|yellow|green) (?:block|one))(?= *(?:$|[.;,]| and\b)))");
  static const Regex quantifier(
      R"(\b(?:(?:all|each|every|both)(?: of)?(?: the)?(?: other)? blocks?|the blocks)\b(?! (?:except|but|apart from|save|other than|besides|excluding)\b))");
  // Words of sets the semantic layer expands later: with one of them the block left out is not
  // known to be left out of the reading.
  static const Regex other_sets(
      R"(\b(?:others?|rest|remaining|leftover|all|every|each|both|blocks|everything|ones)\b)");
  static const Regex stack_word(R"(\b(?:stack|stacked|tower|pile|piled|heap)\b)");
  std::smatch m;
  for (int guard = 0; guard < 4 && search(s, m, without, {"without"}); ++guard) {
    const std::string block = colour_of(m[5].str()) + " block";
    std::string built = m[4].str();
    const std::string rest = m.suffix().str();
    // The blocks of the tower named in its own clause ("a tower of the red and blue blocks"):
    // the exclusion adds nothing, unless it names one of them.
    static const Regex of_blocks(R"(^ of (?:the )?(?:red|blue|yellow|green)\b)");
    const bool lists_blocks = has(built, of_blocks);
    std::string with;
    // A second exclusion after one already read ("without A and without B"): not understood.
    static const Regex excepts(
        R"(\b(?:except|but|apart from|other than|besides|excluding|without)\b)");
    // The block left out placed on a spot of its own, not the tower's ("..., and put the green
    // block on S"): that placement is the block's, read as it is.
    const Regex placed_apart("\\b(?:(?:put|place|set|move|stand|carry|bring|take) )?the " +
                             colour_of(block) +
                             " block (?:(?:goes|should go|must go|belongs|is to go) )?(?:on|in|to|"
                             "at|onto|into) the (" +
                             kSpotAlternatives + ")\\b(?! of\\b)");
    std::string placed_rest;
    bool apart = true;
    {
      std::string tail = rest;
      std::smatch p;
      while (std::regex_search(tail, p, placed_apart)) {
        if (names_spot(built, p[1].str())) apart = false;
        placed_rest += p.prefix().str();
        tail = p.suffix().str();
      }
      placed_rest += tail;
    }
    if (!apart || names_object(m.prefix().str() + built + placed_rest, block) ||
        !world.object(block) || has(built, Regex("\\b" + colour_of(block) + "\\b")) ||
        has(built, excepts))
      with = ungrounded(m.str());
    else if (lists_blocks)
      with = m[1].str() + " " + m[2].str() + " " + m[3].str() + built;
    else if (std::regex_search(built, quantifier))
      with = m[1].str() + " " + m[2].str() + " " + m[3].str() +
             std::regex_replace(built, quantifier, "$& except the " + colour_of(block));
    else
      with = m[1].str() + " " + m[2].str() + " " + m[3].str() + " of every block except the " +
             colour_of(block) + built;
    s = m.prefix().str() + with + rest;
  }
  for (int guard = 0;
       guard < 4 && search(s, m, left_out, {"part of", " out", "included", "not in "}); ++guard) {
    const std::string said = m[2].matched ? m[2].str() : m[3].matched ? m[3].str() : m[4].str();
    const std::string block = said.substr(4);
    const std::string before = m.prefix().str();
    const std::string after = m.suffix().str();
    const std::string what = m[5].str();
    const bool of_a_stack = std::regex_search(before + after, stack_word);
    std::smatch q;
    // "the green block is not part of it; it goes on S": a placement of the block left out on a
    // spot the stack's text does not name is the block's own (was not understood), after a
    // quantifier of the stack's blocks only.
    bool named_apart = false;
    if (names_object(before + after, block) && !names_object(before, block) &&
        std::regex_search(before, q, quantifier)) {
      const Regex placed_apart("\\b(?:(?:put|place|set|move|stand|carry|bring|take) )?the " +
                               colour_of(block) +
                               " block (?:(?:goes|should go|must go|belongs|is to go|will go) )?"
                               "(?:on|in|to|at|onto|into) the (" +
                               kSpotAlternatives + ")\\b(?! of\\b)");
      std::string tail = after, other;
      bool apart = true, any = false;
      for (std::smatch p; std::regex_search(tail, p, placed_apart); tail = p.suffix().str()) {
        apart = apart && !names_spot(before, p[1].str());
        any = true;
        other += p.prefix().str();
      }
      named_apart = any && apart && !names_object(other + tail, block);
    }
    if (!of_a_stack || !world.object(block) ||
        (names_object(before + after, block) && !named_apart)) {
      s = before + m[1].str() + ungrounded(m.str().substr(m[1].length())) + after;
    } else if (std::regex_search(before, q, quantifier)) {
      const std::string all = q.str().starts_with("the ") ? "all " + q.str() : q.str();
      s = q.prefix().str() + all + " except the " + colour_of(block) + q.suffix().str() +
          m[1].str() + after;
    } else if (has(before + after, other_sets)) {
      s = before + m[1].str() + ungrounded(m.str().substr(m[1].length())) + after;
    } else {
      s = before + m[1].str() + after;
    }
  }
  return s;
}

/// "Next to the bowl, on the top side, build ...": a fronted relation followed by the spot that
/// says where, put after the order's object ("build ... next to the bowl on the top side"), where
/// the semantic layer checks that the spot neighbours the landmark (was the spot alone, the
/// relation dropped unchecked). Without an order's verb after the spot it is left as it is (not
/// understood).
std::string unfront_relations_before_a_spot(std::string s) {
  if (!contains_any(s, {"next to", "beside", "alongside", "near", "by "})) return s;
  static const std::string verbs = "put|place|set|drop|stack|build|make|pile|erect|assemble";
  static const Rewrite fronted{
      Regex("(^|[.;] )(?:right |just )?((?:next to|beside|alongside|near|by) (?:it|" + kObject +
            "|the bowl)),? ((?:on|in|at) the (?:" + kSpotAlternatives +
            ")(?: of the (?:living room table|table))?),? (" + verbs +
            ") ([^.;,]+?)(?=$|[.;,]| (?:and |and then |then )?(?:" + verbs +
            "|move)\\b| with | so that | such that )"),
      "$1$4 $5 $2 $3",
      {"next to", "beside", "alongside", "near", "by "}};
  return rewritten(s, fronted);
}

/// True when the world has the object on that spot (of that area, when one is said).
bool stands_on(const TextWorld& world, const std::string& object, const std::string& spot,
               const std::string& area) {
  const TextObject* o = world.object(object);
  if (!o || o->location.kind != TextLocation::Kind::spot || o->location.name != spot) return false;
  return area.empty() || area_named(world, area) == o->location.area;
}

}  // namespace

/// A non-restrictive relative clause that says where an object is now, between the object and
/// the rest of its clause ("put the red block, which is under the blue block, on the yellow
/// block", "move the blue block (which sits on top of the red one) to the middle", "..., which is
/// currently on the left side, ..."): a description, checked against the world. True, it is
/// dropped; false, which object or state the text means is not known: not understood. Was not
/// understood, or the relation read as an order ("the blue block, which is on the red block, on
/// S" put the red block on S and the blue one on it, silently).
std::string resolve_describing_clauses(std::string s, const TextWorld& world) {
  if (!contains_any(s, {"which", "that is", "that sits", "that stands"})) return s;
  static const std::string colour = "(red|blue|yellow|green)";
  static const Regex describing(
      "\\bthe " + colour +
      " (block|bowl)(, | \\( ?)(?:which|that) (?:is |are )?(?:(?:now|currently|still|at the "
      "moment|right now) )?(?:is |sits|stands|rests|lies|sitting|standing|resting|lying)? ?"
      "(?:(?:now|currently|still) )?(on top of|on|under|beneath|below|underneath|in|inside|at) "
      "the (?:" +
      colour +
      " (block|one|bowl)|((?:top|bottom) (?:left|right) corner|(?:top|bottom|left|right) "
      "side|middle)(?: of the ([a-z]+(?: [a-z]+){0,2}))?)( ?\\)|,|(?= *(?:$|[.;])))");
  return replaced_each(s, describing, [&](const std::smatch& m) {
    const std::string object = m[1].str() + " " + m[2].str();
    const std::string relation = m[4].str();
    const TextObject* o = world.object(object);
    const bool paren = m[3].str().find('(') != std::string::npos;
    if (paren != (m[9].str().find(')') != std::string::npos))
      return m.str();  // a comma and a parenthesis do not close each other
    bool holds = false;
    if (o && m[5].matched) {
      const std::string other = m[5].str() + " " + (m[6] == "bowl" ? "bowl" : "block");
      const bool below = relation != "on top of" && relation != "on" && relation != "in" &&
                         relation != "inside" && relation != "at";
      if (below) {
        const TextObject* b = world.object(other);
        holds = b && b->location.kind == TextLocation::Kind::object && b->location.name == object;
      } else {
        holds = o->location.kind == TextLocation::Kind::object && o->location.name == other;
      }
    } else if (o && m[7].matched) {
      const bool on = relation == "on" || relation == "at" || relation == "in";
      holds = on && o->location.kind == TextLocation::Kind::spot &&
              o->location.name == m[7].str() &&
              (!m[8].matched || area_named(world, m[8].str()) == o->location.area);
    }
    // True: the object alone (the clause and its closing comma or parenthesis dropped).
    return holds ? "the " + object : ungrounded(m.str());
  });
}

/// A statement of the present state: a heading of pairs ("Now: red block: right side, blue block
/// on the bottom side."), or a sentence with a word of the present ("Currently the red block is
/// on the top side.", "the blue block is on the left side of the table now, so ...", as the words
/// pass writes "the table has the blue block on its left side, so ..."). It describes the world;
/// it is no order (docs/reference-model.md, "Seventeenth round: areas, sides and statements of
/// state"). False in the world, which state the text means is not known: not understood (was an
/// order to make it so, and "where B is" read from it, silently). True: a heading is dropped (it
/// asks for nothing; read as an order it made "move A to where B is" put A on B), and so is a
/// sentence unless a pronoun after it may refer to its object (then it stays, as an order the
/// world already meets). A statement with no word of the present ("The red block is on the top
/// side.") is a picture of the goal, as before.
/// "There are two bowls on the table.", "There is a red bowl on the counter.": a sentence that
/// counts the world's objects of a kind (a colour too, where said; in an area, where said). It
/// describes the world. True, it asks for nothing and is dropped (kept where a pronoun after it
/// may refer to what it counts: "... Put a block in each of them."); false, or an area the model
/// cannot name, which world the text means is not known: not understood.
static std::string without_true_counts(std::string s, const TextWorld& world) {
  if (!contains_any(s, {"there are ", "there is ", "there's "})) return s;
  static const Regex count(
      R"((^|[.;] *)(there(?: are| is|'s) (a|an|one|two|three|four|five|six) (?:(red|blue|yellow|green) )?(block|bowl)s?(?: (?:on|in|at) the ([a-z]+(?: [a-z]+)?))?(?: (?:right )?now| currently| at the moment| at present)?)( *[.;] *|$))");
  static const Regex pronoun(R"((?:them|they|their|these|those))");
  static const std::map<std::string, std::size_t> numbers{{"a", 1},    {"an", 1},    {"one", 1},
                                                          {"two", 2},  {"three", 3}, {"four", 4},
                                                          {"five", 5}, {"six", 6}};
  std::smatch m;
  std::size_t from = 0;
  for (int guard = 0; guard < 4; ++guard) {
    const std::string rest = s.substr(from);
    if (!std::regex_search(rest, m, count)) break;
    const std::string before = s.substr(0, from) + m.prefix().str() + m[1].str();
    const std::string area = m[6].matched ? area_named(world, m[6].str()) : "";
    if (m[6].matched && area.empty())
      return before + ungrounded(m[2].str()) + m[7].str() + m.suffix().str();
    std::size_t found = 0;
    for (const auto& o : world.objects) {
      const std::string kind = " " + m[5].str();
      if (!o.name.ends_with(kind)) continue;
      if (m[4].matched && o.name != m[4].str() + kind) continue;
      if (!area.empty() && world.area_of(o.name) != area) continue;
      ++found;
    }
    if (found != numbers.at(m[3].str()))
      return before + ungrounded(m[2].str()) + m[7].str() + m.suffix().str();
    if (std::regex_search(m.suffix().str(), pronoun)) {
      from += static_cast<std::size_t>(m.position(0) + m.length(0));
      continue;
    }
    s = before + m.suffix().str();
    from = before.size();
  }
  return s;
}

std::string resolve_present_state(std::string s, const TextWorld& world) {
  s = without_true_counts(std::move(s), world);
  if (!contains_any(s, {"now", "currently", "at the moment", "at present", "current ", "present "}))
    return s;
  static const std::string spot =
      "((?:top|bottom) (?:left|right) corner|(?:top|bottom|left|right) side|middle)";
  static const std::string pair =
      "(?:the )?(red|blue|yellow|green)(?: block| one)?(?:: *| on the "
      "| at the | in the | is on the | is at the | is in the )" +
      spot + "(?: of the ((?:living room |kitchen )?(?:table|counter)))?";
  static const Regex one_pair(pair);
  static const Regex heading(
      "(^|[.;] *)(?:now|currently|right now|at the moment|at present|(?:the )?(?:current|present) "
      "(?:state|arrangement|configuration|layout|situation|setup|positions|picture|scene)) *: *(" +
      std::regex_replace(pair, Regex(R"(\((?!\?))"), "(?:") + "(?:(?:,|, and| and) " +
      std::regex_replace(pair, Regex(R"(\((?!\?))"), "(?:") + ")*) *([.;] *|$)");
  static const Regex sentence(
      "(^|[.;] *)((?:(now|currently|right now|at the moment|at present),? )?the "
      "(red|blue|yellow|green) (block|bowl) (?:is|sits|stands|lies|rests|is sitting|is "
      "standing|is lying|is resting)(?: (now|currently|right now|at the moment|at present|still))? "
      "(?:on|in|at) the " +
      spot +
      "(?: of the ((?:living room |kitchen )?(?:table|counter)))?(?: (now|currently|right now|at "
      "the moment|at "
      "present))?)( *[.;] *|, so | *$)");
  static const Regex pronoun(R"(\b(?:it|its|them|they|their)\b)");
  std::smatch m;
  for (std::size_t from = 0, guard = 0; guard < 4; ++guard) {
    const std::string rest = s.substr(from);
    if (!std::regex_search(rest, m, heading)) break;
    const std::string pairs = m[2];
    bool true_now = true;
    for (RegexIterator it(pairs.begin(), pairs.end(), one_pair), e; it != e; ++it)
      true_now = true_now && stands_on(world, (*it)[1].str() + " block", (*it)[2], (*it)[3]);
    if (!true_now) {
      const auto said = static_cast<std::size_t>(m.length(0) - m.length(1) - m.length(3));
      return s.substr(0, from) + m.prefix().str() + m[1].str() +
             ungrounded(m.str().substr(static_cast<std::size_t>(m.length(1)), said)) + m[3].str() +
             m.suffix().str();
    }
    // Kept where a pronoun after it may refer to one of its objects ("Right now: A on S, B on
    // T. Swap them.").
    if (std::regex_search(m.suffix().str(), pronoun)) {
      from += static_cast<std::size_t>(m.position(0) + m.length(0));
      continue;
    }
    s = s.substr(0, from) + m.prefix().str() + m[1].str() + m.suffix().str();
    from += static_cast<std::size_t>(m.position(0) + m.length(1));
  }
  std::size_t from = 0;
  for (int guard = 0; guard < 4; ++guard) {
    const std::string rest = s.substr(from);
    if (!std::regex_search(rest, m, sentence)) break;
    // A word of the present; "now" alone may be the time of an order or of a result ("make
    // sure the red block is on S now", "the red block is now on S"): no mark of a description.
    const auto present = [&](int g) { return m[g].matched && m[g] != "now" && m[g] != "still"; };
    const bool so = m[10].str() == ", so ";
    if (!so && !present(3) && !present(6) && !present(9)) {
      from += static_cast<std::size_t>(m.position(0) + m.length(0));
      continue;
    }
    const std::string before = s.substr(0, from) + m.prefix().str() + m[1].str();
    if (!stands_on(world, m[4].str() + " " + m[5].str(), m[7], m[8]))
      return before + ungrounded(m[2].str()) + m[10].str() + m.suffix().str();
    const std::string after = m.suffix().str();
    if (std::regex_search(after, pronoun)) {
      from += static_cast<std::size_t>(m.position(0) + m.length(0));
      continue;
    }
    s = before + after;
    from = before.size();
  }
  // A statement with a word of the present of an object on another object, or a second
  // statement after "and" ("The red block is currently on the blue block.", "Currently red is on
  // the right side and blue is on the middle."): which of them holds in the world is not checked,
  // so it is not understood (was an order, silently, where the world disagreed). The forms above
  // that it kept (true, with a pronoun after) are left; so are statements of objects in an area,
  // which the reading of "them" checks.
  static const std::string colour = "(?:the )?(?:red|blue|yellow|green)";
  static const std::string being = "(?:is|are|sits|sit|stands|stand|lies|lie|rests|rest)";
  static const Regex statement(
      "(^|[.;] *)((?:(?:now|currently|right now|at the moment|at "
      "present),? )?" +
      colour + "(?: blocks?| bowls?| ones?)?(?: and " + colour + "(?: blocks?| bowls?| ones?)?)? " +
      being + "\\b[^.;]*)");
  static const Regex present_word(R"(\b(?:currently|right now|at the moment|at present)\b)");
  static const Regex on_an_object("\\b(?:on|under|beneath|below|next to|beside)(?: top of)? " +
                                  colour + " (?:block|bowl|one)\\b");
  static const Regex second_statement("\\band " + colour + "(?: block| bowl| one)? " + being +
                                      "\\b");
  for (std::size_t at = 0, guard = 0; guard < 4; ++guard) {
    const std::string rest = s.substr(at);
    if (!std::regex_search(rest, m, statement)) break;
    const auto start = at + static_cast<std::size_t>(m.position(0));
    const std::string said = m[2].str();
    const bool kept =
        std::regex_search(s.substr(start), sentence, std::regex_constants::match_continuous);
    if (kept || !has(said, present_word) ||
        !(has(said, on_an_object) || has(said, second_statement))) {
      at = start + static_cast<std::size_t>(m.length(0));
      continue;
    }
    return s.substr(0, start) + m[1].str() + ungrounded(said) + m.suffix().str();
  }
  return s;
}

std::string resolve_scene_phrases(std::string s, const TextWorld& world) {
  s = resolve_robot_sides(resolve_robot_places(std::move(s), world), world);
  s = drop_purpose_clauses(mark_moves_out_of_the_way(std::move(s)));
  s = resolve_taken_places(std::move(s), world);
  s = unfront_relations_before_a_spot(std::move(s));
  return resolve_left_out_blocks(std::move(s), world);
}

/// What a list of objects that stay says after it ("can stay where they are", "remain in
/// place"): kStayWords to the end of its sentence or to the joiner of the next clause, which it
/// takes (", and the yellow block goes ...": was read as the list going where that clause puts
/// it). "the bowls can stay, but move the blue bowl ..." is an exception, not a list that stays.
const std::string kStayWords =
    "(?:stay|remain|can stay|can remain|may stay|may remain|should stay|should remain|must "
    "stay|must remain|are to "
    "stay|are to remain|will stay|will remain|can both stay|are left|can be left|should be left|"
    "are to be left|stay put|remain put|can stay put|keep their places|keep their place|can keep "
    "their places|are staying put|are staying|are remaining|are fine where they are|are fine "
    "as they are)(?: where "
    "they are| in place| as they are| where they stand| unmoved| untouched| "
    "alone| in their places| where they were| in their current places)?";
const std::string kStay =
    kStayWords + "(?:(?= *(?:$|[.;]))|,? (?:and then|and|but|while|then) (?=[a-z]))";

std::string without_stays(std::string s, const Rewrite& stay) {
  if (!contains_any(s, stay.needles)) return s;
  static const Regex colour(R"(\b(?:red|blue|yellow|green)\b)");
  std::smatch m;
  std::size_t from = 0;
  for (int guard = 0; guard < 4; ++guard) {
    const std::string tail = s.substr(from);
    if (!std::regex_search(tail, m, stay.pattern)) break;
    const std::string before = s.substr(0, from) + m.prefix().str();
    const std::string other = before + " " + m.suffix().str();
    const std::string list = m.str().substr(static_cast<std::size_t>(m.length(1)));
    // A colour the rest names as an object, not after a preposition (a landmark, a target).
    const std::string kind = list.find("bowl") != std::string::npos ? "bowl" : "block";
    bool moved = false;
    for (RegexIterator it(list.begin(), list.end(), colour), e; it != e && !moved; ++it) {
      const Regex named(
          "(?:^|[^a-z])(?:(in|on|onto|into|to|of|off|beside|by|near|from|under|above|"
          "below|over|inside|atop|with) )?(?:the )?" +
          it->str() + " (?:" + kind + "|one)\\b");
      for (RegexIterator n(other.begin(), other.end(), named), e2; n != e2 && !moved; ++n)
        moved = !(*n)[1].matched;
    }
    // The words of the phrase, without the joiners around it (", and leave ...", "..., and ").
    static const Regex joiner_after(R"(,? (?:and then|and|but|while|then) $)");
    const std::string words = std::regex_replace(
        list.substr(std::min(list.size(), list.find_first_not_of(", "))), joiner_after, "");
    const std::string with =
        m[1].str() + (moved ? ungrounded(words.starts_with("and ") ? words.substr(4) : words) : "");
    s = before + with + m.suffix().str();
    from = before.size() + with.size();
  }
  return s;
}

std::string resolve_kept_in_place(std::string s, const TextWorld& world) {
  if (!contains_any(s, {"stay", "remain", "left", "keep", "leave", "fine"})) return s;
  // "the bowls (themselves) stay ...": every bowl of the world.
  if (contains_any(s, {"bowls"})) {
    std::vector<std::string> bowls;
    for (const auto& o : world.objects) {
      if (o.name.ends_with(" bowl")) bowls.push_back(o.name.substr(0, o.name.size() - 5));
    }
    // Only where a whole stay phrase follows ("the bowls can stay, but move ..." is left as it is).
    static const Regex the_bowls(
        R"(\b(?:both |all )?the (?:two |three )?bowls(?: themselves)?(?=(?: both| all)? )" +
        kStayWords + "(?= *(?:$|[.;])|,? (?:and then|and|while|then) ))");
    s = std::regex_replace(
        s, the_bowls, bowls.size() >= 2 ? spelled_list(bowls, "bowl") : ungrounded("the bowls"));
  }
  // "the yellow block and the green block (can) stay where they are": nothing to do for them.
  static const Rewrite stay{
      Regex("(^|[.;:] |,? (?:and|while|but) |, )(?:both )?(?:" + kObject + "(?:,| and|, and) )+" +
            kObject + "(?: both| themselves)? " + kStay),
      "$1",
      {"stay", "remain", "left", "keep", "fine"}};
  s = without_stays(std::move(s), stay);
  // "the red and blue blocks stay where they are", "keep the blue and green blocks where they
  // are": the same for a list of colours.
  static const Rewrite colours_stay{
      Regex(
          R"((^|[.;:] |,? (?:and|while|but) |, )(?:both )?the (?:(?:red|blue|yellow|green)(?:,| and|, and) )+(?:red|blue|yellow|green) (?:blocks|bowls)(?: both| themselves)? )" +
          kStay),
      "$1",
      {"stay", "remain", "left", "fine"}};
  s = without_stays(std::move(s), colours_stay);
  static const Rewrite keep_colours{
      Regex(
          R"(()(?:,? ?(?:and )?)(?:leave|keep) (?:both )?the (?:(?:red|blue|yellow|green)(?:,| and|, and) )+(?:red|blue|yellow|green) (?:blocks|bowls) (?:where they are|in place|where they stand|as they are|as is|untouched|alone|unmoved|where they were|in their places)\b)"),
      "",
      {"leave", "keep"}};
  return without_stays(std::move(s), keep_colours);
}

}  // namespace lipbench::llm::reference::reading
