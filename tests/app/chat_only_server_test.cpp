// Every built-in LLM planner completes a trial through the openai backend against a chat-only
// server on 127.0.0.1 (OpenAIServer with chat_only: OpenAI's 404 for a chat model on
// /v1/completions, chat completions answered by the reference model), with prompt_style=auto
// and the lossy chat_match scoring that such a server allows.

#include <gtest/gtest.h>

#include "harness/trial_runner.h"
#include "llm_backends/openai_backend.h"
#include "llm_backends/openai_server.h"
#include "llm_backends/reference/reference_model.h"
#include "planners/planners.h"
#include "scenarios/trial_setup.h"
#include "tests/planners/shipped_catalog.h"

namespace lipbench {
namespace {

class ChatOnlyServer : public ::testing::Test {
 protected:
  void SetUp() override {
    llm::ServerOptions options;
    options.chat_only = true;
    options.model_name = "gpt-4-like";
    server = std::make_unique<llm::OpenAIServer>(*reference, options);
    ASSERT_TRUE(server->start().ok());
    register_planners(planners);
  }

  llm::OpenAIBackend client() const {
    llm::OpenAIOptions o;
    o.base_url = server->base_url();
    o.model = "gpt-4-like";
    o.max_retries = 0;
    o.score_method = llm::ScoreMethod::chat_match;
    return llm::OpenAIBackend(std::move(o));
  }

  std::unique_ptr<llm::LanguageModel> reference = llm::make_reference_model({});
  std::unique_ptr<llm::OpenAIServer> server;
  PlannerRegistry planners;
};

TEST_F(ChatOnlyServer, RefusesCompletionsAsOpenAIDoesForAChatModel) {
  auto backend = client();
  llm::OpenAIOptions o;
  o.base_url = server->base_url();
  o.model = "gpt-4-like";
  o.max_retries = 0;
  o.prompt_style = llm::PromptStyle::completion;
  llm::OpenAIBackend completion_only(std::move(o));
  llm::GenerateRequest r;
  r.prompt = "p";
  const auto refused = completion_only.generate(r);
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.error().http_status, 404);
  EXPECT_NE(refused.error().message.find("This is a chat model and not supported in the "
                                         "v1/completions endpoint"),
            std::string::npos)
      << refused.error().message;
  EXPECT_TRUE(backend.generate(r).ok());
}

TEST_F(ChatOnlyServer, EveryBuiltInPlannerCompletesATrial) {
  const Trial* trial = test::shipped_catalog().find("exp1:A:G1-01:C1");
  ASSERT_NE(trial, nullptr);
  for (const std::string name : {"lip-llm", "roco", "smart-llm"}) {
    auto backend = client();  // a fresh client learns the chat-only model again
    auto planner = planners.create(name);
    const TrialRecord record = run_trial(make_trial_setup(*trial), name, *planner, backend);
    EXPECT_NE(record.failure_kind, "llm") << name << ": " << record.failure.value_or("");
    EXPECT_TRUE(record.success) << name << ": " << record.failure.value_or("") << "\n"
                                << record.trace.dump(1).substr(0, 4000);
    EXPECT_GT(record.usage.generate_calls, 0) << name;
  }
}

}  // namespace
}  // namespace lipbench
