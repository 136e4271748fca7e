#pragma once
// Requests and wrappers shared by the tests of the response cache.

#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>

#include "llm_cache/response_cache.h"
#include "tests/llm/test_support.h"

namespace lipbench::llm::cache_test {

using testing::FakeModel;
using testing::TempDir;

inline GenerateRequest chat_request() {
  GenerateRequest r;
  r.messages = {{"system", "You are a planner."},
                {"user", "Stack the red block on the blue block."}};
  r.temperature = 0.0;
  r.max_tokens = 128;
  r.stop = {"\n\n"};
  r.seed = 7;
  return r;
}

inline GenerateRequest prompt_request(const std::string& prompt) {
  GenerateRequest r;
  r.prompt = prompt;
  r.max_tokens = 32;
  return r;
}

// "prefix<number>"; appending avoids a false -Wrestrict of g++ 12 on operator+.
inline std::string numbered(const char* prefix, int number) {
  std::string s = prefix;
  s.append(std::to_string(number));
  return s;
}

inline ScoreRequest score_request() {
  return {"Skills so far:\n1. ", {"pick_and_place(red block, middle)", "done()", "stay()"}};
}

inline std::shared_ptr<ResponseCache> open_cache(const std::filesystem::path& path) {
  auto cache = ResponseCache::open(path);
  if (!cache) throw std::runtime_error(cache.error().message);
  return *cache;
}

// A model wrapped by a cache in a mode; `fake` stays valid while the wrapper lives.
struct Wrapped {
  FakeModel* fake;
  std::unique_ptr<CachedLanguageModel> model;
};
inline Wrapped wrap(std::shared_ptr<ResponseCache> cache, CacheMode mode) {
  auto fake = std::make_unique<FakeModel>();
  FakeModel* raw = fake.get();
  return {raw, std::make_unique<CachedLanguageModel>(std::move(fake), std::move(cache), mode)};
}

}  // namespace lipbench::llm::cache_test
