#include "llm_backends/reference/error_channels.h"
#include "util/regex.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <optional>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "llm_backends/reference/formats.h"

namespace lipbench::llm {

std::string_view to_string(ModelAct act) {
  switch (act) {
    case ModelAct::instruction_reading:
      return "instruction reading";
    case ModelAct::world_memory:
      return "world memory";
    case ModelAct::free_text_names:
      return "free-text names";
    case ModelAct::free_text_plan:
      return "free-text plan";
    case ModelAct::transfer_planning:
      return "transfer planning";
    case ModelAct::free_text_allocation:
      return "free-text allocation";
    case ModelAct::dependency_graph:
      return "dependency graph";
    case ModelAct::dialogue_turn:
      return "dialogue turn";
    case ModelAct::feedback_reading:
      return "feedback reading";
    case ModelAct::scoring:
      return "scoring";
    case ModelAct::long_context:
      return "long context";
  }
  return "unknown";
}

const std::vector<ErrorChannelInfo>& error_channels() {
  static const std::vector<ErrorChannelInfo> channels{
      {"misread", ModelAct::instruction_reading, 1.0,
       "probability per description the instruction holds",
       "a description the reader must resolve (a colour named by a thing or a class, a corner "
       "named by order or relation) is resolved wrongly, so the plan serves a wrong goal",
       "LiP-LLM paper, Table I group 3 (ambiguity) and Table II: every method falls to "
       "0.18-0.44 on it",
       &ReferenceNoise::misread},
      {"containment_misread", ModelAct::instruction_reading, 1.0,
       "probability per containment relation the goal holds",
       "a relation between two objects ('put the red block in the blue bowl') is grounded "
       "wrongly: the object is read into another container, or beside the container",
       "LiP-LLM paper, Table I group 4 (add bowl) and Table II: every method falls to "
       "0.09-0.50 once bowls of the blocks' colours are added; the paper names no cause, so the "
       "mechanism is a hypothesis (docs/reference-model.md)",
       &ReferenceNoise::containment_misread},
      {"location_noise", ModelAct::world_memory, 1.0,
       "probability per place bound (an object's place per observation; a goal's spot name per "
       "other area that shares it)",
       "a place is bound to the wrong one of its candidates: an object's location is "
       "misremembered (believed on another free spot of its area), and a spot name that several "
       "areas share is grounded in the wrong area (the right spot of the other room's table)",
       "LiP-LLM paper, section V-A: accurate location tracking was essential in Experiment 2 "
       "(levels 2 and 3 of Table IV); section V-B 2: the increase in environmental information "
       "in Environment C, whose two areas share their spot names (Table IV, level 1)",
       &ReferenceNoise::location_noise},
      {"name_noise", ModelAct::free_text_names, 1.0, "probability per name written",
       "a hallucinated object name in free text (a 'purple block' that does not exist, a 'red "
       "cube')",
       "LiP-LLM paper, section V-A: the comparative methods failed because of command "
       "hallucinations; SMART-LLM's users report generated plans that do not run",
       &ReferenceNoise::name_noise},
      {"name_copy", ModelAct::free_text_names, 1.0, "probability per name written",
       "a name copied from the instruction's wording ('green cube', 'lower right edge', "
       "'centre') instead of the skill's argument",
       "LiP-LLM paper, Table I group 2 (name change) and Table II: SMART-LLM 0.11 in A; the "
       "abstract's largest difference, 0.82, is in that group",
       &ReferenceNoise::name_copy},
      {"step_slip", ModelAct::free_text_plan, 1.0,
       "probability per step of an 8-step list, growing linearly with the list's length",
       "a step of a written plan is left out or exchanged with the next one; long plans slip "
       "more",
       "LiP-LLM paper, sections IV-C and V-A: lower success of every method on the long tasks of "
       "Experiment 2 and failures from ignoring order constraints",
       &ReferenceNoise::step_slip},
      {"transfer_slip", ModelAct::transfer_planning, 1.0,
       "probability per transfer between areas the answer plans",
       "a transfer of an object between areas is planned wrongly: the hand-over onto the "
       "carrier's spot is forgotten or put after the transport, the transport or the unloading "
       "step is left out, or (in a dependency graph) the transfer's steps are left unordered",
       "LiP-LLM paper, section V-B 2: moving objects between rooms complicates dependency graph "
       "generation; Table IV: every method falls from level 1 to levels 2 and 3, which differ "
       "only in transports; Table II: the methods are lower in Environment B (shelf and mobile "
       "robot) than in A",
       &ReferenceNoise::transfer_slip},
      {"constraint_noise", ModelAct::free_text_allocation, 1.0,
       "probability per allocation (per environment and instruction, or per dialogue turn)",
       "the robots' constraints (the colours each gripper may grasp) are ignored when skills "
       "are allocated in free text",
       "LiP-LLM paper, section IV-C: the comparative method often ignores robot constraints, "
       "whereas LiP-LLM makes no such errors (Table IV)",
       &ReferenceNoise::constraint_noise},
      {"misallocation", ModelAct::free_text_allocation, 1.0,
       "probability per skill allocated and per other robot of the scene (a skill is "
       "misallocated with probability 1 - (1 - rate)^(robots - 1))",
       "a skill allocated in free text is given to the wrong robot of the scene (exchanged with "
       "that robot's skill), whether or not that robot can reach the object or may grasp it; "
       "the more robots the scene has, the more candidates there are to confuse",
       "LiP-LLM paper, section V-A 1: the comparative methods' success drops with more robots, "
       "and they struggled with task allocation owing to tracking limitations, where LiP-LLM's "
       "linear programming makes fewer allocation errors (Experiment 2: five robots in two "
       "rooms)",
       &ReferenceNoise::misallocation},
      {"edge_drop", ModelAct::dependency_graph, 1.0, "probability per edge",
       "a dependency edge is left out, so skills that must wait run at once (simultaneous "
       "stacking, collisions)",
       "LiP-LLM paper, section V-B: challenges in dependency graph generation; section V-A: "
       "failures from ignoring order constraints",
       &ReferenceNoise::edge_drop},
      {"edge_spurious", ModelAct::dependency_graph, 1.0, "expected wrong edges per skill",
       "a wrong dependency edge is added (needless waiting, or a cycle that is regenerated)",
       "LiP-LLM paper, section V-B: challenges in dependency graph generation",
       &ReferenceNoise::edge_spurious, ContextScaling::count},
      {"dialogue_contradiction", ModelAct::dialogue_turn, 1.0,
       "probability per turn that follows a proposal",
       "a turn contradicts the agreement so far (two robots' skills exchanged), so the round "
       "executed is not the one the others reasoned about",
       "RoCo (Zhao et al.): plans are re-planned after environment feedback, up to 5 times per "
       "step; LiP-LLM paper, Table II: RoCo's process time is the longest in Environment B",
       &ReferenceNoise::dialogue_contradiction},
      {"dialogue_detour", ModelAct::dialogue_turn, 1.0, "probability per dialogue turn",
       "the round a turn proposes makes no progress for one of its objects: a robot puts the "
       "object on an intermediate free spot of its area instead of its target, a step that runs "
       "(the environment accepts it) and must be undone by a later one, so a successful plan "
       "takes more steps than the fewest",
       "RoCo (Zhao et al.), RoCoBench's sorting task: cubes are passed over intermediate panels "
       "and episodes run well past the fewest steps; Zhang et al., ReAd (2024): RoCo's "
       "dialogue does not discern whether an action contributes to the task, and needs more "
       "environment steps; LiP-LLM paper, Tables II-V: RoCo's SPL is below its success rate "
       "(0.61-0.85 of it in Experiment 1, 0.50-0.73 in Experiment 2)",
       &ReferenceNoise::dialogue_detour},
      {"feedback_unread", ModelAct::feedback_reading, 1.0,
       "probability per line of the prompt's environment feedback (one refusal)",
       "a model that re-plans after the environment refused its plan does not take a refusal in: "
       "it answers as if that feedback line (an object or target out of reach, the wrong kind of "
       "robot, a colour it may not grasp, a transfer that went wrong, where an object stands, a "
       "collision, a name that does not exist) were not in the prompt, so it may propose the "
       "refused assignment again",
       "RoCo (Zhao et al.): the environment's feedback on a refused plan is appended to the "
       "prompt and the agents re-plan, up to 5 times per step (prompting/feedback.py, "
       "dialog_prompter.py), so re-planning is an act of the model that can fail; Xie et al. "
       "(2024, TravelPlanner): LLM agents often fail to attend to crucial parts of a long context; "
       "LiP-LLM paper, Table II: RoCo falls from 0.50 "
       "in Environment A to 0.29 in B, where more of its errors are refused transfers",
       &ReferenceNoise::feedback_unread},
      {"score_temperature", ModelAct::scoring, 10.0, "temperature in log-probability units (nats)",
       "the log-probabilities of candidates are noisy, so a skill other than the model's "
       "choice can win the arg-max",
       "LiP-LLM paper, section III-A: skills are selected by their likelihood under "
       "text-davinci-003, whose log-probabilities are not those of a planner",
       &ReferenceNoise::score_temperature, ContextScaling::none},
      {"context_load", ModelAct::long_context, 4.0,
       "exponent of the world description's size (spots, robots and objects, relative to "
       "Environment A's 16 with four blocks)",
       "every act errs more often the more the prompt's world description lists: each chance "
       "to err of the other channels (a description, a place, a name, a step, a transfer, an "
       "allocation, an edge, a turn, a feedback line) errs as (size / 16)^rate chances of the "
       "reference world would, an expected count (wrong edges per skill) grows by that factor, "
       "and the scoring temperature is kept (its chances, the candidates, already grow with "
       "the world), so one profile errs more in a larger world",
       "LiP-LLM paper, section V-B 2: the increase in environmental information input to the "
       "LLM as the rooms increase complicates planning, and Environment C's success rates are "
       "below A's and B's (Tables II and IV); Liu et al. (2024, Lost in the Middle): models use "
       "the information of long contexts less reliably",
       &ReferenceNoise::context_load, ContextScaling::none},
  };
  return channels;
}

const ErrorChannelInfo* find_error_channel(std::string_view name) {
  for (const auto& c : error_channels()) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

bool has_errors(const ReferenceNoise& noise) {
  return std::any_of(error_channels().begin(), error_channels().end(),
                     [&](const ErrorChannelInfo& c) { return noise.*c.field > 0; });
}

void set_channel_rate(ReferenceNoise& noise, std::string_view name, double rate) {
  const ErrorChannelInfo* channel = find_error_channel(name);
  if (!channel) {
    std::string known;
    for (const auto& c : error_channels()) known.append(known.empty() ? "" : ", ").append(c.name);
    throw std::invalid_argument("unknown error channel '" + std::string(name) +
                                "' (known: " + known + ")");
  }
  if (!(rate >= 0.0 && rate <= channel->maximum)) {
    std::ostringstream message;  // shortest form of the numbers: "[0, 1], not 2"
    message << "error channel " << name << " must be in [0, " << channel->maximum << "], not "
            << rate;
    throw std::invalid_argument(message.str());
  }
  noise.*channel->field = rate;
}

ReferenceNoise noise_for_world_size(const ReferenceNoise& noise, std::size_t entities) {
  if (noise.context_load <= 0) return noise;
  const double factor =
      std::pow(static_cast<double>(entities) / kContextReferenceEntities, noise.context_load);
  ReferenceNoise scaled = noise;
  for (const auto& c : error_channels()) {
    const double rate = noise.*c.field;
    switch (c.context_scaling) {
      case ContextScaling::chances:
        scaled.*c.field = std::min(1.0 - std::pow(1.0 - std::min(rate, 1.0), factor), c.maximum);
        break;
      case ContextScaling::count:
        scaled.*c.field = std::min(rate * factor, c.maximum);
        break;
      case ContextScaling::none:
        break;
    }
  }
  return scaled;
}

namespace reference {

std::string unread_feedback(std::string_view text, double rate, std::mt19937_64& rng) {
  static constexpr std::string_view header = "[Environment Feedback]";
  std::string read(text);
  if (rate <= 0) return read;
  std::size_t begin = std::string_view::npos;
  for (std::size_t from = 0; from < text.size();) {
    const auto end = std::min(text.find('\n', from), text.size());
    if (text.substr(from, end - from) == header) {
      begin = from;
      break;
    }
    from = end + 1;
  }
  if (begin == std::string_view::npos) return read;
  read = std::string(text.substr(0, begin));
  std::uniform_real_distribution<double> coin(0, 1);
  bool in_section = false;
  for (std::size_t from = begin; from < text.size();) {
    const auto end = std::min(text.find('\n', from), text.size());
    const std::string_view line = text.substr(from, end - from);
    const bool header_line = line.size() > 2 && line.front() == '[' && line.back() == ']';
    if (header_line) in_section = line == header;
    if (header_line || !in_section || coin(rng) >= rate) {
      read.append(line);
      if (end < text.size()) read.push_back('\n');
    }
    from = end + 1;
  }
  return read;
}

std::mt19937_64 seeded_rng(std::string_view text, std::uint64_t seed, std::uint64_t salt) {
  return std::mt19937_64(hash_text(text, seed ^ salt));
}

void misremember_locations(TextWorld& world, double rate, std::mt19937_64& rng) {
  if (rate <= 0) return;
  std::uniform_real_distribution<double> coin(0, 1);
  for (auto& object : world.objects) {
    if (coin(rng) >= rate) continue;
    if (object.location.kind != TextLocation::Kind::spot) continue;
    const TextArea* area = world.area(object.location.area);
    if (!area) continue;
    std::vector<std::string> free;
    for (const auto& s : area->spots) {
      if (!world.at_spot(area->name, s)) free.push_back(s);
    }
    if (free.empty()) continue;
    object.location.name =
        free[std::uniform_int_distribution<std::size_t>(0, free.size() - 1)(rng)];
  }
}

int description_count(std::string_view instruction) {
  // Colours by a thing ("the colour of", "-coloured") or a class (warm, cool); places by order
  // (clockwise), opposition, adjacency, or where something is.
  static const Regex cue(
      R"(\b(colou?r of|colou?red|warm|cool|clockwise|counterclockwise|anticlockwise|opposite|diagonally|beside|next to|adjacent|where .{1,40} (is|are) now|same colou?r)\b)",
      Regex::icase);
  const std::string text(instruction);
  return static_cast<int>(
      std::distance(RegexIterator(text.begin(), text.end(), cue), RegexIterator()));
}

GoalSpec misread_goal(GoalSpec goal, const TextWorld& world, int descriptions, double rate,
                      std::mt19937_64& rng) {
  if (rate <= 0 || descriptions <= 0 || goal.placements.empty()) return goal;
  std::uniform_real_distribution<double> coin(0, 1);
  if (coin(rng) >= 1.0 - std::pow(1.0 - rate, descriptions)) return goal;
  auto pick = [&](std::size_t n) {
    return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng);
  };
  auto& placements = goal.placements;
  const std::size_t i = pick(placements.size());
  std::vector<std::size_t> others;
  for (std::size_t j = 0; j < placements.size(); ++j) {
    if (j != i && placements[j].target != placements[i].target &&
        placements[j].target.name != placements[i].object &&
        placements[i].target.name != placements[j].object)
      others.push_back(j);
  }
  if (!others.empty()) {
    std::swap(placements[i].target, placements[others[pick(others.size())]].target);
    return goal;
  }
  Target& target = placements[i].target;
  if (target.kind != Target::Kind::spot) return goal;
  const TextObject* object = world.object(placements[i].object);
  const TextArea* area = world.area(!target.area.empty() ? target.area
                                    : object             ? object->location.area
                                                         : std::string());
  if (!area) return goal;
  std::vector<std::string> spots;
  for (const auto& s : area->spots) {
    if (s != target.name) spots.push_back(s);
  }
  if (!spots.empty()) target.name = spots[pick(spots.size())];
  return goal;
}

int containment_count(const GoalSpec& goal) {
  return static_cast<int>(
      std::count_if(goal.placements.begin(), goal.placements.end(), [](const Placement& p) {
        return p.target.kind == Target::Kind::object && p.target.name.ends_with(" bowl");
      }));
}

GoalSpec misread_containment(GoalSpec goal, const TextWorld& world, double rate,
                             std::mt19937_64& rng) {
  const int relations = containment_count(goal);
  if (rate <= 0 || relations == 0) return goal;
  std::uniform_real_distribution<double> coin(0, 1);
  if (coin(rng) >= 1.0 - std::pow(1.0 - rate, relations)) return goal;
  auto pick = [&](std::size_t n) {
    return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng);
  };
  std::vector<std::size_t> contained;
  for (std::size_t i = 0; i < goal.placements.size(); ++i) {
    const Target& t = goal.placements[i].target;
    if (t.kind == Target::Kind::object && t.name.ends_with(" bowl")) contained.push_back(i);
  }
  Placement& placement = goal.placements[contained[pick(contained.size())]];
  const std::string container = placement.target.name;
  std::vector<std::string> other_containers;
  for (const auto& o : world.objects) {
    if (o.name != container && o.name != placement.object && o.name.ends_with(" bowl"))
      other_containers.push_back(o.name);
  }
  if (!other_containers.empty()) {
    placement.target.name = other_containers[pick(other_containers.size())];
    return goal;
  }
  // One container: the object is read as going beside it, on a free spot of its area.
  const TextArea* area = world.area(world.area_of(container));
  if (!area) return goal;
  std::vector<std::string> spots;
  for (const auto& s : area->spots) {
    if (!world.at_spot(area->name, s)) spots.push_back(s);
  }
  if (spots.empty()) return goal;
  placement.target = Target{Target::Kind::spot, area->name, spots[pick(spots.size())]};
  return goal;
}

std::vector<SharedPlace> shared_places(const GoalSpec& goal, const TextWorld& world) {
  auto has_all = [](const TextArea& area, const std::vector<std::string>& names) {
    return std::all_of(names.begin(), names.end(), [&](const std::string& n) {
      return std::find(area.spots.begin(), area.spots.end(), n) != area.spots.end();
    });
  };
  // The areas besides `meant` that have a spot of every one of `names`; none when `meant` is no
  // area with those spots.
  auto others = [&](const std::string& meant, const std::vector<std::string>& names) {
    std::vector<std::string> areas;
    const TextArea* area = world.area(meant);
    if (!area || names.empty() || !has_all(*area, names)) return areas;
    for (const auto& a : world.areas) {
      if (a.name != meant && has_all(a, names)) areas.push_back(a.name);
    }
    return areas;
  };
  std::vector<SharedPlace> places;
  for (std::size_t i = 0; i < goal.placements.size(); ++i) {
    const Placement& p = goal.placements[i];
    if (p.target.kind != Target::Kind::spot) continue;
    // A spot named without its area is meant in the object's own area; when that area has no
    // such spot (an object on Environment B's shelf), the place is left out.
    const std::string meant = !p.target.area.empty() ? p.target.area : world.area_of(p.object);
    auto areas = others(meant, {p.target.name});
    if (!areas.empty()) places.push_back({i, std::nullopt, std::move(areas)});
  }
  for (std::size_t i = 0; i < goal.choices.size(); ++i) {
    auto areas = others(goal.choices[i].area, goal.choices[i].spots);
    if (!areas.empty()) places.push_back({std::nullopt, i, std::move(areas)});
  }
  return places;
}

GoalSpec misground_shared_places(GoalSpec goal, const TextWorld& world, double rate,
                                 std::mt19937_64& rng) {
  if (rate <= 0) return goal;
  std::uniform_real_distribution<double> coin(0, 1);
  for (const SharedPlace& place : shared_places(goal, world)) {
    const auto candidates = static_cast<double>(place.other_areas.size());
    if (coin(rng) >= 1.0 - std::pow(1.0 - rate, candidates)) continue;
    const std::string& area = place.other_areas[std::uniform_int_distribution<std::size_t>(
        0, place.other_areas.size() - 1)(rng)];
    if (place.placement) goal.placements[*place.placement].target.area = area;
    if (place.choice) goal.choices[*place.choice].area = area;
  }
  return goal;
}

namespace {

bool is_word_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

/// True when `text` holds `word` (lower case) at `at`, in any case.
bool has_word_at(std::string_view text, std::size_t at, std::string_view word) {
  if (at + word.size() > text.size()) return false;
  for (std::size_t i = 0; i < word.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(text[at + i])) != word[i]) return false;
  }
  return true;
}

/// True when `text` holds the whole word `word`, or its plural in "s" or "es", in any case.
bool has_whole_word(std::string_view text, std::string_view word) {
  auto ends_word = [&](std::size_t at) { return at == text.size() || !is_word_char(text[at]); };
  for (auto at = std::size_t{0}; at + word.size() <= text.size(); ++at) {
    if ((at > 0 && is_word_char(text[at - 1])) || !has_word_at(text, at, word)) continue;
    const std::size_t end = at + word.size();
    if (ends_word(end) || (has_word_at(text, end, "s") && ends_word(end + 1)) ||
        (has_word_at(text, end, "es") && ends_word(end + 2)))
      return true;
  }
  return false;
}

/// The instruction's own word for a canonical word of a name, when the instruction uses one.
std::string instruction_word(const std::string& canonical, const std::string& instruction) {
  static const std::vector<std::pair<std::string, std::vector<std::string>>> aliases{
      {"block", {"cube", "box", "brick", "cuboid", "piece"}},
      {"bowl", {"cup", "dish", "basin", "pot", "container"}},
      {"top", {"upper"}},
      {"bottom", {"lower"}},
      {"corner", {"edge"}},
      {"middle", {"centre", "center"}},
  };
  for (const auto& [word, alternatives] : aliases) {
    if (word != canonical) continue;
    for (const auto& alternative : alternatives) {
      if (has_whole_word(instruction, alternative)) return alternative;
    }
  }
  return "";
}

/// A name in free text: "COLOUR block|bowl", "top|bottom left|right corner" or "middle", with
/// its words.
struct FreeTextName {
  std::size_t position = 0, length = 0;
  std::vector<std::string> words;  ///< colour and kind, the three corner words, or "middle"
  bool object = false;             ///< a "COLOUR block|bowl"
};

/// The first name that starts a word at or after `from`, as whole words.
std::optional<FreeTextName> next_free_text_name(std::string_view text, std::size_t from) {
  auto ends_word = [&](std::size_t at) { return at == text.size() || !is_word_char(text[at]); };
  // The first of `words` at `at` followed by `after`, or empty.
  auto one_of = [&](std::size_t at, std::initializer_list<std::string_view> words,
                    std::string_view after) -> std::string_view {
    for (std::string_view w : words) {
      if (text.substr(at, w.size()) == w && text.substr(at + w.size(), after.size()) == after)
        return w;
    }
    return {};
  };
  for (std::size_t at = from; at < text.size(); ++at) {
    // Every name starts with one of these letters (red blue yellow green, top bottom, middle).
    const char first = text[at];
    if (first != 'r' && first != 'b' && first != 'y' && first != 'g' && first != 't' &&
        first != 'm')
      continue;
    if (at > 0 && is_word_char(text[at - 1])) continue;
    if (auto colour = one_of(at, {"red", "blue", "yellow", "green"}, " "); !colour.empty()) {
      const std::size_t k = at + colour.size() + 1;
      if (auto kind = one_of(k, {"block", "bowl"}, ""); !kind.empty() && ends_word(k + kind.size()))
        return FreeTextName{
            at, k + kind.size() - at, {std::string(colour), std::string(kind)}, true};
    }
    if (auto row = one_of(at, {"top", "bottom"}, " "); !row.empty()) {
      const std::size_t k = at + row.size() + 1;
      if (auto side = one_of(k, {"left", "right"}, " corner"); !side.empty()) {
        const std::size_t end = k + side.size() + 7;
        if (ends_word(end))
          return FreeTextName{at, end - at, {std::string(row), std::string(side), "corner"}, false};
      }
    }
    if (text.substr(at, 6) == "middle" && ends_word(at + 6))
      return FreeTextName{at, 6, {"middle"}, false};
  }
  return std::nullopt;
}

}  // namespace

std::string corrupt_free_text_names(const std::string& text, const std::string& instruction,
                                    double hallucinate, double copy, std::mt19937_64& rng,
                                    const std::set<std::string>& refused_words) {
  if (hallucinate <= 0 && copy <= 0) return text;
  static const std::vector<std::string> wrong{"purple", "orange", "white", "pink"};
  std::uniform_real_distribution<double> coin(0, 1);
  std::string out;
  std::size_t last = 0;
  std::map<std::string, std::string> own_words;  ///< instruction_word of each word met, by word
  for (auto name = next_free_text_name(text, 0); name;
       name = next_free_text_name(text, name->position + name->length)) {
    out.append(text, last, name->position - last);
    last = name->position + name->length;
    if (name->object && coin(rng) < hallucinate) {
      // A hallucinated colour, or the right colour with the wrong kind of object.
      if (coin(rng) < 0.5) {
        out.append(wrong[std::uniform_int_distribution<std::size_t>(0, wrong.size() - 1)(rng)])
            .append(" ")
            .append(name->words[1]);
      } else {
        out.append(name->words[0]).append(name->words[1] == "block" ? " cube" : " cup");
      }
      continue;
    }
    // The name's words in the instruction's wording, where it has its own words for them.
    std::vector<std::string> words = name->words;
    bool changed = false;
    for (auto& w : words) {
      auto known = own_words.find(w);
      if (known == own_words.end()) {
        std::string own = instruction_word(w, instruction);
        if (refused_words.count(own)) own.clear();
        known = own_words.emplace(w, std::move(own)).first;
      }
      if (const std::string& own = known->second; !own.empty()) {
        w = own;
        changed = true;
      }
    }
    if (changed && copy > 0 && coin(rng) < copy) {
      for (std::size_t i = 0; i < words.size(); ++i) out.append(i == 0 ? "" : " ").append(words[i]);
    } else {
      out.append(text, name->position, name->length);
    }
  }
  out.append(text, last, std::string::npos);
  return out;
}

std::vector<PlanSkill> slip_steps(std::vector<PlanSkill> steps, double rate, std::mt19937_64& rng) {
  if (rate <= 0 || steps.empty()) return steps;
  const double per_step = std::min(1.0, rate * static_cast<double>(steps.size()) / 8.0);
  std::uniform_real_distribution<double> coin(0, 1);
  std::vector<PlanSkill> out;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    if (coin(rng) >= per_step) {
      out.push_back(steps[i]);
    } else if (coin(rng) >= 0.5 && i + 1 < steps.size()) {
      std::swap(steps[i], steps[i + 1]);
      out.push_back(steps[i]);
    }
  }
  return out;
}

namespace {

/// True when `spot` is a handover spot of some area of the world.
bool is_handover_spot(const TextWorld& world, const std::string& spot) {
  return std::any_of(world.areas.begin(), world.areas.end(), [&](const TextArea& a) {
    return std::find(a.handovers.begin(), a.handovers.end(), spot) != a.handovers.end();
  });
}

}  // namespace

std::vector<Transfer> find_transfers(const TextWorld& world, const std::vector<PlanSkill>& skills) {
  std::vector<Transfer> transfers;
  for (std::size_t t = 0; t < skills.size(); ++t) {
    if (!skills[t].transport) continue;
    Transfer transfer{t, std::nullopt, std::nullopt};
    for (std::size_t i = t; i-- > 0;) {
      if (skills[i].object != skills[t].object) continue;
      if (!skills[i].transport && is_handover_spot(world, skills[i].target)) transfer.loading = i;
      break;
    }
    for (std::size_t i = t + 1; i < skills.size(); ++i) {
      if (skills[i].object != skills[t].object) continue;
      if (!skills[i].transport) transfer.unloading = i;
      break;
    }
    transfers.push_back(transfer);
  }
  return transfers;
}

std::vector<PlanSkill> slip_transfers(std::vector<PlanSkill> skills, const TextWorld& world,
                                      double rate, std::uint64_t seed,
                                      const std::set<std::string>& planned_right) {
  if (rate <= 0) return skills;
  const std::vector<Transfer> transfers = find_transfers(world, skills);
  if (transfers.empty()) return skills;
  std::uniform_real_distribution<double> coin(0, 1);
  // Each step keeps its place in the list unless a slip moves it before another or leaves it out.
  std::vector<double> place(skills.size());
  for (std::size_t i = 0; i < skills.size(); ++i) place[i] = static_cast<double>(i);
  std::vector<bool> left_out(skills.size(), false);
  for (const auto& transfer : transfers) {
    if (planned_right.count(skills[transfer.transport].object)) continue;
    std::mt19937_64 rng = transfer_rng(skills[transfer.transport], seed);
    if (coin(rng) >= rate) continue;
    if (transfer.loading && coin(rng) < 0.5) {
      place[transfer.transport] = place[*transfer.loading] - 0.5;
      continue;
    }
    std::vector<std::size_t> steps{transfer.transport};
    if (transfer.loading) steps.push_back(*transfer.loading);
    if (transfer.unloading) steps.push_back(*transfer.unloading);
    left_out[steps[std::uniform_int_distribution<std::size_t>(0, steps.size() - 1)(rng)]] = true;
  }
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < skills.size(); ++i) {
    if (!left_out[i]) order.push_back(i);
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return place[a] < place[b]; });
  std::vector<PlanSkill> out;
  out.reserve(order.size());
  for (std::size_t i : order) out.push_back(std::move(skills[i]));
  return out;
}

std::mt19937_64 transfer_rng(const PlanSkill& transport, std::uint64_t seed) {
  return seeded_rng(transport.object + '\x1f' + transport.target, seed, 0x7A45ull);
}

std::vector<std::pair<std::size_t, std::size_t>> drop_transfer_edges(
    std::vector<std::pair<std::size_t, std::size_t>> edges, const std::vector<PlanSkill>& skills,
    const std::vector<Transfer>& transfers, double rate, std::uint64_t seed) {
  if (rate <= 0) return edges;
  std::uniform_real_distribution<double> coin(0, 1);
  for (const auto& transfer : transfers) {
    std::mt19937_64 rng = transfer_rng(skills[transfer.transport], seed);
    if (coin(rng) >= rate) continue;
    std::erase_if(edges, [&](const std::pair<std::size_t, std::size_t>& e) {
      return (transfer.loading && e == std::pair{*transfer.loading, transfer.transport}) ||
             (transfer.unloading && e == std::pair{transfer.transport, *transfer.unloading});
    });
  }
  return edges;
}

std::vector<std::pair<std::size_t, std::size_t>> corrupt_edges(
    std::vector<std::pair<std::size_t, std::size_t>> edges, std::size_t skills, double drop,
    double spurious, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> coin(0, 1);
  std::vector<std::pair<std::size_t, std::size_t>> kept;
  for (const auto& e : edges) {
    if (coin(rng) >= drop) kept.push_back(e);
  }
  for (std::size_t i = 0; i < skills; ++i) {
    for (std::size_t j = 0; j < skills; ++j) {
      if (i != j && coin(rng) < spurious / static_cast<double>(skills)) kept.push_back({i, j});
    }
  }
  std::sort(kept.begin(), kept.end());
  kept.erase(std::unique(kept.begin(), kept.end()), kept.end());
  return kept;
}

namespace {

/// The robots of `order` that have a skill in `round`, in the order of `order`.
std::vector<std::string> acting_robots(const std::map<std::string, PlanSkill>& round,
                                       const std::vector<std::string>& order) {
  std::vector<std::string> acting;
  for (const auto& robot : order) {
    if (round.count(robot)) acting.push_back(robot);
  }
  return acting;
}

}  // namespace

std::map<std::string, PlanSkill> contradict_round(
    std::map<std::string, PlanSkill> round, const std::vector<std::string>& order,
    std::mt19937_64& rng,
    const std::function<bool(const std::map<std::string, PlanSkill>&)>& allowed) {
  if (round.empty() || order.size() < 2) return round;
  auto pick = [&](std::size_t n) {
    return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng);
  };
  const std::vector<std::string> acting = acting_robots(round, order);
  if (acting.empty()) return round;
  std::vector<std::string> idle;
  for (const auto& robot : order) {
    if (robot != acting.front()) idle.push_back(robot);
  }
  // The contradiction exchanging the skills of acting robots a and b, or (one robot acting)
  // giving its skill to idle robot a.
  auto contradiction = [&](std::size_t a, std::size_t b) {
    auto changed = round;
    if (acting.size() >= 2) {
      std::swap(changed[acting[a]], changed[acting[b]]);
    } else {
      changed[idle[a]] = changed[acting.front()];
      changed.erase(acting.front());
    }
    return changed;
  };
  std::map<std::string, PlanSkill> drawn;
  if (acting.size() >= 2) {
    const std::size_t a = pick(acting.size());
    std::size_t b = pick(acting.size() - 1);
    if (b >= a) ++b;
    drawn = contradiction(a, b);
  } else {
    drawn = contradiction(pick(idle.size()), 0);
  }
  if (!allowed || allowed(drawn)) return drawn;
  std::vector<std::map<std::string, PlanSkill>> accepted;
  if (acting.size() >= 2) {
    for (std::size_t a = 0; a < acting.size(); ++a) {
      for (std::size_t b = a + 1; b < acting.size(); ++b) {
        if (auto c = contradiction(a, b); allowed(c)) accepted.push_back(std::move(c));
      }
    }
  } else {
    for (std::size_t a = 0; a < idle.size(); ++a) {
      if (auto c = contradiction(a, 0); allowed(c)) accepted.push_back(std::move(c));
    }
  }
  if (accepted.empty()) return round;
  return accepted[pick(accepted.size())];
}

double misallocation_probability(double rate, std::size_t robots) {
  if (rate <= 0 || robots < 2) return 0;
  return 1.0 - std::pow(1.0 - rate, static_cast<double>(robots - 1));
}

std::map<std::string, PlanSkill> misallocate_round(std::map<std::string, PlanSkill> round,
                                                   const std::vector<std::string>& order,
                                                   double rate, std::mt19937_64& rng) {
  const double p = misallocation_probability(rate, order.size());
  if (p <= 0 || round.empty()) return round;
  std::uniform_real_distribution<double> coin(0, 1);
  for (const auto& robot : acting_robots(round, order)) {
    if (coin(rng) >= p) continue;
    const auto self =
        static_cast<std::size_t>(std::find(order.begin(), order.end(), robot) - order.begin());
    std::size_t other = std::uniform_int_distribution<std::size_t>(0, order.size() - 2)(rng);
    if (other >= self) ++other;
    const std::string& to = order[other];
    auto mine = round.extract(robot);
    if (auto theirs = round.extract(to)) {
      theirs.key() = robot;
      round.insert(std::move(theirs));
    }
    if (mine) {
      mine.key() = to;
      round.insert(std::move(mine));
    }
  }
  return round;
}

std::map<std::string, PlanSkill> detour_round(std::map<std::string, PlanSkill> round,
                                              const TextWorld& world,
                                              const std::vector<PlanSkill>& plan,
                                              std::mt19937_64& rng) {
  std::vector<std::string> placing;
  for (const auto& [robot, skill] : round) {
    if (!skill.transport && world.object(skill.object)) placing.push_back(robot);
  }
  if (placing.empty()) return round;
  PlanSkill& skill =
      round[placing[std::uniform_int_distribution<std::size_t>(0, placing.size() - 1)(rng)]];
  const TextObject* object = world.object(skill.object);
  const TextArea* area = world.area(world.area_of(skill.object));
  if (!area) return round;
  std::vector<std::string> intermediate;
  for (const auto& spot : area->spots) {
    const bool planned = std::any_of(plan.begin(), plan.end(), [&](const PlanSkill& s) {
      return !s.transport && s.target == spot;
    });
    const bool here =
        object->location.kind == TextLocation::Kind::spot && object->location.name == spot;
    if (!planned && !here && !is_handover_spot(world, spot) && !world.at_spot(area->name, spot))
      intermediate.push_back(spot);
  }
  if (intermediate.empty()) return round;
  skill.target =
      intermediate[std::uniform_int_distribution<std::size_t>(0, intermediate.size() - 1)(rng)];
  return round;
}

}  // namespace reference
}  // namespace lipbench::llm
