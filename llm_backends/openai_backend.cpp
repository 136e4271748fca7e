#include "llm_backends/openai_backend.h"

#include <fmt/format.h>
#include <httplib.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <limits>
#include <mutex>
#include <random>
#include <semaphore>
#include <stdexcept>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "llm/backend_factory.h"
#include "llm/prompt_forms.h"
#include "llm/token_counter.h"

namespace lipbench::llm {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

std::string dump(const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); }

struct ParsedUrl {
  std::string scheme_host_port;  // "http://host:port", without user information
  std::string path_prefix;       // "/v1", no trailing slash
  std::string query;             // the query string without '?', empty when none
  std::string user, password;    // user information, sent as HTTP basic authentication
  std::string normalised;        // the URL to show: scheme_host_port + path_prefix, redacted query

  // The request target of an API path ("/completions"): the path joined before the query.
  std::string target(const std::string& path) const {
    return path_prefix + path + (query.empty() ? "" : "?" + query);
  }
  // The URL of an API path as shown in messages: secrets redacted.
  std::string shown(const std::string& path) const {
    std::string out = scheme_host_port;
    if (!user.empty() || !password.empty()) out.insert(out.find("://") + 3, "[redacted]@");
    return out + path_prefix + path + (query.empty() ? "" : "?[redacted]");
  }
};

ParsedUrl parse_base_url(const std::string& url) {
  const std::string display = redact_urls(url);
  const auto scheme_end = url.find("://");
  if (scheme_end == std::string::npos) {
    throw std::invalid_argument("openai backend: base URL '" + display +
                                "' has no scheme (http:// or https://)");
  }
  const std::string scheme = url.substr(0, scheme_end);
  if (scheme != "http" && scheme != "https") {
    throw std::invalid_argument("openai backend: base URL '" + display +
                                "' must start with http:// or https://");
  }
  if (url.find('#') != std::string::npos) {
    throw std::invalid_argument("openai backend: base URL '" + display +
                                "' has a fragment ('#'), which a server never receives");
  }
  const auto host_start = scheme_end + 3;
  const auto query_start = url.find('?', host_start);
  const std::string before_query = url.substr(0, query_start);
  const auto path_start = before_query.find('/', host_start);
  std::string authority = before_query.substr(host_start, path_start - host_start);
  ParsedUrl p;
  if (const auto at = authority.rfind('@'); at != std::string::npos) {
    const std::string userinfo = authority.substr(0, at);
    const auto colon = userinfo.find(':');
    p.user = userinfo.substr(0, colon);
    if (colon != std::string::npos) p.password = userinfo.substr(colon + 1);
    authority = authority.substr(at + 1);
  }
  if (authority.empty()) {
    throw std::invalid_argument("openai backend: base URL '" + display + "' needs a host");
  }
  // An optional port after the host (or after an [IPv6] literal) must be a number 1..65535.
  const auto bracket = authority.rfind(']');
  const auto port_colon = authority.rfind(':');
  if (port_colon != std::string::npos && (bracket == std::string::npos || port_colon > bracket)) {
    const std::string port = authority.substr(port_colon + 1);
    const bool digits = !port.empty() && port.size() <= 5 &&
                        port.find_first_not_of("0123456789") == std::string::npos;
    if (!digits || std::stoi(port) < 1 || std::stoi(port) > 65535 || port_colon == 0) {
      throw std::invalid_argument("openai backend: base URL '" + display +
                                  "' has a bad host or port");
    }
  }
  p.scheme_host_port = scheme + "://" + authority;
  p.path_prefix = path_start == std::string::npos ? "" : before_query.substr(path_start);
  while (!p.path_prefix.empty() && p.path_prefix.back() == '/') p.path_prefix.pop_back();
  if (query_start != std::string::npos) p.query = url.substr(query_start + 1);
  p.normalised = p.shown("");
  return p;
}

// Levenshtein distance over bytes.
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

// Lower-case, whitespace collapsed and trimmed: the form generate_match compares.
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

// Seconds from a Retry-After header: delta-seconds or an HTTP date. nullopt when absent/invalid.
std::optional<double> parse_retry_after(const httplib::Response& res) {
  if (res.has_header("retry-after-ms")) {
    const std::string v = res.get_header_value("retry-after-ms");
    char* end = nullptr;
    const double ms = std::strtod(v.c_str(), &end);
    if (!v.empty() && end == v.c_str() + v.size() && std::isfinite(ms) && ms >= 0) return ms / 1000;
  }
  if (!res.has_header("Retry-After")) return std::nullopt;
  const std::string v = res.get_header_value("Retry-After");
  char* end = nullptr;
  const double s = std::strtod(v.c_str(), &end);
  if (!v.empty() && end == v.c_str() + v.size() && std::isfinite(s) && s >= 0) return s;
  std::tm tm{};
  if (strptime(v.c_str(), "%a, %d %b %Y %H:%M:%S GMT", &tm) != nullptr) {
    const std::time_t when = timegm(&tm);
    const std::time_t now = std::time(nullptr);
    return std::max(0.0, std::difftime(when, now));
  }
  return std::nullopt;
}

// The server's error message from an OpenAI-style error body, else the start of the body.
std::string server_message(const std::string& body) {
  const json j = json::parse(body, nullptr, false);
  if (j.is_object() && j.contains("error")) {
    const auto& e = j["error"];
    if (e.is_object() && e.contains("message") && e["message"].is_string()) {
      return e["message"].get<std::string>();
    }
    if (e.is_string()) return e.get<std::string>();
  }
  if (j.is_object() && j.contains("message") && j["message"].is_string()) {
    return j["message"].get<std::string>();
  }
  if (j.is_object() && j.contains("detail") && j["detail"].is_string()) {
    return j["detail"].get<std::string>();
  }
  std::string s = body.substr(0, 200);
  for (char& c : s) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return s;
}

bool is_retryable_status(int status) { return status == 429 || status == 408 || status >= 500; }

// Statuses with which a server says that it does not support a request form.
bool is_unsupported_status(int status) {
  return status == 400 || status == 404 || status == 405 || status == 422 || status == 501;
}

// One successful HTTP exchange.
struct Reply {
  json body;
  double latency_s = 0;
  int attempts = 0;
  double retry_wait_s = 0;  ///< seconds slept between the attempts
};

}  // namespace

std::string_view to_string(ScoreMethod method) {
  switch (method) {
    case ScoreMethod::echo:
      return "echo";
    case ScoreMethod::prompt_logprobs:
      return "prompt_logprobs";
    case ScoreMethod::generate_match:
      return "generate_match";
    case ScoreMethod::chat_match:
      return "chat_match";
    case ScoreMethod::none:
      return "none";
  }
  return "unknown";
}

std::string_view to_string(PromptStyle style) {
  switch (style) {
    case PromptStyle::automatic:
      return "auto";
    case PromptStyle::chat:
      return "chat";
    case PromptStyle::completion:
      return "completion";
  }
  return "unknown";
}

std::optional<PromptStyle> parse_prompt_style(std::string_view name) {
  for (auto style : {PromptStyle::automatic, PromptStyle::chat, PromptStyle::completion}) {
    if (to_string(style) == name) return style;
  }
  return std::nullopt;
}

std::optional<ScoreMethod> parse_score_method(std::string_view name) {
  for (auto m : {ScoreMethod::echo, ScoreMethod::prompt_logprobs, ScoreMethod::generate_match,
                 ScoreMethod::chat_match, ScoreMethod::none}) {
    if (to_string(m) == name) return m;
  }
  return std::nullopt;
}

struct OpenAIBackend::Impl {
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

  explicit Impl(OpenAIOptions o)
      : options(std::move(o)),
        url(parse_base_url(options.base_url)),
        slots(options.max_concurrent_requests) {
    const std::string host = url.scheme_host_port.substr(url.scheme_host_port.find("://") + 3);
    loopback = host.rfind("127.", 0) == 0 || host.rfind("localhost", 0) == 0 ||
               host.rfind("[::1]", 0) == 0;
  }

  // Removes the API key, the URL's secrets (a server may echo the request's URL) and anything
  // shaped like an OpenAI key from text shown to the user.
  std::string scrub(std::string text) const {
    for (const std::string* secret : {&url.query, &url.password}) {
      if (secret->size() < 4) continue;
      for (auto pos = text.find(*secret); pos != std::string::npos; pos = text.find(*secret, pos)) {
        text.replace(pos, secret->size(), "[redacted]");
      }
    }
    text = redact_urls(text);
    if (!options.api_key.empty()) {
      for (auto pos = text.find(options.api_key); pos != std::string::npos;
           pos = text.find(options.api_key, pos)) {
        text.replace(pos, options.api_key.size(), "[redacted]");
      }
    }
    for (auto pos = text.find("sk-"); pos != std::string::npos; pos = text.find("sk-", pos + 1)) {
      auto end = pos;
      while (end < text.size() && !std::isspace(static_cast<unsigned char>(text[end])) &&
             text[end] != '"' && text[end] != '\'' && text[end] != ',' && text[end] != '.') {
        ++end;
      }
      if (end - pos > 6) text.replace(pos, end - pos, "[redacted]");
    }
    return text;
  }

  std::unique_ptr<httplib::Client> acquire_client() {
    {
      std::lock_guard lock(pool_mutex);
      if (!idle_clients.empty()) {
        auto c = std::move(idle_clients.back());
        idle_clients.pop_back();
        return c;
      }
    }
    auto c = std::make_unique<httplib::Client>(url.scheme_host_port);
    const auto to_us = [](double s) {
      return std::chrono::microseconds(static_cast<long long>(s * 1e6));
    };
    c->set_connection_timeout(to_us(options.connect_timeout_s));
    c->set_read_timeout(to_us(options.read_timeout_s));
    c->set_write_timeout(to_us(std::max(options.read_timeout_s, options.connect_timeout_s)));
    c->set_keep_alive(true);
    if (!url.user.empty() || !url.password.empty()) c->set_basic_auth(url.user, url.password);
    // On loopback, compressing the (large) echo answers costs more than it saves.
    if (loopback) c->set_decompress(false);
    return c;
  }

  void release_client(std::unique_ptr<httplib::Client> c) {
    std::lock_guard lock(pool_mutex);
    idle_clients.push_back(std::move(c));
  }

  void sleep_for(double seconds) {
    const std::chrono::duration<double> d(seconds);
    if (options.sleep) {
      options.sleep(d);
    } else {
      std::this_thread::sleep_for(d);
    }
  }

  double backoff(int retry) {
    const double base =
        std::min(options.backoff_max_s, options.backoff_initial_s * std::pow(2.0, retry));
    std::lock_guard lock(rng_mutex);
    // Jitter in [0.5, 1] x base so that many threads do not retry in step.
    return base * std::uniform_real_distribution<double>(0.5, 1.0)(rng);
  }

  // POSTs JSON to base_url + path with retries; the error kinds are the documented ones.
  // `unsupported_message`, when non-empty, turns a status that means "not supported" into an
  // `unsupported` error with that text.
  // `server_said`, when given, receives the server's message of the last HTTP error answer.
  LlmResult<Reply> post(const std::string& path, const json& body,
                        const std::string& unsupported_message = "",
                        std::string* server_said = nullptr) {
    const std::string target = url.target(path);
    const std::string where = "POST " + url.shown(path);
    const std::string payload = dump(body);
    httplib::Headers headers = {{"Accept", "application/json"}};
    if (!options.api_key.empty()) headers.emplace("Authorization", "Bearer " + options.api_key);

    LlmError last{ErrorKind::connection, "", 0, 0};
    double waited = 0;
    for (int attempt = 0; attempt <= options.max_retries; ++attempt) {
      std::optional<double> retry_after;
      bool retry = true;
      {
        slots.acquire();
        auto client = acquire_client();
        const auto start = Clock::now();
        auto res = client->Post(target, headers, payload, "application/json");
        const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
        slots.release();
        last.attempts = attempt + 1;
        if (!res) {
          const auto err = res.error();
          const bool timed_out = err == httplib::Error::ConnectionTimeout ||
                                 ((err == httplib::Error::Read || err == httplib::Error::Unknown) &&
                                  elapsed >= 0.8 * options.read_timeout_s);
          last.kind = timed_out ? ErrorKind::timeout : ErrorKind::connection;
          last.http_status = 0;
          last.message = where + ": " +
                         (timed_out ? fmt::format("no answer within {} s",
                                                  err == httplib::Error::ConnectionTimeout
                                                      ? options.connect_timeout_s
                                                      : options.read_timeout_s)
                                    : "connection failed (" + httplib::to_string(err) + ")");
          // A client whose connection failed is not reused.
        } else {
          const int status = res->status;
          last.http_status = status;
          if (status >= 200 && status < 300) {
            json parsed = json::parse(res->body, nullptr, false);
            if (!parsed.is_discarded() && parsed.is_object()) {
              release_client(std::move(client));
              return Reply{std::move(parsed), elapsed, attempt + 1, waited};
            }
            last.kind = ErrorKind::parse;
            last.message = where + ": HTTP " + std::to_string(status) +
                           " with a body that is not a JSON object (\"" +
                           scrub(res->body.substr(0, 80)) + "\")";
          } else {
            const std::string message = scrub(server_message(res->body));
            if (server_said) *server_said = message;
            if (!unsupported_message.empty() && is_unsupported_status(status)) {
              release_client(std::move(client));
              return llm_fail(ErrorKind::unsupported,
                              unsupported_message + " (" + where + ": HTTP " +
                                  std::to_string(status) + ": " + message + ")",
                              status, attempt + 1);
            }
            last.kind = ErrorKind::http;
            last.message = where + ": HTTP " + std::to_string(status) + ": " + message;
            retry = is_retryable_status(status);
            if (status == 429 || status == 503) retry_after = parse_retry_after(*res);
          }
          release_client(std::move(client));
        }
      }
      if (!retry || attempt == options.max_retries) break;
      const double delay =
          retry_after ? std::min(*retry_after, options.retry_after_max_s) : backoff(attempt);
      sleep_for(delay);
      waited += delay;
    }
    last.retry_wait_s = waited;
    if (last.attempts > 1) {
      last.message += " (after " + std::to_string(last.attempts) + " attempts)";
    }
    return Unexpected<LlmError>{last};
  }

  static std::int64_t usage(const json& body, const char* field, std::int64_t fallback) {
    if (body.contains("usage") && body["usage"].is_object() && body["usage"].contains(field) &&
        body["usage"][field].is_number_integer()) {
      return body["usage"][field].get<std::int64_t>();
    }
    return fallback;
  }

  // choices sorted by their index field (servers may answer out of order).
  static LlmResult<std::vector<json>> choices(const json& body, std::size_t expected,
                                              const std::string& where) {
    if (!body.contains("choices") || !body["choices"].is_array()) {
      return llm_fail(ErrorKind::parse, where + ": answer has no \"choices\" array");
    }
    std::vector<json> out(body["choices"].begin(), body["choices"].end());
    if (out.size() != expected) {
      return llm_fail(ErrorKind::parse, where + ": expected " + std::to_string(expected) +
                                            " choices, got " + std::to_string(out.size()));
    }
    std::stable_sort(out.begin(), out.end(), [](const json& a, const json& b) {
      const auto ia = a.contains("index") && a["index"].is_number() ? a["index"].get<long>() : 0;
      const auto ib = b.contains("index") && b["index"].is_number() ? b["index"].get<long>() : 0;
      return ia < ib;
    });
    return out;
  }

  // Sends the request in the form that prompt_style picks; in auto, a model that answers the
  // completion form as a chat-only model does is asked again in the chat form, and every later
  // request of this backend goes to chat directly.
  LlmResult<GenerateResponse> generate(const GenerateRequest& r) {
    bool chat = false;
    switch (options.prompt_style) {
      case PromptStyle::chat:
        chat = true;
        break;
      case PromptStyle::completion:
        chat = false;
        break;
      case PromptStyle::automatic:
        chat = r.prompt.empty() || chat_only.load(std::memory_order_relaxed);
        break;
    }
    if (chat || options.prompt_style != PromptStyle::automatic)
      return generate_as(r, chat, nullptr);
    std::string said;
    auto completion = generate_as(r, false, &said);
    if (completion || completion.error().kind != ErrorKind::http ||
        !is_chat_only_answer(completion.error().http_status, said)) {
      return completion;
    }
    auto answer = generate_as(r, true, nullptr);
    if (!answer) {
      LlmError error = answer.error();
      error.message += " (asked in the chat form after " + url.shown("/completions") +
                       " answered HTTP " + std::to_string(completion.error().http_status) + ": " +
                       said + ")";
      return Unexpected<LlmError>{std::move(error)};
    }
    chat_only.store(true, std::memory_order_relaxed);
    return answer;
  }

  // True when an HTTP error answer to the completion form says that the model or server serves
  // chat only: OpenAI's 404 "This is a chat model and not supported in the v1/completions
  // endpoint", a server without the endpoint (404, 405, 501), or a 400/422 naming chat.
  static bool is_chat_only_answer(int status, const std::string& message) {
    if (status == 404 || status == 405 || status == 501) return true;
    if (status != 400 && status != 422) return false;
    return normalise_for_match(message).find("chat") != std::string::npos;
  }

  LlmResult<GenerateResponse> generate_as(const GenerateRequest& r, bool chat,
                                          std::string* server_said) {
    json body = {{"model", options.model},
                 {"temperature", r.temperature},
                 {"max_tokens", r.max_tokens},
                 {"n", r.n}};
    if (!r.stop.empty()) body["stop"] = r.stop;
    if (r.seed) body["seed"] = *r.seed;
    std::string path;
    if (chat) {
      json messages = json::array();
      for (const auto& m : r.messages.empty() ? chat_from_prompt(r.prompt) : r.messages) {
        messages.push_back({{"role", m.role}, {"content", m.content}});
      }
      body["messages"] = std::move(messages);
      path = "/chat/completions";
    } else {
      body["prompt"] = prompt_text(r);
      path = "/completions";
    }
    auto reply = post(path, body, "", server_said);
    if (!reply) return Unexpected<LlmError>{reply.error()};
    const std::string where = url.shown(path);
    auto list = choices(reply->body, static_cast<std::size_t>(r.n), where);
    if (!list) return Unexpected<LlmError>{list.error()};
    GenerateResponse out;
    for (const auto& c : *list) {
      std::string text;
      if (chat) {
        if (!c.contains("message") || !c["message"].is_object()) {
          return llm_fail(ErrorKind::parse, where + ": a choice has no \"message\"");
        }
        const auto& content = c["message"].value("content", json());
        if (!content.is_string() && !content.is_null()) {
          return llm_fail(ErrorKind::parse, where + ": a message's content is not text");
        }
        if (content.is_string()) text = content.get<std::string>();
      } else {
        if (!c.contains("text") || !c["text"].is_string()) {
          return llm_fail(ErrorKind::parse, where + ": a choice has no \"text\"");
        }
        text = c["text"].get<std::string>();
      }
      out.texts.push_back(std::move(text));
      const auto& finish = c.value("finish_reason", json());
      out.finish_reasons.push_back(finish.is_string() ? finish.get<std::string>() : "");
    }
    std::int64_t approx_out = 0;
    for (const auto& t : out.texts) approx_out += count_tokens(t);
    out.stats.tokens_in = usage(reply->body, "prompt_tokens", count_prompt_tokens(r));
    out.stats.tokens_out = usage(reply->body, "completion_tokens", approx_out);
    out.stats.latency_s = reply->latency_s;
    out.stats.latency_source = LatencySource::live;
    out.stats.attempts = reply->attempts;
    out.stats.retry_wait_s = reply->retry_wait_s;
    return out;
  }

  std::string cannot_score() const {
    return "this server cannot score continuations: " + url.normalised + " with model '" +
           options.model + "' does not return prompt log-probabilities for score=" +
           std::string(to_string(options.score_method)) +
           "; try score=prompt_logprobs (vLLM) or the lossy score=generate_match / chat_match "
           "(docs/llm-backends.md)";
  }

  // Sum of the log-probabilities of the last tokens whose texts cover `candidate_chars` code
  // points: walking back from the end of the text, as SayCan does.
  static std::pair<double, int> walk_back(const std::vector<std::string>& tokens,
                                          const std::vector<std::optional<double>>& logprobs,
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

  LlmResult<ScoreResponse> score_echo(const ScoreRequest& r) {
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

  LlmResult<std::pair<double, int>> from_echo(const json& c, std::size_t prompt_chars,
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

  LlmResult<std::pair<double, int>> from_prompt_logprobs(const json& c,
                                                         const std::string& candidate) {
    if (!c.contains("prompt_logprobs") || !c["prompt_logprobs"].is_array()) {
      return llm_fail(ErrorKind::unsupported,
                      cannot_score() + " (no prompt_logprobs in the answer)");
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
        return llm_fail(ErrorKind::parse,
                        url.shown("/completions") + ": malformed prompt_logprobs");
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
      if (!chosen->is_object() || !chosen->contains("logprob") ||
          !(*chosen)["logprob"].is_number()) {
        return llm_fail(ErrorKind::parse,
                        url.shown("/completions") + ": prompt_logprobs entry has no logprob");
      }
      logprobs.emplace_back((*chosen)["logprob"].get<double>());
      const auto& decoded = chosen->value("decoded_token", json());
      tokens.push_back(decoded.is_string() ? decoded.get<std::string>() : "");
    }
    return walk_back(tokens, logprobs, utf8_length(candidate));
  }

  LlmResult<ScoreResponse> score_match(const ScoreRequest& r) {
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
};

OpenAIBackend::OpenAIBackend(OpenAIOptions options) {
  if (options.model.empty()) throw std::invalid_argument("openai backend: no model name");
  if (options.max_concurrent_requests < 1) {
    throw std::invalid_argument("openai backend: concurrency must be >= 1");
  }
  if (options.max_retries < 0) throw std::invalid_argument("openai backend: retries must be >= 0");
  if (options.score_batch < 1)
    throw std::invalid_argument("openai backend: score_batch must be >= 1");
  for (double t : {options.connect_timeout_s, options.read_timeout_s}) {
    if (!(t > 0) || !std::isfinite(t)) {
      throw std::invalid_argument("openai backend: timeouts must be > 0 seconds");
    }
  }
  for (double t : {options.backoff_initial_s, options.backoff_max_s, options.retry_after_max_s}) {
    if (!(t >= 0) || !std::isfinite(t)) {
      throw std::invalid_argument("openai backend: backoff times must be >= 0 seconds");
    }
  }
  impl_ = std::make_unique<Impl>(std::move(options));
}

OpenAIBackend::~OpenAIBackend() = default;
OpenAIBackend::OpenAIBackend(OpenAIBackend&&) noexcept = default;
OpenAIBackend& OpenAIBackend::operator=(OpenAIBackend&&) noexcept = default;

LlmResult<GenerateResponse> OpenAIBackend::generate(const GenerateRequest& request) {
  validate(request);
  return impl_->generate(request);
}

LlmResult<ScoreResponse> OpenAIBackend::score(const ScoreRequest& request) {
  validate(request);
  switch (impl_->options.score_method) {
    case ScoreMethod::echo:
    case ScoreMethod::prompt_logprobs:
      return impl_->score_echo(request);
    case ScoreMethod::generate_match:
    case ScoreMethod::chat_match:
      return impl_->score_match(request);
    case ScoreMethod::none:
      break;
  }
  return llm_fail(ErrorKind::unsupported, "openai backend at " + impl_->url.normalised +
                                              ": scoring is switched off (score=none)");
}

Capabilities OpenAIBackend::capabilities() const {
  const auto m = impl_->options.score_method;
  return {true, true, m != ScoreMethod::none,
          m == ScoreMethod::echo || m == ScoreMethod::prompt_logprobs};
}

ModelIdentity OpenAIBackend::identity() const {
  return {"openai",
          impl_->url.normalised,
          impl_->options.model,
          {{"prompt_style", std::string(to_string(impl_->options.prompt_style))},
           {"score_method", std::string(to_string(impl_->options.score_method))}},
          std::string(kVersion)};
}

void register_openai_backend(LanguageModelRegistry& registry) {
  registry.register_backend(
      "openai", "any OpenAI-compatible HTTP server (OpenAI, vLLM, llama.cpp, Ollama, serve)",
      [](const BackendSpec& spec) -> std::unique_ptr<LanguageModel> {
        SpecOptions o(spec);
        OpenAIOptions options;
        options.model = o.require_string("model", "--model NAME or openai:model=NAME");
        options.base_url = o.get_string("base_url", options.base_url);
        const auto key_env = o.find("api_key_env");
        const std::string var = key_env.value_or("OPENAI_API_KEY");
        if (const char* key = std::getenv(var.c_str())) {
          options.api_key = key;
        } else if (key_env) {
          throw std::invalid_argument("openai backend: environment variable " + var +
                                      " (api_key_env) is not set");
        }
        options.connect_timeout_s = o.get_double("connect_timeout", options.connect_timeout_s);
        options.read_timeout_s = o.get_double("read_timeout", options.read_timeout_s);
        options.max_retries = static_cast<int>(o.get_int("retries", options.max_retries));
        options.backoff_initial_s = o.get_double("backoff", options.backoff_initial_s);
        options.backoff_max_s = o.get_double("backoff_max", options.backoff_max_s);
        options.retry_after_max_s = o.get_double("retry_after_max", options.retry_after_max_s);
        options.max_concurrent_requests =
            static_cast<int>(o.get_int("concurrency", options.max_concurrent_requests));
        const std::string method = o.get_string("score", "echo");
        const auto parsed = parse_score_method(method);
        if (!parsed) {
          throw std::invalid_argument("openai backend: score=" + method +
                                      " is not one of echo, prompt_logprobs, generate_match, "
                                      "chat_match, none");
        }
        options.score_method = *parsed;
        options.score_batch = static_cast<int>(o.get_int("score_batch", options.score_batch));
        const std::string style = o.get_string("prompt_style", "auto");
        const auto parsed_style = parse_prompt_style(style);
        if (!parsed_style) {
          throw std::invalid_argument("openai backend: prompt_style=" + style +
                                      " is not one of auto, chat, completion");
        }
        options.prompt_style = *parsed_style;
        o.finish();
        return std::make_unique<OpenAIBackend>(std::move(options));
      });
}

}  // namespace lipbench::llm
