#pragma once
// The files of a run directory (docs/running-experiments.md) that hold its state: manifest.json,
// trials.jsonl and the lock. One torn-line policy for every reader (`run --resume`, `merge`,
// `report`): a last line without its newline was being written when the writer died; it is left
// out with one warning, and `run --resume` rewrites the file without it. Every record is
// validated when read; a corrupt record is an error naming the file and line.

#include <cstddef>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "metrics/outcome.h"

namespace lipbench::experiments {

/// The version of the manifest layout.
inline constexpr int kManifestFormat = 1;

/// DIR/manifest.json.
std::filesystem::path manifest_path(const std::filesystem::path& dir);
/// DIR/trials.jsonl.
std::filesystem::path trials_path(const std::filesystem::path& dir);
/// DIR/.lipbench.lock, the lock file of a run in progress.
std::filesystem::path lock_path(const std::filesystem::path& dir);

/// Reads DIR/manifest.json; throws std::runtime_error naming the file when it is missing or not
/// a manifest (an object with a "run" object).
nlohmann::json read_manifest(const std::filesystem::path& dir);

/// Writes DIR/manifest.json through a temporary file and a rename, so that a reader never sees a
/// half-written manifest. Throws std::runtime_error naming the file on failure.
void write_manifest(const std::filesystem::path& dir, const nlohmann::json& manifest);

/// The JSON paths at which two manifests' "run" objects differ (the settings a resumed or merged
/// run must share), each with both values; empty when they agree.
std::vector<std::string> run_differences(const nlohmann::json& a, const nlohmann::json& b);

/// Replaces a text file whole through a temporary file and a rename (util/text_file.h's
/// replace_file), so that a failed or killed write leaves the previous file intact; throws
/// std::runtime_error naming it when it cannot be written.
void write_text(const std::filesystem::path& path, const std::string& text);

/// The records of a trials.jsonl file, every one validated.
struct RunRecords {
  std::vector<nlohmann::json> records;  ///< in file order
  std::vector<TrialOutcome> outcomes;   ///< records[i] parsed
  bool torn_last_line = false;          ///< a torn last line was left out
};

/// Reads a trials.jsonl file under the torn-line policy (a missing file reads as empty). Throws
/// std::runtime_error "PATH:LINE: ..." for a line that is not a valid record (not JSON, a field
/// missing or mistyped, a key repeated).
RunRecords read_run_records(const std::filesystem::path& path);

/// The failure kind of a trial that hit an infrastructure error (harness/trial_runner.h).
bool is_errored(const TrialOutcome& outcome);

/// What `run --resume` keeps of a run directory.
struct ResumeState {
  std::set<OutcomeKey> done;    ///< records kept: not run again
  std::size_t errored = 0;      ///< errored records dropped: run again
  bool torn_last_line = false;  ///< a torn last line was dropped
};

/// Prepares DIR/trials.jsonl for resuming a run of the units `wanted`: reads it (validated, under
/// the torn-line policy), checks that every record is one of `wanted`, and rewrites it without
/// the torn line and the errored records, which run again. Throws std::runtime_error naming the
/// file (and line) on a corrupt record or a record of another run. `kept`, when given, receives
/// the records kept, in the order of the file.
ResumeState prepare_resume(const std::filesystem::path& dir, const std::set<OutcomeKey>& wanted,
                           std::vector<nlohmann::json>* kept = nullptr);

/// Removes the files of a previous run from DIR (a fresh `reproduce`): its records, manifest,
/// tables, report and trial pages, and its studies (studies.*, ablation/, same-model/). Its default
/// response cache goes too when that run used the reference model: an offline deterministic model's
/// cache holds nothing that cannot be recomputed in seconds, and a stale one would hide a change to
/// the model that did not raise its version. A cache of any other backend is kept.
void remove_previous_run(const std::filesystem::path& dir, bool default_cache);

/// An exclusive lock on a run directory for the life of the object (flock on lock_path(dir),
/// which holds the owner's PID), so that two processes never write one run.
class RunLock {
 public:
  /// Takes the lock; throws std::runtime_error "DIR is in use by another lipbench process (PID
  /// N)" when another process holds it, or naming the lock file when it cannot be made.
  explicit RunLock(const std::filesystem::path& dir);
  ~RunLock();
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace lipbench::experiments
