#include "llm_backends/reference/reference_model.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>

#include "llm/prompt_forms.h"
#include "llm/token_counter.h"
#include "llm_backends/reference/formats.h"

namespace lipbench::llm {

namespace {

using namespace reference;

/// Part of every cache key (ModelIdentity::version): raise it with any change to an answer, so
/// that caches recorded by an older model are not replayed.
constexpr std::string_view kVersion = "reference-3";

class ReferenceModel : public LanguageModel {
 public:
  explicit ReferenceModel(ReferenceOptions options)
      : options_(std::move(options)), latency_(options_.latency), context_(options_.noise) {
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
    for (int i = 0; i < request.n; ++i) {
      std::string text = answer(prompt, request.sample_index + i);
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
    response.stats.tokens_in = count_prompt_tokens(request);
    finish_stats(response.stats);
    return response;
  }

  LlmResult<ScoreResponse> score(const ScoreRequest& request) override {
    validate(request);
    ScoreResponse response;
    const PromptFormat* format = format_of(request.prompt, true);
    std::string best =
        format && format->best_candidate ? format->best_candidate(context_, request.prompt) : "";
    response.stats.tokens_in = count_tokens(request.prompt);
    for (const auto& candidate : request.candidates) {
      auto tokens = static_cast<int>(std::max<std::int64_t>(1, count_tokens(candidate)));
      response.candidate_tokens.push_back(tokens);
      response.stats.tokens_in += tokens;
      // A prompt of no known format: every candidate is unlikely (count 0); a known format whose
      // instruction the model did not understand: the candidates are equally likely.
      response.logprobs.push_back(
          candidate_logprob(candidate, best, tokens, format ? request.candidates.size() : 0));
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

  /// The format of a prompt: a built-in planner's by its marker line, else the one whose answer
  /// form the prompt's content asks for (a score request asks for the next skill) when the
  /// prompt holds a scene; nullptr when neither.
  const PromptFormat* format_of(const std::string& prompt, bool scoring) const {
    for (const auto& f : formats_) {
      if (!f.marker.empty() && prompt.find(f.marker) != std::string::npos) return &f;
    }
    const AnswerForm form = answer_form(prompt, scoring);
    if (form == AnswerForm::none || scene_of(prompt).empty()) return nullptr;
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

  std::string answer(const std::string& prompt, int sample) const {
    if (const PromptFormat* format = format_of(prompt, false))
      return format->generate(context_, prompt, sample);
    return "I cannot tell from the prompt what it shows me (no environment description) or what "
           "form of answer it asks for.";
  }

  ReferenceOptions options_;
  LatencyModel latency_;
  ReferenceContext context_;
  std::vector<PromptFormat> formats_;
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
