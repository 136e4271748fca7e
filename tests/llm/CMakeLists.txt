lipbench_add_test(NAME llm_tests
  SOURCES
    token_counter_test.cpp
    latency_model_test.cpp
    backend_factory_test.cpp
    prompt_forms_test.cpp
  LIBS lipbench::llm lipbench::llm_backends PkgConfig::HTTPLIB nlohmann_json::nlohmann_json)
