# The world, skills, rules, motion, simulator, goal evaluation, plans, the planner API and
# registry, plugin loading, per-trial LLM accounting and the trial runner. It depends on the
# language-model interface only (no backend, no cache).
add_library(lipbench_harness
  world.cpp
  skill.cpp
  event_queue.cpp
  motion.cpp
  rules.cpp
  simulator.cpp
  observation.cpp
  plan.cpp
  goal.cpp
  planner.cpp
  plugin.cpp
  model_accounting.cpp
  trial_runner.cpp
)
add_library(lipbench::harness ALIAS lipbench_harness)
target_include_directories(lipbench_harness PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/lipbench>)
target_link_libraries(lipbench_harness
  PUBLIC lipbench::util lipbench::llm lipbench::metrics Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE fmt::fmt ${CMAKE_DL_LIBS} SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared SUNDIALS::sunnonlinsolfixedpoint_shared)
