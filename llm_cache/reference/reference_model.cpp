#include "llm_cache/reference/reference_model.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>

#include "llm_cache/reference/instruction.h"
#include "llm_cache/reference/symbolic_plan.h"
#include "llm_cache/reference/world_text.h"
#include "llm_cache/token_counter.h"

namespace lipbench::llm {

namespace {

using namespace reference;

constexpr std::string_view kSkillListMarker = "### LiP-LLM skill list generation";
constexpr std::string_view kDependencyMarker = "### LiP-LLM dependency graph generation";
constexpr std::string_view kVersion = "reference-1";

/// A deterministic 64-bit hash (FNV-1a) for seeding the error channels from the prompt.
std::uint64_t hash_text(std::string_view text, std::uint64_t seed) {
  std::uint64_t h = 1469598103934665603ull ^ (seed * 0x9E3779B97F4A7C15ull);
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

/// The text between a line equal to `header` and the next line starting with '['.
std::string section_after(const std::string& prompt, const std::string& header) {
  auto at = prompt.find("\n" + header + "\n");
  if (at == std::string::npos) return "";
  at += header.size() + 2;
  auto end = prompt.find("\n[", at);
  return prompt.substr(at, end == std::string::npos ? std::string::npos : end - at + 1);
}

/// The text after the last "Instruction: " on its line.
std::string last_instruction(const std::string& prompt) {
  const std::string key = "Instruction: ";
  auto at = prompt.rfind("\n" + key);
  if (at == std::string::npos) return "";
  at += key.size() + 1;
  return prompt.substr(at, prompt.find('\n', at) - at);
}

/// The numbered skills after the last "Skill list:" line ("1. pick_and_place(...)").
std::vector<std::string> listed_skills(const std::string& prompt) {
  std::vector<std::string> skills;
  auto at = prompt.rfind("\nSkill list:\n");
  if (at == std::string::npos) return skills;
  std::istringstream lines(prompt.substr(at + 13));
  std::string line;
  while (std::getline(lines, line)) {
    auto dot = line.find(". ");
    if (dot == std::string::npos || dot == 0 ||
        !std::all_of(line.begin(), line.begin() + static_cast<long>(dot), ::isdigit)) {
      break;
    }
    skills.push_back(line.substr(dot + 2));
  }
  return skills;
}

class ReferenceModel : public LanguageModel {
 public:
  explicit ReferenceModel(ReferenceOptions options)
      : options_(std::move(options)), latency_(options_.latency) {}

  LlmResult<GenerateResponse> generate(const GenerateRequest& request) override {
    validate(request);
    std::string prompt = request.prompt;
    if (request.is_chat()) {
      prompt.clear();
      for (const auto& m : request.messages) prompt += m.content + "\n";
    }
    GenerateResponse response;
    for (int i = 0; i < request.n; ++i) {
      std::string text = answer(prompt, request.sample_index + i);
      for (const auto& stop : request.stop) {
        if (auto at = text.find(stop); at != std::string::npos) text.resize(at);
      }
      response.stats.tokens_out += count_tokens(text);
      response.texts.push_back(std::move(text));
      response.finish_reasons.push_back("stop");
    }
    response.stats.tokens_in = count_prompt_tokens(request);
    finish_stats(response.stats);
    return response;
  }

  LlmResult<ScoreResponse> score(const ScoreRequest& request) override {
    validate(request);
    ScoreResponse response;
    std::string best = next_skill(request.prompt);
    response.stats.tokens_in = count_tokens(request.prompt);
    for (const auto& candidate : request.candidates) {
      auto tokens = static_cast<int>(std::max<std::int64_t>(1, count_tokens(candidate)));
      response.candidate_tokens.push_back(tokens);
      response.stats.tokens_in += tokens;
      response.logprobs.push_back(candidate_logprob(candidate, best, tokens));
    }
    finish_stats(response.stats);
    return response;
  }

  Capabilities capabilities() const override { return {true, true, true, true}; }

  ModelIdentity identity() const override {
    const auto& n = options_.noise;
    auto fmt = [](double v) {
      std::ostringstream s;
      s << v;
      return s.str();
    };
    return {"reference",
            "",
            "reference",
            {{"name_noise", fmt(n.name_noise)},
             {"edge_drop", fmt(n.edge_drop)},
             {"edge_spurious", fmt(n.edge_spurious)},
             {"constraint_noise", fmt(n.constraint_noise)},
             {"location_noise", fmt(n.location_noise)},
             {"seed", std::to_string(n.seed)},
             {"latency", options_.latency_name}},
            std::string(kVersion)};
  }

 private:
  void finish_stats(CallStats& stats) const {
    stats.latency_s = latency_.seconds(stats.tokens_in, stats.tokens_out);
    stats.latency_source = LatencySource::modelled;
    stats.cache_hit = false;
  }

  /// The world as the model remembers it: with location noise, some objects are believed to be
  /// on another free spot of their area (drawn from the observation text and the seed).
  std::optional<TextWorld> remembered_world(const std::string& observation) const {
    auto parsed = parse_world_text(observation);
    if (!parsed) return std::nullopt;
    TextWorld world = *parsed;
    if (options_.noise.location_noise <= 0) return world;
    std::mt19937_64 rng(hash_text(observation, options_.noise.seed ^ 0x10CA7104ull));
    std::uniform_real_distribution<double> coin(0, 1);
    for (auto& object : world.objects) {
      if (coin(rng) >= options_.noise.location_noise) continue;
      if (object.location.kind != TextLocation::Kind::spot) continue;
      const TextArea* area = world.area(object.location.area);
      if (!area) continue;
      std::vector<std::string> free;
      for (const auto& s : area->spots) {
        if (!world.at_spot(area->name, s)) free.push_back(s);
      }
      if (free.empty()) continue;
      object.location.name = free[std::uniform_int_distribution<std::size_t>(0, free.size() - 1)(rng)];
    }
    return world;
  }

  /// The model's plan for the instruction from the world it read, as skill texts.
  std::optional<std::vector<PlanSkill>> plan_for(const TextWorld& world, const std::string& instruction) const {
    auto goal = parse_instruction(instruction, world);
    if (!goal) return std::nullopt;
    return derive_skill_list(world, resolve_goal(world, *goal));
  }

  /// The skill the model puts next after the listed ones (LiP-LLM Algorithm 1); "done()" when its
  /// plan is complete, "" when the prompt is not one it knows.
  std::string next_skill(const std::string& prompt) const {
    if (prompt.find(kSkillListMarker) == std::string::npos) return "";
    auto world = remembered_world(section_after(prompt, "Environment:"));
    if (!world) return "done()";
    const std::string instruction = last_instruction(prompt);
    const std::vector<std::string> chosen = listed_skills(prompt);
    auto plan = plan_for(*world, instruction);
    if (!plan) return "done()";
    bool follows = chosen.size() <= plan->size();
    for (std::size_t i = 0; follows && i < chosen.size(); ++i) follows = (*plan)[i].text() == chosen[i];
    if (follows) return chosen.size() == plan->size() ? "done()" : (*plan)[chosen.size()].text();
    // The list went another way: replan from the state it leads to.
    TextWorld advanced = *world;
    for (const auto& text : chosen) {
      if (auto skill = parse_plan_skill(text)) apply_skill(advanced, *skill);
    }
    auto goal = parse_instruction(instruction, *world);
    if (!goal) return "done()";
    auto rest = derive_skill_list(advanced, resolve_goal(*world, *goal));
    if (!rest || rest->empty()) return "done()";
    return rest->front().text();
  }

  /// Log-probability of a candidate: the model's choice is near-certain; the others are unlikely,
  /// the more so the more they differ from it.
  static double candidate_logprob(const std::string& candidate, const std::string& best, int tokens) {
    auto trimmed = candidate;
    trimmed.erase(0, trimmed.find_first_not_of(' '));
    if (!best.empty() && trimmed == best) return -0.02 * tokens;
    std::size_t common = 0;
    while (common < trimmed.size() && common < best.size() && trimmed[common] == best[common]) ++common;
    double mismatch = 1.0 - static_cast<double>(common) / static_cast<double>(std::max<std::size_t>(1, trimmed.size()));
    return -(4.0 + 0.5 * tokens + 6.0 * mismatch);
  }

  std::string answer(const std::string& prompt, int sample) const {
    if (prompt.find(kDependencyMarker) != std::string::npos) return dependency_answer(prompt, sample);
    if (prompt.find(kSkillListMarker) != std::string::npos) {
      std::string next = next_skill(prompt);
      return next.empty() ? "done()" : next;
    }
    return "I can only answer the prompt formats of the built-in planners.";
  }

  /// Algorithm 2's chain of thought: the reasons in words, then the edges.
  std::string dependency_answer(const std::string& prompt, int sample) const {
    auto world = remembered_world(section_after(prompt, "Environment:"));
    std::vector<PlanSkill> skills;
    for (const auto& text : listed_skills(prompt)) {
      if (auto s = parse_plan_skill(text)) skills.push_back(*s);
    }
    std::vector<std::pair<std::size_t, std::size_t>> edges;
    if (world) edges = derive_dependencies(*world, skills);
    const auto& noise = options_.noise;
    if ((noise.edge_drop > 0 || noise.edge_spurious > 0) && !skills.empty()) {
      std::mt19937_64 rng(hash_text(prompt, noise.seed ^ (0xED6Eull + static_cast<std::uint64_t>(sample))));
      std::uniform_real_distribution<double> coin(0, 1);
      std::vector<std::pair<std::size_t, std::size_t>> kept;
      for (const auto& e : edges) {
        if (coin(rng) >= noise.edge_drop) kept.push_back(e);
      }
      for (std::size_t i = 0; i < skills.size(); ++i) {
        for (std::size_t j = 0; j < skills.size(); ++j) {
          if (i != j && coin(rng) < noise.edge_spurious / static_cast<double>(skills.size())) kept.push_back({i, j});
        }
      }
      std::sort(kept.begin(), kept.end());
      kept.erase(std::unique(kept.begin(), kept.end()), kept.end());
      edges = kept;
    }
    std::string text = "Reasoning:";
    if (edges.empty()) text += " No skill has to wait for another; all can run in parallel.";
    for (const auto& [from, to] : edges) {
      text += " Skill " + std::to_string(to + 1) + " (" + skills[to].text() + ") can start only after skill " +
              std::to_string(from + 1) + " (" + skills[from].text() + ").";
    }
    text += "\nDependencies:\n";
    if (edges.empty()) text += "none\n";
    for (const auto& [from, to] : edges) text += std::to_string(from + 1) + " -> " + std::to_string(to + 1) + "\n";
    return text;
  }

  ReferenceOptions options_;
  LatencyModel latency_;
};

}  // namespace

std::unique_ptr<LanguageModel> make_reference_model(const ReferenceOptions& options) {
  return std::make_unique<ReferenceModel>(options);
}

void register_reference_backend(LanguageModelRegistry& registry) {
  registry.register_backend(
      "reference", "the embedded offline reference model (deterministic, seeded error channels)",
      [](const BackendSpec& spec) -> std::unique_ptr<LanguageModel> {
        SpecOptions options(spec);
        ReferenceOptions o;
        auto probability = [&](const std::string& key) {
          double p = options.get_double(key, 0.0);
          if (!(p >= 0.0 && p <= 1.0)) {
            throw std::invalid_argument("reference backend: " + key + " must be in [0, 1]");
          }
          return p;
        };
        o.noise.name_noise = probability("name_noise");
        o.noise.edge_drop = probability("edge_drop");
        o.noise.edge_spurious = probability("edge_spurious");
        o.noise.constraint_noise = probability("constraint_noise");
        o.noise.location_noise = probability("location_noise");
        long long seed = options.get_int("seed", 0);
        if (seed < 0) throw std::invalid_argument("reference backend: seed must be >= 0");
        o.noise.seed = static_cast<std::uint64_t>(seed);
        o.latency_name = options.get_string("latency", "gpt-4");
        auto latency = parse_latency_spec(o.latency_name);
        if (!latency) throw std::invalid_argument("reference backend: " + latency.error().message);
        o.latency = *latency;
        options.finish();
        return make_reference_model(o);
      });
}

}  // namespace lipbench::llm
