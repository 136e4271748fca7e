#include "llm_backends/reference/instruction.h"
#include "util/regex.h"

#include <algorithm>
#include <cstring>
#include <map>
#include <optional>
#include <set>
#include <utility>

#include "llm_backends/reference/instruction_names.h"
#include "llm_backends/reference/instruction_parts.h"

namespace lipbench::llm::reference {

using namespace reading;

namespace {

class InstructionParser {
 public:
  explicit InstructionParser(const TextWorld& world) : world_(world), patterns_(world) {}

  Result<GoalSpec> parse(const std::string& text) {
    if (auto phrase = absent_place_noun(text, world_); !phrase.empty())
      return fail("I do not understand '" + phrase + "'");
    std::string s = resolve_kept_in_place(
        resolve_places(resolve_scene_phrases(
                           resolve_ones(resolve_present_state(
                                            resolve_describing_clauses(text, world_), world_),
                                        world_),
                           world_),
                       world_),
        world_);
    if (auto phrase = ungrounded_phrase(s); !phrase.empty())
      return fail("I do not understand '" + phrase + "'");
    if (auto unknown = unknown_objects(s); !unknown.empty())
      return fail("I do not understand '" + unknown + "'");
    // A spot of an area the world does not have ("the top left corner of the kitchen counter"
    // in a world with one table) is not understood (was read as the spot of another area).
    if (auto phrase = absent_area_phrase(s, world_); !phrase.empty())
      return fail("I do not understand '" + phrase + "'");
    // A spot of an area said by a possessive left unread ("the top right corner of its
    // counter"): which area is not known (was the area of another spot of the sentence).
    static const Regex possessed_area(
        R"(\b(?:corner|side|middle|handover) of (?:its|their|his|her) (?!own\b)[a-z]+(?: [a-z]+)?\b)");
    if (std::smatch p; std::regex_search(s, p, possessed_area))
      return fail("I do not understand '" + p.str() + "'");
    // "Build two stacks." before the sentences that build them: their number, checked at the end.
    // Also said as what is needed ("Two towers are needed.", "We need two stacks.").
    static const Regex stacks_to_build(
        R"(^(?:(?:build|make|create|form|set up|put together|(?:we|you) (?:need|want|will need)(?: to (?:build|make))?|there (?:should|must|will) be) )?(two|three) (?:separate |different |distinct )?(?:stacks|towers|piles|heaps)(?: of (two|three)(?: blocks?)?(?: each)?)?$|^(two|three) (?:separate |different |distinct )?(?:stacks|towers|piles|heaps) (?:are|will be) (?:needed|required|wanted|called for)$)");
    std::string stacks_said;
    std::size_t stacks_wanted = 0, height_wanted = 0;
    std::string free_order_said;
    bool free_order_pairs = false;
    std::string carried_area;  // the one area the spots of the sentences so far were of
    bool areas_differ = false;  // the sentences so far named two areas, or spots of none
    for (std::string sentence : split_sentences(s)) {
      if (std::smatch n; std::regex_match(sentence = trimmed(sentence), n, stacks_to_build) &&
                         stacks_said.empty()) {
        stacks_said = sentence;
        stacks_wanted = (n[1].matched ? n[1] : n[3]) == "two" ? 2 : 3;
        // "two towers of two": each that many blocks high, also checked at the end.
        if (n[2].matched) height_wanted = n[2] == "two" ? 2 : 3;
        continue;
      }
      // "Either order is fine." / "either order in each pair is fine" (normalize_instruction's form
      // of "Any order within each pair is fine.", "The order doesn't matter."): a freedom the goal
      // must already leave, checked at the end.
      static const Regex free_order(R"(^either order(?: in each (pair|group))? is fine$)");
      if (std::smatch f; std::regex_match(sentence = trimmed(sentence), f, free_order)) {
        free_order_said = sentence;
        free_order_pairs = f[1] == "pair";
        continue;
      }
      std::string area;
      sentence = without_fronted_area(trimmed(sentence), area);
      // A sentence that names no area or room, after sentences whose spots were all of one area
      // ("Put A on the left side of the table. Then move B to the middle."): its spots are of
      // that area, as a careful reader takes them (was not understood: which area's middle).
      // After sentences of two areas ("... of the table. ... of the counter. Then put C on the
      // middle.") nothing is carried: which one is meant is not said.
      const bool names_area = !area.empty() || names_an_area(sentence);
      if (!names_area && !areas_differ) area = carried_area;
      sentence = qualify_areas(sentence, patterns_, area);
      if (names_area) {
        const std::string only = only_area_of_spots(sentence);
        if (only.empty() || (!carried_area.empty() && only != carried_area))
          areas_differ = true;
        else
          carried_area = only;
      }
      // "HEAD: BODY". A stack's levels after a colon describe the stack ("heap the blocks in the
      // middle: the blue one at the base, ..."); otherwise the head is a summary ("empty the
      // bowl: put ...", "line up the blocks: ...") that counts only when the model reads it.
      if (auto colon = sentence.find(':'); colon != std::string::npos) {
        std::string head = trimmed(sentence.substr(0, colon));
        const std::string body = trimmed(sentence.substr(colon + 1));
        // Several stacks ("two stacks: red on blue on S, and ...") are the body's clauses.
        static const Regex several_stacks(R"(\b(?:stacks|towers|piles|heaps)\b)");
        // Several blocks put on one block, their levels after the colon ("put the other three
        // blocks on it: yellow, then red, then green", "place the red and green blocks on the
        // blue one: green first"): a block holds one, so they are stacked on it in that order
        // (was not understood). Only a body of nothing but levels.
        static const Regex put_several_on_one(
            R"(\b(?:put|place|set|move)( (?:(?:(?:the|all(?: the)?|all of the) )?(?:(?:other|remaining) )?(?:(?:two|three|four) )?(?:(?:red|blue|yellow|green)(?:, |,? and ))*(?:(?:red|blue|yellow|green) )?(?:blocks|ones)|the (?:red|blue|yellow|green) block(?:, the (?:red|blue|yellow|green) block)*,? and the (?:red|blue|yellow|green) block) (?:on|onto|atop) (?:it|the (?:red|blue|yellow|green) (?:block|one)))$)");
        static const Regex only_levels(
            R"(^(?:(?:first|firstly|then|next|finally|last|lastly|and|the|red|blue|yellow|green|block|one|at|on|top|bottom|base|from|up|down|to|upwards|downwards)(?:,? |\.?$))+$)");
        if (std::smatch several; !has(head, grammar().stacking) &&
                                 std::regex_search(head, several, put_several_on_one) &&
                                 std::regex_match(body, only_levels))
          head = several.prefix().str() + "stack" + several[1].str();
        if (has(head, grammar().stacking) && !has(body, grammar().stacking) &&
            !has(head, several_stacks)) {
          sentence = head + " with " + body;
        } else {
          GoalSpec before = goal_;
          std::string before_last = last_placed_;
          const std::string before_moved = moved_middle_;
          const std::size_t before_mentioned = mentioned_.size();
          bool read = true;
          for (const auto& clause : split_clauses(head))
            read = read && static_cast<bool>(interpret(clause));
          held_.clear();
          unused_hold_clause_.clear();
          if (!read) {
            goal_ = before;
            last_placed_ = before_last;
            moved_middle_ = before_moved;
            mentioned_.resize(before_mentioned);
          }
          sentence = body;
        }
      }
      for (const auto& clause : split_clauses(sentence)) {
        if (auto st = interpret(clause); !st) return Unexpected<Error>{st.error()};
      }
    }
    // A clause that names an object no clause of the reading places, supports or gives a choice
    // ("on the top side, the blue block", "the red and blue blocks on either side of it") is not
    // understood: the reading is never silently incomplete.
    for (const auto& [object, clause] : mentioned_) {
      if (!accounted_for(object)) return fail("I do not understand '" + clause + "'");
    }
    // Every placement names its object: a clause read without one is not understood.
    for (const auto& p : goal_.placements) {
      if (p.object.empty()) return fail("I do not understand '" + trimmed(text) + "'");
    }
    // A support the reading could not name ("leave A where it is and put B on it", where the
    // first clause asks for nothing): the model cannot tell what it is.
    for (const auto& p : goal_.placements) {
      if (p.target.kind == Target::Kind::object && p.target.name.empty())
        return fail("the model cannot tell what 'it' refers to in '" + trimmed(text) + "'");
    }
    // A sentence granting a free order: the goal must leave one (objects on distinct spots of a
    // choice, or two or more in one bowl or room), each group a pair where it says pairs; a free
    // order of what the goal orders (a stack, a placement each) is not understood.
    if (!free_order_said.empty() && !leaves_order_free(free_order_pairs))
      return fail("I do not understand '" + free_order_said + "'");
    if (!stacks_said.empty() && (stacks_built() != stacks_wanted ||
                                 (height_wanted != 0 && !stacks_are_high(height_wanted))))
      return fail("I do not understand '" + stacks_said + "'");
    // "leave only A on T": every other object on T goes elsewhere and none is put on a spot of T,
    // else not understood (the reading cannot ask that they leave T).
    static const Regex only_on(
        R"(\b(?:leave|keep) only the ((?:red|blue|yellow|green) (?:block|bowl)) (?:on|in) the ([a-z ]+))");
    for (RegexIterator it(s.begin(), s.end(), only_on), e; it != e; ++it) {
      const std::string rest = (*it)[2];
      // The area the words after "the" name (its name, its unique last word), else its room's.
      const TextArea* area = nullptr;
      std::size_t named_end = 0;  // the words of `rest` that name the area (or its room)
      for (std::size_t end = rest.size(); !area && end != std::string::npos && end > 0;
           end = rest.rfind(' ', end - 1)) {
        area = world_.area(area_named(world_, rest.substr(0, end)));
        if (area) named_end = end;
      }
      for (const auto& a : world_.areas) {
        if (!area && !a.room.empty() && whole_word_prefix(rest, a.room)) {
          area = &a;
          named_end = a.room.size();
        }
      }
      if (!area) return fail("I do not understand '" + it->str() + "'");
      // The phrase itself, not the rest of the sentence its last words run into.
      const std::string phrase =
          it->str().substr(0, it->str().size() - rest.size()) + rest.substr(0, named_end);
      for (const auto& o : world_.objects) {
        if (o.name != (*it)[1].str() && on_area_in_world(o.name, area->name) &&
            !leaves_area(o.name, *area))
          return fail("I do not understand '" + phrase + "'");
      }
      // Nor may the text bring another object onto it.
      for (const auto& p : goal_.placements) {
        if (p.object != (*it)[1].str() && p.target.kind == Target::Kind::spot &&
            (p.target.area == area->name || (p.target.area.empty() && world_.areas.size() == 1)))
          return fail("I do not understand '" + phrase + "'");
      }
    }
    // A condition on a handover between robots ("once mobile1 has handed the blue block over to
    // robot3 (in the kitchen), ...", "after the red block has been passed to robot1, ..."): a
    // step of the plan, not a place, so it was dropped unchecked. It is kept only where the
    // reading agrees with it: the block starts off the area of the robot (or room) it is handed
    // to, on no other mobile robot than the one named, and the reading puts it on that area.
    // Otherwise (a handover the goal does not need or contradicts, to a mobile robot, of "it"):
    // not understood.
    if (contains_any(text, {"hand", "pass", "give", "gave", "deliver", "brought", "bring", "carr",
                            "take", "took", "transport", "move"})) {
      if (auto phrase = unchecked_handover(text); !phrase.empty())
        return fail("I do not understand '" + phrase + "'");
    }
    // A spot no area qualifies, in a world where several areas have a spot of that name ("put
    // the red block on the left side" with a table and a counter): which area is not said (was
    // the area the object starts in, chosen by the planner, silently).
    for (const auto& p : goal_.placements) {
      if (p.target.kind == Target::Kind::spot && p.target.area.empty() &&
          areas_with_spot(p.target.name) >= 2)
        return fail("the model cannot tell which area's " + p.target.name + " is meant in '" +
                    trimmed(text) + "'");
    }
    // Likewise a choice of spots no area qualifies ("put A and B on different corners" with a
    // table and a counter).
    for (const auto& c : goal_.choices) {
      if (c.area.empty() && !c.spots.empty() && areas_with_spot(c.spots.front()) >= 2)
        return fail("the model cannot tell which area's " + c.spots.front() + " is meant in '" +
                    trimmed(text) + "'");
    }
    // A choice of places read without the objects it places is not understood either.
    for (const auto& c : goal_.choices) {
      if (c.objects.empty()) return fail("I do not understand '" + trimmed(text) + "'");
    }
    // Two objects put directly on one block ("put the red and green blocks on the blue block",
    // "put the other three blocks on it"): a block holds one, and which goes on top is not said
    // (was a goal no state satisfies, silently). A bowl holds several.
    for (auto p = goal_.placements.begin(); p != goal_.placements.end(); ++p) {
      if (p->target.kind != Target::Kind::object || p->target.name.ends_with("bowl")) continue;
      for (auto q = std::next(p); q != goal_.placements.end(); ++q) {
        if (q->target.kind == Target::Kind::object && q->target.name == p->target.name)
          return fail("the model cannot put both the " + p->object + " and the " + q->object +
                      " directly on the " + p->target.name +
                      ": which goes on top is not said in '" + trimmed(text) + "'");
      }
    }
    // Objects on each other in a ring ("put the green and blue blocks on S, the green one on the
    // blue one" read as blue on green and green on blue): no state has them (was a goal no plan
    // reaches, silently).
    for (const auto& start : goal_.placements) {
      std::string at = start.object;
      for (std::size_t steps = 0; steps <= goal_.placements.size(); ++steps) {
        auto next = std::find_if(goal_.placements.begin(), goal_.placements.end(),
                                 [&](const Placement& p) { return p.object == at; });
        if (next == goal_.placements.end() || next->target.kind != Target::Kind::object) break;
        at = next->target.name;
        if (at == start.object)
          return fail("the model cannot put the " + start.object + " and the " + start.target.name +
                      " each on the other in '" + trimmed(text) + "'");
      }
    }
    if (!unused_hold_clause_.empty())
      return fail("the model did not understand '" + unused_hold_clause_ + "'");
    if (!moved_middle_.empty())
      return fail("I do not understand where the " + moved_middle_ + " goes in '" + trimmed(text) +
                  "'");
    if (goal_.placements.empty() && goal_.choices.empty()) {
      return fail("the instruction asks for nothing the model understood");
    }
    // A block of a choice that a placement puts on one of the choice's spots ("put the blocks in
    // the corners, red in the top left one"): that spot is its own, the others share the rest.
    for (auto& c : goal_.choices) {
      for (const auto& p : goal_.placements) {
        auto object = std::find(c.objects.begin(), c.objects.end(), p.object);
        auto spot = std::find(c.spots.begin(), c.spots.end(), p.target.name);
        if (object == c.objects.end() || p.target.kind != Target::Kind::spot ||
            spot == c.spots.end() ||
            (!c.area.empty() && !p.target.area.empty() && c.area != p.target.area))
          continue;
        c.objects.erase(object);
        c.spots.erase(spot);
      }
    }
    std::erase_if(goal_.choices, [](const DistinctChoice& c) { return c.objects.empty(); });
    return goal_;
  }

 private:
  void place(const std::string& object, Target target) {
    auto& ps = goal_.placements;
    // A spot no area qualifies, for an object the text already sent to one area ("take A to the
    // living room table. put it on the left side"): that area's spot (was the area the object
    // starts in, which the planner chose later).
    if (target.kind == Target::Kind::spot && target.area.empty() && world_.areas.size() >= 2) {
      for (const auto& p : ps) {
        if (p.object != object) continue;
        const std::string area = area_said(p.target);
        if (const TextArea* a = world_.area(area); a && has_spot_named(*a, target.name))
          target.area = area;
      }
    }
    // A block a clause put on another block, with something put on it, placed again on a spot
    // ("put A on S, then B on top, then C on top, and B on T"): whether what is on it goes along
    // is not said (was B moved with C on it and A left, silently); the reading fails. Only in a
    // clause's placements: the orders of levels place their blocks again by design.
    if (auto before = std::find_if(ps.begin(), ps.end(),
                                   [&](const Placement& p) { return p.object == object; });
        in_puts_ && before != ps.end() && before->target.kind == Target::Kind::object &&
        !before->target.name.ends_with("bowl") && target.kind != Target::Kind::object &&
        std::any_of(ps.begin(), ps.end(), [&](const Placement& p) {
          return p.target.kind == Target::Kind::object && p.target.name == object;
        }))
      moved_middle_ = object;
    // A on B where B was put on A ("put the green and blue blocks on S, the green one on the
    // blue one"): B takes A's place, A goes on it (was each on the other, silently).
    if (target.kind == Target::Kind::object) {
      auto mine = std::find_if(ps.begin(), ps.end(),
                               [&](const Placement& p) { return p.object == object; });
      auto below = std::find_if(ps.begin(), ps.end(), [&](const Placement& p) {
        return p.object == target.name && p.target.kind == Target::Kind::object &&
               p.target.name == object;
      });
      if (mine != ps.end() && below != ps.end()) below->target = mine->target;
    }
    ps.erase(std::remove_if(ps.begin(), ps.end(),
                            [&](const Placement& p) { return p.object == object; }),
             ps.end());
    ps.push_back({object, target});
    last_placed_ = object;
  }

  /// The one area a target puts its object in: a spot's area, the only area of a room; empty
  /// when the target says none.
  std::string area_said(const Target& target) const {
    if (target.kind == Target::Kind::spot) return target.area;
    if (target.kind != Target::Kind::room) return "";
    std::string only;
    for (const auto& a : world_.areas) {
      if (a.room != target.name) continue;
      if (!only.empty()) return "";
      only = a.name;
    }
    return only;
  }

  /// True when `phrase` occurs in `text` as whole words.
  static bool has_phrase(const std::string& text, const std::string& phrase) {
    const auto word = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0; };
    for (auto at = text.find(phrase); at != std::string::npos; at = text.find(phrase, at + 1)) {
      const std::size_t end = at + phrase.size();
      if ((at == 0 || !word(text[at - 1])) && (end >= text.size() || !word(text[end]))) return true;
    }
    return false;
  }

  static bool has_spot_named(const TextArea& area, const std::string& spot) {
    return std::find(area.spots.begin(), area.spots.end(), spot) != area.spots.end() ||
           std::find(area.handovers.begin(), area.handovers.end(), spot) != area.handovers.end();
  }

  /// The areas of the world that have a spot of this name.
  std::size_t areas_with_spot(const std::string& spot) const {
    return static_cast<std::size_t>(
        std::count_if(world_.areas.begin(), world_.areas.end(),
                      [&](const TextArea& a) { return has_spot_named(a, spot); }));
  }

  /// place() on a spot the instruction names for the object (not one a pattern assigns). The
  /// objects of `restacked` (a stack being built of them) are not what is there.
  void place_on_named_spot(const std::string& object, Target target,
                           const std::vector<std::string>& restacked = {}) {
    auto& ps = goal_.placements;
    {
      const auto moving = [&](const std::string& o) {
        return o == object || std::find(restacked.begin(), restacked.end(), o) != restacked.end();
      };
      // A spot the reading already puts another object on: on top of what goes there ("put A on
      // S and B there too", "A and B both on S").
      auto same_spot = [&](const Placement& p) {
        return !moving(p.object) && p.target.kind == Target::Kind::spot &&
               p.target.name == target.name &&
               (p.target.area.empty() || target.area.empty() || p.target.area == target.area);
      };
      if (auto it = std::find_if(ps.begin(), ps.end(), same_spot); it != ps.end()) {
        std::string top = it->object;
        for (std::size_t steps = 0, moved = 1; moved && steps <= ps.size(); ++steps) {
          moved = 0;
          for (const auto& p : ps) {
            if (!moving(p.object) && p.target.kind == Target::Kind::object &&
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
    // A spot the reading already puts another object on: the stack goes on top of it ("put A
    // on S, then stack B and C there"; not on its own blocks: "move A and B to S and stack them
    // there").
    if (base && base->kind == Target::Kind::spot)
      place_on_named_spot(order[0], *base, order);
    else if (base)
      place(order[0], *base);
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

  /// The highest object of the stack whose lowest object is `object` (none on it: itself).
  std::string top_of(std::string object) const {
    for (std::size_t steps = 0; steps < goal_.placements.size(); ++steps) {
      auto it =
          std::find_if(goal_.placements.begin(), goal_.placements.end(), [&](const Placement& p) {
            return p.target.kind == Target::Kind::object && p.target.name == object;
          });
      if (it == goal_.placements.end() || object.ends_with("bowl")) break;
      object = it->object;
    }
    return object;
  }

  /// The number of stacks the reading builds: the objects something goes on that go on no
  /// object themselves (bowls hold, they are no stack).
  /// True when every stack the reading builds is `height` blocks high.
  bool stacks_are_high(std::size_t height) const {
    std::map<std::string, std::set<std::string>> levels;
    for (const auto& p : goal_.placements) {
      if (p.target.kind != Target::Kind::object || p.target.name.ends_with("bowl")) continue;
      const std::string base = base_of(p.object);
      if (base.empty()) continue;
      levels[base].insert(base);
      levels[base].insert(p.object);
    }
    return std::all_of(levels.begin(), levels.end(),
                       [&](const auto& l) { return l.second.size() == height; });
  }

  std::size_t stacks_built() const {
    std::set<std::string> bases;
    for (const auto& p : goal_.placements) {
      if (p.target.kind != Target::Kind::object || p.target.name.ends_with("bowl")) continue;
      const std::string base = base_of(p.object);
      if (!base.empty()) bases.insert(base);
    }
    return bases.size();
  }

  /// True when the sentence names an area of the world (by its name, or the last word that names
  /// it alone) or a room, as a whole word.
  bool names_an_area(const std::string& sentence) const {
    if (world_.areas.size() < 2) return false;
    const auto whole = [&](const std::string& name) {
      if (name.empty()) return false;
      for (auto at = sentence.find(name); at != std::string::npos;
           at = sentence.find(name, at + 1)) {
        const bool starts = at == 0 || !std::isalnum(static_cast<unsigned char>(sentence[at - 1]));
        const auto end = at + name.size();
        if (starts &&
            (end == sentence.size() || !std::isalnum(static_cast<unsigned char>(sentence[end]))))
          return true;
      }
      return false;
    };
    for (const auto& q : patterns_.qualifiers) {
      if (whole(q)) return true;
    }
    for (const auto& a : world_.areas) {
      if (whole(a.room)) return true;
    }
    return false;
  }

  /// The one area the spots of a qualified sentence are of (" of the AREA" after each), or empty
  /// when they are of none or of several.
  std::string only_area_of_spots(const std::string& sentence) const {
    if (world_.areas.size() < 2) return "";
    std::set<std::string> named;
    for (const auto& q : patterns_.qualifiers) {
      const std::string of = " of the " + q;
      for (auto at = sentence.find(of); at != std::string::npos; at = sentence.find(of, at + 1)) {
        const auto end = at + of.size();
        if (end == sentence.size() || !std::isalnum(static_cast<unsigned char>(sentence[end])))
          named.insert(area_named(patterns_.areas, q));
      }
    }
    named.erase("");
    // Only between areas of the same spots (a table and a counter): in Environment B "the
    // middle" after a spot of the shelf is the table's, whose spot names the shelf does not have.
    const auto grids = std::count_if(world_.areas.begin(), world_.areas.end(),
                                     [](const TextArea& a) { return is_grid_area(a); });
    const TextArea* only = named.size() == 1 ? world_.area(*named.begin()) : nullptr;
    return grids >= 2 && only && is_grid_area(*only) ? only->name : "";
  }

  /// True when `rest` starts with `name` as a whole word.
  static bool whole_word_prefix(const std::string& rest, const std::string& name) {
    return rest.starts_with(name) && (rest.size() == name.size() ||
                                      !std::isalnum(static_cast<unsigned char>(rest[name.size()])));
  }

  /// The first handover condition in `s` the reading and the world do not bear out (see
  /// parse()), or empty.
  std::string unchecked_handover(const std::string& s) const {
    static const Regex handover(
        R"(\b(?:once|after|when|as soon as|the moment|by the time) (?:(mobile\d+|robot\d+|the mobile robot|a mobile robot|the mobile)|(the (?:red|blue|yellow|green) block|it)|you|we|they|the robots) (?:has |have |had |is |was |are |were |'ve )?(?:been |being )?(handed|hands|hand|passed|passes|pass|given|gives|give|gave|delivered|delivers|deliver|(brought|brings|bring|carried|carries|carry|taken|takes|take|took|transported|transports|transport|moved|moves|move))(?: over| across)?(?: (the (?:red|blue|yellow|green) block|it|them|both))?(?: over)? (?:on )?to (?:the )?(robot\d+|mobile\d+|[a-z]+(?: [a-z]+)??)(?: (?:in|at|on) the ([a-z]+(?: [a-z]+)??))?(?= *(?:$|[.;,]| and\b| then\b| so\b)))");
    for (RegexIterator it(s.begin(), s.end(), handover), e; it != e; ++it) {
      const std::smatch& m = *it;
      // The area it is handed to: an arm's, or one the words name (an area or a room).
      const auto area_of = [&](const std::string& words) -> const TextArea* {
        if (const TextRobot* r = world_.robot(words))
          return r->arm ? world_.area(r->area) : nullptr;
        if (const TextArea* a = world_.area(area_named(world_, words))) return a;
        for (const auto& a : world_.areas)
          if (!a.room.empty() && (words == a.room || words.starts_with(a.room + " "))) return &a;
        return nullptr;
      };
      const TextArea* area = area_of(m[6].str());
      // "once the blue block has been moved to the middle": a verb of carrying to a place that is
      // no robot's, area or room, or in a world of one area, is no handover (left to the rest of
      // the reading).
      if (m[4].matched && ((!area && !world_.robot(m[6].str())) || world_.areas.size() < 2))
        continue;
      const std::string phrase = m.str();
      std::string said = m[5].matched ? m[5].str() : m[2].str();
      // "put A on S once mobile1 has handed it to robot3": "it" after the clause it ends is the
      // one object that clause names (at the start of a sentence, or after several: not known).
      if (said == "it" && m[5].matched) {
        const std::string before = m.prefix().str();
        const auto start = before.find_last_of(".;");
        const std::string clause = start == std::string::npos ? before : before.substr(start + 1);
        static const Regex object(R"(\bthe (?:red|blue|yellow|green) block\b)");
        if (RegexIterator o(clause.begin(), clause.end(), object);
            std::distance(o, RegexIterator()) == 1)
          said = o->str();
      }
      if (!said.starts_with("the ") || (m[2].matched && m[5].matched)) return phrase;
      const std::string block = said.substr(4);
      const TextObject* o = world_.object(block);
      if (!o) return phrase;
      if (!area || (m[7].matched && area_of(m[7].str()) != area)) return phrase;
      // Handed by a mobile robot other than the one that carries it in the world.
      const std::string by = m[1].str();
      if (const TextRobot* r = world_.robot(by); r && r->arm) return phrase;
      if (o->location.kind == TextLocation::Kind::robot && by.starts_with("mobile") &&
          o->location.name != by)
        return phrase;
      if (on_area_in_world(block, area->name)) return phrase;
      const bool placed =
          std::any_of(goal_.placements.begin(), goal_.placements.end(),
                      [&](const Placement& p) { return p.object == block; }) ||
          std::any_of(goal_.choices.begin(), goal_.choices.end(), [&](const auto& c) {
            return std::find(c.objects.begin(), c.objects.end(), block) != c.objects.end();
          });
      if (!placed || leaves_area(block, *area)) return phrase;
    }
    return "";
  }

  /// True when the object stands on the area in the world (on a spot of it or on a stack there,
  /// not on a robot).
  bool on_area_in_world(std::string object, const std::string& area) const {
    for (std::size_t guard = 0; guard <= world_.objects.size(); ++guard) {
      const TextObject* o = world_.object(object);
      if (!o || o->location.kind == TextLocation::Kind::robot) return false;
      if (o->location.kind == TextLocation::Kind::spot) return o->location.area == area;
      object = o->location.name;
    }
    return false;
  }

  /// True when the reading sends the object (or what it is to stand on) off the area: to another
  /// room, to a spot or a choice of spots of another area.
  bool leaves_area(std::string object, const TextArea& area) const {
    for (std::size_t guard = 0; guard <= goal_.placements.size(); ++guard) {
      for (const auto& c : goal_.choices) {
        if (std::find(c.objects.begin(), c.objects.end(), object) != c.objects.end())
          return !c.area.empty() && c.area != area.name;
      }
      auto p = std::find_if(goal_.placements.begin(), goal_.placements.end(),
                            [&](const Placement& q) { return q.object == object; });
      if (p == goal_.placements.end()) return !on_area_in_world(object, area.name);
      if (p->target.kind == Target::Kind::room) return p->target.name != area.room;
      if (p->target.kind == Target::Kind::spot)
        return !p->target.area.empty() && p->target.area != area.name;
      object = p->target.name;
    }
    return false;
  }

  /// True for "them" that can name no one thing the reading has: no objects were just taken up
  /// and what was placed last is in no stack ("put A on S and B on T, then move them to U").
  bool them_without_a_stack(const Mention& m) const {
    if (m.kind != Mention::Kind::pronoun || m.value != "them" || !incoming_held_.empty())
      return false;
    const bool stack =
        std::any_of(goal_.placements.begin(), goal_.placements.end(), [&](const Placement& p) {
          return p.target.kind == Target::Kind::object && p.target.name == last_placed_;
        });
    return !stack && base_of(last_placed_) == last_placed_;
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

  /// True when the goal leaves some order free: a choice of distinct spots for two or more
  /// objects, or two or more objects in one bowl or room; with `pairs`, every such group is two.
  bool leaves_order_free(bool pairs) const {
    std::vector<std::size_t> groups;
    for (const auto& c : goal_.choices) {
      if (c.objects.size() >= 2) groups.push_back(c.objects.size());
    }
    std::map<std::string, std::size_t> in_one;
    for (const auto& p : goal_.placements) {
      if (p.target.kind == Target::Kind::room ||
          (p.target.kind == Target::Kind::object && p.target.name.ends_with("bowl")))
        ++in_one[p.target.name];
    }
    for (const auto& [target, count] : in_one) {
      if (count >= 2) groups.push_back(count);
    }
    if (groups.empty()) return false;
    if (!pairs) return true;
    // "each pair" grants every pair of the text its order: a block the goal stacks on another
    // is a pair it fixes ("... and stack green on yellow. Any order within each pair is fine.").
    const bool fixes_a_pair =
        std::any_of(goal_.placements.begin(), goal_.placements.end(), [](const Placement& p) {
          return p.target.kind == Target::Kind::object && !p.target.name.ends_with("bowl");
        });
    return !fixes_a_pair &&
           std::all_of(groups.begin(), groups.end(), [](std::size_t n) { return n == 2; });
  }

  /// A sentence that starts with the area or room it is about ("On the living room table, put
  /// ...", "In the kitchen, ..."): the sentence without it, and in `area` the area its spots
  /// are of. A sentence that names no spot gets the place at its end ("..., in the kitchen").
  std::string without_fronted_area(const std::string& sentence, std::string& area) const {
    for (const char* preposition : {"on the ", "at the ", "in the ", "for the ", "over at the "}) {
      if (!sentence.starts_with(preposition)) continue;
      const std::string rest = sentence.substr(std::strlen(preposition));
      for (const auto& a : world_.areas) {
        // Also the last word of the area's name when it names that area alone ("on the
        // counter, ..."), said as a whole word.
        const std::string last = a.name.substr(a.name.rfind(' ') + 1);
        const std::string alone = world_.areas.size() >= 2 && last != a.name &&
                                          area_named(world_, last) == a.name &&
                                          (rest.compare(last.size(), 1, ",") == 0 ||
                                           rest.compare(last.size(), 1, " ") == 0)
                                      ? last
                                      : "";
        for (const std::string& name : {a.name, a.room, alone}) {
          if (name.empty() || !whole_word_prefix(rest, name)) continue;
          std::size_t end = name.size();
          if (rest.compare(end, 1, ",") == 0) ++end;
          std::string body = trimmed(rest.substr(end));
          if (body.empty()) return sentence;  // the whole sentence is the phrase
          bool names_spot = false;
          for (const auto& spot : patterns_.spots)
            names_spot = names_spot || body.find(spot) != std::string::npos;
          // A room names the area of its only table; two areas in a room: no default.
          std::string only;
          int count = 0;
          for (const auto& other : world_.areas) {
            if (name != a.room ? other.name == a.name : other.room == a.room) {
              only = other.name;
              ++count;
            }
          }
          // A group of spots ("on the table, ... on different top corners"): that area's.
          static const Regex spot_group(R"(\b(corners|sides)\b(?! of the))");
          if (!names_spot && count == 1 && has(body, spot_group))
            return std::regex_replace(body, spot_group, "$1 of the " + only);
          if (!names_spot) return body + " in the " + a.room;
          if (count == 1) area = only;
          return body;
        }
      }
    }
    return sentence;
  }

  /// Reads one clause and remembers the objects it names (each must be accounted for by the
  /// whole reading, parse()).
  Status<> interpret(const std::string& clause) {
    if (auto st = interpret_clause(clause); !st) return st;
    const auto mentions = find_mentions(clause, world_, patterns_);
    for (const auto& m : mentions) {
      if (m.kind == Mention::Kind::object) mentioned_.emplace_back(m.value, clause);
    }
    // A place noun outside every spot the clause names ("the topmost side of the counter") is a
    // place the model did not read: not understood, rather than read without it.
    static const Regex place_noun(R"(\b(?:side|corner|edge)\b)");
    static const Regex choice_before(
        R"(\b(?:own|different|separate|distinct|each|every|per|a|any|one|either|same|opposite)(?: [a-z]+)? $)");
    for (RegexIterator it(clause.begin(), clause.end(), place_noun), e; it != e; ++it) {
      const auto at = static_cast<std::size_t>(it->position(0));
      const bool in_spot = std::any_of(mentions.begin(), mentions.end(), [&](const Mention& m) {
        return m.kind == Mention::Kind::spot && m.position <= at && at < m.end;
      });
      if (!in_spot && !std::regex_search(clause.substr(0, at), choice_before))
        return fail("I do not understand '" + clause + "'");
    }
    return Ok{};
  }

  /// True when the reading so far places the object, puts something on it, gives it a choice of
  /// spots, or holds it for the next clause.
  bool accounted_for(const std::string& object) const {
    for (const auto& p : goal_.placements) {
      if (p.object == object || (p.target.kind == Target::Kind::object && p.target.name == object))
        return true;
    }
    for (const auto& c : goal_.choices) {
      if (std::find(c.objects.begin(), c.objects.end(), object) != c.objects.end()) return true;
    }
    return meant_by_list_.count(object) > 0 ||
           std::find(held_.begin(), held_.end(), object) != held_.end();
  }

  Status<> interpret_clause(const std::string& clause) {
    // "put A in B and the others on separate corners": a coordinated part with a pattern of its
    // own (distinct spots, clockwise) after a part with its target is a clause of its own, with
    // the verb of the first.
    for (auto at = clause.find(" and "); at != std::string::npos;
         at = clause.find(" and ", at + 1)) {
      const std::string head = trimmed(clause.substr(0, at)), tail = clause.substr(at + 5);
      if (!tail.starts_with("the ") ||
          !(has(tail, grammar().distinct) || has(tail, grammar().plural_corners) ||
            has(tail, grammar().around)))
        continue;
      const auto head_mentions = find_mentions(head, world_, patterns_);
      const bool head_has_target = std::any_of(
          head_mentions.begin(), head_mentions.end(),
          [](const Mention& m) { return m.kind == Mention::Kind::spot || m.after_preposition; });
      if (!head_has_target || has(head, grammar().around)) continue;
      if (auto st = interpret_clause(head); !st) return st;
      return interpret_clause(head.substr(0, head.find(' ')) + " " + tail);
    }
    // "stack red on blue on the top (at the top, on top)": a level said of the block the chain
    // puts another on. Whether the chain is the stack's order or "the top" is a place is not
    // said (was blue read as the top level, on red, silently): not understood.
    static const Regex level_of_a_support(
        R"(\b(?:on|onto|on top of|atop) (?:the )?(?:red|blue|yellow|green)(?: block| one)? (?:on top|on the top|at the top|at the very top)\b(?! (?:side|left|right|corner|of)\b))");
    if (has(clause, grammar().stacking) && has(clause, level_of_a_support))
      return fail("I do not understand '" + clause + "'");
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
      if (has(clause, grammar().alphabetical)) {
        std::stable_sort(objects.begin(), objects.end(),
                         [](const Mention* a, const Mention* b) { return a->value < b->value; });
      }
      for (const auto* o : objects) {
        place(o->value, {Target::Kind::spot, start->area, kRing[static_cast<std::size_t>(index)]});
        index = (index + step) % 4;
      }
      return Ok{};
    }

    // The area of "the corners (sides) of the kitchen counter", "a different corner of the
    // table"; empty when the clause names none.
    auto area_of_spots = [&] {
      std::string area;
      std::smatch m;
      if (std::regex_search(clause, m, grammar().spots_of_area))
        area = area_named(world_, trimmed(m[1].str()));
      // Else the one area the clause sends them to, when it names no other ("carry A and B to
      // the living room table, each to a different corner").
      static const Regex sent_to(R"(\b(?:to|onto|on|into) the ([a-z ]+?)(?=,| each\b))");
      // The area also by the last word of its name when that names it alone ("to the
      // counter").
      const auto alone = [&](const TextArea& a) {
        const std::string last = a.name.substr(a.name.rfind(' ') + 1);
        return world_.areas.size() >= 2 && last != a.name && area_named(world_, last) == a.name
                   ? last
                   : std::string();
      };
      const auto named =
          std::count_if(world_.areas.begin(), world_.areas.end(), [&](const auto& a) {
            return clause.find(a.name) != std::string::npos ||
                   (!alone(a).empty() && has_phrase(clause, "the " + alone(a)));
          });
      if (std::smatch to; area.empty() && named == 1 && std::regex_search(clause, to, sent_to)) {
        for (const auto& a : world_.areas) {
          if (a.name == to[1].str() || (!alone(a).empty() && alone(a) == to[1].str()))
            area = a.name;
        }
      }
      return area;
    };
    // "put the blocks on the sides, red on the left side (the left one), blue on the top one":
    // the group on the sides, one per side, and each block named after it on its own side (was a
    // stack of the group on the first side named, silently). Every place after the group must
    // be a side said right after a block of the group, each side once.
    std::vector<std::pair<std::string, Target>> pinned;
    if (std::smatch g; !spots.empty() && objects.size() >= 2 &&
                       std::regex_search(clause, g, grammar().sides) &&
                       !has(clause, grammar().corners)) {
      const auto at = static_cast<std::size_t>(g.position(0));
      std::vector<std::string> group;
      for (const auto* o : objects)
        if (o->position < at) group.push_back(o->value);
      bool fits = group.size() >= 2 && spots.front()->position > at;
      std::set<std::string> sides_used, pinned_objects;
      for (const auto* p : spots) {
        if (!fits) break;
        const Mention* before = nullptr;
        for (const auto* o : objects)
          if (o->position > at && o->position < p->position) before = o;
        fits = before && p->value.ends_with(" side") && p->value != "side" &&
               std::find(group.begin(), group.end(), before->value) != group.end() &&
               sides_used.insert(p->value).second && pinned_objects.insert(before->value).second;
        if (fits) pinned.emplace_back(before->value, spot_target(*p));
      }
      // Every block named after the group has its side.
      for (const auto* o : objects)
        if (fits && o->position > at) fits = pinned_objects.count(o->value) == 1;
      // A group on the sides with places after it that are not its blocks' own sides ("..., red
      // on the middle", "..., green on the left one" of a group without green, one side twice):
      // not understood (was a stack of the group on the first place, silently).
      if (!fits && group.size() >= 2 && spots.front()->position > at)
        return fail("I do not understand '" + clause + "'");
      if (!fits) pinned.clear();
      if (fits) {
        objects.erase(std::remove_if(objects.begin(), objects.end(),
                                     [&](const Mention* o) { return o->position > at; }),
                      objects.end());
        spots.clear();
      }
    }
    const bool several = objects.size() >= 2 && spots.empty();
    if ((has(clause, grammar().distinct) || several) && has(clause, grammar().sides) &&
        !has(clause, grammar().corners)) {
      // "each block on its own side", "the blocks on the sides": one object per side; objects
      // the model cannot name ("the blocks" unresolved) are not understood.
      if (objects.empty()) return fail("I do not understand '" + clause + "'");
      std::vector<std::string> names;
      for (const auto* o : objects) names.push_back(o->value);
      // A block named again after the list ("put the blocks on the sides, red on the left one"):
      // its own place is not read here, not understood (was the block twice in the choice, its
      // place dropped, silently).
      if (std::set<std::string>(names.begin(), names.end()).size() != names.size())
        return fail("I do not understand '" + clause + "'");
      goal_.choices.push_back(
          {names, {"top side", "right side", "bottom side", "left side"}, area_of_spots()});
      // The pinned blocks on their sides (parse() takes each out of the choice with its side).
      for (const auto& [object, target] : pinned) place(object, target);
      last_placed_ = names.back();
      return Ok{};
    }
    // "put A, B and C on the corners and D in the middle": several objects before a plural
    // "corners" with no spot before it are the corners' objects; the spots after it are the
    // coordinated placement's (was read as one tower on the later spot, silently).
    const bool several_before_corners = [&] {
      std::smatch c;
      if (!std::regex_search(clause, c, grammar().plural_corners)) return false;
      const auto at = static_cast<std::size_t>(c.position(0));
      const auto before = std::count_if(objects.begin(), objects.end(),
                                        [&](const Mention* o) { return o->position < at; });
      const bool spot_before = std::any_of(spots.begin(), spots.end(),
                                           [&](const Mention* p) { return p->position < at; });
      return before >= 2 && !spot_before;
    }();
    if ((has(clause, grammar().distinct) ||
         ((several || several_before_corners) && has(clause, grammar().plural_corners))) &&
        has(clause, grammar().corners)) {
      const std::string area = area_of_spots();
      // Each "corners" phrase takes the objects named before it (and after the previous one):
      // "the cool blocks on the two left corners and the warm blocks on the two right corners".
      std::size_t from = 0;
      std::vector<std::string> names;
      for (RegexIterator g(clause.begin(), clause.end(), grammar().corner_group), e; g != e; ++g) {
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
        // An object named twice ("one in each bottom corner, and the blue and green blocks on
        // the table with green on blue"): the clause says more than one choice of corners (was
        // every object named on distinct corners, silently).
        if (std::set<std::string>(names.begin(), names.end()).size() != names.size())
          return fail("I do not understand '" + clause + "'");
        // "each on a different bottom corner": the corners of that side (were all four).
        static const Regex of_a_side(
            R"(\b(?:different|separate|distinct|own) (top|bottom|left|right) corner\b)");
        std::vector<std::string> corners = kRing;
        if (std::smatch side; std::regex_search(clause, side, of_a_side)) {
          corners.clear();
          for (const auto& c : kRing) {
            if (c.find(side[1].str()) != std::string::npos) corners.push_back(c);
          }
          if (names.size() > corners.size()) return fail("I do not understand '" + clause + "'");
        }
        goal_.choices.push_back({names, corners, area});
        from = clause.size();
      }
      if (!names.empty()) last_placed_ = names.back();
      // "..., and the blue block on the left side of the table": a coordinated placement after
      // the last corners phrase is read as placements of its own.
      std::vector<Mention> rest;
      for (const auto& m : mentions) {
        if (m.position >= from) rest.push_back(m);
      }
      const bool rest_has_object = std::any_of(rest.begin(), rest.end(), [](const Mention& m) {
        return m.kind == Mention::Kind::object;
      });
      if (rest_has_object) return interpret_puts(clause, rest);
      return Ok{};
    }

    // Not where an object or "it" is a target ("put A on the counter, with B on it").
    if (room && spots.empty() && !has(clause, grammar().stacking) &&
        std::none_of(mentions.begin(), mentions.end(), [](const Mention& o) {
          return o.after_preposition &&
                 (o.kind == Mention::Kind::object || o.kind == Mention::Kind::pronoun);
        })) {
      // A room something is to end up in, said of no object the model can name ("make sure the
      // pair ends up in the kitchen"): not understood, rather than read as asking for nothing (a
      // room alone, "over in the kitchen, ...", frames what follows).
      const bool pronoun = std::any_of(mentions.begin(), mentions.end(), [](const Mention& m) {
        return m.kind == Mention::Kind::pronoun;
      });
      if (objects.empty() && !pronoun && has(clause, grammar().room_verb))
        return fail("I do not understand '" + clause + "'");
      // Each room takes the objects named before it; objects after the last room take that one.
      // "it" (what was placed last) and "them" after a stack (the stack, by its base) move there
      // too, replacing their earlier places; "them" of objects that make no stack is not read.
      std::vector<std::string> pending;
      std::string last_room;
      for (const auto& m : mentions) {
        if (m.kind == Mention::Kind::object) pending.push_back(m.value);
        if (m.kind == Mention::Kind::pronoun && objects.empty()) {
          if (them_without_a_stack(m)) return fail("I do not understand '" + clause + "'");
          for (const auto& o : resolve_all(m)) pending.push_back(o);
        }
        if (m.kind != Mention::Kind::room) continue;
        // A second room for the same objects ("put A on the table, then on the counter"), not one
        // framing what follows ("..., then in the kitchen, put B on it").
        static const Regex onto(R"(\b(?:on|onto|to|into) (?:the )?$)");
        if (pending.empty() && !last_room.empty() && m.value != last_room &&
            std::regex_search(clause.substr(0, m.position), onto))
          return fail("I do not understand '" + clause + "'");
        for (const auto& o : pending) place(o, {Target::Kind::room, "", m.value});
        pending.clear();
        last_room = m.value;
      }
      for (const auto& o : pending) place(o, {Target::Kind::room, "", last_room});
      return Ok{};
    }

    if (has(clause, grammar().matching) && has(clause, grammar().bowls)) {
      // The blocks the clause names ("the blue and yellow blocks"), else every block.
      std::set<std::string> named;
      for (const auto* o : objects) {
        if (o->value.ends_with("block")) named.insert(o->value);
      }
      for (const auto& o : world_.objects) {
        if (!o.name.ends_with("block") || (!named.empty() && !named.count(o.name))) continue;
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
      // "stack A on B, and C on the top side": an object after a target, then its own target.
      bool coordinated = false;
      // Where the first target, the object after it and that object's own target start.
      std::size_t first_at = 0, second_at = 0, second_target_at = 0, last_object_at = 0;
      bool second_on_spot = false;
      for (std::size_t i = 0, state = 0; i < mentions.size() && !coordinated; ++i) {
        const Mention& m = mentions[i];
        if (m.kind == Mention::Kind::room) continue;
        const bool target = m.kind == Mention::Kind::spot || m.after_preposition;
        if (state == 0 && target) {
          state = 1;
          first_at = m.position;
        } else if (state == 1 && !target && m.kind == Mention::Kind::object) {
          state = 2;
          second_at = last_object_at = m.position;
        } else if (state == 2 && !target && m.kind == Mention::Kind::object) {
          last_object_at = m.position;
        } else if (state == 2 && target) {
          coordinated = true;
          second_on_spot = m.kind == Mention::Kind::spot;
          second_target_at = m.position;
        }
      }
      if ((targets >= 2 || coordinated) && !describes_tower(clause))
        return interpret_puts(clause, mentions);
      // "put A on S and the remaining blocks on T, stacked with C at the bottom": the tower is
      // the second part's; A keeps S (was A stacked into the tower, S dropped, silently). The
      // clause is read as its two parts; without an "and" between them it is not understood.
      if (std::smatch w; coordinated && second_on_spot &&
                         std::regex_search(clause, w, grammar().stacking) &&
                         static_cast<std::size_t>(w.position(0)) > second_target_at) {
        const auto and_at = clause.rfind(" and ", second_at);
        if (and_at == std::string::npos || and_at < first_at)
          return fail("I do not understand '" + clause + "'");
        if (auto st = interpret(clause.substr(0, and_at)); !st) return st;
        return interpret("put " + clause.substr(and_at + 5));
      }
      // "the red and yellow blocks on S, stacked with red at the bottom, and blue on T": the
      // tower is the first part's (was every block in one tower on T, silently). Split before the
      // last object, at an "and" after the word of stacking.
      if (std::smatch w; coordinated && second_on_spot &&
                         std::regex_search(clause, w, grammar().stacking) &&
                         static_cast<std::size_t>(w.position(0)) > first_at) {
        const auto and_at = clause.rfind(" and ", last_object_at);
        if (and_at == std::string::npos || and_at < static_cast<std::size_t>(w.position(0)))
          return fail("I do not understand '" + clause + "'");
        std::string first = trimmed(clause.substr(0, and_at));
        if (first.ends_with(",")) first.pop_back();
        if (first.starts_with("the ")) first = "put " + first;
        if (auto st = interpret(first); !st) return st;
        return interpret("put " + clause.substr(and_at + 5));
      }
      return interpret_stack(clause, mentions);
    }

    if (has(clause, grammar().respectively)) {
      std::vector<std::string> movers;
      for (const auto* o : objects) movers.push_back(o->value);
      if (spots.empty()) {
        // "put A and B in the X and Y bowls respectively": the objects after the first one
        // named as a target are the targets, in order.
        std::vector<std::string> into;
        movers.clear();
        for (const auto* o : objects)
          (into.empty() && !o->after_preposition ? movers : into).push_back(o->value);
        if (movers.size() == into.size() && !movers.empty()) {
          for (std::size_t i = 0; i < movers.size(); ++i)
            place(movers[i], {Target::Kind::object, "", into[i]});
          return Ok{};
        }
      }
      if (movers.size() != spots.size())
        return fail("'respectively' pairs unequal lists in '" + clause + "'");
      for (std::size_t i = 0; i < movers.size(); ++i) place(movers[i], spot_target(*spots[i]));
      return Ok{};
    }
    return interpret_puts(clause, mentions);
  }

  /// "put A on S1 and B on S2", "put A and B in the bowl", "put B in it", "set A on S, place B on
  /// it".
  /// interpret_puts_of_clause, with place() checking what it places again (moved_middle_).
  Status<> interpret_puts(const std::string& clause, const std::vector<Mention>& mentions) {
    const bool outer = !in_puts_;
    in_puts_ = true;
    auto st = interpret_puts_of_clause(clause, mentions);
    if (outer) in_puts_ = false;
    return st;
  }

  Status<> interpret_puts_of_clause(const std::string& clause,
                                    const std::vector<Mention>& mentions) {
    std::vector<std::string> pending;
    // Objects this clause sent to a room, no spot named for them yet.
    std::vector<std::string> in_room;
    support_.clear();
    bool placed_any = false;
    for (std::size_t i = 0; i < mentions.size(); ++i) {
      const Mention& m = mentions[i];
      const bool object_target_next = i + 1 < mentions.size() &&
                                      mentions[i + 1].kind != Mention::Kind::spot &&
                                      mentions[i + 1].after_preposition;
      if (m.kind == Mention::Kind::room && !pending.empty() && m.after_preposition &&
          !object_target_next) {
        // "move A and B to the kitchen, the red one on S": the objects go to the room; a spot
        // named later is for those named again, else for them ("take A to the kitchen, on S").
        for (const auto& o : pending) place(o, {Target::Kind::room, "", m.value});
        in_room = std::exchange(pending, {});
        placed_any = true;
        continue;
      }
      if (m.kind == Mention::Kind::spot && pending.empty() && !in_room.empty()) {
        place_on_named_spot(in_room[0], spot_target(m));
        for (std::size_t k = 1; k < in_room.size(); ++k)
          place(in_room[k], {Target::Kind::object, "", in_room[k - 1]});
        last_placed_ = in_room[0];
        in_room.clear();
        continue;
      }
      if (m.kind == Mention::Kind::object) in_room.clear();
      if (m.kind == Mention::Kind::room) {
        // "stack A on B in the living room, and C on S": B, with nowhere else to go, stands in
        // that room.
        const bool support_placed =
            std::any_of(goal_.placements.begin(), goal_.placements.end(),
                        [&](const Placement& p) { return p.object == base_of(support_); });
        if (pending.empty() && !support_.empty() && !support_placed) {
          const std::string latest = last_placed_;
          place(base_of(support_), {Target::Kind::room, "", m.value});
          last_placed_ = latest;
        }
        continue;
      }
      // "them" of objects that make no stack, moved or a support: not read as one of them.
      if (them_without_a_stack(m)) return fail("I do not understand '" + clause + "'");
      bool target = m.kind == Mention::Kind::spot || (m.after_preposition && !pending.empty());
      if (!target) {
        if (m.kind == Mention::Kind::object || m.kind == Mention::Kind::pronoun) {
          for (const auto& o : resolve_all(m)) {
            // An "it" with nothing before it to name, or naming an object already pending, adds
            // nothing ("move the red block until it is on ...").
            if (!o.empty() && std::find(pending.begin(), pending.end(), o) == pending.end())
              pending.push_back(o);
          }
        }
        continue;
      }
      if (pending.empty()) {
        // "put A on B in the top right corner": B stands on that spot (the lowest object of
        // B's stack: "stack A on B and C on A, all on S").
        if (m.kind == Mention::Kind::spot && !support_.empty())
          place_on_named_spot(base_of(support_), spot_target(m));
        else if (m.kind == Mention::Kind::spot && placed_any)
          // A spot no object goes to ("put A on S, to the right"): a place the model did not read.
          return fail("I do not understand '" + clause + "'");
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
        // "then put the blue block on (top of) them" after a stack: on its top (was on its lowest
        // object, beside the block already there, silently).
        if (m.kind == Mention::Kind::pronoun && m.value == "them" && incoming_held_.empty())
          support = top_of(support);
        std::vector<std::string> movers;
        for (const auto& p : pending) {
          if (p != support) movers.push_back(p);
        }
        // Several objects put on one block ("put green and then red on top of it", "put A and B
        // on the blue block"): a block holds one block, so they form a stack on it, in the order
        // said where the clause says one ("then", "followed by", "in that order"); where it says
        // none, which goes on top is not said and matters: not understood (was each on the
        // block, which no plan reaches).
        if (movers.size() >= 2 && !support.ends_with("bowl") && world_.object(support)) {
          static const Regex order_said(R"(\b(?:then|followed by|after (?:it|that))\b)");
          // Between the first of them and the block, or after the block ("..., in that order").
          std::size_t first = 0;
          for (std::size_t k = i; k-- > 0;) {
            if (mentions[k].kind == Mention::Kind::object && mentions[k].value == movers[0]) {
              first = mentions[k].position;
              break;
            }
          }
          static const Regex order_after(
              R"(^[^,;]*?\b(?:in (?:that|this|the same|the given) order|in order)\b)");
          const std::string said = clause.substr(first, m.position - first);
          // A level named ("red first", "blue at the bottom", "green on top") says it too.
          const bool levels_named = !top_levels(clause).empty() || !bottom_levels(clause).empty();
          if (!has(said, order_said) && !has(clause.substr(m.position), order_after) &&
              !levels_named)
            return fail("which of the blocks put on the " + support +
                        " goes on top is not said in '" + clause + "'");
          if (levels_named) movers = with_explicit_ends(clause, movers);
          std::string below = support;
          for (const auto& p : movers) {
            place(p, {Target::Kind::object, "", below});
            below = p;
          }
          support_ = support;
          last_placed_ = movers.back();
          placed_any = true;
          pending.clear();
          continue;
        }
        for (const auto& p : movers) place(p, {Target::Kind::object, "", support});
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
    static const Regex top(
        R"(\b(red|blue|yellow|green) (?:block |one )?(?:at the top|on top|on the top|last|highest|uppermost|at the end)\b(?! (?:side|left|right|corner)))");
    std::set<std::string> colours;
    for (RegexIterator it(clause.begin(), clause.end(), top), e; it != e; ++it)
      colours.insert((*it)[1]);
    return colours;
  }

  /// The colours the clause calls the bottom level ("green first", "blue lowest").
  static std::set<std::string> bottom_levels(const std::string& clause) {
    static const Regex bottom(
        R"(\b(red|blue|yellow|green) (?:block |one )?(?:first|lowest|at the bottom|at the base|on the bottom)\b(?! (?:side|left|right|corner)))");
    std::set<std::string> colours;
    for (RegexIterator it(clause.begin(), clause.end(), bottom), e; it != e; ++it)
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

  /// The levels of a tower a clause's " with " list gives as pairs of one object on another
  /// ("with A on B and C on A"), from the base up; empty unless every object after " with " is
  /// in such a pair and the pairs make one tower of at least three levels.
  static std::vector<std::string> chained_pairs(const std::string& clause,
                                                const std::vector<Mention>& mentions) {
    const auto at = clause.find(" with ");
    if (at == std::string::npos || clause.find("order of") != std::string::npos) return {};
    static const Regex on_word(R"(\b(?:on|onto) (?:the )?$)");
    std::map<std::string, std::string> below;  // upper -> lower
    std::set<std::string> lowers;
    const Mention* upper = nullptr;
    for (const auto& m : mentions) {
      if (m.position < at) continue;
      if (m.kind == Mention::Kind::pronoun) return {};
      if (m.kind != Mention::Kind::object) continue;
      if (!m.after_preposition) {
        if (upper) return {};
        upper = &m;
        continue;
      }
      if (!upper || !std::regex_search(clause.substr(0, m.position), on_word) ||
          below.count(upper->value) || lowers.count(m.value) || upper->value == m.value)
        return {};
      below[upper->value] = m.value;
      lowers.insert(m.value);
      upper = nullptr;
    }
    if (upper || below.size() < 2) return {};
    std::vector<std::string> bases;
    for (const auto& l : lowers) {
      if (!below.count(l)) bases.push_back(l);
    }
    if (bases.size() != 1) return {};
    std::map<std::string, std::string> above;
    for (const auto& [u, l] : below) above[l] = u;
    std::vector<std::string> tower{bases[0]};
    while (above.count(tower.back()) && tower.size() <= below.size())
      tower.push_back(above[tower.back()]);
    if (tower.size() != below.size() + 1) return {};
    return tower;
  }

  /// Stacks: "stack A on B [on S]", "stack A and then C on B", "stack the blocks in the order of
  /// x, y on S", "build a tower on S with A at the bottom, then B, then C on top".
  Status<> interpret_stack(const std::string& clause, const std::vector<Mention>& mentions) {
    std::vector<std::string> order;
    std::optional<std::string> base_object;
    std::optional<Target> base_spot;
    // "it" among the levels ("with green at the base and yellow on it") is the level below;
    // before them ("pile the red and yellow blocks on it, red first") it is the base.
    std::smatch levels;
    const std::size_t levels_at = std::regex_search(clause, levels, grammar().tower_levels)
                                      ? static_cast<std::size_t>(levels.position(0))
                                      : std::string::npos;
    for (const auto& m : mentions) {
      if (m.kind == Mention::Kind::pronoun && incoming_held_.empty() && levels_at < m.position)
        continue;
      // "stack them" after objects that make no stack ("move A and B to the kitchen, then stack
      // them on S"): not read as the object placed last.
      if (them_without_a_stack(m)) return fail("I do not understand '" + clause + "'");
      if (m.kind == Mention::Kind::spot) {
        base_spot = spot_target(m);
      } else if ((m.kind == Mention::Kind::object || m.kind == Mention::Kind::pronoun) &&
                 m.after_preposition && !has(clause.substr(m.end, 24), grammar().level_word)) {
        base_object = resolve(m);
      } else if (m.kind == Mention::Kind::object || m.kind == Mention::Kind::pronoun) {
        for (const auto& o : resolve_all(m)) order.push_back(o);
      }
    }
    // Levels said as pairs ("with the green block on top of the yellow block and the red block
    // on the green block"): the tower the pairs chain into, from its base up.
    std::vector<std::string> chained = chained_pairs(clause, mentions);
    if (!chained.empty()) {
      for (const auto& o : order) {
        if (std::find(chained.begin(), chained.end(), o) == chained.end()) chained.push_back(o);
      }
      order = chained;
      base_object.reset();
    }
    auto at = clause.find("order of");
    if (at == std::string::npos) at = clause.find(" with ");
    // A dash opens the levels as "with" does ("stack A, B and C on S - A at the bottom, then C":
    // the levels were in the order the clause named the blocks, silently).
    if (at == std::string::npos) at = clause.find(" - ");
    if (!chained.empty()) at = std::string::npos;
    if (at != std::string::npos) {
      std::vector<std::string> listed;
      for (const auto& m : mentions) {
        if (m.kind == Mention::Kind::object && m.position > at) listed.push_back(m.value);
      }
      // A partial list ("with red at the bottom") names the lowest levels; the others follow in
      // the order they were named. A level named "at the top" or "last" goes last.
      if (!listed.empty() && clause.find("order of") != std::string::npos) {
        // "stack the blocks in the order of x, y": exactly these levels; "the blocks" meant them.
        for (const auto& o : order) {
          if (std::find(listed.begin(), listed.end(), o) == listed.end()) meant_by_list_.insert(o);
        }
        order = listed;
      } else if (!listed.empty()) {
        std::vector<std::string> rest;
        for (const auto& o : order) {
          if (std::find(listed.begin(), listed.end(), o) == listed.end()) rest.push_back(o);
        }
        // Levels listed from the top down ("with A at the very top, B under it, then C, and D at
        // the bottom"): the first named is the highest, the levels not named go below them.
        static const Regex downward(R"(\b(?:under|below|beneath|underneath) (?:it|that)\b)");
        static const Regex upward(R"(\b(?:on|above|on top of|over) (?:it|that)\b)");
        const std::string list = clause.substr(at);
        if (listed.size() >= 2 && !has(list, upward) &&
            (is_top_level(clause, listed[0]) || has(list, downward))) {
          std::reverse(listed.begin(), listed.end());
          rest.insert(rest.end(), listed.begin(), listed.end());
          listed = rest;
          rest.clear();
        }
        std::vector<std::string> merged = listed;
        // "stack A on S with B on it": B goes on A.
        const std::string on_it = " with the " + listed[0] + " on it";
        if (!rest.empty() && listed.size() == 1 &&
            (is_top_level(clause, listed[0]) || clause.find(on_it) != std::string::npos)) {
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
    if (has(clause, grammar().reverse)) std::reverse(order.begin(), order.end());
    if (has(clause, grammar().top_down) || has(clause, grammar().from_top))
      std::reverse(order.begin(), order.end());
    const Mention* room = nullptr;
    for (const auto& m : mentions) {
      if (m.kind == Mention::Kind::room) room = &m;
    }
    if (!base_spot && room) base_spot = Target{Target::Kind::room, "", room->value};
    // A stack on a place that is no spot ("stack A, B and C on the shelf", "stack A on B on
    // the shelf"): which spot is not said (was the place dropped, the stack left where its base
    // stands).
    static const Regex unread_place(R"(\b(?:on|onto|to|in|into|at|atop) the shelf\b)");
    if (!base_spot && has(clause, unread_place))
      return fail("I do not understand '" + clause + "'");
    if (base_object) {
      order.erase(std::remove(order.begin(), order.end(), *base_object), order.end());
      if (order.empty()) return fail("a stack without blocks in '" + clause + "'");
      // "put A on S of the kitchen counter. In the kitchen, stack B on it": the room frames the
      // clause; A keeps the spot the text gave it in that room (was the room alone, S lost), and
      // one of another room is not understood.
      const auto placed =
          std::find_if(goal_.placements.begin(), goal_.placements.end(),
                       [&](const Placement& p) { return p.object == *base_object; });
      if (base_spot && base_spot->kind == Target::Kind::room && placed != goal_.placements.end() &&
          placed->target.kind == Target::Kind::spot) {
        const TextArea* area = world_.area(placed->target.area);
        if (!area || area->room != base_spot->name)
          return fail("I do not understand '" + clause + "'");
        base_spot.reset();
      }
      if (base_spot) place(*base_object, *base_spot);
      place(order[0], {Target::Kind::object, "", *base_object});
      for (std::size_t i = 1; i < order.size(); ++i)
        place(order[i], {Target::Kind::object, "", order[i - 1]});
      last_placed_ = order.back();
      return Ok{};
    }
    if (order.empty()) return fail("a stack without blocks in '" + clause + "'");
    if (!base_spot && order.size() < 2) return fail("a stack without a place in '" + clause + "'");
    // A stack whose bottom level the clause names, on a spot the reading already puts another
    // object on ("put A on S, then build a tower on S with B at the bottom"): which goes where
    // is not said (was B on A).
    if (base_spot && base_spot->kind == Target::Kind::spot) {
      const bool filled =
          std::any_of(goal_.placements.begin(), goal_.placements.end(), [&](const Placement& p) {
            return std::find(order.begin(), order.end(), p.object) == order.end() &&
                   p.target.kind == Target::Kind::spot && p.target.name == base_spot->name &&
                   (p.target.area.empty() || base_spot->area.empty() ||
                    p.target.area == base_spot->area);
          });
      if (filled) {
        const Regex bottom("\\b(?:the )?" + order[0].substr(0, order[0].find(' ')) +
                           "(?: block| one)? (?:at the (?:very )?(?:bottom|base)|on the bottom|"
                           "lowest|bottommost|first)\\b|\\border of (?:the )?" +
                           order[0].substr(0, order[0].find(' ')) + "\\b");
        if (has(clause, bottom)) return fail("I do not understand '" + clause + "'");
      }
    }
    chain(order, base_spot);
    last_placed_ = order.back();
    return Ok{};
  }

  const TextWorld& world_;
  WorldPatterns patterns_;
  GoalSpec goal_;
  std::string last_placed_;
  /// A block in the middle of a stack the reading placed again elsewhere (place()).
  std::string moved_middle_;
  /// True while interpret_puts reads a clause's placements.
  bool in_puts_ = false;
  std::string support_;  ///< the object the latest target of interpret_puts named, if it was one
  std::vector<std::string> held_;           ///< objects the latest clause took up, unplaced
  std::vector<std::string> incoming_held_;  ///< held_ of the clause before the current one
  std::string unused_hold_clause_;          ///< a clause whose objects no later clause placed
  /// The objects the clauses read so far name, with the clause naming each.
  std::vector<std::pair<std::string, std::string>> mentioned_;
  /// Objects a plural named that a list of levels then left out ("the blocks in the order of x,
  /// y"): not part of the goal, and not a sign of a reading left incomplete.
  std::set<std::string> meant_by_list_;
};

}  // namespace

Result<GoalSpec> parse_normalized_instruction(const std::string& normalized,
                                              const TextWorld& world) {
  return InstructionParser(world).parse(normalized);
}

std::string stated_goal(const GoalSpec& goal, const TextWorld& world) {
  std::string out;
  for (const auto& p : resolve_goal(world, goal)) {
    std::string sentence = "put the " + p.object;
    switch (p.target.kind) {
      case Target::Kind::spot:
        sentence += " on the " + p.target.name;
        if (!p.target.area.empty()) sentence += " of the " + p.target.area;
        break;
      case Target::Kind::object:
        sentence += (p.target.name.ends_with("bowl") ? " in the " : " on the ") + p.target.name;
        break;
      case Target::Kind::room:
        sentence += " in the " + p.target.name;
        break;
    }
    out += (out.empty() ? "" : "; ") + sentence;
  }
  return out;
}

Result<GoalSpec> parse_instruction(const std::string& text, const TextWorld& world,
                                   const Lexicon& lexicon) {
  return parse_normalized_instruction(normalize_instruction(text, lexicon), world);
}

}  // namespace lipbench::llm::reference
