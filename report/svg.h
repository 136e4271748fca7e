#pragma once
// A small writer of SVG documents for the report's pictures. Every picture is a standalone,
// well-formed SVG 1.1 document that also works inline in HTML: styling is carried by
// presentation attributes (no <style>, no ids, no markers), so that thousands of pictures can sit
// in one page without clashing. Lengths are in SVG user units (pixels at 100 % zoom).

#include <string>
#include <string_view>

namespace lipbench::report {

/// Horizontal alignment of a text element (SVG text-anchor).
enum class Anchor { start, middle, end };

/// Builds one SVG document; elements are appended in paint order.
class Svg {
 public:
  /// A document of `width` x `height` (positive) whose root carries `css_class` and the
  /// accessible label `label` (also its <title>).
  Svg(double width, double height, std::string_view css_class, std::string_view label);

  /// Opens a group <g class="css_class" extra> with an optional tooltip (<title>). `extra` is
  /// raw attribute text (already escaped, e.g. from attribute()) or empty.
  void begin_group(std::string_view css_class, std::string_view tooltip = {},
                   std::string_view extra = {});
  /// Closes the innermost open group; throws std::logic_error when none is open.
  void end_group();

  /// A rectangle; `style` is raw presentation-attribute text (fill="..." stroke="...").
  void rect(double x, double y, double width, double height, std::string_view style,
            double corner_radius = 0);
  /// A straight line.
  void line(double x1, double y1, double x2, double y2, std::string_view style);
  /// A path with data `d` (numbers and commands only).
  void path(std::string_view d, std::string_view style);
  /// Text at a baseline point; the text is escaped. `style` as for rect (font-size etc.).
  void text(double x, double y, std::string_view text, std::string_view style,
            Anchor anchor = Anchor::start);

  /// The document; throws std::logic_error when a group is still open. The Svg is unchanged.
  std::string str() const;

 private:
  std::string head_;
  std::string body_;
  int open_groups_ = 0;
};

/// The presentation attribute of the monospace font the pictures use for skill text (its width
/// per character is what monospace_width() estimates).
inline constexpr const char* kMonospaceFont = " font-family=\"DejaVu Sans Mono, monospace\"";

/// ` name="value"` with the value escaped, for the `extra` and `style` parameters.
std::string attribute(std::string_view name, std::string_view value);

/// A number as SVG writes it: at most two decimals, no trailing zeros ("12.5", "3").
std::string number(double value);

/// `text` cut to at most `max_chars` characters (UTF-8 aware), with "…" at the end when cut;
/// empty when max_chars < 1.
std::string truncate(std::string_view text, int max_chars);

/// The width [px] of `chars` characters of monospace text at `font_size` [px], as the report
/// estimates it (0.6 em per character) to size boxes without measuring fonts.
double monospace_width(std::size_t chars, double font_size);

/// Number of characters (UTF-8 code points) in `text`.
std::size_t char_count(std::string_view text);

}  // namespace lipbench::report
