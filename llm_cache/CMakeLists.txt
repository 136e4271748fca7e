# The response cache: a SQLite store of model answers keyed by the canonical request and the
# backend's identity, the LanguageModel wrapper that reads and writes it, and its JSONL
# export/import.
add_library(lipbench_llm_cache
  cache_codec.cpp
  cache_transfer.cpp
  cached_model.cpp
  canonical_request.cpp
  response_cache.cpp
)
add_library(lipbench::llm_cache ALIAS lipbench_llm_cache)
target_link_libraries(lipbench_llm_cache
  PUBLIC lipbench::llm
  PRIVATE SQLite::SQLite3 OpenSSL::Crypto fmt::fmt Threads::Threads)
