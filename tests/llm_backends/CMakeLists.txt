lipbench_add_test(NAME llm_backends_tests
  SOURCES
    openai_server_test.cpp
    openai_backend_test.cpp
    reference_model_test.cpp
    lexicon_test.cpp
    instruction_test.cpp
    error_channels_test.cpp
    reference_context_test.cpp
  LIBS lipbench::llm_backends lipbench::llm_cache lipbench::llm PkgConfig::HTTPLIB nlohmann_json::nlohmann_json)
