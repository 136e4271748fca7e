#pragma once
// Reading a whole input file (or standard input) into memory with a size bound, so that a
// directory, /dev/zero or a huge file gives one clear error naming it instead of "unexpected end
// of input" or an exhausted memory.

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>

#include "util/result.h"

namespace lipbench {

/// The default bound on an input file read by the program: 64 MiB, some thousand times the
/// largest shipped scenario document and room for a 3000 x 3000 `assign` matrix.
inline constexpr std::size_t kMaxInputBytes = std::size_t{64} << 20;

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

/// Reads file descriptor `fd` (named `name` in errors) to its end, failing when it holds more
/// than `max_bytes` (the read stops there, so an endless stream such as /dev/zero is refused,
/// not exhausted). Does not close `fd`.
inline Result<std::string> read_bounded(int fd, const std::string& name,
                                        std::size_t max_bytes = kMaxInputBytes) {
  std::string text;
  std::size_t used = 0;
  while (true) {
    if (text.size() - used < (std::size_t{1} << 16)) {
      text.resize(
          std::min(std::max<std::size_t>(2 * text.size(), std::size_t{1} << 16), max_bytes + 1));
    }
    if (used == text.size()) {
      return fail(name + ": larger than the limit of " + describe_bytes(max_bytes) +
                  " for an input file");
    }
    const ssize_t count = ::read(fd, text.data() + used, text.size() - used);
    if (count < 0 && errno == EINTR) continue;
    if (count < 0) return fail(name + ": cannot read: " + std::strerror(errno));
    if (count == 0) break;
    used += static_cast<std::size_t>(count);
  }
  if (used > max_bytes) {
    return fail(name + ": larger than the limit of " + describe_bytes(max_bytes) +
                " for an input file");
  }
  text.resize(used);
  return text;
}

/// Reads the file at `path` whole. The errors name the path: it is a directory, it cannot be
/// opened (with the system's reason, e.g. "No such file or directory"), or it exceeds
/// `max_bytes`.
inline Result<std::string> read_text_file(const std::filesystem::path& path,
                                          std::size_t max_bytes = kMaxInputBytes) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    return fail(path.string() + ": is a directory, not a file");
  }
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return fail(path.string() + ": cannot open: " + std::strerror(errno));
  // A regular file's size is known without reading it; devices and pipes are read up to the
  // bound.
  struct stat status {};
  if (::fstat(fd, &status) == 0 && S_ISREG(status.st_mode) &&
      static_cast<std::uintmax_t>(status.st_size) > max_bytes) {
    ::close(fd);
    return fail(path.string() + ": larger than the limit of " + describe_bytes(max_bytes) +
                " for an input file");
  }
  Result<std::string> text = read_bounded(fd, path.string(), max_bytes);
  ::close(fd);
  return text;
}

}  // namespace lipbench
