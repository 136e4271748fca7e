// The clause grammar's pieces of the reference model's reading (instruction_parts.h): spots and
// areas of a world, mentions in a clause, clause splitting and the grammar's fixed patterns.

#include <algorithm>
#include <set>

#include "llm_backends/reference/instruction_parts.h"

namespace lipbench::llm::reference::reading {

WorldPatterns::WorldPatterns(const TextWorld& world) {
  std::vector<std::string> spots;
  for (const auto& a : world.areas) {
    areas.push_back(a.name);
    for (const auto& s : a.spots) spots.push_back(s);
  }
  std::sort(spots.begin(), spots.end(), [](auto& a, auto& b) { return a.size() > b.size(); });
  std::string area_alt;
  for (const auto& a : areas) area_alt += (area_alt.empty() ? "" : "|") + a;
  for (const auto& spot : spots) {
    spot_mentions.emplace_back(
        spot, std::regex("\\b" + spot + "\\b(?: (?:of|on) the (" + area_alt + "|table|counter))?"));
  }
  if (areas.size() < 2) return;
  spots.erase(std::unique(spots.begin(), spots.end()), spots.end());
  std::string spot_alt;
  for (const auto& s : spots) spot_alt += (spot_alt.empty() ? "" : "|") + s;
  qualified_spot.emplace("\\b(" + spot_alt + ")\\b( (?:of|on) the (" + area_alt +
                         "|table|counter))?");
}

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
    std::string segment(1, ' ');
    segment.append(sentence, start, static_cast<std::size_t>(it->position(0)) - start);
    segment += ' ';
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

}  // namespace lipbench::llm::reference::reading
