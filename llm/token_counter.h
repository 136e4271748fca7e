#pragma once
// An approximate token counter. It imitates the pre-tokenization of byte-pair-encoding tokenizers
// (GPT-2, cl100k) with fixed-size pieces instead of a learned vocabulary, so counts are close to,
// not equal to, a real tokenizer's (docs/llm-backends.md, "Token counter"). It is used where a
// backend does not report token counts and by the latency model.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "llm/language_model.h"
#include "util/bounded_memo.h"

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

/// Token counts of texts that repeat long parts, as prompts do (fixed instructions and examples,
/// a dialogue history that grows by a turn per call): count(text) == count_tokens(text) always.
/// A text is cut before every line that starts with '[' and after every blank line; at such a
/// cut (a line end followed by a character that is not whitespace) the tokens of the two sides
/// are those of the whole, so the counts of the parts add up. The count of each part of at least
/// kMinMemoisedPart bytes is memoised by its text; at most `capacity` parts are held, and the
/// memo starts afresh when full (a dialogue prompt's parts are a few KB at most, so the default
/// holds a few MB). Thread-safe.
class TokenCountMemo {
 public:
  /// Parts shorter than this [bytes] are counted every time (a look-up would cost as much).
  static constexpr std::size_t kMinMemoisedPart = 64;

  explicit TokenCountMemo(std::size_t capacity = 1024) : counts_(capacity) {}

  /// count_tokens(text), from the memoised counts of its parts.
  std::int64_t count(std::string_view text) const;
  /// count_prompt_tokens(request), with count() for the texts.
  std::int64_t count_prompt(const GenerateRequest& request) const;

 private:
  BoundedMemo<std::int64_t> counts_;  ///< by part text
};

/// The number of Unicode code points in UTF-8 `text` (bytes that are not continuation bytes);
/// OpenAI-compatible servers give `text_offset` in these units.
std::size_t utf8_length(std::string_view text);

}  // namespace lipbench::llm
