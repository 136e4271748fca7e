add_executable(lipbench
  main.cpp
  cli_checks.cpp
  execute_command.cpp
  plan_command.cpp
  scenarios_command.cpp
  assign_command.cpp
  llm_options.cpp
  plugin_options.cpp
  serve_command.cpp
  cache_command.cpp
  run_flags.cpp
  run_command.cpp
  calibrate_command.cpp
  sweep_command.cpp
  report_command.cpp
)
target_link_libraries(lipbench PRIVATE lipbench::experiments lipbench::report lipbench::planners lipbench::scenarios lipbench::harness lipbench::allocation lipbench::llm_backends lipbench::llm_cache lipbench::llm CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
