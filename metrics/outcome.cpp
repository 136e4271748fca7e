#include "metrics/outcome.h"

#include <fstream>
#include <set>
#include <sstream>

namespace lipbench {

namespace {

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> parts;
  std::string::size_type start = 0;
  while (true) {
    const auto end = text.find(sep, start);
    parts.push_back(text.substr(start, end - start));
    if (end == std::string::npos) return parts;
    start = end + 1;
  }
}

/// Reads a field of a record into `out`; an error message when it is missing or mistyped.
template <typename T>
bool read_field(const nlohmann::json& record, const char* name, T& out, std::string& error,
                bool required = true) {
  const auto it = record.find(name);
  if (it == record.end() || it->is_null()) {
    if (required) error = std::string("missing field \"") + name + "\"";
    return !required;
  }
  if constexpr (std::is_same_v<T, bool>) {
    if (!it->is_boolean()) {
      error = std::string("field \"") + name + "\" is not a boolean";
      return false;
    }
  } else if constexpr (std::is_same_v<T, std::string>) {
    if (!it->is_string()) {
      error = std::string("field \"") + name + "\" is not a string";
      return false;
    }
  } else if constexpr (std::is_integral_v<T>) {
    if (!it->is_number_integer()) {
      error = std::string("field \"") + name + "\" is not an integer";
      return false;
    }
  } else {
    if (!it->is_number()) {
      error = std::string("field \"") + name + "\" is not a number";
      return false;
    }
  }
  out = it->get<T>();
  return true;
}

}  // namespace

Result<TrialKeyParts> split_trial_id(const std::string& id) {
  const std::vector<std::string> f = split(id, ':');
  bool empty_field = false;
  for (const auto& s : f) empty_field = empty_field || s.empty();
  if ((f.size() != 4 && f.size() != 5) || empty_field) {
    return fail("malformed trial id '" + id +
                "' (expected EXPERIMENT:ENV:INSTRUCTION[:LEVEL]:CONSTRAINT)");
  }
  TrialKeyParts parts;
  parts.experiment = f[0];
  parts.env = f[1];
  parts.instruction = f[2];
  const auto dash = f[2].rfind('-');
  parts.group = dash == std::string::npos ? f[2] : f[2].substr(0, dash);
  if (f.size() == 5) parts.level = f[3];
  parts.constraint = f.back();
  return parts;
}

std::string to_string(const OutcomeKey& key) {
  std::string s = key.trial + " " + key.planner;
  if (key.repeat != 0) s += " #" + std::to_string(key.repeat);
  return s;
}

Result<OutcomeKey> outcome_key(const nlohmann::json& record) {
  if (!record.is_object()) return fail("not a JSON object");
  OutcomeKey key;
  std::string error;
  if (!read_field(record, "trial", key.trial, error) ||
      !read_field(record, "planner", key.planner, error) ||
      !read_field(record, "repeat", key.repeat, error, false)) {
    return fail(error);
  }
  if (key.repeat < 0) return fail("field \"repeat\" is negative");
  return key;
}

Result<TrialOutcome> parse_outcome(const nlohmann::json& record) {
  auto key = outcome_key(record);
  if (!key) return fail(key.error().message);
  TrialOutcome o;
  o.key = *key;
  auto parts = split_trial_id(o.key.trial);
  if (!parts) return fail(parts.error().message);
  o.parts = *parts;
  std::string e;
  const bool ok = read_field(record, "success", o.success, e) &&
                  read_field(record, "failure_kind", o.failure_kind, e, false) &&
                  read_field(record, "steps", o.steps, e) &&
                  read_field(record, "min_steps", o.min_steps, e) &&
                  read_field(record, "process_time_s", o.process_time_s, e) &&
                  read_field(record, "planner_time_s", o.planner_time_s, e, false) &&
                  read_field(record, "llm_time_s", o.llm_time_s, e, false) &&
                  read_field(record, "llm_time_source", o.llm_time_source, e, false) &&
                  read_field(record, "llm_calls", o.llm_calls, e, false) &&
                  read_field(record, "tokens_in", o.tokens_in, e, false) &&
                  read_field(record, "tokens_out", o.tokens_out, e, false) &&
                  read_field(record, "cache_hits", o.cache_hits, e, false) &&
                  read_field(record, "makespan_s", o.makespan_s, e, false) &&
                  read_field(record, "mode", o.mode, e, false) &&
                  read_field(record, "planner_name", o.planner_name, e, false);
  if (!ok) return fail(e);
  if (o.min_steps <= 0) return fail("field \"min_steps\" is not positive");
  if (o.steps < 0) return fail("field \"steps\" is negative");
  if (!o.success && o.failure_kind.empty()) o.failure_kind = "unknown";
  if (o.success) o.failure_kind.clear();
  return o;
}

MethodNames::MethodNames(std::span<const TrialOutcome> outcomes) {
  for (const auto& o : outcomes) names_.emplace(o.key.planner, o.method_name());
}

const std::string& MethodNames::operator()(const std::string& planner) const {
  auto it = names_.find(planner);
  return it == names_.end() ? planner : it->second;
}

Result<TrialsFile> read_trials_file(const std::filesystem::path& path) {
  TrialsFile file;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) return file;
    return fail(path.string() + ": cannot be read");
  }
  std::ostringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  std::set<OutcomeKey> seen;
  std::size_t start = 0;
  std::size_t line_number = 0;
  while (start < text.size()) {
    ++line_number;
    const auto end = text.find('\n', start);
    if (end == std::string::npos) {
      file.torn_last_line = true;
      break;
    }
    const std::string_view line(text.data() + start, end - start);
    start = end + 1;
    file.complete_bytes = start;
    if (line.find_first_not_of(" \t\r") == std::string_view::npos) continue;
    const std::string where = path.string() + ":" + std::to_string(line_number) + ": ";
    nlohmann::json record = nlohmann::json::parse(line, nullptr, false);
    if (record.is_discarded()) return fail(where + "not valid JSON");
    auto key = outcome_key(record);
    if (!key) return fail(where + key.error().message);
    if (!seen.insert(*key).second) {
      return fail(where + "trial " + to_string(*key) + " appears a second time");
    }
    file.records.push_back(std::move(record));
    file.line_numbers.push_back(line_number);
  }
  return file;
}

Result<std::vector<TrialOutcome>> parse_outcomes(const TrialsFile& file,
                                                 const std::filesystem::path& path) {
  std::vector<TrialOutcome> outcomes;
  outcomes.reserve(file.records.size());
  for (std::size_t i = 0; i < file.records.size(); ++i) {
    auto o = parse_outcome(file.records[i]);
    if (!o) {
      const auto key = outcome_key(file.records[i]);
      const std::string line =
          i < file.line_numbers.size() ? ":" + std::to_string(file.line_numbers[i]) : "";
      return fail(path.string() + line + ": trial " + (key ? to_string(*key) : "?") + ": " +
                  o.error().message);
    }
    outcomes.push_back(std::move(*o));
  }
  return outcomes;
}

}  // namespace lipbench
