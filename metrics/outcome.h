#pragma once
// Trial outcomes as the metrics see them: the fields of one trials.jsonl line (the trial record
// of `lipbench plan --json`, docs/trial-record.md) that the tables need, parsed without the
// harness, and the reader of a trials.jsonl file that tells a torn last line (a killed writer)
// from a corrupt line.

#include <cstdint>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <tuple>
#include <vector>

#include "util/result.h"

namespace lipbench {

/// The parts of a trial id: "exp1:A:G2-07:C3" or "exp2:C:E2-07:L3:C1".
struct TrialKeyParts {
  std::string experiment;   ///< "exp1"
  std::string env;          ///< "A"
  std::string instruction;  ///< "G2-07"
  std::string group;        ///< the instruction id before its last '-': "G2"
  std::string level;        ///< "" outside Experiment 2
  std::string constraint;   ///< "C3"
};

/// Splits a trial id into its parts; an error naming the id when it has neither four nor five
/// non-empty ':'-separated fields.
Result<TrialKeyParts> split_trial_id(const std::string& id);

/// What identifies one line of trials.jsonl: the trial, the planner and the repeat index (0
/// when the record has no "repeat" field).
struct OutcomeKey {
  std::string trial;
  std::string planner;
  int repeat = 0;
  auto operator<=>(const OutcomeKey&) const = default;
};

/// "trial planner" or "trial planner #repeat" for messages.
std::string to_string(const OutcomeKey& key);

/// The key of a trial record; an error when "trial" or "planner" is missing or not a string, or
/// "repeat" is present but not a non-negative integer.
Result<OutcomeKey> outcome_key(const nlohmann::json& record);

/// The fields of a trial record used by the metrics.
struct TrialOutcome {
  OutcomeKey key;
  TrialKeyParts parts;       ///< from key.trial
  bool success = false;      ///< S_i
  std::string failure_kind;  ///< "" on success
  int steps = 0;             ///< p_i
  int min_steps = 1;         ///< l_i
  double process_time_s = 0;
  double planner_time_s = 0;
  double llm_time_s = 0;
  std::string llm_time_source;  ///< "modelled", "replayed", "live", "mixed", "none"
  std::int64_t llm_calls = 0;
  std::int64_t tokens_in = 0;
  std::int64_t tokens_out = 0;
  std::int64_t cache_hits = 0;
  double makespan_s = 0;
  std::string mode;  ///< "sync" or "async"
  /// The record's "planner_name": how tables and reports show the planner (the registry's
  /// display name, "LiP-LLM"); empty when the record has none.
  std::string planner_name;

  /// planner_name, or key.planner when that is empty.
  const std::string& method_name() const {
    return planner_name.empty() ? key.planner : planner_name;
  }
};

/// The display names of the planner rows of a set of outcomes (their records' "planner_name").
class MethodNames {
 public:
  MethodNames() = default;
  /// The names the outcomes carry; the first one found for a row wins.
  explicit MethodNames(std::span<const TrialOutcome> outcomes);
  /// The display name of a planner row ("lip-llm" -> "LiP-LLM"); the row itself when unknown.
  const std::string& operator()(const std::string& planner) const;

 private:
  std::map<std::string, std::string> names_;
};

/// Parses a trial record; an error naming the first missing or mistyped field.
Result<TrialOutcome> parse_outcome(const nlohmann::json& record);

/// The lines of a trials.jsonl file.
struct TrialsFile {
  std::vector<nlohmann::json> records;    ///< every complete line, in file order
  std::vector<std::size_t> line_numbers;  ///< per record: its line in the file, from 1
  /// True when the file did not end with a newline: its last line was being written when the
  /// writer died. It is not in `records`.
  bool torn_last_line = false;
  std::uintmax_t complete_bytes = 0;  ///< length of the file up to and including the last '\n'
};

/// Reads a trials.jsonl file; a missing file reads as empty. A line that is not a JSON object
/// with a valid key, or a repeated key, is an error naming the file and the line number; a last
/// line without its newline is reported as torn instead (empty lines are skipped).
Result<TrialsFile> read_trials_file(const std::filesystem::path& path);

/// Parses every record of a file read by read_trials_file; errors name the file, the line and
/// the trial ("PATH:LINE: trial KEY: ...").
Result<std::vector<TrialOutcome>> parse_outcomes(const TrialsFile& file,
                                                 const std::filesystem::path& path);

}  // namespace lipbench
