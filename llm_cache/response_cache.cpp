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

namespace lipbench::llm {
namespace {

using nlohmann::json;

constexpr int kBusyTimeoutMs = 30000;
constexpr std::string_view kFormatName = "lipbench-llm-cache";
// 2: the backend version joined the key (format 1 had no "version" in "backend").
constexpr int kCanonicalFormat = 2;

// Serialises JSON with invalid UTF-8 replaced rather than throwing: prompts are the caller's
// bytes, and a key must always be computable.
std::string dump(const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); }

std::string utc_now() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

json number_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

std::string response_json(const GenerateResponse& r) {
  return dump({{"texts", r.texts}, {"finish_reasons", r.finish_reasons}});
}

std::string response_json(const ScoreResponse& r) {
  json logprobs = json::array();
  for (double v : r.logprobs) logprobs.push_back(number_or_null(v));
  return dump({{"logprobs", logprobs}, {"candidate_tokens", r.candidate_tokens}});
}

// Decodes a recorded response; the error text says what is wrong with it.
Result<GenerateResponse> decode_generate(const std::string& text) {
  const json j = json::parse(text, nullptr, false);
  if (!j.is_object() || !j.contains("texts") || !j["texts"].is_array()) {
    return fail("generate response has no \"texts\" array");
  }
  GenerateResponse r;
  for (const auto& t : j["texts"]) {
    if (!t.is_string()) return fail("generate response: a text is not a string");
    r.texts.push_back(t.get<std::string>());
  }
  if (j.contains("finish_reasons") && j["finish_reasons"].is_array()) {
    for (const auto& f : j["finish_reasons"])
      r.finish_reasons.push_back(f.is_string() ? f.get<std::string>() : "");
  }
  r.finish_reasons.resize(r.texts.size());
  return r;
}

// Parses `[v,v,...]` at `p` (after the opening bracket's position) with `item` reading one value;
// false when the text is not exactly that.
template <typename F>
bool parse_list(const char*& p, const char* end, F&& item) {
  if (p == end || *p != '[') return false;
  ++p;
  if (p != end && *p == ']') {
    ++p;
    return true;
  }
  while (p != end) {
    if (!item(p, end)) return false;
    if (p == end) return false;
    if (*p == ']') {
      ++p;
      return true;
    }
    if (*p != ',') return false;
    ++p;
  }
  return false;
}

bool consume(const char*& p, const char* end, std::string_view literal) {
  if (static_cast<std::size_t>(end - p) < literal.size() ||
      std::string_view(p, literal.size()) != literal) {
    return false;
  }
  p += literal.size();
  return true;
}

// The score response exactly as response_json writes it, read without a JSON DOM (a cache hit
// of 200 candidates is dominated by parsing otherwise). nullopt when the text has another form.
std::optional<ScoreResponse> decode_score_fast(const std::string& text) {
  ScoreResponse r;
  const char* p = text.data();
  const char* end = p + text.size();
  auto read_int = [&](const char*& q, const char* e) {
    int v = 0;
    const auto res = std::from_chars(q, e, v);
    if (res.ec != std::errc()) return false;
    r.candidate_tokens.push_back(v);
    q = res.ptr;
    return true;
  };
  auto read_double = [&](const char*& q, const char* e) {
    if (consume(q, e, "null")) {
      r.logprobs.push_back(-std::numeric_limits<double>::infinity());
      return true;
    }
    double v = 0;
    const auto res = std::from_chars(q, e, v);
    if (res.ec != std::errc()) return false;
    r.logprobs.push_back(v);
    q = res.ptr;
    return true;
  };
  if (!consume(p, end, R"({"candidate_tokens":)") || !parse_list(p, end, read_int) ||
      !consume(p, end, R"(,"logprobs":)") || !parse_list(p, end, read_double) ||
      !consume(p, end, "}") || p != end || r.candidate_tokens.size() != r.logprobs.size()) {
    return std::nullopt;
  }
  return r;
}

Result<ScoreResponse> decode_score(const std::string& text) {
  if (auto fast = decode_score_fast(text)) return std::move(*fast);
  const json j = json::parse(text, nullptr, false);
  if (!j.is_object() || !j.contains("logprobs") || !j["logprobs"].is_array()) {
    return fail("score response has no \"logprobs\" array");
  }
  ScoreResponse r;
  for (const auto& v : j["logprobs"]) {
    if (v.is_null()) {
      r.logprobs.push_back(-std::numeric_limits<double>::infinity());
    } else if (v.is_number()) {
      r.logprobs.push_back(v.get<double>());
    } else {
      return fail("score response: a log-probability is not a number");
    }
  }
  if (j.contains("candidate_tokens") && j["candidate_tokens"].is_array()) {
    for (const auto& v : j["candidate_tokens"])
      r.candidate_tokens.push_back(v.is_number_integer() ? v.get<int>() : 0);
  }
  r.candidate_tokens.resize(r.logprobs.size());
  return r;
}

Result<Ok> check_response(std::string_view operation, const std::string& text) {
  if (operation == "generate") {
    auto r = decode_generate(text);
    if (!r) return Unexpected<Error>{r.error()};
  } else if (operation == "score") {
    auto r = decode_score(text);
    if (!r) return Unexpected<Error>{r.error()};
  } else {
    return fail("unknown operation '" + std::string(operation) + "'");
  }
  return Ok{};
}

std::string shorten(std::string_view text, std::size_t max = 60) {
  std::string s(text.substr(0, max));
  for (char& c : s) {
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  }
  if (text.size() > max) s += "...";
  return s;
}

// A one-line description of a request for error messages.
std::string describe(const ModelIdentity& id, const GenerateRequest& r) {
  std::string s = "generate request to " + id.kind + " model '" + id.model + "'";
  if (!id.base_url.empty()) s += " at " + id.base_url;
  if (r.is_chat()) {
    s += " (" + std::to_string(r.messages.size()) + " chat messages, last \"" +
         shorten(r.messages.back().content) + "\"";
  } else {
    s += " (prompt \"" + shorten(r.prompt) + "\"";
  }
  s += ", sample " + std::to_string(r.sample_index) + ")";
  return s;
}

std::string describe(const ModelIdentity& id, const ScoreRequest& r) {
  std::string s = "score request to " + id.kind + " model '" + id.model + "'";
  if (!id.base_url.empty()) s += " at " + id.base_url;
  s += " (prompt ending \"" +
       shorten(r.prompt.size() > 60 ? std::string_view(r.prompt).substr(r.prompt.size() - 60)
                                    : std::string_view(r.prompt)) +
       "\", " + std::to_string(r.candidates.size()) + " candidates)";
  return s;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Modes, keys

std::string_view to_string(CacheMode mode) {
  switch (mode) {
    case CacheMode::read_write:
      return "rw";
    case CacheMode::replay:
      return "replay";
    case CacheMode::refresh:
      return "refresh";
    case CacheMode::off:
      return "off";
  }
  return "unknown";
}

std::optional<CacheMode> parse_cache_mode(std::string_view name) {
  if (name == "rw") return CacheMode::read_write;
  if (name == "replay") return CacheMode::replay;
  if (name == "refresh") return CacheMode::refresh;
  if (name == "off") return CacheMode::off;
  return std::nullopt;
}

std::filesystem::path default_cache_path(const std::filesystem::path& results_dir) {
  return results_dir / "llm-cache.sqlite";
}

namespace {

// True when `s` is well-formed UTF-8 (no overlong forms, surrogates or code points past
// U+10FFFF), the strings that nlohmann::json serialises unchanged.
constexpr std::uint64_t kOnes = ~std::uint64_t{0} / 255;  // 0x0101...01
constexpr std::uint64_t kHighs = kOnes * 0x80;            // 0x8080...80

std::uint64_t load8(const unsigned char* p) {
  std::uint64_t w;
  std::memcpy(&w, p, sizeof w);
  return w;
}

// Non-zero when a byte of `w` is below 0x20, '"' or '\\' (needs escaping in JSON).
std::uint64_t needs_escape(std::uint64_t w) {
  auto has_zero = [](std::uint64_t v) { return (v - kOnes) & ~v & kHighs; };
  const std::uint64_t below_space = (w - kOnes * 0x20) & ~w & kHighs;
  return below_space | has_zero(w ^ (kOnes * '"')) | has_zero(w ^ (kOnes * '\\'));
}

bool is_valid_utf8(std::string_view s) {
  const auto* p = reinterpret_cast<const unsigned char*>(s.data());
  const auto* end = p + s.size();
  while (p < end) {
    // Eight ASCII bytes at a time.
    while (end - p >= 8 && (load8(p) & kHighs) == 0) p += 8;
    if (p == end) break;
    const unsigned char c = *p;
    if (c < 0x80) {
      ++p;
      continue;
    }
    std::size_t n;
    unsigned char lo = 0x80, hi = 0xBF;
    if (c >= 0xC2 && c <= 0xDF) {
      n = 1;
    } else if (c >= 0xE0 && c <= 0xEF) {
      n = 2;
      if (c == 0xE0) lo = 0xA0;
      if (c == 0xED) hi = 0x9F;
    } else if (c >= 0xF0 && c <= 0xF4) {
      n = 3;
      if (c == 0xF0) lo = 0x90;
      if (c == 0xF4) hi = 0x8F;
    } else {
      return false;
    }
    if (static_cast<std::size_t>(end - p) <= n) return false;
    if (p[1] < lo || p[1] > hi) return false;
    for (std::size_t k = 2; k <= n; ++k) {
      if ((p[k] & 0xC0) != 0x80) return false;
    }
    p += n + 1;
  }
  return true;
}

// Appends `s` as a JSON string, byte for byte as `dump` above writes it: the canonical request
// must not depend on which of the two wrote it (import recomputes keys with `dump`).
void append_string(std::string& out, std::string_view s) {
  if (!is_valid_utf8(s)) {
    out += dump(json(std::string(s)));
    return;
  }
  static constexpr char kHex[] = "0123456789abcdef";
  out += '"';
  std::size_t run = 0;  // start of the pending unescaped bytes
  const auto* bytes = reinterpret_cast<const unsigned char*>(s.data());
  for (std::size_t i = 0; i < s.size(); ++i) {
    // Skip eight bytes at a time while none needs escaping.
    while (i + 8 <= s.size() && needs_escape(load8(bytes + i)) == 0) i += 8;
    if (i >= s.size()) break;
    const auto c = bytes[i];
    if (c >= 0x20 && c != '"' && c != '\\') continue;
    out.append(s.data() + run, i - run);
    run = i + 1;
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\b':
        out += "\\b";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\f':
        out += "\\f";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        out += "\\u00";
        out += kHex[c >> 4];
        out += kHex[c & 0xF];
    }
  }
  out.append(s.data() + run, s.size() - run);
  out += '"';
}

void append_strings(std::string& out, const std::vector<std::string>& items) {
  out += '[';
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i) out += ',';
    append_string(out, items[i]);
  }
  out += ']';
}

// {"backend":{...},"format":2,"operation":"<operation>","request":  (keys in sorted order)
void append_head(std::string& out, const ModelIdentity& identity, std::string_view operation) {
  out += R"({"backend":{"base_url":)";
  append_string(out, identity.base_url);
  out += R"(,"kind":)";
  append_string(out, identity.kind);
  out += R"(,"model":)";
  append_string(out, identity.model);
  out += R"(,"settings":{)";
  bool first = true;
  for (const auto& [k, v] : identity.settings) {
    if (!first) out += ',';
    first = false;
    append_string(out, k);
    out += ':';
    append_string(out, v);
  }
  out += R"(},"version":)";
  append_string(out, identity.version);
  out += R"(},"format":)";
  out += std::to_string(kCanonicalFormat);
  out += R"(,"operation":)";
  append_string(out, operation);
  out += R"(,"request":)";
}

}  // namespace

std::string canonical_request(const ModelIdentity& identity, const GenerateRequest& request) {
  std::string out;
  std::size_t size = 256 + request.prompt.size();
  for (const auto& m : request.messages) size += m.content.size() + 32;
  out.reserve(size);
  append_head(out, identity, "generate");
  out += R"({"max_tokens":)";
  out += std::to_string(request.max_tokens);
  if (request.is_chat()) {
    out += R"(,"messages":[)";
    for (std::size_t i = 0; i < request.messages.size(); ++i) {
      if (i) out += ',';
      out += R"({"content":)";
      append_string(out, request.messages[i].content);
      out += R"(,"role":)";
      append_string(out, request.messages[i].role);
      out += '}';
    }
    out += ']';
  }
  out += R"(,"n":)";
  out += std::to_string(request.n);
  if (!request.is_chat() || !request.prompt.empty()) {
    out += R"(,"prompt":)";
    append_string(out, request.prompt);
  }
  out += R"(,"sample_index":)";
  out += std::to_string(request.sample_index);
  out += R"(,"seed":)";
  out += request.seed ? std::to_string(*request.seed) : std::string("null");
  out += R"(,"stop":)";
  append_strings(out, request.stop);
  out += R"(,"temperature":)";
  out += dump(json(request.temperature));
  out += "}}";
  return out;
}

std::string canonical_request(const ModelIdentity& identity, const ScoreRequest& request) {
  std::string out;
  std::size_t size = 256 + request.prompt.size();
  for (const auto& c : request.candidates) size += c.size() + 3;
  out.reserve(size);
  append_head(out, identity, "score");
  out += R"({"candidates":)";
  append_strings(out, request.candidates);
  out += R"(,"prompt":)";
  append_string(out, request.prompt);
  out += "}}";
  return out;
}

std::string request_key(std::string_view canonical) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  if (EVP_Digest(canonical.data(), canonical.size(), digest, &length, EVP_sha256(), nullptr) != 1) {
    throw std::runtime_error("OpenSSL SHA-256 failed");
  }
  static constexpr char kHex[] = "0123456789abcdef";
  std::string hex;
  hex.reserve(2 * length);
  for (unsigned int i = 0; i < length; ++i) {
    hex += kHex[digest[i] >> 4];
    hex += kHex[digest[i] & 0xF];
  }
  return hex;
}

// ---------------------------------------------------------------------------------------------
// ResponseCache

namespace {

// A prepared statement, finalized on destruction.
struct Statement {
  sqlite3_stmt* stmt = nullptr;
  Statement() = default;
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  ~Statement() { sqlite3_finalize(stmt); }
};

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

constexpr const char* kColumns =
    "key, operation, request, response, tokens_in, tokens_out, latency_s, latency_source, "
    "recorded_at, backend_version";

}  // namespace

struct ResponseCache::Db {
  sqlite3* db = nullptr;
  Statement find;
  Statement insert_keep;
  Statement insert_replace;
  ~Db() {
    for (Statement* s : {&find, &insert_keep, &insert_replace}) {
      sqlite3_finalize(s->stmt);
      s->stmt = nullptr;
    }
    sqlite3_close_v2(db);
  }
};

namespace {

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
    return "latency_s " + std::to_string(latency) + " is negative or not finite";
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

}  // namespace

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

  // Identify the file before changing anything in it.
  std::int64_t app_id = 0, tables = 0, version = 0;
  rc = query_int(db->db, "PRAGMA application_id", app_id);
  if (rc == SQLITE_OK) rc = query_int(db->db, "SELECT count(*) FROM sqlite_master", tables);
  if (rc == SQLITE_OK) rc = query_int(db->db, "PRAGMA user_version", version);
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
    rc = exec(db->db, "PRAGMA journal_mode=WAL");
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
    if (const std::string damage = damage_of(stmt); !damage.empty()) {
      sqlite3_reset(stmt);
      return cache_error(path_, "entry " + key + " is damaged: " + damage);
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

namespace {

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
  const json j = json::parse(request, nullptr, false);
  if (!j.is_object() || !j.contains("backend") || !j["backend"].is_object() ||
      !j["backend"].contains("kind") || !j["backend"]["kind"].is_string() ||
      !j["backend"].contains("model") || !j["backend"]["model"].is_string() ||
      !j.contains("operation") || !j["operation"].is_string()) {
    return fail(
        "request is not a canonical lipbench request (backend.kind, backend.model, "
        "operation)");
  }
  return std::pair{j["backend"]["kind"].get<std::string>(),
                   j["backend"]["model"].get<std::string>()};
}

}  // namespace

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
      return bad("latency_s " + std::to_string(e.latency_s) + " is negative or not finite");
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

// ---------------------------------------------------------------------------------------------
// CachedLanguageModel

struct CachedLanguageModel::Flight {
  std::shared_future<LlmResult<CacheEntry>> result;
};

CachedLanguageModel::CachedLanguageModel(std::unique_ptr<LanguageModel> backend,
                                         std::shared_ptr<ResponseCache> cache, CacheMode mode)
    : backend_(std::move(backend)), cache_(std::move(cache)), mode_(mode) {
  if (!backend_) throw std::invalid_argument("CachedLanguageModel: no backend");
  if (!cache_ && mode_ != CacheMode::off) {
    throw std::invalid_argument("CachedLanguageModel: a cache file is needed in mode " +
                                std::string(to_string(mode_)));
  }
  identity_ = backend_->identity();
}

CachedLanguageModel::~CachedLanguageModel() = default;

CacheCounters CachedLanguageModel::counters() const {
  return {hits_.load(), misses_.load(), backend_calls_.load(), stored_.load()};
}

namespace {

LlmResult<GenerateResponse> call_backend(LanguageModel& m, const GenerateRequest& r) {
  return m.generate(r);
}
LlmResult<ScoreResponse> call_backend(LanguageModel& m, const ScoreRequest& r) {
  return m.score(r);
}

// Decodes a recorded entry as a response of the given type, with replayed stats.
LlmResult<GenerateResponse> from_entry(const CacheEntry& e, const GenerateRequest& request,
                                       const std::filesystem::path& path) {
  auto r = decode_generate(e.response);
  if (!r || r->texts.size() != static_cast<std::size_t>(request.n)) {
    return cache_error(path, "entry " + e.key + " is damaged: " +
                                 (r ? std::string("wrong number of texts") : r.error().message));
  }
  return std::move(r).value();
}

LlmResult<ScoreResponse> from_entry(const CacheEntry& e, const ScoreRequest& request,
                                    const std::filesystem::path& path) {
  auto r = decode_score(e.response);
  if (!r || r->logprobs.size() != request.candidates.size()) {
    return cache_error(path, "entry " + e.key + " is damaged: " +
                                 (r ? std::string("wrong number of scores") : r.error().message));
  }
  return std::move(r).value();
}

}  // namespace

template <typename Response, typename Request>
LlmResult<Response> CachedLanguageModel::call(const Request& request, std::string_view operation) {
  validate(request);
  if (mode_ == CacheMode::off) {
    ++backend_calls_;
    return call_backend(*backend_, request);
  }
  const std::string canonical = canonical_request(identity_, request);
  const std::string key = request_key(canonical);

  auto replayed = [&](const CacheEntry& e) -> LlmResult<Response> {
    auto r = from_entry(e, request, cache_->path());
    if (!r) return r;
    r->stats = CallStats{e.tokens_in, e.tokens_out, e.latency_s, LatencySource::replayed, true};
    ++hits_;
    return r;
  };

  if (mode_ != CacheMode::refresh) {
    auto found = cache_->find(key);
    if (!found) return Unexpected<LlmError>{found.error()};
    if (*found) return replayed(**found);
    ++misses_;
    if (mode_ == CacheMode::replay) {
      return llm_fail(ErrorKind::cache_miss, "replay: no cached response in " +
                                                 cache_->path().string() + " for " +
                                                 describe(identity_, request) + ", key " + key);
    }
  }

  // One backend call per key at a time in this process (read-write mode).
  std::shared_ptr<Flight> flight;
  std::promise<LlmResult<CacheEntry>> promise;
  if (mode_ == CacheMode::read_write) {
    std::unique_lock lock(flights_mutex_);
    if (auto it = flights_.find(key); it != flights_.end()) {
      auto result = it->second->result;
      lock.unlock();
      const LlmResult<CacheEntry>& entry = result.get();
      if (!entry) return Unexpected<LlmError>{entry.error()};
      return replayed(*entry);
    }
    flight = std::make_shared<Flight>();
    flight->result = promise.get_future().share();
    flights_.emplace(key, flight);
  }
  auto finish = [&](LlmResult<CacheEntry> value) {
    if (!flight) return;
    promise.set_value(std::move(value));
    std::lock_guard lock(flights_mutex_);
    flights_.erase(key);
  };

  if (flight) {
    // A call that finished between our lookup and our registration has recorded the answer.
    auto found = cache_->find(key);
    if (found && *found) {
      finish(**found);
      return replayed(**found);
    }
  }

  ++backend_calls_;
  std::optional<LlmResult<Response>> maybe_response;
  try {
    maybe_response.emplace(call_backend(*backend_, request));
  } catch (...) {
    finish(llm_fail(ErrorKind::invalid_request,
                    "the backend threw while answering " + describe(identity_, request)));
    throw;
  }
  LlmResult<Response>& response = *maybe_response;
  if (!response) {
    finish(Unexpected<LlmError>{response.error()});
    return std::move(response);
  }
  CacheEntry entry;
  entry.key = key;
  entry.operation = std::string(operation);
  entry.request = canonical;
  entry.response = response_json(*response);
  entry.tokens_in = response->stats.tokens_in;
  entry.tokens_out = response->stats.tokens_out;
  entry.latency_s = response->stats.latency_s;
  entry.latency_source = response->stats.latency_source == LatencySource::modelled
                             ? LatencySource::modelled
                             : LatencySource::live;
  entry.recorded_at = utc_now();
  entry.backend_version = identity_.version;
  auto written = cache_->insert(entry, mode_ == CacheMode::refresh);
  if (!written) {
    finish(Unexpected<LlmError>{written.error()});
    return Unexpected<LlmError>{written.error()};
  }
  if (*written) ++stored_;
  finish(std::move(entry));
  response->stats.cache_hit = false;
  return std::move(response);
}

LlmResult<GenerateResponse> CachedLanguageModel::generate(const GenerateRequest& request) {
  return call<GenerateResponse>(request, "generate");
}

LlmResult<ScoreResponse> CachedLanguageModel::score(const ScoreRequest& request) {
  return call<ScoreResponse>(request, "score");
}

}  // namespace lipbench::llm
