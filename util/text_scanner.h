#pragma once
// A left-to-right scanner over a line of outside text (an LLM answer's line, an id in a file).
// Parsers of outside text use it instead of std::regex: libstdc++'s regex executor recurses once
// per character a repeat consumes, so a long enough line overflows the stack; the scanner reads
// each character once, without recursion, whatever the line's length. Header only.

#include <algorithm>
#include <cctype>
#include <string_view>

#include "util/strings.h"

namespace lipbench {

/// A position in a view of text that only moves forward. The text must outlive the scanner.
class TextScanner {
 public:
  explicit TextScanner(std::string_view text) : rest_(text) {}

  /// The text not consumed yet.
  std::string_view rest() const { return rest_; }
  /// True when every character has been consumed.
  bool at_end() const { return rest_.empty(); }

  /// Consumes the leading characters that are in `chars`; returns how many.
  std::size_t skip(std::string_view chars = kWhitespace) {
    const std::size_t n = std::min(rest_.find_first_not_of(chars), rest_.size());
    rest_.remove_prefix(n);
    return n;
  }

  /// Consumes and returns the longest prefix whose characters satisfy `in_run` (may be empty).
  template <typename Predicate>
  std::string_view take_while(Predicate in_run) {
    std::size_t n = 0;
    while (n < rest_.size() && in_run(static_cast<unsigned char>(rest_[n]))) ++n;
    const std::string_view run = rest_.substr(0, n);
    rest_.remove_prefix(n);
    return run;
  }

  /// Consumes and returns the leading run of ASCII digits (empty when there is none).
  std::string_view take_digits() {
    return take_while([](unsigned char c) { return c >= '0' && c <= '9'; });
  }

  /// Consumes `literal` when the text starts with it, byte for byte; returns whether it did.
  bool consume(std::string_view literal) {
    if (!rest_.starts_with(literal)) return false;
    rest_.remove_prefix(literal.size());
    return true;
  }

  /// Consumes `word` when the text starts with it in any ASCII letter case (`word` is lower
  /// case); returns whether it did.
  bool consume_nocase(std::string_view word) {
    if (rest_.size() < word.size()) return false;
    for (std::size_t i = 0; i < word.size(); ++i) {
      if (std::tolower(static_cast<unsigned char>(rest_[i])) != word[i]) return false;
    }
    rest_.remove_prefix(word.size());
    return true;
  }

 private:
  std::string_view rest_;
};

}  // namespace lipbench
