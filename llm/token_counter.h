#pragma once
// An approximate token counter. It imitates the pre-tokenization of byte-pair-encoding tokenizers
// (GPT-2, cl100k) with fixed-size pieces instead of a learned vocabulary, so counts are close to,
// not equal to, a real tokenizer's (docs/llm-backends.md, "Token counter"). It is used where a
// backend does not report token counts and by the latency model.

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "llm/language_model.h"

namespace lipbench::llm {

/// One token of the approximate tokenizer: a byte range [offset, offset + length) of the text.
struct TokenSpan {
  std::size_t offset = 0;
  std::size_t length = 0;
  bool operator==(const TokenSpan&) const = default;
};

/// Splits `text` into approximate tokens. The spans are in order, non-empty and cover every byte
/// of the text exactly once. Rules: a run of ASCII letters, with one optional leading space or
/// underscore, is one token per started 6 letters; a run of digits is one token per started 3
/// digits (a leading space is its own token); each other ASCII punctuation character is a token
/// (a leading space joins it); a run of whitespace is one token, except that a single space before
/// a word joins the word; each non-ASCII UTF-8 code point is a token.
std::vector<TokenSpan> approximate_tokens(std::string_view text);

/// The number of approximate tokens in `text`.
std::int64_t count_tokens(std::string_view text);

/// Approximate prompt tokens of a chat conversation: each message costs its role and content
/// plus 3 tokens of framing, and the reply costs 3 tokens of priming (OpenAI's published rule for
/// its chat format).
std::int64_t count_chat_tokens(const std::vector<ChatMessage>& messages);

/// Approximate prompt tokens of a generate request: of its completion form when it has one (also
/// when it carries both forms), else of its chat form.
std::int64_t count_prompt_tokens(const GenerateRequest& request);

/// The number of Unicode code points in UTF-8 `text` (bytes that are not continuation bytes);
/// OpenAI-compatible servers give `text_offset` in these units.
std::size_t utf8_length(std::string_view text);

}  // namespace lipbench::llm
