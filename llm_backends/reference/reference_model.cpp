#include "llm_backends/reference/reference_model.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <random>
#include <sstream>
#include <stdexcept>

#include "llm/prompt_forms.h"
#include "llm/token_counter.h"
#include "llm_backends/reference/error_channels.h"
#include "llm_backends/reference/formats.h"
#include "llm_backends/reference/model_profile.h"

namespace lipbench::llm {

namespace {

using namespace reference;

/// Part of every cache key (ModelIdentity::version): raise it with any change to an answer, so
/// that caches recorded by an older model are not replayed.
constexpr std::string_view kVersion = "reference-29";

class ReferenceModel : public LanguageModel {
 public:
  ReferenceModel(ReferenceOptions options, std::shared_ptr<const InstructionWords> words)
      : options_(std::move(options)),
        latency_(options_.latency),
        words_(std::move(words)),
        context_(options_.noise, *words_) {
    for (auto group : {lip_llm_formats(), roco_formats(), smart_llm_formats(), content_formats()}) {
      formats_.insert(formats_.end(), group.begin(), group.end());
    }
  }

  LlmResult<GenerateResponse> generate(const GenerateRequest& request) override {
    validate(request);
    // Either form reads as the same text: a chat-only request (as `serve --chat-only` passes on)
    // is the prompt it was made from.
    const std::string prompt = prompt_text(request);
    GenerateResponse response;
    const ReferenceContext& context = context_for(request.sample_index, prompt);
    for (int i = 0; i < request.n; ++i) {
      std::string text = answer(context, prompt, request.sample_index + i);
      for (const auto& stop : request.stop) {
        if (auto at = text.find(stop); at != std::string::npos) text.resize(at);
      }
      // Like a server: the answer ends at max_tokens tokens, and says so.
      const std::vector<TokenSpan> tokens = approximate_tokens(text);
      const bool cut = tokens.size() > static_cast<std::size_t>(request.max_tokens);
      if (cut) text.resize(tokens[static_cast<std::size_t>(request.max_tokens)].offset);
      response.stats.tokens_out +=
          cut ? request.max_tokens : static_cast<std::int64_t>(tokens.size());
      response.texts.push_back(std::move(text));
      response.finish_reasons.push_back(cut ? "length" : "stop");
    }
    response.stats.tokens_in = prompt_tokens_.count_prompt(request);
    finish_stats(response.stats);
    return response;
  }

  LlmResult<ScoreResponse> score(const ScoreRequest& request) override {
    validate(request);
    ScoreResponse response;
    const ReferenceContext& context = context_for(request.sample_index, request.prompt);
    const PromptFormat* format = format_of(request.prompt, true);
    std::string best =
        format && format->best_candidate ? format->best_candidate(context, request.prompt) : "";
    const double temperature = context.noise().score_temperature;
    const std::int64_t prompt_tokens = prompt_tokens_.count(request.prompt);
    // Each candidate's noise is drawn from the prompt, a separator and the candidate; the prompt
    // (the long part) is hashed once.
    const std::uint64_t prompt_hash =
        temperature > 0
            ? hash_more(context.rng_prefix(request.prompt, 0x5C0BEull + static_cast<std::uint64_t>(
                                                                            request.sample_index)),
                        "\x1f")
            : 0;
    for (const auto& candidate : request.candidates) {
      auto tokens = static_cast<int>(std::max<std::int64_t>(1, count_tokens(candidate)));
      response.candidate_tokens.push_back(tokens);
      // A prompt of no known format: every candidate is unlikely (count 0); a known format whose
      // instruction the model did not understand: the candidates are equally likely.
      double logprob =
          candidate_logprob(candidate, best, tokens, format ? request.candidates.size() : 0);
      if (temperature > 0) {
        FirstOutputGenerator rng = context.one_draw_after(prompt_hash, candidate);
        logprob = noisy_logprob(logprob, temperature, rng);
      }
      response.logprobs.push_back(logprob);
    }
    // Timed as the echo request a server would receive: the prompt once per candidate.
    response.stats.tokens_in =
        LatencyModel::scoring_tokens_sent(prompt_tokens, response.candidate_tokens);
    finish_stats(response.stats);
    response.stats.latency_s = latency_.score_seconds(prompt_tokens, response.candidate_tokens);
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
    std::map<std::string, std::string> settings;
    for (const auto& c : error_channels()) settings[std::string(c.name)] = fmt(n.*c.field);
    settings["seed"] = std::to_string(n.seed);
    settings["latency"] = options_.latency_name;
    if (!options_.profile.empty()) settings["profile"] = options_.profile;
    return {"reference", "", "reference", settings, std::string(kVersion)};
  }

 private:
  void finish_stats(CallStats& stats) const {
    stats.latency_s = latency_.seconds(stats.tokens_in, stats.tokens_out);
    stats.latency_source = LatencySource::modelled;
    stats.cache_hit = false;
  }

  /// The format of a prompt: a built-in planner's by its marker line, else the one whose answer
  /// form the prompt's content asks for (a score request asks for the next skill) when the
  /// prompt holds a scene; nullptr when neither.
  const PromptFormat* format_of(const std::string& prompt, bool scoring) const {
    for (const auto& f : formats_) {
      if (!f.marker.empty() && prompt.find(f.marker) != std::string::npos) return &f;
    }
    const AnswerForm form = answer_form(prompt, scoring);
    if (form == AnswerForm::none || context_.scene_of(prompt).empty()) return nullptr;
    for (const auto& f : formats_) {
      if (f.marker.empty() && f.form == form) return &f;
    }
    return nullptr;
  }

  /// Log-probability of a candidate: the model's choice is near-certain; the others are unlikely,
  /// the more so the more they differ from it. Without a choice (the model did not understand)
  /// the candidates are equally likely among `count`, except done(), which is 20 times less
  /// likely: an instruction the model cannot read is not one it believes accomplished. `count` 0:
  /// the prompt is of no format the model knows (every candidate unlikely).
  static double candidate_logprob(const std::string& candidate, const std::string& best, int tokens,
                                  std::size_t count) {
    auto trimmed = candidate;
    trimmed.erase(0, trimmed.find_first_not_of(' '));
    if (best.empty() && count > 0) {
      const double uniform = -std::log(static_cast<double>(std::max<std::size_t>(1, count)));
      return trimmed.rfind("done()", 0) == 0 ? uniform - std::log(20.0) : uniform;
    }
    if (!best.empty() && trimmed == best) return -0.02 * tokens;
    std::size_t common = 0;
    while (common < trimmed.size() && common < best.size() && trimmed[common] == best[common])
      ++common;
    double mismatch = 1.0 - static_cast<double>(common) /
                                static_cast<double>(std::max<std::size_t>(1, trimmed.size()));
    return -(4.0 + 0.5 * tokens + 6.0 * mismatch);
  }

  /// The context of a request: every repeat of an experiment (the episode, sample_index /
  /// kRepeatSampleStride) draws its errors with a seed of its own, and with context_load the
  /// rates are those of the size of the prompt's world (noise_for_world_size), one context per
  /// episode and size; the noiseless model has one.
  const ReferenceContext& context_for(int sample_index, const std::string& prompt) const {
    const int episode = sample_index / kRepeatSampleStride;
    if (!has_errors(options_.noise)) return context_;
    const std::size_t entities = options_.noise.context_load > 0 ? world_size_of(prompt) : 0;
    if (episode == 0 && entities == 0) return context_;
    std::lock_guard lock(episodes_mutex_);
    auto& context = episodes_[{episode, entities}];
    if (!context) {
      ReferenceNoise noise = options_.noise;
      if (episode != 0)
        noise.seed = hash_text(std::to_string(episode), options_.noise.seed ^ 0xE915D0DEull);
      if (entities > 0) noise = noise_for_world_size(noise, entities);
      context = std::make_unique<ReferenceContext>(noise, *words_);
    }
    return *context;
  }

  /// The size of the prompt's world description (world_entities of its observation); 0 when it
  /// holds none.
  std::size_t world_size_of(const std::string& prompt) const {
    const std::string scene = context_.scene_of(prompt);
    return scene.empty() ? 0 : world_entities(scene);
  }

  std::string answer(const ReferenceContext& context, const std::string& prompt, int sample) const {
    if (const PromptFormat* format = format_of(prompt, false))
      return format->generate(context, prompt, sample);
    return "I cannot tell from the prompt what it shows me (no environment description) or what "
           "form of answer it asks for.";
  }

  ReferenceOptions options_;
  LatencyModel latency_;
  /// Shared by every context (and with the other models of its registry); declared before them.
  std::shared_ptr<const InstructionWords> words_;
  ReferenceContext context_;
  mutable std::mutex episodes_mutex_;
  /// by episode and world size, except (0, 0): context_
  mutable std::map<std::pair<int, std::size_t>, std::unique_ptr<ReferenceContext>> episodes_;
  std::vector<PromptFormat> formats_;
  /// Prompts' token counts: a dialogue's prompts repeat their instructions and history.
  TokenCountMemo prompt_tokens_;
};

}  // namespace

std::unique_ptr<LanguageModel> make_reference_model(const ReferenceOptions& options) {
  return std::make_unique<ReferenceModel>(options, std::make_shared<const InstructionWords>());
}

void register_reference_backend(LanguageModelRegistry& registry) {
  // The models of this registry share the instructions' words, opened with the first of them.
  struct SharedWords {
    std::mutex mutex;
    std::shared_ptr<const InstructionWords> words;
  };
  auto shared = std::make_shared<SharedWords>();
  registry.register_backend(
      "reference", "the embedded offline reference model (deterministic, seeded error channels)",
      [shared](const BackendSpec& spec) -> std::unique_ptr<LanguageModel> {
        SpecOptions options(spec);
        ReferenceOptions o;
        std::string latency_name = "gpt-4";
        if (auto profile_name = options.find("profile")) {
          const auto file = profile_path(*profile_name);
          auto profile = read_profile(file);
          if (!profile)
            throw std::invalid_argument("reference backend: " + profile.error().message);
          o.noise = profile->noise;
          o.profile = profile->model + "@" + std::to_string(profile->profile_version);
          latency_name = profile->latency;
        }
        for (const auto& c : error_channels()) {
          if (options.find(std::string(c.name))) {
            const double rate = options.get_double(std::string(c.name), 0.0);
            try {
              set_channel_rate(o.noise, c.name, rate);
            } catch (const std::invalid_argument& e) {
              throw std::invalid_argument(std::string("reference backend: ") + e.what());
            }
          }
        }
        if (options.find("seed")) {
          long long seed = options.get_int("seed", 0);
          if (seed < 0) throw std::invalid_argument("reference backend: seed must be >= 0");
          o.noise.seed = static_cast<std::uint64_t>(seed);
        }
        o.latency_name = options.get_string("latency", latency_name);
        auto latency = parse_latency_spec(o.latency_name);
        if (!latency) throw std::invalid_argument("reference backend: " + latency.error().message);
        o.latency = *latency;
        options.finish();
        std::lock_guard lock(shared->mutex);
        if (!shared->words) shared->words = std::make_shared<const InstructionWords>();
        return std::make_unique<ReferenceModel>(o, shared->words);
      });
}

}  // namespace lipbench::llm
