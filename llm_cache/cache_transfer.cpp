// Moving cache entries in and out as JSON lines (`lipbench cache export` / `import`).

#include "llm_cache/cache_internal.h"
#include "util/durations.h"

#include <sqlite3.h>
#include <cmath>

#include <istream>
#include <ostream>

namespace lipbench::llm {

using namespace cache_detail;

LlmResult<std::int64_t> ResponseCache::export_jsonl(std::ostream& out) {
  std::lock_guard lock(mutex_);
  if (auto flushed = flush_unlocked(); !flushed) return Unexpected<LlmError>{flushed.error()};
  Statement st;
  const std::string sql = std::string("SELECT ") + kColumns + " FROM responses ORDER BY key";
  if (sqlite3_prepare_v2(db_->db, sql.c_str(), -1, &st.stmt, nullptr) != SQLITE_OK) {
    return cache_error(path_, "cannot read: " + sqlite_message(db_->db));
  }
  std::int64_t count = 0;
  int rc;
  while ((rc = sqlite3_step(st.stmt)) == SQLITE_ROW) {
    const CacheEntry e = read_entry(st.stmt);
    json line = {{"key", e.key},
                 {"operation", e.operation},
                 {"request", json::parse(e.request, nullptr, false)},
                 {"response", json::parse(e.response, nullptr, false)},
                 {"tokens_in", e.tokens_in},
                 {"tokens_out", e.tokens_out},
                 {"latency_s", e.latency_s},
                 {"latency_source", to_string(e.latency_source)},
                 {"recorded_at", e.recorded_at},
                 {"backend_version", e.backend_version}};
    out << dump(line) << '\n';
    ++count;
  }
  if (rc != SQLITE_DONE) return cache_error(path_, "cannot read: " + sqlite_message(db_->db));
  if (!out) return cache_error(path_, "export: cannot write the output");
  return count;
}

LlmResult<ImportSummary> ResponseCache::import_jsonl(std::istream& in, bool replace) {
  // Parse and check everything first, so that a bad line imports nothing.
  std::vector<CacheEntry> entries;
  std::string line;
  std::int64_t line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    auto bad = [&](const std::string& why) {
      return cache_error(path_, "import line " + std::to_string(line_number) + ": " + why);
    };
    const json j = json::parse(line, nullptr, false);
    if (!j.is_object()) return bad("not a JSON object");
    for (const char* field : {"key", "operation", "request", "response", "tokens_in", "tokens_out",
                              "latency_s", "latency_source", "recorded_at", "backend_version"}) {
      if (!j.contains(field)) return bad(std::string("missing field \"") + field + "\"");
    }
    if (!j["key"].is_string() || !j["operation"].is_string() || !j["request"].is_object() ||
        !j["response"].is_object() || !j["tokens_in"].is_number_integer() ||
        !j["tokens_out"].is_number_integer() || !j["latency_s"].is_number() ||
        !j["latency_source"].is_string() || !j["recorded_at"].is_string() ||
        !j["backend_version"].is_string()) {
      return bad("a field has the wrong type");
    }
    CacheEntry e;
    e.key = j["key"].get<std::string>();
    e.operation = j["operation"].get<std::string>();
    e.request = dump(j["request"]);
    e.response = dump(j["response"]);
    e.tokens_in = j["tokens_in"].get<std::int64_t>();
    e.tokens_out = j["tokens_out"].get<std::int64_t>();
    e.latency_s = j["latency_s"].get<double>();
    if (!std::isfinite(e.latency_s) || e.latency_s < 0.0) {
      return bad("latency_s " + format_seconds(e.latency_s) + " is negative or not finite");
    }
    if (e.tokens_in < 0 || e.tokens_out < 0) return bad("a token count is negative");
    const auto source = parse_latency_source(j["latency_source"].get<std::string>());
    if (!source) return bad("unknown latency_source");
    e.latency_source = *source;
    e.recorded_at = j["recorded_at"].get<std::string>();
    e.backend_version = j["backend_version"].get<std::string>();
    if (request_key(e.request) != e.key) {
      return bad("key " + e.key + " is not the SHA-256 of its request");
    }
    auto backend = request_backend(e.request);
    if (!backend) return bad(backend.error().message);
    if (j["request"]["operation"] != e.operation)
      return bad("operation differs from the request's");
    if (auto ok = check_response(e.operation, e.response); !ok) return bad(ok.error().message);
    entries.push_back(std::move(e));
  }
  if (in.bad()) return cache_error(path_, "import: cannot read the input");

  ImportSummary summary;
  summary.lines = static_cast<std::int64_t>(entries.size());
  std::lock_guard lock(mutex_);
  if (auto flushed = flush_unlocked(); !flushed) return Unexpected<LlmError>{flushed.error()};
  if (exec(db_->db, "BEGIN IMMEDIATE") != SQLITE_OK) {
    return cache_error(path_, "cannot write: " + sqlite_message(db_->db));
  }
  for (const auto& e : entries) {
    auto written = insert_unlocked(e, replace);
    if (!written) {
      sqlite3_exec(db_->db, "ROLLBACK", nullptr, nullptr, nullptr);
      return Unexpected<LlmError>{written.error()};
    }
    (*written ? summary.inserted : summary.skipped) += 1;
  }
  if (exec(db_->db, "COMMIT") != SQLITE_OK) {
    const std::string message = sqlite_message(db_->db);
    sqlite3_exec(db_->db, "ROLLBACK", nullptr, nullptr, nullptr);
    return cache_error(path_, "cannot write: " + message);
  }
  return summary;
}

}  // namespace lipbench::llm
