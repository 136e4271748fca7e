#pragma once
// Reading a whole input file (or standard input) into memory with a size bound, so that a
// directory, /dev/zero or a huge file gives one clear error naming it instead of "unexpected end
// of input" or an exhausted memory.

#include <cerrno>
#include <cstddef>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <istream>
#include <string>

#include "util/result.h"

namespace lipbench {

/// The default bound on an input file read by the program: 256 MiB.
inline constexpr std::size_t kMaxInputBytes = std::size_t{256} << 20;

/// "1.5 MiB"-style size for messages.
inline std::string describe_bytes(std::size_t bytes) {
  const char* units[] = {"bytes", "KiB", "MiB", "GiB"};
  double value = static_cast<double>(bytes);
  int unit = 0;
  while (value >= 1024.0 && unit < 3) {
    value /= 1024.0;
    ++unit;
  }
  std::string text = std::to_string(value);
  text.erase(text.find('.') + (unit == 0 ? 0 : 2));
  return text + " " + units[unit];
}

/// Reads all of `in` (named `name` in errors), failing when it holds more than `max_bytes`
/// (the read stops there, so an endless stream such as /dev/zero is refused, not exhausted).
inline Result<std::string> read_bounded(std::istream& in, const std::string& name,
                                        std::size_t max_bytes = kMaxInputBytes) {
  std::string text;
  char buffer[1 << 16];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
    const auto count = static_cast<std::size_t>(in.gcount());
    if (text.size() + count > max_bytes) {
      return fail(name + ": larger than the limit of " + describe_bytes(max_bytes) +
                  " for an input file");
    }
    text.append(buffer, count);
    if (!in) break;
  }
  if (in.bad()) return fail(name + ": cannot read: " + std::strerror(errno));
  return text;
}

/// Reads the file at `path` whole. The errors name the path: it is a directory, it cannot be
/// opened (with the system's reason, e.g. "No such file or directory"), or it exceeds
/// `max_bytes`.
inline Result<std::string> read_text_file(const std::filesystem::path& path,
                                          std::size_t max_bytes = kMaxInputBytes) {
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(path, error);
  if (status.type() == std::filesystem::file_type::directory) {
    return fail(path.string() + ": is a directory, not a file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(path.string() + ": cannot open: " + std::strerror(errno));
  return read_bounded(in, path.string(), max_bytes);
}

}  // namespace lipbench
