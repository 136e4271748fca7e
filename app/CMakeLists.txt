add_executable(lipbench
  main.cpp
  execute_command.cpp
)
target_link_libraries(lipbench PRIVATE lipbench::harness CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
