// The clause grammar's pieces of the reference model's reading (instruction_parts.h): spots and
// areas of a world, mentions in a clause, clause splitting and the grammar's fixed patterns.

#include <algorithm>
#include <cctype>
#include <set>
#include <string_view>

#include "llm_backends/reference/instruction_parts.h"
#include "util/regex.h"

namespace lipbench::llm::reference::reading {

namespace {

bool is_word_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

/// True when `word` occurs in `text` at `at` as a whole word.
bool whole_word_at(const std::string& text, std::size_t at, std::string_view word) {
  if (text.compare(at, word.size(), word) != 0) return false;
  if (at > 0 && is_word_char(text[at - 1])) return false;
  const std::size_t end = at + word.size();
  return end >= text.size() || !is_word_char(text[end]);
}

/// The words of a text with their offsets (letters, digits, inner apostrophes and hyphens), and
/// commas as words of their own.
struct Word {
  std::size_t begin, end;
  std::string_view text;
};

std::vector<Word> words_of(const std::string& text) {
  std::vector<Word> words;
  for (std::size_t i = 0; i < text.size();) {
    if (text[i] == ',') {
      words.push_back({i, i + 1, std::string_view(text).substr(i, 1)});
      ++i;
    } else if (is_word_char(text[i])) {
      std::size_t j = i;
      while (j < text.size() &&
             (is_word_char(text[j]) || ((text[j] == '\'' || text[j] == '-') &&
                                        j + 1 < text.size() && is_word_char(text[j + 1]))))
        ++j;
      words.push_back({i, j, std::string_view(text).substr(i, j - i)});
      i = j;
    } else {
      ++i;
    }
  }
  return words;
}

bool is_colour(std::string_view w) {
  return w == "red" || w == "blue" || w == "yellow" || w == "green";
}

}  // namespace

WorldPatterns::WorldPatterns(const TextWorld& world) {
  for (const auto& a : world.areas) {
    areas.push_back(a.name);
    for (const auto& s : a.spots) spots.push_back(s);
  }
  std::stable_sort(spots.begin(), spots.end(),
                   [](auto& a, auto& b) { return a.size() > b.size(); });
  spots.erase(std::unique(spots.begin(), spots.end()), spots.end());
  // An area also by its last word where that names it alone ("the counter").
  qualifiers = areas;
  for (const auto& a : areas) {
    const auto space = a.rfind(' ');
    if (space == std::string::npos) continue;
    const std::string last = a.substr(space + 1);
    if (area_named(areas, last) == a) qualifiers.push_back(last);
  }
  for (const auto& a : world.areas) {
    const auto in_room = std::count_if(world.areas.begin(), world.areas.end(),
                                       [&](const TextArea& o) { return o.room == a.room; });
    if (!a.room.empty() && in_room == 1) room_areas.emplace_back(a.room, a.name);
  }
}

std::optional<SpotMatch> WorldPatterns::spot_at(const std::string& text, std::size_t at,
                                                const std::string& spot) const {
  if (!whole_word_at(text, at, spot)) return std::nullopt;
  SpotMatch match{at + spot.size(), ""};
  for (std::string_view link : {" of the ", " on the "}) {
    if (text.compare(match.end, link.size(), link) != 0) continue;
    for (const auto& q : qualifiers) {
      if (whole_word_at(text, match.end + link.size(), q)) {
        match.area = q;
        match.end += link.size() + q.size();
        return match;
      }
    }
  }
  return match;
}

std::string qualify_areas(const std::string& sentence, const WorldPatterns& patterns,
                          const std::string& default_area) {
  if (patterns.areas.size() < 2) return sentence;
  struct Hit {
    std::size_t start, end;
    std::string area;
  };
  std::vector<Hit> hits;
  for (std::size_t at = 0; at < sentence.size();) {
    std::optional<SpotMatch> match;
    for (const auto& spot : patterns.spots) {
      if ((match = patterns.spot_at(sentence, at, spot))) break;
    }
    if (!match) {
      ++at;
      continue;
    }
    hits.push_back({at, match->end, match->area});
    at = match->end;
  }
  std::string out = sentence;
  for (std::size_t i = hits.size(); i-- > 0;) {
    if (!hits[i].area.empty()) continue;
    std::string area = default_area;
    // An area named as the spot's modifier ("the counter middle", "the kitchen counter top
    // side"): that area (was the area of the object's own place).
    for (const auto& q : patterns.qualifiers) {
      const std::string named = "the " + q + " ";
      if (area.empty() && hits[i].start >= named.size() &&
          sentence.compare(hits[i].start - named.size(), named.size(), named) == 0)
        area = area_named(patterns.areas, q);
    }
    // An area named just before the spot ("move it to the kitchen counter, on the top side"),
    // also by the last word of its name alone ("and the blue block on the table, in the middle").
    for (const auto& a : patterns.areas) {
      const std::string last = a.substr(a.rfind(' ') + 1);
      const bool unique_last = area_named(patterns.areas, last) == a;
      for (const char* joint : {", on the ", ", in the ", ", at the ", " on the ", " at the "}) {
        for (const std::string& named : {a + joint, "the " + last + joint}) {
          if (named.starts_with("the ") && !unique_last) continue;
          if (area.empty() && hits[i].start >= named.size() &&
              sentence.compare(hits[i].start - named.size(), named.size(), named) == 0)
            area = a;
        }
      }
    }
    // A room of one area just before the spot ("take it to the kitchen, on the middle").
    for (const auto& [room, room_area] : patterns.room_areas) {
      for (const char* joint : {", on the ", ", in the ", ", at the "}) {
        const std::string named = "the " + room + joint;
        if (area.empty() && hits[i].start >= named.size() &&
            sentence.compare(hits[i].start - named.size(), named.size(), named) == 0)
          area = room_area;
      }
    }
    // The area of another spot of the sentence, unless an area (or a room of one area) is named
    // between the two: "..., one in the bottom left corner of the counter and the other in the
    // bottom right corner, and the blue block on the living room table in the middle" puts the
    // middle on the table, the area named for its own clause (was the counter's, silently).
    auto area_named_between = [&](std::size_t from, std::size_t to) {
      if (from >= to) return false;
      const std::string between = sentence.substr(from, to - from);
      for (const auto& a : patterns.areas) {
        const std::string last = a.substr(a.rfind(' ') + 1);
        if (between.find(a) != std::string::npos) return true;
        if (area_named(patterns.areas, last) == a) {
          for (auto at = between.find("the " + last); at != std::string::npos;
               at = between.find("the " + last, at + 1))
            if (whole_word_at(between, at, "the " + last)) return true;
        }
      }
      for (const auto& [room, room_area] : patterns.room_areas) {
        if (between.find("the " + room) != std::string::npos) return true;
      }
      return false;
    };
    for (std::size_t j = i + 1; j < hits.size() && area.empty(); ++j) {
      if (area_named_between(hits[i].end, hits[j].start)) break;
      area = hits[j].area;
    }
    for (std::size_t j = i; j-- > 0 && area.empty();) {
      if (area_named_between(hits[j].end, hits[i].start)) break;
      area = hits[j].area;
    }
    // Else the area the sentence names on its own: the nearest named before the spot, by its
    // name, by its unique last word or by a room of one area ("... of the counter, and the blue
    // block on the table in the middle": the table, not the counter or the kitchen said before
    // it); a room only where no room follows the spot ("the top side in the living room") and no
    // area is named after it; else the area named after it ("move the green block to the
    // kitchen counter and put it on the middle").
    if (area.empty()) {
      std::size_t best_before = std::string::npos, best_after = std::string::npos;
      std::string before_area, after_area;
      bool before_is_room = false;
      auto nearer_before = [&](std::size_t at, const std::string& a, bool room) {
        if (at < hits[i].start && (best_before == std::string::npos || at > best_before)) {
          best_before = at;
          before_area = a;
          before_is_room = room;
        }
      };
      for (const auto& a : patterns.areas) {
        for (auto at = sentence.find(a); at != std::string::npos; at = sentence.find(a, at + 1)) {
          if (!whole_word_at(sentence, at, a)) continue;
          if (at < hits[i].end)
            nearer_before(at, a, false);
          else if (at < best_after) {
            best_after = at;
            after_area = a;
          }
        }
        const std::string last = "the " + a.substr(a.rfind(' ') + 1);
        if (last.size() == a.size() + 4 || area_named(patterns.areas, last.substr(4)) != a)
          continue;
        for (auto at = sentence.find(last); at != std::string::npos;
             at = sentence.find(last, at + 1))
          if (whole_word_at(sentence, at, last)) nearer_before(at + 4, a, false);
      }
      std::size_t room_after = std::string::npos;
      std::string room_after_area;
      for (const auto& [room, room_area] : patterns.room_areas) {
        for (auto at = sentence.find("the " + room); at != std::string::npos;
             at = sentence.find("the " + room, at + 1)) {
          if (!whole_word_at(sentence, at, "the " + room)) continue;
          if (at < hits[i].end)
            nearer_before(at, room_area, true);
          else if (at < room_after) {
            room_after = at;
            room_after_area = room_area;
          }
        }
      }
      // The only area of the room named right after the spot ("the top side in the kitchen").
      std::string room_right_after;
      for (const auto& [room, room_area] : patterns.room_areas) {
        if (sentence.compare(hits[i].end, room.size() + 8, " in the " + room) == 0)
          room_right_after = room_area;
      }
      if (!before_area.empty() && !before_is_room)
        area = before_area;
      else if (!after_area.empty())
        area = after_area;
      else if (!room_right_after.empty())
        area = room_right_after;
      else if (!before_area.empty())
        area = before_area;
      else
        area = room_after_area;
    }
    if (!area.empty()) out.insert(hits[i].end, " of the " + area);
  }
  return out;
}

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
  std::set<std::string> rooms;
  for (const auto& a : world.areas) rooms.insert(a.room);
  // Spots, longest name first, with the area that qualifies them ("of the kitchen counter").
  for (const auto& spot : patterns.spots) {
    for (auto at = clause.find(spot); at != std::string::npos; at = clause.find(spot, at + 1)) {
      auto match = patterns.spot_at(clause, at, spot);
      if (!match || !claim(at, match->end - at)) continue;
      std::string area = match->area;
      if (std::string named = area_named(patterns.areas, area); !named.empty()) area = named;
      found.push_back({Mention::Kind::spot, spot, area, at, match->end});
    }
  }
  const std::vector<Word> words = words_of(clause);
  auto kind_of = [](std::string_view w) -> std::string {
    if (w == "block" || w == "blocks") return "block";
    if (w == "bowl" || w == "bowls") return "bowl";
    return "";
  };
  // Colour lists before a kind: "the red, blue and yellow blocks", "the green bowl".
  for (std::size_t i = 0; i < words.size(); ++i) {
    if (!is_colour(words[i].text)) continue;
    std::vector<std::size_t> colours{i};
    std::size_t j = i + 1, last_with_kind = std::string::npos;
    std::string kind;
    for (;;) {
      if (j < words.size() && !(kind = kind_of(words[j].text)).empty()) {
        last_with_kind = j;
        break;
      }
      std::size_t k = j;
      if (k < words.size() && words[k].text == ",") ++k;
      if (k < words.size() && words[k].text == "and") ++k;
      if (k >= words.size() || !is_colour(words[k].text)) break;
      colours.push_back(k);
      j = k + 1;
    }
    if (last_with_kind == std::string::npos) continue;
    if (!claim(words[i].begin, words[last_with_kind].end - words[i].begin)) continue;
    for (std::size_t c : colours) {
      found.push_back({Mention::Kind::object, std::string(words[c].text) + " " + kind, "",
                       words[c].begin, words[c].end});
    }
    i = last_with_kind;
  }
  std::vector<std::string> bowls;
  for (const auto& o : world.objects) {
    if (o.name.ends_with("bowl")) bowls.push_back(o.name);
  }
  for (std::size_t i = 0; i < words.size(); ++i) {
    const Word& w = words[i];
    if (is_colour(w.text)) {
      // A colour alone names the block of that colour.
      if (claim(w.begin, w.end - w.begin))
        found.push_back(
            {Mention::Kind::object, std::string(w.text) + " block", "", w.begin, w.end});
    } else if (w.text == "bowl" && bowls.size() == 1) {
      // "the bowl" of a world with one bowl.
      const std::size_t at = i > 0 && (words[i - 1].text == "the" || words[i - 1].text == "a")
                                 ? words[i - 1].begin
                                 : w.begin;
      if (claim(at, w.end - at)) found.push_back({Mention::Kind::object, bowls[0], "", at, w.end});
    }
  }
  for (const auto& room : rooms) {
    for (auto at = clause.find(room); at != std::string::npos; at = clause.find(room, at + 1)) {
      if (whole_word_at(clause, at, room) && claim(at, room.size()))
        found.push_back({Mention::Kind::room, room, "", at, at + room.size()});
    }
  }
  // "the counter", "the table" in a world of several rooms: the room of the one area whose name
  // is that, or ends with that word, where it is its room's only area ("the sorting desk" of the
  // office, as "the kitchen counter" names the kitchen).
  if (rooms.size() > 1) {
    for (const auto& [room, area] : patterns.room_areas) {
      for (auto at = clause.find(area); at != std::string::npos; at = clause.find(area, at + 1)) {
        if (whole_word_at(clause, at, area) && claim(at, area.size()))
          found.push_back({Mention::Kind::room, room, "", at, at + area.size()});
      }
      const auto space = area.rfind(' ');
      if (space == std::string::npos) continue;
      const std::string last = area.substr(space + 1);
      if (area_named(patterns.areas, last) != area) continue;
      const std::string phrase = "the " + last;
      for (auto at = clause.find(phrase); at != std::string::npos;
           at = clause.find(phrase, at + 1)) {
        const std::size_t word = at + 4;
        if (whole_word_at(clause, at, phrase) && claim(word, last.size()))
          found.push_back({Mention::Kind::room, room, "", word, word + last.size()});
      }
    }
  }
  for (const Word& w : words) {
    if ((w.text == "it" || w.text == "them") && claim(w.begin, w.end - w.begin))
      found.push_back({Mention::Kind::pronoun, std::string(w.text), "", w.begin, w.end});
  }
  std::sort(found.begin(), found.end(),
            [](const Mention& a, const Mention& b) { return a.position < b.position; });
  // A target: right after on/in/to/at/onto, optionally with "the" or "a" between.
  for (auto& m : found) {
    auto before = std::find_if(words.rbegin(), words.rend(),
                               [&](const Word& w) { return w.end <= m.position; });
    if (before != words.rend() && (before->text == "the" || before->text == "a")) ++before;
    m.after_preposition = before != words.rend() &&
                          (before->text == "on" || before->text == "in" || before->text == "to" ||
                           before->text == "at" || before->text == "onto");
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
  static const Regex verbs(
      R"(^(put|place|stack|move|set|bring|arrange|pile|build|transfer|carry|drop|position|take|make|keep|leave|swap|fill|empty|gather|return|line)\b)");
  // A clause with its own subject: "..., and the yellow block ends up in the kitchen", also a
  // coordinated one ("..., and both the red and the yellow block belong in the bowl").
  static const Regex subject(
      R"(^(?:(?:the )?(?:red|blue|yellow|green) (?:block|bowl)s?|(?:both )?the (?:(?:red|blue|yellow|green)(?: (?:block|bowl))?(?:,| and|, and) (?:the )?)+(?:red|blue|yellow|green) (?:block|bowl)s?|it) (?:goes|go|ends?|should|must|is|are|stays?|remains?|needs?|has|have|belongs?|sits?|will|can|shall|wants?|gets?|occup(?:y|ies)|rests?|stands?|lies|lie)\b)");
  static const Regex place_phrase(R"( (?:on|in|to|at) )");
  static const Regex joiner(
      R"((?:,\s*|\s+)(?:and\s+then|then|and|after that|finally|also|but)\s+|,\s+)");
  std::vector<std::string> clauses;
  std::size_t start = 0;
  for (RegexIterator it(sentence.begin(), sentence.end(), joiner), end; it != end; ++it) {
    std::size_t after = static_cast<std::size_t>(it->position(0) + it->length(0));
    std::string rest = sentence.substr(after);
    // A subject starts a clause only after a clause that has its place already ("put A on S and
    // B goes ..."), not inside a coordinated subject ("both A and B are ...").
    std::string segment(1, ' ');
    segment.append(sentence, start, static_cast<std::size_t>(it->position(0)) - start);
    segment += ' ';
    const bool has_place = std::regex_search(segment, place_phrase);
    // "A is fine, but B goes to S": a clause of its own after "but" and a subject, also where the
    // clause before has no place (was one clause, A taken with B to S); "..., but put ..." is not
    // split (an exception to the clause before, read with it).
    const bool but = it->str().find("but") != std::string::npos;
    if ((!but && std::regex_search(rest, verbs)) ||
        ((has_place || but) && std::regex_search(rest, subject))) {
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
  static const Regex object(R"(\b([a-z]+(?:-[a-z]+)*) (?:blocks?|bowls?)\b)");
  for (RegexIterator it(text.begin(), text.end(), object), e; it != e; ++it) {
    if (!modifiers.count((*it)[1])) return it->str();
  }
  return "";
}

}  // namespace lipbench::llm::reference::reading
