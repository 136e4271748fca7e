// CachedLanguageModel: a backend behind the response cache.

#include "llm_cache/cache_internal.h"

#include <future>
#include <thread>

namespace lipbench::llm {

using namespace cache_detail;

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
  return {hits_.load(),   misses_.load(),  backend_calls_.load(),
          stored_.load(), damaged_.load(), damaged_replaced_.load()};
}

namespace {

LlmResult<GenerateResponse> call_backend(LanguageModel& m, const GenerateRequest& r) {
  return m.generate(r);
}
LlmResult<ScoreResponse> call_backend(LanguageModel& m, const ScoreRequest& r) {
  return m.score(r);
}

// The response a recorded entry holds; why it is damaged when find() marked it so, or its
// response does not decode, or has the wrong number of texts.
Result<GenerateResponse> decode_entry(const CacheEntry& e, const GenerateRequest& request) {
  if (!e.damage.empty()) return fail(e.damage);
  auto r = decode_generate(e.response);
  if (!r) return fail(r.error().message);
  if (r->texts.size() != static_cast<std::size_t>(request.n)) return fail("wrong number of texts");
  return std::move(r).value();
}

// The same for a score entry: the wrong number of scores is damage.
Result<ScoreResponse> decode_entry(const CacheEntry& e, const ScoreRequest& request) {
  if (!e.damage.empty()) return fail(e.damage);
  auto r = decode_score(e.response);
  if (!r) return fail(r.error().message);
  if (r->logprobs.size() != request.candidates.size()) return fail("wrong number of scores");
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

  // A recorded answer, with replayed stats; a damaged one is a cache error naming it.
  auto replayed = [&](const CacheEntry& e) -> LlmResult<Response> {
    auto r = decode_entry(e, request);
    if (!r) {
      return cache_error(cache_->path(), "entry " + e.key + " is damaged: " + r.error().message);
    }
    Response response = std::move(r).value();
    response.stats =
        CallStats{e.tokens_in, e.tokens_out, e.latency_s, LatencySource::replayed, true};
    ++hits_;
    return response;
  };
  auto damaged = [&](const CacheEntry& e) { return !decode_entry(e, request); };

  // In read-write mode a damaged entry is asked again and replaced; elsewhere it is an error.
  bool replace_damaged = false;
  if (mode_ != CacheMode::refresh) {
    auto found = cache_->find(key);
    if (!found) return Unexpected<LlmError>{found.error()};
    if (*found && damaged(**found)) {
      ++damaged_;
      if (mode_ != CacheMode::read_write) return replayed(**found);
      replace_damaged = true;
    } else if (*found) {
      return replayed(**found);
    } else {
      ++misses_;
      if (mode_ == CacheMode::replay) {
        return llm_fail(ErrorKind::cache_miss, "replay: no cached response in " +
                                                   cache_->path().string() + " for " +
                                                   describe(identity_, request) + ", key " + key);
      }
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
    if (found && *found && !damaged(**found)) {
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
  auto written = cache_->insert(entry, mode_ == CacheMode::refresh || replace_damaged);
  if (!written) {
    finish(Unexpected<LlmError>{written.error()});
    return Unexpected<LlmError>{written.error()};
  }
  if (*written) ++stored_;
  if (*written && replace_damaged) ++damaged_replaced_;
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
