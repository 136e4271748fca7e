lipbench_add_test(NAME llm_tests
  SOURCES
    token_counter_test.cpp
    latency_model_test.cpp
    backend_factory_test.cpp
    response_cache_test.cpp
    openai_server_test.cpp
    openai_backend_test.cpp
    reference_model_test.cpp
  LIBS lipbench::llm PkgConfig::HTTPLIB SQLite::SQLite3 nlohmann_json::nlohmann_json)
