#pragma once
// Escaping text for XML and HTML (SVG files, report pages): the five markup characters become
// entities and characters XML 1.0 does not allow (control characters other than tab, newline and
// carriage return) are dropped, so that any trace text can be written into a well-formed document.

#include <string>
#include <string_view>

namespace lipbench {

/// `text` with &, <, >, " and ' replaced by entities and disallowed control characters removed.
/// Valid for element content and for attribute values in either quote style. Bytes >= 0x80 are
/// copied unchanged (UTF-8 stays UTF-8).
inline std::string xml_escape(std::string_view text) {
  const auto plain = [](char c) {
    switch (c) {
      case '&':
      case '<':
      case '>':
      case '"':
      case '\'':
        return false;
      default:
        return static_cast<unsigned char>(c) >= 0x20 || c == '\t' || c == '\n' || c == '\r';
    }
  };
  std::string out;
  out.reserve(text.size());
  std::size_t i = 0;
  while (true) {
    // The run of characters that stay as they are, copied at once.
    std::size_t j = i;
    while (j < text.size() && plain(text[j])) ++j;
    out.append(text, i, j - i);
    if (j == text.size()) return out;
    switch (text[j]) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:  // a control character XML does not allow: dropped
        break;
    }
    i = j + 1;
  }
}

}  // namespace lipbench
