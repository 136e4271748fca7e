#pragma once
// What the source files of the OpenAI-compatible client share: the parsed base URL, the HTTP
// helpers and OpenAIBackend::Impl, whose members live in openai_http.cpp (the transport: client
// pool, retries, errors), openai_backend.cpp (generation in both prompt forms) and
// openai_scoring.cpp (scoring). Internal to the llm_backends target.

#include <httplib.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <semaphore>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "llm_backends/openai_backend.h"

namespace lipbench::llm {
namespace openai_detail {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

/// The JSON text of a request body; invalid UTF-8 is replaced, not fatal.
std::string dump(const json& j);

/// A base URL taken apart: what is sent where, and what may be shown.
struct ParsedUrl {
  std::string scheme_host_port;  ///< "http://host:port", without user information
  std::string path_prefix;       ///< "/v1", no trailing slash
  std::string query;             ///< the query string without '?', empty when none
  std::string user, password;    ///< user information, sent as HTTP basic authentication
  std::string normalised;  ///< the URL to show: scheme_host_port + path_prefix, redacted query

  /// The request target of an API path ("/completions"): the path joined before the query.
  std::string target(const std::string& path) const {
    return path_prefix + path + (query.empty() ? "" : "?" + query);
  }
  /// The URL of an API path as shown in messages: secrets redacted.
  std::string shown(const std::string& path) const {
    std::string out = scheme_host_port;
    if (!user.empty() || !password.empty()) out.insert(out.find("://") + 3, "[redacted]@");
    return out + path_prefix + path + (query.empty() ? "" : "?[redacted]");
  }
};

/// Parses an http:// or https:// base URL; throws std::invalid_argument, with the URL's secrets
/// redacted, for a URL without scheme or host, with a fragment or with a bad port.
ParsedUrl parse_base_url(const std::string& url);

/// Levenshtein distance over bytes.
std::size_t edit_distance(std::string_view a, std::string_view b);

/// Lower-case, whitespace collapsed and trimmed: the form generate_match compares.
std::string normalise_for_match(std::string_view s);

/// Seconds from a Retry-After (delta-seconds or an HTTP date) or retry-after-ms header;
/// std::nullopt when absent or invalid.
std::optional<double> parse_retry_after(const httplib::Response& res);

/// The server's error message from an OpenAI-style error body, else the start of the body.
std::string server_message(const std::string& body);

/// 429, 408 and 5xx: worth another attempt.
bool is_retryable_status(int status);

/// Statuses with which a server says that it does not support a request form.
bool is_unsupported_status(int status);

/// One successful HTTP exchange.
struct Reply {
  json body;
  double latency_s = 0;
  int attempts = 0;
  double retry_wait_s = 0;  ///< seconds slept between the attempts
};

}  // namespace openai_detail

/// The state of one OpenAIBackend, shared by its threads.
struct OpenAIBackend::Impl {
  using json = openai_detail::json;
  using ParsedUrl = openai_detail::ParsedUrl;
  using Reply = openai_detail::Reply;

  OpenAIOptions options;
  ParsedUrl url;
  std::counting_semaphore<> slots;
  std::mutex pool_mutex;
  std::vector<std::unique_ptr<httplib::Client>> idle_clients;
  std::mutex rng_mutex;
  std::minstd_rand rng{std::random_device{}()};

  bool loopback = false;
  /// Learned in prompt_style auto: the model serves chat only (set once, never cleared).
  std::atomic<bool> chat_only{false};

  /// Parses the base URL (throws std::invalid_argument) and notes whether it is loopback.
  explicit Impl(OpenAIOptions o);

  /// Removes the API key, the URL's secrets (a server may echo the request's URL) and anything
  /// shaped like an OpenAI key from text shown to the user.
  std::string scrub(std::string text) const;

  /// An idle keep-alive client, or a new one with the timeouts and basic authentication set.
  std::unique_ptr<httplib::Client> acquire_client();

  /// Returns a client whose connection is good to the idle pool.
  void release_client(std::unique_ptr<httplib::Client> c);

  /// Waits between attempts [s], through options.sleep when set.
  void sleep_for(double seconds);

  /// The wait before retry `retry` (0-based) [s]: exponential up to backoff_max_s, with jitter
  /// in [0.5, 1] of that.
  double backoff(int retry);

  /// POSTs JSON to base_url + path with retries; the error kinds are the documented ones.
  /// `unsupported_message`, when non-empty, turns a status that means "not supported" into an
  /// `unsupported` error with that text.
  /// `server_said`, when given, receives the server's message of the last HTTP error answer.
  LlmResult<Reply> post(const std::string& path, const json& body,
                        const std::string& unsupported_message = "",
                        std::string* server_said = nullptr);

  /// body.usage.`field` when the server gave it, else `fallback`.
  static std::int64_t usage(const json& body, const char* field, std::int64_t fallback);

  /// The `expected` choices of an answer sorted by their index field (servers may answer out of
  /// order).
  static LlmResult<std::vector<json>> choices(const json& body, std::size_t expected,
                                              const std::string& where);

  /// Sends the request in the form that prompt_style picks; in auto, a model that answers the
  /// completion form as a chat-only model does is asked again in the chat form, and every later
  /// request of this backend goes to chat directly.
  LlmResult<GenerateResponse> generate(const GenerateRequest& r);

  /// True when an HTTP error answer to the completion form says that the model or server serves
  /// chat only: OpenAI's 404 "This is a chat model and not supported in the v1/completions
  /// endpoint", a server without the endpoint (404, 405, 501), or a 400/422 naming chat.
  static bool is_chat_only_answer(int status, const std::string& message);

  /// One generation request in the chat (/chat/completions) or completion (/completions) form.
  LlmResult<GenerateResponse> generate_as(const GenerateRequest& r, bool chat,
                                          std::string* server_said);

  /// The message of an `unsupported` error when the server returns no prompt log-probabilities.
  std::string cannot_score() const;

  /// Sum of the log-probabilities of the last tokens whose texts cover `candidate_chars` code
  /// points: walking back from the end of the text, as SayCan does.
  static std::pair<double, int> walk_back(const std::vector<std::string>& tokens,
                                          const std::vector<std::optional<double>>& logprobs,
                                          std::size_t candidate_chars);

  /// Scores with echo or prompt_logprobs, score_batch candidates per request.
  LlmResult<ScoreResponse> score_echo(const ScoreRequest& r);

  /// The candidate's log-probability and token count from one echo choice (by text_offset when
  /// given, else walking back).
  LlmResult<std::pair<double, int>> from_echo(const json& c, std::size_t prompt_chars,
                                              const std::string& candidate);

  /// The candidate's log-probability and token count from one vLLM prompt_logprobs choice.
  LlmResult<std::pair<double, int>> from_prompt_logprobs(const json& c,
                                                         const std::string& candidate);

  /// The lossy scores of generate_match / chat_match: similarity of each candidate to one
  /// greedy generation, minus 1.
  LlmResult<ScoreResponse> score_match(const ScoreRequest& r);
};

}  // namespace lipbench::llm
