// Tests of the approximate token counter.

#include "llm/token_counter.h"

#include <gtest/gtest.h>

#include <random>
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

// Random texts with many line starts, blank lines, brackets, spaces and multi-byte characters:
// the memo's sums of its parts' counts must be the whole text's count, read fresh or memoised.
TEST(TokenCountMemo, CountsEveryTextAsTheCounterDoesFreshOrMemoised) {
  const std::vector<std::string> pieces{
      "\n",       "\n\n", "[",       "[Chat]\n", " ",
      "  ",       "\t",   "\r\n",    "robot1",   " pick_and_place(red block, top)",
      "_x",       "__",   "1234567", " 42",      ".",
      "\xc3\xa9", "\n [", "\n\n ",   "\n\n7",    "EXECUTE\nNAME robot1 ACTION stay()\n"};
  std::mt19937 rng(7);
  std::uniform_int_distribution<std::size_t> pick(0, pieces.size() - 1);
  TokenCountMemo memo(8);  // small: the memo also starts afresh while counting
  std::vector<std::string> texts;
  for (int i = 0; i < 300; ++i) {
    std::string text;
    const std::size_t length = 1 + rng() % 400;
    for (std::size_t k = 0; k < length; ++k) text += pieces[pick(rng)];
    texts.push_back(text);
  }
  for (int pass = 0; pass < 2; ++pass) {
    for (const auto& text : texts) ASSERT_EQ(memo.count(text), count_tokens(text)) << text;
  }
  GenerateRequest chat;
  chat.messages = {{"system", texts[0]}, {"user", texts[1]}};
  EXPECT_EQ(memo.count_prompt(chat), count_prompt_tokens(chat));
  GenerateRequest completion;
  completion.prompt = texts[2];
  EXPECT_EQ(memo.count_prompt(completion), count_prompt_tokens(completion));
}

}  // namespace
}  // namespace lipbench::llm
