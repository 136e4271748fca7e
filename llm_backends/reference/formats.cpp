#include "llm_backends/reference/formats.h"

#include <algorithm>
#include <charconv>
#include <random>
#include <regex>
#include <sstream>

#include "llm_backends/reference/instruction.h"

namespace lipbench::llm::reference {

std::uint64_t hash_text(std::string_view text, std::uint64_t salt) {
  std::uint64_t h = 1469598103934665603ull ^ (salt * 0x9E3779B97F4A7C15ull);
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::string section_after(const std::string& prompt, const std::string& header) {
  auto at = prompt.find("\n" + header + "\n");
  if (at == std::string::npos) return "";
  at += header.size() + 2;
  auto end = prompt.find("\n[", at);
  return prompt.substr(at, end == std::string::npos ? std::string::npos : end - at + 1);
}

std::string last_value(const std::string& prompt, const std::string& key) {
  auto at = prompt.rfind("\n" + key);
  if (at == std::string::npos) {
    if (prompt.rfind(key, 0) != 0) return "";
    at = 0;
  } else {
    at += 1;
  }
  at += key.size();
  return prompt.substr(at, prompt.find('\n', at) - at);
}

std::vector<std::string> numbered_after(const std::string& prompt, const std::string& header) {
  std::vector<std::string> items;
  auto at = prompt.rfind("\n" + header + "\n");
  if (at == std::string::npos) return items;
  std::istringstream lines(prompt.substr(at + header.size() + 2));
  std::string line;
  while (std::getline(lines, line)) {
    auto dot = line.find(". ");
    if (dot == std::string::npos || dot == 0 ||
        !std::all_of(line.begin(), line.begin() + static_cast<long>(dot),
                     [](char c) { return std::isdigit(static_cast<unsigned char>(c)); })) {
      break;
    }
    items.push_back(line.substr(dot + 2));
  }
  return items;
}

std::string world_key(const TextWorld& world) {
  // Fields end with '\x1f', records with '\x1e': neither occurs in an observation's names.
  std::string key;
  auto field = [&](const std::string& text) {
    key += text;
    key += '\x1f';
  };
  auto list = [&](const std::vector<std::string>& items) {
    for (const auto& item : items) field(item);
    key += '\x1e';
  };
  auto number = [&](double v) {
    char buffer[32];
    const auto end = std::to_chars(buffer, buffer + sizeof buffer, v).ptr;
    field(std::string(buffer, end));
  };
  for (const auto& a : world.areas) {
    field(a.name);
    field(a.room);
    list(a.spots);
    list(a.handovers);
  }
  key += "\x1eR";
  for (const auto& r : world.robots) {
    field(r.name);
    field(r.arm ? "arm" : "mobile");
    field(r.area);
    list(r.allowed_colours);
    number(r.base_x);
    number(r.base_y);
    number(r.capacity);
  }
  key += "\x1eO";
  for (const auto& o : world.objects) {
    field(o.name);
    field(std::to_string(static_cast<int>(o.location.kind)));
    field(o.location.area);
    field(o.location.name);
    list(o.reachable_by);
    list(o.graspable_by);
  }
  return key;
}

std::optional<TextWorld> ReferenceContext::remembered_world(const std::string& observation) const {
  return worlds_.get(observation, [&]() -> std::optional<TextWorld> {
    auto parsed = parse_world_text(observation);
    if (!parsed) return std::nullopt;
    TextWorld world = *parsed;
    if (noise_.location_noise <= 0) return world;
    std::mt19937_64 rng(hash_text(observation, noise_.seed ^ 0x10CA7104ull));
    std::uniform_real_distribution<double> coin(0, 1);
    for (auto& object : world.objects) {
      if (coin(rng) >= noise_.location_noise) continue;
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
    return world;
  });
}

std::string ReferenceContext::normalized(const std::string& instruction) const {
  return normalized_.get(instruction, [&] { return normalize_instruction(instruction, lexicon_); });
}

Result<GoalSpec> ReferenceContext::goal_for(const TextWorld& world,
                                            const std::string& instruction) const {
  const std::string text = normalized(instruction);
  return goals_.get(text + '\x1d' + world_key(world),
                    [&] { return parse_normalized_instruction(text, world); });
}

std::string ReferenceContext::no_plan_reason(const TextWorld& world,
                                             const std::string& instruction) const {
  auto goal = goal_for(world, instruction);
  if (!goal) return goal.error().message;
  if (!plan_for(world, instruction)) return "I find no plan for '" + instruction + "'";
  return "";
}

std::optional<std::vector<PlanSkill>> ReferenceContext::plan_for(
    const TextWorld& world, const std::string& instruction) const {
  return plans_.get(instruction + '\x1d' + world_key(world),
                    [&]() -> std::optional<std::vector<PlanSkill>> {
                      auto goal = goal_for(world, instruction);
                      if (!goal) return std::nullopt;
                      return derive_skill_list(world, resolve_goal(world, *goal));
                    });
}

std::string ReferenceContext::corrupt_names(const std::string& text, std::uint64_t salt) const {
  if (noise_.name_noise <= 0) return text;
  static const std::regex name(R"(\b(red|blue|yellow|green) (block|bowl)\b)");
  static const std::vector<std::string> wrong{"purple", "orange", "white", "pink"};
  std::mt19937_64 rng(hash_text(text, noise_.seed ^ salt ^ 0x4A3Eull));
  std::uniform_real_distribution<double> coin(0, 1);
  std::string out;
  auto last = text.cbegin();
  for (std::sregex_iterator it(text.begin(), text.end(), name), end; it != end; ++it) {
    out.append(last, text.cbegin() + it->position(0));
    if (coin(rng) < noise_.name_noise) {
      // A hallucinated colour, or the right colour with the wrong kind of object.
      if (coin(rng) < 0.5) {
        out += wrong[std::uniform_int_distribution<std::size_t>(0, wrong.size() - 1)(rng)] + " " +
               (*it)[2].str();
      } else {
        out += (*it)[1].str() + ((*it)[2] == "block" ? " cube" : " cup");
      }
    } else {
      out += it->str();
    }
    last = text.cbegin() + it->position(0) + it->length(0);
  }
  out.append(last, text.cend());
  return out;
}

double ReferenceContext::draw(std::string_view text, std::uint64_t salt) const {
  std::mt19937_64 rng(hash_text(text, noise_.seed ^ salt));
  return std::uniform_real_distribution<double>(0, 1)(rng);
}

}  // namespace lipbench::llm::reference
