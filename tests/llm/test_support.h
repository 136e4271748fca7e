#pragma once
// Test doubles for the language-model layer: a deterministic LanguageModel, a scripted loopback
// HTTP server (429, 500, malformed JSON, canned answers), a server that never answers, and a
// temporary directory.

#include <arpa/inet.h>
#include <httplib.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <fstream>
#include <functional>
#include <mutex>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "llm/language_model.h"
#include "llm/latency_model.h"
#include "llm/token_counter.h"

namespace lipbench::llm::testing {

/// A deterministic model: generate answers "reply J to <end of input>", score gives a candidate
/// -0.25 per character, -1 more unless it starts with "done". Counts its calls.
class FakeModel final : public LanguageModel {
 public:
  std::atomic<int> generate_calls{0};
  std::atomic<int> score_calls{0};
  bool can_score = true;
  std::string fixed_reply;         ///< when non-empty, every generated text is this
  std::string version = "fake/1";  ///< ModelIdentity::version

  static std::string reply(const std::string& input, int j) {
    const std::string tail = input.size() > 20 ? input.substr(input.size() - 20) : input;
    return "reply " + std::to_string(j) + " to " + tail;
  }
  static double expected_score(const std::string& candidate) {
    return -0.25 * static_cast<double>(utf8_length(candidate)) -
           (candidate.rfind("done", 0) == 0 ? 0.0 : 1.0);
  }

  LlmResult<GenerateResponse> generate(const GenerateRequest& r) override {
    ++generate_calls;
    GenerateResponse out;
    const std::string input = r.is_chat() ? r.messages.back().content : r.prompt;
    for (int j = 0; j < r.n; ++j) {
      out.texts.push_back(fixed_reply.empty() ? reply(input, j + r.sample_index) : fixed_reply);
      out.finish_reasons.push_back("stop");
      out.stats.tokens_out += count_tokens(out.texts.back());
    }
    out.stats.tokens_in = count_prompt_tokens(r);
    out.stats.latency_s = LatencyModel(latency_presets()[0].parameters)
                              .seconds(out.stats.tokens_in, out.stats.tokens_out);
    out.stats.latency_source = LatencySource::modelled;
    return out;
  }

  LlmResult<ScoreResponse> score(const ScoreRequest& r) override {
    ++score_calls;
    if (!can_score) return llm_fail(ErrorKind::unsupported, "the fake model cannot score");
    ScoreResponse out;
    for (const auto& c : r.candidates) {
      out.logprobs.push_back(expected_score(c));
      out.candidate_tokens.push_back(static_cast<int>(count_tokens(c)));
      out.stats.tokens_in += count_tokens(r.prompt + c);
    }
    out.stats.latency_s = 0.125;
    out.stats.latency_source = LatencySource::modelled;
    return out;
  }

  Capabilities capabilities() const override { return {true, true, can_score, true}; }
  ModelIdentity identity() const override {
    return {"fake", "", "fake-model", {{"flavour", "test"}}, version};
  }
};

/// One scripted HTTP answer.
struct CannedReply {
  int status = 200;
  std::string body;
  httplib::Headers headers;
};

/// A loopback HTTP server answering every POST from a script (the last entry repeats) and
/// recording what it received (body, path, query parameters, Authorization header).
class ScriptedServer {
 public:
  explicit ScriptedServer(std::vector<CannedReply> script) : script_(std::move(script)) {
    auto handler = [this](const httplib::Request& req, httplib::Response& res) {
      CannedReply reply;
      {
        std::lock_guard lock(mutex_);
        bodies_.push_back(req.body);
        paths_.push_back(req.path);
        std::string query;
        for (const auto& [k, v] : req.params) query += (query.empty() ? "" : "&") + k + "=" + v;
        queries_.push_back(query);
        authorization_.push_back(req.get_header_value("Authorization"));
        reply = script_[std::min(next_, script_.size() - 1)];
        ++next_;
      }
      if (on_request) on_request();
      res.status = reply.status;
      for (const auto& [k, v] : reply.headers) res.set_header(k, v);
      res.set_content(reply.body, "application/json");
    };
    server_.Post(".*", handler);
    port_ = server_.bind_to_any_port("127.0.0.1");
    thread_ = std::thread([this] { server_.listen_after_bind(); });
    for (int i = 0; i < 5000 && !server_.is_running(); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
  ~ScriptedServer() {
    server_.stop();
    thread_.join();
  }

  std::string base_url() const { return "http://127.0.0.1:" + std::to_string(port_) + "/v1"; }
  std::size_t requests() const {
    std::lock_guard lock(mutex_);
    return bodies_.size();
  }
  std::vector<std::string> bodies() const {
    std::lock_guard lock(mutex_);
    return bodies_;
  }
  std::vector<std::string> paths() const {
    std::lock_guard lock(mutex_);
    return paths_;
  }
  /// The query parameters of each request, "k=v&k=v" in key order.
  std::vector<std::string> queries() const {
    std::lock_guard lock(mutex_);
    return queries_;
  }
  std::vector<std::string> authorization() const {
    std::lock_guard lock(mutex_);
    return authorization_;
  }

  /// Called in the handler thread for every request, before answering.
  std::function<void()> on_request;

 private:
  std::vector<CannedReply> script_;
  mutable std::mutex mutex_;
  std::size_t next_ = 0;
  std::vector<std::string> bodies_, paths_, queries_, authorization_;
  httplib::Server server_;
  int port_ = 0;
  std::thread thread_;
};

/// A loopback port that accepts connections (in the kernel's backlog) and never answers.
class SilentServer {
 public:
  SilentServer() {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    addr.sin_port = 0;
    ::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr);
    ::listen(fd_, 16);
    socklen_t len = sizeof addr;
    ::getsockname(fd_, reinterpret_cast<sockaddr*>(&addr), &len);
    port_ = ntohs(addr.sin_port);
  }
  ~SilentServer() { ::close(fd_); }
  std::string base_url() const { return "http://127.0.0.1:" + std::to_string(port_) + "/v1"; }

 private:
  int fd_ = -1;
  int port_ = 0;
};

/// A fresh directory under the system temporary directory, removed on destruction.
class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() /
            ("lipbench-llm-test-" + std::to_string(::getpid()) + "-" + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

/// The bytes of a file, empty when it does not exist.
inline std::string read_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// An OpenAI completions answer with these texts.
inline std::string completion_body(const std::vector<std::string>& texts) {
  std::string choices;
  for (std::size_t i = 0; i < texts.size(); ++i) {
    if (i) choices += ",";
    choices += R"({"index":)" + std::to_string(i) + R"(,"text":")" + texts[i] +
               R"(","finish_reason":"stop"})";
  }
  return R"({"id":"x","object":"text_completion","choices":[)" + choices +
         R"(],"usage":{"prompt_tokens":7,"completion_tokens":3}})";
}

}  // namespace lipbench::llm::testing
