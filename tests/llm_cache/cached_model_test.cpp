// Tests of CachedLanguageModel: a backend behind the response cache.

#include "llm_cache/response_cache.h"

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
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

}  // namespace
}  // namespace lipbench::llm
