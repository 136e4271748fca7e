#pragma once
// Where an installed lipbench finds its data: `cmake --install` puts the scenarios and the paper's
// values under PREFIX/share/lipbench, and the program, in PREFIX/bin, finds them relative to its
// own location (/proc/self/exe), whatever the source tree does. Header only.

#include <filesystem>
#include <system_error>

namespace lipbench {

/// PREFIX/share/lipbench for the running program PREFIX/bin/lipbench when that folder exists;
/// empty otherwise (a program run from its build tree, or /proc unavailable).
inline std::filesystem::path installed_data_dir() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec || exe.empty()) return {};
  const std::filesystem::path share = exe.parent_path().parent_path() / "share" / "lipbench";
  if (!std::filesystem::is_directory(share, ec)) return {};
  return share;
}

}  // namespace lipbench
