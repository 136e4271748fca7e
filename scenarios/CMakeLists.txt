# The scenario code beside its data: the JSON documents and their readers, the catalog of trials,
# goal parsing and consistency, the minimal-step search and its cache, validation, and
# make_trial_setup. The data (environments/, exp1/, exp2/, experiments/, min_steps.json,
# schema/) is read at run time from the scenarios directory.
add_library(lipbench_scenarios
  catalog.cpp
  documents.cpp
  goal_parser.cpp
  json_reader.cpp
  min_steps.cpp
  min_steps_cache.cpp
  min_steps_arm_path.cpp
  min_steps_heuristic.cpp
  min_steps_round.cpp
  min_steps_state.cpp
  scenario.cpp
  trial_setup.cpp
  validation.cpp
)
add_library(lipbench::scenarios ALIAS lipbench_scenarios)
target_link_libraries(lipbench_scenarios
  PUBLIC lipbench::harness nlohmann_json::nlohmann_json
  PRIVATE fmt::fmt)
# The scenarios directory used when neither --scenarios nor LIPBENCH_SCENARIOS names one.
set_source_files_properties(scenario.cpp PROPERTIES COMPILE_DEFINITIONS
  LIPBENCH_DEFAULT_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/scenarios")
