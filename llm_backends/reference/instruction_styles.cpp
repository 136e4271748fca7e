// Writers' styles around an order (docs/reference-model.md, "Fifteenth round: writers' styles"):
// polite and wish wrappers ("it would be great if X could ...", "I'd like X moved to S, please"),
// free choices said in words of their own ("which block takes which corner doesn't matter"),
// passive obligations and temporal connectives ("A and B are to be swapped", "after which",
// "as soon as that is done", "to begin with", "and only then"), conditions that restate the
// target ("if it is not there already"), places and objects said by anaphora ("the counter
// there"), chains of levels ("so that A is under B, which is under C")
// and a round of corners that goes on from the place just named. Each rewrite either gives the
// words the grammar reads or leaves the text as it was (not understood).

#include <iterator>
#include <string>
#include <vector>

#include "llm_backends/reference/instruction_parts.h"

namespace lipbench::llm::reference::reading {
namespace {

/// Past participles of verbs of placing, as the grammar's verb: "moved" -> "move".
std::string base_verb(const std::string& participle) {
  static const std::vector<std::pair<std::string, std::string>> verbs{
      {"moved", "move"},       {"placed", "place"},  {"put", "put"},
      {"set", "set"},          {"taken", "take"},    {"brought", "bring"},
      {"carried", "carry"},    {"stacked", "stack"}, {"swapped", "swap"},
      {"exchanged", "swap"},   {"switched", "swap"}, {"delivered", "move"},
      {"transported", "move"}, {"shifted", "move"},  {"relocated", "move"},
      {"positioned", "place"}, {"piled", "stack"},   {"transferred", "move"},
      {"dropped", "put"},      {"sent", "move"},     {"returned", "move"}};
  for (const auto& [p, b] : verbs)
    if (p == participle) return b;
  return participle;
}

const std::string kParticiples =
    "moved|placed|put|set|taken|brought|carried|stacked|swapped|exchanged|switched|delivered|"
    "transported|shifted|relocated|positioned|piled|transferred|dropped|sent|returned";

}  // namespace

std::string without_writers_wrappers(std::string s) {
  // "the block that's the colour of the sky": "that is", before the lexical pass reads the
  // description.
  static const Rewrite relative_is{
      Regex(R"(\b(that|which)'s (?=the colou?r|colou?red)\b)"), "$1 is ", {"'s"}};
  s = rewritten(s, relative_is);
  // Wishes said as a condition of a good outcome: "it would be great if the robots could place
  // A on S" (the order), "it would be nice if A could go on S" (A goes on S). What follows
  // "could" is kept whole, a negation included.
  static const std::string kPleased =
      "(?:it would be|it'd be|it would really be|it'd really be) (?:great|nice|wonderful|good|"
      "lovely|helpful|ideal|perfect|fantastic|brilliant|super|awesome|excellent|appreciated)|"
      "(?:i|we) would (?:really )?(?:appreciate it|love it|like it|be (?:grateful|glad|happy|"
      "thankful))|(?:i|we)'d (?:really )?(?:appreciate it|love it|like it|be (?:grateful|glad|"
      "happy|thankful))";
  static const Rewrite wish_of_the_robots{
      Regex(
          R"((^|[.;:] *|, *)(?:)" + kPleased +
          R"() (?:if|when) (?:you|the robots?|the arms?|the robot arms?|they|someone|somebody|we) (?:could|would|can|will) (?:please )?)"),
      "$1",
      {" if ", " when "}};
  static const Rewrite wish_of_an_object{
      Regex(
          R"((^|[.;:] *|, *)(?:)" + kPleased +
          R"() (?:if|when) ((?:the|both|all|each|every) [^.;:,]*?) (?:could|would|can|might) (go|end up|be|sit|stand|rest|get|move|land|wind up|finish)\b)"),
      "$1$2 should $3",
      {" if ", " when "}};
  s = rewritten(rewritten(s, wish_of_the_robots), wish_of_an_object);
  // "I'd like them both moved to S", "I want the red block placed on S", "we need A and B put in
  // the bowl": the order with the verb of the participle.
  static const Regex wish_of_a_state(
      R"((^|[.;:] *|, *|\b(?:and|then) )(?:(?:i|we)'d (?:really )?(?:like|love|prefer)|(?:i|we) would (?:really )?(?:like|love|prefer)|(?:i|we) (?:want|need)) (it|them|(?:the|both|all|each) [^.;:,]*?)(?: (both|all))? ()" +
      kParticiples + R"()\b)");
  if (contains_any(s, {"like", "love", "prefer", "want", "need"}))
    s = replaced_each(s, wish_of_a_state, [](const std::smatch& m) {
      std::string objects = m[2].str();
      if (m[3].matched && objects != "it" && objects != "them")
        objects = m[3].str() + " " + objects;
      return m[1].str() + base_verb(m[4].str()) + " " + objects;
    });
  // Closings that ask for nothing: ", please", "if you don't mind", "if you would", "when you
  // get a chance" at the end of a clause (a condition on the scene is no closing).
  static const Rewrite closing{
      Regex(
          R"(,? *\b(?:please|if you (?:do not|don't) mind|if you would|if you please|if you can|if that is (?:ok|okay|alright|all right|fine)|if that's (?:ok|okay|alright|all right|fine)|when you (?:get|have) a (?:chance|moment|minute)|whenever you can)(?= *(?:$|[.;])))"),
      "",
      {"please", "mind", "would", "can", "that", "chance", "moment", "minute"}};
  s = rewritten(s, closing);
  // A free choice of who goes where, said after the places ("; which block takes which corner
  // doesn't matter", ", and I don't mind which one goes where"): what "one on each" leaves
  // open already.
  static const Rewrite free_choice{
      Regex(
          R"([,;] *(?:and |but )?(?:(?:which|whichever) (?:block|one|bowl|colour|color)s? (?:goes|go|takes|take|gets|get|ends up|end up|lands|land|is|are|sits|sit)(?: on| in| at)? (?:which|what|where|whichever)(?: (?:corner|side|spot|place|position|one)s?)?(?: of (?:its|their|the|them|those)(?: two| own)?(?: (?:corner|side|spot|place)s)?)? (?:does not|doesn't|do not|don't) matter|(?:it )?(?:does not|doesn't) matter (?:which|whichever) (?:block|one|bowl)s? (?:goes|go|takes|take|gets|get|ends up|end up|is|are)(?: on| in| at)? (?:which|what|where)(?: (?:corner|side|spot|place|position|one)s?)?|(?:i|we) (?:do not|don't) (?:mind|care) which (?:block|one|bowl)s? (?:goes|go|takes|take|gets|get|ends up|end up|is|are)(?: on| in| at)? (?:which|what|where)(?: (?:corner|side|spot|place|position|one)s?)?|(?:either|any) (?:way|assignment) is (?:fine|ok|okay)|(?:which|what) (?:exact )?(?:corner|side|spot|place|position|one) (?:does not|doesn't) matter)(?= *(?:$|[.;])))"),
      "",
      {"matter", "mind", "care", "fine", "ok"}};
  s = rewritten(s, free_choice);
  // Said before the places ("I don't mind which goes where; put A and B on different corners",
  // "it does not matter which block ends up where, just put ..."): the same (was not understood).
  static const Rewrite free_choice_before{
      Regex(
          R"((^|[.;:] *)(?:(?:i|we) (?:do not|don't) (?:mind|care)|(?:it )?(?:does not|doesn't) matter(?: to (?:me|us))?) which (?:(?:block|one|bowl)s? )?(?:goes|go|takes|take|gets|get|ends up|end up|is|are)(?: on| in| at)? (?:which|what|where)(?: (?:corner|side|spot|place|position|one)s?)? *[,;:.] *(?:just |simply )?)"),
      "$1",
      {"matter", "mind", "care"}};
  s = rewritten(s, free_choice_before);
  // Passive obligations of a swap: "A and B are to be swapped (with each other)", "A is to be
  // exchanged with B", "A and B should trade places".
  static const Regex passive_swap(
      R"((^|[.;:] *|, *|\b(?:and|then) )((?:the|both) [a-z -]+?) (?:is|are|should be|must be|need to be|needs to be|has to be|have to be|ought to be|is going to be|are going to be|will be|shall be) (?:to be )?(?:swapped|exchanged|switched|interchanged)(?: (?:around|round|over))?(?: (?:with each other|with one another|with (the [a-z -]+?)))?(?= *(?:$|[.;,])))");
  if (contains_any(s, {"swapped", "exchanged", "switched", "interchanged"}))
    s = replaced_each(s, passive_swap, [](const std::smatch& m) {
      return m[1].str() + "swap " + m[2].str() + (m[3].matched ? " and " + m[3].str() : "");
    });
  static const Rewrite trade_places{
      Regex(
          R"((^|[.;:] *|, *|\b(?:and|then) )((?:the|both) [a-z -]+? and (?:the )?[a-z -]+?) (?:should|must|need to|have to|are to|ought to)? ?(?:trade|swap|switch|exchange) (?:places|spots|positions)(?: with each other| with one another)?(?= *(?:$|[.;,])))"),
      "$1swap $2",
      {"places", "spots", "positions"}};
  s = rewritten(s, trade_places);
  // Passive obligations of placing: "A is to be moved to S", "A and B are to be placed in the
  // bowl": the order.
  static const Regex passive_place(
      R"((^|[.;:] *|, *|\b(?:and|then) )((?:the|both|all) [a-z ,-]+?) (?:is|are) to be ()" +
      kParticiples + R"()((?: (?:to|on|onto|in|into|at|over)\b)(?: (?!and\b)[^ .;,]+)+)(?: and ()" +
      kParticiples + R"()(?= (?:on|onto|in|into|at)\b))?)");
  if (contains_any(s, {"to be "}))
    s = replaced_each(s, passive_place, [](const std::smatch& m) {
      return m[1].str() + base_verb(m[3].str()) + " " + m[2].str() + m[4].str() +
             (m[5].matched ? " and " + base_verb(m[5].str()) + " it" : "");
    });
  // Temporal connectives: "after which", "whereupon", "as soon as that is done", "once that's
  // done", "when this is finished" are "then"; "and only then" is "and then"; "to begin with,"
  // and "start by" open the first clause.
  static const Rewrite after_which{
      Regex(R"(,? *\b(?:after which|whereupon|following which|after this|after which point)\b,?)"),
      ", then",
      {"which", "whereupon", "after this"}};
  static const Rewrite when_done{
      Regex(
          R"(([.;:] *|, *|\b(?:and) )(?:(?:and )?(?:as soon as|once|when|after|the moment) (?:that|this|it|that step|this step|that part|this part)(?:'s| is| has been| was| have been)? (?:done|finished|complete|completed|over|in place|through|ready)|(?:once|when|after) (?:you are|you're|you have|you've|they are|they're|the robots are|the robots have) (?:done|finished|through) (?:with )?(?:that|this|it)),? )"),
      "$1then ",
      {"done", "finish", "complete", "over", "in place", "through", "ready"}};
  static const Rewrite only_then{
      Regex(R"(\b(?:and )?only (?:then|after that|afterwards|after this)\b,?)"),
      "and then",
      {"only "}};
  static const Rewrite to_begin_with{
      Regex(
          R"((^|[.;:] *)(?:to begin with|to start with|to start off|to begin|first of all|first off|as a first step|for a start|for starters),? )"),
      "$1",
      {"to begin", "to start", "first", "for a start", "starters"}};
  s = rewritten(rewritten(rewritten(rewritten(s, after_which), when_done), only_then),
                to_begin_with);
  // ", while the green block should go in the red bowl": a second order beside the first.
  static const Rewrite while_beside{
      Regex(
          R"(,? \b(?:while|whilst|whereas)(?= (?:the|both|all|each) [a-z ]*?(?:block|bowl|one)s?\b))"),
      ", and",
      {"while", "whilst", "whereas"}};
  s = rewritten(s, while_beside);
  // A condition that restates the target ("bring A to the kitchen if it is not there already",
  // "..., unless it is already there", "if needed"): the goal holds either way.
  static const Rewrite restated_condition{
      Regex(
          R"((\b(?:to|on|onto|in|into|at) the [^.;:,]*?),? *\b(?:(?:only )?if (?:it|they|this|that)(?: is| are|'s) not (?:already |yet )?(?:there|in place)(?: already| yet)?|unless (?:it|they)(?: is| are|'s) (?:already )?(?:there|in place)(?: already)?|if (?:needed|necessary|required|need be))(?= *(?:$|[.;,])))"),
      "$1",
      {"if ", "unless "}};
  s = rewritten(s, restated_condition);
  // "the counter there", "the table over there": the area of the room just named.
  static const Rewrite area_there{
      Regex(
          R"(\b(the (?:[a-z]+ )?(?:counter|table))(?: (?:over |in )?there)(?= *(?:$|[.;,]| and\b)))"),
      "$1",
      {"there"}};
  s = rewritten(s, area_there);
  return s;
}

std::string with_chained_levels(std::string s) {
  // "build a tower on S so that green is under blue, which is under red": the levels from the
  // bottom up; "so that A is on B, which is on C": from the top down. Only after a clause that
  // builds a stack, and only when every link of the chain has the same relation.
  if (!contains_any(s, {"so that", "such that", "so ", "with "})) return s;
  static const std::string level = R"((?:the )?(red|blue|yellow|green)(?: block| one)?)";
  static const std::string under =
      "(?:under|below|beneath|underneath|lower than|supporting|holding up|beneath)";
  static const std::string over =
      "(?:on top of|on|above|over|atop|resting on|sitting on|higher than)";
  static const std::string link = "(?:is|sits|stands|rests|goes|comes|ends up|lies)? ?";
  static const Regex chain(
      R"(\b((?:stack|pile|heap|build|make|tower|form|create|assemble)\b[^.;:]*?),? (?:so that|such that|so|with) )" +
      level + " " + link + "(" + under + "|" + over + ") " + level +
      R"(((?:,? (?:which|that|and that|and this|which in turn|that in turn) (?:is |sits |stands |rests |in turn is )?(?:)" +
      under + "|" + over +
      R"() (?:the )?(?:red|blue|yellow|green)(?: block| one)?)*)(?= *(?:$|[.;,])))");
  static const Regex next_link(
      R"((?:which|that)(?: in turn)? (?:is |sits |stands |rests |in turn is )?()" + under + "|" +
      over + R"() (?:the )?(red|blue|yellow|green)(?: block| one)?)");
  static const Regex is_under("^" + under + "$");
  return replaced_each(s, chain, [&](const std::smatch& m) {
    const bool upwards = std::regex_match(m[3].str(), is_under);
    std::vector<std::string> levels{m[2].str(), m[4].str()};
    const std::string rest = m[5].str();
    for (RegexIterator it(rest.begin(), rest.end(), next_link), e; it != e; ++it) {
      if (std::regex_match((*it)[1].str(), is_under) != upwards) return m.str();
      levels.push_back((*it)[2].str());
    }
    std::string out = m[1].str() + (upwards ? " from the bottom up: " : " from the top down: ");
    for (std::size_t i = 0; i < levels.size(); ++i) out += (i ? ", " : "") + levels[i];
    return out;
  });
}

std::string with_unread_conditions_marked(std::string s) {
  // A condition on where an object is ("only if the blue block is on the left side", "unless it is
  // in the bowl") is not read: marked, so that it is not read as a placement. A description of an
  // object by the colour of a thing the lexicon gives no colour ("the block that is the colour of
  // a chair") is not read either.
  static const Regex condition(
      R"(\b(?:only if|if|unless|provided that|as long as) (?:the (?:red|blue|yellow|green) (?:block|bowl)|it|they) (?:is|are) (?:not )?(?:already |still )?(?:on|in|at|there)\b[^.;,]*)");
  static const Regex description(
      R"(\b(?:the|a|an) [a-z]+ (?:that|which) (?:is|has|shares|matches|is in) (?:the )?colou?r of [^.;,]*)");
  if (!contains_any(s, {"if ", "unless ", "provided ", "as long as ", "colour of", "color of"}))
    return s;
  const auto marked = [](const std::smatch& m) { return ungrounded(m.str()); };
  return replaced_each(replaced_each(s, condition, marked), description, marked);
}

std::string with_placements_after_with(std::string s) {
  // "move them to the kitchen counter, with the yellow block on its bottom left corner and the
  // green block on its bottom right corner": placements of their own after the clause (a "with"
  // that names a spot; "with the red block on it" and "with the green block on the yellow one"
  // are levels, read by the grammar).
  static const std::string spot =
      "(?:on|in|at) (?:its |the )(?:" + kSpotAlternatives + ")\\b[^.;,]*?";
  static const std::string object = "the (?:red|blue|yellow|green) (?:block|bowl|one)";
  static const Regex placements(", with (" + object + ") (" + spot + ")(?: and (" + object + ") (" +
                                spot + "))?(?= *(?:$|[.;,]))");
  static const Regex colour(R"(\b(?:red|blue|yellow|green)\b)");
  if (!contains_any(s, {", with "})) return s;
  return replaced_each(s, placements, [&](const std::smatch& m) {
    // An object its own clause names already ("stack A on B, with B on S": the base said last)
    // is left to the grammar.
    const std::string before = m.prefix().str();
    const std::size_t clause_at = before.find_last_of(".;");
    const std::string clause = clause_at == std::string::npos ? before : before.substr(clause_at);
    for (int g : {1, 3}) {
      if (!m[g].matched) continue;
      std::smatch c;
      const std::string named = m[g].str();
      if (std::regex_search(named, c, colour) && clause.find(c.str()) != std::string::npos)
        return m.str();
    }
    return ", and put " + m[1].str() + " " + m[2].str() +
           (m[3].matched ? " and " + m[3].str() + " " + m[4].str() : "");
  });
}

std::string with_them_of_a_described_list(std::string s) {
  // "The yellow and green blocks are over on the living room table right now; move them to the
  // counter": "them" of the next sentence, before it names another object, is the list the
  // sentence of the scene names.
  static const std::string colour = "(?:red|blue|yellow|green)";
  static const Regex described(
      R"((?:^|[.;] *)the ()" + colour + "(?: block)?(?:(?:,| and|, and) (?:the )?" + colour +
      R"((?: block)?)+)(?: blocks)? (?:are|both are|are both) (?:(?:over|still|all|both|currently|now) )?(?:on|in|at) [^.;]*?\b(?:right now|at the moment|now|currently|at present|at the start|to begin with)[.;] *)");
  static const Regex them(R"(\bthem\b)");
  static const Regex object(R"(\bthe )" + colour + R"( (?:block|bowl|one)\b)");
  static const Regex colour_word(R"(\b(?:red|blue|yellow|green)\b)");
  std::smatch m;
  if (!search(s, m, described,
              {"right now", "at the moment", "now", "currently", "at present", "at the start",
               "to begin with"}))
    return s;
  const std::string rest = m.suffix().str();
  std::smatch t;
  if (!std::regex_search(rest, t, them)) return s;
  const std::string before = t.prefix().str();
  std::vector<std::string> colours;
  const std::string list = m[1].str();
  for (RegexIterator it(list.begin(), list.end(), colour_word), e; it != e; ++it)
    colours.push_back(it->str());
  if (colours.size() < 2) return s;
  // "move the red block and them to the kitchen": "them" in a conjunction with the one object
  // named before it, one the list does not name, is the list too (was the red block alone, the
  // list read as placed where it already is, silently).
  static const Regex conjunct(R"(\bthe (red|blue|yellow|green) (?:block|bowl|one),? and $)");
  bool in_conjunction = false;
  if (std::smatch c; std::regex_search(before, c, conjunct)) {
    const auto objects =
        std::distance(RegexIterator(before.begin(), before.end(), object), RegexIterator());
    in_conjunction =
        objects == 1 && std::find(colours.begin(), colours.end(), c[1].str()) == colours.end();
  }
  if (before.find_first_of(".;") != std::string::npos || (has(before, object) && !in_conjunction))
    return s;
  return m.prefix().str() + m.str() + before + spelled_list(colours, "block") + t.suffix().str();
}

std::string with_round_from_there(std::string s) {
  // "Put Y on the top left corner. Then, working clockwise around the corners from there, put A,
  // B and C": the round goes on from the corner Y takes, so A takes the next corner that way.
  // Only when the latest corner named before is where the text puts an object that the round
  // does not name (else the start is left to the grammar).
  static const Regex round_from(
      R"(,? *\b(?:working|going|moving|continuing|proceeding|heading|carrying on) (clockwise|counterclockwise)(?: (?:around|round)(?: the (?:corners|table|counter))?)? from (?:there|that corner|that spot)\b(,?))");
  static const Regex corner(R"(\bthe (?:top|bottom) (?:left|right) corner\b)");
  static const Regex object(R"(\bthe (?:red|blue|yellow|green) (?:block|bowl)\b)");
  std::smatch m;
  if (!search(s, m, round_from, {"clockwise"})) return s;
  const std::string before = m.prefix().str();
  std::string placed;
  std::size_t corner_at = std::string::npos;
  for (RegexIterator it(before.begin(), before.end(), corner), e; it != e; ++it)
    corner_at = static_cast<std::size_t>(it->position());
  if (corner_at == std::string::npos) return s;
  const std::size_t sentence_at = before.find_last_of(".;", corner_at);
  const std::string lead =
      before.substr(sentence_at == std::string::npos ? 0 : sentence_at + 1,
                    corner_at - (sentence_at == std::string::npos ? 0 : sentence_at + 1));
  for (RegexIterator it(lead.begin(), lead.end(), object), e; it != e; ++it) placed = it->str();
  if (placed.empty()) return s;
  const std::size_t start = s.find_last_of(".;", static_cast<std::size_t>(m.position()));
  std::size_t end = s.find_first_of(".;", static_cast<std::size_t>(m.position()));
  const std::string round = s.substr(start == std::string::npos ? 0 : start,
                                     end == std::string::npos ? std::string::npos : end - start);
  if (round.find(placed) != std::string::npos) return s;
  return before + " " + m[1].str() + " starting at the next corner " + m[1].str() + " from there" +
         m[2].str() + m.suffix().str();
}

std::string with_corners_of_a_pair(std::string s) {
  // "put them on its two left corners, red on the top one and blue on the bottom one": each on
  // the corner of that side that the word names (the top left and bottom left corners). Two
  // words of the side's own axis ("the two left corners, ... the left one") are left as they are.
  static const std::string level = R"((?:the )?(red|blue|yellow|green)(?: block| one)?)";
  static const Regex pair(
      R"(\b(put|place|set|move) (?:them|both|the two|both of them) (on|onto|in|at) (its|their|the) two (left|right|top|bottom) corners,? )" +
      level + R"( (?:on|at|in|takes|gets|goes on) the (top|bottom|left|right) one,? and )" + level +
      R"( (?:on|at|in|takes|gets|goes on) the (top|bottom|left|right) one\b)");
  const auto corner = [](const std::string& side, const std::string& word) -> std::string {
    const bool left_or_right = side == "left" || side == "right";
    const bool top_or_bottom = word == "top" || word == "bottom";
    if (left_or_right != top_or_bottom) return "";
    return left_or_right ? word + " " + side + " corner" : side + " " + word + " corner";
  };
  s = replaced_each(s, pair, [&](const std::smatch& m) {
    const std::string first = corner(m[4].str(), m[6].str());
    const std::string second = corner(m[4].str(), m[8].str());
    if (first.empty() || second.empty() || first == second) return m.str();
    const std::string place = m[2].str() + " " + m[3].str() + " ";
    return m[1].str() + " the " + m[5].str() + " block " + place + first + " and the " +
           m[7].str() + " block " + place + second;
  });
  // "put them on the two top corners, the blue block on the top right corner and the red block on
  // the top left corner" (also as the rewrite above says it): each on its corner, when the two are
  // named before and their corners are two of that side (was a free choice of any corner, their
  // earlier place kept, silently).
  static const Regex spelled(
      R"(\b(put|place|set|move) (?:them|both|the two|both of them) (?:on|onto|in|at) (?:its |their |the )?two (?:(left|right|top|bottom) )?corners,? the (red|blue|yellow|green) block (?:on|at|in|onto) the ((?:top|bottom) (?:left|right) corner),? and the (red|blue|yellow|green) block (?:on|at|in|onto) the ((?:top|bottom) (?:left|right) corner)\b)");
  s = replaced_each(s, spelled, [&](const std::smatch& m) {
    const std::string side = m[2].matched ? m[2].str() : "";
    const std::string before = m.prefix().str();
    // Named before, in a clause that placed them ("take A and B and put them ..." only takes them
    // up: left as it is).
    static const Regex placed(R"(\b(?:on|onto|to|in|into|at) the\b)");
    const std::string sentence = before.substr(
        before.find_last_of(".;") == std::string::npos ? 0 : before.find_last_of(".;") + 1);
    const bool named = sentence.find(m[3].str()) != std::string::npos &&
                       sentence.find(m[5].str()) != std::string::npos && has(sentence, placed);
    const bool of_side = side.empty() || (m[4].str().find(side) != std::string::npos &&
                                          m[6].str().find(side) != std::string::npos);
    if (!named || m[3] == m[5]) return m.str();
    // A corner off the side said, or the same corner twice: not understood (was a free choice of
    // any corner).
    if (!of_side || m[4] == m[6]) return ungrounded(m.str());
    return m[1].str() + " the " + m[3].str() + " block on the " + m[4].str() + " and the " +
           m[5].str() + " block on the " + m[6].str();
  });
  // Words that name no corner of the two, left as they were, are not understood (were read as
  // the objects on any corners, silently).
  static const Regex unread(
      R"(\btwo (?:left|right|top|bottom) corners,? (?:the )?(?:red|blue|yellow|green)(?: block| one)? (?:on|at|in|takes|gets|goes on) the (?:top|bottom|left|right) one\b[^.;]*)");
  return replaced_each(s, unread, [](const std::smatch& m) { return ungrounded(m.str()); });
}

}  // namespace lipbench::llm::reference::reading
