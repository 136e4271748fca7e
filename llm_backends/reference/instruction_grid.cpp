// The reference model's grid of a table's spots (instruction_parts.h): spots as cells of the
// 3 x 3 grid, relations between them, where the text or the world puts an object, the model's
// choice among candidate spots; and the grid descriptions of the semantic layer (rows and
// columns, the corner of two sides, counted steps around the corners, the spot nearest to or
// farthest from a place).

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <map>
#include <optional>

#include "llm_backends/reference/instruction_names.h"
#include "llm_backends/reference/instruction_parts.h"
#include "util/regex.h"

namespace lipbench::llm::reference::reading {

std::optional<GridSpot> grid_of(const std::string& spot) {
  static const std::map<std::string, GridSpot> grid{
      {"top left corner", {-1, 1}},     {"top side", {0, 1}},     {"top right corner", {1, 1}},
      {"left side", {-1, 0}},           {"middle", {0, 0}},       {"right side", {1, 0}},
      {"bottom left corner", {-1, -1}}, {"bottom side", {0, -1}}, {"bottom right corner", {1, -1}}};
  auto it = grid.find(spot);
  if (it == grid.end()) return std::nullopt;
  return it->second;
}

std::string spot_at(int x, int y) {
  static const char* names[3][3] = {{"bottom left corner", "left side", "top left corner"},
                                    {"bottom side", "middle", "top side"},
                                    {"bottom right corner", "right side", "top right corner"}};
  return names[x + 1][y + 1];
}

bool is_kind(const std::string& head, const GridSpot& g) {
  if (head == "corner") return g.x != 0 && g.y != 0;
  if (head == "side") return (g.x == 0) != (g.y == 0);
  return true;
}

std::optional<std::string> related_spot(const std::string& head, const std::string& relation,
                                        const std::string& from) {
  auto g = grid_of(from);
  if (!g) return std::nullopt;
  if (relation == "clockwise" || relation == "counterclockwise") {
    auto it = std::find(kRing.begin(), kRing.end(), from);
    if (it == kRing.end()) return std::nullopt;
    const long step = relation == "clockwise" ? 1 : 3;
    return kRing[static_cast<std::size_t>((it - kRing.begin() + step) % 4)];
  }
  if (relation == "opposite") {
    GridSpot r{-g->x, -g->y};
    if ((r.x == g->x && r.y == g->y) || !is_kind(head, r)) return std::nullopt;
    return spot_at(r.x, r.y);
  }
  int dx = 0, dy = 0;
  if (relation == "left") dx = -1;
  if (relation == "right") dx = 1;
  if (relation == "above") dy = 1;
  if (relation == "below") dy = -1;
  if (dx == 0 && dy == 0) return std::nullopt;
  for (int x = g->x + dx, y = g->y + dy; x >= -1 && x <= 1 && y >= -1 && y <= 1; x += dx, y += dy) {
    if (is_kind(head, {x, y})) return spot_at(x, y);
  }
  return std::nullopt;
}

std::string relation_of(const std::string& phrase) {
  if (phrase.find("counterclockwise") != std::string::npos) return "counterclockwise";
  if (phrase.find("clockwise") != std::string::npos) return "clockwise";
  if (phrase.find("left") != std::string::npos) return "left";
  if (phrase.find("right") != std::string::npos) return "right";
  if (phrase.find("above") != std::string::npos || phrase.find("over") != std::string::npos ||
      phrase.find("behind") != std::string::npos)
    return "above";
  if (phrase.find("below") != std::string::npos || phrase.find("under") != std::string::npos ||
      phrase.find("beneath") != std::string::npos || phrase.find("in front") != std::string::npos)
    return "below";
  return "opposite";
}

std::string spot_put_in_text(const std::string& text, std::size_t at, const std::string& object,
                             const TextWorld& world) {
  // "the blue block on S", also with a few words between that are not a clause's joiner ("the
  // blue block goes on S", "move the blue block over to S") or an area ("on the table on S").
  static const NamedPattern put_there_of(
      "\\bthe (" + kObjectAlternatives +
      ")(?: (?!and\\b|then\\b|the\\b|it\\b|put\\b|place\\b)[a-z]+){0,3}(?: (?:on|in|at|to) the "
      "(?:{areas}))? (?:on|in|at|to) the (" +
      kSpotAlternatives + ")\\b");
  const Regex& put_there = put_there_of(world_names(world));
  // "the bowl" of a world with one bowl is that bowl.
  const bool the_bowl = object == only_bowl(world);
  std::string before = text.substr(0, at), spot;
  for (RegexIterator it(before.begin(), before.end(), put_there), e; it != e; ++it) {
    if ((*it)[1] == object || (the_bowl && (*it)[1] == "bowl")) spot = (*it)[2];
  }
  return spot;
}

std::string spot_of_object(const std::string& text, std::size_t at, const std::string& object,
                           const TextWorld& world) {
  if (std::string spot = spot_put_in_text(text, at, object, world); !spot.empty()) return spot;
  // Where it stands in the world; an object in a stack or a bowl is where the stack's base is.
  const TextObject* o = world.object(object);
  for (int depth = 0; o && o->location.kind == TextLocation::Kind::object && depth < 8; ++depth)
    o = world.object(o->location.name);
  if (o && o->location.kind == TextLocation::Kind::spot) return o->location.name;
  return "";
}

std::string only_bowl(const TextWorld& world) {
  std::string bowl;
  int count = 0;
  for (const auto& o : world.objects) {
    if (o.name.ends_with("bowl")) {
      bowl = o.name;
      ++count;
    }
  }
  return count == 1 ? bowl : "";
}

std::string occupant_of(const TextWorld& world, const std::string& area, const std::string& spot) {
  for (const auto& o : world.objects) {
    if (o.location.kind == TextLocation::Kind::spot && o.location.name == spot &&
        (area.empty() || o.location.area == area))
      return o.name;
  }
  return "";
}

std::string spot_in_world(const TextWorld& world, const std::string& object) {
  const TextObject* o = world.object(object);
  return o && o->location.kind == TextLocation::Kind::spot ? o->location.name : "";
}

std::string spot_phrase(const TextWorld& world, const std::string& object) {
  const TextObject* o = world.object(object);
  if (!o || o->location.kind != TextLocation::Kind::spot) return "";
  std::string phrase = "the " + o->location.name;
  // Its area only where another area has a spot of that name.
  const bool shared = std::any_of(world.areas.begin(), world.areas.end(), [&](const TextArea& a) {
    return a.name != o->location.area &&
           std::find(a.spots.begin(), a.spots.end(), o->location.name) != a.spots.end();
  });
  if (shared && !o->location.area.empty()) phrase += " of the " + o->location.area;
  return phrase;
}

bool names_spot(const std::string& text, const std::string& spot) {
  for (auto at = text.find(spot); at != std::string::npos; at = text.find(spot, at + 1)) {
    const bool starts = at == 0 || text[at - 1] == ' ';
    const std::size_t end = at + spot.size();
    if (starts && (end == text.size() || !std::isalpha(static_cast<unsigned char>(text[end]))))
      return true;
  }
  return false;
}

std::string chosen_spot(const std::vector<std::string>& candidates, const std::string& object,
                        const std::string& text, const TextWorld& world, const std::string& in) {
  const std::string area = in.empty() ? world.area_of(object) : in;
  const std::string here = area == world.area_of(object) ? spot_in_world(world, object) : "";
  for (const auto& c : candidates) {
    if (c == here) return c;
  }
  for (const auto& c : candidates) {
    if (occupant_of(world, area, c).empty() && !names_spot(text, c)) return c;
  }
  for (const auto& c : candidates) {
    if (!names_spot(text, c)) return c;
  }
  return candidates.empty() ? "" : candidates.front();
}

std::string latest_object(const std::string& text, const TextWorld& world) {
  static const Regex named("\\b(?:" + kObjectAlternatives + ")\\b");
  std::string object;
  for (RegexIterator it(text.begin(), text.end(), named), e; it != e; ++it) object = it->str();
  return object == "bowl" ? only_bowl(world) : object;
}

std::string referenced_spot(const std::string& text, std::size_t at, const std::string& ref,
                            const TextWorld& world) {
  if (grid_of(ref)) return ref;
  std::string object = ref;
  if (ref == "it" || ref == "that") {
    static const Regex last_spot("\\b(" + kSpotAlternatives + ")\\b");
    const std::string before = text.substr(0, at);
    std::string spot;
    for (RegexIterator it(before.begin(), before.end(), last_spot), e; it != e; ++it)
      spot = (*it)[1];
    if (!spot.empty()) return spot;
    object = latest_object(before, world);
  }
  if (object == "bowl") object = only_bowl(world);
  return object.empty() ? std::string() : spot_of_object(text, at, object, world);
}

std::vector<std::string> adjacent_spots(const std::string& head, const std::string& from) {
  std::vector<std::string> out;
  auto g = grid_of(from);
  if (!g) return out;
  for (int pass = 0; pass < 3 && out.empty(); ++pass) {
    for (int x = -1; x <= 1; ++x) {
      for (int y = -1; y <= 1; ++y) {
        const int dx = std::abs(x - g->x), dy = std::abs(y - g->y);
        const bool near = pass == 0   ? dx + dy == 1
                          : pass == 1 ? dx == 1 && dy == 1
                                      : (dx == 2 && dy == 0) || (dx == 0 && dy == 2);
        if (near && is_kind(head, {x, y})) out.push_back(spot_at(x, y));
      }
    }
  }
  return out;
}

namespace {

/// The column (x) of a word along a row, the row (y) of a word along a column.
int column_of(const std::string& word) { return word == "left" ? -1 : word == "right" ? 1 : 0; }
int row_of(const std::string& word) { return word == "top" ? 1 : word == "bottom" ? -1 : 0; }

/// The spots of a head's kind nearest to (or farthest from) a spot of the grid, the spot itself
/// left out: every spot at the least (greatest) distance, in grid order.
std::vector<std::string> spots_by_distance(const std::string& head, const std::string& from,
                                           bool nearest) {
  std::vector<std::string> out;
  const auto g = grid_of(from);
  if (!g) return out;
  int best = nearest ? 99 : -1;
  for (int y = 1; y >= -1; --y) {
    for (int x = -1; x <= 1; ++x) {
      if ((x == g->x && y == g->y) || !is_kind(head, {x, y})) continue;
      const int d = (x - g->x) * (x - g->x) + (y - g->y) * (y - g->y);
      if (nearest ? d < best : d > best) {
        best = d;
        out.clear();
      }
      if (d == best) out.push_back(spot_at(x, y));
    }
  }
  return out;
}

}  // namespace

std::string resolve_grid_descriptions(std::string s, const TextWorld& world) {
  std::smatch m;
  static const std::string position =
      R"((?: side| hand side| end| corner| spot| square| cell| position| one| place| point)?)";
  // An area between a place's head and its relation goes after the relation: "the corner of the
  // living room table farthest from X" is "the corner farthest from X of the living room table".
  static const NamedPattern area_first_of(
      R"(\bthe (corner|side|spot|place|position|square) (?:of|on) the ({areas}) ((?:that is |which is )?(?:closest|nearest|farthest|furthest|most distant|opposite|across|facing|diagonally|directly|next|adjacent|left of|right of|above|below|behind|between)\b[^,;.]*?)(?=$|[,;.]| and ))");
  if (contains_any(s, {"corner of the", "side of the", "spot of the", "place of the",
                       "position of the", "square of the", "corner on the", "side on the",
                       "spot on the", "place on the", "position on the", "square on the"})) {
    const Regex& area_first = area_first_of(world_names(world));
    for (int guard = 0; guard < 4 && std::regex_search(s, m, area_first); ++guard) {
      // A bare last word ("table") is dropped, as the relation's own head reads it ("the side of
      // the table opposite X"); an area named in full stays with the place (a name of one word
      // where another area has the grid too).
      const bool named =
          m[2].str().find(' ') != std::string::npos ||
          (world.area(m[2]) && world_names(world).last.find('|') != std::string::npos);
      s = m.prefix().str() + "the " + m[1].str() + " " + m[3].str() +
          (named ? " of the " + m[2].str() : "") + m.suffix().str();
    }
  }
  // Rows and columns of the grid: "the middle of the top row", "the top row, in the middle", "the
  // bottom of the left column", "the left column, at the bottom".
  static const Regex along_row(R"(\bthe (left|right|middle)(?:most)?)" + position +
                               R"( (?:of|in|on) the (top|bottom|middle) row\b)");
  static const Regex row_then(
      R"(\bthe (top|bottom|middle) row,? (?:in|on|at|to|towards|toward) the (left|right|middle)(?:most)?)" +
      position + R"(\b)");
  static const Regex along_column(
      R"(\bthe (top|bottom|middle)(?:most)?)" + position +
      R"( (?:of|in|on) the (left|right|middle)(?: side| hand side)? column\b)");
  static const Regex column_then(
      R"(\bthe (left|right|middle)(?: side| hand side)? column,? (?:in|on|at|to|towards|toward) the (top|bottom|middle)(?:most)?)" +
      position + R"(\b)");
  for (int guard = 0; guard < 8; ++guard) {
    int x = 0, y = 0;
    if (search(s, m, along_row, {" row"})) {
      x = column_of(m[1]);
      y = row_of(m[2]);
    } else if (search(s, m, row_then, {" row"})) {
      x = column_of(m[2]);
      y = row_of(m[1]);
    } else if (search(s, m, along_column, {" column"})) {
      x = column_of(m[2]);
      y = row_of(m[1]);
    } else if (search(s, m, column_then, {" column"})) {
      x = column_of(m[1]);
      y = row_of(m[2]);
    } else {
      break;
    }
    s = m.prefix().str() + "the " + spot_at(x, y) + m.suffix().str();
  }
  // The spot an object is on: "the corner the yellow block is on", "the side that the blue block
  // stands on", "the spot the red block started out on" (where it is in the world, in its area).
  static const Regex spot_object_is_on(
      "\\bthe (corner|side|spot|place|position|square) (?:that |which )?the (" +
      kObjectAlternatives +
      R"() (?:is|was|stands|stood|sits|sat|lies|lay|rests|(?:is|was) (?:sitting|standing|lying|resting)|started(?: out| off)?|began|used to be|first stood)(?: currently| now| originally| at first| at the start)? (?:on|in|at)(?: now| currently| at the moment| right now)?\b)");
  while (search(s, m, spot_object_is_on,
                {" is ", " was ", " stands ", " stood ", " sits ", " sat ", " lies ", " lay ",
                 " rests ", " started ", " began ", " used to be ", " first stood "})) {
    const std::string object = m[2] == "bowl" ? only_bowl(world) : m[2].str();
    const auto grid = grid_of(spot_in_world(world, object));
    if (!grid) break;
    // "the corner that X is on" with X on a side names no spot: not understood.
    if (!is_kind(m[1], *grid)) {
      s = m.prefix().str() + ungrounded(m.str()) + m.suffix().str();
      break;
    }
    s = m.prefix().str() + spot_phrase(world, object) + m.suffix().str();
  }
  // A free place said on its own ("put the red block on the empty side", "an unoccupied
  // corner"): a spot of that kind where nothing stands now, the object's own spot included
  // (it is not empty), and that the text names nowhere else; not understood when there is none.
  static const Rewrite free_said_after{
      Regex(
          R"(\bthe (corner|side|spot|place|position|square) (?:that is|which is|that is still|which is still|where) (?:empty|free|unoccupied|vacant|not occupied|not taken|not in use|nothing is|nothing stands|nothing sits|no block is|no block stands)\b)"),
      "the empty $1",
      {"empty", "free", "unoccupied", "vacant", "not ", "nothing", "no block"}};
  s = rewritten(s, free_said_after);
  static const Regex free_alone(
      R"(\b(?:an?|the|any|one) (?:empty|free|unoccupied|vacant|open|available|unused) (corner|side|spot|place|position|square)\b(?! (?:of|on|at|in|along|by|next|adjacent|beside|near|nearest|closest|neighbouring|neighboring|bordering|touching|alongside|to|that|which|opposite|diagonal|diagonally|left|right|above|below|across|between|farthest|furthest|clockwise|counterclockwise)\b))");
  for (int guard = 0; guard < 4 && search(s, m, free_alone,
                                          {"empty", "free", "unoccupied", "vacant", "open",
                                           "available", "unused"});
       ++guard) {
    const std::string before = m.prefix().str();
    const std::string object = latest_object(before, world);
    // An object off the table's grid (on a shelf) has no area of the grid: any area's occupant
    // counts.
    const std::string area = grid_of(spot_in_world(world, object)) ? world.area_of(object) : "";
    std::vector<std::string> candidates;
    for (const auto& spot :
         {"top left corner", "top side", "top right corner", "left side", "middle", "right side",
          "bottom left corner", "bottom side", "bottom right corner"}) {
      if (is_kind(m[1], *grid_of(spot)) && occupant_of(world, area, spot).empty() &&
          !names_spot(s, spot))
        candidates.push_back(spot);
    }
    s = before + (candidates.empty() ? ungrounded(m.str()) : "the " + candidates.front()) +
        m.suffix().str();
  }
  // Free places are the model's choice, which prefers a free spot: "an empty corner next to X",
  // "the free corner on the top side", "the bottom corner that is not occupied".
  static const Rewrite free_place{
      Regex(
          R"((^|[^\x01a-z])(?:an?|the|any|one) (?:empty|free|unoccupied|vacant|open|available|clear|unused) (corner|side|spot|place|position|square)\b)"),
      "$1a $2",
      {"empty", "free", "unoccupied", "vacant", "open", "available", "clear", "unused"}};
  s = rewritten(s, free_place);
  static const Rewrite that_is_free{
      Regex(
          R"(\b(?:that|which) (?:is|is still|are) (?:empty|free|unoccupied|vacant|open|available|clear|not occupied|not taken|not in use)\b)"),
      "",
      {"empty", "free", "unoccupied", "vacant", "open", "available", "clear", "not "}};
  s = rewritten(s, that_is_free);
  // Diagonal neighbours: "the corner to the upper right of the middle", "the spot to the lower
  // left of the green block", "put the red block to the bottom right of the middle".
  static const Regex diagonal(
      R"(\b(?:the (corner|spot|place|position|square) (?:that is |which is |lying )?)?(?:diagonally |directly |just |immediately )?(?:to|on|at) the (top|bottom) (left|right)(?: corner)? of (?:the )?()" +
      kSpotAlternatives + "|" + kObjectAlternatives + "|it)\\b");
  for (int guard = 0;
       guard < 4 && search(s, m, diagonal,
                           {"top left of", "top right of", "bottom left of", "bottom right of",
                            "left corner of the", "right corner of the"});
       ++guard) {
    if (!m[1].matched && m[4] == "it") break;  // "the top left corner of it": of an area
    const std::string from =
        referenced_spot(s, static_cast<std::size_t>(m.position(0)), m[4], world);
    const auto g = grid_of(from);
    if (!g) break;
    const int x = g->x + column_of(m[3]), y = g->y + row_of(m[2]);
    if (x < -1 || x > 1 || y < -1 || y > 1 || (m[1].matched && !is_kind(m[1], {x, y}))) break;
    s = m.prefix().str() + (m[1].matched ? "the " : "on the ") + spot_at(x, y) + m.suffix().str();
  }
  // The row or column of an object with a place along it: "in the same row as the green block,
  // on the left", "the same column as the red block, at the bottom". Without the place (or "in
  // line with X") the spot is not grounded: left as it is, a residue.
  static const Regex same_line(
      "\\b(?:in|along|on|at) the same (row|column) as the (" + kObjectAlternatives +
      R"(),? (?:in|on|at|to|towards|toward) the (left|right|top|bottom|middle)(?: side| end)?\b)");
  for (int guard = 0; guard < 4 && search(s, m, same_line, {"same row", "same column"}); ++guard) {
    const auto g =
        grid_of(referenced_spot(s, static_cast<std::size_t>(m.position(0)), m[2], world));
    const std::string along = m[3];
    const bool row = m[1] == "row";
    const bool fits =
        row ? along != "top" && along != "bottom" : along != "left" && along != "right";
    if (!g || !fits) break;
    const int x = row ? column_of(along) : g->x, y = row ? g->y : row_of(along);
    s = m.prefix().str() + "on the " + spot_at(x, y) + m.suffix().str();
  }
  // The corner of two sides: "the corner where the top and left sides meet", "the corner between
  // the bottom side and the right side", "the corner shared by ...".
  static const Regex corner_of_sides(
      R"(\bthe corner (?:that is |which is )?(?:where|at which|between|shared by|of|joining|connecting|common to|formed by|that joins|that connects|which joins|which connects|at the meeting of|at the junction of|touching|that touches) (?:both )?the (top|bottom|left|right)(?: side| edge)?,? (?:meets|and|and where) (?:the )?(top|bottom|left|right) (?:sides?|edges?)(?: meet| come together| join| touch)?\b)");
  while (
      search(s, m, corner_of_sides,
             {"corner where", "corner at which", "corner between", "corner shared", "corner of the",
              "corner joining", "corner connecting", "corner common", "corner formed",
              "corner that", "corner which", "corner at the", "corner touching"})) {
    const std::string a = m[1], b = m[2];
    const bool a_row = a == "top" || a == "bottom", b_row = b == "top" || b == "bottom";
    if (a_row == b_row) break;  // two parallel sides meet at no corner: not understood
    const std::string row = a_row ? a : b, column = a_row ? b : a;
    s = m.prefix().str() + "the " + row + " " + column + " corner" + m.suffix().str();
  }
  // The middle of a side is that side's spot: "the middle of the bottom side".
  static const Rewrite middle_of_side{
      Regex(
          R"(\bthe (?:middle|midpoint|mid point|halfway point|centre|center)(?: point)? of the ((?:top|bottom|left|right) side)\b)"),
      "the $1",
      {" of the "}};
  s = rewritten(s, middle_of_side);
  // A spot of a kind between two places: "the side between the top left and top right corners".
  static const std::string place = "(" + kSpotAlternatives + "|" + kObjectAlternatives + ")";
  static const Regex kind_between(
      R"(\bthe (corner|side|spot|place|position|square|point) (?:that is |which is |lying |that lies )?(?:right |directly |exactly |halfway |midway )?between (?:the )?)" +
      place + " and (?:the )?" + place + R"(\b)");
  for (int guard = 0; guard < 4 && search(s, m, kind_between, {"between"}); ++guard) {
    const std::size_t at = static_cast<std::size_t>(m.position(0));
    const auto a = grid_of(referenced_spot(s, at, m[2], world));
    const auto b = grid_of(referenced_spot(s, at, m[3], world));
    if (!a || !b || (a->x + b->x) % 2 != 0 || (a->y + b->y) % 2 != 0) break;
    const GridSpot half{(a->x + b->x) / 2, (a->y + b->y) / 2};
    if ((half.x == a->x && half.y == a->y) || (half.x == b->x && half.y == b->y) ||
        !is_kind(m[1], half))
      break;
    s = m.prefix().str() + "the " + spot_at(half.x, half.y) + m.suffix().str();
  }
  // The spot of a kind nearest to (farthest from) a place: "the corner closest to the blue
  // block", "the side furthest away from the top left corner". Ties are the model's choice.
  static const Regex by_distance(
      R"(\bthe (corner|side|spot|place|position|square) (?:that is |which is |that lies |lying )?(?:the )?(closest|nearest|furthest|farthest|most distant)(?: away)?(?: to| from)? (?:the )?(?:one where the |spot where the |place where the )?)" +
      std::string("(") + kSpotAlternatives + "|" + kObjectAlternatives + "|it|that)" +
      R"((?: is| stands| sits)?\b)");
  for (int guard = 0;
       guard < 4 &&
       search(s, m, by_distance, {"closest", "nearest", "furthest", "farthest", "most distant"});
       ++guard) {
    const std::string before = m.prefix().str();
    const std::string from = referenced_spot(s, before.size(), m[3], world);
    const bool nearest = m[2] == "closest" || m[2] == "nearest";
    const auto candidates = spots_by_distance(m[1], from, nearest);
    if (candidates.empty()) break;  // left as it is: the residue check reports it
    s = before + "the " + chosen_spot(candidates, latest_object(before, world), s, world) +
        m.suffix().str();
  }
  // A corner of a side, its end left to the model (after the places the text fixes, so that
  // the choice avoids them): "a corner on the top side", "the bottom
  // corner", "the corner at the other end of the bottom side (from the yellow block)".
  static const Regex corner_of_side(
      R"(\b(?:the|a|an|any|either|one) (?:(top|bottom|left|right) corner|corner (?:on|of|along|at|by) the (top|bottom|left|right) side)\b(?! of\b| (?:that|which) is not\b))");
  static const Regex other_end(
      R"(\b(?:the )?(?:corner )?(?:at |on )?the (?:other|opposite|far|far away) end of the (top|bottom|left|right) side(?: from (?:the )?()" +
      kSpotAlternatives + "|" + kObjectAlternatives + "|it))?\\b");
  for (int guard = 0; guard < 4; ++guard) {
    std::string side;
    std::vector<std::string> candidates;
    if (search(s, m, other_end, {" end of the "})) {
      side = m[1];
      std::string from;
      if (m[2].matched) {
        from = referenced_spot(s, static_cast<std::size_t>(m.position(0)), m[2], world);
      } else {  // from the latest corner of that side named before
        static const Regex corner_named(R"(\b((?:top|bottom) (?:left|right) corner)\b)");
        const std::string before = m.prefix().str();
        for (RegexIterator it(before.begin(), before.end(), corner_named), e; it != e; ++it)
          if ((*it)[1].str().find(side) != std::string::npos) from = (*it)[1];
      }
      for (const auto& c : kRing) {
        if (c.find(side) != std::string::npos && c != from) candidates.push_back(c);
      }
      if (from.find(side) == std::string::npos || !is_kind("corner", *grid_of(from))) break;
    } else if (search(s, m, corner_of_side,
                      {" top corner", " bottom corner", "the left corner", "the right corner",
                       "a left corner", "a right corner", "any left corner", "any right corner",
                       "either left corner", "either right corner", "one left corner",
                       "one right corner", "corner on the", "corner of the", "corner along the",
                       "corner at the", "corner by the"})) {
      side = m[1].matched ? m[1].str() : m[2].str();
      for (const auto& c : kRing) {
        if (c.find(side) != std::string::npos) candidates.push_back(c);
      }
    } else {
      break;
    }
    const std::string before = m.prefix().str();
    s = before + "the " + chosen_spot(candidates, latest_object(before, world), s, world) +
        m.suffix().str();
  }
  return s;
}

}  // namespace lipbench::llm::reference::reading
