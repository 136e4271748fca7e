#pragma once
// Per-trial accounting of language-model use: wraps the shared model, forwards every call, and
// counts calls, tokens, cache hits and LLM time by latency source, plus the wall-clock time spent
// inside the calls (so that the planner's own compute time can be separated from it).

#include <chrono>
#include <mutex>
#include <optional>
#include <string>

#include "llm/language_model.h"

namespace lipbench {

/// What the calls of one trial cost.
struct LlmUsage {
  int calls = 0;
  int generate_calls = 0;
  int score_calls = 0;
  std::int64_t tokens_in = 0;
  std::int64_t tokens_out = 0;
  int cache_hits = 0;
  int failed_calls = 0;
  double llm_time_s = 0;       ///< sum of the calls' latencies (measured, replayed or modelled)
  double wall_in_calls_s = 0;  ///< real time spent inside the calls on this machine
  int live = 0, replayed = 0, modelled = 0;  ///< calls per latency source
  std::int64_t attempts = 0;  ///< backend attempts over all calls (retries included; 0 for hits)
  double retry_wait_s = 0;    ///< seconds waited between attempts over all calls

  /// "live", "replayed", "modelled", "mixed" (more than one source) or "none" (no calls).
  std::string time_source() const;
};

/// True for a failure of the infrastructure rather than an answer of the model: the kinds http,
/// timeout, connection, unsupported, cache and cache_miss (HTTP 401/403 are the auth failures).
/// An answer that is not the expected JSON (parse) and a malformed request are not.
bool is_infrastructure_error(const llm::LlmError& error);

/// True for an infrastructure error that every further call would hit as well: bad credentials
/// (HTTP 401, 403) and an operation the backend does not support.
bool fails_every_call(const llm::LlmError& error);

/// A LanguageModel decorator that records usage. One per trial; safe to call from many threads.
class AccountingModel : public llm::LanguageModel {
 public:
  explicit AccountingModel(llm::LanguageModel& inner) : inner_(inner) {}

  llm::LlmResult<llm::GenerateResponse> generate(const llm::GenerateRequest& request) override;
  llm::LlmResult<llm::ScoreResponse> score(const llm::ScoreRequest& request) override;
  llm::Capabilities capabilities() const override { return inner_.capabilities(); }
  llm::ModelIdentity identity() const override { return inner_.identity(); }

  /// The usage so far.
  LlmUsage usage() const;
  /// The first infrastructure error of the calls so far (is_infrastructure_error), if any.
  std::optional<llm::LlmError> infrastructure_error() const;

 private:
  void record(const llm::CallStats& stats, double wall_s);
  /// Times `call` (which forwards to the inner model) and records it under `kind_calls`.
  template <typename Call>
  auto counted(int LlmUsage::*kind_calls, Call&& call) -> decltype(call());
  llm::LanguageModel& inner_;
  mutable std::mutex mutex_;
  LlmUsage usage_;
  std::optional<llm::LlmError> infrastructure_error_;
};

}  // namespace lipbench
