# The language-model backends: the embedded reference model, the OpenAI-compatible HTTP client
# and the OpenAI-compatible server of `lipbench serve`. Each registers itself through an explicit
# register_*_backend(LanguageModelRegistry&).
add_library(lipbench_llm_backends
  openai_backend.cpp
  openai_http.cpp
  openai_scoring.cpp
  openai_server.cpp
  reference/world_text.cpp
  reference/symbolic_plan.cpp
  reference/lexicon.cpp
  reference/instruction.cpp
  reference/instruction_words.cpp
  reference/instruction_places.cpp
  reference/instruction_grid.cpp
  reference/instruction_names.cpp
  reference/instruction_scene.cpp
  reference/instruction_robots.cpp
  reference/instruction_styles.cpp
  reference/instruction_surface.cpp
  reference/instruction_discourse.cpp
  reference/instruction_clauses.cpp
  reference/reference_model.cpp
  reference/formats.cpp
  reference/joint_plan.cpp
  reference/joint_step_format.cpp
  reference/prompt_reading.cpp
  reference/lip_llm_format.cpp
  reference/roco_format.cpp
  reference/smart_llm_format.cpp
  reference/error_channels.cpp
  reference/model_profile.cpp
)
add_library(lipbench::llm_backends ALIAS lipbench_llm_backends)
target_link_libraries(lipbench_llm_backends
  PUBLIC lipbench::llm nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::HTTPLIB OpenSSL::Crypto fmt::fmt Threads::Threads lipbench_wordnet)
# The shipped model profiles of the source tree, for a program run from its build tree.
target_compile_definitions(lipbench_llm_backends PRIVATE
  LIPBENCH_DEFAULT_PROFILES_DIR="${PROJECT_SOURCE_DIR}/llm_backends/reference/profiles")
