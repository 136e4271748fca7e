# The language-model interface: LanguageModel and its requests, backend specs and the backend
# registry, the token counter and the latency model. No backend, no cache, no network or
# database library: a planner or plugin that links this gets only the interface.
add_library(lipbench_llm
  language_model.cpp
  prompt_forms.cpp
  token_counter.cpp
  latency_model.cpp
  backend_factory.cpp
)
add_library(lipbench::llm ALIAS lipbench_llm)
target_include_directories(lipbench_llm PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/lipbench>)
target_link_libraries(lipbench_llm
  PUBLIC lipbench::util nlohmann_json::nlohmann_json
  PRIVATE fmt::fmt)
