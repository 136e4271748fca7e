// Tests of the SQLite response cache and the CachedLanguageModel decorator.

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

namespace lipbench::llm {
namespace {

using testing::FakeModel;
using testing::TempDir;

GenerateRequest chat_request() {
  GenerateRequest r;
  r.messages = {{"system", "You are a planner."},
                {"user", "Stack the red block on the blue block."}};
  r.temperature = 0.0;
  r.max_tokens = 128;
  r.stop = {"\n\n"};
  r.seed = 7;
  return r;
}

GenerateRequest prompt_request(const std::string& prompt) {
  GenerateRequest r;
  r.prompt = prompt;
  r.max_tokens = 32;
  return r;
}

// "prefix<number>"; appending avoids a false -Wrestrict of g++ 12 on operator+.
std::string numbered(const char* prefix, int number) {
  std::string s = prefix;
  s.append(std::to_string(number));
  return s;
}

ScoreRequest score_request() {
  return {"Skills so far:\n1. ", {"pick_and_place(red block, middle)", "done()", "stay()"}};
}

std::shared_ptr<ResponseCache> open_cache(const std::filesystem::path& path) {
  auto cache = ResponseCache::open(path);
  if (!cache) throw std::runtime_error(cache.error().message);
  return *cache;
}

// A model wrapped by a cache in a mode; `fake` stays valid while the wrapper lives.
struct Wrapped {
  FakeModel* fake;
  std::unique_ptr<CachedLanguageModel> model;
};
Wrapped wrap(std::shared_ptr<ResponseCache> cache, CacheMode mode) {
  auto fake = std::make_unique<FakeModel>();
  FakeModel* raw = fake.get();
  return {raw, std::make_unique<CachedLanguageModel>(std::move(fake), std::move(cache), mode)};
}

TEST(CacheKey, GoldenKeyDoesNotChange) {
  const ModelIdentity id{"openai",
                         "http://127.0.0.1:8000/v1",
                         "gpt-4",
                         {{"score_method", "echo"}},
                         "lipbench-openai/1"};
  const std::string canonical = canonical_request(id, chat_request());
  EXPECT_EQ(canonical,
            R"({"backend":{"base_url":"http://127.0.0.1:8000/v1","kind":"openai","model":"gpt-4",)"
            R"("settings":{"score_method":"echo"},"version":"lipbench-openai/1"},"format":2,)"
            R"("operation":"generate","request":)"
            R"({"max_tokens":128,"messages":[{"content":"You are a planner.","role":"system"},)"
            R"({"content":"Stack the red block on the blue block.","role":"user"}],"n":1,)"
            R"("sample_index":0,"seed":7,"stop":["\n\n"],"temperature":0.0}})");
  EXPECT_EQ(request_key(canonical),
            "da74e445fbde0f573a2e814e8a2ea9a98435992fd810fd0202d10f1635d4f0b4");
  EXPECT_EQ(request_key(canonical_request(id, score_request())),
            "a7b4899e679f48fc8aae93172886542bb456c78283e1fc958f72d9786929a174");
  EXPECT_EQ(request_key("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST(CacheKey, CoversEverySettingAndTheVersion) {
  const ModelIdentity id{"openai", "http://h/v1", "m", {}, "v1"};
  const std::string base = request_key(canonical_request(id, chat_request()));
  auto changed = [&](auto edit) {
    GenerateRequest r = chat_request();
    edit(r);
    return request_key(canonical_request(id, r));
  };
  EXPECT_NE(base, changed([](GenerateRequest& r) { r.temperature = 0.5; }));
  EXPECT_NE(base, changed([](GenerateRequest& r) { r.max_tokens = 129; }));
  EXPECT_NE(base, changed([](GenerateRequest& r) { r.stop.clear(); }));
  EXPECT_NE(base, changed([](GenerateRequest& r) { r.seed.reset(); }));
  EXPECT_NE(base, changed([](GenerateRequest& r) { r.n = 2; }));
  EXPECT_NE(base, changed([](GenerateRequest& r) { r.sample_index = 1; }));
  EXPECT_NE(base, changed([](GenerateRequest& r) { r.messages[0].role = "user"; }));
  ModelIdentity other = id;
  other.version = "v2";
  EXPECT_NE(base, request_key(canonical_request(other, chat_request())));
  other = id;
  other.model = "m2";
  EXPECT_NE(base, request_key(canonical_request(other, chat_request())));
  other = id;
  other.base_url = "http://other/v1";
  EXPECT_NE(base, request_key(canonical_request(other, chat_request())));
  other = id;
  other.settings["noise"] = "0.1";
  EXPECT_NE(base, request_key(canonical_request(other, chat_request())));
  // Chat and completion forms of the same text are different requests.
  GenerateRequest completion = prompt_request("Stack the red block on the blue block.");
  EXPECT_NE(request_key(canonical_request(id, completion)),
            request_key(canonical_request(id, prompt_request("Stack"))));
}

// The canonical form written with nlohmann::json: the fast writer must match it byte for byte,
// because import recomputes keys from parsed JSON.
std::string reference_canonical(const ModelIdentity& id, const GenerateRequest& r) {
  using nlohmann::json;
  json settings = json::object();
  for (const auto& [k, v] : id.settings) settings[k] = v;
  json req = {{"temperature", r.temperature},
              {"max_tokens", r.max_tokens},
              {"stop", r.stop},
              {"seed", r.seed ? json(*r.seed) : json(nullptr)},
              {"n", r.n},
              {"sample_index", r.sample_index}};
  if (r.is_chat()) {
    json messages = json::array();
    for (const auto& m : r.messages) messages.push_back({{"role", m.role}, {"content", m.content}});
    req["messages"] = messages;
  } else {
    req["prompt"] = r.prompt;
  }
  const json j = {{"format", 2},
                  {"operation", "generate"},
                  {"backend",
                   {{"kind", id.kind},
                    {"base_url", id.base_url},
                    {"model", id.model},
                    {"settings", settings},
                    {"version", id.version}}},
                  {"request", req}};
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

TEST(CacheKey, FastWriterMatchesNlohmannJson) {
  std::mt19937 rng(12345);
  const std::vector<std::string> alphabet = {"a",
                                             "Z",
                                             " ",
                                             "\n",
                                             "\t",
                                             "\"",
                                             "\\",
                                             "/",
                                             "\x01",
                                             "\x1f",
                                             "\x7f",
                                             "\xc3\xa9",
                                             "\xe2\x86\x92",
                                             "\xf0\x9f\xa4\x96",
                                             "\xff",
                                             "\xc3",
                                             "\xed\xa0\x80",
                                             "\xc0\xaf",
                                             "{}",
                                             "0"};
  auto random_text = [&](int max_len) {
    std::string s;
    const int n = std::uniform_int_distribution<int>(0, max_len)(rng);
    for (int i = 0; i < n; ++i) s += alphabet[rng() % alphabet.size()];
    return s;
  };
  for (int trial = 0; trial < 500; ++trial) {
    ModelIdentity id{random_text(5), random_text(8), random_text(6), {}, "v"};
    for (int k = 0; k < trial % 3; ++k) id.settings[random_text(4)] = random_text(4);
    GenerateRequest r;
    if (trial % 2) {
      for (int k = 0; k < 1 + trial % 3; ++k)
        r.messages.push_back({random_text(4), random_text(150)});
    } else {
      r.prompt = random_text(300);
    }
    r.temperature = std::uniform_real_distribution<double>(0, 2)(rng);
    if (trial % 5 == 0) r.temperature = 0;
    r.max_tokens = 1 + static_cast<int>(rng() % 5000);
    for (int k = 0; k < trial % 4; ++k) r.stop.push_back(random_text(3));
    if (trial % 3) r.seed = static_cast<std::int64_t>(rng()) - (1LL << 31);
    r.n = 1 + trial % 4;
    r.sample_index = trial % 7;
    ASSERT_EQ(canonical_request(id, r), reference_canonical(id, r)) << trial;
  }
}

TEST(CachedLanguageModel, MissThenHitInReadWriteMode) {
  TempDir dir;
  auto w = wrap(open_cache(dir / "c.sqlite"), CacheMode::read_write);
  const auto first = w.model->generate(chat_request());
  ASSERT_TRUE(first.ok()) << first.error().message;
  EXPECT_FALSE(first->stats.cache_hit);
  EXPECT_EQ(first->stats.latency_source, LatencySource::modelled);
  const auto second = w.model->generate(chat_request());
  ASSERT_TRUE(second.ok());
  EXPECT_TRUE(second->stats.cache_hit);
  EXPECT_EQ(second->stats.latency_source, LatencySource::replayed);
  EXPECT_DOUBLE_EQ(second->stats.latency_s, first->stats.latency_s);
  EXPECT_EQ(second->stats.tokens_in, first->stats.tokens_in);
  EXPECT_EQ(second->stats.tokens_out, first->stats.tokens_out);
  EXPECT_EQ(second->texts, first->texts);
  EXPECT_EQ(second->finish_reasons, first->finish_reasons);
  EXPECT_EQ(w.fake->generate_calls, 1);
  const auto c = w.model->counters();
  EXPECT_EQ(c.hits, 1);
  EXPECT_EQ(c.misses, 1);
  EXPECT_EQ(c.backend_calls, 1);
  EXPECT_EQ(c.stored, 1);
}

TEST(CachedLanguageModel, ScoresAreCachedIncludingImpossibleContinuations) {
  class InfModel final : public LanguageModel {
   public:
    LlmResult<GenerateResponse> generate(const GenerateRequest&) override {
      return llm_fail(ErrorKind::unsupported, "no");
    }
    LlmResult<ScoreResponse> score(const ScoreRequest& r) override {
      ScoreResponse out;
      for (std::size_t i = 0; i < r.candidates.size(); ++i) {
        out.logprobs.push_back(i == 1 ? -std::numeric_limits<double>::infinity() : -1.5 * i);
        out.candidate_tokens.push_back(static_cast<int>(i) + 1);
      }
      out.stats.latency_s = 0.01;
      return out;
    }
    Capabilities capabilities() const override { return {}; }
    ModelIdentity identity() const override { return {"inf", "", "inf", {}, "1"}; }
  };
  TempDir dir;
  CachedLanguageModel m(std::make_unique<InfModel>(), open_cache(dir / "c.sqlite"),
                        CacheMode::read_write);
  const auto live = m.score(score_request());
  ASSERT_TRUE(live.ok());
  const auto hit = m.score(score_request());
  ASSERT_TRUE(hit.ok()) << hit.error().message;
  EXPECT_TRUE(hit->stats.cache_hit);
  ASSERT_EQ(hit->logprobs.size(), 3u);
  EXPECT_DOUBLE_EQ(hit->logprobs[0], 0.0);
  EXPECT_TRUE(std::isinf(hit->logprobs[1]) && hit->logprobs[1] < 0);
  EXPECT_DOUBLE_EQ(hit->logprobs[2], -3.0);
  EXPECT_EQ(hit->candidate_tokens, (std::vector<int>{1, 2, 3}));
}

TEST(CachedLanguageModel, RecordedScoresReadBackExactly) {
  class AwkwardModel final : public LanguageModel {
   public:
    LlmResult<GenerateResponse> generate(const GenerateRequest&) override {
      return llm_fail(ErrorKind::unsupported, "no");
    }
    LlmResult<ScoreResponse> score(const ScoreRequest& r) override {
      ScoreResponse out;
      const double values[] = {-1.0 / 3.0, -1e-300, -123456.789e10, -0.0, -2.5e-7, -1e308};
      for (std::size_t i = 0; i < r.candidates.size(); ++i) {
        out.logprobs.push_back(values[i % 6]);
        out.candidate_tokens.push_back(static_cast<int>(i * 1000));
      }
      return out;
    }
    Capabilities capabilities() const override { return {}; }
    ModelIdentity identity() const override { return {"awkward", "", "a", {}, "1"}; }
  };
  TempDir dir;
  CachedLanguageModel m(std::make_unique<AwkwardModel>(), open_cache(dir / "c.sqlite"),
                        CacheMode::read_write);
  ScoreRequest r{"p", {}};
  for (int i = 0; i < 12; ++i) r.candidates.push_back(std::to_string(i));
  const auto live = m.score(r);
  const auto hit = m.score(r);
  ASSERT_TRUE(live.ok() && hit.ok());
  EXPECT_TRUE(hit->stats.cache_hit);
  EXPECT_EQ(hit->logprobs, live->logprobs);
  EXPECT_EQ(hit->candidate_tokens, live->candidate_tokens);
}

TEST(CachedLanguageModel, SampleIndexSeparatesEntries) {
  TempDir dir;
  auto cache = open_cache(dir / "c.sqlite");
  auto w = wrap(cache, CacheMode::read_write);
  GenerateRequest r = prompt_request("Say something.");
  r.temperature = 0.8;
  const auto s0 = w.model->generate(r);
  r.sample_index = 1;
  const auto s1 = w.model->generate(r);
  ASSERT_TRUE(s0.ok() && s1.ok());
  EXPECT_NE(s0->texts, s1->texts);
  EXPECT_EQ(*cache->size(), 2);
  EXPECT_EQ(w.fake->generate_calls, 2);
}

TEST(CachedLanguageModel, RefreshAlwaysCallsAndOverwrites) {
  TempDir dir;
  auto cache = open_cache(dir / "c.sqlite");
  {
    auto w = wrap(cache, CacheMode::read_write);
    ASSERT_TRUE(w.model->generate(chat_request()).ok());
  }
  auto w = wrap(cache, CacheMode::refresh);
  w.fake->fixed_reply = "a fresh answer";
  const auto r = w.model->generate(chat_request());
  ASSERT_TRUE(r.ok());
  EXPECT_FALSE(r->stats.cache_hit);
  EXPECT_EQ(r->texts.front(), "a fresh answer");
  ASSERT_TRUE(w.model->generate(chat_request()).ok());
  EXPECT_EQ(w.fake->generate_calls, 2);
  EXPECT_EQ(*cache->size(), 1);
  auto replay = wrap(cache, CacheMode::replay);
  const auto replayed = replay.model->generate(chat_request());
  ASSERT_TRUE(replayed.ok());
  EXPECT_EQ(replayed->texts.front(), "a fresh answer");
}

TEST(CachedLanguageModel, ReplayAnswersOnlyFromTheCache) {
  TempDir dir;
  auto cache = open_cache(dir / "c.sqlite");
  {
    auto w = wrap(cache, CacheMode::read_write);
    ASSERT_TRUE(w.model->score(score_request()).ok());
  }
  auto w = wrap(cache, CacheMode::replay);
  const auto hit = w.model->score(score_request());
  ASSERT_TRUE(hit.ok());
  EXPECT_EQ(hit->stats.latency_source, LatencySource::replayed);
  EXPECT_DOUBLE_EQ(hit->stats.latency_s, 0.125);

  const auto miss = w.model->generate(prompt_request("Where is the green bowl?"));
  ASSERT_FALSE(miss.ok());
  EXPECT_EQ(miss.error().kind, ErrorKind::cache_miss);
  const std::string& m = miss.error().message;
  EXPECT_NE(m.find("Where is the green bowl?"), std::string::npos) << m;
  EXPECT_NE(m.find("fake-model"), std::string::npos) << m;
  EXPECT_NE(m.find((dir / "c.sqlite").string()), std::string::npos) << m;
  const std::string key = request_key(
      canonical_request(w.model->identity(), prompt_request("Where is the green bowl?")));
  EXPECT_NE(m.find(key), std::string::npos) << m;
  EXPECT_EQ(w.fake->generate_calls + w.fake->score_calls, 0);
  EXPECT_EQ(*cache->size(), 1);
}

TEST(CachedLanguageModel, AnswerOfAnotherBackendVersionIsAMiss) {
  TempDir dir;
  auto cache = open_cache(dir / "c.sqlite");
  auto wrap_version = [&](const std::string& version, CacheMode mode) {
    auto fake = std::make_unique<FakeModel>();
    fake->version = version;
    FakeModel* raw = fake.get();
    return Wrapped{raw, std::make_unique<CachedLanguageModel>(std::move(fake), cache, mode)};
  };
  {
    auto v1 = wrap_version("fake/1", CacheMode::read_write);
    ASSERT_TRUE(v1.model->generate(chat_request()).ok());
    ASSERT_TRUE(v1.model->score(score_request()).ok());
  }
  // Another version replays nothing recorded by the first, and names its miss.
  auto v2 = wrap_version("fake/2", CacheMode::replay);
  const auto miss = v2.model->generate(chat_request());
  ASSERT_FALSE(miss.ok());
  EXPECT_EQ(miss.error().kind, ErrorKind::cache_miss);
  EXPECT_FALSE(v2.model->score(score_request()).ok());
  // The recording version still hits.
  auto v1 = wrap_version("fake/1", CacheMode::replay);
  const auto hit = v1.model->generate(chat_request());
  ASSERT_TRUE(hit.ok());
  EXPECT_TRUE(hit->stats.cache_hit);
  // In rw mode the new version calls its backend and records beside the old entry.
  auto v2rw = wrap_version("fake/2", CacheMode::read_write);
  ASSERT_TRUE(v2rw.model->generate(chat_request()).ok());
  EXPECT_EQ(v2rw.fake->generate_calls, 1);
  EXPECT_EQ(*cache->size(), 3);
}

TEST(CachedLanguageModel, OffModeNeedsNoFile) {
  auto fake = std::make_unique<FakeModel>();
  FakeModel* raw = fake.get();
  CachedLanguageModel m(std::move(fake), nullptr, CacheMode::off);
  ASSERT_TRUE(m.generate(chat_request()).ok());
  ASSERT_TRUE(m.generate(chat_request()).ok());
  EXPECT_EQ(raw->generate_calls, 2);
  EXPECT_THROW(CachedLanguageModel(std::make_unique<FakeModel>(), nullptr, CacheMode::replay),
               std::invalid_argument);
}

TEST(CachedLanguageModel, ErrorsAreNotRecorded) {
  TempDir dir;
  auto cache = open_cache(dir / "c.sqlite");
  auto w = wrap(cache, CacheMode::read_write);
  w.fake->can_score = false;
  const auto r = w.model->score(score_request());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().kind, ErrorKind::unsupported);
  EXPECT_EQ(*cache->size(), 0);
}

TEST(CachedLanguageModel, EightThreadsMakeOneEntryAndOneCall) {
  TempDir dir;
  auto cache = open_cache(dir / "c.sqlite");
  auto w = wrap(cache, CacheMode::read_write);
  std::vector<std::thread> threads;
  std::vector<std::vector<std::string>> texts(8);
  std::atomic<int> failures{0};
  for (int t = 0; t < 8; ++t) {
    threads.emplace_back([&, t] {
      const auto r = w.model->generate(chat_request());
      if (!r) {
        ++failures;
        return;
      }
      texts[t] = r->texts;
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(failures, 0);
  EXPECT_EQ(*cache->size(), 1);
  EXPECT_EQ(w.fake->generate_calls, 1);
  for (const auto& t : texts) EXPECT_EQ(t, texts.front());
  EXPECT_EQ(w.model->counters().hits, 7);
}

TEST(CachedLanguageModel, EightThreadsOfDistinctRequestsShareOneFile) {
  TempDir dir;
  auto cache = open_cache(dir / "c.sqlite");
  auto w = wrap(cache, CacheMode::read_write);
  std::vector<std::thread> threads;
  std::atomic<int> failures{0};
  for (int t = 0; t < 8; ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < 25; ++i) {
        if (!w.model->generate(prompt_request(numbered("p", t * 1000 + i)))) ++failures;
        if (!w.model->generate(prompt_request(numbered("shared ", i)))) ++failures;
      }
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(failures, 0);
  EXPECT_EQ(*cache->size(), 8 * 25 + 25);
}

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
    }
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

TEST(CacheMode, ParsesTheCommandLineNames) {
  for (const auto mode :
       {CacheMode::read_write, CacheMode::replay, CacheMode::refresh, CacheMode::off}) {
    EXPECT_EQ(parse_cache_mode(to_string(mode)), mode);
  }
  EXPECT_FALSE(parse_cache_mode("readonly").has_value());
  EXPECT_EQ(default_cache_path("results/run1"),
            std::filesystem::path("results/run1") / "llm-cache.sqlite");
}

}  // namespace
}  // namespace lipbench::llm
