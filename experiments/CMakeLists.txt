# The experiment runner as a library (docs/running-experiments.md): the typed run plan, trial
# selection and sharding, the run directory (manifest, lock, resume, the torn-line policy), the
# executor (thread pool, errored trials) and the tables and report of a run. Sits between
# report/ and app/.
add_library(lipbench_experiments
  run_plan.cpp
  selection.cpp
  build_info.cpp
  run_directory.cpp
  run_files.cpp
  executor.cpp
  experiment_runner.cpp
  calibration.cpp
  sweep.cpp
  studies.cpp
)
add_library(lipbench::experiments ALIAS lipbench_experiments)
target_include_directories(lipbench_experiments PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(lipbench_experiments
  PUBLIC lipbench::report lipbench::scenarios lipbench::harness
         lipbench::llm_cache lipbench::metrics lipbench::llm nlohmann_json::nlohmann_json
  PRIVATE CLI11::CLI11 fmt::fmt lipbench::llm_backends PkgConfig::NLOPT)
# The run files record the source tree's git revision and find results/paper/ in it.
set_source_files_properties(build_info.cpp PROPERTIES COMPILE_DEFINITIONS
  "LIPBENCH_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\";LIPBENCH_VERSION=\"${PROJECT_VERSION}\"")
