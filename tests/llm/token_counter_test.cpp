// Tests of the approximate token counter.

#include "llm/token_counter.h"

#include <gtest/gtest.h>

#include <string>

namespace lipbench::llm {
namespace {

std::vector<std::string> pieces(const std::string& text) {
  std::vector<std::string> out;
  for (const auto& s : approximate_tokens(text)) out.push_back(text.substr(s.offset, s.length));
  return out;
}

TEST(TokenCounter, SpansCoverTheTextInOrder) {
  const std::string text =
      "  robot1: pick_and_place(red block, top left corner)\n\n2. done()  \t"
      "The 12345 caf\xc3\xa9 \xe2\x86\x92 x";
  std::string joined;
  std::size_t next = 0;
  for (const auto& s : approximate_tokens(text)) {
    EXPECT_EQ(s.offset, next);
    EXPECT_GT(s.length, 0u);
    joined += text.substr(s.offset, s.length);
    next = s.offset + s.length;
  }
  EXPECT_EQ(joined, text);
}

TEST(TokenCounter, WordsJoinTheirLeadingSpace) {
  EXPECT_EQ(pieces("pick the red block"),
            (std::vector<std::string>{"pick", " the", " red", " block"}));
}

TEST(TokenCounter, LongWordsSplitEverySixLetters) {
  EXPECT_EQ(pieces("instruction"), (std::vector<std::string>{"instru", "ction"}));
}

TEST(TokenCounter, IdentifiersSplitAtUnderscores) {
  EXPECT_EQ(pieces("pick_and_place(red block)"),
            (std::vector<std::string>{"pick", "_and", "_place", "(", "red", " block", ")"}));
}

TEST(TokenCounter, DigitsInGroupsOfThree) {
  EXPECT_EQ(pieces("step 12345"), (std::vector<std::string>{"step", " ", "123", "45"}));
}

TEST(TokenCounter, WhitespaceRunsAreOneToken) {
  EXPECT_EQ(pieces("a\n\n  b"), (std::vector<std::string>{"a", "\n\n ", " b"}));
  EXPECT_EQ(pieces("end  "), (std::vector<std::string>{"end", "  "}));
}

TEST(TokenCounter, NonAsciiCodePointsAreTokens) {
  EXPECT_EQ(pieces("caf\xc3\xa9"), (std::vector<std::string>{"caf", "\xc3\xa9"}));
  EXPECT_EQ(utf8_length("caf\xc3\xa9 \xe2\x86\x92"), 6u);
}

TEST(TokenCounter, CountsAreRoughlyAWordAndAQuarterPerWord) {
  const std::string text =
      "Place the blue block on the middle of the table, then stack the red block on top of it "
      "and put the green bowl in the bottom right corner of the kitchen counter.";
  const auto words = 32;
  const auto tokens = count_tokens(text);
  EXPECT_GE(tokens, words);
  EXPECT_LE(tokens, words * 3 / 2);
  EXPECT_EQ(count_tokens(""), 0);
}

TEST(TokenCounter, ChatAddsFramingPerMessage) {
  const std::vector<ChatMessage> messages = {{"system", "You are a planner."}, {"user", "Go."}};
  // "You are a planner." is You, " are", " a", " planne", "r", ".".
  EXPECT_EQ(count_chat_tokens(messages), 3 + (3 + 1 + 6) + (3 + 1 + 2));
  GenerateRequest chat;
  chat.messages = messages;
  EXPECT_EQ(count_prompt_tokens(chat), count_chat_tokens(messages));
  GenerateRequest completion;
  completion.prompt = "Go.";
  EXPECT_EQ(count_prompt_tokens(completion), 2);
}

}  // namespace
}  // namespace lipbench::llm
