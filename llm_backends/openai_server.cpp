#include "llm_backends/openai_server.h"

#include <httplib.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <ctime>
#include <mutex>
#include <stdexcept>
#include <thread>

#include <nlohmann/json.hpp>

#include "llm/token_counter.h"

namespace lipbench::llm {
namespace {

using nlohmann::json;

// A malformed client request: answered with HTTP 400 (or the given status).
struct BadRequest {
  int status;
  std::string message;
};

std::string dump(const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); }

void send_error(httplib::Response& res, int status, const std::string& message) {
  const char* type = status == 404   ? "not_found_error"
                     : status >= 500 ? "server_error"
                                     : "invalid_request_error";
  res.status = status;
  res.set_content(
      dump({{"error",
             {{"message", message}, {"type", type}, {"param", nullptr}, {"code", nullptr}}}}),
      "application/json");
}

int status_of(const LlmError& e) {
  switch (e.kind) {
    case ErrorKind::invalid_request:
    case ErrorKind::unsupported:
      return 400;
    case ErrorKind::cache_miss:
      return 404;
    case ErrorKind::http:
    case ErrorKind::timeout:
    case ErrorKind::connection:
      return 503;
    case ErrorKind::parse:
    case ErrorKind::cache:
      return 500;
  }
  return 500;
}

// Typed access to request fields.
template <typename T>
T field(const json& body, const char* name, T fallback) {
  if (!body.contains(name) || body[name].is_null()) return fallback;
  const json& v = body[name];
  if constexpr (std::is_same_v<T, bool>) {
    if (!v.is_boolean()) throw BadRequest{400, std::string("'") + name + "' must be a boolean"};
    return v.get<bool>();
  } else if constexpr (std::is_integral_v<T>) {
    if (!v.is_number_integer())
      throw BadRequest{400, std::string("'") + name + "' must be an integer"};
    return v.get<T>();
  } else if constexpr (std::is_floating_point_v<T>) {
    if (!v.is_number()) throw BadRequest{400, std::string("'") + name + "' must be a number"};
    return v.get<T>();
  } else {
    if (!v.is_string()) throw BadRequest{400, std::string("'") + name + "' must be a string"};
    return v.get<T>();
  }
}

std::vector<std::string> stop_sequences(const json& body) {
  if (!body.contains("stop") || body["stop"].is_null()) return {};
  const json& s = body["stop"];
  if (s.is_string()) return {s.get<std::string>()};
  if (!s.is_array()) throw BadRequest{400, "'stop' must be a string or an array of strings"};
  std::vector<std::string> out;
  for (const auto& v : s) {
    if (!v.is_string()) throw BadRequest{400, "'stop' must be a string or an array of strings"};
    out.push_back(v.get<std::string>());
  }
  return out;
}

// Where the prompt ends in the texts of one echo request. When the shortest text is a prefix of
// every other, it is the prompt (the openai backend sends it so when the candidates share their
// first character); otherwise the prompt is the longest common prefix, never inside a UTF-8
// sequence. A single text is a candidate of the empty prompt.
std::size_t split_point(const std::vector<std::string>& texts) {
  if (texts.size() < 2) return 0;
  const std::string* shortest = &texts.front();
  for (const auto& t : texts) {
    if (t.size() < shortest->size()) shortest = &t;
  }
  std::size_t common = shortest->size();
  for (const auto& t : texts) {
    std::size_t i = 0;
    while (i < common && t[i] == (*shortest)[i]) ++i;
    common = i;
  }
  if (common == shortest->size()) return common;
  while (common > 0 && (static_cast<unsigned char>((*shortest)[common]) & 0xC0) == 0x80) --common;
  return common;
}

}  // namespace

struct OpenAIServer::Impl {
  LanguageModel& model;
  ServerOptions options;
  std::string name;
  httplib::Server server;
  std::thread thread;
  std::mutex mutex;
  int port = 0;
  std::atomic<long long> next_id{1};

  Impl(LanguageModel& m, ServerOptions o) : model(m), options(std::move(o)) {
    name = options.model_name;
    if (name.empty()) {
      const auto id = model.identity();
      name = id.model.empty() ? id.kind : id.model;
    }
  }

  std::string id(const char* prefix) { return prefix + std::to_string(next_id++); }

  void check_model(const json& body) const {
    if (!body.contains("model") || body["model"].is_null()) return;
    if (!body["model"].is_string()) throw BadRequest{400, "'model' must be a string"};
    if (body["model"].get<std::string>() != name) {
      throw BadRequest{404, "The model '" + body["model"].get<std::string>() +
                                "' does not exist; this server serves '" + name + "'"};
    }
  }

  static json parse_body(const httplib::Request& req) {
    json body = json::parse(req.body, nullptr, false);
    if (body.is_discarded() || !body.is_object()) {
      throw BadRequest{400, "the request body is not a JSON object"};
    }
    if (field<bool>(body, "stream", false)) {
      throw BadRequest{400, "streaming is not supported by this server"};
    }
    return body;
  }

  json models() const {
    return {{"object", "list"},
            {"data",
             json::array(
                 {{{"id", name}, {"object", "model"}, {"created", 0}, {"owned_by", "lipbench"}}})}};
  }

  // echo + logprobs + max_tokens 0: per-token log-probabilities of each prompt.
  json score_prompts(const std::vector<std::string>& texts, int top_logprobs,
                     std::int64_t& prompt_tokens) {
    const std::size_t cut = split_point(texts);
    ScoreRequest sr;
    sr.prompt = texts.front().substr(0, cut);
    for (const auto& t : texts) sr.candidates.push_back(t.substr(cut));
    auto scored = model.score(sr);
    if (!scored) throw scored.error();
    if (scored->logprobs.size() != texts.size()) {
      throw LlmError{ErrorKind::parse, "the model returned the wrong number of scores"};
    }
    json choices = json::array();
    for (std::size_t i = 0; i < texts.size(); ++i) {
      const std::string& text = texts[i];
      // Prompt and candidate are tokenized apart, so that no token straddles the split and
      // clients that sum tokens from the prompt's length on and those that sum every token
      // touching the candidate agree.
      auto spans = approximate_tokens(std::string_view(text).substr(0, cut));
      for (auto s : approximate_tokens(std::string_view(text).substr(cut))) {
        s.offset += cut;
        spans.push_back(s);
      }
      prompt_tokens += static_cast<std::int64_t>(spans.size());
      std::size_t in_candidate = 0;
      for (const auto& s : spans) in_candidate += s.offset + s.length > cut ? 1 : 0;
      double logprob = scored->logprobs[i];
      // JSON has no infinity: an impossible continuation is a very large negative number.
      if (!std::isfinite(logprob)) logprob = -1e30;
      const double per_token = in_candidate ? logprob / static_cast<double>(in_candidate) : 0.0;
      json tokens = json::array(), token_logprobs = json::array(), offsets = json::array(),
           tops = json::array();
      std::size_t chars = 0, consumed = 0;
      for (std::size_t k = 0; k < spans.size(); ++k) {
        const auto& s = spans[k];
        chars += utf8_length(std::string_view(text).substr(consumed, s.offset - consumed));
        consumed = s.offset;
        const std::string piece = text.substr(s.offset, s.length);
        tokens.push_back(piece);
        offsets.push_back(chars);
        json value = k == 0 ? json(nullptr) : json(s.offset + s.length > cut ? per_token : 0.0);
        token_logprobs.push_back(value);
        tops.push_back(k == 0 ? json(nullptr) : json{{piece, value}});
      }
      json lp = {{"tokens", tokens}, {"token_logprobs", token_logprobs}, {"text_offset", offsets}};
      lp["top_logprobs"] = top_logprobs > 0 ? tops : json(nullptr);
      choices.push_back(
          {{"index", i}, {"text", text}, {"logprobs", lp}, {"finish_reason", "length"}});
    }
    return choices;
  }

  json completions(const json& body) {
    check_model(body);
    std::vector<std::string> prompts;
    if (!body.contains("prompt")) throw BadRequest{400, "'prompt' is required"};
    const json& p = body["prompt"];
    if (p.is_string()) {
      prompts.push_back(p.get<std::string>());
    } else if (p.is_array() && !p.empty()) {
      for (const auto& v : p) {
        if (!v.is_string()) {
          throw BadRequest{400,
                           "'prompt' must be a string or an array of strings (token ids are "
                           "not supported)"};
        }
        prompts.push_back(v.get<std::string>());
      }
    } else {
      throw BadRequest{400, "'prompt' must be a string or a non-empty array of strings"};
    }
    const int max_tokens = field<int>(body, "max_tokens", 16);
    const bool echo = field<bool>(body, "echo", false);
    const bool want_logprobs = body.contains("logprobs") && !body["logprobs"].is_null();
    const int logprobs = field<int>(body, "logprobs", 0);
    const int n = field<int>(body, "n", 1);
    if (max_tokens < 0) throw BadRequest{400, "'max_tokens' must be >= 0"};
    if (n < 1) throw BadRequest{400, "'n' must be >= 1"};
    if (logprobs < 0) throw BadRequest{400, "'logprobs' must be >= 0"};

    json out = {{"id", id("cmpl-lipbench-")},
                {"object", "text_completion"},
                {"created", static_cast<long long>(std::time(nullptr))},
                {"model", name}};
    std::int64_t tokens_in = 0, tokens_out = 0;
    json choices = json::array();
    if (max_tokens == 0) {
      if (want_logprobs && !echo) {
        throw BadRequest{400, "'logprobs' with max_tokens 0 needs 'echo': true"};
      }
      if (want_logprobs) {
        choices = score_prompts(prompts, logprobs, tokens_in);
      } else {
        for (std::size_t i = 0; i < prompts.size(); ++i) {
          tokens_in += count_tokens(prompts[i]);
          for (int j = 0; j < n; ++j) {
            choices.push_back({{"index", i * n + j},
                               {"text", echo ? prompts[i] : ""},
                               {"logprobs", nullptr},
                               {"finish_reason", "length"}});
          }
        }
      }
    } else {
      if (want_logprobs) {
        throw BadRequest{400,
                         "this server gives log-probabilities of the prompt only: use "
                         "'echo': true with 'max_tokens': 0"};
      }
      for (std::size_t i = 0; i < prompts.size(); ++i) {
        GenerateRequest g;
        g.prompt = prompts[i];
        g.temperature = field<double>(body, "temperature", 1.0);
        g.max_tokens = max_tokens;
        g.stop = stop_sequences(body);
        if (body.contains("seed") && !body["seed"].is_null()) {
          g.seed = field<std::int64_t>(body, "seed", 0);
        }
        g.n = n;
        validate(g);
        auto r = model.generate(g);
        if (!r) throw r.error();
        tokens_in += r->stats.tokens_in;
        tokens_out += r->stats.tokens_out;
        for (std::size_t j = 0; j < r->texts.size(); ++j) {
          choices.push_back(
              {{"index", i * n + j},
               {"text", echo ? prompts[i] + r->texts[j] : r->texts[j]},
               {"logprobs", nullptr},
               {"finish_reason", j < r->finish_reasons.size() && !r->finish_reasons[j].empty()
                                     ? json(r->finish_reasons[j])
                                     : json("stop")}});
        }
      }
    }
    out["choices"] = std::move(choices);
    out["usage"] = {{"prompt_tokens", tokens_in},
                    {"completion_tokens", tokens_out},
                    {"total_tokens", tokens_in + tokens_out}};
    return out;
  }

  json chat(const json& body) {
    check_model(body);
    if (!body.contains("messages") || !body["messages"].is_array() || body["messages"].empty()) {
      throw BadRequest{400, "'messages' must be a non-empty array"};
    }
    if (field<bool>(body, "logprobs", false)) {
      throw BadRequest{400, "log-probabilities of chat replies are not supported by this server"};
    }
    GenerateRequest g;
    for (const auto& m : body["messages"]) {
      if (!m.is_object() || !m.contains("role") || !m["role"].is_string()) {
        throw BadRequest{400, "each message needs a string 'role'"};
      }
      std::string content;
      const json c = m.value("content", json());
      if (c.is_string()) {
        content = c.get<std::string>();
      } else if (c.is_array()) {
        for (const auto& part : c) {
          if (part.is_object() && part.value("type", "") == "text" && part.contains("text") &&
              part["text"].is_string()) {
            content += part["text"].get<std::string>();
          } else {
            throw BadRequest{400, "only text content parts are supported"};
          }
        }
      } else if (!c.is_null()) {
        throw BadRequest{400, "a message's 'content' must be a string or text parts"};
      }
      g.messages.push_back({m["role"].get<std::string>(), std::move(content)});
    }
    g.temperature = field<double>(body, "temperature", 1.0);
    g.max_tokens = field<int>(body, "max_completion_tokens", field<int>(body, "max_tokens", 512));
    g.stop = stop_sequences(body);
    if (body.contains("seed") && !body["seed"].is_null())
      g.seed = field<std::int64_t>(body, "seed", 0);
    g.n = field<int>(body, "n", 1);
    validate(g);
    auto r = model.generate(g);
    if (!r) throw r.error();
    json choices = json::array();
    for (std::size_t j = 0; j < r->texts.size(); ++j) {
      choices.push_back(
          {{"index", j},
           {"message", {{"role", "assistant"}, {"content", r->texts[j]}}},
           {"logprobs", nullptr},
           {"finish_reason", j < r->finish_reasons.size() && !r->finish_reasons[j].empty()
                                 ? json(r->finish_reasons[j])
                                 : json("stop")}});
    }
    return {{"id", id("chatcmpl-lipbench-")},
            {"object", "chat.completion"},
            {"created", static_cast<long long>(std::time(nullptr))},
            {"model", name},
            {"choices", choices},
            {"usage",
             {{"prompt_tokens", r->stats.tokens_in},
              {"completion_tokens", r->stats.tokens_out},
              {"total_tokens", r->stats.tokens_in + r->stats.tokens_out}}}};
  }

  // OpenAI's answer, status and body verbatim, to a completions request for a chat model.
  static void refuse_as_chat_model(httplib::Response& res) {
    res.status = 404;
    res.set_content(dump({{"error",
                           {{"message",
                             "This is a chat model and not supported in the v1/completions "
                             "endpoint. Did you mean to use v1/chat/completions?"},
                            {"type", "invalid_request_error"},
                            {"param", "model"},
                            {"code", nullptr}}}}),
                    "application/json");
  }

  // Runs a handler and turns every failure into an OpenAI-style error answer.
  template <typename F>
  void handle(httplib::Response& res, F&& f) {
    try {
      res.set_content(dump(f()), "application/json");
      res.status = 200;
    } catch (const BadRequest& e) {
      send_error(res, e.status, e.message);
    } catch (const LlmError& e) {
      send_error(res, status_of(e), e.message);
    } catch (const std::invalid_argument& e) {
      send_error(res, 400, e.what());
    } catch (const std::exception& e) {
      send_error(res, 500, std::string("internal error: ") + e.what());
    }
  }

  void routes() {
    // Headers and body go out in two writes: without TCP_NODELAY the body waits for the
    // client's delayed ACK (about 40 ms on Linux) on every answer.
    server.set_tcp_nodelay(true);
    server.Get("/v1/models", [this](const httplib::Request&, httplib::Response& res) {
      handle(res, [&] { return models(); });
    });
    server.Post("/v1/completions", [this](const httplib::Request& req, httplib::Response& res) {
      if (options.chat_only) {
        refuse_as_chat_model(res);
        return;
      }
      handle(res, [&] { return completions(parse_body(req)); });
    });
    server.Post("/v1/chat/completions",
                [this](const httplib::Request& req, httplib::Response& res) {
                  handle(res, [&] { return chat(parse_body(req)); });
                });
    const int threads = options.threads;
    server.new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
  }
};

OpenAIServer::OpenAIServer(LanguageModel& model, ServerOptions options) {
  if (options.threads < 1) throw std::invalid_argument("serve: threads must be >= 1");
  if (options.port < 0 || options.port > 65535) {
    throw std::invalid_argument("serve: port " + std::to_string(options.port) + " is out of range");
  }
  impl_ = std::make_unique<Impl>(model, std::move(options));
  impl_->routes();
}

OpenAIServer::~OpenAIServer() { stop(); }

LlmResult<int> OpenAIServer::start() {
  std::lock_guard lock(impl_->mutex);
  if (impl_->thread.joinable()) return impl_->port;
  auto& s = impl_->server;
  const auto& host = impl_->options.host;
  int port = impl_->options.port;
  if (port == 0) {
    port = s.bind_to_any_port(host);
    if (port < 0) port = 0;
  } else if (!s.bind_to_port(host, port)) {
    port = 0;
  }
  if (port == 0) {
    return llm_fail(ErrorKind::connection,
                    "serve: cannot listen on " + host + ":" + std::to_string(impl_->options.port));
  }
  impl_->port = port;
  impl_->thread = std::thread([&s] { s.listen_after_bind(); });
  // stop() before the loop has started would be lost: wait (briefly) until it runs.
  for (int i = 0; i < 5000 && !s.is_running(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return port;
}

void OpenAIServer::stop() {
  std::lock_guard lock(impl_->mutex);
  if (!impl_->thread.joinable()) return;
  impl_->server.stop();
  impl_->thread.join();
}

int OpenAIServer::port() const { return impl_->port; }

std::string OpenAIServer::base_url() const {
  const std::string& host = impl_->options.host;
  const bool v6 = host.find(':') != std::string::npos;
  return "http://" + (v6 ? "[" + host + "]" : host) + ":" + std::to_string(impl_->port) + "/v1";
}

const std::string& OpenAIServer::model_name() const { return impl_->name; }

}  // namespace lipbench::llm
