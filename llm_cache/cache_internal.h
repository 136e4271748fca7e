#pragma once
// What the parts of the response cache share: the format constants, the response codec, the
// SQLite helpers and the database handle. Internal to the llm_cache target.

#include <sqlite3.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "llm_cache/response_cache.h"

namespace lipbench::llm::cache_detail {

using nlohmann::json;

/// [ms] how long a statement retries while another process holds the database.
inline constexpr int kBusyTimeoutMs = 30000;
/// The "format" of an export and of the cache's metadata.
inline constexpr std::string_view kFormatName = "lipbench-llm-cache";
/// Version of the canonical request text. 2: the backend version joined the key (format 1 had
/// no "version" in "backend").
inline constexpr int kCanonicalFormat = 2;

/// Serialises JSON with invalid UTF-8 replaced rather than throwing: prompts are the caller's
/// bytes, and a key must always be computable.
std::string dump(const json& j);
/// The current UTC time as "YYYY-MM-DDTHH:MM:SSZ".
std::string utc_now();
/// `v` as JSON, null when not finite.
json number_or_null(double v);
/// The recorded form of a response.
std::string response_json(const GenerateResponse& r);
std::string response_json(const ScoreResponse& r);
/// Decodes a recorded response; the error text says what is wrong with it.
Result<GenerateResponse> decode_generate(const std::string& text);
Result<ScoreResponse> decode_score(const std::string& text);
/// Checks that `text` decodes as a response of `operation` ("generate" or "score").
Result<Ok> check_response(std::string_view operation, const std::string& text);
/// `text` cut to `max` characters with "..." when longer.
std::string shorten(std::string_view text, std::size_t max = 60);
/// A one-line description of a request for error messages.
std::string describe(const ModelIdentity& id, const GenerateRequest& r);
std::string describe(const ModelIdentity& id, const ScoreRequest& r);

// A prepared statement, finalized on destruction.
struct Statement {
  sqlite3_stmt* stmt = nullptr;
  Statement() = default;
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  ~Statement() { sqlite3_finalize(stmt); }
};

inline constexpr const char* kColumns =
    "key, operation, request, response, tokens_in, tokens_out, latency_s, latency_source, "
    "recorded_at, backend_version";

/// SQLite's message for the connection's last error.
std::string sqlite_message(sqlite3* db);
/// An ErrorKind::cache error naming the cache file.
Unexpected<LlmError> cache_error(const std::filesystem::path& path, const std::string& what);
/// Runs SQL without results; on SQLITE_BUSY retries up to a bounded total wait.
int exec(sqlite3* db, const char* sql);
/// Reads one integer (a PRAGMA or a count).
int query_int(sqlite3* db, const char* sql, std::int64_t& out);
/// Column i of the current row as text ("" for NULL).
std::string column_text(sqlite3_stmt* stmt, int i);
/// The current row of a statement selecting kColumns.
CacheEntry read_entry(sqlite3_stmt* stmt);
/// Binds an entry to an insert statement: the columns of kColumns, then backend_kind and model.
void bind_entry(sqlite3_stmt* stmt, const CacheEntry& e, const std::string& kind,
                const std::string& model);
/// Backend kind and model of a canonical request; errors when it is not one.
Result<std::pair<std::string, std::string>> request_backend(const std::string& request);

}  // namespace lipbench::llm::cache_detail

namespace lipbench::llm {

/// The open database and its prepared statements.
struct ResponseCache::Db {
  sqlite3* db = nullptr;
  cache_detail::Statement find;
  cache_detail::Statement insert_keep;
  cache_detail::Statement insert_replace;
  ~Db() {
    for (cache_detail::Statement* s : {&find, &insert_keep, &insert_replace}) {
      sqlite3_finalize(s->stmt);
      s->stmt = nullptr;
    }
    sqlite3_close_v2(db);
  }
};

}  // namespace lipbench::llm
