// Tests of the SQLite response cache: the store, write batches, bad files, export and import.

#include "llm_cache/response_cache.h"

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <random>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "tests/llm/test_support.h"
#include "tests/llm_cache/cache_test_support.h"

namespace lipbench::llm {
namespace {

using namespace cache_test;

TEST(ResponseCache, TwoProcessesWritingTheSameRequestMakeOneEntry) {
  TempDir dir;
  const auto path = dir / "shared.sqlite";
  int gate[2];
  ASSERT_EQ(::pipe(gate), 0);
  std::vector<pid_t> children;
  for (int child = 0; child < 2; ++child) {
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      ::close(gate[1]);
      char c;
      while (::read(gate[0], &c, 1) > 0) {
      }
      int code = 0;
      {
        auto cache = ResponseCache::open(path);
        if (!cache) {
          code = 3;
        } else {
          auto w = wrap(*cache, CacheMode::read_write);
          if (!w.model->generate(chat_request())) code = 4;
          for (int i = 0; i < 20 && code == 0; ++i) {
            if (!w.model->generate(prompt_request("child " + std::to_string(child) + " request " +
                                                  std::to_string(i)))) {
              code = 5;
            }
          }
        }
      }
      ::_exit(code);
    }
    children.push_back(pid);
  }
  ::close(gate[0]);
  ::close(gate[1]);  // both children start now
  for (const pid_t pid : children) {
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 0);
  }
  auto cache = open_cache(path);
  EXPECT_EQ(*cache->size(), 1 + 2 * 20);
  auto replay = wrap(cache, CacheMode::replay);
  EXPECT_TRUE(replay.model->generate(chat_request()).ok());
}

// Rows of the responses table as another connection sees them.
std::int64_t rows_on_disk(const std::filesystem::path& path) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* stmt = nullptr;
  std::int64_t n = -1;
  if (sqlite3_prepare_v2(db, "SELECT count(*) FROM responses", -1, &stmt, nullptr) == SQLITE_OK &&
      sqlite3_step(stmt) == SQLITE_ROW) {
    n = sqlite3_column_int64(stmt, 0);
  }
  sqlite3_finalize(stmt);
  sqlite3_close(db);
  return n;
}

// A cache at `path` that buffers `entries` inserts, with no time limit on the batch.
std::shared_ptr<ResponseCache> batched_cache(const std::filesystem::path& path,
                                             std::size_t entries) {
  auto cache = open_cache(path);
  cache->set_write_batch(entries, std::chrono::hours(1));
  return cache;
}

TEST(ResponseCache, WriteBatchIsAnsweredBeforeItIsWritten) {
  TempDir dir;
  const auto path = dir / "c.sqlite";
  auto cache = batched_cache(path, 100);
  auto w = wrap(cache, CacheMode::read_write);
  for (int i = 0; i < 10; ++i)
    ASSERT_TRUE(w.model->generate(prompt_request(numbered("p", i))).ok());
  EXPECT_EQ(rows_on_disk(path), 0);
  // Buffered answers are hits, in replay mode too.
  auto replay = wrap(cache, CacheMode::replay);
  for (int i = 0; i < 10; ++i) {
    const auto hit = replay.model->generate(prompt_request(numbered("p", i)));
    ASSERT_TRUE(hit.ok()) << hit.error().message;
    EXPECT_TRUE(hit->stats.cache_hit);
  }
  EXPECT_EQ(w.fake->generate_calls, 10);
  // Keep semantics hold inside the batch: a second keep-insert of a key is refused.
  auto entry =
      cache->find(request_key(canonical_request(w.model->identity(), prompt_request("p0"))));
  ASSERT_TRUE(entry.ok() && entry->has_value());
  CacheEntry again = **entry;
  again.request = canonical_request(w.model->identity(), prompt_request("p0"));
  EXPECT_FALSE(*cache->insert(again, false));
  ASSERT_TRUE(cache->flush().ok());
  EXPECT_EQ(rows_on_disk(path), 10);
}

TEST(ResponseCache, FullWriteBatchIsWrittenAtOnce) {
  TempDir dir;
  const auto path = dir / "c.sqlite";
  auto cache = batched_cache(path, 4);
  auto w = wrap(cache, CacheMode::read_write);
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(w.model->generate(prompt_request(numbered("p", i))).ok());
  EXPECT_EQ(rows_on_disk(path), 0);
  ASSERT_TRUE(w.model->generate(prompt_request("p3")).ok());
  EXPECT_EQ(rows_on_disk(path), 4);
  ASSERT_TRUE(w.model->generate(prompt_request("p4")).ok());
  EXPECT_EQ(rows_on_disk(path), 4);
  EXPECT_EQ(*cache->size(), 5);  // a read of the file flushes first
  EXPECT_EQ(rows_on_disk(path), 5);
}

TEST(ResponseCache, WriteBatchIsFlushedOnDestruction) {
  TempDir dir;
  const auto path = dir / "c.sqlite";
  {
    auto cache = batched_cache(path, 100);
    auto w = wrap(cache, CacheMode::read_write);
    ASSERT_TRUE(w.model->generate(chat_request()).ok());
    ASSERT_TRUE(w.model->score(score_request()).ok());
  }
  EXPECT_EQ(rows_on_disk(path), 2);
  auto replay = wrap(open_cache(path), CacheMode::replay);
  EXPECT_TRUE(replay.model->score(score_request()).ok());
}

TEST(ResponseCache, KilledWriterLosesItsBatchButNotTheFile) {
  TempDir dir;
  const auto path = dir / "c.sqlite";
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    int code = 0;
    auto cache = ResponseCache::open(path);
    if (!cache) ::_exit(3);
    (*cache)->set_write_batch(5, std::chrono::hours(1));
    auto w = wrap(*cache, CacheMode::read_write);
    for (int i = 0; i < 8 && code == 0; ++i) {
      if (!w.model->generate(prompt_request(numbered("p", i)))) code = 4;
    }
    ::_exit(code);  // no destructor runs: the last 3 answers are still buffered
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0);
  auto cache = open_cache(path);
  EXPECT_EQ(*cache->size(), 5);
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  sqlite3_stmt* stmt = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(db, "PRAGMA integrity_check", -1, &stmt, nullptr), SQLITE_OK);
  ASSERT_EQ(sqlite3_step(stmt), SQLITE_ROW);
  EXPECT_STREQ(reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0)), "ok");
  sqlite3_finalize(stmt);
  sqlite3_close(db);
}

TEST(ResponseCache, NotAnSQLiteFileIsAClearError) {
  TempDir dir;
  const auto path = dir / "results.json";
  std::ofstream(path) << "{\"this is\": \"not a database, but long enough to have a header\"}\n";
  const auto cache = ResponseCache::open(path);
  ASSERT_FALSE(cache.ok());
  EXPECT_EQ(cache.error().kind, ErrorKind::cache);
  EXPECT_NE(cache.error().message.find(path.string()), std::string::npos);
  EXPECT_NE(cache.error().message.find("not an SQLite database"), std::string::npos);
  EXPECT_EQ(testing::read_bytes(path).substr(0, 10), "{\"this is\"");  // untouched
}

TEST(ResponseCache, ForeignSQLiteDatabaseIsAClearError) {
  TempDir dir;
  const auto path = dir / "other.sqlite";
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "CREATE TABLE songs(title TEXT); INSERT INTO songs VALUES ('x');",
                         nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(db);
  const auto cache = ResponseCache::open(path);
  ASSERT_FALSE(cache.ok());
  EXPECT_NE(cache.error().message.find(path.string()), std::string::npos);
  EXPECT_NE(cache.error().message.find("not a lipbench LLM cache"), std::string::npos);
}

TEST(ResponseCache, CorruptFileIsAnErrorNotACrash) {
  TempDir dir;
  const auto path = dir / "c.sqlite";
  {
    auto w = wrap(open_cache(path), CacheMode::read_write);
    for (int i = 0; i < 50; ++i)
      ASSERT_TRUE(w.model->generate(prompt_request(std::to_string(i))).ok());
  }
  std::string bytes = testing::read_bytes(path);
  ASSERT_GT(bytes.size(), 8192u);
  for (std::size_t i = 4096; i < bytes.size(); ++i) bytes[i] = static_cast<char>(0xA5 ^ (i & 0xFF));
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;

  auto cache = ResponseCache::open(path);
  if (!cache) {
    EXPECT_NE(cache.error().message.find(path.string()), std::string::npos);
    return;
  }
  auto w = wrap(*cache, CacheMode::replay);
  const auto r = w.model->generate(prompt_request("7"));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().kind, ErrorKind::cache);
  EXPECT_NE(r.error().message.find(path.string()), std::string::npos);

  // A damaged header is caught on open.
  std::string header = testing::read_bytes(path).substr(0, 100);
  header.replace(16, 2, "\x00\x03", 2);  // page size 3: invalid
  std::ofstream(dir / "h.sqlite", std::ios::binary) << header;
  EXPECT_FALSE(ResponseCache::open(dir / "h.sqlite").ok());
}

TEST(ResponseCache, NewerSchemaIsRefused) {
  TempDir dir;
  const auto path = dir / "c.sqlite";
  open_cache(path);
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "PRAGMA user_version=99", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(db);
  const auto cache = ResponseCache::open(path);
  ASSERT_FALSE(cache.ok());
  EXPECT_NE(cache.error().message.find("newer"), std::string::npos);
}

TEST(ResponseCache, ExistingModeDoesNotCreate) {
  TempDir dir;
  const auto cache = ResponseCache::open(dir / "missing.sqlite", ResponseCache::OpenMode::existing);
  ASSERT_FALSE(cache.ok());
  EXPECT_NE(cache.error().message.find("no such file"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir / "missing.sqlite"));
}

TEST(ResponseCache, UsesWalModeAndRecordsMetadata) {
  TempDir dir;
  const auto path = dir / "c.sqlite";
  auto w = wrap(open_cache(path), CacheMode::read_write);
  ASSERT_TRUE(w.model->generate(chat_request()).ok());
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  sqlite3_stmt* stmt = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(db, "PRAGMA journal_mode", -1, &stmt, nullptr), SQLITE_OK);
  ASSERT_EQ(sqlite3_step(stmt), SQLITE_ROW);
  EXPECT_STREQ(reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0)), "wal");
  sqlite3_finalize(stmt);
  ASSERT_EQ(sqlite3_prepare_v2(db,
                               "SELECT recorded_at, backend_version, latency_source, model "
                               "FROM responses",
                               -1, &stmt, nullptr),
            SQLITE_OK);
  ASSERT_EQ(sqlite3_step(stmt), SQLITE_ROW);
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0))).size(),
            std::string("2024-05-01T12:00:00Z").size());
  EXPECT_STREQ(reinterpret_cast<const char*>(sqlite3_column_text(stmt, 1)), "fake/1");
  EXPECT_STREQ(reinterpret_cast<const char*>(sqlite3_column_text(stmt, 2)), "modelled");
  EXPECT_STREQ(reinterpret_cast<const char*>(sqlite3_column_text(stmt, 3)), "fake-model");
  sqlite3_finalize(stmt);
  sqlite3_close(db);
}

TEST(ResponseCache, StatsSummariseTheFile) {
  TempDir dir;
  auto cache = open_cache(dir / "c.sqlite");
  auto w = wrap(cache, CacheMode::read_write);
  ASSERT_TRUE(w.model->generate(chat_request()).ok());
  ASSERT_TRUE(w.model->score(score_request()).ok());
  const auto s = cache->stats();
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->entries, 2);
  EXPECT_EQ(s->schema_version, ResponseCache::kSchemaVersion);
  EXPECT_EQ(s->entries_by_operation.at("generate"), 1);
  EXPECT_EQ(s->entries_by_operation.at("score"), 1);
  EXPECT_EQ(s->entries_by_model.at("fake fake-model"), 2);
  EXPECT_GT(s->tokens_in, 0);
  EXPECT_GT(s->latency_s, 0.125);
  EXPECT_FALSE(s->first_recorded.empty());
}

TEST(ResponseCache, ExportImportRoundTrip) {
  TempDir dir;
  auto source = open_cache(dir / "a.sqlite");
  {
    auto w = wrap(source, CacheMode::read_write);
    ASSERT_TRUE(w.model->generate(chat_request()).ok());
    ASSERT_TRUE(w.model->score(score_request()).ok());
    GenerateRequest r = prompt_request("caf\xc3\xa9 \xe2\x86\x92 \"quoted\"\n");
    ASSERT_TRUE(w.model->generate(r).ok());
  }
  std::stringstream jsonl;
  ASSERT_EQ(*source->export_jsonl(jsonl), 3);
  const std::string text = jsonl.str();

  auto target = open_cache(dir / "b.sqlite");
  std::istringstream in(text);
  const auto summary = target->import_jsonl(in, false);
  ASSERT_TRUE(summary.ok()) << summary.error().message;
  EXPECT_EQ(summary->lines, 3);
  EXPECT_EQ(summary->inserted, 3);
  std::stringstream again;
  ASSERT_TRUE(target->export_jsonl(again).ok());
  EXPECT_EQ(again.str(), text);

  std::istringstream twice(text);
  const auto repeat = target->import_jsonl(twice, false);
  ASSERT_TRUE(repeat.ok());
  EXPECT_EQ(repeat->skipped, 3);
  EXPECT_EQ(repeat->inserted, 0);

  auto w = wrap(target, CacheMode::replay);
  const auto hit = w.model->score(score_request());
  ASSERT_TRUE(hit.ok()) << hit.error().message;
  EXPECT_TRUE(hit->stats.cache_hit);
}

TEST(ResponseCache, ImportRejectsBadLinesAndImportsNothing) {
  TempDir dir;
  auto source = open_cache(dir / "a.sqlite");
  {
    auto w = wrap(source, CacheMode::read_write);
    ASSERT_TRUE(w.model->generate(chat_request()).ok());
    ASSERT_TRUE(w.model->generate(prompt_request("second")).ok());
  }
  std::stringstream jsonl;
  ASSERT_TRUE(source->export_jsonl(jsonl).ok());
  std::string first, second;
  std::getline(jsonl, first);
  std::getline(jsonl, second);

  auto target = open_cache(dir / "b.sqlite");
  // A request edited without its key.
  std::string tampered = second;
  const auto at = tampered.find("\"max_tokens\":");
  ASSERT_NE(at, std::string::npos);
  tampered.replace(at, 13, "\"max_tokens\":9");
  std::istringstream in(first + "\n" + tampered + "\n");
  const auto r = target->import_jsonl(in, false);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("line 2"), std::string::npos) << r.error().message;
  EXPECT_EQ(*target->size(), 0);

  std::istringstream garbage(first + "\n{not json\n");
  const auto g = target->import_jsonl(garbage, false);
  ASSERT_FALSE(g.ok());
  EXPECT_NE(g.error().message.find("line 2"), std::string::npos);
  EXPECT_EQ(*target->size(), 0);
}

// Runs SQL on a cache file with a connection of its own.
void run_sql(const std::filesystem::path& path, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK)
      << sqlite3_errmsg(db);
  sqlite3_close(db);
}

// A cache holding one recorded score and one recorded generate answer.
std::filesystem::path recorded_cache(const TempDir& dir) {
  const auto path = dir / "c.sqlite";
  auto w = wrap(open_cache(path), CacheMode::read_write);
  EXPECT_TRUE(w.model->score(score_request()).ok());
  EXPECT_TRUE(w.model->generate(chat_request()).ok());
  return path;
}

TEST(ResponseCache, TamperedRowsAreDamagedEntriesNamingTheFileAndKey) {
  const struct {
    const char* update;
    const char* reason;
  } cases[] = {
      {"UPDATE responses SET latency_s = -560", "latency_s -560"},
      {"UPDATE responses SET tokens_in = -3", "a token count is negative"},
      {"UPDATE responses SET latency_source = 'guessed'", "unknown latency source 'guessed'"},
      {"UPDATE responses SET operation = 'dance'", "unknown operation 'dance'"},
      {"UPDATE responses SET latency_s = 'soon'", "latency_s is not a number"},
      {"UPDATE responses SET response = 'x' || response", "is damaged"},
      {"UPDATE responses SET response = '{\"logprobs\":[-1.5],\"candidate_tokens\":[1]}' "
       "WHERE operation = 'score'",
       "wrong number of scores"},
  };
  for (const auto& tampered : cases) {
    TempDir dir;
    const auto path = recorded_cache(dir);
    run_sql(path, tampered.update);
    {
      auto w = wrap(open_cache(path), CacheMode::replay);
      const auto r = w.model->score(score_request());
      ASSERT_FALSE(r.ok()) << tampered.update;
      EXPECT_EQ(r.error().kind, ErrorKind::cache) << tampered.update;
      const std::string key = request_key(canonical_request(w.model->identity(), score_request()));
      const std::string& m = r.error().message;
      EXPECT_NE(m.find("cache file " + path.string()), std::string::npos) << m;
      EXPECT_NE(m.find("entry " + key + " is damaged"), std::string::npos) << m;
      EXPECT_NE(m.find(tampered.reason), std::string::npos) << m;
      EXPECT_EQ(w.fake->score_calls, 0) << "a damaged entry must not pass as an answer";
      EXPECT_EQ(w.model->counters().damaged, 1) << tampered.update;
      EXPECT_EQ(w.model->counters().damaged_replaced, 0) << tampered.update;
    }
  }
}

TEST(ResponseCache, ADamagedEntryIsAskedAgainAndReplacedInReadWriteModeAndCounted) {
  for (const char* update :
       {"UPDATE responses SET latency_s = -560 WHERE operation = 'score'",
        "UPDATE responses SET response = '{\"logprobs\":[-1.5],\"candidate_tokens\":[1]}' "
        "WHERE operation = 'score'"}) {
    TempDir dir;
    const auto path = recorded_cache(dir);
    run_sql(path, update);
    {
      auto w = wrap(open_cache(path), CacheMode::read_write);
      const auto r = w.model->score(score_request());
      ASSERT_TRUE(r.ok()) << update << ": " << r.error().message;
      EXPECT_EQ(w.fake->score_calls, 1) << update;
      EXPECT_FALSE(r->stats.cache_hit);
      EXPECT_EQ(r->logprobs.size(), score_request().candidates.size());
      const CacheCounters c = w.model->counters();
      EXPECT_EQ(c.damaged, 1) << update;
      EXPECT_EQ(c.damaged_replaced, 1) << update;
      EXPECT_EQ(c.misses, 0) << update;
      // The sound generate entry beside it is still a hit.
      ASSERT_TRUE(w.model->generate(chat_request()).ok());
      EXPECT_EQ(w.model->counters().hits, 1);
    }
    // The replacement is a sound entry: replay answers it without the backend.
    auto replay = wrap(open_cache(path), CacheMode::replay);
    const auto again = replay.model->score(score_request());
    ASSERT_TRUE(again.ok()) << update << ": " << again.error().message;
    EXPECT_TRUE(again->stats.cache_hit);
    EXPECT_GE(again->stats.latency_s, 0.0);
    EXPECT_EQ(replay.fake->score_calls, 0);
    EXPECT_EQ(replay.model->counters().damaged, 0);
  }
}

TEST(ResponseCache, ZeroedPagesAreReportedAsADamagedFile) {
  TempDir dir;
  const auto path = dir / "c.sqlite";
  {
    auto w = wrap(open_cache(path), CacheMode::read_write);
    for (int i = 0; i < 200; ++i)
      ASSERT_TRUE(w.model->generate(prompt_request(numbered("request ", i))).ok());
  }
  std::string bytes = testing::read_bytes(path);
  ASSERT_GT(bytes.size(), 4u * 4096u);
  // Every page after the first (the schema) zeroed, as a torn disk write leaves them.
  std::fill(bytes.begin() + 4096, bytes.end(), '\0');
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  auto cache = ResponseCache::open(path);
  if (!cache) {
    EXPECT_EQ(cache.error().kind, ErrorKind::cache);
    EXPECT_NE(cache.error().message.find("damaged"), std::string::npos) << cache.error().message;
    return;
  }
  auto w = wrap(*cache, CacheMode::replay);
  const auto r = w.model->generate(prompt_request("request 7"));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().kind, ErrorKind::cache);
  EXPECT_NE(r.error().message.find("the file is damaged (SQLite: "), std::string::npos)
      << r.error().message;
}

// Runs `check` in a child process without the right to write where root could (as nobody
// when the tests run as root); returns the child's exit status, 0 when every check held.
int as_unprivileged(const std::function<int()>& check) {
  const pid_t child = fork();
  if (child == 0) {
    if (geteuid() == 0 && (setgid(65534) != 0 || setuid(65534) != 0)) _exit(90);
    _exit(check());
  }
  int status = 0;
  waitpid(child, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 99;
}

// Prints why a child check failed and gives its exit status.
int failed(int code, const std::string& message) {
  std::cerr << message << "\n";
  return code;
}

TEST(ResponseCache, ReadOnlyCachesAreRefusedForWritingAtOpenAndReplayFromAReadOnlyDirectory) {
  TempDir dir;
  const auto path = recorded_cache(dir);
  // The directory and the file: readable by everyone, writable by nobody but root.
  std::filesystem::permissions(dir.path(), std::filesystem::perms(0755));
  std::filesystem::permissions(path, std::filesystem::perms(0644));
  if (geteuid() != 0) {
    std::filesystem::permissions(dir.path(), std::filesystem::perms(0555));
    std::filesystem::permissions(path, std::filesystem::perms(0444));
  }
  const int status = as_unprivileged([&] {
    for (const auto mode : {ResponseCache::OpenMode::create, ResponseCache::OpenMode::existing}) {
      const auto rw = ResponseCache::open(path, mode);
      if (rw) return failed(1, "a read-only cache opened for writing");
      if (rw.error().kind != ErrorKind::cache) return failed(2, rw.error().message);
      if (rw.error().message.find("read-only: ") == std::string::npos ||
          rw.error().message.find("corrupt") != std::string::npos) {
        return failed(3, rw.error().message);
      }
    }
    const auto replay = ResponseCache::open(path, ResponseCache::OpenMode::read_only);
    if (!replay) return failed(4, replay.error().message);
    auto w = wrap(*replay, CacheMode::replay);
    const auto hit = w.model->score(score_request());
    if (!hit) return failed(5, hit.error().message);
    if (hit->stats.latency_source != LatencySource::replayed) return failed(6, "not replayed");
    if (!w.model->generate(chat_request())) return failed(7, "generate not replayed");
    if (!(*replay)->stats()) return failed(8, "no stats");
    return 0;
  });
  std::filesystem::permissions(dir.path(), std::filesystem::perms(0755));
  EXPECT_EQ(status, 0);
  EXPECT_FALSE(std::filesystem::exists(path.string() + "-wal"));
}

TEST(ResponseCache, ImportRejectsNegativeLatencies) {
  TempDir dir;
  const auto path = recorded_cache(dir);
  std::ostringstream exported;
  ASSERT_TRUE(open_cache(path)->export_jsonl(exported).ok());
  nlohmann::json line = nlohmann::json::parse(exported.str().substr(0, exported.str().find('\n')));
  line["latency_s"] = -560.0;
  std::istringstream in(line.dump() + "\n");
  const auto imported = open_cache(dir / "other.sqlite")->import_jsonl(in, false);
  ASSERT_FALSE(imported.ok());
  EXPECT_NE(imported.error().message.find("line 1: latency_s -560"), std::string::npos)
      << imported.error().message;
}

}  // namespace
}  // namespace lipbench::llm
