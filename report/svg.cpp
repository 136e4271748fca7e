#include "report/svg.h"

#include <fmt/format.h>

#include <array>
#include <charconv>
#include <cmath>
#include <stdexcept>

#include "util/xml.h"

namespace lipbench::report {

namespace {

const char* anchor_name(Anchor anchor) {
  switch (anchor) {
    case Anchor::middle:
      return "middle";
    case Anchor::end:
      return "end";
    case Anchor::start:
      break;
  }
  return "start";
}

bool continuation_byte(char c) { return (static_cast<unsigned char>(c) & 0xC0) == 0x80; }

}  // namespace

Svg::Svg(double width, double height, std::string_view css_class, std::string_view label) {
  if (!(width > 0) || !(height > 0)) throw std::invalid_argument("Svg: size must be positive");
  head_ = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"{0}\" height=\"{1}\" "
      "viewBox=\"0 0 {0} {1}\"{2} role=\"img\"{3} font-family=\"DejaVu Sans, Arial, "
      "sans-serif\">\n<title>{4}</title>\n",
      number(width), number(height), attribute("class", css_class), attribute("aria-label", label),
      xml_escape(label));
}

void Svg::begin_group(std::string_view css_class, std::string_view tooltip,
                      std::string_view extra) {
  body_ += "<g" + attribute("class", css_class) + std::string(extra) + ">";
  if (!tooltip.empty()) body_ += "<title>" + xml_escape(tooltip) + "</title>";
  body_ += "\n";
  ++open_groups_;
}

void Svg::end_group() {
  if (open_groups_ == 0) throw std::logic_error("Svg::end_group without an open group");
  --open_groups_;
  body_ += "</g>\n";
}

void Svg::rect(double x, double y, double width, double height, std::string_view style,
               double corner_radius) {
  body_ += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\"", number(x), number(y),
                       number(std::max(0.0, width)), number(std::max(0.0, height)));
  if (corner_radius > 0) body_.append(" rx=\"").append(number(corner_radius)) += '"';
  body_.append(style).append("/>\n");
}

void Svg::line(double x1, double y1, double x2, double y2, std::string_view style) {
  body_ += fmt::format("<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\"{}/>\n", number(x1),
                       number(y1), number(x2), number(y2), style);
}

void Svg::path(std::string_view d, std::string_view style) {
  body_ += "<path" + attribute("d", d) + std::string(style) + "/>\n";
}

void Svg::text(double x, double y, std::string_view text, std::string_view style, Anchor anchor) {
  body_ += fmt::format("<text x=\"{}\" y=\"{}\"", number(x), number(y));
  if (anchor != Anchor::start) body_.append(" text-anchor=\"").append(anchor_name(anchor)) += '"';
  body_.append(style).append(">").append(xml_escape(text)).append("</text>\n");
}

std::string Svg::str() const {
  if (open_groups_ != 0) throw std::logic_error("Svg::str with an open group");
  return head_ + body_ + "</svg>\n";
}

std::string attribute(std::string_view name, std::string_view value) {
  std::string out(" ");
  out.append(name).append("=\"").append(xml_escape(value)).append("\"");
  return out;
}

std::string number(double value) {
  if (!std::isfinite(value)) throw std::invalid_argument("Svg: a coordinate is not finite");
  // std::to_chars with a precision writes what printf's "%.2f" writes (fmt's "{:.2f}" alike);
  // 309 integer digits, the point and two decimals fit.
  std::array<char, 320> digits;
  char* end = std::to_chars(digits.data(), digits.data() + digits.size(), value,
                            std::chars_format::fixed, 2)
                  .ptr;
  while (end[-1] == '0') --end;
  if (end[-1] == '.') --end;
  const std::string_view s(digits.data(), static_cast<std::size_t>(end - digits.data()));
  return s == "-0" ? "0" : std::string(s);
}

std::size_t char_count(std::string_view text) {
  std::size_t n = 0;
  for (char c : text) n += continuation_byte(c) ? 0 : 1;
  return n;
}

std::string truncate(std::string_view text, int max_chars) {
  if (max_chars < 1) return "";
  if (char_count(text) <= static_cast<std::size_t>(max_chars)) return std::string(text);
  // Keep max_chars - 1 code points and add the ellipsis.
  std::size_t kept = 0, i = 0;
  for (; i < text.size(); ++i) {
    if (continuation_byte(text[i])) continue;
    if (kept == static_cast<std::size_t>(max_chars - 1)) break;
    ++kept;
  }
  return std::string(text.substr(0, i)) + "…";
}

double monospace_width(std::size_t chars, double font_size) {
  return 0.6 * font_size * static_cast<double>(chars);
}

}  // namespace lipbench::report
