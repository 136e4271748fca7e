#include "app/llm_options.h"

#include <algorithm>
#include <stdexcept>

#include "llm_backends/openai_backend.h"
#include "llm_backends/reference/error_channels.h"
#include "llm_backends/reference/reference_model.h"
#include "llm_cache/response_cache.h"

namespace lipbench::app {

namespace {

/// Entries the commands' response cache writes per transaction (docs/llm-backends.md, "File").
constexpr std::size_t kCacheWriteBatch = 256;

}  // namespace

void add_llm_options(CLI::App& command, LlmOptions& options, bool with_cache) {
  command.add_option("--llm", options.spec, "language model backend: KIND[:KEY=VALUE,...]")
      ->capture_default_str();
  command.add_option("--model", options.model, "model name (the backend's model option)");
  command.add_option("--base-url", options.base_url,
                     "server URL for the openai backend, e.g. http://127.0.0.1:8000/v1");
  command.add_option("--api-key-env", options.api_key_env,
                     "environment variable holding the API key (default OPENAI_API_KEY)");
  if (with_cache) {
    command.add_option("--cache", options.cache_file, "response cache file (SQLite)");
    command
        .add_option("--cache-mode", options.cache_mode,
                    "rw, replay, refresh or off (default rw; off for the reference backend "
                    "without --cache)")
        ->check(CLI::IsMember({"rw", "replay", "refresh", "off"}));
  }
}

std::map<std::string, std::string> parse_llm_for(const std::vector<std::string>& items) {
  std::map<std::string, std::string> out;
  for (const auto& item : items) {
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == item.size()) {
      throw std::invalid_argument("--llm-for '" + item + "': expected PLANNER=SPEC");
    }
    if (!out.emplace(item.substr(0, eq), item.substr(eq + 1)).second) {
      throw std::invalid_argument("--llm-for names " + item.substr(0, eq) + " twice");
    }
  }
  return out;
}

std::vector<std::string> reference_error_channels() {
  std::vector<std::string> names;
  for (const auto& channel : llm::error_channels()) names.emplace_back(channel.name);
  return names;
}

llm::LanguageModelRegistry make_llm_registry() {
  llm::LanguageModelRegistry registry;
  llm::register_openai_backend(registry);
  llm::register_reference_backend(registry);
  return registry;
}

llm::BackendSpec llm_spec(const LlmOptions& options) {
  llm::BackendSpec spec = llm::BackendSpec::parse(options.spec);
  auto merge = [&](const char* flag, const char* key, const std::string& value) {
    if (value.empty()) return;
    if (spec.options.count(key)) {
      throw std::invalid_argument(std::string(flag) + " repeats the option " + key + " of --llm " +
                                  options.spec);
    }
    spec.options[key] = value;
  };
  merge("--model", "model", options.model);
  merge("--base-url", "base_url", options.base_url);
  merge("--api-key-env", "api_key_env", options.api_key_env);
  return spec;
}

llm::CacheMode cache_mode(const LlmOptions& options) {
  if (options.cache_mode.empty()) return llm::CacheMode::read_write;
  const auto mode = llm::parse_cache_mode(options.cache_mode);
  if (!mode) {
    throw std::invalid_argument("--cache-mode " + options.cache_mode +
                                " is not one of rw, replay, refresh, off");
  }
  return *mode;
}

llm::CacheMode run_cache_mode(const LlmOptions& options,
                              const std::vector<llm::BackendSpec>& models) {
  if (!options.cache_mode.empty() || !options.cache_file.empty()) return cache_mode(options);
  const bool all_reference =
      std::all_of(models.begin(), models.end(),
                  [](const llm::BackendSpec& spec) { return spec.kind == "reference"; });
  return all_reference ? llm::CacheMode::off : llm::CacheMode::read_write;
}

namespace {

/// The response cache of the options in `mode`, null in off mode.
std::shared_ptr<llm::ResponseCache> open_cache(const LlmOptions& options, llm::CacheMode mode,
                                               const std::filesystem::path& default_cache) {
  if (mode == llm::CacheMode::off) return nullptr;
  const std::filesystem::path path =
      options.cache_file.empty() ? default_cache : std::filesystem::path(options.cache_file);
  if (path.empty()) {
    throw std::invalid_argument("--cache-mode " + std::string(llm::to_string(mode)) +
                                " needs --cache FILE");
  }
  // Replay never writes: it opens the file read-only, so a cache on a read-only medium works;
  // the other modes find out at once when the file cannot be written.
  auto cache = llm::ResponseCache::open(path, mode == llm::CacheMode::replay
                                                  ? llm::ResponseCache::OpenMode::read_only
                                                  : llm::ResponseCache::OpenMode::create);
  if (!cache) throw std::runtime_error(cache.error().message);
  // A run records thousands of answers: one transaction per batch, not per answer.
  (*cache)->set_write_batch(kCacheWriteBatch);
  return std::move(*cache);
}

}  // namespace

std::unique_ptr<llm::CachedLanguageModel> open_language_model(
    const LlmOptions& options, const llm::LanguageModelRegistry& registry,
    const std::filesystem::path& default_cache) {
  const llm::CacheMode mode = cache_mode(options);
  auto backend = registry.create(llm_spec(options));
  return std::make_unique<llm::CachedLanguageModel>(std::move(backend),
                                                    open_cache(options, mode, default_cache), mode);
}

experiments::ModelOpener make_model_opener(const LlmOptions& options, llm::CacheMode mode) {
  struct Shared {
    llm::LanguageModelRegistry registry = make_llm_registry();
    std::shared_ptr<llm::ResponseCache> cache;
    bool opened = false;
  };
  auto shared = std::make_shared<Shared>();
  return [options, mode, shared](const llm::BackendSpec& spec,
                                 const std::filesystem::path& default_cache) {
    if (!shared->opened) {
      shared->cache = open_cache(options, mode, default_cache);
      shared->opened = true;
    }
    return std::make_unique<llm::CachedLanguageModel>(shared->registry.create(spec), shared->cache,
                                                      mode);
  };
}

}  // namespace lipbench::app
