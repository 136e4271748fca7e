add_executable(lipbench
  main.cpp
  execute_command.cpp
  scenarios_command.cpp
  assign_command.cpp
  llm_options.cpp
  serve_command.cpp
  cache_command.cpp
)
target_link_libraries(lipbench PRIVATE lipbench::harness lipbench::allocation lipbench::llm CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
