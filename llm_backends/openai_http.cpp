#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <thread>

#include "llm/backend_factory.h"
#include "llm_backends/openai_internal.h"
#include "util/durations.h"

namespace lipbench::llm {

namespace openai_detail {

std::string dump(const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); }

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

bool is_unsupported_status(int status) {
  return status == 400 || status == 404 || status == 405 || status == 422 || status == 501;
}

}  // namespace openai_detail

using namespace openai_detail;

OpenAIBackend::Impl::Impl(OpenAIOptions o)
    : options(std::move(o)),
      url(parse_base_url(options.base_url)),
      slots(options.max_concurrent_requests) {
  const std::string host = url.scheme_host_port.substr(url.scheme_host_port.find("://") + 3);
  loopback =
      host.rfind("127.", 0) == 0 || host.rfind("localhost", 0) == 0 || host.rfind("[::1]", 0) == 0;
}

std::string OpenAIBackend::Impl::scrub(std::string text) const {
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

std::unique_ptr<httplib::Client> OpenAIBackend::Impl::acquire_client() {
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
  // httplib writes a request's headers and its body separately: without TCP_NODELAY the body
  // waits for the server's delayed ACK (about 40 ms on Linux), on every request.
  c->set_tcp_nodelay(true);
  if (!url.user.empty() || !url.password.empty()) c->set_basic_auth(url.user, url.password);
  // On loopback, compressing the (large) echo answers costs more than it saves.
  if (loopback) c->set_decompress(false);
  return c;
}

void OpenAIBackend::Impl::release_client(std::unique_ptr<httplib::Client> c) {
  std::lock_guard lock(pool_mutex);
  idle_clients.push_back(std::move(c));
}

void OpenAIBackend::Impl::sleep_for(double seconds) {
  const std::chrono::duration<double> d(seconds);
  if (options.sleep) {
    options.sleep(d);
  } else {
    std::this_thread::sleep_for(d);
  }
}

double OpenAIBackend::Impl::backoff(int retry) {
  const double base =
      std::min(options.backoff_max_s, options.backoff_initial_s * std::pow(2.0, retry));
  std::lock_guard lock(rng_mutex);
  // Jitter in [0.5, 1] x base so that many threads do not retry in step.
  return base * std::uniform_real_distribution<double>(0.5, 1.0)(rng);
}

LlmResult<Reply> OpenAIBackend::Impl::post(const std::string& path, const json& body,
                                           const std::string& unsupported_message,
                                           std::string* server_said) {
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
                       (timed_out ? "no answer within " +
                                        format_seconds(err == httplib::Error::ConnectionTimeout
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

std::int64_t OpenAIBackend::Impl::usage(const json& body, const char* field,
                                        std::int64_t fallback) {
  if (body.contains("usage") && body["usage"].is_object() && body["usage"].contains(field) &&
      body["usage"][field].is_number_integer()) {
    return body["usage"][field].get<std::int64_t>();
  }
  return fallback;
}

LlmResult<std::vector<json>> OpenAIBackend::Impl::choices(const json& body, std::size_t expected,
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

}  // namespace lipbench::llm
