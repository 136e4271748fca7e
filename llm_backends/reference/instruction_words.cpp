// The world-independent pass of the reference model's reading (normalize_instruction in
// instruction.h): words looked up in the lexicon, place words and sequence words made canonical,
// clauses introduced by after/once reordered.

#include <algorithm>
#include <cstring>
#include <set>

#include "llm_backends/reference/instruction.h"
#include "llm_backends/reference/instruction_parts.h"
#include "util/regex.h"

namespace lipbench::llm::reference {

using namespace reading;

std::string reading::spelled_list(const std::vector<std::string>& colours,
                                  const std::string& kind) {
  std::string out;
  for (std::size_t i = 0; i < colours.size(); ++i) {
    out += (i == 0                    ? ""
            : i + 1 == colours.size() ? " and "
                                      : ", ") +
           ("the " + colours[i] + " " + kind);
  }
  return out;
}

namespace {

/// Lists of place words that share their head ("the left and right sides", "the top left and
/// bottom right corners"), one place each, before place_words() reads the places.
const std::vector<Rewrite>& split_place_lists() {
  static const std::vector<Rewrite> table{
      // "the left and right sides", "the top left and bottom right corners": one place
      // each.
      {Regex(R"(\b(top|bottom|left|right) and (?:the )?(top|bottom|left|right) (side|edge)s\b)"),
       "$1 $3 and the $2 $3",
       {" sides", " edges"}},
      {Regex(
           R"(\b((?:top|bottom|upper|lower)[ -](?:left|right)) and (?:the )?((?:top|bottom|upper|lower)[ -](?:left|right)) (corner)s\b)"),
       "$1 $3 and the $2 $3",
       {" corners"}},
  };
  return table;
}

/// The rest of a clause that only says who carries: words up to the clause's end, none an
/// object, a place, a pronoun of objects or an order ("for whatever is needed", "with the
/// mobile robots", "for any that are in the living room").
const std::string kCarrierTail =
    R"((?:(?! (?:to|put|place|set|move|stack|carry|bring|take|pick|red|blue|yellow|green|blocks?|bowls?|ones?|it|them|they|everything|corners?|sides?|middle|top|bottom|left|right|handover|table|counter)\b) [^ .;,]+)*(?= *(?:$|[.;,])))";

/// What frames an instruction rather than says it, on the lower-case text before the lexical
/// pass: list markers of steps ("1.", "(2)", "3)", "step 4:", "- "), questions and exclamations
/// as sentences, polite and indirect openers ("could you please", "would you mind", "go ahead
/// and", "let's", "I'd like you to", "your task is to"), openers of the final scene ("at the end",
/// "when you are done"), closings ("that's all", "thanks"), contractions of "is"/"are" with
/// "not", and "first" said after its clause.
const std::vector<Rewrite>& framing_words() {
  static const std::
      vector<Rewrite>
          table{
              // Questions that close an order ("..., is that clear?", "ok?", "can you do that?")
              // ask
              // for nothing more.
              {Regex(
                   R"((^|[.;:!?] *)(?:(?:is|was) (?:that|this|it) (?:clear|ok|okay|alright|all right|understood|fine|possible)|does (?:that|this) make sense|(?:got|get) (?:it|that)|ok|okay|alright|all right|understood|clear|(?:can|could|will|would) you do (?:that|this|it)(?: for me)?)(?: please)? *\?+)"),
               "$1.",
               {"?"}},
              // A question about the scene ("is the blue block on the middle?", "where does the red
              // block go?") orders nothing: marked, it is dropped beside orders (without_questions)
              // and
              // is not understood alone; "have the green block on S?" is a causative order. A
              // request
              // said as a question ("could you put ...?", "do you mind putting ...?", "is it
              // possible
              // to put ...?", "how about putting ...?") is one of the openers below.
              {Regex(
                   R"((^|[.;:!?] *)((?:(?:(?:is|are|was|were|does|do|did|has|had)(?:n't)?|have(?:n't)?(?= (?:you|we|they|i)\b| [^.;:!?]*\bbeen\b))(?! (?:it possible|it (?:ok|okay|fine|alright|all right) if|there any chance|you (?:mind|think you|able)|you want to|we)\b)|where|what(?! about\b)|which|why|who|whose|when|how(?! about\b)) [^.;:!?]*?) *(?=\?))"),
               "$1\x01$2\x02",
               {"?"}},
              {Regex(R"([?!]+)"), ".", {"?", "!"}},
              // List markers at the start of the text or of a sentence: "1. put ...", "(2) place
              // ...",
              // "3) stack ...", "step 4: move ...", "- put ...".
              {Regex(
                   R"((^|[.;:] *)\s*(?:(?:step|stage) (?:[0-9]+|one|two|three|four|five|six)[.:)]?|\(?[0-9]+[.):]|\([0-9]+\)|\(?[a-f]\)|[-*\xe2\x80\xa2]+) +)"),
               "$1 ",
               {"step", "stage", "1", "2", "3", "4", "5", "6", "7", "8", "9", ")", "-", "*",
                "\xe2\x80\xa2"}},
              {Regex(R"(\b(is|are|was|were)n't\b)"), "$1 not", {"n't"}},
              // "the corner straight above it": directly.
              {Regex(R"(\bstraight (?=above|below|beneath|under|across|opposite|over|to the)\b)"),
               "directly ",
               {"straight "}},
              // Closings that ask for nothing, at the end of a clause: "..., that's all", "thanks."
              // ("the corner that is all the way to the right" is no closing).
              {Regex(
                   R"((?:,|-+| -)? *\b(?:that's all|that is all|that's it|that is it|thanks|thank you|cheers)(?: very much)?\b(?: *[.;]| *$|(?= *,)))"),
               ".",
               {"all", "that's it", "that is it", "thank", "cheers"}},
              // Polite and indirect openers of a clause: what follows is the order.
              {Regex(
                   R"((^|[.;:,] *|\b(?:and|then) )(?:please |kindly |now |ok,? |okay,? |so,? )*(?:(?:could|can|would|will) you(?: please| kindly)?(?: mind| be so kind as to| be able to)?|do you mind|do you think you (?:could|can)(?: please)?|(?:is|would) it (?:be )?possible (?:for you )?to|(?:is|would) it (?:be )?(?:ok|okay|fine|alright|all right) if you|are you able to|is there any chance (?:that )?you (?:could|can)|how about|(?:i'd|i would|we'd|we would) like (?:you|it if you) to|i (?:want|need) you to|we (?:want|need) you to|you (?:should|need to|must|have to|are to|will need to)|go ahead and|let's|let us|(?:your|the) (?:job|task|goal|mission|assignment) (?:is|will be) to|(?:your|the) (?:job|task|goal|mission|assignment):|try to|be sure to|remember to|don't forget to|do not forget to|i'd like to ask you to|i'm asking you to|please) )"),
               "$1",
               {"you", "possible", "how about", "go ahead", "let", "job", "task", "goal", "mission",
                "assignment", "try to", "sure to", "remember", "forget", "please"}},
              // Openers of the final scene: "at the end, the red block should be ...", "when you
              // are
              // done, ...", "once finished, ...".
              {Regex(
                   R"((^|[.;:] *)(?:at the end|in the end|by the end|at the finish|ultimately|eventually|when (?:you are|you're|you have|you've|it is|it's|everything is) (?:done|finished|through|complete)|once (?:you are|you're|you have|you've|it is|it's|everything is) (?:done|finished|through|complete)|when (?:done|finished)|once (?:done|finished))(?: (?:with|of) (?:this|it|the task|everything|all this))?,? (?!(?:of|with)\b))"),
               "$1",
               {"end", "finish", "ultimately", "eventually", "done", "through", "complete"}},
              // "put the bowl on the top side first, and then ...": "first" after its clause orders
              // nothing the order of the text does not.
              {Regex(
                   R"(\b(sides?|corners?|middle|centre|center|edges?|table|counter|bowl|it|them|there) (?:first|firstly|first of all|to begin with|to start with)(?=(?:,? and then|,? then|,? and|,|;|\.| *$)))"),
               "$1",
               {"first", "to begin", "to start"}},
          };
  return table;
}

/// Place words and spellings (upper/lower, edge, centre, onto, ...), applied in order after the
/// lexical pass.
const std::vector<Rewrite>& place_words() {
  static const std::vector<Rewrite> table{
      // "the upper left-hand corner", "the two right-hand corners": the corner of that
      // side.
      {Regex(R"(\b(left|right)-hand (corners?)\b)"), "$1 $2", {"-hand"}},
      // Counts as digits: "all 4 blocks", "2 different corners", "a 3-level tower".
      {Regex(R"(\b1(?=[ -][a-z]))"), "one", {"1"}},
      {Regex(R"(\b2(?=[ -][a-z]))"), "two", {"2"}},
      {Regex(R"(\b3(?=[ -][a-z]))"), "three", {"3"}},
      {Regex(R"(\b4(?=[ -][a-z]))"), "four", {"4"}},
      // "the bottom corner other than the bottom right one": the one that is not it.
      {Regex(
           R"(\bthe (top|bottom|left|right) (corner|side) (?:other than|apart from|besides|except|but not|different from) the )"),
       "the $1 $2 that is not the ",
       {"other than", "apart from", "besides", "except", "but not", "different from"}},
      // Contractions of "is" in relative clauses: "the block that's on the left side".
      {Regex(R"(\b(that|which|what|whatever|whichever|it|one)'s\b)"), "$1 is", {"'s"}},
      // A particle of a verb of placing before its object ("drop off the red block at S",
      // "set
      // down the blocks on S"): after it, where the grammar reads it ("drop the red block
      // off
      // at S" read; "drop off ..." was not understood).
      {Regex(
           R"(\b(drop|set|put|lay|place|plop|plonk|leave) (?:off|down) (?=(?:the|it|them|both|all|each|every|red|blue|yellow|green)\b))"),
       "$1 ",
       {" off ", " down "}},
      // "the blue block's staying where it is": "is" after an object (not a possessive).
      {Regex(
           R"(\b(block|bowl|cube)'s (?=(?:staying|remaining|going|sitting|standing|resting|lying|fine|already|supposed to|meant to|to stay|to go|to be|not)\b))"),
       "$1 is ",
       {"'s "}},
      {Regex(R"(\b(anticlockwise|counter clockwise|counter-clockwise|widdershins)\b)"),
       "counterclockwise",
       {"anticlockwise", "counter"}},
      // Compass points as seen on the table's plan (north is the far side) and -most forms.
      {Regex(R"(\b(?:north|northern)[- ]?(?:west|western)\b)"), "top left", {"north"}},
      {Regex(R"(\b(?:north|northern)[- ]?(?:east|eastern)\b)"), "top right", {"north"}},
      {Regex(R"(\b(?:south|southern)[- ]?(?:west|western)\b)"), "bottom left", {"south"}},
      {Regex(R"(\b(?:south|southern)[- ]?(?:east|eastern)\b)"), "bottom right", {"south"}},
      {Regex(R"(\b(?:north|northern|northmost)\b)"), "top", {"north"}},
      {Regex(R"(\b(?:south|southern|southmost)\b)"), "bottom", {"south"}},
      {Regex(R"(\b(?:west|western|westmost|leftmost|left-most)\b)"),
       "left",
       {"west", "leftmost", "left-most"}},
      {Regex(R"(\b(?:east|eastern|eastmost|rightmost|right-most)\b)"),
       "right",
       {"east", "rightmost", "right-most"}},
      // A move by one spot in a direction: "one place to the left", "a square up".
      {Regex(
           R"(\b(?:one|a|1|a single) (?:spot|place|position|square|step|space|cell)(?: over)? (?:to the |towards the |in the direction of the )?(left|right|up|down|upward|upwards|downward|downwards|forward|forwards|back|backward|backwards)\b)"),
       "one step $1",
       {"one ", "a ", "1 "}},
      {Regex(R"(\bcolou?r(ed|s)?\b)"), "colour$1", {"colo"}},
      // "the very right corner", "the extreme left corner" with nothing after it that says
      // which: the writer means one corner of the two on that side, which the text does not
      // tell (was the model's choice of the two, silently). An apposition or relative after
      // it
      // ("..., the one across the table from robot1") is read as before. ("the far left
      // corner" is the top one, as before.)
      {Regex(
           R"(\bthe (very|extreme|outermost) (left|right|top|bottom) corner\b(?!,? (?:the one|the corner|that|which|other than|across|opposite|diagonally|nearest|closest|farthest|furthest|next|beside|by|near|away|from|of|on|at)\b))"),
       "\x01the $1-$2 corner\x02",
       {"extreme ", "very ", "outermost "}},
      // "the far right corner", "the far-left corners": the corners on the far side of the
      // table, the top ones (was "the right corner", one of two, chosen silently).
      {Regex(R"(\b(?:far|back|rear) (left|right) (corners?)\b)"),
       "top $1 $2",
       {"far ", "back ", "rear "}},
      {Regex(R"(\b(?:far|extreme|very) (left|right)\b)"), "$1", {"far ", "extreme ", "very "}},
      // "the right corner", "the top corner" with nothing after it that says which: one
      // of the two corners on that side, which the text does not tell (was one of them,
      // chosen silently): not understood. "a right corner" is either of the two.
      {Regex(
           R"(\bthe (left|right|top|bottom) corner\b(?!,? (?:the one|the corner|that|which|other than|across|opposite|diagonally|nearest|closest|farthest|furthest|next|beside|by|near|away|from|of|on|at)\b))"),
       "\x01the $1-side corner\x02",
       {" corner"}},
      {Regex(
           R"(\b(?:an?|one of the) (left|right|top|bottom)(?:-hand)? (?:corner|corners)\b(?!,? (?:the one|the corner|that|which|other than|across|opposite|diagonally|nearest|closest|farthest|furthest|next|beside|by|near|away|from|of|on|at)\b))"),
       "either of the two $1 corners",
       {" corner"}},
      // "a two-block tower": a tower (its count is in its levels; "two" is no count of
      // corners).
      {Regex(
           R"(\b(?:two|three|four|2|3|4)[- ](?:block|cube|box|level|storey|story|tier|piece|high) (tower|stack|pile|heap)\b)"),
       "$1",
       {"-", "two ", "three ", "four "}},
      // "a tower of two blocks": a tower, as "a two-block tower" ("two" counts no corners).
      {Regex(
           R"(\b(tower|stack|pile|heap) of (?:two|three|four|2|3|4) (?:blocks|cubes|boxes|bricks|pieces|levels)\b)"),
       "$1",
       {" of two", " of three", " of four", " of 2", " of 3", " of 4"}},
      // "the opposite side from X": the side opposite X.
      {Regex(R"(\bthe opposite (side|corner|spot) (?:from|to) )"),
       "the $1 opposite ",
       {"opposite "}},
      {Regex(R"(\bback (to|in|into|on|onto|at|where)\b)"), "$1", {"back "}},
      {Regex(
           R"(,? (?:in any order|in whatever order|in no particular order|in any sequence|in either order|either way round|either way around|whichever way round|in either arrangement)\b)"),
       "",
       {" order", " sequence", " round", " around", " arrangement"}},
      // "; the order does not matter", ", it doesn't matter which order": what "in any
      // order"
      // says.
      {Regex(
           R"([,;] (?:and )?(?:(?:the )?(?:order|sequence|arrangement) (?:does not|doesn't|do not|don't|need not|needn't|will not|won't) matter|(?:it )?(?:does not|doesn't) matter (?:in )?(?:which|what) (?:order|way round|sequence))\b)"),
       "",
       {"matter"}},
      // "whichever bottom corner is not the bottom right one": the corner that is not it.
      {Regex(R"(\bwhichever ((?:[a-z]+ )?(?:corner|side|spot|block|bowl)s?) (is|are)\b)"),
       "the $1 that $2",
       {"whichever "}},
      // A fronted exception: "except for the green block, stack the blocks ..." -> "stack
      // all
      // the blocks except the green block ...".
      {Regex(
           R"((^|[.;] )(?:except for|except|apart from|other than|besides|excluding|with the exception of|but for|leaving out|leaving aside|setting aside) (the (?:red|blue|yellow|green) (?:block|one)),? ([a-z]+) (?:all )?(?:of )?the (?:other )?blocks\b)"),
       "$1$3 all the blocks except $2",
       {"except", "apart", "other than", "besides", "excluding", "but for", "leaving", "setting"}},
      // "using all four blocks, build a tower: ..." -> "build a tower: ...": the levels
      // name
      // the
      // blocks (also "use all 4 blocks to build ...", "with all the blocks, make ...").
      {Regex(
           R"(\b(?:using|with|from|use|take) (?:all )?(?:of )?(?:the )?(?:four |4 )?blocks,? (?:to )?(build|make|stack|pile|erect|assemble|form|construct)\b)"),
       "$1",
       {"using", "with", "from", "use", "take"}},
      {Regex(R"(\b(?:top|upper|far)most\b)"), "top", {"most"}},
      {Regex(R"(\b(?:bottom|lower|near)most\b)"), "bottom", {"most"}},
      // Before far/near/front name the top and bottom of the table: relations to a landmark
      // ("in front of the green block" is the spot nearer the bottom, "near the bowl"
      // beside
      // it, "far from the bowl" the spot farthest from it).
      {Regex(R"(\bin front of\b)"), "below", {"front of"}},
      {Regex(R"(\bnear(?: to)? (the|it|them|that)\b)"), "next to $1", {"near"}},
      {Regex(R"(\bfar (?:away )?from\b)"), "farthest from", {"far "}},
      {Regex(R"(\b(upper|far|rear|back)\b)"), "top", {"upper", "far", "rear", "back"}},
      {Regex(R"(\b(lower|near|front)\b)"), "bottom", {"lower", "near", "front"}},
      {Regex(R"(\b(top|bottom)-(left|right)\b)"), "$1 $2", {"top-", "bottom-"}},
      {Regex(R"(\b(left|right) (top|bottom)\b)"),
       "$2 $1",
       {"left top", "left bottom", "right top", "right bottom"}},
      {Regex(R"(\b(top|bottom) (left|right) (edge|corners?|angle|spot|end)\b)"),
       "$1 $2 corner",
       {"top left", "top right", "bottom left", "bottom right"}},
      {Regex(R"(\b(top|bottom) (left|right)\b(?! corner))"),
       "$1 $2 corner",
       {"top left", "top right", "bottom left", "bottom right"}},
      {Regex(R"(\b(top|bottom|left|right) (edge|end|border)\b)"),
       "$1 side",
       {" edge", " end", " border"}},
      {Regex(R"(\b(top|bottom|left|right)-hand (?:side|edge|end|border)\b)"),
       "$1 side",
       {"-hand "}},
      {Regex(R"(\b(left|right)-hand\b)"), "$1", {"-hand"}},
      {Regex(R"(\b(centre|center|central|centered|centred)\b)"), "middle", {"cent"}},
      // An area by its room: "the table in the living room", "the counter in the
      // kitchen", "the living-room table"; "the handover spot".
      {Regex(R"(\bliving-room\b)"), "living room", {"living-room"}},
      // Other names of the rooms and the counter: "the lounge", "the sitting room
      // table", "the worktop".
      {Regex(R"(\b(?:lounge|sitting[- ]room|front room|family room|parlou?r|drawing room)\b)"),
       "living room",
       {"lounge", "sitting", "front room", "family room", "parlo", "drawing room"}},
      // "the counter top left corner" keeps its spot's "top".
      {Regex(
           R"(\b(?:worktop|countertop|work surface|(?:work|counter) top(?! (?:left|right|side|sides|corners?)\b))\b)"),
       "counter",
       {"work", "counter top", "countertop"}},
      {Regex(R"(\bthe (table|counter) (?:in|of) the (living room|kitchen)\b)"),
       "the $2 $1",
       {" in the ", " of the "}},
      {Regex(R"(\bhand-?over (?:spot|point|place|position|area|zone|location)\b)"),
       "handover",
       {"over "}},
      {Regex(R"(\b(onto|on to|on top of|atop|upon)\b)"),
       "on",
       {"onto", "on to", "on top of", "atop", "upon"}},
      // "the top of the table", "the left of the kitchen counter": its sides.
      {Regex(
           R"(\bthe (top|bottom|left|right) of the ((?:living room |kitchen )?(?:table|counter))\b)"),
       "the $1 side of the $2",
       {" of the table", " of the counter", " of the living", " of the kitchen"}},
      // "the corner to its right": the corner beside the place just named.
      {Regex(
           R"(\bthe (corner|side|spot) (?:to|on|at) (?:the )?(?:its|their) (left|right)(?: side)?\b)"),
       "the $1 to the $2 of it",
       {"its ", "their "}},
      // "..., stacked with green on top": the clause is a stack.
      {Regex(
           R"(, (?:stacked|stack|piled|pile|heaped|heap|stacking them|piling them)(?: up)? with )"),
       " in a stack with ",
       {"stack", "pile", "heap", "piling"}},
      // "on the kitchen counter, the red one on its left side", "..., red on its left
      // side", "go to the kitchen counter: red on its left side":
      // the counter's side (not the object's just before "its", which the phrase places).
      {Regex(
           R"(\b((?:on|onto|to|in|at) the ((?:living room |kitchen )?(?:table|counter))[,:](?: (?:the )?(?:red|blue|yellow|green)(?: one| block)?)? (?:on|at|to|in)) (?:its|their) (top|bottom|left|right) (?:side|edge)\b)"),
       "$1 the $3 side of the $2",
       {"its ", "their "}},
      // "on the shelf, on its right side" (Environment B): the shelf's side, said as the
      // shelf's spots are ("on the shelf, on the right side"; was the spot right of the
      // object, which the shelf does not have: its middle, silently).
      {Regex(
           R"(\b((?:on|onto|to|in|at) the shelf,? (?:on|at|to|in)) (?:the )?(?:its|their) (left|right)(?: (?:side|edge|end|hand side))?\b)"),
       "$1 the $2 side",
       {"its ", "their "}},
      // "the left side of the table and ... to its right side": the table's side.
      {Regex(
           R"((\bof the ((?:living room |kitchen )?(?:table|counter))\b[^.;]*?\b(?:to|on|at|in|against|by|along)) (?:its|their) (top|bottom|left|right) (?:side|edge)\b)"),
       "$1 the $3 side of the $2",
       {"its ", "their "}},
      // "the kitchen counter should have the red block on its left side": the area's side
      // (the subject's, not the block's just before "its").
      {Regex(
           R"(((?:^|[.;:] |, then |, and |, | and )the ((?:living room |kitchen )?(?:table|counter)) (?:(?:should|must|will|is to|needs to|has to|ought to) (?:hold|have|get|contain|carry|host|receive|end up with)|holds|has|gets|contains|carries) the (?:red|blue|yellow|green) (?:block|bowl) (?:on|at|in)) (?:its|their) (top|bottom|left|right) (?:side|edge)\b)"),
       "$1 the $3 side of the $2",
       {"its ", "their "}},
      // "to its right", "on their left": the spot beside the object just named.
      {Regex(R"(\b(?:to|on|at) (?:the )?(?:its|their) (left|right)(?: side)?\b)"),
       "on the spot to the $1 of it",
       {"its ", "their "}},
      // "set them on the counter, red on the left side of the counter and yellow on its
      // right side": each on its spot of that area (the area said first is theirs).
      {Regex(
           R"(\b(put|set|place|move|stand|lay) them (?:on|onto|in|at) the (?:(?:living room |kitchen )?(?:table|counter)),? (?=(?:the )?(?:red|blue|yellow|green)(?: block| one)? (?:on|at|in) the [a-z ]+? of the [a-z ]+?,? and (?:the )?(?:red|blue|yellow|green)(?: block| one)? (?:on|at|in) the ))"),
       "$1 ",
       {"them "}},
      // A place by its direction from the latest place named: "the next corner to the left"
      // (of it), "one corner clockwise", "the next corner counterclockwise" (from it).
      {Regex(
           R"(\bthe (?:next |adjacent |neighbouring |neighboring )?(corner|side|spot) (?:to|on) the (left|right)\b(?!(?: |-)(?:side|corner|hand|of)\b))"),
       "the $1 to the $2 of it",
       {"to the left", "to the right", "on the left", "on the right"}},
      // "one corner clockwise from X", "one corner to the left of X": from X.
      {Regex(
           R"(\b(?:(?:to|on|at) )?(?:one|a) corner (?:further |farther |more )?(clockwise|counterclockwise) (?:from|of|after) )"),
       "to the next corner $1 from ",
       {"one corner", "a corner"}},
      {Regex(
           R"(\b(?:(?:to|on|at) )?(?:one|a) corner (?:further |farther |over )?(?:to the |towards the )?(left|right) of )"),
       "on the corner to the $1 of ",
       {"one corner", "a corner"}},
      {Regex(
           R"(\b(?:(?:to|on|at) )?(?:one|a) corner (?:further |farther |more )?(clockwise|counterclockwise)\b)"),
       "to the next corner $1 from it",
       {"one corner", "a corner"}},
      // A corner or spots away in a direction from the latest place named: "one corner to
      // the
      // right", "two spots down" (the spot below the spot below it); "two corners away from
      // X"
      // (either way round: the opposite corner), "one corner away from X" (a neighbouring
      // one).
      {Regex(
           R"(\b(?:(?:to|on|at) )?(?:one|a) corner (?:further |farther |over )?(?:to the |towards the )?(left|right)\b(?! (?:of|side|corner)\b))"),
       "on the corner to the $1 of it",
       {"one corner", "a corner"}},
      {Regex(
           R"(\b(?:(?:to|on|at) )?(?:two|2) (?:spots|places|positions|squares|steps|cells) (?:over )?(?:to the |towards the )?(left|right)\b(?! (?:of|side|corner)\b))"),
       "on the spot to the $1 of the spot to the $1 of it",
       {"two ", "2 "}},
      {Regex(
           R"(\b(?:(?:to|on|at) )?(?:two|2) (?:spots|places|positions|squares|steps|cells) (?:over )?(?:to the |towards the )?(left|right) of\b)"),
       "on the spot to the $1 of the spot to the $1 of",
       {"two ", "2 "}},
      {Regex(
           R"(\b(?:(?:to|on|at) )?(?:two|2) (?:spots|places|positions|squares|steps|cells) (?:further )?(up|upwards|down|downwards) from\b)"),
       "on the spot $1 the spot $1",
       {"two ", "2 "}},
      {Regex(
           R"(\b(?:(?:to|on|at) )?(?:two|2) (?:spots|places|positions|squares|steps|cells) (?:further )?(up|upwards|down|downwards)\b)"),
       "on the spot $1 the spot $1 it",
       {"two ", "2 "}},
      {Regex(R"(\bthe spot (?:up|upwards) )"), "the spot above ", {"spot up"}},
      {Regex(R"(\bthe spot (?:down|downwards) )"), "the spot below ", {"spot down"}},
      {Regex(R"(\b(?:(?:to|on|at) )?(?:the )?(?:two|2) corners away from\b)"),
       "on the corner opposite",
       {"corners away"}},
      {Regex(R"(\b(?:(?:to|on|at) )?(?:the )?(?:one|a) corner away from\b)"),
       "on the corner adjacent to",
       {"corner away"}},
      // The middle of a half of the table is that side's spot.
      {Regex(
           R"(\bthe (?:middle|centre|center) of the (left|right|top|bottom|upper|lower|far|near) half\b(?: of the (?:table|counter))?)"),
       "the $1 side",
       {" half"}},
      // Counted steps around the corners: "the second corner clockwise from X", "the corner
      // two steps counterclockwise from X", "two corners further clockwise" (from it): the
      // next corner of the next corner.
      {Regex(
           R"(\bthe (?:second|2nd) corner (?:going |moving |when going )?(clockwise|counterclockwise) (?:from|after|of)\b|\bthe corner (?:two|2) (?:steps|corners|places|positions|spots) (?:further |farther |more |away |over )?(?:going |moving )?(clockwise|counterclockwise) (?:from|after|of)\b|\b(?:(?:to|on|at) )?(?:two|2) corners (?:further |farther |more |over |along |around )?(clockwise|counterclockwise) (?:from|after|of)\b)"),
       "the next corner $1$2$3 from the next corner $1$2$3 from",
       {"second", "2nd", "two", "2 "}},
      // Three corners one way are the next corner the other way.
      {Regex(
           R"(\bthe (?:third|3rd) corner (?:going |moving |when going )?clockwise (?:from|after|of)\b|\bthe corner (?:three|3) (?:steps|corners|places|positions|spots) (?:further |farther |more |away |over )?(?:going |moving )?clockwise (?:from|after|of)\b|\b(?:(?:to|on|at) )?(?:three|3) corners (?:further |farther |more |over |along |around )?clockwise (?:from|after|of)\b)"),
       "the next corner counterclockwise from",
       {"third", "3rd", "three", "3 "}},
      {Regex(
           R"(\bthe (?:third|3rd) corner (?:going |moving |when going )?counterclockwise (?:from|after|of)\b|\bthe corner (?:three|3) (?:steps|corners|places|positions|spots) (?:further |farther |more |away |over )?(?:going |moving )?counterclockwise (?:from|after|of)\b|\b(?:(?:to|on|at) )?(?:three|3) corners (?:further |farther |more |over |along |around )?counterclockwise (?:from|after|of)\b)"),
       "the next corner clockwise from",
       {"third", "3rd", "three", "3 "}},
      {Regex(
           R"(\b(?:(?:to|on|at) )?(?:two|2) corners (?:further |farther |more |over |along |around )?(clockwise|counterclockwise)\b)"),
       "to the next corner $1 from the next corner $1 from it",
       {"two corners", "2 corners"}},
      {Regex(
           R"(\b(?:(?:to|on|at) )?(?:three|3) corners (?:further |farther |more |over |along |around )?clockwise\b)"),
       "to the next corner counterclockwise from it",
       {"three corners", "3 corners"}},
      {Regex(
           R"(\b(?:(?:to|on|at) )?(?:three|3) corners (?:further |farther |more |over |along |around )?counterclockwise\b)"),
       "to the next corner clockwise from it",
       {"three corners", "3 corners"}},
      {Regex(
           R"(\bthe first corner (?:going |moving |when going )?(clockwise|counterclockwise) (from|after|of)\b)"),
       "the next corner $1 $2",
       {"first corner"}},
      {Regex(
           R"(\bthe (?:next|following|adjacent) (corner|side) (clockwise|counterclockwise)\b(?! (?:after|from|of|to)\b))"),
       "the next $1 $2 from it",
       {"next", "following", "adjacent"}},
      // "the corner to the left of X": the relation of the place, not the spot beside X.
      {Regex(
           R"(\b(corner|side|spot|place|position|square|point) (that is |which is |lying )?(directly |just |immediately )?(?:to|on|at) the (left|right) of\b)"),
       "$1 $2$3$4 of",
       {"left of", "right of"}},
      // A bare side: "on the left", "to the right" (not "to the left of", "the left
      // corner").
      {Regex(
           R"(\b(on|at|to|in|towards|toward) the (left|right)\b(?!(?: |-)(?:side|corner|corners|hand|of|edge|end|border|bottom|top|bowls?|blocks?|ones?)\b)(?!-))"),
       "$1 the $2 side",
       {"the left", "the right"}},
      // A corner by the side it is on and its end: "the left end of the bottom side", "the
      // right corner of the top side", "the bottom side, to the right", "the bottom corner
      // on the left".
      {Regex(R"(\b(left|right) (?:end|corner|part|half|side) of the (top|bottom) side\b)"),
       "$2 $1 corner",
       {" of the top side", " of the bottom side"}},
      {Regex(R"(\b(top|bottom) (?:end|corner|part|half|side) of the (left|right) side\b)"),
       "$1 $2 corner",
       {" of the left side", " of the right side"}},
      // A side followed by another whole spot is two places, not one corner: "move it from
      // the top side to the left side", "the block on the left side onto the top right
      // corner" (only "the bottom side, to the right side", with its comma, is a corner).
      {Regex(
           R"(\b((?:the|a|an|one|any|either|each|that|this|its|other|same) )(top|bottom) (?:corner,? (?:to|on|at|towards|toward) the (left|right)(?: side| end)?|side(?:,? (?:to|on|at|towards|toward) the (left|right)(?: end)?|, (?:to|on|at|towards|toward) the (left|right) side))\b(?! of\b)(?! (?:side|corner)\b))"),
       "$1$2 $3$4$5 corner",
       {"the left", "the right"}},
      {Regex(
           R"(\b((?:the|a|an|one|any|either|each|that|this|its|other|same) )(left|right) (?:corner,? (?:to|on|at|towards|toward) the (top|bottom)(?! (?:left|right)\b)(?: side| end)?|side(?:,? (?:to|on|at|towards|toward) the (top|bottom)(?! (?:left|right)\b)(?: end)?|, (?:to|on|at|towards|toward) the (top|bottom) side))\b(?! of\b)(?! (?:side|corner)\b))"),
       "$1$3$4$5 $2 corner",
       {"the top", "the bottom"}},
      {Regex(
           R"(\b(the |a |any |one )corner (?:at|on|in) the ((?:top|bottom) (?:left|right) corner)\b)"),
       "$1$2",
       {"corner at", "corner on", "corner in"}},
      // A cell of the grid by its row and its column word: "the top middle", "the middle
      // left spot", "the bottom-centre square" (the middle of a side is that side).
      {Regex(
           R"(\b(top|bottom|left|right)[- ]middle\b(?! of\b(?! the (?:living room |kitchen )?(?:table|counter)\b))(?: (?:spot|place|position|square|cell|point))?)"),
       "$1 side",
       {" middle", "-middle"}},
      {Regex(
           R"(\bmiddle[- ](top|bottom|left|right)\b(?! (?:corner|side|of|next|by|beside|above|below|hand)\b)(?!-)(?: (?:spot|place|position|square|cell|point))?)"),
       "$1 side",
       {"middle ", "middle-"}},
      {Regex(R"(\b(inside|into|within)\b)"), "in", {"inside", "into", "within"}},
      // Wishes and checks are the instruction itself: "make sure that A is on S", "I want A
      // on S".
      {Regex(
           R"((^|[.;:] |, then |, and |, )(?:please )?(?:make sure|ensure|see to it|i want|i would like|i'd like|we want|we need|i need|arrange it so|arrange things so)(?: that)? )"),
       "$1",
       {"sure", "ensure", "see to it", "want", "like", "need", "arrange it", "arrange things"}},
      // "both" before a place: the objects go there together ("A and B both on the top
      // side").
      {Regex(
           R"(\b(?:the )?(?:two )?corners,? (?:that are |which are |that lie |lying )?(?:both )?(?:on|at|along|of) the (top|bottom|left|right) (?:side|edge)\b)"),
       "the two $1 corners",
       {"corners"}},
      {Regex(R"(\b(corners?),? both (?:on|at|along) the (top|bottom|left|right) side\b)"),
       "$2 $1",
       {"both"}},
      // The objects just named together: "put both of them on the middle", "stack both on
      // X".
      {Regex(
           R"(\b(put|place|stack|move|set|pile|bring|carry|take) (?:both of them|the two of them|both(?! (?:the|of the|red|blue|yellow|green|blocks|bowls)\b)|the pair|the stack|the tower|the pile|the whole stack|the whole tower|all of them)\b)"),
       "$1 them",
       {"both", "two of them", "pair", "stack", "tower", "pile", "all of them"}},
      {Regex(R"(\bboth (on|in|at) )"), "$1 ", {"both "}},
      // Possessives of areas: "the kitchen counter's top right corner", "counter's left
      // side", "the table's two top corners" (was "the top side of the table corners")
      // (terse, without the article).
      {Regex(
           R"(\b(?:the )?((?:living room |kitchen )?(?:table|counter))'s ((?:top|bottom) (?:left|right) corner|(?:top|bottom|left|right) side|middle|handover|(?:(?:two|four) )?(?:(?:top|bottom|left|right) )?corners)\b)"),
       "the $2 of the $1",
       {"'s "}},
      {Regex(
           R"(\b(?:the )?((?:living room |kitchen )?(?:table|counter))'s (top|bottom|left|right)\b(?! (?:sides?|corners?|left|right)\b))"),
       "the $2 side of the $1",
       {"'s "}},
      // "the yellow block needs to finish in the kitchen": where it ends up.
      {Regex(
           R"(\b(?:needs|has|ought|is going|is supposed) to (?:finish|end|end up|wind up|be left)(?= (?:in|on|at)\b))"),
       "should end up",
       {"finish", "end", "wind", "left"}},
      // "the next experiment", "our next test": an adjective of the noun, not a joiner (was
      // "the, then experiment"); "the next corner" and the like are relative places.
      {Regex(
           R"(\b(the|our|your|my|this|a) next (?!(?:corner|side|spot|one|place|position|square|block|bowl|cube|ones|corners|sides|spots|to|step|thing)\b)(?=[a-z]+\b))"),
       "$1 following ",
       {" next "}},
      // Sequence words are clause joiners: "first", "next", "finally", "after that".
      {Regex(
           R"((^|[.;:] )(?:first|firstly|first of all|second|secondly|third|thirdly|fourth|next(?! to\b)|finally|lastly|last|then|afterwards|after that|after this|subsequently|to begin|to begin with|to start|to start with|start by|begin by|(?:finish|end) by(?= [a-z]+ing\b)|in the end|to finish|at last)(?:,)? )"),
       "$1",
       {"first", "second", "third", "fourth", "next", "final", "last", "then", "after",
        "subsequently", "to begin", "to start", "start by", "begin by", "finish by", "end by",
        "in the end", "to finish"}},
      {Regex(
           R"(,? (?:and )?(?:next(?! to\b)(?! (?:corner|side|spot|one|place|position|square)\b)|finally|lastly|afterwards|after that|after this|subsequently|once that is done|when that is done|once you have done that|once this is done|when you are done|having done that|after doing that|in the end|to finish|(?:finish|end) by(?= [a-z]+ing\b)|second(?! (?:corner|side|spot|one|place|position|square|row|column)\b)|secondly|third(?! (?:corner|side|spot|one|place|position|square|row|column)\b)|thirdly),? )"),
       ", then ",
       {"next", "final", "last", "after", "subsequently", "once", "when", "having", "in the end",
        "to finish", "finish by", "end by", "second", "third"}},
      // "the top right one" (after corners are named): that corner.
      {Regex(R"(\b((?:top|bottom) (?:left|right) corner) one\b)"), "$1", {" one"}},
      // "the side (directly) opposite" said last: the opposite side of where the object is.
      {Regex(
           R"(\bthe (corner|side) (?:directly |diagonally |exactly |right |just )?opposite(?= *(?:$|[.;,]| and\b| then\b))(?! (?:to|of|from|the|it|that)\b))"),
       "the opposite $1",
       {"opposite"}},
      // A fronted participial phrase of a sequence ("going around the corners
      // counterclockwise
      // from the top right corner, place A, B, C and D in that order") goes after its
      // clause.
      {Regex(
           R"((^|[.;:] )((?:going|moving|starting|beginning|working|travelling|traveling|counting|proceeding) [^,.;]+), ([^.;]+))"),
       "$1$3 $2",
       {"going", "moving", "starting", "beginning", "working", "travel", "counting", "proceeding"}},
      // "there is a block in the green bowl; take it out and ...": take the block in it.
      {Regex(
           R"((^|[.;:] |, )there (?:is|are) (?:a|an|one) (block|cube|object|thing) (in|on|inside|underneath|under|below|beneath|on top of|next to|beside) the ([^,.;]+?)[;,.]? (?:and )?(take|lift|remove|pick|grab|get|put|move|place|set|stack|bring) (?:it|that (?:block|cube|one)|this (?:block|cube|one))(?: out| off| up)?(?: of (?:it|there|the [a-z ]+?))?(?= and\b| then\b| to\b| on\b| onto\b| in\b| into\b|,|;|\.|$))"),
       "$1$5 the $2 $3 the $4",
       {"there "}},
      // Verbless placements to a side said by its word alone, in a list ("red bowl right,
      // blue bowl left", "the green block left and the yellow block right"): each on that
      // side (was not understood).
      {Regex(
           R"((^|[.;:] |, |,? and )((?:the )?(?:red|blue|yellow|green) (?:block|bowl|cube)) (left|right|top|bottom)(?=(?:,| and) (?:the )?(?:red|blue|yellow|green) (?:block|bowl|cube) (?:left|right|top|bottom)(?: *(?:$|[.;,]| and\b))))"),
       "$1put $2 on the $3 side",
       {" left", " right", " top", " bottom"}},
      {Regex(
           R"((, |,? and )((?:the )?(?:red|blue|yellow|green) (?:block|bowl|cube)) (left|right|top|bottom)(?= *(?:$|[.;])))"),
       "$1$2 on the $3 side",
       {" left", " right", " top", " bottom"}},
      // A swap of two blocks named by their colours alone: "swap red and green", "red and
      // green should switch places" (was not understood).
      {Regex(
           R"(\b(swap|switch|exchange|trade|interchange)((?: the (?:positions|places|spots|locations) of)?) (red|blue|yellow|green) (?:and|with) (red|blue|yellow|green)\b(?! (?:block|bowl|one|cube|brick)s?\b))"),
       "$1$2 the $3 block and the $4 block",
       {"swap", "switch", "exchange", "trade", "interchange"}},
      {Regex(
           R"((^|[.;:] |, )(red|blue|yellow|green) and (red|blue|yellow|green) (?=(?:should |must |need to |have to |are to |will )?(?:swap|switch|exchange|trade|change|interchange) (?:their )?(?:places|positions|spots|locations)\b))"),
       "$1the $2 block and the $3 block ",
       {" and "}},
      // Two objects as the subject of an exchange: "the red and yellow blocks (should)
      // change
      // places", "have the red block and the blue block trade positions", "let A swap
      // places with B".
      {Regex(
           R"(\b(?:have |let |make )?the (red|blue|yellow|green) and (?:the )?(red|blue|yellow|green) (block|bowl)s (?:should |must |need to |have to |are to |will )?(?:swap|switch|exchange|trade|change|interchange) (?:their )?(?:places|positions|spots|locations|sides|corners)(?: with each other| with one another)?\b)"),
       "swap the $1 and the $2 $3s",
       {"places", "positions", "spots", "locations", "sides", "corners"}},
      {Regex(
           R"(\b(?:have |let |make )?(the (?:red|blue|yellow|green) (?:block|bowl)) and (the (?:red|blue|yellow|green) (?:block|bowl)) (?:should |must |need to |have to |are to |will )?(?:swap|switch|exchange|trade|change|interchange) (?:their )?(?:places|positions|spots|locations|sides|corners)(?: with each other| with one another)?\b)"),
       "swap $1 and $2",
       {"places", "positions", "spots", "locations", "sides", "corners"}},
      {Regex(
           R"(\b(?:have |let |make )?(the (?:red|blue|yellow|green) (?:block|bowl)) (?:should |must |needs to |has to |is to |will )?(?:swap|switch|exchange|trade|change|interchange) (?:its )?(?:places|positions|spots|locations|place|position|spot|location) with (the (?:red|blue|yellow|green) (?:block|bowl))\b)"),
       "swap $1 and $2",
       {" with "}},
      // The final scene said of a place: "the bottom right corner should have a stack of
      // three blocks, blue at the bottom, ...", "the middle should hold a tower with ...",
      // "the right side should have the yellow block at the bottom, the red block above it
      // ...": a stack built there.
      {Regex(
           R"((^|[.;:] |, then |, and |, | and )the ((?:top|bottom) (?:left|right) corner|(?:top|bottom|left|right) side|middle)((?: of the (?:living room table|kitchen counter|table|counter))?) (?:(?:should|must|will|is to|needs to|has to|ought to) (?:hold|have|get|contain|carry|host|receive|end up with)|holds|has|gets|contains|carries) (?:a|one) ((?:[a-z]+ )?(?:tower|stack|pile|heap))\b)"),
       "$1build a $4 on the $2$3",
       {"hold", "have", "get", "has", "contain", "carr", "host", "receive"}},
      {Regex(
           R"((^|[.;:] |, then |, and |, | and )the ((?:top|bottom) (?:left|right) corner|(?:top|bottom|left|right) side|middle)((?: of the (?:living room table|kitchen counter|table|counter))?) (?:(?:should|must|will|is to|needs to|has to|ought to) (?:hold|have|get|contain|carry|host|receive|end up with)|holds|has|gets|contains|carries) (?=the (?:red|blue|yellow|green) block (?:at the bottom|at the base|lowest|on the bottom|first)\b))"),
       "$1build a stack on the $2$3 with ",
       {"hold", "have", "get", "has", "contain", "carr", "host", "receive"}},
      // A place as the subject: "the top left corner should hold / get the red block".
      {Regex(
           R"((^|[.;:] |, then |, and |, | and )the ((?:top|bottom) (?:left|right) corner|(?:top|bottom|left|right) side|middle)( of the (?:living room table|kitchen counter|table|counter))? (?:(?:should |must |will |is to |needs to |has to |ought to )(?:hold|get|receive|take|have|contain|carry|host|be occupied by|be taken by|be given)|holds|gets|receives|is given) (the (?:red|blue|yellow|green) (?:block|bowl))\b)"),
       "$1put $4 on the $2$3",
       {"hold", "get", "receive", "take", "have", "has", "contain", "carr", "host", "occupied",
        "taken", "given"}},
      // An area with an object on a spot said as the present state, with a word of the
      // present or as the premise of "so" ("the kitchen counter currently has the red block
      // on its top left corner", "the table has the blue block on its left side, so ..."):
      // a statement of state, which resolve_present_state checks against the world (was an
      // order).
      {Regex(
           R"((^|[.;:] |, then |, and |, | and )the ((?:living room |kitchen )?(?:table|counter)) (?:currently|right now|at the moment|at present) (?:holds|has|contains|carries) (the (?:red|blue|yellow|green) (?:block|bowl)) (on|in|at) (?:the|its) ((?:top|bottom) (?:left|right) corner|(?:top|bottom|left|right) side|middle)(?: of the \2)?\b(?! of\b))"),
       "$1$3 is $4 the $5 of the $2 currently",
       {"currently", "right now", "at the moment", "at present"}},
      {Regex(
           R"((^|[.;:] |, then |, and |, | and )the ((?:living room |kitchen )?(?:table|counter)) (?:holds|has|contains|carries) (the (?:red|blue|yellow|green) (?:block|bowl)) (on|in|at) (?:the|its) ((?:top|bottom) (?:left|right) corner|(?:top|bottom|left|right) side|middle)(?: of the \2)?(?: (?:currently|right now|at the moment|at present))?(?=,? so\b))"),
       "$1$3 is $4 the $5 of the $2 currently",
       {" so"}},
      // An area as the subject: "..., and the kitchen counter should have the red block in
      // the middle": that area's spot (not the area named last).
      {Regex(
           R"((^|[.;:] |, then |, and |, | and )the ((?:living room |kitchen )?(?:table|counter)) (?:(?:should|must|will|is to|needs to|has to|ought to) (?:hold|have|get|contain|carry|host|receive|end up with)|holds|has|gets|contains|carries) (the (?:red|blue|yellow|green) (?:block|bowl)) (on|in|at) the ((?:top|bottom) (?:left|right) corner|(?:top|bottom|left|right) side|middle)(?: of the \2)?\b(?! of\b))"),
       "$1put $3 $4 the $5 of the $2",
       {"hold", "have", "get", "has", "contain", "carr", "host", "receive"}},
      // "move X over Y to S", "... over Y, a little to the left": over in the plane's sense
      // with a place after it (was X on Y and Y moved to S, silently): not understood.
      {Regex(
           R"(\b(?:put|place|set|stack|move|drop|lay|pile|position|slide|shift|carry|bring|take) (?:(?:the )?(?:red|blue|yellow|green)(?: block| one)?|it) (?:right |directly |just )?over (?:the )?(?:red|blue|yellow|green)(?: block| one)?,? (?:(?:and )?(?:to|into|onto|towards|toward|a little|a bit|slightly)|and (?:then )?(?:on|in|at))\b[^.;]*)"),
       "\x01$&\x02",
       {" over "}},
      // "put X over Y": X on top of Y (a block over a block or "it"; not a bowl). With a
      // spot
      // after Y ("over the green block on the middle") the plane's sense may be meant: read
      // with the world (resolve_places).
      {Regex(
           R"(\b(put|place|set|stack|move|drop|lay|pile|position|sit|stand) ((?:the )?(?:red|blue|yellow|green)(?: block| one)?|it) (?:right |directly |just )?over (?=(?:the )?(?:red|blue|yellow|green)\b(?! bowl\b)(?!(?: block| one)?,? (?:on|in|at|onto) (?:the )?(?:top|bottom|left|right|middle|centre|center|handover)\b)|it\b(?!,? (?:on|in|at|onto) (?:the )?(?:top|bottom|left|right|middle|centre|center|handover)\b)))"),
       "$1 $2 on ",
       {" over "}},
      // The same in a later item of a list the verb began: "put red on the middle, and
      // yellow over green on the left side".
      {Regex(
           R"(((?:^|[.;:] )(?:put|place|set|stack|move|lay|position)\b[^.;:]*?(?:,|\band)) ((?:the )?(?:red|blue|yellow|green)(?: block| one)?) (?:right |directly |just )?over (?=(?:the )?(?:red|blue|yellow|green)\b(?! bowl\b)(?!(?: block| one)?,? (?:on|in|at|onto) (?:the )?(?:top|bottom|left|right|middle|centre|center|handover)\b)))"),
       "$1 $2 on ",
       {" over "}},
      // The object before its verb (a non-native order): "..., and the blue block put to
      // the
      // middle": put the blue block to the middle.
      {Regex(
           R"((^|[.;:] |, and |, then |, and then | and then | and | then )the ((?:red|blue|yellow|green) (?:block|one)) (put|place|set|move|bring|carry|take|stack) (?=(?:to|on|onto|in|into|at)\b))"),
       "$1$3 the $2 ",
       {" put ", " place ", " set ", " move ", " bring ", " carry ", " take ", " stack "}},
      // Negated colours joined: "neither red nor blue", "not red and not blue", "non-red".
      {Regex(R"(\bneither (red|blue|yellow|green) nor (red|blue|yellow|green)\b)"),
       "not $1 or $2",
       {"neither"}},
      {Regex(
           R"(\bnot (red|blue|yellow|green),? (?:and|or|nor) (?:not |also not )?(red|blue|yellow|green)\b)"),
       "not $1 or $2",
       {"not "}},
      // The places the text leaves after the others it names: "the others on the remaining
      // corners", "each of the rest on one of the other sides" (separate ones, not those
      // taken).
      {Regex(
           R"(\b(on|in|at|to) (?:one of )?the (?:remaining|other|free|empty|unused|leftover|rest of the|three other|other three|three remaining|remaining three|two other|other two|two remaining|remaining two) (corners|sides)\b)"),
       "$1 separate $2",
       {"remaining", "other", "free", "empty", "unused", "leftover", "rest of"}},
      // Everything but one object: "all but the green block", "everything except the red
      // one".
      {Regex(
           R"(\b(?:all|everything|every one) (?:but|except|except for|save|apart from|other than|besides|bar) (?=the (?:red|blue|yellow|green)\b))"),
       "all the blocks except ",
       {"all ", "every"}},
      // What stays where it is, said as a participle: ", leaving the others where they
      // are".
      {Regex(
           R"(,? (?:and |while |but )?(?:leaving|keeping|leave|keep) (?:all )?(?:the other (?:blocks|ones|objects)|the others|the rest(?: of the blocks)?|everything else|every other block|all other blocks|the remaining blocks)(?: (?:where they are|where they stand|in place|in their places|as they are|alone|untouched|unmoved|where they were|be))\b)"),
       "",
       {"leav", "keep"}},
      // An object by what it is on now: "the block currently on S", "the block that is now
      // lying on S", "the block you see on S", "the block located on S".
      {Regex(
           R"(\b(the (?:block|one|object|thing|stack|tower|pile)|whichever block|whatever block|whatever)(?: (?:that|which))?(?: (?:is|are)(?= (?:now|currently|presently|still|already|right now|at the moment|at present)\b))?(?: (?:you (?:can )?see|is located|is found|is positioned|located|found|positioned|is placed|placed|you find))?(?: (?:now|currently|presently|still|already|right now|at the moment|at present))?(?: (?:is|sits|stands|lies|rests|waits|is sitting|is standing|is lying|is resting|is waiting|sitting|standing|lying|resting|waiting))?(?: (?:now|currently|presently|still|already|right now|at the moment|at present))? (on|in|at) the\b)"),
       "$1 $2 the",
       {"now", "currently", "presently", "still", "already", "moment", "present", "see", "located",
        "found", "positioned", "placed", "find", "waiting", "waits"}},
      // "on top of that", "on that" (the object last placed): on it.
      {Regex(R"(\bon (?:that|this)(?= *(?:$|[.;,]| and\b| then\b))(?! (?:corner|side|spot|one)))"),
       "on it",
       {"on that", "on this"}},
  };
  return table;
}

/// "the two top corners, A on the left and B on the right" (`ends` top|bottom, `across`
/// left|right; or the two left corners, A at the top and B at the bottom): each object on the
/// corner of its end, the end word first in the corner's name when `end_first`.
Rewrite two_corners_each(const std::string& ends, const std::string& across, bool end_first) {
  const std::string object = R"((?:the )?(red|blue|yellow|green)(?: block| one)?)";
  const std::string at_end = R"( (?:on|at|in|to) the ()" + across + R"()(?: side| one)?)";
  return {
      Regex(
          R"(\b(the two ()" + ends +
          R"() corners((?: of the (?:living room table|kitchen counter|table|counter))?)),? (?:with )?)" +
          object + at_end + ",? and " + object + at_end + R"(\b)"),
      end_first ? "$1, the $4 block on the $2 $5 corner$3 and the $6 block on the $2 $7 "
                  "corner$3"
                : "$1, the $4 block on the $5 $2 corner$3 and the $6 block on the $7 $2 "
                  "corner$3",
      {" corners"}};
}

/// Rewrites of whole phrases and clauses ("the left bowl", "on the corner goes the red block",
/// "don't move X", "in this order: ..."), applied in order after place_words(), on its
/// canonical place words.
const std::vector<Rewrite>& sentence_rewrites() {
  // The words of an object's place and of its standing there, shared by the rules of taking it.
  static const std::string kSpotNoun = "(?:spot|place|position|location|square)";
  static const std::string kOccupies =
      "(?:occupies|is occupying|is on|is in|is at|sits on|sits in|sits at|stands on|stands at|"
      "takes up|is taking up|holds|has)";
  static const std::string kNow =
      "(?: (?:now|currently|right now|at the moment|at present|to begin with|at the start))?";
  static const std::
      vector<Rewrite>
          table{
              // A stack said without a verb ("(I need) a stack on the bottom side, blue on the
              // bottom and green on top", "the yellow block at the bottom and the green block on
              // it on the left side"): it is built.
              {Regex(R"((^|[.;:] )(?:a|one) ((?:[a-z]+ )?(?:tower|stack|pile|heap))\b)"),
               "$1build a $2",
               {"tower", "stack", "pile", "heap"}},
              {Regex(
                   R"((^|[.;] )(?=the (?:red|blue|yellow|green) block (?:at the bottom|at the base|lowest|on the bottom)(?:,| and)))"),
               "$1build a stack with ",
               {"bottom", "base", "lowest"}},
              // "the two stacks can go anywhere": a freedom the goal already leaves.
              {Regex(
                   R"((^|[.;:] |,? and |, )(?:the |both |these |those )?(?:two |three |four )?(?:stacks?|towers?|piles?|blocks?|bowls?|ones?|of them|them|it|they) (?:can|may|could|are free to|is free to) (?:go|be|stand|sit|end up|be placed|be put) (?:anywhere|wherever you (?:like|want|wish)|where you (?:like|want))(?: on the table| you like| you want)?(?= *(?:$|[.;])))"),
               "$1",
               {"anywhere", "wherever", "where you"}},
              // "build a stack on S, with the green block on the yellow one": the stack's levels.
              {Regex(
                   R"(\b(?:build|make|form|create|erect|assemble) (?:a|one) (?:[a-z]+ )?(?:tower|stack|pile|heap) ((?:on|in|at) the [^,.;]+?),? with (the (?:red|blue|yellow|green) block) (?:(?:stacked|piled|placed|sitting|resting|standing|lying|set) )?on (the (?:red|blue|yellow|green) (?:block|one))(?= *(?:$|[.;])))"),
               "stack $2 on $3 $1",
               {" with "}},
              // "make a stack on S, the red block under the green block": the stack's two levels
              // said
              // one against the other after its place.
              {Regex(
                   R"(\b(?:build|make|form|create|erect|assemble) (?:a|one) (?:[a-z]+ )?(?:tower|stack|pile|heap) ((?:on|in|at) the [^,.;]+?), (the (?:red|blue|yellow|green) block) (?:under|below|beneath|underneath) (the (?:red|blue|yellow|green) block)(?= *(?:$|[.;]|, and\b|, then\b)))"),
               "stack $3 on $2 $1",
               {" under ", " below ", " beneath "}},
              {Regex(
                   R"(\b(?:build|make|form|create|erect|assemble) (?:a|one) (?:[a-z]+ )?(?:tower|stack|pile|heap) ((?:on|in|at) the [^,.;]+?), (the (?:red|blue|yellow|green) block) (?:on|above|over) (the (?:red|blue|yellow|green) block)(?= *(?:$|[.;]|, and\b|, then\b)))"),
               "stack $2 on $3 $1",
               {" on ", " above ", " over "}},
              // "the top left corner of the counter should end up with the green block sitting on
              // the blue
              // block": that stack on that place.
              {Regex(
                   R"((^|[.;:] |, then |, and |, | and )the ((?:top|bottom) (?:left|right) corner|(?:top|bottom|left|right) side|middle)((?: of the (?:living room table|kitchen counter|table|counter))?) (?:(?:should|must|will|is to|needs to|has to|ought to) (?:hold|have|get|contain|carry|receive|end up with)|holds|has|gets|contains|carries) (the (?:red|blue|yellow|green) block) (?:(?:sitting|standing|resting|lying|stacked|placed|piled) )?on (the (?:red|blue|yellow|green) block)\b)"),
               "$1stack $4 on $5 on the $2$3",
               {"hold", "have", "get", "has", "contain", "carr", "receive", "end up"}},
              // Who carries, as a sentence of its own: "let the mobile robots do any carrying
              // between the
              // two rooms", "if either of them has to change rooms, mobile2 can carry it", "if a
              // block
              // has to go from one room to the other, use mobile1 for it".
              {Regex(
                   R"((^|[.;:] )(?:please )?(?:(?:let|have|get|make) )?(?:the )?(?:mobile robots?|mobile[0-9]+|robots?)(?: (?:can|may|should|will|could|must|are to|is to))? (?:do|handle|take care of|manage|perform) (?:any|all|the|whatever|all the|any of the)? ?(?:carrying|transport|transporting|ferrying|moving|transfers?|hauling|deliveries|delivering|shuttling)\b)" +
                   kCarrierTail),
               "$1",
               {"robot", "mobile"}},
              {Regex(
                   R"((^|[.;:] )if (?:either|any|one|both|some|each|neither|a|an)(?: of them| of the blocks| block| one| object)? (?:has|have|needs|need|must) to (?:(?:change|switch|cross|move between|go between|travel between) (?:the )?rooms?|(?:go|move|travel|be carried|be moved|be taken) (?:from one room to the other|between (?:the )?rooms|to the other room|across (?:the )?rooms)), (?:then )?(?:(?:the )?(?:mobile robots?|mobile[0-9]+|robots?) (?:can|may|should|will|could|must) (?:carry|take|bring|move|ferry|transport|handle) (?:it|them|that|those)(?: (?:over|across|there))?|(?:use|let|have|get) (?:the )?(?:mobile robots?|mobile[0-9]+|robots?)(?: for (?:it|that|them|this)| to (?:carry|take|move|do) (?:it|that|them|this)| (?:carry|take|move|do) (?:it|that|them|this)))(?= *(?:$|[.;])))"),
               "$1",
               {"room"}},
              // "gather the blocks in the kitchen, with the blue block on S": a placement of its
              // own.
              {Regex(
                   R"(\b((?:in|to|into) the (?:kitchen|living room)), with (the (?:red|blue|yellow|green) (?:block|bowl)) ((?:on|in|at) the (?:(?:top|bottom) (?:left|right) corner|(?:top|bottom|left|right) side|middle|handover)\b))"),
               "$1, and put $2 $3",
               {" with "}},
              // Who carries what asks for nothing the goal does not: "; use the mobile robots for
              // any
              // that are in the living room", ", passing blocks between the rooms with the robots".
              // Only
              // a phrase that names no object, no place and no order is dropped ("and use the robot
              // arm
              // to put the green block on S" is an order; "so that the blue block ends on S" is
              // left).
              {Regex(
                   R"([,;] (?:and )?(?:use|using|employ|employing|with the help of) (?:the )?(?:mobile )?robots?\b)" +
                   kCarrierTail),
               "",
               {"robot"}},
              {Regex(
                   R"(,? (?:and )?(?:passing|handing|moving|carrying|ferrying|bringing|transferring|shuttling|pass|hand|put|move|carry|bring) (?:the )?(?:blocks|them|objects|things)? ?(?:between|across) (?:the )?rooms\b)" +
                   kCarrierTail),
               "",
               {"rooms"}},
              // "..., with the yellow block stacked on the green one" said last: a stack of its own
              // (the clause before may send the two to a room).
              {Regex(
                   R"(, with (the (?:red|blue|yellow|green) block) (?:(?:stacked|piled|placed|sitting|resting|standing|lying|set) )?on (the (?:red|blue|yellow|green) (?:block|one))(?= *(?:$|[.;])))"),
               ", and stack $1 on $2",
               {", with "}},
              // "build a tower on S. green at the base, then red, ...": a sentence of levels alone
              // describes the stack the sentence before builds (a tower named as a noun, not the
              // verb
              // "stack"), as after a colon; "at the bottom side/right corner" is a place, not a
              // level.
              {Regex(
                   R"(\b((?:a|an|one|the|that|this|your|its) (?:[a-z]+ )?(?:tower|stack|pile|heap)\b[^.;:]*)[.;] ((?:the )?(?:red|blue|yellow|green)(?: block| one)? (?:at the (?:base|bottom)|on the bottom|lowest)\b(?! (?:left|right|side|corner|edge|of)\b)))"),
               "$1: $2",
               {"tower", "stack", "pile", "heap"}},
              // Levels in parentheses after a stack ("a tower on S (blue at the bottom, red in the
              // middle, green on top)"): a list after a comma.
              {Regex(
                   R"( ?\( ?((?:the )?(?:red|blue|yellow|green)(?: block| one)? [^()]*?\b(?:bottom|base|top|lowest|highest|below|above|under|beneath|underneath)\b[^()]*?) ?\) ?)"),
               ", $1, ",
               {"("}},
              // Levels listed from one end in a clause of their own: "make one tower on S; read
              // from
              // top to bottom it should be yellow, red, blue, green", "... so that, from bottom to
              // top, they read green, blue, ...".
              {Regex(
                   R"(\b((?:tower|stack|pile|heap|stack [a-z ]+?|pile [a-z ]+?)\b[^.;:]*?)(?:[;,.:]|,? and|,? so that,?) (?:when |if )?(?:(?:read|reading|going|counted|counting|listed|seen|looking|looked at) )?from (?:the )?(top|bottom) (?:to (?:the )?(?:top|bottom)|down|downwards|up|upwards),? (?:it|the (?:tower|stack|pile)|they|the blocks|the colours|its levels)? ?(?:should be|should read|reads|read|is|are|goes|go|must be|will be|runs?|should go)[:,]? ((?:red|blue|yellow|green)(?:(?:,|, and| and|, then| then) (?:red|blue|yellow|green)){1,3})\b)"),
               "$1 in the order of $3 from the $2",
               {"top", "bottom"}},
              // "..., plus the red block on the top side": another placement (without the comma,
              // "the red block plus the blue block" joins two objects, as "and").
              {Regex(R"(, plus (the (?:red|blue|yellow|green) (?:block|bowl)s?)\b)"),
               ", and put $1",
               {"plus "}},
              // "start with the red block: it goes in ...": the block is the subject.
              {Regex(
                   R"((^|[.;:] )(?:start|begin) with (the (?:red|blue|yellow|green) (?:block|bowl))[:,] (?:it|this one|that one) )"),
               "$1$2 ",
               {"start with", "begin with"}},
              // Taking the place of another object: "have the yellow block take the spot that the
              // blue
              // block occupies (at the moment)", "the red block should take over the place of the
              // green
              // block", "let the blue block take the green block's position": where the other is
              // now.
              {Regex(
                   R"(\b(?:(?:have|let|make|get) )?(the (?:red|blue|yellow|green) (?:block|bowl)) (?:should |must |will |is to |needs to |has to |can )?(?:take over|takes over|take|takes|occupy|occupies|fill|fills|move into|moves into|move to|moves to|go to|goes to|get|gets) (?:the )" +
                   kSpotNoun +
                   R"((?: (?:that|which))? (the (?:red|blue|yellow|green) (?:block|bowl)) )" +
                   kOccupies + R"(|the )" + kSpotNoun +
                   R"( (?:of|held by|occupied by|taken by) (the (?:red|blue|yellow|green) (?:block|bowl))|(the (?:red|blue|yellow|green) (?:block|bowl))'s )" +
                   kSpotNoun + ")" + kNow + R"(\b)"),
               "put $1 where $2$3$4 is now",
               {"spot", "place", "position", "location", "square"}},
              // "on the spot that the blue block occupies": where it is now.
              {Regex(R"(\b(?:on|in|at|to|into|onto) the )" + kSpotNoun +
                     R"( (?:that|which) (the (?:red|blue|yellow|green) (?:block|bowl)) )" +
                     kOccupies + kNow + R"(\b)"),
               "where $1 is now",
               {"spot", "place", "position", "location", "square"}},
              // "on the two bottom corners, green on the left and red on the right": each on the
              // corner
              // of that end ("the two left corners, red at the top and blue at the bottom").
              two_corners_each("top|bottom", "left|right", true),
              two_corners_each("left|right", "top|bottom", false),
              // "leave the table with only the red block on it": only the red block on the table.
              {Regex(
                   R"(\b(leave|keep) the (living room table|kitchen counter|table|counter) with (?:only|just|nothing but|nothing except|nothing other than) (the (?:red|blue|yellow|green) (?:block|bowl)) (?:on|in) it\b)"),
               "$1 only $3 on the $2",
               {" with "}},
              // "..., and in the living room, put ...", "and then, in the kitchen, stack ...",
              // "then in
              // the kitchen put ...": a room or an area fronted in a later clause frames that
              // clause, as
              // at the start of a sentence; not where the clause says "it" or "them" before any
              // object of its own (what the clause before names: no sentence break between).
              {Regex(
                   R"(,? (?:and,? |and then,? |then,? )((?:over )?(?:in|on|at) the (?:living room table|kitchen counter|living room|kitchen)),? (?=(?:put|place|set|stack|move|build|make|pile|arrange|bring|carry|take|get)\b(?!(?:(?!\b(?:the )?(?:red|blue|yellow|green)\b)[^.;])*\b(?:it|them)\b)))"),
               ". $1, ",
               {"living room", "kitchen"}},
              // "do the same with the green block at the bottom and the yellow block on top": the
              // levels
              // say the stack; any other "do the same" (what is the same is not read) is not
              // understood,
              // but for one object and its place ("and do the same with the blue block on S").
              {Regex(
                   R"(\b(?:do|repeat) (?:the same|this|that|likewise)(?: thing)?(?: again)? (?:with|using|for) ((?:the )?(?:red|blue|yellow|green)(?: block| one)? (?:at the bottom|at the base|on the bottom|below|first|lowest)(?:,? and|,)(?: then)? (?:the )?(?:red|blue|yellow|green)(?: block| one)? (?:on top|at the top|above|on it|last|highest))\b)"),
               "build a stack with $1",
               {"same", "repeat"}},
              {Regex(
                   R"(\b(?:(?:do|repeat) (?:the same|this|that|likewise)(?: thing)?(?: again)?|the same goes|likewise) (?:with|using|for)\b(?! (?:the )?(?:red|blue|yellow|green)(?: block| bowl| one)? (?:on|in|at|to) the (?:(?:top|bottom) (?:left|right) corner|(?:top|bottom|left|right) side|middle|handover)(?: of the (?:living room table|kitchen counter|table|counter))? *(?:$|[.;]))[^.;]*)"),
               "\x01$&\x02",
               {"same", "repeat", "likewise"}},
              // "the left bowl ... the right one": the noun of the place-named object before it.
              {Regex(
                   R"(\b(the (?:left|right|top|bottom) (bowl|block)\b[^.;]*?\bthe (?:left|right|top|bottom)) one\b)"),
               "$1 $2",
               {" one"}},
              // "and have the blue block end up in the living room": the block as the subject.
              {Regex(
                   R"(\b(?:have|let|make|get) (the (?:red|blue|yellow|green) (?:block|bowl)) (end up|stay|remain) (in|on|at) the\b)"),
               "$1 should $2 $3 the",
               {"end up", "stay", "remain"}},
              // "the other two" without a noun: the other blocks, counted.
              {Regex(
                   R"(\bthe (other|remaining) (two|three)\b(?! (?:blocks?|bowls?|corners?|sides?|ones?|spots?)\b))"),
               "the $1 $2 blocks",
               {"other", "remaining"}},
              // "the corner that comes before X going clockwise": the one after X the other way.
              {Regex(
                   R"(\b(comes|is|lies|sits|one|corner) (?:just |right |immediately )?before (the (?:top|bottom) (?:left|right) corner),? ((?:going |moving |when going |when moving |if going |if you go )?)clockwise\b)"),
               "$1 after $2 $3counterclockwise",
               {"before"}},
              {Regex(
                   R"(\b(comes|is|lies|sits|one|corner) (?:just |right |immediately )?before (the (?:top|bottom) (?:left|right) corner),? ((?:going |moving |when going |when moving |if going |if you go )?)counterclockwise\b)"),
               "$1 after $2 $3clockwise",
               {"before"}},
              // "swap the red and green blocks around, so that each ends up where the other was":
              // the swap.
              {Regex(R"(\b(swap (?:the|both) [a-z ]+?(?:blocks?|bowls?)) (?:around|round|over)\b)"),
               "$1",
               {"around", "round", "over"}},
              {Regex(
                   R"(,? (?:so that|so) (?:each|they|each one|each of them|both) (?:ends? up|is|are|goes|go|sits?|stands?|takes?|lands?) (?:in |on |at )?(?:where the other(?: one)? (?:was|is|stood|used to be|had been|started)|the other(?: one)?'s (?:place|spot|position))\b)"),
               "",
               {"other"}},
              // "into the blue bowl go the red block and the yellow block": the subjects after
              // their verb.
              {Regex(
                   R"((^|[.;:] |, |and )(?:in|on) (the (?:red|blue|yellow|green) bowl|the bowl) (?:go|goes|belong|belongs|should go|must go|come|comes|should be put|are to go) (the (?:red|blue|yellow|green) block(?:(?:,|, and| and) the (?:red|blue|yellow|green) block)*|the (?:red|blue|yellow|green)(?:(?:,|, and| and) (?:red|blue|yellow|green))+ blocks)\b)"),
               "$1put $3 in $2",
               {" bowl "}},
              // A fronted place with a subject clause: "on the bottom left corner of the counter,
              // the
              // yellow block should sit on the blue block".
              {Regex(
                   R"((^|[.;:] )(?:on|in|at) the ((?:top|bottom) (?:left|right) corner|(?:top|bottom|left|right) side|middle)((?: of the (?:living room table|kitchen counter|table|counter))?), (the (?:red|blue|yellow|green) block) (?:should |must |will |is to |needs to |has to )?(?:sit|sits|be|go|goes|stand|stands|rest|rests|lie|lies|end up|ends up|be stacked|be placed|be put|is stacked|is placed) on (the (?:red|blue|yellow|green) block)\b)"),
               "$1stack $4 on $5 on the $2$3",
               {", the "}},
              // The same without a verb, as a clause of its own ("...: on the top left corner,
              // the red block on the green block; ..."; the place was dropped).
              {Regex(
                   R"((^|[.;:] )(?:on|in|at) the ((?:top|bottom) (?:left|right) corner|(?:top|bottom|left|right) side|middle)((?: of the [a-z]+(?: [a-z]+)?)?), (the (?:red|blue|yellow|green) block) on (?:top of )?(the (?:red|blue|yellow|green) block)(?= *(?:$|[.;])))"),
               "$1stack $4 on $5 on the $2$3",
               {", the "}},
              // "the corner directly above that": above the place just named.
              {Regex(
                   R"(\b(above|below|beneath|under|beside|opposite|across from|left of|right of) that\b(?! (?:corner|side|spot|one|block|bowl|place)))"),
               "$1 it",
               {" that"}},
              // "on the top side, beside it", "on the middle next to the red block": the place is
              // said, and the relation before it, where the semantic layer checks that they agree.
              {Regex(
                   R"(\b((?:on|in|at) the (?:(?:top|bottom) (?:left|right) corner|(?:top|bottom|left|right) side|middle)),? (?:right |just |directly |immediately )?((?:beside|next to|alongside|adjacent to|by) (?:it|them|the (?:(?:red|blue|yellow|green) )?(?:block|bowl)))(?= *(?:$|[.;,]| and\b| then\b)))"),
               "$2 $1",
               {"beside", "next to", "alongside", "adjacent", " by "}},
              // "the left bowl", "the top right bowl": the bowl on that spot (where the text puts
              // one,
              // else where one stands).
              {Regex(R"(\bthe (top|bottom|left|right) bowl\b)"),
               "the bowl on the $1 side",
               {" bowl"}},
              {Regex(R"(\bthe ((?:top|bottom) (?:left|right) corner|middle) bowl\b)"),
               "the bowl on the $1",
               {" bowl"}},
              // "ordered alphabetically by colour": in alphabetical order of the colours.
              {Regex(
                   R"(,? (?:(?:ordered|sorted|arranged|put|placed|stacked|piled) )?alphabetically(?: by (?:their |the )?(?:names of their )?colou?rs?)?\b)"),
               " in alphabetical order of their colours",
               {"alphabetically"}},
              // "put the blocks ..., in this order: red, blue, ...": the order of the blocks.
              {Regex(
                   R"(\b(put|arrange|place|set|position|stack|pile) (?:all )?the (?:four )?blocks\b([^.;:]*?),? in (?:this|the following|that|the) order:? ((?:red|blue|yellow|green)(?:(?:,|, and| and) (?:red|blue|yellow|green))+)\b)"),
               "$1 the blocks in the order of $3$2",
               {" order"}},
              // "the yellow block should be at the bottom of a stack with ...": a stack with it at
              // the
              // bottom.
              {Regex(
                   R"(\b(the (?:red|blue|yellow|green) block) (?:should|must|needs to|has to|is to|will) (?:be|go|sit|stand|end up) (?:at the bottom|at the base|lowest) of (?:a|the|one) (stack|tower|pile),? with )"),
               "build a $2 with $1 at the bottom, ",
               {"bottom of", "base of", "lowest of"}},
              // "drop the red and blue blocks in": into the container just named.
              {Regex(
                   R"(\b((?:drop|put|place|toss|throw|pop|tip|set|lay) (?:them|it|(?:all )?the (?:(?:red|blue|yellow|green)(?:,| and|, and)? )+(?:blocks?|ones?))) in(?= *(?:$|[.;,]| and\b| then\b)))"),
               "$1 in it",
               {" in"}},
              // "on the bottom left corner goes the red block, on the bottom right corner the
              // yellow
              // block": the subject after its verb.
              {Regex(
                   R"((^|[.;:] |, |and )(on|in|at) the ((?:top|bottom) (?:left|right) corner|(?:top|bottom|left|right) side|middle) (?:goes|go|comes|belongs|sits|stands|should go|must go|should be|must be) (the (?:red|blue|yellow|green) (?:block|bowl)))"),
               "$1put $4 $2 the $3",
               {"goes", "go ", "comes", "belongs", "sits", "stands", "be "}},
              {Regex(
                   R"((\bput the (?:red|blue|yellow|green) (?:block|bowl) (?:on|in|at) the [a-z ]+?), (on|in|at) the ((?:top|bottom) (?:left|right) corner|(?:top|bottom|left|right) side|middle) (the (?:red|blue|yellow|green) (?:block|bowl))(?=,| and\b| then\b| *$|[.;]))"),
               "$1, $4 $2 the $3",
               {"put the "}},
              // "to the bottom right corner, which is diagonally across from the top left corner,":
              // the
              // place is named; the relative clause explains it.
              {Regex(
                   R"(\b((?:top|bottom) (?:left|right) corner|(?:top|bottom|left|right) side|middle),? (?:which|that) is (?:the (?:corner|side|spot) )?(?:diagonally |directly |right |just )?(?:across from|opposite to|opposite|facing|next to|beside|above|below|left of|right of|to the left of|to the right of) the (?:(?:top|bottom) (?:left|right) corner|(?:top|bottom|left|right) side|middle)\b,?)"),
               "$1",
               {"which is", "that is"}},
              // "..., the green block first, after it the blue block, ...": "after it" before the
              // next level named is "then" (was left out of the order, silently).
              {Regex(
                   R"(, (?:and )?(?:after it|after that one|after this one|right after it) (?=the (?:red|blue|yellow|green) (?:block|one)\b))"),
               ", then ",
               {"after"}},
              // "..., starting with green at the bottom, then blue, ...", "..., green first, then
              // blue":
              // the levels of the stack the clause builds.
              {Regex(
                   R"((?:, (?:starting with |beginning with |with )?| (?:starting with |beginning with ))((?:the )?(?:red|blue|yellow|green)(?: block)? (?:at the bottom|at the base|first|lowest|on the bottom))(?=,? (?:then|and then|next|followed by) ))"),
               " with $1",
               {"bottom", "base", "first", "lowest"}},
              // "line up the red, yellow and blue blocks" (the lexical pass reads "line" as
              // arrange).
              {Regex(R"(\barrange up\b)"), "arrange", {"arrange up"}},
              // "which one goes on which corner doesn't matter": either way round.
              {Regex(
                   R"([,;] (?:and )?which (?:one|block|of them) goes (?:on|in|to|onto|into) which (?:one|corner|side|spot|bowl) (?:does not|doesn't|do not|don't) matter\b)"),
               "",
               {"matter"}},
              // "the blue and yellow blocks go to S1 and S2, in that order": one each, in that
              // order.
              {Regex(R"(,? in (?:that|this|the same|the given|the said) order(?= *(?:$|[.;,])))"),
               ", respectively",
               {" order"}},
              // "sort the blocks into the bowls by colour (, so that each ends up in the bowl that
              // matches
              // it)": each block into the bowl of its colour.
              {Regex(
                   R"(\b(?:sort|put|place|distribute|arrange|separate|drop) (the (?:(?:red|blue|yellow|green)(?:,| and|, and) )+(?:red|blue|yellow|green) blocks) (?:in|into|between|among) the (?:two )?bowls (?:by|according to|based on) (?:their )?colou?rs?\b(?:,? so that [^.;]*)?)"),
               "put each of $1 in the bowl of the same colour",
               {"bowls"}},
              {Regex(
                   R"(\b(?:sort|put|place|distribute|arrange|separate|drop) (?:the blocks|all the blocks|all blocks|every block|each block|the four blocks) (?:in|into|between|among) the (?:two )?bowls (?:by|according to|based on) (?:their )?colou?rs?\b(?:,? so that [^.;]*)?)"),
               "put each block in the bowl of the same colour",
               {"bowls"}},
              // "leaving the green block out, build ...": the green block takes no part.
              {Regex(
                   R"((^|[.;] )(?:leaving|leave|keeping|keep|setting|set|putting|put) (the (?:red|blue|yellow|green) (?:block|one)) (?:out|aside|apart)(?: of it)?,? (?:and )?([^.;]*?)\bthe other (?:two |three )?blocks\b)"),
               "$1$3the blocks other than $2",
               {"leav", "keep", "set", "put"}},
              {Regex(
                   R"(\bin alphabetical order of (?:their |the )?colou?rs?(?: names| name|'s? names?)?)"),
               "in alphabetical order of their colours",
               {"alphabetical"}},
              // "build a tower in the middle from the other three blocks": a stack of those blocks.
              {Regex(
                   R"(\b(?:build|make|form|assemble|erect|create) (?:a|one) (?:tower|stack|pile)((?: (?:in|on|at) the [^,.;]+?)?) (?:out of|from|using) (the blocks other than the (?:red|blue|yellow|green) (?:block|one)|the other (?:two |three )?blocks|all (?:four |of )?the blocks|the (?:(?:red|blue|yellow|green)(?:,| and|, and) )+(?:red|blue|yellow|green) blocks)\b)"),
               "stack $2$1",
               {"out of", "from", "using"}},
              // "..., while the blue block goes ...": another clause.
              {Regex(
                   R"(,? (?:while|whereas|and meanwhile|meanwhile) (?=the |put |place |move |set |stack ))"),
               ", and ",
               {"while", "whereas", "meanwhile"}},
              // "make a pile of the red block with the blue block on it": B on A.
              {Regex(
                   R"(\b(?:make|build|form|create|erect|assemble) (?:a|one) (?:pile|stack|tower|heap) (?:out )?of (the (?:red|blue|yellow|green) block) with (the (?:red|blue|yellow|green) block) on (?:top of it|top|it)\b)"),
               "stack $2 on $1",
               {" of the "}},
              // "stack A on B and C on A, with B in the bottom right corner": B goes there first.
              {Regex(
                   R"((^|[.;] )([^.;]*?\bon (the (?:red|blue|yellow|green) block)\b[^.;]*?),? with \3 (?:in|on|at) (the (?:(?:top|bottom) (?:left|right) corner|(?:top|bottom|left|right) side|middle))\b)"),
               "$1put $3 on $4, then $2",
               {" with the "}},
              // "stack A over B", "pile A above it": A goes on B (was read as the list A, B from
              // the bottom up, upside down); "stack A under B": B goes on A.
              {Regex(
                   R"(\b((?:stack|pile|heap) (?:up )?(?:the (?:red|blue|yellow|green)(?: block| one)?(?:(?:,| and|, and) (?:the )?(?:red|blue|yellow|green)(?: block| one)?)*(?: blocks)?|(?:red|blue|yellow|green))) (?:directly |right |just |straight )?(?:above|over|atop) ((?:it|that|the (?:red|blue|yellow|green)(?: block| one)?|(?:red|blue|yellow|green))\b)(?! (?:block|bowl|one)\b))"),
               "$1 on $2",
               {" above ", " over ", " atop "}},
              {Regex(
                   R"(\b(stack|pile|heap) (the (?:red|blue|yellow|green)(?: block| one)?|(?:red|blue|yellow|green)) (?:directly |right |just |straight )?(?:under|below|beneath|underneath) (the (?:red|blue|yellow|green)(?: block| one)?|(?:red|blue|yellow|green))\b(?! (?:block|bowl|one)\b))"),
               "$1 $3 on $2",
               {" under", " below ", " beneath "}},
              // "don't move the red block": it stays; any other negated order is not understood
              // (the
              // goal cannot say what must not happen).
              {Regex(
                   R"(\b(?:please )?(?:don't|do not|dont|never) (?:move|touch|disturb|shift|displace|relocate|lift|pick up) (the (?:red|blue|yellow|green) (?:block|bowl))\b)"),
               "leave $1 where it is",
               {"n't", "not", "dont", "never"}},
              // "don't touch the other two", "do not move the bowls", "never move the red and
              // blue blocks": they stay, checked against the moves as any list that stays.
              {Regex(
                   R"(\b(?:please )?(?:don't|do not|dont|never) (?:move|touch|disturb|shift|displace|relocate|lift|pick up) ((?:the (?:red|blue|yellow|green) (?:block|bowl)(?:,| and|, and) )+the (?:red|blue|yellow|green) (?:block|bowl)|(?:both |all )?the (?:(?:red|blue|yellow|green)(?:,| and|, and) )+(?:red|blue|yellow|green) (?:blocks|bowls)|(?:both |all )?(?:the )?(?:two |three )?bowls|both bowls|the other (?:two|three)(?: blocks| ones| bowls)?|the others|the rest)(?: at all)?\b)"),
               "leave $1 where they are",
               {"n't", "not", "dont", "never"}},
              // "(they're fine where they are)", "- it's fine where it is" after what stays: it
              // says the same again.
              {Regex(
                   R"(((?:leave|keep|stay|stays|staying|remain|remains|remaining|where (?:it is|they are))[^.;()]*?) *(?:\( *|-+ *|, *)(?:they're|they are|it's|it is) (?:fine|ok|okay|good|all right|alright|in place|already in place)(?: where (?:they are|it is)| as (?:they are|it is)| there)?(?: *\))?(?= *(?:$|[.;,)])))"),
               "$1",
               {"fine", "ok", "good", "right", "in place"}},
              // "I don't want the red block on the left side; move it to the middle": a negated
              // wish the next clause answers by placing that block on another spot says nothing
              // more (was not understood); any other is not understood, below.
              {Regex(
                   R"((^|[.;:] |, )(?:i|we) (?:do not|don't|no longer) (?:want|need|like) (the (?:red|blue|yellow|green) block) (?:to (?:be|go|stay|sit|end up) )?(?:on|in|at) the ((?:top|bottom) (?:left|right) corner|(?:top|bottom|left|right) side|middle)(?: of the [a-z ]+?)?(?: any more| anymore| there)?(?:[,;.:] *|,? so )(?:so |instead,? )?((?:please )?(?:put|place|set|move|bring|take|carry|stand) )(?:it|\2) ((?:instead )?(?:on|onto|to|in|into|at) the )(?!\3\b))"),
               "$1$4$2 $5",
               {"n't", "not", "no longer"}},
              {Regex(
                   R"(\b(?:don't|do not|dont|never|avoid) [a-z][^.;,]*|\b(?:must not|mustn't|should not|shouldn't|may not|cannot|can't) (?:be|go|end|stay|sit|stand|touch|move|rest|lie)\b[^.;,]*)"),
               "\x01$&\x02",
               {"n't", "not", "dont", "never", "avoid"}},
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

/// True for an adverb of manner that may stand before a clause's verb ("carefully", "gently",
/// "simply", "just"); not the sequence adverbs, which join clauses (finally, lastly, ...).
bool is_manner_adverb(const std::string& token) {
  static const std::set<std::string> sequence{"finally", "lastly",   "firstly",      "secondly",
                                              "thirdly", "fourthly", "subsequently", "only",
                                              "early",   "family",   "likely"};
  static const std::set<std::string> plain{"just", "simply"};
  if (plain.count(token)) return true;
  return token.size() > 4 && token.ends_with("ly") && !sequence.count(token);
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
  static const Regex token(R"([a-z0-9]+(?:['-][a-z0-9]+)*|[^a-z0-9\s])");
  std::vector<std::string> out;
  for (RegexIterator it(text.begin(), text.end(), token), e; it != e; ++it)
    out.push_back(it->str());
  return out;
}

std::string joined(const std::vector<std::string>& tokens) {
  std::string out;
  for (const auto& t : tokens) {
    // The marks of a phrase not understood (reading::ungrounded) hold their phrase tight.
    const bool tight =
        t == "," || t == "." || t == ";" || t == ":" || t == "?" || t == "!" || t == "\x02";
    if (!out.empty() && !tight && out.back() != '\x01') out += ' ';
    out += t;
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
      "neighbouring", "neighboring", "nearest",    "first",     "second",
      "third",        "fourth",      "last",       "final",     "lowest",
      "highest",
      // Particles of taking ("take the top one off the tower"; "off" was read as "below").
      "off",          "out",         "away"};
  return words;
}

/// The lexical pass: descriptions by the colour of a thing, colour terms, colour classes,
/// object nouns and verbs, each looked up in the lexicon.
std::string lexical_pass(const std::string& lowered, const Lexicon& lexicon) {
  std::string s = lowered;
  std::smatch m;
  // "the blocks that are the colours of a blueberry and of a sunflower": both, each by the
  // colour of its thing (left as it is when the lexicon gives one of them no colour).
  if (s.find("colours of") != std::string::npos || s.find("colors of") != std::string::npos) {
    static const Regex described_pair(
        R"(\b(?:the|both|the two) (blocks|cubes|bricks|boxes|bowls|ones) (?:that|which) (?:are|have) the colou?rs of (?:(?:the|a|an|ripe|fresh|clear) )*([a-z]+) and (?:of )?(?:(?:the|a|an|ripe|fresh|clear) )*([a-z]+)\b)");
    std::string done;
    for (int guard = 0; guard < 4 && std::regex_search(s, m, described_pair); ++guard) {
      const std::string kind = m[1] == "bowls" ? "bowl" : "block";
      const std::string first = lexicon.colour_of_thing(m[2]);
      const std::string second = lexicon.colour_of_thing(m[3]);
      done += m.prefix().str() +
              (first.empty() || second.empty() || first == second
                   ? m.str()
                   : "the " + first + " " + kind + " and the " + second + " " + kind);
      s = m.suffix().str();
    }
    s = done + s;
  }
  // "the block that is (has, shares) the colour of (a) lemon", "the block with the colour of
  // grass", "the block coloured like the sky"; by resemblance, which can only be the colour of a
  // block ("the block that looks like a banana", "the block resembling the sky"): a thing the
  // lexicon gives no colour (a chair) is left as it is, and not understood.
  static const Regex described(
      R"(\b(?:the|a|an) ([a-z]+) (?:that|which) (?:is|has|shares|matches|is in) (?:the )?colou?r of (?:(?:the|a|an|ripe|fresh|clear|cloudless|summer|fresh-cut|young|new|dry) )*([a-z]+)\b|\b(?:the|a|an) ([a-z]+) (?:(?:(?:with|of|in|having|sharing|matching) )?the colou?r of|whose colou?r (?:is the same as that of|is the same as|is that of|is the colou?r of|is like|matches that of|resembles that of|is|matches|resembles)) (?:(?:the|a|an|ripe|fresh|clear|cloudless|summer|fresh-cut|young|new|dry) )*([a-z]+)\b|\b(?:the|a|an) ([a-z]+) colou?red like (?:(?:the|a|an|ripe|fresh|clear|cloudless|summer|young|new|dry) )*([a-z]+)\b|\b(?:the|a|an|all the) ([a-z]+) (?:(?:that|which) (?:looks?|appears?|seems?) like|looking like|resembling|(?:that|which) resembles?) (?:(?:the|a|an|ripe|fresh|clear|cloudless|summer|young|new|dry) )*([a-z]+)\b)");
  // "the block that has (is) the same colour as the sky", "the cube of the same colour as the
  // scarlet bowl", "the block coloured the same as grass": the colour of that thing, or the
  // colour word before an object noun.
  static const Regex same_colour(
      R"(\b(?:the|a|an) ([a-z]+) (?:(?:that|which) (?:is|has|shares|is in|matches|comes in) |(?:with|of|in|having|sharing|matching) )?(?:the |exactly the |just the )?same colou?r as (?:(?:the|a|an|ripe|fresh|clear|cloudless|summer|young|new|dry) )*([a-z]+)(?: ([a-z]+))?|\b(?:the|a|an) ([a-z]+) colou?red (?:the same as|just like|like) (?:(?:the|a|an) )*([a-z]+)(?: ([a-z]+))?)");
  std::string out;
  for (int guard = 0; guard < 8 && std::regex_search(s, m, same_colour); ++guard) {
    const int noun = m[1].matched ? 1 : 4;
    const std::string thing = m[noun + 1], after = m[noun + 2].matched ? m[noun + 2].str() : "";
    // "as the red bowl": the colour word of an object noun; "as grass": the thing's colour.
    const bool of_object = !after.empty() && !lexicon.kind_of(after).empty();
    const std::string colour =
        of_object ? lexicon.colour_of(thing) : lexicon.colour_of_thing(thing);
    out += m.prefix().str();
    if (colour.empty()) {
      out += m.str();
    } else {
      out += "the " + colour + " " + m[noun].str();
      if (!of_object && !after.empty()) out += " " + after;
    }
    s = m.suffix().str();
  }
  s = out + s;
  out.clear();
  while (std::regex_search(s, m, described)) {
    int noun = m[1].matched ? 1 : m[3].matched ? 3 : m[5].matched ? 5 : 7;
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
    // A word that starts with a noun of the domain's places but is none of them ("kitchenette",
    // "kitchenfoo", "tablefoo"): a kind of a room WordNet knows is that room ("the kitchenette"
    // is the kitchen); a word it does not know is not understood (was the place whose name it
    // starts with, silently: names are matched as whole words). Plurals, possessives and other
    // words it knows ("counters", "counter's", "counterclockwise") are left to the reading.
    const auto place_word = [&]() -> std::string {
      static const std::vector<std::string> place_nouns{"kitchen", "living",  "room",
                                                        "table",   "counter", "shelf"};
      if (t.size() <= 4 || t.find_first_of("'-") != std::string::npos ||
          !lexicon.kind_of(t).empty())
        return "";
      for (const auto& noun : place_nouns) {
        if (!t.starts_with(noun) || t == noun || t == noun + "s" || t == noun + "es") continue;
        for (const char* room : {"kitchen", "living room"}) {
          if (lexicon.is_kind_of(t, room)) return room;
        }
        return lexicon.known(t) ? "" : ungrounded_later(t);
      }
      return "";
    };
    if (const std::string place = place_word(); !place.empty()) {
      result.push_back(place);
      continue;
    }
    // A noun before a spot that names a kind of room ("kitchenette centre", "the kitchenette top
    // side"): the room, whose area the spot is of (was a spot of no area, the object's own).
    if (i + 1 < tokens.size() && t.size() > 3 && lexicon.kind_of(t).empty()) {
      static const std::set<std::string> spot_starts{"middle", "centre", "center", "top",
                                                     "bottom", "left",   "right",  "corner",
                                                     "side",   "edge",   "upper",  "lower"};
      std::string room;
      if (spot_starts.count(tokens[i + 1])) {
        for (const char* r : {"kitchen", "living room"}) {
          if (room.empty() && lexicon.is_kind_of(t, r)) room = r;
        }
      }
      if (!room.empty()) {
        if (!result.empty() && result.back() == "the") result.pop_back();
        result.push_back("the " + room);
        continue;
      }
    }
    const bool clause_start = result.empty() || is_boundary(result.back());
    // A manner adverb before the verb of a clause ("carefully stack ...", "then quickly put
    // ..."): the clause starts at the verb.
    if (clause_start && i + 1 < tokens.size() && is_manner_adverb(t) &&
        (grammar_verbs().count(tokens[i + 1]) || lexicon.action_of(tokens[i + 1]) != Action::none))
      continue;
    // Verbs at the start of a clause.
    // Not a gerund that opens a phrase of direction ("moving clockwise from ..., put ...").
    static const std::set<std::string> directions{"clockwise", "counterclockwise", "anticlockwise",
                                                  "around", "round"};
    const bool gerund_of_direction =
        t.ends_with("ing") && i + 1 < tokens.size() && directions.count(tokens[i + 1]);
    // Words of exception before what they except ("excluding the red one", "barring the green
    // block") are "except", not verbs of placing: the lexicon reads "excluding" and "barring" as
    // verbs of placing ("..., excluding the red one, on S" was "..., put the red one, on S"), and
    // the exception rules did not know "excepting" or "omitting" (the block was stacked too).
    static const std::set<std::string> exception_words{"excluding", "excepting", "barring",
                                                       "omitting"};
    if (exception_words.count(t) && i + 1 < tokens.size() &&
        (tokens[i + 1] == "the" || tokens[i + 1] == "for" ||
         !lexicon.colour_of(tokens[i + 1]).empty())) {
      result.push_back("except");
      continue;
    }
    if (clause_start && !grammar_verbs().count(t) && !gerund_of_direction) {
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
    // "the warm coloured blocks": the class before its noun.
    static const std::set<std::string> coloured{"coloured", "colored"};
    const std::size_t noun = i + 2 < tokens.size() && coloured.count(tokens[i + 1]) &&
                                     !lexicon.colour_class(base).empty()
                                 ? i + 2
                                 : i + 1;
    const std::string next = noun < tokens.size() ? tokens[noun] : "";
    // "the warm ones", "warm colours": blocks, the objects colour classes sort.
    static const std::set<std::string> colour_nouns{"ones",   "colours", "colors", "tones",
                                                    "shades", "hues",    "tints"};
    const std::string next_kind = next.empty()               ? ""
                                  : colour_nouns.count(next) ? "block"
                                                             : lexicon.kind_of(next);
    if (!next_kind.empty()) {
      // "the warm blocks", and with a quantifier also in the singular: "every cool block".
      const auto colours = lexicon.colour_class(base);
      static const std::set<std::string> quantifiers{"every", "each", "all", "both", "any"};
      const bool quantified = !result.empty() && quantifiers.count(result.back());
      if (!colours.empty() && (next.ends_with("s") || quantified)) {
        // "the warm ones" -> "the red block and the yellow block". A count that is the class's
        // size goes with the article ("the two warm-coloured blocks": was "the two the red
        // block and the yellow block", not understood).
        static const std::vector<std::string> counts{"", "one", "two", "three", "four"};
        if (result.size() >= 2 && colours.size() < counts.size() &&
            result.back() == counts[colours.size()] && result[result.size() - 2] == "the")
          result.pop_back();
        if (!result.empty() && (result.back() == "the" || quantified)) result.pop_back();
        result.push_back(spelled_list(colours, next_kind));
        i = noun;
        continue;
      }
    }
    if (std::string colour = lexicon.colour_of(t); !colour.empty()) {
      result.push_back(colour);
      continue;
    }
    // A word WordNet lacks, before an object noun, by its stem ("viridian"); a thing known for
    // its colour, by that colour ("the lime cube", "the tomato block"). Determiners are no such
    // modifier (WordNet's noun "a", the blood group, has "red cells" in its definition).
    static const std::set<std::string> determiners{
        "a",    "an",    "the",   "one",     "any",   "some", "each",  "every", "that",
        "this", "these", "those", "another", "other", "no",   "which", "what",  "either"};
    if (!next_kind.empty() && !determiners.count(t)) {
      if (std::string colour = lexicon.colour_by_stem(t); !colour.empty()) {
        result.push_back(colour);
        continue;
      }
      if (std::string colour = lexicon.colour_of_modifier(t); !colour.empty()) {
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

/// "stack the yellow block on the red block after putting the red block in the middle" ->
/// "put the red block in the middle, then stack the yellow block on the red block": clauses
/// introduced by after/once + gerund happen first; before + gerund keeps the order.
std::string reorder_after_clauses(const std::string& text, const Lexicon& lexicon) {
  static const Regex after(R"(([^.;]+?),? (after|once|before) ([a-z]+ing) ([^.;]+))");
  // Every match holds " after|once|before <letters>ing ": without one, the search (which tries
  // every start of a clause) cannot match.
  const auto may_match = [](const std::string& t) {
    for (const std::string_view word : {" after ", " once ", " before "}) {
      for (auto at = t.find(word); at != std::string::npos; at = t.find(word, at + 1)) {
        const std::size_t begin = at + word.size();
        std::size_t end = begin;
        while (end < t.size() && t[end] >= 'a' && t[end] <= 'z') ++end;
        if (end < t.size() && t[end] == ' ' && end >= begin + 4 &&
            t.compare(end - 3, 3, "ing") == 0)
          return true;
      }
    }
    return false;
  };
  std::smatch m;
  std::string s = text;
  std::string out;
  while (may_match(s) && std::regex_search(s, m, after)) {
    const std::string verb = canonical_verb(lexicon.action_of(m[3]));
    out += m.prefix().str();
    if (verb.empty()) {
      out += m.str();
    } else if (m[2] == "before") {
      out += m[1].str() + ", then " + verb + " " + m[4].str();
    } else {
      // The clause that moves first cannot refer to a place named after it: "there" becomes
      // the place the main clause names ("move B to S after putting A there").
      static const Regex spot(
          R"(\b(?:top|bottom) (?:left|right) corner|\b(?:top|bottom|left|right) side|\bmiddle)");
      static const Regex there(R"(\bthere\b)");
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

/// "its left (right) side" after the very object the verb moves ("... the kitchen counter ...;
/// put it on its right side", "move the red block to its left side"): the object cannot go on
/// its own side, so "its" is the area the text named last before it, that area's side (was the
/// spot beside the object, silently); with no area named before it, or another object named
/// before that "its" may be, not understood. "move it to its right" (no "side") is a direction
/// from where it is, as before; "its top right corner" is the area's, as before
/// (resolve_area_pronouns).
std::string resolve_its_side_of_the_moved(std::string s) {
  if (s.find("its ") == std::string::npos && s.find("their ") == std::string::npos) return s;
  static const Regex moved_beside_itself(
      R"(\b(?:put|place|set|move|lay|stand|slide|shift|push|bring|take|carry|drop|position|get) (?:it|them|the (?:red|blue|yellow|green) (?:block|bowl|one))(?: (?:down|back|over))? (?:on|onto|on to|to|at|in|into|over to) (?:the )?(?:its|their) (?:((?:left|right) side)|(left|right) hand side)\b(?! of\b)(?!(?: |-)(?:corner|edge|half|part|end)\b))");
  static const Regex area(R"(\b(?:living room table|kitchen counter|table|counter)\b)");
  std::string out;
  std::size_t done = 0;
  for (RegexIterator it(s.begin(), s.end(), moved_beside_itself), e; it != e; ++it) {
    const auto at = static_cast<std::size_t>(it->position(0));
    const std::string before = s.substr(0, at);
    std::string named;
    for (RegexIterator a(before.begin(), before.end(), area), ae; a != ae; ++a) named = a->str();
    // Another object named before may be what "its" is ("put A on the counter. Put B on its
    // right side"): which is not known.
    static const Regex colour(R"(\b(?:red|blue|yellow|green)\b)");
    std::set<std::string> colours;
    for (RegexIterator c(before.begin(), before.end(), colour), ce; c != ce; ++c)
      colours.insert(c->str());
    const std::string moved = it->str();
    if (std::smatch own; std::regex_search(moved, own, colour)) {
      colours.erase(own.str());
      if (!colours.empty()) named.clear();
    } else if (colours.size() > 1) {
      named.clear();
    }
    const std::string spot = (*it)[1].matched ? (*it)[1].str() : (*it)[2].str() + " side";
    const std::string phrase = it->str();
    const auto its = phrase.rfind((*it)[1].matched ? (*it)[1].str() : (*it)[2].str());
    // The phrase up to "its"/"their" (and "the" before it), then the area's spot.
    std::string head = phrase.substr(0, its);
    for (const char* word : {"its ", "their "}) {
      if (head.ends_with(word)) head.erase(head.size() - std::strlen(word));
    }
    if (head.ends_with("the ")) head.erase(head.size() - 4);
    out += s.substr(done, at - done);
    out += named.empty() ? ungrounded(phrase) : head + "the " + spot + " of the " + named;
    done = at + static_cast<std::size_t>(it->length(0));
  }
  return out + s.substr(done);
}

/// "its" before a spot that no object has ("... on the kitchen counter. Then put the yellow
/// block on its top right corner"): the spot of the area the text named last before it.
std::string resolve_area_pronouns(std::string s) {
  if (s.find("its ") == std::string::npos) return s;
  static const Regex its_spot(
      R"(\bits ((?:top|bottom) (?:left|right) corner|(?:top|bottom|left|right) side|middle)\b(?! of\b))");
  static const Regex area(R"(\b(?:living room table|kitchen counter|table|counter)\b)");
  std::string out;
  std::size_t done = 0;
  for (RegexIterator it(s.begin(), s.end(), its_spot), e; it != e; ++it) {
    const auto at = static_cast<std::size_t>(it->position(0));
    const std::string before = s.substr(0, at);
    std::string named;
    for (RegexIterator a(before.begin(), before.end(), area), ae; a != ae; ++a) named = a->str();
    out += s.substr(done, at - done);
    out += named.empty() ? it->str() : "the " + (*it)[1].str() + " of the " + named;
    done = at + static_cast<std::size_t>(it->length(0));
  }
  return out + s.substr(done);
}

/// A sentence that asks for what the sentences before it describe ("Arrange the four blocks that
/// way.", "Set them out like that, one block per corner."): dropped, as it asks for nothing
/// more; its "one per corner (side)" only after a text that places on several corners (sides).
/// Left as it is (not understood) at the start of the text or after no such place.
std::string without_restatements(std::string s) {
  if (!contains_any(s, {" way", " like th", "accordingly", "as described", "as said"})) return s;
  static const Regex restatement(
      R"([.;] (?:now |so |then )?(?:arrange|put|place|set|position|lay|do|have) (?:the (?:two |three |four )?blocks|all (?:the |four |three |two )?blocks|the (?:red|blue|yellow|green) block(?:(?:,| and|, and) the (?:red|blue|yellow|green) block)+|them|them all|all of them|everything|it|this|things)(?: out| up)? (?:that way|this way|like that|like this|accordingly|as described|as said|in that way|in this way)(?:,? (?:with )?one (?:block )?(?:per|on each|in each|to each|on every) (corner|side))?(?=[.;]|$))");
  std::smatch m;
  for (int guard = 0; guard < 4 && std::regex_search(s, m, restatement); ++guard) {
    const std::string before = m.prefix().str();
    const std::string each = m[1].str();
    if (!each.empty() && before.find(" " + each + "s") == std::string::npos) break;
    s = before + m.suffix().str();
  }
  return s;
}

/// A swap's gloss said after it ("swap A and B - each one ends up exactly where the other one
/// started", "... around. Each should end up where the other one is now."): dropped, as it asks
/// for what the swap of two objects does. Only right after a swap of two named objects; any other
/// such sentence is left as it is (not understood).
std::string without_swap_glosses(std::string s) {
  if (!contains_any(s, {"swap "}) || !contains_any(s, {" other"})) return s;
  static const Regex gloss(
      R"(((?:^|[.;:] )swap the (?:red|blue|yellow|green) (?:block|bowl) (?:and|with) the (?:red|blue|yellow|green) (?:block|bowl))(?:,? -+|,|[.;:])? (?:so that |so |that is,? |i\.e\.,? |meaning |which means )?(?:each|each one|each of them|both|both of them|they each|each block|each bowl) (?:should |must |will |is to |are to |has to |have to |needs to |need to |shall |can |then )?(?:end up|ends up|go|goes|move|moves|land|lands|sit|sits|be|is|are|finish|finishes|wind up|winds up)(?: exactly| precisely| just| right)? (?:where|in the place where|in the spot where|on the spot where|at the spot where|at the place where) the other(?: one| block| bowl)? (?:started|starts|was|is now|is|sits now|sits|sat|stood|stands|began|was before|was at first|is at the moment|is right now|currently is|is currently|was originally|originally was)(?: now| at first| before| originally| at the start)?(?=[.;]|$))");
  std::smatch m;
  for (int guard = 0; guard < 2 && std::regex_search(s, m, gloss); ++guard)
    s = m.prefix().str() + m[1].str() + m.suffix().str();
  return s;
}

/// "there is a tower on S; put its top block on X and its bottom block on Y": the stack is
/// introduced to be referred to, so "its top (bottom) block" is the top (bottom) block of the
/// stack on S, and the sentence that introduces it says nothing else. Left as it is (not
/// understood) when no later "its ... block" refers to it.
std::string resolve_introduced_stacks(std::string s) {
  if (s.find("there ") == std::string::npos) return s;
  static const Regex introduced(
      R"((^|[.;:] )there (?:is|stands|sits) (?:a|one) (?:tower|stack|pile|heap) (?:standing |sitting )?(?:on|in|at) the ((?:(?:top|bottom) (?:left|right) corner|(?:top|bottom|left|right) side|middle)(?: of the (?:living room table|kitchen counter|table|counter))?)(?:[.;:,] |,? and ))");
  static const Regex its_level(
      R"(\b(?:its|the stack's|the tower's|the pile's) (top|upper|uppermost|topmost|highest|bottom|lowest|bottommost|base) (block|cube|one)\b)");
  std::smatch m;
  if (!std::regex_search(s, m, introduced)) return s;
  const std::string spot = m[2];
  std::string rest = m.suffix().str();
  std::string out;
  bool referred = false;
  std::smatch l;
  while (std::regex_search(rest, l, its_level)) {
    const std::string level = l[1];
    const bool top = level == "top" || level == "upper" || level == "uppermost" ||
                     level == "topmost" || level == "highest";
    out +=
        l.prefix().str() + "the " + (top ? "top" : "bottom") + " block of the stack on the " + spot;
    rest = l.suffix().str();
    referred = true;
  }
  if (!referred) return s;
  return m.prefix().str() + m[1].str() + out + rest;
}

/// "There is a block on the left side of the table. Carry it to S ...": a block introduced by its
/// place to be referred to; the first "it" of the next sentence is the block on that place, and
/// the introducing sentence says nothing else. Left as it is (not understood) without such an
/// "it", or with two objects named before it in that sentence ("put the blue block on S and the
/// green block on it": "it" may be the blue block).
std::string resolve_introduced_blocks(std::string s) {
  if (!contains_any(s, {"there ", "there's"})) return s;
  static const Regex introduced(
      R"((^|[.;:] )there(?: is|'s| stands| sits| lies) (?:a|one) (block|cube|object|bowl) (?:standing |sitting |lying )?((?:on|in|at) the (?:(?:top|bottom) (?:left|right) corner|(?:top|bottom|left|right) side|middle)(?: of the (?:living room table|kitchen counter|table|counter))?)(?: (?:now|at the moment|currently))?(?:[.;:]|,? and|,) ([^.;]*?)\bit\b)");
  // With two objects named before the "it" ("put the blue block on S and the green block on
  // it") the first may be what it refers to: left as it is.
  static const Regex named_before(R"(\b(?:block|bowl|cube|one)s?\b)");
  // With one object named before it, an "it" that is no landmark of a relation ("move the green
  // block to S and leave it there") is that object: left as it is (was the introduced block,
  // moved although never asked to).
  static const Regex landmark_word(
      R"(\b(?:on|onto|to|of|in|at|into|beside|by|near|next to|under|above|below|beneath|from|with|over|behind) (?:top of )?$)");
  std::smatch m;
  if (!std::regex_search(s, m, introduced)) return s;
  const std::string between = m[4].str();
  const auto named =
      std::distance(RegexIterator(between.begin(), between.end(), named_before), RegexIterator());
  // "There is a block on S. Move the green block to T and leave it there.": whichever block "it"
  // is, it stays where the order leaves it; the sentence introduces nothing the order uses (was
  // not understood).
  static const Regex left_there(R"((?:,? and(?: then)?|, then|,) (?:leave|keep) $)");
  static const Regex there_after(R"(^ (?:there|where it is|in place|alone|as it is)(?=$|[.;]))");
  const std::string after = m.suffix().str();
  if (std::smatch l, t;
      named == 1 && !has(between, landmark_word) && std::regex_search(between, l, left_there) &&
      std::regex_search(after, t, there_after)) {
    static const Regex target(R"(\b(?:on|onto|to|in|into|at) the\b)");
    if (has(l.prefix().str(), target))
      return m.prefix().str() + m[1].str() + l.prefix().str() + t.suffix().str();
  }
  if (named >= 2 || (named == 1 && !has(between, landmark_word))) return s;
  const std::string noun = m[2] == "bowl" ? "the bowl " : "the block ";
  return m.prefix().str() + m[1].str() + m[4].str() + noun + m[3].str() + m.suffix().str();
}

/// "find the blue block and the yellow block. put the first of them on S and the second on T":
/// a pair the text introduces to be referred to by its order ("the first (one) of them", "the
/// second", "the former", "the latter"); the introducing sentence says nothing else. Left as it
/// is (not understood) when nothing later refers to the pair.
std::string resolve_ordinal_references(std::string s) {
  if (!contains_any(s, {"first", "second", "former", "latter"})) return s;
  static const Regex introduced(
      R"((^|[.;:] )(?:find|locate|pick out|look at|consider|take note of|note|there are|you will see|you see|here are|put|take|pick|gather|grab|get)(?: out| up)? (the (?:red|blue|yellow|green) (?:block|bowl)) and (the (?:red|blue|yellow|green) (?:block|bowl))(?: on the table)?[.;:] )");
  static const Regex ordinal(
      R"(\bthe (first|second|former|latter)(?: one)?(?: of them| of the two| of those| of these)?(?= (?:on|in|at|to|into|goes|go|should|must|will|is|needs|ends)\b|,|;|\.|$))");
  std::smatch m;
  if (!std::regex_search(s, m, introduced)) return s;
  const std::string first = m[2], second = m[3];
  std::string rest = m.suffix().str();
  std::string out;
  bool referred = false;
  std::smatch o;
  while (std::regex_search(rest, o, ordinal)) {
    const bool is_first = o[1] == "first" || o[1] == "former";
    out += o.prefix().str() + (is_first ? first : second);
    rest = o.suffix().str();
    referred = true;
  }
  if (!referred) return s;
  return m.prefix().str() + m[1].str() + out + rest;
}

/// "the bottom right corner, the one diagonally across from the top left corner", "the left
/// side, which is opposite the right side": a spot named, then described by its relation to
/// another spot of the grid. The description is checked: where the relation gives the spot named,
/// it says nothing more and is dropped; else which spot the text means is not known: not
/// understood (the phrase marked). Relations the grid cannot compute (next to, beside) are left.
static std::string without_checked_appositions(const std::string& s) {
  if (!contains_any(s, {"the one", "which is", "that is", "the corner", "the side"})) return s;
  static const std::string spot =
      "((?:top|bottom) (?:left|right) corner|(?:top|bottom|left|right) side)";
  static const Regex apposition(
      "\\b" + spot +
      "(,? (?:the one|the corner|the side|the spot|which is|that is)(?: that is| which is| "
      "lying| sitting)? (?:(diagonally) |directly |right |just |straight )?((?:across|opposite)(?: "
      "to| from| of)?|facing|(?:to the )?(?:left|right) of|above|below) the " +
      spot +
      "(?: of the (?:living room |kitchen )?(?:table|counter))?)\\b(?=,|[.;]| *$| and\\b| "
      "then\\b)");
  return replaced_each(s, apposition, [](const std::smatch& m) {
    const std::string named = m[1].str(), from = m[5].str();
    const std::string head = named.ends_with("corner") ? "corner" : "side";
    const std::string relation = relation_of(m[4].str());
    // "diagonally" is said of corners; "opposite"/"across" between corners is the diagonal.
    const bool fits = !(m[3].matched && head != "corner");
    const auto related = related_spot(head, relation, from);
    if (fits && related && *related == named) return named;
    const std::string said = m[2].str();
    const std::size_t words = said.find_first_not_of(", ");
    return named + said.substr(0, words) + ungrounded(said.substr(words));
  });
}

/// "put the blocks in the (four) corners going clockwise, starting with red in the bottom right
/// corner, then blue, yellow and green": a round whose start is said with its first block, the
/// order of the rest after it. Read as the list in that order round the corners from that start
/// ("put the red block, the blue block, ... in the four corners going clockwise, starting at the
/// bottom right corner"). Four different colours, and where the text named the blocks as a list,
/// the same four; else left as it is (not understood).
static std::string with_round_started_with_a_block(const std::string& s) {
  if (!contains_any(s, {"clockwise"})) return s;
  static const std::string colour = "(red|blue|yellow|green)(?: block| one)?";
  static const std::string listed = "the (?:red|blue|yellow|green) block";
  static const Regex round(
      "\\b(put|place|set|arrange|move|position) ((?:all )?(?:the )?(?:four )?blocks|all four of "
      "the "
      "blocks|(?:" +
      listed + "(?:,| and|, and) ){3}" + listed +
      ") (in|on|at|into|onto|to) (the (?:four )?corners(?: of the (?:table|counter|[a-z]+ "
      "(?:table|counter)))?),? "
      "(?:going |moving |working |running |arranged )?(clockwise|counterclockwise|anticlockwise),? "
      "(?:starting|beginning) with (?:the )?" +
      colour +
      " (?:in|on|at) (the (?:top|bottom) (?:left|right))(?: corner)?,? (?:and )?(?:then|followed "
      "by|next) (?:the )?" +
      colour + ",? (?:then )?(?:the )?" + colour + ",? (?:and |then |and then )(?:the )?" + colour +
      "(?= *(?:$|[.;]))");
  std::smatch m;
  if (!std::regex_search(s, m, round)) return s;
  const std::vector<std::string> order{m[6], m[8], m[9], m[10]};
  const std::set<std::string> distinct(order.begin(), order.end());
  if (distinct.size() != 4) return s;
  const std::string list = m[2].str();
  if (list.find(',') != std::string::npos) {
    static const Regex named(R"(\b(red|blue|yellow|green) block\b)");
    std::set<std::string> said;
    for (RegexIterator it(list.begin(), list.end(), named), e; it != e; ++it)
      said.insert((*it)[1].str());
    if (said != distinct) return s;
  }
  const std::string way = m[5] == "anticlockwise" ? "counterclockwise" : m[5].str();
  return m.prefix().str() + m[1].str() + " the " + order[0] + " block, the " + order[1] +
         " block, the " + order[2] + " block and the " + order[3] + " block " + m[3].str() + " " +
         m[4].str() + " going " + way + ", starting at " + m[7].str() + " corner" + m.suffix().str();
}

/// "put the green block on the red block and make sure the pair ends up in the kitchen": a pair
/// (stack, tower) that ends up somewhere is where its base goes, the block the latest "put/stack
/// A on B" before it names as B. Left as it is (not understood) without such a clause.
std::string resolve_pair_of_a_stack(std::string s) {
  if (!contains_any(s, {"the pair", "the stack", "the tower", "the pile", "both of them",
                        "the two of them", "them both", "them together"}))
    return s;
  // Also moved as a whole: "and move them both (together) to the kitchen", "then carry the
  // stack into the living room".
  static const Regex pair(
      R"(\b(?:the pair|the stack|the tower|the pile|the two of them|both of them)(?= (?:ends? up|should end up|must end up|needs to end up|has to end up|goes|go|should go|must go|stays?|should stay|remains?) (?:on|in|at|to) the\b)|\b((?:move|bring|take|carry|transport|send|get|shift|transfer) )(?:them both|them together|both of them|the pair|the stack|the tower|the pile|the two of them)(?: together| as a pair| as one)?(?= (?:to|into|over to|across to) the\b))");
  static const Regex on_base(
      R"(\b(?:put|stack|place|set|pile|move) the (?:red|blue|yellow|green) block on (the (?:red|blue|yellow|green) block)\b)");
  std::smatch m;
  for (int guard = 0; guard < 4 && std::regex_search(s, m, pair); ++guard) {
    const std::string before = m.prefix().str() + m[1].str();
    std::string base;
    for (RegexIterator it(before.begin(), before.end(), on_base), e; it != e; ++it)
      base = (*it)[1].str();
    if (base.empty()) break;
    s = before + base + m.suffix().str();
  }
  return s;
}

/// The text without its questions about the scene (marked by framing_words) when it says
/// something else: they order nothing. "it" at the start of the sentence after a question that
/// names one object is that object ("is the red block on the middle? put it on S"). A text of
/// questions alone is kept as it is (not understood).
std::string without_questions(const std::string& s) {
  static const Regex question(R"(\x01([^\x01\x02]*)\x02\. *)");
  static const Regex object(R"(\bthe (?:red|blue|yellow|green) (?:block|bowl)\b)");
  static const Regex first_it(R"(^([^.;]*?)\bit\b)");
  std::string out;
  std::string named;  // the one object of the question just dropped
  auto at = s.cbegin();
  for (RegexIterator it(s.begin(), s.end(), question), e; it != e; ++it) {
    std::string before(at, (*it)[0].first);
    if (!named.empty())
      before = std::regex_replace(before, first_it, "$1" + named,
                                  std::regex_constants::format_first_only);
    out += before;
    const std::string asked = (*it)[1].str();
    RegexIterator objects(asked.begin(), asked.end(), object);
    named = std::distance(objects, RegexIterator()) == 1 ? objects->str() : "";
    at = (*it)[0].second;
  }
  if (at == s.cbegin()) return s;
  std::string rest(at, s.cend());
  if (!named.empty())
    rest =
        std::regex_replace(rest, first_it, "$1" + named, std::regex_constants::format_first_only);
  out += rest;
  return out.find_first_of("abcdefghijklmnopqrstuvwxyz") == std::string::npos ? s : out;
}

/// A round around the corners said once for the corners after it: "put A on the bottom right
/// corner, then, going counterclockwise from there, B on the next corner and C on the one after
/// that" (also "... B on the next corner counterclockwise and C on the one after that"): each
/// "next corner" and "the one after that" is the next corner that way from the corner before
/// (from the round's own start when it names one). Left as it is without a direction.
std::string with_round_of_corners(const std::string& s) {
  if (!contains_any(s, {"next corner", "after that", "after it", "next one", "following"}))
    return s;
  static const Regex round(
      R"(,? (?:going|moving|working|continuing|proceeding|heading|turning) (clockwise|counterclockwise)(?: (?:around|round)(?: the (?:table|counter))?)?(?: (?:from there|from it|from that corner|(?:starting |beginning )?(?:at|from|with) (the (?:top|bottom) (?:left|right) corner)))?(,?))");
  static const Regex next_corner(
      R"(\bthe next corner\b(?! (?:clockwise|counterclockwise|to the|on the|of|from)\b)|\bthe (?:one|corner) (?:after that|after it|following(?: that| it)?)\b|\bthe next one\b|\bthe following (?:one|corner)\b)");
  static const Regex said_way(R"(\bthe next corner (clockwise|counterclockwise)\b)");
  std::string out;
  std::size_t start = 0;
  while (start < s.size()) {
    std::size_t end = s.find_first_of(".;", start);
    end = end == std::string::npos ? s.size() : end + 1;
    std::string sentence = s.substr(start, end - start);
    start = end;
    std::smatch m;
    std::string way, from = "it";
    if (!std::regex_search(sentence, next_corner)) {
      out += sentence;
      continue;
    }
    if (std::regex_search(sentence, m, round)) {
      way = m[1];
      if (m[2].matched) from = m[2];
      sentence = m.prefix().str() + (m[3].length() > 0 ? "," : "") + m.suffix().str();
    }
    std::string rewritten_sentence;
    std::string rest = sentence;
    bool first = true;
    while (std::regex_search(rest, m, next_corner)) {
      std::string before = m.prefix().str();
      std::string this_way = way;
      if (this_way.empty()) {
        // The way the latest "next corner" before it went.
        const std::string said = rewritten_sentence + before;
        for (RegexIterator it(said.begin(), said.end(), said_way), e; it != e; ++it)
          this_way = (*it)[1];
      }
      if (this_way.empty()) {
        rewritten_sentence += before + m.str();
      } else {
        rewritten_sentence += before + "the next corner " + this_way + " from " +
                              (first && !way.empty() ? from : "it");
        first = false;
      }
      rest = m.suffix().str();
    }
    out += rewritten_sentence + rest;
  }
  return out;
}

/// "Pile the four blocks in the middle. From the top down, the order should be green, yellow,
/// red, blue.": a sentence that gives the order of the levels with its direction, after a
/// sentence that builds a stack, is that stack's list of levels ("... in the middle from the top
/// down: green, yellow, red, blue"). Without a direction it is left as it is (not understood).
std::string with_order_of_levels_said_after(const std::string& text) {
  if (!contains_any(text, {"order", "sequence", "top", "bottom", "base", "up", "down"}))
    return text;
  static const std::string direction =
      R"((?:(?:going|counting|reading|read|listed|listing|counted) )?(?:from (?:the )?(?:top|bottom|base)(?: (?:down|downwards|up|upwards|to (?:the )?(?:top|bottom)))?|(?:top|bottom) to (?:top|bottom)|top[- ]down|bottom[- ]up|going (?:up|down)|(?:starting|beginning) (?:at|from|with) the (?:top|bottom)|upwards|downwards))";
  static const std::string level = R"((?:the )?(?:red|blue|yellow|green)(?: block| one)?)";
  static const Regex order_said(
      R"(\b((?:stack|pile|heap|tower|build)[a-z]*\b[^.;:]*)[.;] (?:()" + direction +
      R"(),? )?(?:the|their|its) (?:order|sequence|ordering)(?: of the (?:blocks|levels))?(?:,? ()" +
      direction +
      R"())?,? (?:should be|must be|is|will be|has to be|needs to be|ought to be|shall be)(?: as follows)?:? ()" +
      level + "(?:(?:,|, then| then|,? and(?: then| finally)?|, finally) " + level +
      R"()+)(?:,? ()" + direction + R"())?(?= *(?:$|[.;])))");
  // The direction as the heading of the list ("Stack all four blocks on S. From the bottom up:
  // green, blue, red, yellow.", "... Bottom to top - red, blue."): the order said with its
  // direction, as above (was not understood). Only a sentence of the direction and the levels.
  static const Regex order_headed(
      R"(\b((?:stack|pile|heap|tower|build)[a-z]*\b[^.;:]*[.;]) (?:(?:the |in )?(?:order|sequence),? )?()" +
      direction + R"()(?::| -|,) ()" + level +
      "(?:(?:,|, then| then|,? and(?: then| finally)?|, finally) " + level +
      R"()+)(?= *(?:$|[.;])))");
  std::string s = text;
  for (int guard = 0; guard < 4; ++guard) {
    std::smatch h;
    if (!std::regex_search(s, h, order_headed)) break;
    // The list names every block of the stack's clause: as many as its count ("all four
    // blocks", "the three blocks"), the colours it names, or the four blocks of "the blocks"
    // (else which blocks the others are, and where, is not said: left as written).
    static const Regex colour(R"(\b(?:red|blue|yellow|green)\b)");
    const std::string clause = h[1].str(), levels = h[3].str();
    std::set<std::string> in_clause, in_levels;
    for (RegexIterator it(clause.begin(), clause.end(), colour), e; it != e; ++it)
      in_clause.insert(it->str());
    for (RegexIterator it(levels.begin(), levels.end(), colour), e; it != e; ++it)
      in_levels.insert(it->str());
    static const Regex two(R"(\b(?:two|both|pair)\b)"), three(R"(\bthree\b)");
    const std::size_t wanted = has(clause, two) ? 2 : has(clause, three) ? 3 : 4;
    if (in_clause.empty() ? in_levels.size() != wanted : in_levels != in_clause) break;
    s = h.prefix().str() + h[1].str() + " " + h[2].str() + ", the order is " + h[3].str() +
        h.suffix().str();
  }
  if (!contains_any(s, {"order", "sequence"})) return s;
  std::smatch m;
  std::string out = s;
  for (int guard = 0; guard < 4 && std::regex_search(out, m, order_said); ++guard) {
    std::string said;
    for (int g : {2, 3, 5}) {
      if (m[g].matched && said.empty()) said = m[g];
    }
    if (said.empty()) break;
    // Only for a stack's clause that is the last of its sentence and says no order or levels of
    // its own (else the order may be another clause's, or contradict: not understood).
    // Any other joiner of clauses too: "... on S and the green and yellow blocks on T", "... but
    // put X on T", "..., the red block goes on T" (was the order of the sentence's last clause).
    static const Regex other_clause(
        R"((?:, and|, then|\bthen|\band (?:put|place|set|move|stack|pile|build|make|then)|\b(?:on|in|at|onto|to) the [^.;]*?(?:\band|,) the|\bbut|\bwhile|\bwhereas|, (?:put|place|set|move|stack|pile|build|make))\b)");
    static const Regex own_levels(
        R"(\b(?:order|(?:at|on) the (?:bottom|top|base)(?! (?:side|left|right))|on top|lowest|highest|from the (?:top|bottom)|with|(?:on|onto|atop|above|over|below|under|beneath) (?:top of )?the (?:red|blue|yellow|green))\b)");
    if (has(m[1].str(), other_clause) || has(m[1].str(), own_levels)) break;
    // An order naming a block the stack's clause does not, where that clause names its blocks
    // ("stack the red and blue blocks on S. From the bottom up, the order is red, blue, green"):
    // not understood (was the third block added to the stack).
    static const Regex colour(R"(\b(?:red|blue|yellow|green)\b)");
    const std::string clause = m[1].str();
    const std::string levels = m[4].str();
    bool foreign = false;
    if (has(clause, colour)) {
      for (RegexIterator it(levels.begin(), levels.end(), colour), e; it != e; ++it) {
        if (!has(clause, Regex("\\b" + it->str() + "\\b"))) foreign = true;
      }
    }
    if (foreign) break;
    const auto first_of = [&](std::initializer_list<const char*> words) {
      std::size_t at = std::string::npos;
      for (const char* w : words) at = std::min(at, said.find(w));
      return at;
    };
    const bool downwards = first_of({"top", "down"}) < first_of({"bottom", "base", "up"});
    out = m.prefix().str() + m[1].str() +
          (downwards ? " from the top down: " : " from the bottom up: ") + m[4].str() +
          m.suffix().str();
  }
  // A heading rewritten above that no order of levels took stays as it was written.
  if (out == s && s != text) return text;
  return out;
}

/// True when a sentence only says which robots carry blocks between the rooms ("Use mobile1 for
/// any carrying between the rooms.", "the mobile robots can carry blocks where needed",
/// "whichever mobile robot is free can do the carrying"): it names a robot and a word of carrying,
/// and no object, colour, place, target, order of placing or negation. The goal names no robot,
/// so such a sentence asks for nothing the goal does not.
bool only_says_who_carries(const std::string& sentence) {
  bool robot = false, carrying = false;
  static const std::set<std::string> carry_words{
      "carry",        "carries",   "carrying",     "carried",    "transport", "transports",
      "transporting", "ferry",     "ferries",      "ferrying",   "haul",      "hauling",
      "deliver",      "delivers",  "delivering",   "deliveries", "shuttle",   "shuttling",
      "transfer",     "transfers", "transferring", "transfering"};
  static const std::set<std::string> content_words{
      "red", "blue", "yellow", "green", "bowl", "bowls", "corner", "corners", "side", "sides",
      "middle", "top", "bottom", "left", "right", "centre", "center", "table", "counter", "shelf",
      "put", "place", "set", "stack", "pile", "build", "arrange", "swap", "line", "order", "there",
      "here", "not", "never", "no", "nothing", "none", "without", "except", "instead", "kitchen",
      "living", "handover", "tower",
      // Objects said by a quantifier or a pronoun, and places said by "across", "over",
      // "its own (room)": the sentence may ask for more than who carries.
      "every", "all", "both", "others", "rest", "everything", "them", "it", "those", "these",
      "across", "over", "own"};
  const auto tokens = tokens_of(sentence);
  for (std::size_t i = 0; i < tokens.size(); ++i) {
    const std::string& t = tokens[i];
    if (content_words.contains(t) || t.ends_with("n't")) return false;
    // Objects said by a set or a count ("the remaining blocks", "two more blocks", "the other
    // ones", "one block") or a room by its robot ("to its room"): more than who carries (was
    // dropped, silently).
    static const std::set<std::string> set_words{"remaining", "more", "leftover", "its"};
    static const std::set<std::string> counted{"one", "a", "two", "three", "four", "other"};
    static const std::set<std::string> objects{"block", "blocks", "cube",  "cubes",
                                               "ones",  "two",    "three", "four"};
    if (set_words.contains(t)) return false;
    if (counted.contains(t) && i + 1 < tokens.size() && objects.contains(tokens[i + 1]))
      return false;
    // A target: "to the kitchen", "into the other room" names a place ("to the other" does not).
    if ((t == "to" || t == "into" || t == "onto") && i + 1 < tokens.size() &&
        tokens[i + 1] == "the" && (i + 2 >= tokens.size() || tokens[i + 2] != "other"))
      return false;
    if (t == "robot" || t == "robots" ||
        (t.starts_with("mobile") && t.size() > 6 &&
         t.find_first_not_of("0123456789", 6) == std::string::npos))
      robot = true;
    if (carry_words.contains(t)) carrying = true;
  }
  return robot && carrying;
}

/// The text without its sentences (or clauses after ";") and leading phrases ("using mobile1 for
/// the carrying, ...") that only say who carries (only_says_who_carries); a text of such
/// sentences alone is kept as it is (not understood).
std::string without_carrier_sentences(const std::string& s) {
  if (!contains_any(s, {"robot", "mobile"})) return s;
  std::string out;
  std::size_t start = 0;
  bool dropped = false;
  while (start < s.size()) {
    std::size_t end = s.find_first_of(".;", start);
    end = end == std::string::npos ? s.size() : end + 1;
    std::string piece = s.substr(start, end - start);
    // "Using mobile1 for any carrying, get A onto S": a leading phrase that only says who
    // carries, before the order.
    static const Regex leading(R"(^ *(?:using|employing|with the help of|letting|having) [^,]+, )");
    if (std::smatch m; std::regex_search(piece, m, leading) && only_says_who_carries(m.str())) {
      piece = m.suffix().str();
      dropped = true;
    }
    if (only_says_who_carries(piece)) {
      dropped = true;
      // The sentence's own end stays when it closes the text before (". ... ; who carries.").
      if (!out.empty() && piece.back() == '.' && out.back() == ';') out.back() = '.';
    } else {
      out += piece;
    }
    start = end;
  }
  if (!dropped || out.find_first_of("abcdefghijklmnopqrstuvwxyz") == std::string::npos) return s;
  return out;
}

}  // namespace

/// A statement that leaves an object free ("where the blue block ends up doesn't matter", "it
/// does not matter where red goes", "the green block can go anywhere", "the yellow block can stay
/// wherever it is", "the blue block isn't part of this, ignore it", "ignore the red block"): it
/// asks nothing of the object, said as what stays where it is ("X can stay where it is"), which
/// the reading drops where nothing else in the text moves X and does not understand where
/// something does (the statement would contradict the rest). "X is not part of this" keeps its
/// words in a text that builds a stack (read with the stack's blocks); elsewhere it is the same
/// statement. Was not understood.
static std::string with_free_objects_as_stays(const std::string& s) {
  static const std::string object = "((?:the )?(?:red|blue|yellow|green)(?: block| bowl| one)?)";
  static const std::string start = "(^|[.;:!] *|,? (?:and|but|while) |, )";
  static const std::string end = "(?= *(?:$|[.;!]|,? (?:and|but|while|then) ))";
  static const std::string no_matter =
      "(?:doesn't|does not|don't|do not|won't|will not|shouldn't|should not) matter";
  static const std::string ends_up =
      "(?:ends up|end up|goes|lands|is put|is placed|winds up|will end up|should go|is|sits|gets "
      "put)";
  static const std::vector<Rewrite> free_forms{
      {Regex(start + "where " + object + " " + ends_up + " " + no_matter + "(?: at all)?" + end),
       "$1$2 can stay where it is",
       {"matter"}},
      {Regex(start + "it " + no_matter + " where " + object + " " + ends_up + end),
       "$1$2 can stay where it is",
       {"matter"}},
      {Regex(start + object +
             " can (?:go|be|end up|be put|be placed|sit|stay|remain|be left) "
             "(?:anywhere|wherever)(?: (?:it is|it happens to be|it likes|it stands|you like|you "
             "want|is convenient))?" +
             end),
       "$1$2 can stay where it is",
       {"anywhere", "wherever"}},
      {Regex(start + object +
             " (?:is not|is no|isn't) (?:a )?part of (?:this|the task|the job|it)(?:,| -|;|,? and) "
             "(?:so |just |please )?(?:ignore|leave|skip) (?:it|the (?:red|blue|yellow|green) "
             "(?:block|bowl|one))(?: alone| be| out)?" +
             end),
       "$1$2 is not part of this",
       {"part of"}},
      {Regex(start + "(?:just |please |simply )?(?:ignore|disregard) " + object + end),
       "$1$2 can stay where it is",
       {"ignore", "disregard"}},
      {Regex(start + object + " can be (?:ignored|disregarded)" + end),
       "$1$2 can stay where it is",
       {"ignored", "disregarded"}},
      {Regex(start + object + " (?:" + no_matter + "|is not important|isn't important)" + end),
       "$1$2 can stay where it is",
       {"matter", "important"}},
      // A set that may go anywhere ("the other blocks can go anywhere", "the rest can be
      // anywhere").
      {Regex("\\b((?:blocks|bowls|ones|others|rest)(?: both| all)?) (?:can|may) (?:go|be|end "
             "up|be put|be placed) (?:anywhere|wherever)(?: (?:they like|you like|you want))?" +
             end),
       "$1 can stay where they are",
       {"anywhere", "wherever"}},
      // A list that may stay wherever it is ("the other blocks can stay wherever they are").
      {Regex("\\b(can|may) (?:stay|remain|be left) wherever (?:they are|they happen to be|they "
             "stand|they like)" +
             end),
       "$1 stay where they are",
       {"wherever"}},
  };
  std::string out = s;
  for (const auto& rewrite : free_forms) out = rewritten(out, rewrite);
  // A bare colour as the subject of such a statement: the object of that colour ("red can stay
  // where it is" is read only at a sentence's start).
  static const Rewrite bare_subject{
      Regex(
          R"((^|[.;:!] *|,? (?:and|but|while) |, )(red|blue|yellow|green) (?=can stay where it is\b))"),
      "$1the $2 one ",
      {"can stay where it is"}};
  out = rewritten(out, bare_subject);
  static const Regex stack_word(R"(\b(?:stack|stacked|tower|pile|piled|heap)\b)");
  if (contains_any(out, {"part of"}) && !has(out, stack_word)) {
    static const Rewrite not_part{
        Regex(start + object + " (?:is not|is no|isn't) (?:a )?part of (?:this|the task|the job)" +
              end),
        "$1$2 can stay where it is",
        {"part of"}};
    out = rewritten(out, not_part);
  }
  return out;
}

/// "move A, B and C to S and stack them there" (also "..., then stack them (up) on it / on top of
/// each other", "... to S. Stack them there."): one stack of them on S, "stack A, B and C on S",
/// whatever S is (a spot, a spot of an area, an area, a block), so that what follows ("in that
/// order", "with A at the bottom", "with B on top") is the stack's own order, read as for any
/// stack. Was read by two rules (a rewrite for a spot of the table, the clause grammar's chain for
/// the rest): "..., with the yellow block on top" put it and the second block both on the first,
/// "move A and B onto C and stack them there" put both on C, silently.
static std::string with_moved_blocks_stacked(const std::string& s) {
  static const std::string colour = "(?:red|blue|yellow|green)";
  static const std::string item = "(?:the )?" + colour + "(?: block| one)?";
  static const std::string list =
      "the " + colour + "(?: block| one)?(?:(?:,|, and| and) " + item + ")+(?: blocks)?";
  static const std::string every =
      "(?:all (?:of )?the (?:(?:two|three|four) )?blocks|all (?:two|three|four) blocks|the "
      "(?:two|three|four) blocks)(?: (?:except|but|apart from|other than|besides) (?:for )?the " +
      colour + " (?:block|one))?";
  static const std::string place =
      "the (?:(?:(?:top|bottom) (?:left|right) corner|(?:top|bottom|left|right) "
      "side|middle|centre|center)(?: of the [a-z]+(?: [a-z]+)?)?|" +
      colour + " (?:block|one)|shelf|table|counter|kitchen counter|living room table)";
  static const Rewrite moved_then_stacked{
      Regex("\\b(?:move|put|bring|carry|take|place|set|get) (" + list + "|" + every +
            ") (?:over )?(?:to|on|onto|on top of|at) (" + place +
            "),? ?(?:,? and(?: then)?|,? then|[.;] (?:then )?(?:now )?) ?(?:stack|pile|heap) "
            "them(?: all)?(?: up)?(?: there| on it|(?: on top of| on) (?:each other|one another)| "
            "together)?(?= *(?:$|[.;,]|and\\b|then\\b|with\\b|in (?:that|this|the same|the "
            "given|the listed|(?:the )?reverse|the opposite|reversed) order\\b|(?:from the "
            ")?(?:bottom|base|top)\\b|" +
            colour + "\\b))"),
      "stack $1 on $2",
      {" them"}};
  return rewritten(s, moved_then_stacked);
}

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
  s = without_surface_marks(without_discourse(s));
  // A clause that opens with an object's bare noun before its place ("Bowl to top side, out of
  // the way.", "cube onto the middle"): that object, not a verb (the lexical pass read "bowl" as
  // one, "put to top side").
  static const Rewrite bare_noun_first{
      Regex(
          R"((^|[.;:!?] *|, then |, and |; then )(bowl|cube|box|brick) (?=(?:to|onto|into|on|in|at|over to) (?:the )?[a-z]))"),
      "$1the $2 ",
      {"bowl", "cube", "box", "brick"}};
  s = rewritten(s, bare_noun_first);
  // A sentence that grants a free order ("Any order within each pair is fine.", "Either way round
  // is fine.", "The order within each pair doesn't matter.", "The order is up to you."): one form,
  // which the parser checks against the goal (the groups it speaks of must leave their order free).
  static const Regex free_order_sentence(
      R"((^|[.;!?] *)(?:(?:any|either|whichever|whatever) (?:order|way round|way around|arrangement|sequence)|(?:either|both) ways?(?: round| around)?)(?: (?:within|in|inside|for) (?:each|every|both|the|either) (pair|group|couple|two)s?)? (?:is|are|will be|would be|works) (?:fine|ok|okay|alright|all right|good|acceptable)(?: (?:with|by|for) me)? *(?=[.;!?]|$)|(^|[.;!?] *)(?:the )?(?:order|sequence|arrangement)(?: (?:within|in|inside|for) (?:each|every|the|either) (pair|group|couple)s?)? (?:does not|doesn't|do not|don't|won't|will not) matter *(?=[.;!?]|$)|(^|[.;!?] *)(?:the )?(?:order|sequence)(?: (?:within|in|inside|for) (?:each|every|the|either) (pair|group|couple)s?)? (?:is )?up to you *(?=[.;!?]|$))");
  if (contains_any(s, {"order", "way", "arrangement", "sequence"}))
    s = replaced_each(s, free_order_sentence, [](const std::smatch& m) {
      const std::string lead = m[1].str() + m[3].str() + m[5].str();
      const std::string group = m[2].str() + m[4].str() + m[6].str();
      if (group.empty()) return lead + "either order is fine";
      return lead + "either order in each " + (group == "group" ? "group" : "pair") + " is fine";
    });
  // "the non-red blocks", "every non-crimson cube": the objects not of that colour (before the
  // lexical pass, which would read the compound "non-red" by its head, red).
  static const Rewrite non_colour_plural{
      Regex(R"(\b(?:the |all the |all )?non-([a-z]+)[- ]((?:coloured |colored )?[a-z]+s)\b)"),
      "the $2 that are not $1",
      {"non"}};
  static const Rewrite non_colour_singular{
      Regex(R"(\b(every|each|any) non-([a-z]+)[- ]((?:coloured |colored )?[a-z]+)\b)"),
      "$1 $3 that is not $2",
      {"non"}};
  s = rewritten(rewritten(s, non_colour_plural), non_colour_singular);
  // "the two blocks with warm colours", "the two with cool colours": the warm (cool) blocks.
  static const Rewrite with_temperature{
      Regex(
          R"(\bthe (?:two )?(?:(?:blocks|cubes|bricks|boxes|ones) )?(?:with|of|in|having) (warm|cool)(?:er)?(?: |-)colou?r(?:s|ed)?\b)"),
      "the $1 blocks",
      {"warm", "cool"}};
  s = rewritten(s, with_temperature);
  // "that table's corner", "the same counter": the area named before.
  static const Rewrite demonstrative_area{
      Regex(R"(\b(?:that|this|the same) (table|counter)\b)"), "the $1", {"table", "counter"}};
  s = rewritten(s, demonstrative_area);
  // "everything else", "all the rest": the other blocks (was every block, the one named too).
  static const Rewrite everything_else{
      Regex(R"(\b(?:everything else|all else|every other thing|all the rest|the rest of them)\b)"),
      "the other blocks",
      {"else", "rest", "other thing"}};
  s = rewritten(s, everything_else);
  // "Also, somewhere on the table, stack ...": an added sentence, the area as its place. "Apart
  // from that, put ...", "Besides that, ...", "Other than that, ..." as a sentence's opener add an
  // order too (an exception needs a list to leave out of: "all but the red block" is not these).
  static const Rewrite added_sentence{
      Regex(
          R"((^|[.;:] *)(?:also|additionally|in addition|(?:apart from|aside from|besides|other than) (?:that|this)|besides|plus),? )"),
      "$1",
      {"also", "addition", "besides", "plus", "apart from", "aside from", "other than"}};
  static const Rewrite anywhere_on{
      Regex(R"(\b(?:somewhere|anywhere) (on|in|at) the\b)"), "$1 the", {"where"}};
  s = rewritten(rewritten(s, added_sentence), anywhere_on);
  for (const auto& rewrite : framing_words()) s = rewritten(s, rewrite);
  s = without_writers_wrappers(s);
  // "the green bowl (should be) on S, holding the red and yellow blocks": with them in it (before
  // the lexical pass, which reads "holding" after a comma as a verb of its own).
  static const Rewrite bowl_holding{
      Regex(
          R"(\b((?:red |blue |yellow |green )?bowl\b[^.;,]*?),? (?:holding|containing|that holds|which holds|that contains|which contains) (the (?:red|blue|yellow|green)(?: block)?(?:(?:,| and|, and) (?:the )?(?:red|blue|yellow|green)(?: block)?)*(?: blocks)?)(?= *(?:$|[.;,]| and\b)))"),
      "$1 with $2 in it",
      {"holding", "contain", "holds"}};
  s = rewritten(s, bowl_holding);
  s = without_carrier_sentences(without_questions(lexical_pass(s, lexicon)));
  s = with_unresolved_corrections(with_surface_grammar(s));
  s = resolve_ordinal_references(s);
  s = with_moved_blocks_stacked(s);
  s = with_free_objects_as_stays(s);
  // "the blocks on the sides, red on the left one": "the left one" after "sides" in its sentence
  // is that side (as "the top left one" after "corners").
  static const Rewrite side_one{
      Regex(R"(\b(sides\b[^.;]*?\bthe (?:left|right|top|bottom)) one\b)"), "$1 side", {"sides"}};
  for (int guard = 0; guard < 4; ++guard) {
    const std::string before = s;
    s = rewritten(s, side_one);
    if (s == before) break;
  }
  // "with the green block as its base (as the bottom, as its foundation)": that level at the
  // base, as "at the base" is read (was not understood before a second level, "..., the yellow
  // block on it, and the red block on top").
  static const Rewrite as_its_base{
      Regex(
          R"(\b(with (?:the )?(?:red|blue|yellow|green)(?: block| one)?) as (?:its|the|their) (?:base|bottom|foundation|bottom level|lowest level)\b)"),
      "$1 at the base",
      {" as "}};
  s = rewritten(s, as_its_base);
  for (const auto& rewrite : split_place_lists()) s = rewritten(s, rewrite);
  s = resolve_its_side_of_the_moved(s);
  // A free order said after a clause that stacks ("stack red on blue on the middle, in any
  // order", "put the blocks in a tower, either way round"): a stack has no order the goal leaves
  // free, not understood (the remark was dropped and the stack read in the order said,
  // silently). After a clause of distinct places ("..., and put the warm blocks in the two right
  // corners, either way round") it is dropped later, as before.
  static const Regex free_order_clause(
      R"(,? (?:in any order|in whatever order|in no particular order|in any sequence|in either order|either way round|either way around|whichever way round|in either arrangement)\b)");
  static const Regex stacks(
      R"(\b(?:stack|stacked|stacking|pile|piled|heap|tower|on top|(?:on|onto|atop|on top of) (?:the )?(?:red|blue|yellow|green)\b(?! (?:bowl|one's|block's)))\b)");
  static const Regex spread(
      R"(\b(?:corners|sides|spots|places|positions|each|other|bowl|kitchen|room|living room|different|separate|distinct)\b)");
  if (contains_any(s, {" order", " round", " around", " sequence", " arrangement"}))
    s = replaced_each(s, free_order_clause, [](const std::smatch& m) {
      const std::string before = m.prefix().str();
      std::size_t start = 0;
      for (const char* joint :
           {".", ";", ":", "!", "?", ", and ", ", then ", ", but ", " and then "}) {
        const auto at = before.rfind(joint);
        if (at != std::string::npos) start = std::max(start, at + std::strlen(joint));
      }
      const std::string clause = before.substr(start);
      // Marked inside its leading space, which the later drop of the remark needs.
      if (has(clause, stacks) && !has(clause, spread)) {
        const std::string phrase = m.str();
        const auto word = phrase.find_first_not_of(", ");
        return phrase.substr(0, word) + ungrounded(phrase.substr(word));
      }
      return m.str();
    });
  for (const auto& rewrite : place_words()) s = rewritten(s, rewrite);
  // "Clockwise from the top right corner: red, blue, yellow, green (- one block per corner)": a
  // round headed by its start, its list of blocks after the colon (the list was read alone, as
  // blocks on distinct corners, the round lost).
  static const std::string colour = R"((?:the )?(?:red|blue|yellow|green)(?: block| one)?)";
  static const Rewrite headed_round{
      Regex(
          R"((^|[.;] *)(clockwise|counterclockwise),? (?:starting |beginning )?(?:from|at) (the (?:top|bottom) (?:left|right) corner(?: of the (?:living room table|kitchen counter|table|counter))?),? *: *()" +
          colour + "(?:(?:,|, and| and) " + colour +
          R"(){1,3})(?:,? *-* *(?:one (?:block |cube )?(?:per|on each|in each|to each|for each) corner|one each))?(?= *(?:$|[.;])))"),
      "$1put $4 going $2 from $3",
      {"clockwise"}};
  s = rewritten(s, headed_round);
  // "On the top side of the table, blue with red on top": a fronted spot of a stack said as its
  // base with its top, the stack's place (was not understood).
  static const Rewrite fronted_stack{
      Regex(
          R"((^|[.;] *)((?:on|at|in) the (?:(?:top|bottom|left|right) side|(?:top|bottom) (?:left|right) corner|middle)(?: of the [a-z]+(?: [a-z]+){0,2})?),? ((?:the )?(?:red|blue|yellow|green)(?: block)? with (?:the )?(?:red|blue|yellow|green)(?: block)? on (?:top|top of it))(?= *(?:$|[.;])))"),
      "$1$3 $2",
      {" with "}};
  s = rewritten(s, fronted_stack);
  // "On the top side, red on blue." as a sentence of its own: a fronted place of a stack said as
  // a chain of two (bare colours too), the stack's place (was red on blue, the place dropped,
  // silently), also after a heading ("Two stacks: on S, red on blue; on T, ...").
  static const Rewrite fronted_chain{
      Regex(
          R"((^|[.;:] *)((?:on|at|in) the (?:(?:top|bottom|left|right) side|(?:top|bottom) (?:left|right) corner|middle|centre|center)(?: of the [a-z]+(?: [a-z]+){0,2})?),? ((?:the )?(?:red|blue|yellow|green)(?: block| one)? (?:on|on top of|onto|atop) (?:the )?(?:red|blue|yellow|green)(?: block| one)?)(?= *(?:$|[.;])))"),
      "$1stack $3 $2",
      {", "}};
  s = rewritten(s, fronted_chain);
  // Two chains after one fronted place ("On the top side, red on blue and green on yellow."):
  // which of them stands there is not said, not understood (was both chains without the place).
  static const Rewrite fronted_chains{
      Regex(
          R"((^|[.;:] *)((?:on|at|in) the (?:(?:top|bottom|left|right) side|(?:top|bottom) (?:left|right) corner|middle|centre|center)(?: of the [a-z]+(?: [a-z]+){0,2})?,? (?:the )?(?:red|blue|yellow|green)(?: block| one)? (?:on|on top of|onto|atop) (?:the )?(?:red|blue|yellow|green)(?: block| one)?,? and (?:the )?(?:red|blue|yellow|green)(?: block| one)? (?:on|on top of|onto|atop) (?:the )?(?:red|blue|yellow|green)(?: block| one)?)(?= *(?:$|[.;])))"),
      "$1\x01$2\x02",
      {", "}};
  s = rewritten(s, fronted_chains);
  // "put yellow in the middle with red on top": bare colours of a placement with its top level
  // said by "with", the objects of those colours ("the yellow one", "the red one"), as they are
  // read when said so (was not understood).
  static const Rewrite bare_with_on_top{
      Regex(
          R"(\b((?:put|place|set|move|stand) (?:the )?(?:red|blue|yellow|green)(?: block| one)? (?:on|in|onto|into|to|at) the [^.;,]*? with )(red|blue|yellow|green) (?=on top\b(?! of\b)))"),
      "$1the $2 one ",
      {"with "}};
  s = rewritten(s, bare_with_on_top);
  static const Rewrite bare_before_with_on_top{
      Regex(
          R"((^|[.;:] *|, then |, and |\bthen )(put|place|set|move|stand) (red|blue|yellow|green) (?=(?:on|in|onto|into|to|at) the [^.;,]*? with the (?:red|blue|yellow|green) (?:one|block) on top\b))"),
      "$1$2 the $3 one ",
      {"with the "}};
  s = rewritten(s, bare_before_with_on_top);
  s = with_placements_after_with(with_round_from_there(with_chained_levels(s)));
  s = with_them_of_a_described_list(s);
  s = with_unread_conditions_marked(s);
  s = with_round_of_corners(s);
  s = resolve_pair_of_a_stack(s);
  s = with_round_started_with_a_block(without_checked_appositions(s));
  for (const auto& rewrite : sentence_rewrites()) s = rewritten(s, rewrite);
  s = with_corners_of_a_pair(with_order_of_levels_said_after(s));
  s = resolve_area_pronouns(s);
  // "going clockwise around the kitchen counter from its top left corner": the round from that
  // corner of the area it goes around (the area and the start were read as two places, the start
  // lost: "clockwise placement without a start").
  static const Rewrite round_around_area{
      Regex(
          R"(\b(clockwise|counterclockwise) (?:around|round|along the edge of|about) the ((?:living room |kitchen )?(?:table|counter))(?:'s corners)?,? (?:starting |beginning )?(?:from|at) the ((?:top|bottom) (?:left|right) corner)(?: of the (?:living room table|kitchen counter|table|counter))?)"),
      "$1 from the $3 of the $2",
      {"around", "round", "edge", "about"}};
  s = rewritten(s, round_around_area);
  // "A and B ..., one in the bottom left corner (of the counter) and the other in the bottom
  // right corner": one each on the two corners of that side, either way round (was not
  // understood). Two corners of no one side ("one in the top left corner and the other in the
  // bottom right corner") are left as they were (not understood).
  static const Regex one_and_the_other(
      R"(,? one (?:in|on|at|goes (?:in|on|to)|should go (?:in|on|to)) the ((?:top|bottom) (?:left|right) corner)( of the (?:living room table|kitchen counter|table|counter))? and the other (?:one )?(?:in|on|at|goes (?:in|on|to)|should go (?:in|on|to)) the ((?:top|bottom) (?:left|right) corner)( of the (?:living room table|kitchen counter|table|counter))?(?= *(?:$|[.;,])))");
  if (contains_any(s, {"the other"}))
    s = replaced_each(s, one_and_the_other, [](const std::smatch& m) {
      const std::string a = m[1].str(), b = m[3].str();
      const auto words = [](const std::string& c) {
        return std::pair{c.substr(0, c.find(' ')),
                         c.substr(c.find(' ') + 1, c.rfind(' ') - c.find(' ') - 1)};
      };
      const auto [a_row, a_col] = words(a);
      const auto [b_row, b_col] = words(b);
      std::string side;
      if (a_row == b_row && a_col != b_col) side = a_row;
      if (a_col == b_col && a_row != b_row) side = a_col;
      if (side.empty()) return m.str();
      // The area said with either corner; two different ones are left as they were.
      const std::string of_a = m[2].str(), of_b = m[4].str();
      if (!of_a.empty() && !of_b.empty() && of_a != of_b) return m.str();
      return ", on the " + side + " corners" + (of_a.empty() ? of_b : of_a);
    });
  s = resolve_introduced_stacks(s);
  s = resolve_introduced_blocks(s);
  s = without_restatements(s);
  s = without_swap_glosses(s);
  s = reorder_after_clauses(s, lexicon);
  // "place the red block followed by the yellow block on it": the second after the first, as
  // "and then" (the parser read "by the yellow block" as a landmark and dropped it, silently).
  static const Rewrite followed_by{
      Regex(
          R"(\b((?:the )?(?:red|blue|yellow|green)(?: block| one)?),? followed by ((?:the )?(?:red|blue|yellow|green)(?: block| one)?)\b)"),
      "$1 and then $2",
      {"followed by"}};
  s = rewritten(s, followed_by);
  // "put A and B on the top left corner and the top right corner": one each, in the order said.
  static const Rewrite paired_places{
      Regex(
          R"(\b((?:put|place|set|move|position|stand) the (?:red|blue|yellow|green) (?:block|bowl)(?:, | and |, and )the (?:red|blue|yellow|green) (?:block|bowl) (?:on|in|to|at) the (?:(?:top|bottom) (?:left|right) corner|(?:top|bottom|left|right) side|middle) and the (?:(?:top|bottom) (?:left|right) corner|(?:top|bottom|left|right) side|middle)(?: of the (?:living room table|kitchen counter|table|counter))?)(?= *(?:$|[.;]|,? (?:then|and)\b)))"),
      "$1, respectively",
      {" and the "}};
  s = rewritten(s, paired_places);
  static const Rewrite spaces{Regex(R"(\s+)"), " "};
  static const Rewrite space_before_punctuation{Regex(R"( ([,.;:]))"), "$1"};
  s = rewritten(s, spaces);
  s = rewritten(s, space_before_punctuation);
  return trimmed(s);
}

}  // namespace lipbench::llm::reference
