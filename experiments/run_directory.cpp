#include "experiments/run_directory.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iostream>
#include <stdexcept>

#include "harness/trial_runner.h"
#include "llm_cache/response_cache.h"
#include "util/text_file.h"

namespace lipbench::experiments {

namespace {

void differences(const nlohmann::json& a, const nlohmann::json& b, const std::string& path,
                 std::vector<std::string>& out) {
  if (a.is_object() && b.is_object()) {
    std::set<std::string> keys;
    for (const auto& [k, v] : a.items()) keys.insert(k);
    for (const auto& [k, v] : b.items()) keys.insert(k);
    for (const auto& k : keys) {
      const nlohmann::json none;
      differences(a.contains(k) ? a[k] : none, b.contains(k) ? b[k] : none, path + "." + k, out);
    }
    return;
  }
  if (a != b) out.push_back(path + ": " + a.dump() + " vs " + b.dump());
}

void remove_file(const std::filesystem::path& path) {
  std::error_code ec;
  std::filesystem::remove(path, ec);
  if (ec) throw std::runtime_error(path.string() + ": cannot be removed: " + ec.message());
}

/// A record as one line of trials.jsonl (the form the executor writes).
std::string record_line(const nlohmann::json& record) {
  return record.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

}  // namespace

std::filesystem::path manifest_path(const std::filesystem::path& dir) {
  return dir / "manifest.json";
}

std::filesystem::path trials_path(const std::filesystem::path& dir) { return dir / "trials.jsonl"; }

std::filesystem::path lock_path(const std::filesystem::path& dir) { return dir / ".lipbench.lock"; }

void write_text(const std::filesystem::path& path, const std::string& text) {
  replace_file_or_throw(path, text);
}

nlohmann::json read_manifest(const std::filesystem::path& dir) {
  const auto path = manifest_path(dir);
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path.string() + ": cannot be read (not a run directory?)");
  nlohmann::json manifest = nlohmann::json::parse(in, nullptr, false);
  if (manifest.is_discarded()) throw std::runtime_error(path.string() + ": not valid JSON");
  if (!manifest.is_object() || !manifest.contains("run") || !manifest["run"].is_object()) {
    throw std::runtime_error(path.string() + ": not a lipbench run manifest (no \"run\" object)");
  }
  return manifest;
}

void write_manifest(const std::filesystem::path& dir, const nlohmann::json& manifest) {
  write_text(manifest_path(dir),
             manifest.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
}

std::vector<std::string> run_differences(const nlohmann::json& a, const nlohmann::json& b) {
  std::vector<std::string> out;
  differences(a.value("run", nlohmann::json()), b.value("run", nlohmann::json()), "run", out);
  return out;
}

RunRecords read_run_records(const std::filesystem::path& path) {
  auto file = read_trials_file(path);
  if (!file) throw std::runtime_error(file.error().message);
  auto outcomes = parse_outcomes(*file, path);
  if (!outcomes) throw std::runtime_error(outcomes.error().message);
  if (file->torn_last_line) {
    std::cerr << "lipbench: warning: " << path.string()
              << ": incomplete last line left out (the run was killed while writing it)\n";
  }
  return {std::move(file->records), std::move(*outcomes), file->torn_last_line};
}

bool is_errored(const TrialOutcome& outcome) { return outcome.failure_kind == kErroredKind; }

ResumeState prepare_resume(const std::filesystem::path& dir, const std::set<OutcomeKey>& wanted,
                           std::vector<nlohmann::json>* kept_records) {
  const auto path = trials_path(dir);
  RunRecords file = read_run_records(path);
  ResumeState state;
  state.torn_last_line = file.torn_last_line;
  std::string kept;
  for (std::size_t i = 0; i < file.records.size(); ++i) {
    const TrialOutcome& o = file.outcomes[i];
    if (!wanted.count(o.key)) {
      throw std::runtime_error(path.string() + ": trial " + to_string(o.key) +
                               " is not part of this run (another shard's or selection's file?)");
    }
    if (is_errored(o)) {
      ++state.errored;
      continue;
    }
    state.done.insert(o.key);
    kept += record_line(file.records[i]);
    if (kept_records) kept_records->push_back(std::move(file.records[i]));
  }
  if (state.torn_last_line || state.errored > 0) write_text(path, kept);
  return state;
}

void remove_previous_run(const std::filesystem::path& dir, bool default_cache) {
  if (default_cache && std::filesystem::exists(manifest_path(dir))) {
    nlohmann::json previous;
    try {
      previous = read_manifest(dir);
    } catch (const std::runtime_error&) {
      previous = nlohmann::json::object();
    }
    const nlohmann::json run = previous.value("run", nlohmann::json::object());
    const nlohmann::json llm = run.value("llm", nlohmann::json::object());
    if (llm.value("identity", nlohmann::json::object()).value("kind", std::string()) ==
        "reference") {
      const std::string cache = llm::default_cache_path(dir).string();
      for (const char* suffix : {"", "-wal", "-shm"}) remove_file(cache + suffix);
    }
  }
  for (const char* name :
       {"trials.jsonl", "manifest.json", "tables.md", "tables.csv", "tables.tex", "tables.json",
        "report.html", "studies.md", "studies.csv", "studies.json"}) {
    remove_file(dir / name);
  }
  // The report's trial pages and the runs of reproduce's studies.
  for (const char* folder : {"trials", "ablation", "same-model"}) {
    std::error_code ec;
    std::filesystem::remove_all(dir / folder, ec);
    if (ec) {
      throw std::runtime_error((dir / folder).string() + ": cannot be removed: " + ec.message());
    }
  }
}

RunLock::RunLock(const std::filesystem::path& dir) {
  const auto path = lock_path(dir);
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    throw std::runtime_error(path.string() + ": cannot be opened: " + std::strerror(errno));
  }
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    char buffer[32] = {};
    const ssize_t n = ::pread(fd_, buffer, sizeof buffer - 1, 0);
    ::close(fd_);
    fd_ = -1;
    if (error != EWOULDBLOCK) {
      throw std::runtime_error(path.string() + ": cannot be locked: " + std::strerror(error));
    }
    std::string pid(buffer, n > 0 ? static_cast<std::size_t>(n) : 0);
    while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' ')) pid.pop_back();
    throw std::runtime_error(dir.string() + " is in use by another lipbench process (PID " +
                             (pid.empty() ? std::string("unknown") : pid) + ")");
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, pid.data(), pid.size(), 0) < 0) {
    // The lock holds without the PID; a second process then names no PID.
  }
}

RunLock::~RunLock() {
  if (fd_ >= 0) ::close(fd_);  // closing the descriptor releases the lock
}

}  // namespace lipbench::experiments
