#pragma once
// How durations are printed everywhere: seconds rounded to a few decimals, without trailing
// zeros, with the unit ("1 s", "0.25 s", "-560 s", "117.23 s"). Header only.

#include <cmath>
#include <cstdio>
#include <string>

namespace lipbench {

/// `seconds` rounded to `decimals` (0 to 9) decimal places, trailing zeros and a trailing point
/// removed, followed by " s": 1 -> "1 s", 0.250 -> "0.25 s", -560 -> "-560 s"; "inf s",
/// "-inf s" and "nan s" for values that are not finite.
inline std::string format_seconds(double seconds, int decimals = 3) {
  if (std::isnan(seconds)) return "nan s";
  if (std::isinf(seconds)) return seconds > 0 ? "inf s" : "-inf s";
  decimals = decimals < 0 ? 0 : decimals > 9 ? 9 : decimals;
  char text[400];  // the integer part of a finite double has at most 309 digits
  std::snprintf(text, sizeof text, "%.*f", decimals, seconds);
  std::string out = text;
  if (out.find('.') != std::string::npos) {
    while (out.back() == '0') out.pop_back();
    if (out.back() == '.') out.pop_back();
  }
  if (out == "-0") out = "0";
  return out + " s";
}

}  // namespace lipbench
