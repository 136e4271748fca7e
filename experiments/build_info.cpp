#include "experiments/build_info.h"

#include <fmt/format.h>
#include <CLI/Version.hpp>

#include <cstdio>
#include <fstream>

#include "llm/backend_factory.h"
#include "util/install_paths.h"

#ifndef LIPBENCH_SOURCE_DIR
#define LIPBENCH_SOURCE_DIR "."
#endif
#ifndef LIPBENCH_VERSION
#define LIPBENCH_VERSION "unknown"
#endif

namespace lipbench::experiments {

namespace {

/// The output of a command without its trailing newlines, "" when it cannot run or fails.
std::string command_output(const std::string& command) {
  std::FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return "";
  std::string out;
  char buffer[256];
  while (std::fgets(buffer, sizeof buffer, pipe)) out += buffer;
  if (pclose(pipe) != 0) return "";
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace

std::string git_revision() {
  const std::string dir = shell_quote(LIPBENCH_SOURCE_DIR);
  const std::string hash = command_output("git -C " + dir + " rev-parse HEAD 2>/dev/null");
  if (hash.empty()) return "unknown";
  const std::string changes =
      command_output("git -C " + dir + " status --porcelain --untracked-files=no 2>/dev/null");
  return changes.empty() ? hash : hash + "-dirty";
}

nlohmann::json build_versions() {
  return {
      {"lipbench", LIPBENCH_VERSION},
      {"compiler", fmt::format("{} {}", "g++", __VERSION__)},
      {"cplusplus", __cplusplus},
      {"nlohmann_json", fmt::format("{}.{}.{}", NLOHMANN_JSON_VERSION_MAJOR,
                                    NLOHMANN_JSON_VERSION_MINOR, NLOHMANN_JSON_VERSION_PATCH)},
      {"cli11", CLI11_VERSION},
      {"fmt", FMT_VERSION},
  };
}

std::vector<std::string> process_command_line() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::vector<std::string> args;
  std::string arg;
  while (std::getline(in, arg, '\0')) args.push_back(llm::redact_urls(arg));
  return args;
}

std::filesystem::path default_paper_file() {
  if (const auto share = installed_data_dir(); !share.empty()) {
    return share / "results" / "paper" / "tables.json";
  }
  return std::filesystem::path(LIPBENCH_SOURCE_DIR) / "results" / "paper" / "tables.json";
}

}  // namespace lipbench::experiments
