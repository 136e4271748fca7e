# The language-model layer: the LanguageModel interface, its backends, the response cache, the
# latency model and token accounting. It links nothing above it (no harness, planners, scenarios).
add_library(lipbench_llm
  language_model.cpp
  token_counter.cpp
  latency_model.cpp
  response_cache.cpp
  openai_backend.cpp
  openai_server.cpp
  backend_factory.cpp
  reference/world_text.cpp
  reference/symbolic_plan.cpp
  reference/instruction.cpp
  reference/reference_model.cpp
  reference/formats.cpp
  reference/joint_plan.cpp
  reference/lip_llm_format.cpp
  reference/roco_format.cpp
  reference/smart_llm_format.cpp
)
add_library(lipbench::llm ALIAS lipbench_llm)
target_link_libraries(lipbench_llm
  PUBLIC lipbench::util nlohmann_json::nlohmann_json
  PRIVATE SQLite::SQLite3 OpenSSL::Crypto PkgConfig::HTTPLIB fmt::fmt Threads::Threads)
