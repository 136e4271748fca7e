#include <algorithm>
#include <cctype>

#include "llm/token_counter.h"
#include "llm_backends/openai_internal.h"

namespace lipbench::llm {

namespace openai_detail {

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string normalise_for_match(std::string_view s) {
  std::string out;
  bool space = false;
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (std::isspace(c)) {
      space = !out.empty();
      continue;
    }
    if (space) out += ' ';
    space = false;
    out += static_cast<char>(std::tolower(c));
  }
  return out;
}

}  // namespace openai_detail

using namespace openai_detail;

std::string OpenAIBackend::Impl::cannot_score() const {
  return "this server cannot score continuations: " + url.normalised + " with model '" +
         options.model + "' does not return prompt log-probabilities for score=" +
         std::string(to_string(options.score_method)) +
         "; try score=prompt_logprobs (vLLM) or the lossy score=generate_match / chat_match "
         "(docs/llm-backends.md)";
}

std::pair<double, int> OpenAIBackend::Impl::walk_back(
    const std::vector<std::string>& tokens, const std::vector<std::optional<double>>& logprobs,
    std::size_t candidate_chars) {
  double sum = 0;
  int count = 0;
  std::size_t covered = 0;
  for (std::size_t i = tokens.size(); i-- > 0 && covered < candidate_chars;) {
    covered += utf8_length(tokens[i]);
    if (logprobs[i]) sum += *logprobs[i];
    ++count;
  }
  return {sum, count};
}

LlmResult<ScoreResponse> OpenAIBackend::Impl::score_echo(const ScoreRequest& r) {
  ScoreResponse out;
  int attempts = 0;
  const std::size_t prompt_chars = utf8_length(r.prompt);
  const std::size_t batch = static_cast<std::size_t>(options.score_batch);
  const std::string where = url.shown("/completions");
  for (std::size_t begin = 0; begin < r.candidates.size(); begin += batch) {
    const std::size_t end = std::min(r.candidates.size(), begin + batch);
    const bool vllm = options.score_method == ScoreMethod::prompt_logprobs;
    // When the candidates of a batch share their first character, a server that finds the
    // prompt as the texts' common prefix (as `lipbench serve` does) would find too much: send
    // the prompt itself first, and ignore its answer.
    bool shared_start = !vllm;
    for (std::size_t i = begin; i < end && shared_start; ++i) {
      shared_start = !r.candidates[i].empty() && r.candidates[i][0] == r.candidates[begin][0];
    }
    const std::size_t skip = shared_start ? 1 : 0;
    json prompts = json::array();
    if (skip) prompts.push_back(r.prompt);
    for (std::size_t i = begin; i < end; ++i) prompts.push_back(r.prompt + r.candidates[i]);
    json body = {{"model", options.model}, {"prompt", prompts}, {"temperature", 0}};
    if (vllm) {
      body["max_tokens"] = 1;
      body["prompt_logprobs"] = 1;
    } else {
      body["max_tokens"] = 0;
      body["echo"] = true;
      body["logprobs"] = 1;
    }
    auto reply = post("/completions", body, cannot_score());
    if (!reply) return Unexpected<LlmError>{reply.error()};
    auto list = choices(reply->body, end - begin + skip, where);
    if (!list) return Unexpected<LlmError>{list.error()};
    for (std::size_t k = 0; k < end - begin; ++k) {
      const json& c = (*list)[k + skip];
      const std::string& candidate = r.candidates[begin + k];
      auto scored =
          vllm ? from_prompt_logprobs(c, candidate) : from_echo(c, prompt_chars, candidate);
      if (!scored) return Unexpected<LlmError>{scored.error()};
      out.logprobs.push_back(scored->first);
      out.candidate_tokens.push_back(scored->second);
    }
    out.stats.tokens_in += usage(reply->body, "prompt_tokens", 0);
    out.stats.tokens_out += usage(reply->body, "completion_tokens", 0);
    out.stats.latency_s += reply->latency_s;
    attempts += reply->attempts;
    out.stats.retry_wait_s += reply->retry_wait_s;
  }
  out.stats.attempts = std::max(1, attempts);
  if (out.stats.tokens_in == 0) {
    for (const auto& c : r.candidates) out.stats.tokens_in += count_tokens(r.prompt + c);
  }
  out.stats.latency_source = LatencySource::live;
  return out;
}

LlmResult<std::pair<double, int>> OpenAIBackend::Impl::from_echo(const json& c,
                                                                 std::size_t prompt_chars,
                                                                 const std::string& candidate) {
  if (!c.contains("logprobs") || !c["logprobs"].is_object()) {
    return llm_fail(ErrorKind::unsupported, cannot_score() + " (no logprobs in the answer)");
  }
  const json& lp = c["logprobs"];
  if (!lp.contains("tokens") || !lp["tokens"].is_array() || !lp.contains("token_logprobs") ||
      !lp["token_logprobs"].is_array() || lp["tokens"].size() != lp["token_logprobs"].size()) {
    return llm_fail(ErrorKind::unsupported,
                    cannot_score() + " (logprobs without matching tokens and token_logprobs)");
  }
  const std::size_t n = lp["tokens"].size();
  std::vector<std::string> tokens(n);
  std::vector<std::optional<double>> logprobs(n);
  for (std::size_t i = 0; i < n; ++i) {
    const json& t = lp["tokens"][i];
    const json& v = lp["token_logprobs"][i];
    if (!t.is_string() || !(v.is_number() || v.is_null())) {
      return llm_fail(ErrorKind::parse, url.shown("/completions") + ": malformed logprobs entry");
    }
    tokens[i] = t.get<std::string>();
    if (v.is_number()) logprobs[i] = v.get<double>();
  }
  const std::size_t full_chars = prompt_chars + utf8_length(candidate);
  const bool offsets =
      lp.contains("text_offset") && lp["text_offset"].is_array() && lp["text_offset"].size() == n;
  if (!offsets) return walk_back(tokens, logprobs, utf8_length(candidate));
  std::vector<std::size_t> start(n);
  for (std::size_t i = 0; i < n; ++i) {
    const json& o = lp["text_offset"][i];
    if (!o.is_number_integer()) {
      return llm_fail(ErrorKind::parse, url.shown("/completions") + ": malformed text_offset");
    }
    start[i] = o.get<std::size_t>();
  }
  // A token belongs to the candidate when it covers any of its characters.
  double sum = 0;
  int count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t end = i + 1 < n ? start[i + 1] : start[i] + utf8_length(tokens[i]);
    if (end > prompt_chars && start[i] < full_chars) {
      if (logprobs[i]) sum += *logprobs[i];
      ++count;
    }
  }
  return std::pair{sum, count};
}

LlmResult<std::pair<double, int>> OpenAIBackend::Impl::from_prompt_logprobs(
    const json& c, const std::string& candidate) {
  if (!c.contains("prompt_logprobs") || !c["prompt_logprobs"].is_array()) {
    return llm_fail(ErrorKind::unsupported, cannot_score() + " (no prompt_logprobs in the answer)");
  }
  const json& entries = c["prompt_logprobs"];
  std::vector<std::string> tokens;
  std::vector<std::optional<double>> logprobs;
  for (const json& e : entries) {
    if (e.is_null()) {
      tokens.emplace_back();
      logprobs.emplace_back();
      continue;
    }
    if (!e.is_object() || e.empty()) {
      return llm_fail(ErrorKind::parse, url.shown("/completions") + ": malformed prompt_logprobs");
    }
    // The prompt's own token is the only entry, or the one ranked below the top-k.
    const json* chosen = nullptr;
    long best_rank = -1;
    for (const auto& [id, info] : e.items()) {
      const long rank = info.is_object() && info.contains("rank") && info["rank"].is_number()
                            ? info["rank"].get<long>()
                            : 0;
      if (!chosen || rank > best_rank) {
        chosen = &info;
        best_rank = rank;
      }
    }
    if (!chosen->is_object() || !chosen->contains("logprob") || !(*chosen)["logprob"].is_number()) {
      return llm_fail(ErrorKind::parse,
                      url.shown("/completions") + ": prompt_logprobs entry has no logprob");
    }
    logprobs.emplace_back((*chosen)["logprob"].get<double>());
    const auto& decoded = chosen->value("decoded_token", json());
    tokens.push_back(decoded.is_string() ? decoded.get<std::string>() : "");
  }
  return walk_back(tokens, logprobs, utf8_length(candidate));
}

LlmResult<ScoreResponse> OpenAIBackend::Impl::score_match(const ScoreRequest& r) {
  int longest = 1;
  for (const auto& c : r.candidates) longest = std::max<int>(longest, count_tokens(c));
  GenerateRequest g;
  g.temperature = 0;
  g.max_tokens = longest + 8;
  g.stop = {"\n"};
  if (options.score_method == ScoreMethod::chat_match) {
    g.messages = {
        {"system", "Continue the user's text. Reply with the continuation only, on one line."},
        {"user", r.prompt}};
  } else {
    g.prompt = r.prompt;
  }
  auto generated = generate(g);
  if (!generated) return Unexpected<LlmError>{generated.error()};
  const std::string text = normalise_for_match(generated->texts.front());
  ScoreResponse out;
  for (const auto& c : r.candidates) {
    const std::string cand = normalise_for_match(c);
    // Compare with as much of the generated line as the candidate is long.
    const std::string_view head = std::string_view(text).substr(0, cand.size());
    const std::size_t longest_len = std::max(head.size(), cand.size());
    const double similarity = longest_len == 0
                                  ? 1.0
                                  : 1.0 - static_cast<double>(edit_distance(head, cand)) /
                                              static_cast<double>(longest_len);
    out.logprobs.push_back(similarity - 1.0);
    out.candidate_tokens.push_back(static_cast<int>(count_tokens(c)));
  }
  out.stats = generated->stats;
  return out;
}

}  // namespace lipbench::llm
