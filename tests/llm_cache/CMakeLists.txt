lipbench_add_test(NAME llm_cache_tests
  SOURCES
    cached_model_test.cpp
    canonical_request_test.cpp
    canonical_backend_test.cpp
    response_cache_test.cpp
  LIBS lipbench::llm_cache lipbench::llm PkgConfig::HTTPLIB SQLite::SQLite3 nlohmann_json::nlohmann_json)
