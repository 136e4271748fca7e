// `lipbench serve`: a language model (the reference model by default) behind an
// OpenAI-compatible HTTP endpoint, on loopback unless told otherwise; runs until SIGINT/SIGTERM.

#include <pthread.h>

#include <csignal>
#include <iostream>
#include <stdexcept>

#include "app/commands.h"
#include "app/llm_options.h"
#include "llm_backends/openai_server.h"

namespace lipbench::app {
namespace {

struct ServeOptions {
  std::string host = "127.0.0.1";
  int port = 8000;
  int threads = 8;
  std::string name;
  bool chat_only = false;
  LlmOptions llm;
};

bool is_loopback(const std::string& host) {
  return host == "127.0.0.1" || host == "localhost" || host == "::1" || host.rfind("127.", 0) == 0;
}

void run_serve(const ServeOptions& o) {
  LlmOptions llm = o.llm;
  if (llm.cache_file.empty()) llm.cache_mode = "off";
  const auto registry = make_llm_registry();
  const auto model = open_language_model(llm, registry, {});

  // Block the stop signals in every thread (the server's inherit the mask) and wait for them
  // here: no signal handler and no global state.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  sigset_t previous;
  pthread_sigmask(SIG_BLOCK, &stop_signals, &previous);

  llm::OpenAIServer server(*model, {o.host, o.port, o.name, o.threads, o.chat_only});
  const auto port = server.start();
  if (!port) {
    pthread_sigmask(SIG_SETMASK, &previous, nullptr);
    throw std::runtime_error(port.error().message);
  }
  if (!is_loopback(o.host)) {
    std::cerr << "lipbench serve: warning: listening on " << o.host
              << ", reachable from other machines; the endpoint has no authentication\n";
  }
  std::cout << "lipbench serve: model '" << server.model_name() << "' ("
            << llm_spec(llm).to_display_string() << ") at " << server.base_url()
            << (o.chat_only ? " (chat only)" : "") << "; stop with Ctrl-C" << std::endl;
  int signal = 0;
  sigwait(&stop_signals, &signal);
  server.stop();
  pthread_sigmask(SIG_SETMASK, &previous, nullptr);
}

}  // namespace

void add_serve_command(CLI::App& program) {
  auto options = std::make_shared<ServeOptions>();
  CLI::App* cmd = program.add_subcommand(
      "serve", "Serve a language model over an OpenAI-compatible HTTP API (loopback by default)");
  cmd->add_option("--host", options->host, "address to listen on")->capture_default_str();
  cmd->add_option("--port", options->port, "TCP port (0 picks a free one)")
      ->check(whole_number_in(0, 65535))
      ->capture_default_str();
  cmd->add_option("--threads", options->threads, "requests handled at once")
      ->check(whole_number_in(1, 1024))
      ->capture_default_str();
  cmd->add_option("--served-model-name", options->name,
                  "model name in /v1/models (default: the backend's model)");
  cmd->add_flag("--chat-only", options->chat_only,
                "answer /v1/completions with HTTP 404 as OpenAI does for a chat model");
  add_llm_options(*cmd, options->llm);
  cmd->callback([options] { run_serve(*options); });
}

}  // namespace lipbench::app
