// The responses as the cache stores them: JSON text written and read back, and short
// descriptions of requests for error messages.

#include "llm_cache/cache_internal.h"

#include <charconv>
#include <chrono>
#include <cmath>
#include <cstring>
#include <ctime>

namespace lipbench::llm::cache_detail {

// Serialises JSON with invalid UTF-8 replaced rather than throwing: prompts are the caller's
// bytes, and a key must always be computable.
std::string dump(const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); }

std::string utc_now() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

json number_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

std::string response_json(const GenerateResponse& r) {
  return dump({{"texts", r.texts}, {"finish_reasons", r.finish_reasons}});
}

std::string response_json(const ScoreResponse& r) {
  json logprobs = json::array();
  for (double v : r.logprobs) logprobs.push_back(number_or_null(v));
  return dump({{"logprobs", logprobs}, {"candidate_tokens", r.candidate_tokens}});
}

// Decodes a recorded response; the error text says what is wrong with it.
Result<GenerateResponse> decode_generate(const std::string& text) {
  const json j = json::parse(text, nullptr, false);
  if (!j.is_object() || !j.contains("texts") || !j["texts"].is_array()) {
    return fail("generate response has no \"texts\" array");
  }
  GenerateResponse r;
  for (const auto& t : j["texts"]) {
    if (!t.is_string()) return fail("generate response: a text is not a string");
    r.texts.push_back(t.get<std::string>());
  }
  if (j.contains("finish_reasons") && j["finish_reasons"].is_array()) {
    for (const auto& f : j["finish_reasons"])
      r.finish_reasons.push_back(f.is_string() ? f.get<std::string>() : "");
  }
  r.finish_reasons.resize(r.texts.size());
  return r;
}

// Parses `[v,v,...]` at `p` (after the opening bracket's position) with `item` reading one value;
// false when the text is not exactly that.
template <typename F>
bool parse_list(const char*& p, const char* end, F&& item) {
  if (p == end || *p != '[') return false;
  ++p;
  if (p != end && *p == ']') {
    ++p;
    return true;
  }
  while (p != end) {
    if (!item(p, end)) return false;
    if (p == end) return false;
    if (*p == ']') {
      ++p;
      return true;
    }
    if (*p != ',') return false;
    ++p;
  }
  return false;
}

bool consume(const char*& p, const char* end, std::string_view literal) {
  if (static_cast<std::size_t>(end - p) < literal.size() ||
      std::string_view(p, literal.size()) != literal) {
    return false;
  }
  p += literal.size();
  return true;
}

// The score response exactly as response_json writes it, read without a JSON DOM (a cache hit
// of 200 candidates is dominated by parsing otherwise). nullopt when the text has another form.
std::optional<ScoreResponse> decode_score_fast(const std::string& text) {
  ScoreResponse r;
  const char* p = text.data();
  const char* end = p + text.size();
  auto read_int = [&](const char*& q, const char* e) {
    int v = 0;
    const auto res = std::from_chars(q, e, v);
    if (res.ec != std::errc()) return false;
    r.candidate_tokens.push_back(v);
    q = res.ptr;
    return true;
  };
  auto read_double = [&](const char*& q, const char* e) {
    if (consume(q, e, "null")) {
      r.logprobs.push_back(-std::numeric_limits<double>::infinity());
      return true;
    }
    double v = 0;
    const auto res = std::from_chars(q, e, v);
    if (res.ec != std::errc()) return false;
    r.logprobs.push_back(v);
    q = res.ptr;
    return true;
  };
  if (!consume(p, end, R"({"candidate_tokens":)") || !parse_list(p, end, read_int) ||
      !consume(p, end, R"(,"logprobs":)") || !parse_list(p, end, read_double) ||
      !consume(p, end, "}") || p != end || r.candidate_tokens.size() != r.logprobs.size()) {
    return std::nullopt;
  }
  return r;
}

Result<ScoreResponse> decode_score(const std::string& text) {
  if (auto fast = decode_score_fast(text)) return std::move(*fast);
  const json j = json::parse(text, nullptr, false);
  if (!j.is_object() || !j.contains("logprobs") || !j["logprobs"].is_array()) {
    return fail("score response has no \"logprobs\" array");
  }
  ScoreResponse r;
  for (const auto& v : j["logprobs"]) {
    if (v.is_null()) {
      r.logprobs.push_back(-std::numeric_limits<double>::infinity());
    } else if (v.is_number()) {
      r.logprobs.push_back(v.get<double>());
    } else {
      return fail("score response: a log-probability is not a number");
    }
  }
  if (j.contains("candidate_tokens") && j["candidate_tokens"].is_array()) {
    for (const auto& v : j["candidate_tokens"])
      r.candidate_tokens.push_back(v.is_number_integer() ? v.get<int>() : 0);
  }
  r.candidate_tokens.resize(r.logprobs.size());
  return r;
}

Result<Ok> check_response(std::string_view operation, const std::string& text) {
  if (operation == "generate") {
    auto r = decode_generate(text);
    if (!r) return Unexpected<Error>{r.error()};
  } else if (operation == "score") {
    auto r = decode_score(text);
    if (!r) return Unexpected<Error>{r.error()};
  } else {
    return fail("unknown operation '" + std::string(operation) + "'");
  }
  return Ok{};
}

std::string shorten(std::string_view text, std::size_t max) {
  std::string s(text.substr(0, max));
  for (char& c : s) {
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  }
  if (text.size() > max) s += "...";
  return s;
}

// A one-line description of a request for error messages.
std::string describe(const ModelIdentity& id, const GenerateRequest& r) {
  std::string s = "generate request to " + id.kind + " model '" + id.model + "'";
  if (!id.base_url.empty()) s += " at " + id.base_url;
  if (r.is_chat()) {
    s += " (" + std::to_string(r.messages.size()) + " chat messages, last \"" +
         shorten(r.messages.back().content) + "\"";
  } else {
    s += " (prompt \"" + shorten(r.prompt) + "\"";
  }
  s += ", sample " + std::to_string(r.sample_index) + ")";
  return s;
}

std::string describe(const ModelIdentity& id, const ScoreRequest& r) {
  std::string s = "score request to " + id.kind + " model '" + id.model + "'";
  if (!id.base_url.empty()) s += " at " + id.base_url;
  s += " (prompt ending \"" +
       shorten(r.prompt.size() > 60 ? std::string_view(r.prompt).substr(r.prompt.size() - 60)
                                    : std::string_view(r.prompt)) +
       "\", " + std::to_string(r.candidates.size()) + " candidates)";
  return s;
}

}  // namespace lipbench::llm::cache_detail
