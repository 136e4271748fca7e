#include "llm/token_counter.h"

#include <algorithm>

namespace lipbench::llm {
namespace {

bool is_letter(unsigned char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }
bool is_digit(unsigned char c) { return c >= '0' && c <= '9'; }
bool is_space(unsigned char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
}
bool is_ascii(unsigned char c) { return c < 0x80; }

// Length in bytes of the UTF-8 sequence starting at text[i] (1 for a stray continuation byte).
std::size_t code_point_length(std::string_view text, std::size_t i) {
  const auto c = static_cast<unsigned char>(text[i]);
  std::size_t n = 1;
  if (c >= 0xF0) {
    n = 4;
  } else if (c >= 0xE0) {
    n = 3;
  } else if (c >= 0xC0) {
    n = 2;
  }
  std::size_t len = 1;
  while (len < n && i + len < text.size() &&
         (static_cast<unsigned char>(text[i + len]) & 0xC0) == 0x80) {
    ++len;
  }
  return len;
}

constexpr std::size_t kLettersPerToken = 6;
constexpr std::size_t kDigitsPerToken = 3;

/// Calls `emit(offset, length)` for each approximate token of `text`, in order (the rules of
/// approximate_tokens).
template <typename Emit>
void for_each_token(std::string_view text, Emit&& emit) {
  const std::size_t n = text.size();
  auto at = [&](std::size_t i) { return static_cast<unsigned char>(text[i]); };
  std::size_t i = 0;
  while (i < n) {
    const unsigned char c = at(i);
    // A whitespace run; a final single space before a non-space joins the next token.
    if (is_space(c)) {
      std::size_t j = i;
      while (j < n && is_space(at(j))) ++j;
      std::size_t end = j;
      if (j < n && at(j - 1) == ' ' && !is_digit(at(j))) --end;
      if (end > i) {
        emit(i, end - i);
        i = end;
        continue;
      }
      // A lone space that joins the next token: fall through with the space as a prefix.
    }
    const std::size_t start = i;
    std::size_t k = i;
    if (at(k) == ' ') ++k;  // the joined space
    if (k >= n) {
      emit(start, k - start);
      break;
    }
    const unsigned char d = at(k);
    if (is_letter(d) || (d == '_' && k + 1 < n && is_letter(at(k + 1)) && k == start)) {
      if (d == '_') ++k;
      std::size_t letters_start = k;
      while (k < n && is_letter(at(k))) ++k;
      // One token per started kLettersPerToken letters; the prefix joins the first piece.
      std::size_t piece_start = start;
      std::size_t pos = letters_start;
      while (pos < k) {
        const std::size_t piece_end = std::min(k, pos + kLettersPerToken);
        emit(piece_start, piece_end - piece_start);
        piece_start = piece_end;
        pos = piece_end;
      }
      i = k;
    } else if (is_digit(d)) {
      // A space before digits is its own token (as in cl100k).
      if (k > start) emit(start, k - start);
      std::size_t j = k;
      while (j < n && is_digit(at(j))) ++j;
      for (std::size_t pos = k; pos < j; pos += kDigitsPerToken) {
        emit(pos, std::min(j, pos + kDigitsPerToken) - pos);
      }
      i = j;
    } else if (!is_ascii(d)) {
      const std::size_t len = code_point_length(text, k);
      emit(start, k + len - start);
      i = k + len;
    } else {
      // Punctuation (or an underscore not starting a word), one character per token.
      emit(start, k + 1 - start);
      i = k + 1;
    }
  }
}

}  // namespace

std::vector<TokenSpan> approximate_tokens(std::string_view text) {
  std::vector<TokenSpan> tokens;
  tokens.reserve(text.size() / 4 + 1);
  for_each_token(text, [&](std::size_t offset, std::size_t length) {
    tokens.push_back({offset, length});
  });
  return tokens;
}

std::int64_t count_tokens(std::string_view text) {
  std::int64_t count = 0;
  for_each_token(text, [&](std::size_t, std::size_t) { ++count; });
  return count;
}

namespace {

/// count_chat_tokens with `count` for each text.
template <typename Count>
std::int64_t chat_tokens(const std::vector<ChatMessage>& messages, Count&& count) {
  constexpr std::int64_t kPerMessage = 3;
  constexpr std::int64_t kReplyPriming = 3;
  std::int64_t total = kReplyPriming;
  for (const auto& m : messages) total += kPerMessage + count(m.role) + count(m.content);
  return total;
}

/// count_prompt_tokens with `count` for each text.
template <typename Count>
std::int64_t prompt_tokens(const GenerateRequest& request, Count&& count) {
  return request.prompt.empty() ? chat_tokens(request.messages, count) : count(request.prompt);
}

/// The text cut before every line that starts with '[' and after every blank line (see
/// TokenCountMemo: the parts' token counts add up to the text's).
std::vector<std::string_view> token_independent_parts(std::string_view text) {
  std::vector<std::string_view> parts;
  std::size_t begin = 0;
  for (std::size_t at = text.find('\n'); at != std::string_view::npos && at + 1 < text.size();
       at = text.find('\n', at + 1)) {
    const std::size_t next = at + 1;
    const bool cut = text[next] == '[' || (at > 0 && text[at - 1] == '\n' &&
                                           !is_space(static_cast<unsigned char>(text[next])));
    if (!cut) continue;
    parts.push_back(text.substr(begin, next - begin));
    begin = next;
  }
  parts.push_back(text.substr(begin));
  return parts;
}

}  // namespace

std::int64_t count_chat_tokens(const std::vector<ChatMessage>& messages) {
  return chat_tokens(messages, [](std::string_view text) { return count_tokens(text); });
}

std::int64_t count_prompt_tokens(const GenerateRequest& request) {
  return prompt_tokens(request, [](std::string_view text) { return count_tokens(text); });
}

std::int64_t TokenCountMemo::count(std::string_view text) const {
  if (text.size() < 2 * kMinMemoisedPart) return count_tokens(text);
  const std::vector<std::string_view> parts = token_independent_parts(text);
  std::vector<std::int64_t> counts(parts.size(), -1);
  std::vector<std::string_view> memoised;  // the parts long enough to look up, in order
  std::vector<std::size_t> memoised_at;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (parts[i].size() < kMinMemoisedPart) continue;
    memoised.push_back(parts[i]);
    memoised_at.push_back(i);
  }
  counts_.find_each(memoised,
                    [&](std::size_t i, std::int64_t count) { counts[memoised_at[i]] = count; });
  std::int64_t total = 0;
  std::vector<std::pair<std::string_view, std::int64_t>> new_parts;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (counts[i] < 0) {
      counts[i] = count_tokens(parts[i]);
      if (parts[i].size() >= kMinMemoisedPart) new_parts.emplace_back(parts[i], counts[i]);
    }
    total += counts[i];
  }
  if (!new_parts.empty()) counts_.insert_each(new_parts);
  return total;
}

std::int64_t TokenCountMemo::count_prompt(const GenerateRequest& request) const {
  return prompt_tokens(request, [this](std::string_view text) { return count(text); });
}

std::size_t utf8_length(std::string_view text) {
  std::size_t n = 0;
  for (const char ch : text) {
    if ((static_cast<unsigned char>(ch) & 0xC0) != 0x80) ++n;
  }
  return n;
}

}  // namespace lipbench::llm
