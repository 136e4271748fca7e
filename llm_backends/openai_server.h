#pragma once
// Serves any LanguageModel over an OpenAI-compatible HTTP API: GET /v1/models,
// POST /v1/completions (including echo + logprobs with max_tokens 0, which scores continuations),
// POST /v1/chat/completions (or chat only, answering completions as OpenAI does for a chat
// model). `lipbench serve` runs it with the reference model; tests run the
// openai backend against it over a real socket.

#include <memory>
#include <string>

#include "llm/language_model.h"

namespace lipbench::llm {

/// Settings of an OpenAIServer.
struct ServerOptions {
  std::string host = "127.0.0.1";  ///< address to bind; loopback by default
  int port = 0;                    ///< TCP port; 0 picks a free one
  std::string model_name;          ///< name served in /v1/models; the model's identity when empty
  int threads = 8;                 ///< requests handled at once, >= 1
  /// Act as OpenAI does for a chat model: every POST /v1/completions is answered with HTTP 404
  /// and OpenAI's error body ("This is a chat model and not supported in the v1/completions
  /// endpoint. ..."); chat completions are served as usual.
  bool chat_only = false;
};

/// An HTTP server in front of a LanguageModel (which must outlive it). Scoring through echo: the
/// prompt of one request is the shortest of its texts when that is a prefix of all the others,
/// else their longest common prefix; the model scores the rest of each text as a candidate, the
/// candidate's log-probability is spread evenly over its tokens (approximate tokenizer, prompt and
/// candidate tokenized apart), and tokens of the prompt get 0 (the first token null).
class OpenAIServer {
 public:
  /// Throws std::invalid_argument when threads < 1 or the port is out of range.
  OpenAIServer(LanguageModel& model, ServerOptions options);
  /// Stops the server if it is running.
  ~OpenAIServer();
  OpenAIServer(const OpenAIServer&) = delete;
  OpenAIServer& operator=(const OpenAIServer&) = delete;

  /// Binds the port and serves on a background thread; returns the bound port. Connections are
  /// accepted as soon as this returns. An error when the address cannot be bound.
  LlmResult<int> start();

  /// Stops serving and joins the background thread; idempotent.
  void stop();

  /// The bound port, 0 before start().
  int port() const;

  /// "http://HOST:PORT/v1", the base URL for the openai backend.
  std::string base_url() const;

  /// The model name served.
  const std::string& model_name() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lipbench::llm
