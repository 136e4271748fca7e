// OpenAI-compatible response bodies: a server on 127.0.0.1 answers every request with the fuzz
// input (status 200, JSON content type), and the real OpenAIBackend client makes a chat, a
// completion and scoring requests (echo, prompt_logprobs, chat_match) against it.

#include <httplib.h>

#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "fuzz/fuzz_support.h"
#include "llm_backends/openai_backend.h"

namespace {

// The server and the body it answers with, started once per process.
struct EchoServer {
  httplib::Server server;
  std::mutex mutex;
  std::string body;
  int port = 0;
  std::thread thread;

  EchoServer() {
    server.set_keep_alive_max_count(1000000);
    server.set_tcp_nodelay(true);  // as OpenAIServer: no delayed-ACK wait per answer
    server.Post(R"(.*)", [this](const httplib::Request&, httplib::Response& response) {
      std::lock_guard lock(mutex);
      response.set_content(body, "application/json");
    });
    port = server.bind_to_any_port("127.0.0.1");
    thread = std::thread([this] { server.listen_after_bind(); });
    // The socket listens from bind_to_any_port on, so a request made before the accept loop
    // runs waits in the backlog; waiting here only keeps the first input's timing plain.
    while (!server.is_running()) std::this_thread::yield();
  }
};

EchoServer& echo_server() {
  static EchoServer* server = new EchoServer();  // lives until the process exits
  return *server;
}

std::unique_ptr<lipbench::llm::OpenAIBackend> make_backend(lipbench::llm::ScoreMethod method) {
  lipbench::llm::OpenAIOptions options;
  options.base_url = "http://127.0.0.1:" + std::to_string(echo_server().port) + "/v1";
  options.model = "fuzz";
  options.max_retries = 0;
  options.read_timeout_s = 5.0;
  options.connect_timeout_s = 5.0;
  options.score_method = method;
  options.sleep = [](std::chrono::duration<double>) {};
  return std::make_unique<lipbench::llm::OpenAIBackend>(options);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  EchoServer& server = echo_server();
  {
    std::lock_guard lock(server.mutex);
    server.body = lipbench::fuzz::text_of(data, size);
  }
  static const auto echo = make_backend(lipbench::llm::ScoreMethod::echo);
  static const auto logprobs = make_backend(lipbench::llm::ScoreMethod::prompt_logprobs);
  static const auto match = make_backend(lipbench::llm::ScoreMethod::chat_match);
  lipbench::llm::GenerateRequest chat;
  chat.messages = {{"user", "Which robot picks the red block?"}};
  chat.n = 2;
  (void)echo->generate(chat);
  lipbench::llm::GenerateRequest completion;
  completion.prompt = "robot1: pick_and_place(";
  (void)echo->generate(completion);
  lipbench::llm::ScoreRequest score;
  score.prompt = "The next skill is";
  score.candidates = {" pick_and_place(red block, middle)", " stay()", " done()"};
  (void)echo->score(score);
  (void)logprobs->score(score);
  (void)match->score(score);
  return 0;
}
