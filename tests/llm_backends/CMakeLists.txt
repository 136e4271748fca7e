lipbench_add_test(NAME llm_backends_tests
  SOURCES
    openai_server_test.cpp
    openai_backend_test.cpp
    reference_model_lip_llm_test.cpp
    reference_model_prompt_forms_test.cpp
    reference_model_dialogue_test.cpp
    reference_model_noise_test.cpp
    lexicon_test.cpp
    instruction_test.cpp
    instruction_world_test.cpp
    instruction_surface_test.cpp
    instruction_discourse_test.cpp
    instruction_narration_test.cpp
    instruction_robots_test.cpp
    instruction_misreadings_test.cpp
    instruction_prepositions_test.cpp
    instruction_clauses_test.cpp
    instruction_areas_test.cpp
    instruction_chains_test.cpp
    instruction_relative_test.cpp
    instruction_lists_test.cpp
    instruction_ordinary_test.cpp
    instruction_everyday_test.cpp
    error_channels_test.cpp
    reference_context_test.cpp
    prompt_reading_test.cpp
  LIBS lipbench::llm_backends lipbench::llm_cache lipbench::llm PkgConfig::HTTPLIB nlohmann_json::nlohmann_json)
