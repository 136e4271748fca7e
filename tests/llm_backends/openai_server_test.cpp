// Tests of the OpenAI-compatible server (`lipbench serve`) with a raw HTTP client.

#include "llm_backends/openai_server.h"

#include <gtest/gtest.h>
#include <httplib.h>

#include <nlohmann/json.hpp>

#include "tests/llm/test_support.h"

namespace lipbench::llm {
namespace {

using nlohmann::json;
using testing::FakeModel;

class ServerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    server = std::make_unique<OpenAIServer>(model, ServerOptions{});
    const auto port = server->start();
    ASSERT_TRUE(port.ok()) << port.error().message;
    client = std::make_unique<httplib::Client>("127.0.0.1", *port);
    client->set_read_timeout(std::chrono::seconds(10));
  }

  // POSTs a JSON body; returns the status and the parsed answer.
  std::pair<int, json> post(const std::string& path, const json& body) {
    auto res = client->Post(path, body.dump(), "application/json");
    if (!res) return {0, json()};
    return {res->status, json::parse(res->body, nullptr, false)};
  }

  FakeModel model;
  std::unique_ptr<OpenAIServer> server;
  std::unique_ptr<httplib::Client> client;
};

TEST_F(ServerTest, ListsItsModelAndBindsLoopback) {
  EXPECT_EQ(server->model_name(), "fake-model");
  EXPECT_EQ(server->base_url(), "http://127.0.0.1:" + std::to_string(server->port()) + "/v1");
  auto res = client->Get("/v1/models");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  const json j = json::parse(res->body);
  EXPECT_EQ(j["object"], "list");
  EXPECT_EQ(j["data"][0]["id"], "fake-model");
}

TEST_F(ServerTest, EchoWithLogprobsScoresTheContinuations) {
  const std::string prompt = "Plan for the caf\xc3\xa9:\n";
  const std::vector<std::string> candidates = {"pick_and_place(red block, middle)", "done()"};
  const auto [status, j] =
      post("/v1/completions", {{"model", "fake-model"},
                               {"prompt", {prompt + candidates[0], prompt + candidates[1]}},
                               {"echo", true},
                               {"logprobs", 1},
                               {"max_tokens", 0}});
  ASSERT_EQ(status, 200) << j.dump();
  ASSERT_EQ(j["choices"].size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const json& c = j["choices"][i];
    EXPECT_EQ(c["index"], i);
    EXPECT_EQ(c["text"], prompt + candidates[i]);
    const json& lp = c["logprobs"];
    ASSERT_EQ(lp["tokens"].size(), lp["token_logprobs"].size());
    ASSERT_EQ(lp["tokens"].size(), lp["text_offset"].size());
    EXPECT_TRUE(lp["token_logprobs"][0].is_null());
    std::string joined;
    for (const auto& t : lp["tokens"]) joined += t.get<std::string>();
    EXPECT_EQ(joined, prompt + candidates[i]);
    // Offsets are in code points: "café" has 4.
    const std::size_t prompt_chars = utf8_length(prompt);
    double sum = 0;
    for (std::size_t k = 0; k < lp["tokens"].size(); ++k) {
      const std::size_t offset = lp["text_offset"][k].get<std::size_t>();
      if (k > 0) {
        EXPECT_GT(offset, lp["text_offset"][k - 1].get<std::size_t>());
      }
      if (offset >= prompt_chars) sum += lp["token_logprobs"][k].get<double>();
    }
    EXPECT_NEAR(sum, FakeModel::expected_score(candidates[i]), 1e-9);
    ASSERT_TRUE(lp["top_logprobs"].is_array());
  }
  EXPECT_GT(j["usage"]["prompt_tokens"].get<int>(), 0);
  EXPECT_EQ(model.score_calls, 1);
}

TEST_F(ServerTest, ThePromptSentFirstMarksWhereCandidatesStart) {
  const std::vector<std::string> texts = {"Go: ", "Go: pick(a, b)", "Go: pick(b, a)"};
  const auto [status, j] = post(
      "/v1/completions", {{"prompt", texts}, {"echo", true}, {"logprobs", 0}, {"max_tokens", 0}});
  ASSERT_EQ(status, 200) << j.dump();
  ASSERT_EQ(j["choices"].size(), 3u);
  for (std::size_t i = 1; i < 3; ++i) {
    const json& lp = j["choices"][i]["logprobs"];
    double sum = 0;
    for (std::size_t k = 0; k < lp["tokens"].size(); ++k) {
      if (lp["text_offset"][k].get<std::size_t>() >= 4)
        sum += lp["token_logprobs"][k].get<double>();
    }
    EXPECT_NEAR(sum, FakeModel::expected_score(texts[i].substr(4)), 1e-9);
    EXPECT_TRUE(lp["top_logprobs"].is_null());
  }
}

TEST_F(ServerTest, CompletionsAndChatGenerate) {
  const auto [status, j] =
      post("/v1/completions", {{"prompt", "Next step:"}, {"max_tokens", 20}, {"n", 2}});
  ASSERT_EQ(status, 200) << j.dump();
  ASSERT_EQ(j["choices"].size(), 2u);
  EXPECT_EQ(j["choices"][1]["text"], FakeModel::reply("Next step:", 1));
  EXPECT_EQ(j["object"], "text_completion");

  const auto [chat_status, chat] =
      post("/v1/chat/completions",
           {{"model", "fake-model"},
            {"messages",
             {{{"role", "system"}, {"content", "Be brief."}},
              {{"role", "user"}, {"content", {{{"type", "text"}, {"text", "Hi"}}}}}}},
            {"max_tokens", 10}});
  ASSERT_EQ(chat_status, 200) << chat.dump();
  EXPECT_EQ(chat["object"], "chat.completion");
  EXPECT_EQ(chat["choices"][0]["message"]["role"], "assistant");
  EXPECT_EQ(chat["choices"][0]["message"]["content"], FakeModel::reply("Hi", 0));
  EXPECT_GT(chat["usage"]["prompt_tokens"].get<int>(), 0);
}

TEST_F(ServerTest, BadRequestsGetOpenAIStyleErrors) {
  auto expect_error = [&](const std::string& path, const std::string& body, int expected) {
    auto res = client->Post(path, body, "application/json");
    ASSERT_TRUE(res);
    EXPECT_EQ(res->status, expected) << body;
    const json j = json::parse(res->body, nullptr, false);
    ASSERT_TRUE(j.is_object()) << res->body;
    EXPECT_TRUE(j["error"]["message"].is_string()) << res->body;
  };
  expect_error("/v1/completions", "{not json", 400);
  expect_error("/v1/completions", R"({"prompt":"x","model":"gpt-4"})", 404);
  expect_error("/v1/completions", R"({"prompt":"x","stream":true})", 400);
  expect_error("/v1/completions", R"({"prompt":[1,2,3]})", 400);
  expect_error("/v1/completions", R"({"prompt":"x","max_tokens":5,"logprobs":1})", 400);
  expect_error("/v1/completions", R"({"prompt":"x","max_tokens":0,"logprobs":1})", 400);
  expect_error("/v1/completions", R"({"prompt":"x","temperature":-1})", 400);
  expect_error("/v1/chat/completions", R"({"messages":[]})", 400);
  expect_error("/v1/chat/completions", R"({"messages":[{"content":"no role"}]})", 400);
  model.can_score = false;
  expect_error("/v1/completions",
               R"({"prompt":["a b","a c"],"echo":true,"logprobs":1,"max_tokens":0})", 400);
}

TEST(OpenAIServer, StopIsIdempotentAndPortsAreChecked) {
  FakeModel model;
  OpenAIServer server(model, ServerOptions{});
  ASSERT_TRUE(server.start().ok());
  server.stop();
  server.stop();
  EXPECT_THROW(OpenAIServer(model, ServerOptions{"127.0.0.1", 70000, "", 8}),
               std::invalid_argument);
  EXPECT_THROW(OpenAIServer(model, ServerOptions{"127.0.0.1", 0, "", 0}), std::invalid_argument);
}

}  // namespace
}  // namespace lipbench::llm
