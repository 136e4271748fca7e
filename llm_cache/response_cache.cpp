#include "llm_cache/response_cache.h"

#include <openssl/evp.h>
#include <sqlite3.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstring>
#include <ctime>
#include <fstream>
#include <future>
#include <iostream>
#include <istream>
#include <limits>
#include <ostream>
#include <stdexcept>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "llm_cache/cache_internal.h"
#include "llm_cache/canonical_backend.h"
#include "util/durations.h"

namespace lipbench::llm {

using namespace cache_detail;

// ---------------------------------------------------------------------------------------------
// ResponseCache

namespace cache_detail {

constexpr const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS lipbench_cache_meta (
  key TEXT PRIMARY KEY,
  value TEXT NOT NULL
) WITHOUT ROWID;
CREATE TABLE IF NOT EXISTS responses (
  key TEXT PRIMARY KEY,
  operation TEXT NOT NULL,
  backend_kind TEXT NOT NULL,
  model TEXT NOT NULL,
  request TEXT NOT NULL,
  response TEXT NOT NULL,
  tokens_in INTEGER NOT NULL,
  tokens_out INTEGER NOT NULL,
  latency_s REAL NOT NULL,
  latency_source TEXT NOT NULL,
  recorded_at TEXT NOT NULL,
  backend_version TEXT NOT NULL
) WITHOUT ROWID;
)sql";

}  // namespace cache_detail

namespace cache_detail {

std::string sqlite_message(sqlite3* db) { return db ? sqlite3_errmsg(db) : "out of memory"; }

Unexpected<LlmError> cache_error(const std::filesystem::path& path, const std::string& what) {
  return llm_fail(ErrorKind::cache, "cache file " + path.string() + ": " + what);
}

// A path for an SQLite URI ("file:..."): '%', '?' and '#' percent-encoded.
std::string uri_escaped(const std::string& path) {
  std::string out;
  for (const char c : path) {
    if (c == '%' || c == '?' || c == '#') {
      static constexpr char kHex[] = "0123456789ABCDEF";
      out += '%';
      out += kHex[static_cast<unsigned char>(c) >> 4];
      out += kHex[static_cast<unsigned char>(c) & 0xF];
    } else {
      out += c;
    }
  }
  return out;
}

// SQLite's message for a failed call, with what it means for a cache file in words.
std::string describe_sqlite_failure(sqlite3* db, int rc) {
  const std::string message = sqlite_message(db);
  switch (rc & 0xFF) {
    case SQLITE_CORRUPT:
    case SQLITE_NOTADB:
      return "the file is damaged (SQLite: " + message + ")";
    case SQLITE_BUSY:
    case SQLITE_LOCKED:
      return "locked by another process for longer than the busy timeout (SQLite: " + message + ")";
    case SQLITE_READONLY:
      return "read-only (SQLite: " + message + ")";
    case SQLITE_CANTOPEN:
      return "cannot open the file or its journal (SQLite: " + message + ")";
    default:
      return message;
  }
}

// Why a cache at `path` cannot be written, empty when it can: the file's or its directory's
// permissions (WAL mode also creates PATH-wal and PATH-shm beside it).
std::string why_not_writable(const std::filesystem::path& path) {
  const std::filesystem::path directory =
      path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  std::error_code ec;
  if (std::filesystem::exists(path, ec) && ::access(path.c_str(), W_OK) != 0) {
    return "read-only: the file cannot be written (" + std::string(std::strerror(errno)) +
           "); a read-only cache can be replayed (--cache-mode replay)";
  }
  if (::access(directory.c_str(), W_OK) != 0) {
    return "read-only: its directory " + directory.string() + " cannot be written (" +
           std::string(std::strerror(errno)) +
           "), and SQLite's WAL journal lives beside the file; a read-only cache can be "
           "replayed (--cache-mode replay)";
  }
  return {};
}

// Runs SQL without results; on SQLITE_BUSY retries up to a bounded total wait.
int exec(sqlite3* db, const char* sql) {
  int rc = SQLITE_OK;
  for (int attempt = 0; attempt < 200; ++attempt) {
    rc = sqlite3_exec(db, sql, nullptr, nullptr, nullptr);
    if (rc != SQLITE_BUSY && rc != SQLITE_LOCKED) return rc;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return rc;
}

// Reads one integer (a PRAGMA or a count).
int query_int(sqlite3* db, const char* sql, std::int64_t& out) {
  sqlite3_stmt* stmt = nullptr;
  int rc = sqlite3_prepare_v2(db, sql, -1, &stmt, nullptr);
  if (rc != SQLITE_OK) return rc;
  rc = sqlite3_step(stmt);
  if (rc == SQLITE_ROW) {
    out = sqlite3_column_int64(stmt, 0);
    rc = SQLITE_OK;
  } else if (rc == SQLITE_DONE) {
    out = 0;
    rc = SQLITE_OK;
  }
  sqlite3_finalize(stmt);
  return rc;
}

bool has_sqlite_header(const std::filesystem::path& path, bool& empty) {
  std::ifstream in(path, std::ios::binary);
  char header[16] = {};
  in.read(header, sizeof header);
  empty = in.gcount() == 0;
  return in.gcount() == 16 &&
         std::string_view(header, 16) == std::string_view("SQLite format 3\0", 16);
}

std::string column_text(sqlite3_stmt* stmt, int i) {
  const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(stmt, i));
  return p ? std::string(p, static_cast<std::size_t>(sqlite3_column_bytes(stmt, i)))
           : std::string();
}

// What is wrong with a row as read from the file, empty when nothing is: the checks that a
// row written by insert() always passes.
std::string damage_of(sqlite3_stmt* stmt) {
  const std::string operation = column_text(stmt, 1);
  if (operation != "generate" && operation != "score") {
    return "unknown operation '" + operation + "'";
  }
  if (!parse_latency_source(column_text(stmt, 7))) {
    return "unknown latency source '" + column_text(stmt, 7) + "'";
  }
  for (const int column : {4, 5, 6}) {
    if (sqlite3_column_type(stmt, column) != SQLITE_INTEGER &&
        sqlite3_column_type(stmt, column) != SQLITE_FLOAT) {
      return std::string(column == 6   ? "latency_s"
                         : column == 4 ? "tokens_in"
                                       : "tokens_out") +
             " is not a number";
    }
  }
  const double latency = sqlite3_column_double(stmt, 6);
  if (!std::isfinite(latency) || latency < 0.0) {
    return "latency_s " + format_seconds(latency) + " is negative or not finite";
  }
  if (sqlite3_column_int64(stmt, 4) < 0 || sqlite3_column_int64(stmt, 5) < 0) {
    return "a token count is negative";
  }
  return {};
}

CacheEntry read_entry(sqlite3_stmt* stmt) {
  CacheEntry e;
  e.key = column_text(stmt, 0);
  e.operation = column_text(stmt, 1);
  e.request = column_text(stmt, 2);
  e.response = column_text(stmt, 3);
  e.tokens_in = sqlite3_column_int64(stmt, 4);
  e.tokens_out = sqlite3_column_int64(stmt, 5);
  e.latency_s = sqlite3_column_double(stmt, 6);
  e.latency_source = parse_latency_source(column_text(stmt, 7)).value_or(LatencySource::live);
  e.recorded_at = column_text(stmt, 8);
  e.backend_version = column_text(stmt, 9);
  return e;
}

}  // namespace cache_detail

ResponseCache::ResponseCache(std::filesystem::path path, std::unique_ptr<Db> db)
    : path_(std::move(path)), db_(std::move(db)) {}

ResponseCache::~ResponseCache() {
  std::lock_guard lock(mutex_);
  if (auto flushed = flush_unlocked(); !flushed) {
    // A destructor cannot return the error; say what is lost rather than drop it silently.
    std::cerr << "lipbench: " << flushed.error().message << " (" << pending_.size()
              << " responses not recorded)\n";
  }
}

LlmResult<std::shared_ptr<ResponseCache>> ResponseCache::open(const std::filesystem::path& path,
                                                              OpenMode mode) {
  std::error_code ec;
  const bool exists = std::filesystem::exists(path, ec);
  if (!exists && mode == OpenMode::existing) return cache_error(path, "no such file");
  if (exists) {
    if (std::filesystem::is_directory(path, ec)) return cache_error(path, "is a directory");
    bool empty = false;
    if (!has_sqlite_header(path, empty) && !empty) {
      return cache_error(path, "not an SQLite database, so not a lipbench LLM cache");
    }
  }

  const bool read_only = mode == OpenMode::read_only;
  if (read_only && !exists) return cache_error(path, "no such file");
  if (!read_only) {
    if (const std::string why = why_not_writable(path); !why.empty()) return cache_error(path, why);
  }
  auto db = std::make_unique<Db>();
  int flags = SQLITE_OPEN_NOMUTEX;
  std::string name = path.string();
  if (read_only) {
    flags |= SQLITE_OPEN_READONLY;
    // Without write access to the directory SQLite cannot create the WAL index beside the
    // file; nothing writes a file there either, so it may be read as immutable.
    const std::filesystem::path directory =
        path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
    if (::access(directory.c_str(), W_OK) != 0) {
      flags |= SQLITE_OPEN_URI;
      name = "file:" + uri_escaped(std::filesystem::absolute(path, ec).string()) + "?immutable=1";
    }
  } else {
    flags |= SQLITE_OPEN_READWRITE;
    if (mode == OpenMode::create) flags |= SQLITE_OPEN_CREATE;
  }
  int rc = sqlite3_open_v2(name.c_str(), &db->db, flags, nullptr);
  if (rc != SQLITE_OK) {
    return cache_error(path, "cannot open: " + describe_sqlite_failure(db->db, rc));
  }
  sqlite3_extended_result_codes(db->db, 1);
  sqlite3_busy_timeout(db->db, kBusyTimeoutMs);

  // Identify the file before changing anything in it, in one read transaction: another process
  // setting up the same new file commits its schema and its application id together, and reads
  // outside one transaction could see the id before and the tables after that commit.
  std::int64_t app_id = 0, tables = 0, version = 0;
  rc = exec(db->db, "BEGIN");
  if (rc == SQLITE_OK) rc = query_int(db->db, "PRAGMA application_id", app_id);
  if (rc == SQLITE_OK) rc = query_int(db->db, "SELECT count(*) FROM sqlite_master", tables);
  if (rc == SQLITE_OK) rc = query_int(db->db, "PRAGMA user_version", version);
  if (rc == SQLITE_OK) {
    rc = exec(db->db, "COMMIT");
  } else {
    sqlite3_exec(db->db, "ROLLBACK", nullptr, nullptr, nullptr);
  }
  if ((rc & 0xFF) == SQLITE_BUSY || (rc & 0xFF) == SQLITE_LOCKED) {
    return cache_error(path, describe_sqlite_failure(db->db, rc));
  }
  if (rc != SQLITE_OK) {
    return cache_error(
        path, "corrupt or unreadable SQLite database: " + describe_sqlite_failure(db->db, rc));
  }
  if (!read_only && sqlite3_db_readonly(db->db, "main") == 1) {
    return cache_error(path,
                       "read-only: SQLite opened it for reading only; a read-only cache "
                       "can be replayed (--cache-mode replay)");
  }
  if (app_id != kApplicationId && !(app_id == 0 && tables == 0)) {
    return cache_error(path, "an SQLite database of another application, not a lipbench LLM cache");
  }

  if (app_id == 0 && read_only) {
    return cache_error(path, "an empty SQLite database, not a lipbench LLM cache");
  }
  if (app_id == 0) {
    // A new file: set it up in WAL mode inside one write transaction; another process doing the
    // same waits for ours, then finds the schema in place (IF NOT EXISTS, INSERT OR IGNORE).
    // Switching to WAL while another process holds the write lock of its own setup is refused
    // at once (SQLite's deadlock rule skips the busy handler), so it is retried for as long as
    // the busy timeout.
    rc = exec(db->db, "PRAGMA journal_mode=WAL");
    for (int waited_ms = 0; (rc & 0xFF) == SQLITE_BUSY && waited_ms < kBusyTimeoutMs;
         waited_ms += 10) {
      sqlite3_sleep(10);
      rc = exec(db->db, "PRAGMA journal_mode=WAL");
    }
    if (rc == SQLITE_OK) rc = exec(db->db, "BEGIN IMMEDIATE");
    if (rc == SQLITE_OK) rc = exec(db->db, kSchema);
    if (rc == SQLITE_OK) {
      const std::string meta =
          "INSERT OR IGNORE INTO lipbench_cache_meta(key, value) VALUES ('format', '" +
          std::string(kFormatName) + "'), ('schema_version', '" + std::to_string(kSchemaVersion) +
          "'), ('created_at', '" + utc_now() + "');" +
          "PRAGMA application_id=" + std::to_string(kApplicationId) + ";" +
          "PRAGMA user_version=" + std::to_string(kSchemaVersion) + ";";
      rc = exec(db->db, meta.c_str());
    }
    if (rc == SQLITE_OK) rc = exec(db->db, "COMMIT");
    if (rc != SQLITE_OK) {
      const std::string message = sqlite_message(db->db);
      sqlite3_exec(db->db, "ROLLBACK", nullptr, nullptr, nullptr);
      return cache_error(path, "cannot create the cache: " + message);
    }
    version = kSchemaVersion;
  } else {
    if (version > kSchemaVersion) {
      return cache_error(path, "schema version " + std::to_string(version) +
                                   " is newer than this lipbench's (" +
                                   std::to_string(kSchemaVersion) + ")");
    }
    std::int64_t has_table = 0;
    rc = query_int(db->db,
                   "SELECT count(*) FROM sqlite_master WHERE type='table' AND name='responses'",
                   has_table);
    if (rc != SQLITE_OK || has_table == 0) {
      return cache_error(path, "damaged lipbench LLM cache: no responses table");
    }
    if (!read_only) {
      rc = exec(db->db, "PRAGMA journal_mode=WAL");
      if (rc != SQLITE_OK) {
        return cache_error(path,
                           "cannot switch to WAL mode: " + describe_sqlite_failure(db->db, rc));
      }
    }
  }

  // A lookup does not read the request text back: the key already identifies it.
  const std::string find_sql =
      "SELECT key, operation, '', response, tokens_in, tokens_out, latency_s, latency_source, "
      "recorded_at, backend_version FROM responses WHERE key = ?";
  const std::string insert_tail = std::string(" INTO responses(") + kColumns +
                                  ", backend_kind, model) VALUES (?,?,?,?,?,?,?,?,?,?,?,?)";
  const std::string keep_sql = "INSERT OR IGNORE" + insert_tail;
  const std::string replace_sql = "INSERT OR REPLACE" + insert_tail;
  if (sqlite3_prepare_v3(db->db, find_sql.c_str(), -1, SQLITE_PREPARE_PERSISTENT, &db->find.stmt,
                         nullptr) != SQLITE_OK ||
      sqlite3_prepare_v3(db->db, keep_sql.c_str(), -1, SQLITE_PREPARE_PERSISTENT,
                         &db->insert_keep.stmt, nullptr) != SQLITE_OK ||
      sqlite3_prepare_v3(db->db, replace_sql.c_str(), -1, SQLITE_PREPARE_PERSISTENT,
                         &db->insert_replace.stmt, nullptr) != SQLITE_OK) {
    return cache_error(path, "damaged lipbench LLM cache: " + sqlite_message(db->db));
  }
  return std::shared_ptr<ResponseCache>(new ResponseCache(path, std::move(db)));
}

LlmResult<std::optional<CacheEntry>> ResponseCache::find(const std::string& key) {
  std::lock_guard lock(mutex_);
  if (auto it = pending_index_.find(key); it != pending_index_.end()) {
    CacheEntry entry = pending_[it->second].entry;
    entry.request.clear();  // as read from the file: the key identifies the request
    return std::optional<CacheEntry>(std::move(entry));
  }
  sqlite3_stmt* stmt = db_->find.stmt;
  sqlite3_reset(stmt);
  sqlite3_bind_text(stmt, 1, key.data(), static_cast<int>(key.size()), SQLITE_STATIC);
  const int rc = sqlite3_step(stmt);
  std::optional<CacheEntry> entry;
  if (rc == SQLITE_ROW) {
    if (std::string damage = damage_of(stmt); !damage.empty()) {
      sqlite3_reset(stmt);
      CacheEntry damaged;
      damaged.key = key;
      damaged.damage = std::move(damage);
      return std::optional<CacheEntry>(std::move(damaged));
    }
    entry = read_entry(stmt);  // the response is decoded, and checked, where it is used
  } else if (rc != SQLITE_DONE) {
    const std::string message = describe_sqlite_failure(db_->db, rc);
    sqlite3_reset(stmt);
    return cache_error(path_, "cannot read: " + message);
  }
  sqlite3_reset(stmt);
  return entry;
}

namespace cache_detail {

// Binds an entry to an insert statement: the columns of kColumns, then backend_kind and model.
void bind_entry(sqlite3_stmt* stmt, const CacheEntry& e, const std::string& kind,
                const std::string& model) {
  auto text = [&](int i, const std::string& s) {
    sqlite3_bind_text(stmt, i, s.data(), static_cast<int>(s.size()), SQLITE_TRANSIENT);
  };
  text(1, e.key);
  text(2, e.operation);
  text(3, e.request);
  text(4, e.response);
  sqlite3_bind_int64(stmt, 5, e.tokens_in);
  sqlite3_bind_int64(stmt, 6, e.tokens_out);
  sqlite3_bind_double(stmt, 7, e.latency_s);
  text(8, std::string(to_string(e.latency_source)));
  text(9, e.recorded_at);
  text(10, e.backend_version);
  text(11, kind);
  text(12, model);
}

// Backend kind and model of a canonical request; errors when it is not one.
Result<std::pair<std::string, std::string>> request_backend(const std::string& request) {
  auto head = read_canonical_head(request);
  if (!head) {
    return fail(
        "request is not a canonical lipbench request (backend.kind, backend.model, "
        "operation)");
  }
  return std::pair{std::move(head->kind), std::move(head->model)};
}

}  // namespace cache_detail

LlmResult<bool> ResponseCache::insert(const CacheEntry& entry, bool replace) {
  std::lock_guard lock(mutex_);
  if (batch_entries_ <= 1 && pending_.empty()) return insert_unlocked(entry, replace);
  auto backend = request_backend(entry.request);
  if (!backend) {
    return cache_error(path_, "cannot record entry " + entry.key + ": " + backend.error().message);
  }
  if (auto it = pending_index_.find(entry.key); it != pending_index_.end()) {
    if (!replace) return false;
    pending_[it->second] = {entry, backend->first, backend->second, true};
    return true;
  }
  if (!replace) {
    sqlite3_stmt* stmt = db_->find.stmt;
    sqlite3_reset(stmt);
    sqlite3_bind_text(stmt, 1, entry.key.data(), static_cast<int>(entry.key.size()), SQLITE_STATIC);
    const int rc = sqlite3_step(stmt);
    const std::string message =
        rc == SQLITE_ROW || rc == SQLITE_DONE ? "" : sqlite_message(db_->db);
    sqlite3_reset(stmt);
    if (!message.empty()) return cache_error(path_, "cannot read: " + message);
    if (rc == SQLITE_ROW) return false;
  }
  if (pending_.empty()) oldest_pending_ = std::chrono::steady_clock::now();
  pending_index_.emplace(entry.key, pending_.size());
  pending_.push_back({entry, backend->first, backend->second, replace});
  if (pending_.size() >= batch_entries_ ||
      std::chrono::steady_clock::now() - oldest_pending_ >= batch_delay_) {
    if (auto flushed = flush_unlocked(); !flushed) return Unexpected<LlmError>{flushed.error()};
  }
  return true;
}

void ResponseCache::set_write_batch(std::size_t entries, std::chrono::milliseconds max_delay) {
  std::lock_guard lock(mutex_);
  batch_entries_ = std::max<std::size_t>(1, entries);
  batch_delay_ = max_delay;
}

LlmResult<Ok> ResponseCache::flush() {
  std::lock_guard lock(mutex_);
  return flush_unlocked();
}

LlmResult<Ok> ResponseCache::flush_unlocked() {
  if (pending_.empty()) return Ok{};
  if (exec(db_->db, "BEGIN IMMEDIATE") != SQLITE_OK) {
    return cache_error(path_, "cannot write: " + sqlite_message(db_->db));
  }
  for (const auto& row : pending_) {
    if (auto written = write_row(row); !written) {
      sqlite3_exec(db_->db, "ROLLBACK", nullptr, nullptr, nullptr);
      return Unexpected<LlmError>{written.error()};
    }
  }
  if (exec(db_->db, "COMMIT") != SQLITE_OK) {
    const std::string message = sqlite_message(db_->db);
    sqlite3_exec(db_->db, "ROLLBACK", nullptr, nullptr, nullptr);
    return cache_error(path_, "cannot write: " + message);
  }
  pending_.clear();
  pending_index_.clear();
  return Ok{};
}

LlmResult<bool> ResponseCache::insert_unlocked(const CacheEntry& entry, bool replace) {
  auto backend = request_backend(entry.request);
  if (!backend) {
    return cache_error(path_, "cannot record entry " + entry.key + ": " + backend.error().message);
  }
  return write_row({entry, backend->first, backend->second, replace});
}

LlmResult<bool> ResponseCache::write_row(const Pending& row) {
  sqlite3_stmt* stmt = row.replace ? db_->insert_replace.stmt : db_->insert_keep.stmt;
  sqlite3_reset(stmt);
  bind_entry(stmt, row.entry, row.kind, row.model);
  int rc = sqlite3_step(stmt);
  for (int attempt = 0; (rc == SQLITE_BUSY || rc == SQLITE_LOCKED) && attempt < 100; ++attempt) {
    sqlite3_reset(stmt);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    rc = sqlite3_step(stmt);
  }
  const bool written = rc == SQLITE_DONE && sqlite3_changes(db_->db) > 0;
  const std::string message = rc == SQLITE_DONE ? "" : sqlite_message(db_->db);
  sqlite3_reset(stmt);
  sqlite3_clear_bindings(stmt);
  if (rc != SQLITE_DONE) return cache_error(path_, "cannot write: " + message);
  return written;
}

LlmResult<std::int64_t> ResponseCache::size() {
  std::lock_guard lock(mutex_);
  if (auto flushed = flush_unlocked(); !flushed) return Unexpected<LlmError>{flushed.error()};
  std::int64_t n = 0;
  if (query_int(db_->db, "SELECT count(*) FROM responses", n) != SQLITE_OK) {
    return cache_error(path_, "cannot read: " + sqlite_message(db_->db));
  }
  return n;
}

LlmResult<CacheStats> ResponseCache::stats() {
  std::lock_guard lock(mutex_);
  if (auto flushed = flush_unlocked(); !flushed) return Unexpected<LlmError>{flushed.error()};
  CacheStats s;
  s.path = path_;
  std::error_code ec;
  s.file_bytes = std::filesystem::file_size(path_, ec);
  if (ec) s.file_bytes = 0;
  std::int64_t version = 0;
  if (query_int(db_->db, "PRAGMA user_version", version) != SQLITE_OK) {
    return cache_error(path_, "cannot read: " + sqlite_message(db_->db));
  }
  s.schema_version = static_cast<int>(version);

  Statement totals;
  if (sqlite3_prepare_v2(
          db_->db,
          "SELECT count(*), coalesce(sum(tokens_in),0), coalesce(sum(tokens_out),0), "
          "coalesce(sum(latency_s),0), min(recorded_at), max(recorded_at) "
          "FROM responses",
          -1, &totals.stmt, nullptr) != SQLITE_OK ||
      sqlite3_step(totals.stmt) != SQLITE_ROW) {
    return cache_error(path_, "cannot read: " + sqlite_message(db_->db));
  }
  s.entries = sqlite3_column_int64(totals.stmt, 0);
  s.tokens_in = sqlite3_column_int64(totals.stmt, 1);
  s.tokens_out = sqlite3_column_int64(totals.stmt, 2);
  s.latency_s = sqlite3_column_double(totals.stmt, 3);
  s.first_recorded = column_text(totals.stmt, 4);
  s.last_recorded = column_text(totals.stmt, 5);

  auto group = [&](const char* sql, std::map<std::string, std::int64_t>& out) -> bool {
    Statement st;
    if (sqlite3_prepare_v2(db_->db, sql, -1, &st.stmt, nullptr) != SQLITE_OK) return false;
    int rc;
    while ((rc = sqlite3_step(st.stmt)) == SQLITE_ROW) {
      out[column_text(st.stmt, 0)] = sqlite3_column_int64(st.stmt, 1);
    }
    return rc == SQLITE_DONE;
  };
  if (!group("SELECT operation, count(*) FROM responses GROUP BY operation",
             s.entries_by_operation) ||
      !group("SELECT backend_kind || ' ' || model, count(*) FROM responses GROUP BY 1",
             s.entries_by_model)) {
    return cache_error(path_, "cannot read: " + sqlite_message(db_->db));
  }
  return s;
}

}  // namespace lipbench::llm
