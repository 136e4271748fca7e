// Tests of the two forms of a generate request (llm/prompt_forms.h).

#include "llm/prompt_forms.h"

#include <gtest/gtest.h>

namespace lipbench::llm {
namespace {

TEST(PromptForms, LeadingInstructionsBecomeTheSystemMessage) {
  const auto messages = chat_from_prompt("You plan for robots.\nBe brief.\n\nTask: stack\nPlan:");
  ASSERT_EQ(messages.size(), 2u);
  EXPECT_EQ(messages[0], (ChatMessage{"system", "You plan for robots.\nBe brief."}));
  EXPECT_EQ(messages[1], (ChatMessage{"user", "Task: stack\nPlan:"}));
}

TEST(PromptForms, PromptWithoutInstructionsIsOneUserMessage) {
  for (const std::string prompt : {"Task: stack\nPlan:", "\n\nTask", "Only instructions\n\n", ""}) {
    const auto messages = chat_from_prompt(prompt);
    ASSERT_EQ(messages.size(), 1u) << prompt;
    EXPECT_EQ(messages[0], (ChatMessage{"user", prompt}));
  }
}

TEST(PromptForms, ConversionsAreInverse) {
  for (const std::string prompt :
       {"a\n\nb", "a\n\nb\n\nc\n", "x", "\n\n\n", "rules\n\n\nskills:\n1. ", "k. ", "a\n\n"}) {
    EXPECT_EQ(prompt_from_chat(chat_from_prompt(prompt)), prompt) << prompt;
  }
}

TEST(PromptForms, FillBothFormsFillsOnlyTheMissingOne) {
  GenerateRequest completion;
  completion.prompt = "Rules.\n\nInstruction: go\n";
  fill_both_forms(completion);
  EXPECT_EQ(completion.messages, chat_from_prompt(completion.prompt));
  EXPECT_EQ(prompt_text(completion), "Rules.\n\nInstruction: go\n");

  GenerateRequest chat;
  chat.messages = {{"system", "You are alice."}, {"user", "Say hi."}};
  fill_both_forms(chat);
  EXPECT_EQ(chat.prompt, "You are alice.\n\nSay hi.");
  EXPECT_EQ(chat.messages.size(), 2u);

  GenerateRequest both;
  both.messages = {{"user", "chat form"}};
  both.prompt = "completion form";
  fill_both_forms(both);
  EXPECT_EQ(both.prompt, "completion form");
  EXPECT_EQ(both.messages, (std::vector<ChatMessage>{{"user", "chat form"}}));
}

TEST(PromptForms, PromptTextReadsEitherForm) {
  GenerateRequest chat;
  chat.messages = {{"system", "s"}, {"user", "u"}};
  EXPECT_EQ(prompt_text(chat), "s\n\nu");
  chat.prompt = "p";
  EXPECT_EQ(prompt_text(chat), "p");
}

}  // namespace
}  // namespace lipbench::llm
