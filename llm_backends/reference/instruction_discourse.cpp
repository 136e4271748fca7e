// Discourse around the task (docs/reference-model.md, "Seventeenth round: discourse around the
// task"): what writers say around the orders. Corrections and afterthoughts ("- sorry, I mean the
// right side", "actually make that the bottom corner", "no wait, the other way round"), context
// and digressions that ask nothing ("we're resetting the table after yesterday's run"), purposes
// that the places already say ("so that the middle is free"), time order said as clauses that
// ask nothing themselves ("before you build anything, ...", "once both are down, ...", "before
// any block goes in the green bowl, move that bowl ..."), and a title line before the line that
// states the goal ("Task: ...\nGoal state: ..."). Each rewrite either gives the words the grammar
// reads or marks the phrase it cannot resolve (not understood); run on the lower-case text
// before every other rewrite.

#include <algorithm>
#include <cctype>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "llm_backends/reference/instruction_parts.h"

namespace lipbench::llm::reference::reading {
namespace {

/// A spot of an area as writers say it, with the area it is of ("the top right corner of the
/// kitchen counter", "the right side of it"): group 1 the spot, group 2 its " of ..." tail.
const std::string& spot_phrase() {
  static const std::string p =
      R"(((?:(?:top|bottom|upper|lower|far|near)[ -](?:left|right)(?:[ -]hand)? (?:corner|edge)|(?:top|bottom|left|right|upper|lower|far|near)(?:[ -]hand)? (?:side|edge)|middle|centre|center))((?: of (?:it|the (?:[a-z-]+ ){0,2}(?:table|counter|worktop|shelf|surface|bench|desk|kitchenette|kitchen|lounge)))?))";
  return p;
}

/// An object said by its colour ("the red block", "the blue one", "the green bowl"): group 1 its
/// noun.
const std::string& object_phrase() {
  static const std::string p = R"(the (?:red|blue|yellow|green) (block|bowl|cube|box|brick|one))";
  return p;
}

/// The start of the sentence or clause `at` is in (after ".", "!", "?", ";" or a line break).
std::size_t clause_start(const std::string& s, std::size_t at) {
  const auto b = s.find_last_of(".!?;\n", at == 0 ? 0 : at - 1);
  return b == std::string::npos || at == 0 ? 0 : b + 1;
}

/// Markers of a correction before the words that replace what was said: "sorry, i mean", "no
/// wait,", "actually make that", "or rather", "i mean".
const std::string& correction_marker() {
  static const std::string m =
      R"((?:(?:sorry|oops|whoops|no wait|wait|correction|my mistake|my bad|no)[,:!]* *(?:(?:i mean|i meant|make (?:that|it)|rather|that should be|it should be|i should say)[,:]* *)?|(?:actually|or rather)[,]* *(?:(?:make (?:that|it)|i mean|i meant)[,:]* *)?|(?:i mean|i meant|make that)[,:]* *))";
  return m;
}

/// Corrections of a place or an object said just before: "put A on the top left corner - sorry,
/// i mean the top right corner", "on the left side of the counter - sorry, the right side of it
/// -", "on S of the counter, actually make that the bottom right corner", "the red block - sorry,
/// the blue one - on S". The correction replaces exactly the phrase before it (a spot keeps the
/// area it was of); where the phrase before is not of the correction's kind, the correction is
/// not understood.
std::string with_corrections(std::string s) {
  if (!contains_any(s, {"sorry", "oops", "wait", "correction", "mistake", "my bad", "actually",
                        "rather", "i mean", "i meant", "make that", "no,", "no "}))
    return s;
  // A corner said without its noun ("- sorry, top right", "..., sorry, the bottom left one"):
  // the corner; a side's direction alone ("- sorry, the right one", "..., no, left") after a
  // side: that side (were not understood).
  static const Regex bare_corner(
      R"(((?:,|;| -+|\.\.\.) *)" + correction_marker() +
      R"()((?:(?:on|onto|to|in|into|at) )?(?:the )?)((?:top|bottom|upper|lower)[ -](?:left|right))(?: one)?(?= *(?:-+ *[a-z]|[.,;!?\n]|$)))");
  s = rewritten(s, bare_corner, "$1$2$3 corner", {"top", "bottom", "upper", "lower"});
  static const Regex bare_side(
      R"(((?:,|;| -+|\.\.\.) *)" + correction_marker() +
      R"()((?:(?:on|onto|to|in|into|at) )?(?:the )?)(left|right|top|bottom)(?: one)?(?= *(?:-+ *[a-z]|[.,;!?\n]|$)))");
  for (int guard = 0; guard < 4; ++guard) {
    std::smatch m;
    if (!std::regex_search(s, m, bare_side)) break;
    static const Regex side_before(
        R"(\b(?:left|right|top|bottom) side(?: of (?:it|the [a-z]+(?: [a-z]+){0,2}))? *$)");
    if (!has(m.prefix().str(), side_before)) break;
    s = m.prefix().str() + m[1].str() + m[2].str() + m[3].str() + " side" + m.suffix().str();
  }
  static const Regex correction(R"((?:,|;| -+|\.\.\.) *)" + correction_marker() +
                                R"(((?:(?:on|onto|to|in|into|at|from|off) )?(?:(?:the )?)" +
                                spot_phrase() + "|" + object_phrase() +
                                R"()) *(?:-+ *(?=[a-z])|(?=[.,;!?\n]|$)))");
  static const Regex spot_at_end("(?:the )?" + spot_phrase() + " *$");
  static const Regex object_at_end(object_phrase() + " *$");
  static const Regex spot_alone("^(?:(?:on|onto|to|in|into|at|from|off) )?(?:the )?" +
                                spot_phrase() + "$");
  static const Regex object_alone("^" + object_phrase() + "$");
  for (int guard = 0; guard < 4; ++guard) {
    std::smatch m;
    if (!std::regex_search(s, m, correction)) break;
    const std::string before = m.prefix().str();
    std::string said = trimmed(m[1].str());
    std::smatch b, a;
    std::string replaced;
    bool done = false;
    // A correction of where an object comes from ("from S - sorry, from T") replaces only a
    // place said with "from" or "off" ("... to the middle - sorry, from the left side" names no
    // place to correct: left for with_unresolved_corrections; was the destination replaced,
    // silently). A correction without "from" replaces the place before it either way.
    const bool of_a_source = said.starts_with("from ") || said.starts_with("off ");
    const auto said_as_source = [&](const std::smatch& at_end) {
      const std::string lead = before.substr(0, static_cast<std::size_t>(at_end.position(0)));
      return lead.ends_with("from ") || lead.ends_with("off ");
    };
    if (std::regex_match(said, b, spot_alone) && std::regex_search(before, a, spot_at_end) &&
        (!of_a_source || said_as_source(a))) {
      // The spot of the correction, the area of the phrase it corrects unless it names its own.
      const std::string tail =
          b[2].str().empty() || b[2].str() == " of it" ? a[2].str() : b[2].str();
      replaced =
          before.substr(0, static_cast<std::size_t>(a.position(0))) + "the " + b[1].str() + tail;
      done = true;
    } else if (std::regex_match(said, b, object_alone) &&
               std::regex_search(before, a, object_at_end)) {
      const std::string was = a[1].str(), now = b[1].str();
      const bool bowl_was = was == "bowl", bowl_now = now == "bowl";
      if (was == "one" || now == "one" || bowl_was == bowl_now) {
        replaced = before.substr(0, static_cast<std::size_t>(a.position(0))) + said;
        done = true;
      }
    }
    // Not of the kind of the phrase before: left as it is, for with_unresolved_corrections.
    if (!done) return s;
    // A closing dash before a joiner ("... - sorry, the right side of it - and ..."): a space.
    std::string after = m.suffix().str();
    s = replaced +
        (after.empty() || after[0] == ' ' ||
                 std::string(".,;!?\n").find(after[0]) != std::string::npos
             ? ""
             : " ") +
        after;
  }
  return s;
}

/// "put the red bowl on the left side and the blue bowl on the right side - no wait, the other
/// way round (: red bowl right, blue bowl left)": the two places of the clause before swapped. A
/// restatement after a colon must agree with the swap (each object's place holds its words), else
/// the correction is not understood; so is one after a clause of other than two places.
std::string with_the_other_way_round(std::string s) {
  if (!contains_any(s, {"other way"})) return s;
  static const Regex reversal(
      R"((?:,|;| -+|\.\.\.) *(?:(?:no wait|wait|sorry|oops|whoops|actually|no|correction|my mistake)[,:!]* *)+(?:(?:make it|i mean|i meant) )?the other way (?:round|around)(?: *(?::|-+) *([^.;!?\n]*))? *)");
  static const Regex spot("(?:the )?" + spot_phrase());
  std::smatch m;
  if (!std::regex_search(s, m, reversal)) return s;
  const auto at = static_cast<std::size_t>(m.position(0));
  const auto start = clause_start(s, at);
  const std::string clause = s.substr(start, at - start);
  std::vector<std::pair<std::size_t, std::size_t>> spots;
  std::vector<std::string> names;
  for (RegexIterator it(clause.begin(), clause.end(), spot), e; it != e; ++it) {
    spots.emplace_back(it->position(0), it->length(0));
    names.push_back(it->str());
  }
  // Not resolved: left as it is, for with_unresolved_corrections.
  const auto refused = [&] { return s; };
  if (spots.size() != 2 || names[0] == names[1]) return refused();
  std::string swapped = clause.substr(0, spots[0].first) + names[1] +
                        clause.substr(spots[0].first + spots[0].second,
                                      spots[1].first - spots[0].first - spots[0].second) +
                        names[0] + clause.substr(spots[1].first + spots[1].second);
  if (m[1].matched && !trimmed(m[1].str()).empty()) {
    // Each piece of the restatement: an object by its colour and words of its place.
    static const Regex piece(
        R"(^(?:the )?(red|blue|yellow|green)(?: (?:block|bowl|cube|box|one))? *(?::|-+|->)? *(?:(?:on|onto|to|in|into|at|goes (?:on|to)) )?(?:the )?([a-z -]+?)$)");
    std::string rest = m[1].str();
    std::vector<std::string> pieces;
    static const Regex joiner(R"( *(?:,|;| and |, and ) *)");
    std::size_t from = 0;
    for (RegexIterator it(rest.begin(), rest.end(), joiner), e; it != e; ++it) {
      pieces.push_back(
          trimmed(rest.substr(from, static_cast<std::size_t>(it->position(0)) - from)));
      from = static_cast<std::size_t>(it->position(0) + it->length(0));
    }
    pieces.push_back(trimmed(rest.substr(from)));
    pieces.erase(std::remove(pieces.begin(), pieces.end(), std::string()), pieces.end());
    for (const auto& p : pieces) {
      std::smatch pm;
      if (!std::regex_match(p, pm, piece)) return refused();
      // The place the swapped clause gives the object: the first spot after its colour.
      const auto object_at = swapped.find(pm[1].str() + " ");
      if (object_at == std::string::npos) return refused();
      std::smatch sm;
      const std::string after = swapped.substr(object_at);
      if (!std::regex_search(after, sm, spot)) return refused();
      const std::string place = sm.str();
      std::istringstream words(pm[2].str());
      for (std::string w; words >> w;)
        if (w != "the" && place.find(w) == std::string::npos) return refused();
    }
  }
  return s.substr(0, start) + swapped + m.suffix().str();
}

/// A sentence or clause of an order that opens with a marker of a correction or an opener
/// ("Actually, put it on the middle.", "No, put the red block on S.", "put A on S - sorry, put it
/// on T"): the order said again, whose placement the reading takes as the last word on the
/// objects it places. At the start of the text the marker is dropped (it corrects nothing said
/// here); after an order, only where every object the new order names by its colour was named
/// before ("it" is the object just named): it then stands as a sentence of its own. An order that
/// names another object may mean it instead of the one before, or beside it: not understood.
std::string with_restated_orders(std::string s) {
  if (!contains_any(s, {"actually", "no", "sorry", "oops", "wait", "correction", "mistake",
                        "my bad", "scratch", "second thought"}))
    return s;
  static const Regex restated(
      R"((^|[.!?;\n] *|,? +-+ *|, *)(?:actually|no|no wait|wait|sorry|oops|whoops|correction|my mistake|my bad|scratch that|on second thought)(?:[,:!]+| -+) *(?:(?:actually|no|sorry|wait)[,:!]+ *)?(?=(?:(?:could|can|would|will) you )?(?:please )?(?:put|place|move|set|stack|take|bring|leave|keep|make|carry|drop|slide|shift|position|get|use)\b))");
  static const Regex colour(R"(\b(?:red|blue|yellow|green)\b)");
  std::string out;
  std::size_t done = 0;
  for (RegexIterator it(s.begin(), s.end(), restated), e; it != e; ++it) {
    const auto at = static_cast<std::size_t>(it->position(0));
    const auto after = at + static_cast<std::size_t>(it->length(0));
    if (at < done) continue;  // inside an order already marked
    const std::string before = s.substr(0, at);
    const bool first = trimmed(before).empty();
    if (!first) {
      const auto end = s.find_first_of(".!?;\n", after);
      const std::string clause = s.substr(after, end == std::string::npos ? end : end - after);
      bool named_before = true;
      for (RegexIterator c(clause.begin(), clause.end(), colour), ce; c != ce; ++c)
        named_before = named_before && has(before, Regex(R"(\b)" + c->str() + R"(\b)"));
      // The restated order must not collide with the rest: a spot the text gave before (to
      // another object: "put red on S and blue on T. actually, put red on T" was red on blue),
      // or an object placed before as one of a group ("put red and blue on the top corners.
      // actually, put red on the middle" placed red twice).
      static const Regex spot(
          R"(\b(?:(?:top|bottom) (?:left|right) corner|(?:top|bottom|left|right) side|middle)\b)");
      bool collides = false;
      if (std::smatch m; std::regex_search(clause, m, spot))
        collides = has(before, Regex(R"(\b)" + m.str() + R"(\b)"));
      for (RegexIterator c(clause.begin(), clause.end(), colour), ce; c != ce && !collides; ++c) {
        const std::string name = c->str();
        collides =
            has(before,
                Regex(R"(\b(?:red|blue|yellow|green)(?: block| one)?(?:,| and| or) (?:the )?)" +
                      name + R"(\b|\b)" + name +
                      R"((?: block| one)?(?:,| and| or) (?:the )?(?:red|blue|yellow|green)\b)"));
      }
      if (!named_before || collides) {
        // Not understood, naming the marker and its order (", no, move B there" was read
        // without "no", B added, silently).
        const auto lead = static_cast<std::size_t>((*it)[1].length());
        out += s.substr(done, at - done) + (*it)[1].str() +
               ungrounded_later(trimmed(s.substr(at + lead, after - at - lead) + clause));
        done = end == std::string::npos ? s.size() : end;
        continue;
      }
    }
    const std::string lead = (*it)[1].str();
    const bool sentence_start = first || lead.find_first_of(".!?;\n") != std::string::npos;
    out += s.substr(done, at - done) + (sentence_start ? lead : ". ");
    done = after;
  }
  return out + s.substr(done);
}

/// True when a sentence names an object, a colour, a spot, an object by a pronoun of an order or
/// has a verb of an order: it can place something.
bool names_something(const std::string& sentence) {
  static const Regex thing(
      R"(\b(?:red|blue|yellow|green|crimson|scarlet|azure|navy|golden|lemon|emerald|lime|colou?r|colou?red|[a-z]+-colou?red|blocks?|bowls?|cubes?|box|boxes|bricks?|pieces?|objects?|items?|towers?|stacks?|piles?|corners?|sides?|middle|centre|center|edges?|spots?|places?|positions?|where|them|they|both|each|all|others|rest|everything|anything|ones?|those|these)\b)");
  static const Regex order_it(
      R"(\b(?:put|move|place|set|stack|bring|take|leave|keep|swap|lift|carry|drop|get|pick|turn|slide|shift|push) it\b)");
  // A verb of an order in its base form ("then undo what was done earlier", "reverse what we
  // did yesterday"): an order that names nothing, not context.
  static const Regex order_verb(
      R"(\b(?:put|place|move|set|stack|build|make|undo|reverse|repeat|redo|restore|return|swap|switch|exchange|rearrange|arrange|sort|clear|tidy|bring|take|carry|pile|do|finish|continue)\b)");
  return has(sentence, thing) || has(sentence, order_it) || has(sentence, order_verb);
}

/// True when a sentence tells of the writer's circumstances: a subject of the writers or others
/// than the robots, a time of the story, a word of background.
bool tells_context(const std::string& sentence) {
  static const Regex narration(
      R"(\b(?:we|we're|we've|we'd|i'm|i've|i was|i had|somebody|someone|anybody|nobody|yesterday|yesterday's|today|tonight|this (?:morning|afternoon|evening|week)|earlier|last (?:time|run|night|week|session|trial|round)|background|context|fyi|by the way|annoying|unfortunately|got|was|were|is being|are being|has been|have been|had)\b)");
  return has(sentence, narration);
}

/// True when a sentence that names nothing (names_something, which the caller checks) is a remark
/// that can change no goal: it has no word of a place, an area or a room, of a robot, of an
/// action in any form, and no operator that could act on another sentence (negation, exception,
/// condition, time order, count, correction, quantity) — "the task is simple.", "hope your day is
/// going well!", "i am new to this system.", "the students will watch this demo.". Conservative by
/// design: "that is all for now." ("all"), "safety first." ("first") and "hi there!" ("there")
/// are not remarks.
bool is_remark(const std::string& sentence) {
  static const Regex world_or_operator(
      R"(\b(?:top|bottom|left|right|above|below|under|underneath|beneath|beside|next|between|across|opposite|near|far|there|here|table|tables|counter|counters|shelf|shelves|kitchen|kitchenette|living|lounge|room|rooms|floor|area|areas|robots?|arms?|mobile[a-z0-9]*|robot[0-9]+|hand|hands|handover|gripper|grippers|not|no|never|don't|dont|doesn't|didn't|won't|can't|cannot|shouldn't|mustn't|only|except|unless|if|instead|rather|again|twice|once|before|after|until|till|while|during|when|first|second|third|last|then|finally|later|reverse|undo|same|other|another|order|wait|sorry|actually|mean|cancel|scratch|forget|ignore|mind|stop|change|changed|swap|both|either|neither|nor|or|also|too|more|less|fewer|every|each|any|none|nothing|everything|anything|something|one|two|three|four|five|half|pairs?|[0-9]+|(?:put|plac|mov|set|stack|build|built|mak|made|pil|arrang|sort|clear|tidy|bring|brought|tak|took|carr|lift|drop|pick|push|slid|shift|switch|exchang|return|restor|leav|kept|keep|stay|fill|empt|gather|line|group|distribut|spread|rotat|turn|flip|hold|held|grab|fetch|transfer|deliver|hand|pass|load|unload|sit|sat|rest|stand|stood|lay|lie|end|belong)[a-z]*)\b)");
  // A piece without a word (the ")" after "(thanks in advance!") is no sentence.
  const bool has_word = std::any_of(sentence.begin(), sentence.end(),
                                    [](unsigned char c) { return std::isalpha(c) != 0; });
  return has_word && !has(sentence, world_or_operator);
}

/// The text without its sentences of context or digression: each names no object, colour, spot
/// or object by a pronoun of an order (names_something) and tells of the writer's circumstances
/// (tells_context) or is a remark (is_remark) — "we're resetting the table after yesterday's run,
/// which left a mess.", "quick context: we are testing ... between the two rooms", "until somebody
/// fixes it, let's keep the action on the right", "the task is simple.". A text of such sentences
/// alone is kept (not understood).
std::string without_context_sentences(const std::string& s) {
  static const Regex any_context(
      R"(\b(?:we|we're|we've|we'd|i'm|i've|i was|i had|somebody|someone|anybody|nobody|yesterday|yesterday's|today|tonight|morning|afternoon|evening|week|earlier|last|background|context|fyi|annoying|unfortunately|got|was|were|has been|have been|had)\b)");
  // A remark needs a second sentence to be dropped beside: a sentence end before the last one.
  const std::size_t last_end = s.find_last_not_of(".!? \n");
  const bool several_sentences = last_end != std::string::npos &&
                                 s.substr(0, last_end).find_first_of(".!?\n") != std::string::npos;
  if (!several_sentences && !has(s, any_context)) return s;
  std::string out;
  std::size_t start = 0;
  bool dropped = false;
  bool kept_any = false;
  while (start < s.size()) {
    std::size_t end = s.find_first_of(".!?\n", start);
    // A full stop inside a word ("e.g") or a number does not end a sentence.
    while (end != std::string::npos && s[end] == '.' && end + 1 < s.size() && s[end + 1] != ' ' &&
           s[end + 1] != '\n')
      end = s.find_first_of(".!?\n", end + 1);
    end = end == std::string::npos ? s.size() : end;
    std::size_t after = end;
    while (after < s.size() && std::string(".!? \n").find(s[after]) != std::string::npos &&
           (s[after] != '\n' || after == end))
      ++after;
    const std::string piece = s.substr(start, end - start);
    if (!trimmed(piece).empty() && !names_something(piece) &&
        (tells_context(piece) || is_remark(piece))) {
      dropped = true;
    } else {
      out += s.substr(start, after - start);
      kept_any = kept_any || !trimmed(piece).empty();
    }
    start = after;
  }
  if (!dropped || !kept_any) return s;
  return out;
}

/// Past narration: a sentence (or its first clause, before ", but ...") that tells what someone
/// did — a subject of the writers or others ("we", "i", "someone", "the robots", "robot2") and a
/// verb of placing in the past ("moved", "stacked", "left", "had put"; "put" and "set", which may
/// be present or past, with a singular subject or a time of the past), an intention that was not
/// carried out ("we were going to put ..."), a past state ("i had the green block there last
/// time"), or the passive of an object ("the red block was moved to the middle yesterday"). It
/// asks nothing (was an order, silently):
/// - with a time of the past ("yesterday", "last week", "earlier"), an intention or a past state,
///   it is context: dropped when another sentence asks something, not understood when none does;
///   what follows its ", but" is kept when it names something of the task ("..., but this time
///   put it on S"), else dropped with it ("..., but the robot broke");
/// - without one, it tells how things stand now ("someone left the green block in the bottom
///   left corner"): one object on a spot is rewritten as a statement of the present
///   ("currently the green block is on ..."), which the reading checks against the world
///   (resolve_present_state: dropped where true, not understood where false); any other
///   narration of the present (an object on another, several objects) is not understood.
std::string without_narration(const std::string& s) {
  static const Regex any_subject(
      R"(\b(?:we|i|someone|somebody|they|you|robots?|robot\d+|mobile\d+|he|she|team|colleague|was|were|got)\b)");
  if (!has(s, any_subject)) return s;
  static const std::string time =
      R"((?:yesterday|earlier(?: today| on)?|previously|before|last (?:time|night|week|session|run|trial|round|month|year|friday|monday)|this (?:morning|afternoon)|the other day|(?:a|an|one|two|three|a few|some) (?:minutes?|hours?|days?|weeks?|moment|while) ago))";
  static const std::string subject =
      R"((we|i|someone|somebody|they|you|the robots|the robot|the arms?|the mobile robot|robot\d+|mobile\d+|he|she|the (?:other )?team|my colleague|a colleague|the last (?:person|user|group|team)))";
  static const std::string adverb =
      R"((?:(?:also|just|already|then|previously|originally|first|accidentally|mistakenly|once) )?)";
  static const std::string past =
      R"((?:(?:had|have|has) )?(?:moved|placed|stacked|left|took|brought|carried|dropped|piled|arranged|positioned|built|shifted|swapped|switched|returned|lined up|knocked(?: over)?|stood|parked|pushed|slid|bumped|nudged|pulled))";
  static const std::string present_or_past = R"((?:(?:had|have|has) )?(?:put|set))";
  static const std::string intention =
      R"((?:was|were) (?:going|supposed|about) to|(?:had )?(?:wanted|tried|planned|meant|intended) to)";
  static const Regex narration(
      "^((?:(?:so|and|well|ok|okay|also|fyi|oh),? )?(?:" + time + ",? )?" + subject + " " + adverb +
      R"((?:()" + past + ")|(" + present_or_past + ")|(" + intention +
      R"()|(had) (?:the|a|an|all|both|every|each|two|three|four|one))\b[^]*)$)");
  static const Regex passive(
      "^((?:(?:so|and|well|ok|okay|also|fyi|oh),? )?(?:" + time +
      R"(,? )?the (?:red|blue|yellow|green) (?:block|bowl|cube|one) (?:was|got|had been) (?:moved|put|placed|stacked|left|taken|brought|carried|dropped|set|shifted|knocked|positioned|pushed|slid|bumped|nudged|pulled)\b[^]*)$)");
  static const Regex time_word(R"(\b)" + time + R"(\b)");
  static const Regex singular(
      R"(^(?:someone|somebody|the robot|the mobile robot|robot\d+|mobile\d+|he|she|my colleague|a colleague|the (?:other )?team|the last (?:person|user|group|team))$)");
  static const Regex connector(
      R"(,? (?:but|and so|so|and now|and this time|now|this time|and then|then) )");
  static const Regex rest_opening(
      R"(^(?:(?:this time|now|today|instead|for today|then|please),? )+)");
  // One object on a spot: a statement of the present, which resolve_present_state checks.
  static const Regex one_on_a_spot(
      R"((?:^|,? )(?:(?:so|and|well|ok|okay|also|fyi|oh),? )?(?:[a-z0-9]+ ){0,3}?(the (?:red|blue|yellow|green) (?:block|bowl)) (?:(?:was|got|had been) [a-z]+ )?(?:(?:over|down|back) )?(?:on|onto|to|in|into|at) the ((?:top|bottom) (?:left|right) corner|(?:top|bottom|left|right) side|middle|centre|center)((?: of the (?:living room table|kitchen counter|table|counter))?)$)");
  struct Piece {
    std::string text, end;  // the sentence and what ends it
  };
  std::vector<Piece> pieces;
  for (std::size_t start = 0; start < s.size();) {
    std::size_t end = s.find_first_of(".!?;\n", start);
    while (end != std::string::npos && s[end] == '.' && end + 1 < s.size() && s[end + 1] != ' ' &&
           s[end + 1] != '\n')
      end = s.find_first_of(".!?;\n", end + 1);
    end = end == std::string::npos ? s.size() : end;
    std::size_t after = end;
    while (after < s.size() && std::string(".!?; \n").find(s[after]) != std::string::npos) ++after;
    pieces.push_back({s.substr(start, end - start), s.substr(end, after - end)});
    start = after;
  }
  bool changed = false;
  std::vector<std::string> context;  // the narration clauses dropped as context
  static const Regex object(R"(\bthe (?:red|blue|yellow|green) (?:block|bowl)\b)");
  static const Regex first_it(R"(^([^.;]*?)\bit\b(?!'))");
  // The one object of the narration just dropped, for an "it" of the sentence after it ("Earlier
  // i moved the red block to S. Now move it to T.": the red block), where no object comes first.
  std::string dropped_object;
  for (auto& piece : pieces) {
    const std::string sentence = trimmed(piece.text);
    std::smatch m;
    const bool active = std::regex_match(sentence, m, narration);
    std::smatch pm;
    if (!active && !std::regex_match(sentence, pm, passive)) {
      if (std::smatch i; !dropped_object.empty() && !sentence.empty() &&
                         std::regex_search(piece.text, i, first_it) && !has(i[1].str(), object))
        piece.text = i[1].str() + dropped_object + i.suffix().str();
      if (!sentence.empty()) dropped_object.clear();
      continue;
    }
    dropped_object.clear();
    // The narration's clause, and what follows its ", but ...".
    std::string clause = sentence, rest;
    if (std::smatch c; std::regex_search(sentence, c, connector)) {
      clause = c.prefix().str();
      rest = std::regex_replace(c.suffix().str(), rest_opening, "");
    }
    const bool timed = has(clause, time_word);
    if (active && m[4].matched && !timed && !std::regex_match(m[2].str(), singular)) continue;
    // "we left the blue block where it is": it stays, which asks nothing either.
    static const Regex stays(
        R"(\b(?:where (?:it|they) (?:is|are|was|were|stands?|stood)|in place|alone|untouched|as (?:it|they) (?:is|are|was|were))\b)");
    const bool is_context =
        timed || (active && (m[5].matched || m[6].matched)) || has(clause, stays);
    std::string kept = !rest.empty() && names_something(rest) ? rest : "";
    // "it" after ", but" is the one object the narration names ("..., but this time put it on
    // S", "i had the green block there, but this time it stays put").
    RegexIterator named(clause.begin(), clause.end(), object);
    const std::string one_object = std::distance(named, RegexIterator()) == 1 ? named->str() : "";
    if (!kept.empty() && !one_object.empty())
      kept = std::regex_replace(kept, first_it, "$1" + one_object,
                                std::regex_constants::format_first_only);
    changed = true;
    if (is_context) {
      context.push_back(clause);
      piece.text = kept;
      if (kept.empty()) dropped_object = one_object;
      continue;
    }
    std::smatch o;
    if (std::regex_search(clause, o, one_on_a_spot)) {
      piece.text = "currently " + o[1].str() + " is on the " + o[2].str() + o[3].str() +
                   (kept.empty() ? "" : ". " + kept);
    } else {
      piece.text = ungrounded_later(clause) + (kept.empty() ? "" : ", " + kept);
    }
  }
  if (!changed) return s;
  // Nothing else asks anything: the narration is not understood.
  bool asks = false;
  for (const auto& piece : pieces) asks = asks || names_something(piece.text);
  if (!asks && !context.empty()) return ungrounded_later(context.front());
  std::string out;
  for (const auto& piece : pieces) {
    if (trimmed(piece.text).empty()) continue;
    out += piece.text + (piece.end.empty() ? "" : piece.end);
  }
  return out;
}

/// A first line of a title ("Task: ...", "Title - ...", "Experiment 3: ...") before a line that
/// heads the goal ("Goal state: ...", "Target: ...", "Objective: ..."): the goal line says the
/// task; the title (a summary in other words) is dropped.
std::string without_title_line(const std::string& s) {
  const auto nl = s.find('\n');
  if (nl == std::string::npos) return s;
  static const Regex title(
      R"(^ *(?:task|title|name|subject|experiment|trial|exercise|job|run|test)(?: (?:name|no\.?|number|#)?\s*[0-9a-z]{0,3})? *(?::|-+) *[^\n]*$)");
  static const Regex goal_line(
      R"((?:^|\n) *(?:(?:the )?(?:goal|target|final|desired|end|expected|required)(?: (?:state|arrangement|configuration|layout|result|picture|setup|positions))?|objective|outcome|result) *(?::|-+))");
  const std::string first = s.substr(0, nl);
  const std::string rest = s.substr(nl + 1);
  static const Regex own_goal(R"((?:goal|target|objective)\b)");
  if (!std::regex_match(first, title) || has(first, own_goal) || !has(rest, goal_line)) return s;
  return rest;
}

/// Leading sentences that only announce a task and ask nothing ("Next setup, please.", "New
/// task!", "Another round.", "Here is the next one.", "Task two, please."): every word is one of
/// a closed set of words of tasks, their numbers and fillers, at least one of them a noun of a
/// task or a word of the next one, and no word names an object, a colour or a place. Dropped
/// when an instruction follows (was not understood, "setup"). A colon ends no such sentence (a
/// head before its body is the parser's).
std::string without_task_openers(const std::string& s) {
  static const std::set<std::string> anchors{
      "next",        "new",   "another", "fresh",    "task",       "tasks",         "setup",
      "set-up",      "round", "scene",   "exercise", "job",        "puzzle",        "challenge",
      "problem",     "trial", "episode", "stage",    "assignment", "configuration", "layout",
      "arrangement", "part",  "step",    "level",    "scenario"};
  static const std::set<std::string> fillers{
      "please", "the",    "a",       "an",    "our",      "your",  "this",   "that",    "is",
      "it's",   "here",   "we",      "go",    "goes",     "ok",    "okay",   "alright", "right",
      "so",     "now",    "then",    "time",  "for",      "up",    "number", "no",      "one",
      "two",    "three",  "four",    "five",  "six",      "seven", "eight",  "nine",    "ten",
      "first",  "second", "third",   "last",  "final",    "and",   "let's",  "start",   "begin",
      "with",   "hi",     "hello",   "hey",   "everyone", "team",  "robots", "coming",  "on",
      "next",   "of",     "today's", "today", "another",  "set",   "thanks", "cheers"};
  static const Regex sentence(R"(^ *([a-z0-9'#, -]+?) *[.!]+ +(?=[a-z]))");
  static const Regex word(R"([a-z0-9'#-]+)");
  std::string out = s;
  // Leading sentences of fillers alone ("Hello team.") are passed over (later rewrites drop
  // those that greet), kept as they are.
  std::string kept;
  for (std::smatch m; std::regex_search(out, m, sentence);) {
    const std::string words = m[1].str();
    bool anchored = false, other = false;
    for (RegexIterator it(words.begin(), words.end(), word), e; it != e; ++it) {
      const std::string w = it->str();
      const bool number = std::all_of(w.begin(), w.end(), [](char c) {
        return std::isdigit(static_cast<unsigned char>(c)) || c == '#';
      });
      if (anchors.count(w))
        anchored = true;
      else if (!fillers.count(w) && !number)
        other = true;
    }
    if (other) break;
    if (!anchored) kept += m.str();
    out = m.suffix().str();
  }
  return kept + out;
}

/// Time order said as a clause that asks nothing itself: "before you build anything, A" (A),
/// "before any block goes into the green bowl, move that bowl to S" (move the green bowl to S),
/// "once both are down, A" / "once they are in place, A" (then A).
std::string with_time_clauses(std::string s) {
  if (!contains_any(s, {"before", "once", "when", "after"})) return s;
  static const Rewrite before_anything{
      Regex(
          R"((^|[.;:!?\n] *)(?:but )?before (?:you|we|they|the robots?) (?:build|start|begin|do|make|stack|move|touch|place|put|arrange|go on)(?: (?:anything|any of (?:this|that|it)|anything else|the rest))?(?: at all)?(?: else)?,? *)"),
      "$1",
      {"before"}};
  s = rewritten(s, before_anything);
  // "before any block goes into the green bowl, move that bowl to S": the clause only says when;
  // "that bowl" of its main clause is the bowl it names.
  static const Regex before_any(
      R"((^|[.;:!?\n] *)before (?:any|a|anything|any of the|one of the) ?(?:blocks?|cubes?|bowls?|objects?)? (?:goes|go|is put|gets put|is placed|gets placed|lands|is set|is dropped) (?:into|in|on|onto|on top of) (the (?:red|blue|yellow|green) (block|bowl|cube|box)),? *)");
  std::smatch m;
  if (search(s, m, before_any, {"before"})) {
    std::string main = m.suffix().str();
    const auto end = main.find_first_of(".;!?\n");
    std::string clause = main.substr(0, end);
    const std::string rest = end == std::string::npos ? "" : main.substr(end);
    const Regex that_noun(R"(\bthat )" + m[3].str() + R"(\b)");
    clause = std::regex_replace(clause, that_noun, m[2].str());
    s = m.prefix().str() + m[1].str() + clause + rest;
  }
  // "once both are down, A", "when they are in place, A", "after both of them are placed, A":
  // the objects just placed; then A.
  static const Rewrite once_placed{
      Regex(
          R"((^|[.;:!?\n] *|,? )(?:once|when|after|as soon as) (?:both|both of them|they|they're|all|all of them|the two|the two of them|those|these|those two|these two|all three|the three|that|this|it|that one)(?: are| is| have been| has been|'s| both are| are both| are all)? (?:down|done|placed|in place|there|set|set down|positioned|finished|in position|put down|on the table)(?: (?:then|now))?, *)"),
      "$1then ",
      {"once", "when", "after", "as soon"}};
  s = rewritten(s, once_placed);
  return s;
}

/// A purpose the places already say: "move A to S, so that the middle is free" (A's place is
/// S), and a later "that freed-up spot" the spot it names.
std::string without_said_purposes(std::string s) {
  if (!contains_any(s, {"so that", "so the", "in order"})) return s;
  static const Regex purpose(
      R"(,? (?:so that|so|in order that) (?:the )?)" + spot_phrase() +
      R"( (?:is|are|stays|remains|will be|becomes|gets|can be|would be) (?:left )?(?:free|clear|empty|open|available|vacant|cleared|freed|freed up|emptied|uncovered)(?= *(?:[.;!?,\n]|$)))");
  static const Regex destination(R"(\b(?:to|onto|on|in|into|at) the\b)");
  std::smatch m;
  if (!search(s, m, purpose, {"so"})) return s;
  const std::string before = m.prefix().str();
  const std::string clause = before.substr(clause_start(before, before.size()));
  if (!has(clause, destination)) return s;
  const std::string spot = "the " + m[1].str() + m[2].str();
  std::string after = m.suffix().str();
  // A later "there" may be the freed spot or the place just said ("..., so the right side is
  // clear, and put the blue block there"): left for with_unresolved_corrections, which refuses
  // the purpose (was the place just said, silently).
  static const Regex there(R"(\bthere\b)");
  if (has(after, there)) return s;
  static const Regex freed(
      R"(\b(?:that|the|this) (?:freed-up|freed up|freed|now-free|now free|free|cleared|emptied|vacated|empty)(?: (?:middle|centre|center|corner|side|edge))? (?:spot|place|position|square|space|middle|centre|center|corner|side|edge)\b)");
  after = std::regex_replace(after, freed, spot);
  return before + after;
}

}  // namespace

std::string with_unresolved_corrections(std::string s) {
  // Phrases without_discourse found not understood (ungrounded_later), now marked ungrounded.
  if (s.find('\x03') != std::string::npos) {
    static const Regex later(R"(\x03 *([^\x03\x04]*?) *\x04)");
    s = replaced_each(s, later, [](const std::smatch& m) { return ungrounded(m[1].str()); });
  }
  // A marker of a correction that without_discourse could not resolve ("..., i mean the one over
  // there", "- sorry, the other one", "no wait, the other way round" after a clause of three
  // places): not understood, naming the phrase, rather than read without it (the later rewrites
  // drop some of these words, and the grammar reads the rest silently).
  static const Regex left_marker(
      R"((?:,|;| -+|\.\.\.) *(?:(?:sorry|oops|whoops|no wait|my mistake|my bad|correction)[,:!]* *(?:(?:i mean|i meant|make (?:that|it)|rather)\b)?|(?:actually,? )?(?:make that|i mean|i meant)\b|or rather\b|(?:no,? )?wait,|actually,)[^.;!?\n]*)");
  if (contains_any(s, {"sorry", "oops", "wait", "mistake", "my bad", "correction", "make that",
                       "i mean", "rather", "actually,"}))
    s = replaced_each(s, left_marker, [](const std::smatch& m) { return ungrounded(m.str()); });
  // A purpose of a free spot left by without_discourse, the clause giving its object no place of
  // its own ("move the red block so that the middle is free": was the red block on the middle,
  // silently): not understood.
  static const Regex unsaid_purpose(
      R"(,? (?:so that|so|in order that) (?:the )?)" + spot_phrase() +
      R"( (?:is|are|stays|remains|will be|becomes|gets|can be|would be) (?:left )?(?:free|clear|empty|open|available|vacant|cleared|freed|freed up|emptied|uncovered)\b)");
  if (contains_any(s, {"so"}))
    s = replaced_each(s, unsaid_purpose, [](const std::smatch& m) { return ungrounded(m.str()); });
  return s;
}

std::string without_discourse(std::string s) {
  s = without_title_line(s);
  s = without_task_openers(s);
  s = without_context_sentences(s);
  s = without_narration(s);
  s = with_corrections(s);
  s = with_the_other_way_round(s);
  s = with_restated_orders(s);
  s = with_time_clauses(s);
  s = without_said_purposes(s);
  return s;
}

}  // namespace lipbench::llm::reference::reading
