#pragma once
// What a run records about the program that made it: the source tree's git revision, the
// versions of lipbench and its libraries, the command line, and the paper's values shipped with
// the source tree.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace lipbench::experiments {

/// The git revision of the source tree the program was built from ("<hash>" or "<hash>-dirty"),
/// "unknown" when it cannot be found.
std::string git_revision();

/// The versions of lipbench and of what it was built with.
nlohmann::json build_versions();

/// The command line of this process, read from /proc/self/cmdline (empty when unavailable), with
/// the secrets of every URL in it redacted (llm::redact_urls).
std::vector<std::string> process_command_line();

/// The published values: PREFIX/share/lipbench/results/paper/tables.json for an installed
/// program, else <source>/results/paper/tables.json.
std::filesystem::path default_paper_file();

}  // namespace lipbench::experiments
