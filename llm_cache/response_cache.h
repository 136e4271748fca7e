#pragma once
// The persistent response cache: an SQLite file (WAL mode) of language-model responses keyed by
// the SHA-256 of the canonical JSON of each request, and `CachedLanguageModel`, a decorator that
// puts the cache in front of any LanguageModel with one of four modes (read-write, replay,
// refresh, off). The file format is documented in docs/llm-backends.md, "Cache".

#include <atomic>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "llm/language_model.h"

namespace lipbench::llm {

/// How CachedLanguageModel uses its cache.
enum class CacheMode {
  read_write,  ///< "rw": answer from the cache, call the backend on a miss and record the answer
  replay,      ///< "replay": answer only from the cache; a miss is a cache_miss error
  refresh,     ///< "refresh": always call the backend and overwrite the recorded answer
  off          ///< "off": always call the backend, record nothing
};

/// The command-line name of a mode: "rw", "replay", "refresh", "off".
std::string_view to_string(CacheMode mode);
/// Parses a mode name; nullopt when unknown.
std::optional<CacheMode> parse_cache_mode(std::string_view name);

/// The default cache file of a run whose results are written to `results_dir`.
std::filesystem::path default_cache_path(const std::filesystem::path& results_dir);

/// The canonical JSON text of a generate request to a model: sorted keys, no whitespace, the
/// backend identity (kind, base URL, model, settings, version; never credentials), every request
/// field and the sample index. Its SHA-256 is the cache key, so an answer recorded by another
/// version of a backend is never replayed.
std::string canonical_request(const ModelIdentity& identity, const GenerateRequest& request);
/// The canonical JSON text of a score request to a model.
std::string canonical_request(const ModelIdentity& identity, const ScoreRequest& request);

/// The cache key of a canonical request: the lower-case hex SHA-256 of its bytes (64 characters).
std::string request_key(std::string_view canonical_request);

/// One recorded response.
struct CacheEntry {
  std::string key;        ///< request_key(request)
  std::string operation;  ///< "generate" or "score"
  std::string request;    ///< canonical request JSON
  std::string response;   ///< response JSON: {"texts","finish_reasons"} or {"logprobs",...}
  std::int64_t tokens_in = 0;
  std::int64_t tokens_out = 0;
  double latency_s = 0.0;                              ///< latency of the recorded call, seconds
  LatencySource latency_source = LatencySource::live;  ///< live or modelled at recording time
  std::string recorded_at;                             ///< UTC, ISO 8601 ("2024-05-01T12:00:00Z")
  std::string backend_version;
  /// Set by find() for a row that cannot be what this code wrote: why ("latency_s -560"); the
  /// other fields but `key` are then empty. Empty for a sound entry.
  std::string damage;
};

/// A summary of a cache file.
struct CacheStats {
  std::filesystem::path path;
  int schema_version = 0;
  std::int64_t entries = 0;
  std::map<std::string, std::int64_t> entries_by_operation;  ///< "generate"/"score" -> count
  std::map<std::string, std::int64_t> entries_by_model;      ///< "kind model" -> count
  std::int64_t tokens_in = 0;                                ///< summed over entries
  std::int64_t tokens_out = 0;
  double latency_s = 0.0;      ///< recorded latency summed over entries, seconds
  std::string first_recorded;  ///< earliest recorded_at, empty when no entries
  std::string last_recorded;
  std::uintmax_t file_bytes = 0;  ///< size of the database file (without its WAL)
};

/// What an import did.
struct ImportSummary {
  std::int64_t lines = 0;     ///< entries read
  std::int64_t inserted = 0;  ///< entries written (new, or replacing when asked)
  std::int64_t skipped = 0;   ///< entries already present and kept
};

/// An SQLite cache file. One connection per object, guarded by a mutex: safe to share between
/// threads. Several processes may open the same file; SQLite's WAL mode and a busy timeout
/// serialise their writes. All failures are `cache` errors naming the file.
class ResponseCache {
 public:
  /// The schema version this code writes and reads.
  static constexpr int kSchemaVersion = 1;
  /// The SQLite application_id of a lipbench cache ("LPBC").
  static constexpr std::int32_t kApplicationId = 0x4C504243;

  /// How open() opens the file: `create` and `existing` for reading and writing (the first may
  /// create it), `read_only` for replay and inspection (never written; works on a file in a
  /// read-only directory or medium, which SQLite then reads as immutable).
  enum class OpenMode { create, existing, read_only };

  /// Opens (and with `create`, creates) a cache file. A file that is not SQLite, is corrupt, is
  /// another application's database or has a newer schema is an error naming the file. With
  /// `create` or `existing` a file or directory that cannot be written is an error at once
  /// ("read-only: ..." with the reason), so that no answer is lost later; a file another process
  /// holds locked past the busy timeout is reported as locked, not as corrupt.
  static LlmResult<std::shared_ptr<ResponseCache>> open(const std::filesystem::path& path,
                                                        OpenMode mode = OpenMode::create);

  ~ResponseCache();
  ResponseCache(const ResponseCache&) = delete;
  ResponseCache& operator=(const ResponseCache&) = delete;

  /// The entry with this key, nullopt when absent. Its `request` is left empty (not read back).
  /// A row whose values cannot be what this code wrote (unknown operation or latency source,
  /// negative or non-finite latency, negative token counts) comes back with `damage` saying why;
  /// an SQLite read failure is a `cache` error naming the file (a damaged page reads "the file
  /// is damaged"). CachedLanguageModel treats a response that does not decode, or has the wrong
  /// number of texts or scores, as damaged too.
  LlmResult<std::optional<CacheEntry>> find(const std::string& key);

  /// Records an entry. Without `replace` an existing entry with the same key is kept (the first
  /// writer wins, also across processes). Returns true when the entry was written (or, with a
  /// write batch, buffered to be written; another process may still win its key at the flush).
  LlmResult<bool> insert(const CacheEntry& entry, bool replace);

  /// Buffers up to `entries` inserts and writes them in one transaction; 1 (the default) writes
  /// each insert at once. Buffered entries are answered by find() and written when the buffer is
  /// full, when the oldest has waited `max_delay`, by flush(), before any other read of the file
  /// (size, stats, export, import) and on destruction. A process killed meanwhile loses them, but
  /// the file stays consistent: each batch is one SQLite transaction.
  void set_write_batch(std::size_t entries,
                       std::chrono::milliseconds max_delay = std::chrono::seconds(1));

  /// Writes the buffered entries in one transaction. On an error nothing is written and the
  /// entries stay buffered for the next flush.
  LlmResult<Ok> flush();

  /// Number of entries.
  LlmResult<std::int64_t> size();

  /// A summary of the file.
  LlmResult<CacheStats> stats();

  /// Writes every entry as one JSON object per line, in key order; returns the count.
  LlmResult<std::int64_t> export_jsonl(std::ostream& out);

  /// Reads entries written by export_jsonl. Each line's key must equal the SHA-256 of its
  /// request, so that a damaged or hand-edited line cannot shadow another request; a bad line is
  /// an error naming its line number and nothing is imported. With `replace` present entries
  /// are overwritten, else kept.
  LlmResult<ImportSummary> import_jsonl(std::istream& in, bool replace);

  /// The file.
  const std::filesystem::path& path() const { return path_; }

 private:
  struct Db;
  /// An insert waiting in the write batch, with the backend kind and model of its request.
  struct Pending {
    CacheEntry entry;
    std::string kind;
    std::string model;
    bool replace = false;
  };
  ResponseCache(std::filesystem::path path, std::unique_ptr<Db> db);
  LlmResult<bool> insert_unlocked(const CacheEntry& entry, bool replace);
  LlmResult<bool> write_row(const Pending& row);
  LlmResult<Ok> flush_unlocked();
  std::filesystem::path path_;
  std::mutex mutex_;
  std::unique_ptr<Db> db_;
  std::size_t batch_entries_ = 1;
  std::chrono::milliseconds batch_delay_{1000};
  std::vector<Pending> pending_;
  std::unordered_map<std::string, std::size_t> pending_index_;  ///< key -> index in pending_
  std::chrono::steady_clock::time_point oldest_pending_;
};

/// Counts of what a CachedLanguageModel did.
struct CacheCounters {
  std::int64_t hits = 0;              ///< answered from the cache (or from a concurrent call)
  std::int64_t misses = 0;            ///< not in the cache (rw and replay modes)
  std::int64_t backend_calls = 0;     ///< calls passed to the backend
  std::int64_t stored = 0;            ///< entries written
  std::int64_t damaged = 0;           ///< entries found damaged (counted once per lookup)
  std::int64_t damaged_replaced = 0;  ///< damaged entries re-asked and rewritten (rw mode)
};

/// A LanguageModel that answers from a ResponseCache and records the backend's answers. On a hit
/// the response carries the recorded latency with source `replayed` and `cache_hit` set. In
/// read-write mode concurrent identical requests in one process make one backend call. Errors
/// are never recorded. A damaged entry never passes as an answer: read-write mode asks the
/// backend again and replaces the entry (counted in damaged_replaced), replay mode fails the call
/// with a `cache` error "entry KEY is damaged: ..." naming the file; both count it in `damaged`.
/// The backend's identity must not change while it is wrapped.
class CachedLanguageModel final : public LanguageModel {
 public:
  /// Wraps `backend`. `cache` may be null only in `off` mode (throws std::invalid_argument
  /// otherwise).
  CachedLanguageModel(std::unique_ptr<LanguageModel> backend, std::shared_ptr<ResponseCache> cache,
                      CacheMode mode);
  ~CachedLanguageModel() override;

  /// Generates through the cache (see the class comment for the modes).
  LlmResult<GenerateResponse> generate(const GenerateRequest& request) override;
  /// Scores through the cache.
  LlmResult<ScoreResponse> score(const ScoreRequest& request) override;
  /// The backend's capabilities.
  Capabilities capabilities() const override { return backend_->capabilities(); }
  /// The backend's identity (the cache is transparent).
  ModelIdentity identity() const override { return identity_; }

  /// The mode.
  CacheMode mode() const { return mode_; }
  /// What this object has done so far.
  CacheCounters counters() const;
  /// The wrapped backend.
  LanguageModel& backend() { return *backend_; }

 private:
  struct Flight;
  template <typename Response, typename Request>
  LlmResult<Response> call(const Request& request, std::string_view operation);

  std::unique_ptr<LanguageModel> backend_;
  std::shared_ptr<ResponseCache> cache_;
  CacheMode mode_;
  ModelIdentity identity_;
  std::mutex flights_mutex_;
  std::unordered_map<std::string, std::shared_ptr<Flight>> flights_;
  std::atomic<std::int64_t> hits_{0}, misses_{0}, backend_calls_{0}, stored_{0}, damaged_{0},
      damaged_replaced_{0};
};

}  // namespace lipbench::llm
