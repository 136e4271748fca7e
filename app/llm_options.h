#pragma once
// The language-model options shared by every command that talks to a model (--llm, --model,
// --base-url, --api-key-env, --cache, --cache-mode) and the code that turns them into a
// LanguageModel: the backend made through the registry, wrapped by the response cache.

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "experiments/run_plan.h"
#include "llm/backend_factory.h"
#include "llm/language_model.h"
#include "llm_cache/response_cache.h"

namespace lipbench::app {

/// The values of the language-model options.
struct LlmOptions {
  std::string spec = "reference";  ///< --llm: a backend spec, KIND[:KEY=VALUE,...]
  std::string model;               ///< --model: the spec's model option
  std::string base_url;            ///< --base-url: the spec's base_url option
  std::string api_key_env;         ///< --api-key-env: the spec's api_key_env option
  std::string cache_file;          ///< --cache: the cache file, empty for the command's default
  /// --cache-mode: rw, replay, refresh or off; empty when not given (then rw, or the run's
  /// default of run_cache_mode).
  std::string cache_mode;
};

/// The values of --llm-for PLANNER=SPEC (repeatable) by planner name (variants included): the
/// spec text of each. Throws std::invalid_argument naming the item when one is not PLANNER=SPEC
/// or names a planner twice.
std::map<std::string, std::string> parse_llm_for(const std::vector<std::string>& items);

/// Adds the options to a command; `with_cache` adds --cache and --cache-mode too.
void add_llm_options(CLI::App& command, LlmOptions& options, bool with_cache = true);

/// The error channels the reference backend's spec takes as rates (`reference:NAME=RATE`), the
/// names `sweep --channel` and the ablation of `reproduce` accept.
std::vector<std::string> reference_error_channels();

/// A registry holding every built-in backend.
llm::LanguageModelRegistry make_llm_registry();

/// The backend spec of the options: --llm with --model, --base-url and --api-key-env merged in as
/// spec options. Throws std::invalid_argument when a flag repeats an option of the spec.
llm::BackendSpec llm_spec(const LlmOptions& options);

/// The --cache-mode of the options, rw when not given; throws std::invalid_argument naming the
/// value when unknown.
llm::CacheMode cache_mode(const LlmOptions& options);

/// The cache mode of a run (`run`, `reproduce`) whose models are `models`: --cache-mode when
/// given; otherwise off when there is no --cache and every model is the reference backend (it is
/// deterministic and offline, and recomputing its answers costs less than recording them,
/// docs/performance.md), else rw.
llm::CacheMode run_cache_mode(const LlmOptions& options,
                              const std::vector<llm::BackendSpec>& models);

/// Makes the language model of the options: the backend behind the response cache in the chosen
/// mode (`off` included: then nothing is cached, but the counters count). The cache file is
/// --cache, else `default_cache`; with neither, the mode must be off. A replay needs an existing
/// file. Throws std::invalid_argument or std::runtime_error with a one-line message on a
/// configuration error or an unusable cache file.
std::unique_ptr<llm::CachedLanguageModel> open_language_model(
    const LlmOptions& options, const llm::LanguageModelRegistry& registry,
    const std::filesystem::path& default_cache);

/// Opens the models of a run for the runner: the backend of each spec behind one response cache
/// (opened by the first call, in `mode`), so that every model of the run shares the cache file,
/// each under its own keys.
experiments::ModelOpener make_model_opener(const LlmOptions& options, llm::CacheMode mode);

}  // namespace lipbench::app
