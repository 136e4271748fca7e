#pragma once
// Reading a whole input file (or standard input) into memory with a size bound, so that a
// directory, /dev/zero or a huge file gives one clear error naming it instead of "unexpected end
// of input" or an exhausted memory; and replacing a file whole, so that a write that fails or is
// killed half-way leaves the previous file as it was.

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <system_error>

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

/// The temporary file `replace_file` writes beside `path` before renaming it over `path`:
/// `path` with ".tmp" appended.
inline std::filesystem::path replacement_path(const std::filesystem::path& path) {
  auto temporary = path;
  temporary += ".tmp";
  return temporary;
}

/// Whether `replace_file` flushes the new text to the disk before the rename. `yes` (the default)
/// also keeps the old file or the new one whole through a power cut; `no` keeps it whole through a
/// failed or killed write only and saves an fsync, for files regenerated from others (the report's
/// per-trial pages, thousands in a run).
enum class SyncToDisk { yes, no };

/// Replaces the file at `path` with what `write` puts on the stream it is given: the text goes to
/// `replacement_path(path)`, is flushed to the disk and then renamed over `path`, so that a reader
/// sees the old file or the new one whole, never a part. A writer that sets the stream's failbit
/// or badbit (or a write the system refuses: a full disk, a file-size limit) fails the
/// replacement. On failure `path` is untouched, the temporary file is removed and the error names
/// `path` with the system's reason. A process killed mid-write leaves `path` intact and at most
/// the temporary file, which the next replacement overwrites.
inline Status<> replace_file(const std::filesystem::path& path,
                             const std::function<void(std::ostream&)>& write,
                             SyncToDisk sync = SyncToDisk::yes) {
  const std::filesystem::path temporary = replacement_path(path);
  const auto failed = [&](const std::string& reason) -> Status<> {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    return fail(path.string() + ": cannot be written: " + reason);
  };
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) return failed(std::strerror(errno));
    errno = 0;
    write(out);
    out.flush();
    const int write_errno = errno;
    out.close();
    if (!out) return failed(write_errno != 0 ? std::strerror(write_errno) : "write error");
  }
  // The data reaches the disk before the rename makes it the file (a power cut then leaves the
  // old file or the new one).
  if (sync == SyncToDisk::yes) {
    const int fd = ::open(temporary.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0 || ::fsync(fd) != 0) {
      const int sync_errno = errno;
      if (fd >= 0) ::close(fd);
      return failed(std::strerror(sync_errno));
    }
    ::close(fd);
  }
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) return failed(error.message());
  return Ok{};
}

/// Replaces the file at `path` with `text`, as `replace_file` above.
inline Status<> replace_file(const std::filesystem::path& path, const std::string& text,
                             SyncToDisk sync = SyncToDisk::yes) {
  return replace_file(
      path, [&](std::ostream& out) { out << text; }, sync);
}

/// Replaces the file at `path` with `text`, as `replace_file` above, for callers where a file
/// that cannot be written is an error of the whole command; throws std::runtime_error with
/// replace_file's message (naming `path`).
inline void replace_file_or_throw(const std::filesystem::path& path, const std::string& text,
                                  SyncToDisk sync = SyncToDisk::yes) {
  const Status<> written = replace_file(path, text, sync);
  if (!written) throw std::runtime_error(written.error().message);
}

}  // namespace lipbench
