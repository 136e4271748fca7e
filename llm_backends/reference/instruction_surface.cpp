// Writers' surface forms (docs/reference-model.md, "Sixteenth round: writers' surface forms"):
// what differs between writers before the meaning. Marks around words (quotes, emoticons),
// spellings of places ("left hand corner", "far-left"), openers ("ok so,", "please,", "pls,"),
// lettered list markers ("A.", "ii."), sentences and phrases that only greet or thank ("Hi there!",
// "Many thanks.", "(thanks in advance!)", "Much appreciated"), a contrast said as an aside ("the
// green block, not the red one, ..."), lists of "object: place" and "place: object" pairs, an arrow
// between two orders, a bare colour before an elliptical "on top", the object a second verb
// drops ("take A and put on S") and a spot "of counter" without its article. Each rewrite
// either gives the words the grammar reads or leaves the text as it was (not understood).

#include <algorithm>
#include <set>
#include <string>
#include <vector>

#include "llm_backends/reference/instruction_parts.h"

namespace lipbench::llm::reference::reading {
namespace {

/// The words of a piece of text (letters, inner apostrophes), punctuation left out.
std::vector<std::string> words_of(const std::string& piece) {
  static const Regex word(R"([a-z]+(?:'[a-z]+)?)");
  std::vector<std::string> out;
  for (RegexIterator it(piece.begin(), piece.end(), word), e; it != e; ++it)
    out.push_back(it->str());
  return out;
}

/// The words that greet, thank, wish well or urge: a piece that only_social drops has one.
const std::set<std::string>& social_anchors() {
  static const std::set<std::string> anchors{
      "thanks",  "thank", "thx",         "thnx",       "tnx",         "ty",       "tysm",
      "cheers",  "ta",    "appreciated", "appreciate", "luck",        "fun",      "hi",
      "hello",   "hey",   "hiya",        "howdy",      "greetings",   "morning",  "afternoon",
      "evening", "bye",   "goodbye",     "regards",    "kudos",       "grateful", "gracias",
      "day",     "dear",  "yo",          "asap",       "pronto",      "urgent",   "urgently",
      "quickly", "hurry", "quick",       "fast",       "immediately", "promptly", "possible"};
  return anchors;
}

/// True when a piece of text only greets, thanks or wishes well ("hi there", "many thanks",
/// "thanks a lot in advance", "much appreciated", "good luck", "hello robots", "have a nice
/// day"): at least one word that does so, and no word but those and their fillers. Such a piece
/// asks for nothing.
bool only_social(const std::string& piece) {
  const auto& anchors = social_anchors();
  static const std::set<std::string> fillers{
      "you",       "so",     "much",    "very",    "a",     "lot",   "lots",  "bunch",
      "million",   "in",     "advance", "many",    "it",    "good",  "have",  "great",
      "awesome",   "there",  "robots",  "robot",   "team",  "guys",  "folks", "everyone",
      "everybody", "all",    "again",   "really",  "for",   "your",  "help",  "the",
      "and",       "ok",     "okay",    "alright", "oh",    "well",  "dear",  "my",
      "friends",   "friend", "kind",    "best",    "nice",  "day",   "i",     "we",
      "buddy",     "mate",   "both",    "of",      "two",   "arms",  "bots",  "very",
      "most",      "warm",   "kindly",  "would",   "be",    "will",  "am",    "lovely",
      "wonderful", "heaps",  "tons",    "loads",   "super", "whole", "this",  "job",
      "please",    "as",     "soon",    "now",     "right", "away",  "up",    "it's",
      "is",        "if",     "can",     "please"};
  bool anchored = false;
  const auto words = words_of(piece);
  for (const auto& w : words) {
    if (anchors.count(w)) {
      anchored = true;
    } else if (!fillers.count(w)) {
      return false;
    }
  }
  return anchored;
}

/// The piece without a leading phrase (up to its first comma, or a dash: "hi team - ...") and a
/// trailing phrase (after its last comma) that only greet or thank ("hello robots, put ...",
/// "..., many thanks").
std::string without_social_phrases(std::string piece) {
  const auto dash = piece.find(" - ");
  if (dash != std::string::npos && only_social(piece.substr(0, dash)))
    piece = piece.substr(dash + 3);
  const auto comma = piece.find(',');
  if (comma != std::string::npos && only_social(piece.substr(0, comma)))
    piece = piece.substr(comma + 1);
  const auto last = piece.rfind(',');
  if (last != std::string::npos && only_social(piece.substr(last + 1))) piece.resize(last);
  return piece;
}

/// The clause before the end of `before`: its last piece after a boundary (".", ";", ":", ","),
/// pieces of connectives alone ("and then", "next") skipped.
std::string previous_clause(const std::string& before) {
  static const Regex connectives(R"(^(?: |and|then|next|finally|now|after that|afterwards)*$)");
  std::string rest = before;
  while (!rest.empty()) {
    const auto at = rest.find_last_of(".;:,");
    const std::string piece = at == std::string::npos ? rest : rest.substr(at + 1);
    rest = at == std::string::npos ? "" : rest.substr(0, at);
    if (!std::regex_match(piece, connectives)) return piece;
  }
  return "";
}

}  // namespace

std::string without_surface_marks(std::string s) {
  // Typographic quotes as ASCII.
  for (auto [from, to] : {std::pair<std::string, std::string>{"\xe2\x80\x9c", "\""},
                          {"\xe2\x80\x9d", "\""},
                          {"\xe2\x80\x98", "'"},
                          {"\xe2\x86\x92", "->"}}) {
    for (auto at = s.find(from); at != std::string::npos; at = s.find(from, at))
      s.replace(at, from.size(), to);
  }
  // Quotes around words: "the \"green\" block", "the 'top left' corner" (asterisks and
  // underscores around a word were read already: the grammar skips them). A single quote only
  // where it opens after a space and closes before one, around words without an apostrophe ("the
  // robots' side" keeps its own).
  static const Rewrite double_quotes{Regex(R"(")"), "", {"\""}};
  static const Rewrite single_quotes{
      Regex(R"((^|[\s(:,;])'([a-z][a-z -]{0,40}?[a-z])'(?=[\s.,;:!?)]|$))"), "$1$2", {"'"}};
  // Emoticons: ":)", ":-)", ";)", ":d" after a space or at the end.
  static const Rewrite emoticons{
      Regex(R"((^|\s)[:;=]-?[)(dp]+(?=[\s.,!]|$))"), "$1", {":", ";", "="}};
  s = rewritten(rewritten(rewritten(s, double_quotes), single_quotes), emoticons);
  // Abbreviations of politeness: "pls move ...", "... plz" (what "please" is).
  static const Rewrite please{Regex(R"(\b(?:pls|plz|plse|plox|pleas)\b)"), "please", {"pl"}};
  s = rewritten(s, please);
  // "the top left hand corner", "the left-hand top corner", "the right hand side": the corner or
  // side of that hand (before the place words, which order "left top" as "top left"). Not a
  // side of an object, which "hand" keeps apart from the area's side: "the blue block's left hand
  // side", "the left hand side of the blue block" (else read as on the block, or the area's
  // side, silently).
  static const Regex hand(
      R"(\b(left|right)[ -]hand(?:ed)?\b(?= (?:(?:top|bottom|upper|lower|near|far) )?(?:side|corner|edge|end|border)s?\b))");
  static const Regex side_of(
      R"(^ (?:(?:top|bottom|upper|lower|near|far) )?(?:side|corner|edge|end|border)s? of\b)");
  if (contains_any(s, {"hand"}))
    s = replaced_each(s, hand, [](const std::smatch& m) {
      const bool of_an_object = m.prefix().str().ends_with("'s ") || has(m.suffix().str(), side_of);
      return of_an_object ? m.str() : m[1].str();
    });
  // "the far-left side", "the extreme-right corner": as said without the hyphen.
  static const Rewrite far_hyphen{
      Regex(R"(\b(far|extreme|very)-(left|right)\b)"), "$1 $2", {"far-", "extreme-", "very-"}};
  s = rewritten(s, far_hyphen);
  // A mark of exclamation or question inside parentheses: "(not the green one!)", "(thanks!)".
  static const Rewrite marks_in_parentheses{Regex(R"([!?.]+ *\))"), ")", {")"}};
  s = rewritten(s, marks_in_parentheses);
  // Phrases in parentheses that only thank or greet: "(thanks in advance)".
  static const Regex parenthesised(R"(\(([^()]*)\))");
  if (contains_any(s, {"("}))
    s = replaced_each(s, parenthesised, [](const std::smatch& m) {
      return only_social(m[1].str()) ? std::string() : m.str();
    });
  // List markers of a letter or a roman numeral with a full stop at the start of the text or of
  // a sentence: "A. put ...", "b. stack ...", "ii. move ..." (an article never ends a sentence).
  static const Rewrite lettered{
      Regex(R"((^|[.;:!?] *)(?:[a-h]|i{1,3}|iv|vi{0,3})\. +(?=[a-z]))"), "$1", {". "}};
  s = rewritten(s, lettered);
  // A heading of the final picture before its pairs or states: "Desired final configuration -
  // blue block: middle, ...", "Goal state: ...", "The expected outcome: ...", "End result - ...":
  // what follows is the goal (said as states, which the grammar reads).
  static const Rewrite heading{
      Regex(
          R"((^|[.;!?] *)(?:the |my |our )?(?:(?:desired|expected|intended|wanted|target|final|end|goal|ideal|resulting|required|requested) )+(?:state|arrangement|configuration|layout|result|outcome|picture|setup|set-up|positions|situation|scene)(?: (?:at|in) the end)? *(?::|-+) *)"),
      "$1",
      {"state", "arrangement", "configuration", "layout", "result", "outcome", "picture", "setup",
       "set-up", "positions", "situation", "scene"}};
  s = rewritten(s, heading);
  // Openers that ask for nothing at the start of the text or a sentence: "ok so,", "okay,",
  // "alright,", "right,", "so,", "well,".
  static const Rewrite opener{
      Regex(
          R"((^ *|[.!?;] *)(?:ok|okay|alright|all right|right|so|well|now then|oh|please|for this (?:one|task|round|trial|run|episode|exercise|job))(?:,? (?:so|then|now|please))?, +(?=[a-z]))"),
      "$1",
      {"ok", "alright", "all right", "right", "so", "well", "then", "oh", "please", "for this"}};
  s = rewritten(s, opener);
  // Sentences, and phrases at the start or end of one, that only greet or thank ("Hi there!",
  // "Many thanks.", "Much appreciated", "hello robots, put ...", "..., thanks a lot").
  // Only a text with a word of those can have such a piece (substrings would pass nearly every
  // text: "ta" in "table", "hi" in "this").
  const auto words = words_of(s);
  if (std::none_of(words.begin(), words.end(),
                   [](const std::string& w) { return social_anchors().count(w) > 0; }))
    return s;
  std::string out;
  std::size_t start = 0;
  bool dropped = false;
  while (start < s.size()) {
    std::size_t end = s.find_first_of(".!?", start);
    if (end == std::string::npos) end = s.size();
    std::size_t after = end;
    while (after < s.size() && (s[after] == '.' || s[after] == '!' || s[after] == '?')) ++after;
    const std::string piece = s.substr(start, end - start);
    if (only_social(piece)) {
      dropped = true;
    } else {
      const std::string kept = without_social_phrases(piece);
      dropped = dropped || kept != piece;
      out += kept + s.substr(end, after - end);
    }
    start = after;
  }
  if (!dropped || out.find_first_of("abcdefghijklmnopqrstuvwxyz") == std::string::npos) return s;
  // An opener after the greeting dropped ("hi team - for this one, move ...").
  return rewritten(out, opener);
}

std::string with_surface_grammar(std::string s) {
  static const std::string colour = "(red|blue|yellow|green)";
  // "put one block in each corner (, red in the top right one)": every block on its own corner,
  // as "the blocks in the corners, one block per corner" reads it (was the clause dropped before a
  // placement after it, the other blocks left, silently; alone not understood).
  static const Rewrite one_in_each{
      Regex(
          R"(\b(put|place|set|move|arrange|distribute) (?:one|a|a single) (?:block|cube) (?:in|on|into|onto|at|to) (?:each|every) (corner|side)\b(?! of))"),
      "$1 the blocks on the $2s, one block per $2",
      {"each", "every"}};
  s = rewritten(s, one_in_each);
  // A contrast said as an aside after a definite object: "the green block, not the red one, on
  // S", "the yellow block (not the green one) on S", "the red block -- not the blue block --":
  // the object named first (the other is not moved by it). Only for objects of different colours
  // and of one kind; "not the blue ones" (a plural) is an exception, left to the grammar.
  static const Regex aside(R"(\b(the )" + colour +
                           R"( (block|bowl|one))(?:,| *\(| +(?:- *)+) *not the )" + colour +
                           R"( (block|bowl|one)(?: *,| *\)| +(?:- *)+(?=[a-z])|(?= *(?:[.;]|$))))");
  const auto same_kind = [](const std::string& a, const std::string& b) {
    return a == b || a == "one" || b == "one";
  };
  if (contains_any(s, {"not the "}))
    s = replaced_each(s, aside, [&](const std::smatch& m) {
      if (m[2].str() == m[4].str() || !same_kind(m[3].str(), m[5].str())) return m.str();
      return m[1].str();
    });
  // The same contrast at the end of a clause that names one object, by its colour: "put the red
  // block on S, not the blue one." (no quantifier or plural object in the clause: "move the
  // blocks to S, not the blue one" is an exception, left to the grammar).
  static const Regex trailing(R"(,? *(?:-+ *)?not the )" + colour +
                              R"( (?:block|bowl|one)(?= *(?:[.;]|$)))");
  static const Regex definite(R"(\bthe )" + colour + R"( (?:block|bowl|one)\b)");
  static const Regex plural(
      R"(\b(?:all|every|each|both|blocks|bowls|ones|them|they|others|rest|except|but|apart|other|any)\b)");
  if (contains_any(s, {"not the "}))
    s = replaced_each(s, trailing, [&](const std::smatch& m) {
      const std::string before = m.prefix().str();
      const auto clause_at = before.find_last_of(".;");
      const std::string clause =
          clause_at == std::string::npos ? before : before.substr(clause_at + 1);
      if (has(clause, plural)) return m.str();
      std::vector<std::string> named;
      for (RegexIterator it(clause.begin(), clause.end(), definite), e; it != e; ++it)
        named.push_back((*it)[1].str());
      if (named.size() != 1 || named.front() == m[1].str()) return m.str();
      return std::string();
    });
  // A spot of an area said without the article: "the top left corner of counter", "middle of
  // table" (was a spot of no area, silently): "of the counter", which names the area or is not
  // understood. A possessive ("the middle of robot1's counter") has its determiner.
  static const Rewrite spot_of_bare_noun{
      Regex(
          R"(\b((?:corners?|sides?|middle|centre|center|edges?) of) (?!(?:the|a|an|its|their|his|her|our|your|my|this|that|these|those|each|every|all|both|either|it|them|one|two|three|four|red|blue|yellow|green)\b)(?![a-z0-9]+'s\b)(?=[a-z]))"),
      "$1 the ",
      {" of "}};
  s = rewritten(s, spot_of_bare_noun);
  // A room or its area said without the article after a preposition (a non-native writer):
  // "bring the green block from kitchen to living room", "on kitchen counter".
  static const Rewrite room_of_bare_noun{
      Regex(R"(\b(from|to|into|in|inside|out of|on|onto|at) (?=(?:kitchen|living room)\b))"),
      "$1 the ",
      {"kitchen", "living room"}};
  s = rewritten(s, room_of_bare_noun);
  // A list of "object: place" pairs: "red block: bottom left corner; green block: top right
  // corner", "the blue block: living room table, top side": each object on its place. Only where
  // the place names a spot and no verb or preposition follows the colon.
  static const Regex pair(
      R"((^|[.;,] *)((?:the )?)" + colour +
      R"( (?:block|bowl|one)) *:(?! *(?:on|onto|in|into|at|to|goes|go|should|must|is|it|put|place|move|stack|sits|stays|any|not|no|either|every|each|one|a|an)\b) *(?:the )?(?=[^.;:]*\b(?:corners?|sides?|middle|centre|center|edges?)\b))");
  if (contains_any(s, {":"}))
    s = replaced_each(s, pair,
                      [](const std::smatch& m) { return m[1].str() + m[2].str() + " on the "; });
  // The same pair keyed by a bare colour, in a list of such pairs or a sentence of its own ("Red:
  // counter's left side. Blue: counter's right side.", "red: left side, blue: top side"): the
  // object of that colour (was not understood). Only before a spot's word and at a sentence's or
  // a pair's start.
  static const Regex bare_pair(
      R"((^|[.;] *|, *(?=(?:red|blue|yellow|green) *:))(red|blue|yellow|green) *:(?! *(?:on|onto|in|into|at|to|goes|go|should|must|is|it|put|place|move|stack|sits|stays|any|not|no|either|every|each|one|a|an)\b) *(?:the )?(?=[^.;:,]*\b(?:corner|side|middle|centre|center)\b[^.;:]*(?:$|[.;]|, *(?:red|blue|yellow|green) *:)))");
  if (contains_any(s, {":"}))
    s = replaced_each(s, bare_pair, [](const std::smatch& m) {
      return m[1].str() + "the " + m[2].str() + " one on the ";
    });
  // A pair whose place is said with its preposition: "red block: on top of the blue block" (the
  // colon dropped).
  static const Regex pair_with_preposition(
      R"((^|[.;,] *)((?:the )?)" + colour +
      R"( (?:block|bowl|one)) *: *(?=(?:on|onto|in|into|at|under|below|beneath|above|over|next to|beside|between)\b))");
  if (contains_any(s, {":"}))
    s = replaced_each(s, pair_with_preposition,
                      [](const std::smatch& m) { return m[1].str() + m[2].str() + " "; });
  // A stack under a heading of its area and spot: "Kitchen counter, top right corner: green with
  // red on top", "on the table, left side: the blue block, with the yellow one stacked on it"
  // (was not understood): the first block on that spot of that area, the second on it.
  static const Regex area_spot_stack(
      R"((^|[.;] *)(?:(?:on|in|at) )?(?:the )?((?:living room |kitchen )?(?:table|counter)),? (?:(?:on|in|at) )?(?:the )?((?:(?:top|bottom) (?:left|right) corner)|(?:(?:top|bottom|left|right) side)|middle|centre|center) *: *(?:the )?)" +
      colour + R"((?: block| one)?,? with (?:the )?)" + colour +
      R"((?: block| one)? (?:(?:stacked|sitting|resting|standing|placed|set|put|piled) )?on (?:top(?: of it)?|it)(?= *(?:$|[.;])))");
  if (contains_any(s, {":"}) && contains_any(s, {" with "}))
    s = replaced_each(s, area_spot_stack, [](const std::smatch& m) {
      return m[1].str() + "put the " + m[4].str() + " block on the " + m[3].str() + " of the " +
             m[2].str() + ", and the " + m[5].str() + " block on it";
    });
  // The same pairs said place first: "middle: red block; left side: blue block", "on the top
  // side: the green block", "bottom side - yellow block": the object on that place (only a place
  // of a spot's word and one object of a colour, the pair ending there).
  static const Regex place_first(
      R"((^|[.;,] *)(?:(?:on|in|at) )?(?:the )?((?:[a-z-]+ ){0,2}(?:corner|side|middle|centre|center|edge)) *(?::|-+|< *-+) *(?:the )?)" +
      colour + R"( (block|bowl|one)(?= *(?:[.;,]|$)))");
  if (contains_any(s, {":", "-"}))
    s = replaced_each(s, place_first, [](const std::smatch& m) {
      return m[1].str() + "the " + m[3].str() + " " + m[4].str() + " on the " + m[2].str();
    });
  // A fronted place with a colon before its clause: "In the middle: stack the blue block on the
  // red block", "top side: build a tower of ..." (the place was dropped, silently): the fronted
  // place with a comma, which the grammar reads. A heading that is itself a stack at a place
  // ("Tower at centre: blue bottom, red, green top", "pile on the left side: ...") is not a
  // fronted place: the levels after it are the stack's, which the grammar reads.
  static const Regex fronted_with_colon(
      R"((^|[.;] *)(?!(?:(?:a|the|one|my|our) )?(?:(?:[a-z-]+ ){0,2})?(?:tower|stack|pile|heap|column)s? (?:at|on|in|onto)\b)(?:(on|in|at|onto) )?(?:the )?((?:[a-z-]+ ){0,2}(?:corner|side|middle|centre|center)(?: of the [a-z]+(?: [a-z]+)?)?) *: *(?=[a-z]))");
  if (contains_any(s, {":"}))
    s = replaced_each(s, fronted_with_colon, [](const std::smatch& m) {
      return m[1].str() + (m[2].matched ? m[2].str() : std::string("on")) + " the " + m[3].str() +
             ", ";
    });
  // The object said after its place: "put on the middle the red block", "put to the top left
  // corner the green one", "stack on the red block the blue block" (the order of other
  // languages): the object first. Only where the object ends the clause.
  static const Regex inverted_order(
      R"(\b(put|place|set|move|stack|position|bring|take|pile) ((?:on|onto|in|into|at|to|on top of) (?:the )?(?:(?:red|blue|yellow|green) (?:block|bowl|one)|(?:[a-z-]+ ){0,2}(?:corner|side|middle|centre|center)(?: of (?:the )?[a-z]+(?: (?!the\b|a\b)[a-z]+)?)?)) ((?:the |a )?))" +
      colour + R"( (block|bowl|one)(?= *(?:$|[.;,]| and\b| then\b)))");
  if (contains_any(s, {" on ", " onto ", " in ", " into ", " at ", " to "}))
    s = replaced_each(s, inverted_order, [](const std::smatch& m) {
      return m[1].str() + " the " + m[4].str() + " " + m[5].str() + " " + m[2].str();
    });
  // The same order with a second place after the object ("put on the middle the red block on
  // the blue block": was the red block on the blue one, the middle dropped, silently): not
  // understood.
  static const Regex inverted_with_place(
      R"(\b(?:put|place|set|move|stack|position) (?:on|onto|in|into|at|to) (?:the )?(?:[a-z-]+ ){0,2}(?:corner|side|middle|centre|center)(?: of the [a-z]+(?: (?!the\b|a\b)[a-z]+)?)? (?:the |a )?)" +
      colour + R"( (?:block|bowl|one) (?:on|onto|in|into|at|to)\b[^.;]*)");
  if (contains_any(s, {" on ", " onto ", " in ", " into ", " at ", " to "}))
    s = replaced_each(s, inverted_with_place,
                      [](const std::smatch& m) { return ungrounded(m.str()); });
  // A side or corner of an object said by its possessive: "to the yellow block's right side",
  // "on the blue block's left hand side" (was the moved block on that block and that block on
  // the area's side, silently): not understood.
  static const Regex objects_side(
      R"(\bthe (?:red|blue|yellow|green) (?:block|bowl|one)'s (?:(?:top|bottom|upper|lower) )?(?:(?:left|right|top|bottom|near|far|front|back)(?:[ -]hand)? )?(?:side|corner|edge|end)\b)");
  if (contains_any(s, {"'s "}))
    s = replaced_each(s, objects_side, [](const std::smatch& m) { return ungrounded(m.str()); });
  // An arrow after a clause with its place and before the next order: "red block to middle ->
  // blue block on top" ("then"; an arrow before a place, "red block -> middle", is "to", read
  // by the grammar).
  static const Regex arrow_then(
      R"( *(?:-+ *>|= *>) *(?=(?:then\b|the |(?:red|blue|yellow|green)\b|put\b|place\b|move\b|stack\b|set\b|take\b|bring\b)))");
  static const Regex place_said(R"(\b(?:to|on|onto|in|into|at)\b)");
  if (contains_any(s, {">"}))
    s = replaced_each(s, arrow_then, [&](const std::smatch& m) {
      const std::string before = m.prefix().str();
      const auto at = before.find_last_of(".;:,>");
      const std::string clause = at == std::string::npos ? before : before.substr(at + 1);
      // An arrow before it that is itself the clause's "to" ("red -> middle -> blue on top").
      const auto stop = before.find_last_of(".;:,");
      const std::string whole = stop == std::string::npos ? before : before.substr(stop + 1);
      static const Regex arrow_to(
          R"((?:^|[.;:,] *)(?:the )?(?:red|blue|yellow|green)(?: block| one)? *(?:-+ *>|= *>) *(?:the )?[a-z]+(?: [a-z]+)? *$)");
      if (!has(clause, place_said) && !has(whole, arrow_to)) return m.str();
      return std::string(m.suffix().str().starts_with("then") ? ", " : ", then ");
    });
  // A bare colour before an elliptical "on top": "then blue on top", "put green on top" (the
  // object of that colour, as "the blue one on top" is read).
  static const Regex bare_on_top(
      R"((^|[.;:,] *|\b(?:then|and|next|finally|put|place|set|stack|pile|add) ))" + colour +
      R"((?: block(?= on top\b(?! of\b)))? (?=on top\b))");
  // Only after a clause that places an object it names ("put the green block on S, then yellow
  // on top"); in a list of levels ("green at the bottom, then blue, and yellow on top", "a stack
  // of the red and blue blocks, blue on top") the grammar reads the bare colours itself.
  // A verbless first clause names its object bare ("red block to middle, then blue on top",
  // "red on the middle -> blue block on top"): a colour at the clause's start before a place
  // that is a spot, not a level ("green at the bottom, then blue, and yellow on top" is a list of
  // levels).
  static const Regex placed_object(
      R"(\b(?:the (?:red|blue|yellow|green) (?:block|bowl|one)|it)\b)");
  static const Regex bare_first_clause(
      R"(^ *(?:(?:put|place|set|move|drop|bring|take) )?(?:red|blue|yellow|green)(?: block)? (?:(?:to|on|onto|in|into|at) (?!(?:the )?(?:top|bottom|base)\b(?! (?:left|right|side|corner)\b))(?:the )?|- *> *)[a-z])");
  static const Regex place_of_order(R"(\b(?:on|onto|in|into|at|to)\b|- *>)");
  static const Regex stack_of(R"(\b(?:stack|tower|pile|heap) (?:of|from|with)\b)");
  // A clause before that is itself an elliptical "on top" counts too: "then green on top, then
  // blue on top" is each on the block placed just before ("and_on_top" in resolve_places).
  static const Regex bare_on_top_clause(
      R"(^ *(?:(?:and|then|and then|next|finally|put|place|set|stack|pile|add) )?(?:(?:red|blue|yellow|green) )?on top *$)");
  bool converted = false;  // the match before was read as "the COLOUR one on top"
  if (contains_any(s, {"on top"}))
    s = replaced_each(s, bare_on_top, [&](const std::smatch& m) {
      const bool after_converted = std::exchange(converted, false);
      std::string before = m.prefix().str();
      // The boundary the match begins with is part of the clause's start.
      const std::string lead = m[1].str();
      const bool boundary = !lead.empty() && std::string(".;:,").find(lead[0]) != std::string::npos;
      if (!boundary) {
        before += lead;
        // "..., then blue on top": the words of the match's own clause before the colour.
        const auto at = before.find_last_of(".;:,");
        if (at != std::string::npos) before.resize(at);
        // The joiners before the match's own clause are not the clause before ("put yellow on S
        // and red on top", "..., then red on top and then blue on top": was that clause taken
        // as "S and", "on top and then", and the bare colour left unread).
        static const Regex joiners_at_end(R"((?: +(?:and|then))+ *$)");
        before = std::regex_replace(before, joiners_at_end, "");
      }
      const std::string clause = previous_clause(before);
      // The clause's last order must say its place ("put A on S and then B, then C on top" is
      // left as it is: the grammar would put C on A).
      std::string last = clause;
      for (const char* joiner : {" and ", " then "})
        if (const auto at = last.rfind(joiner); at != std::string::npos)
          last = last.substr(at + std::string(joiner).size());
      // The bare object only in the sentence's first clause (a list of levels after a heading
      // or a comma, "..., blue at the bottom, green in the middle and red on top", is the
      // grammar's).
      const auto clause_at = before.rfind(clause);
      const auto ends_before = clause_at == std::string::npos || clause_at == 0
                                   ? std::string::npos
                                   : before.find_last_not_of(' ', clause_at - 1);
      const bool first_of_sentence =
          clause_at != std::string::npos &&
          (ends_before == std::string::npos ||
           std::string(".;!").find(before[ends_before]) != std::string::npos);
      const bool bare = first_of_sentence && has(clause, bare_first_clause);
      const bool chained = after_converted && has(clause, bare_on_top_clause);
      if (!chained && (!(has(clause, placed_object) || bare) || has(clause, stack_of) ||
                       !has(last, place_of_order)))
        return m.str();
      converted = true;
      return lead + "the " + m[2].str() + " one ";
    });

  // What stays where it is, said in the writers' other forms (docs/reference-model.md, "What
  // stays, what must not move"). An adverb before the phrase that says it stays: "leave the
  // other three blocks exactly where they are", "keep the red block just as it is".
  static const Rewrite adverb_of_stay{
      Regex(
          R"(\b(?:exactly|just|precisely|right|simply) (?=(?:where (?:it is|they are|it stands|they stand|it was|they were)|as (?:it is|they are)|in (?:place|its place|their places))\b))"),
      "",
      {"exactly", "just", "precisely", "right", "simply"}};
  s = rewritten(s, adverb_of_stay);
  // A negated move said of what stays: "the green block should not move", "the red one must not
  // be moved", "the blue block itself shouldn't be touched", "the tower itself should not move":
  // it stays where it is (was not understood); a list of objects stays where they are.
  static const std::string must_not =
      "(?:should not|must not|shouldn't|mustn't|may not|cannot|can't|is not to|are not to|will "
      "not|won't|does not|doesn't|do not|don't|need not|needn't|should never|must never|is never "
      "to|are never to|never) (?:be )?(?:move|moved|touched|touch|disturbed|disturb|shifted|shift|"
      "budge|relocated|change place|change places|change position)(?: at all)?(?= *(?:$|[.;,!]| "
      "and\\b| but\\b| while\\b))";
  static const Regex negated_move_one(
      R"(\b(the (?:red|blue|yellow|green) (?:block|bowl|one)|the (?:stack|tower|pile|heap))(?: itself)? )" +
      must_not);
  if (contains_any(s, {"not", "n't", "never"}))
    s = replaced_each(s, negated_move_one,
                      [](const std::smatch& m) { return m[1].str() + " stays where it is"; });
  static const Regex negated_move_list(
      R"(\b((?:the (?:red|blue|yellow|green) (?:block|bowl|one)(?:,| and|, and) )+the (?:red|blue|yellow|green) (?:block|bowl|one)|the (?:(?:red|blue|yellow|green)(?:,| and|, and) )+(?:red|blue|yellow|green) (?:blocks|bowls|ones))(?: themselves)? )" +
      must_not);
  if (contains_any(s, {"not", "n't", "never"}))
    s = replaced_each(s, negated_move_list,
                      [](const std::smatch& m) { return m[1].str() + " stay where they are"; });
  // The others said so: "the other blocks should not move", "the rest must not be moved", "no
  // other block should move", "nothing else should move", "don't move anything else": nothing to
  // do for them (the goal moves only what the rest of the text places). A sentence of its own is
  // dropped with its full stop; a clause after a joiner with the joiner.
  static const std::string others_stay =
      "(?:(?:the other (?:two |three )?(?:blocks|ones|bowls|objects)|the others|the rest(?: of the "
      "blocks)?|the remaining (?:two |three )?(?:blocks|ones))(?: themselves)? " +
      must_not +
      "|(?:nothing else|no other (?:blocks?|objects?|bowls?|ones?)|none of the other "
      "(?:blocks|ones)"
      "|none of the others|nothing other than that) (?:should |must |may |is to |will |shall |can "
      "|needs to |has to |ought to |gets to |is going to )?(?:move|moves|be moved|is moved|get "
      "moved|gets moved|change|changes|be touched|is touched|budge|budges|shift|shifts|be "
      "disturbed)\\b|(?:please )?(?:don't|do not|dont|never) (?:move|touch|disturb|shift) "
      "(?:anything else|any other (?:blocks?|objects?|bowls?|ones?)|anything other than that))"
      "(?: at all)?";
  // A sentence of its own: its full stop, or the end of the text, right after the phrase (was any
  // word: "Nothing else should move until A is there." lost "nothing else should move").
  static const Regex others_sentence("(^|[.;!?]) *" + others_stay +
                                     "(?: *[.;!]+(?= *$| +[a-z])| *$)");
  static const Regex others_clause(",? (?:and|but|while) " + others_stay + "(?= *(?:$|[.;!]))");
  if (contains_any(s, {"not", "n't", "never", "nothing", "no other", "none"})) {
    s = std::regex_replace(s, others_sentence, "$1");
    s = std::regex_replace(s, others_clause, "");
  }
  // A bare colour that stays: "green stays where it is", "blue remains in place", "leave green
  // where it is", "keep red as it is", "don't move yellow." (the object of that colour, as "the
  // green one" is read).
  static const Regex bare_stays(
      R"((^|[.;:!?] *|,? (?:and|while|but|then) ))" + colour +
      R"( (?=(?:stays|remains|should stay|should remain|must stay|must remain|is to stay|is to remain|will stay|can stay|stays put|remains put|is fine where it is|is fine as it is|is left|should be left|must be left|is to be left)\b))");
  if (contains_any(s, {"stay", "remain", "fine", " left"}))
    s = std::regex_replace(s, bare_stays, "$1the $2 one ");
  static const Regex bare_left(
      R"(\b(leave|keep) )" + colour +
      R"( (?=(?:where it is|in place|in its place|where it stands|as it is|as is|untouched|alone|unmoved|where it was)\b))");
  if (contains_any(s, {"leave", "keep"})) s = std::regex_replace(s, bare_left, "$1 the $2 one ");
  // A list of objects not to move: "don't move red, blue or green", "do not touch the red, blue
  // or green blocks", "leave red, blue and green alone": each stays (was the first colour alone,
  // the rest of the list left unread).
  static const std::string listed =
      R"((?:the )?(?:red|blue|yellow|green)(?: block| one)?(?:(?:,|, and|, or|, nor| and| or| nor) (?:the )?(?:red|blue|yellow|green)(?: block| one)?)+(?: blocks| ones)?)";
  static const Regex not_moved_list(
      R"(\b(?:please )?(?:(?:don't|do not|dont|never) (?:move|touch|disturb|shift) |(?:leave|keep) (?=)" +
      listed +
      R"( (?:where they are|in place|in their places|as they are|alone|untouched|unmoved)\b))()" +
      listed +
      R"()(?: at all)?(?: (?:where they are|in place|in their places|as they are|alone|untouched|unmoved))?(?= *(?:$|[.;!]|,? (?:and|but|then|while)\b)))");
  if (contains_any(s, {"not", "n't", "never", "leave", "keep"}))
    s = replaced_each(s, not_moved_list, [](const std::smatch& m) {
      static const Regex one(R"(\b(?:red|blue|yellow|green)\b)");
      const std::string list = m[1];
      std::vector<std::string> names;
      for (RegexIterator it(list.begin(), list.end(), one), e; it != e; ++it)
        names.push_back("the " + it->str() + " block");
      std::string out;
      for (std::size_t i = 0; i < names.size(); ++i)
        out += (i == 0 ? "" : i + 1 == names.size() ? " and " : ", ") + names[i];
      return out + " stay where they are";
    });
  static const Regex bare_not_moved(
      R"(\b(?:please )?(?:don't|do not|dont|never) (?:move|touch|disturb|shift) )" + colour +
      R"((?= *(?:$|[.;!,])))");
  if (contains_any(s, {"not", "n't", "never"}))
    s = std::regex_replace(s, bare_not_moved, "leave the $1 one where it is");

  // The object a second verb drops: "take the red block and put on S", "carry A to the kitchen
  // and place on the middle of the counter": "it", the object of the clause before (only where
  // the rest of the clause names no object and the text names one before).
  static const Regex dropped(
      R"(\b(and|then|,) (put|place|set|drop|lay|leave|position|stand|rest) (?=(?:on|onto|in|into|at|to) ))");
  static const Regex single(R"(\b(?:(?:red|blue|yellow|green) (?:block|bowl|one)|it)\b)");
  static const Regex plural_object(
      R"(\b(?:blocks|bowls|ones|them|both|all|every|each|and (?:the )?(?:red|blue|yellow|green))\b)");
  if (contains_any(
          s, {"put ", "place ", "set ", "drop ", "lay ", "leave ", "position ", "stand ", "rest "}))
    s = replaced_each(s, dropped, [&](const std::smatch& m) {
      const std::string rest = m.suffix().str();
      std::string clause = rest.substr(0, rest.find_first_of(".;,"));
      for (const char* joiner : {" and ", " then "}) clause = clause.substr(0, clause.find(joiner));
      // An object said after the place ("put on the middle the red block") is the clause's own.
      static const Regex inverted(
          R"(\b(?:corners?|sides?|middle|centre|center|block|bowl|one|table|counter|it) (?:the|a|an)\b)");
      // The clause before takes or carries its object and gives it no spot ("take A", "carry A
      // to the kitchen"); after "put A on S and put on B" the second place is not A's.
      static const Regex spot(
          R"(\b(?:corners?|sides?|middle|centre|center|top|bottom|edges?|bowl|on it|on them)\b)");
      const std::string previous = previous_clause(m.prefix().str() + (m[1] == "," ? "" : ","));
      // One object, named by its colour or "it": "take the red and blue blocks and put on S" or
      // "take both blocks and put on S" is left as it is (not understood).
      std::size_t named = 0;
      for (RegexIterator it(previous.begin(), previous.end(), single), e; it != e; ++it) ++named;
      if (has(clause, inverted) || named != 1 || has(previous, plural_object) ||
          has(previous, spot))
        return m.str();
      return m[1].str() + " " + m[2].str() + " it ";
    });
  return s;
}

}  // namespace lipbench::llm::reference::reading
