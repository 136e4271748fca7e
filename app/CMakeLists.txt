# The options shared by the commands and their parsing into a run plan (no command runs here):
# linked by the program and by the command-line fuzz target (fuzz/command_line_fuzz.cpp).
add_library(lipbench_app_options STATIC cli_checks.cpp llm_options.cpp plugin_options.cpp
  run_flags.cpp)
target_link_libraries(lipbench_app_options PUBLIC lipbench::experiments lipbench::planners
  lipbench::llm_backends lipbench::llm_cache lipbench::llm CLI11::CLI11 fmt::fmt)

add_executable(lipbench
  main.cpp
  execute_command.cpp
  plan_command.cpp
  scenarios_command.cpp
  assign_command.cpp
  serve_command.cpp
  cache_command.cpp
  run_command.cpp
  calibrate_command.cpp
  sweep_command.cpp
  report_command.cpp
)
target_link_libraries(lipbench PRIVATE lipbench_app_options lipbench::experiments lipbench::report lipbench::planners lipbench::scenarios lipbench::harness lipbench::allocation lipbench::llm_backends lipbench::llm_cache lipbench::llm CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
