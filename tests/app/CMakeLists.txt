# filled in by its component

# `lipbench assign` run as a program (allocation).
lipbench_add_test(NAME assign_command_tests SOURCES assign_command_test.cpp
  LIBS nlohmann_json::nlohmann_json)
add_dependencies(assign_command_tests lipbench)

# Wrong command lines and unreadable inputs, run as the program (docs/reliability.md).
lipbench_add_test(NAME app_input_errors_tests SOURCES input_errors_test.cpp)
add_dependencies(app_input_errors_tests lipbench)

# `lipbench run`, `merge` and `report` run as a program (experiments and tables).
lipbench_add_test(NAME run_command_tests SOURCES run_command_test.cpp
  LIBS nlohmann_json::nlohmann_json SQLite::SQLite3)
add_dependencies(run_command_tests lipbench)

# `--plugin`, the baselines and docs/adding-a-planner.md, run as a program (harness/plugin.h).
lipbench_add_test(NAME app_plugin_tests SOURCES plugin_command_test.cpp
  LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(app_plugin_tests PRIVATE
  TEST_GOOD_PLUGIN="$<TARGET_FILE:test_good_plugin>"
  TEST_NO_ENTRY_PLUGIN="$<TARGET_FILE:test_no_entry_plugin>"
  TEST_WRONG_VERSION_PLUGIN="$<TARGET_FILE:test_wrong_version_plugin>")
add_dependencies(app_plugin_tests lipbench test_good_plugin test_no_entry_plugin
  test_wrong_version_plugin)

# examples/planner-plugin/ built against a fresh `cmake --install` prefix and run through
# --plugin: configures and compiles a separate project, hence slow.
lipbench_add_test(NAME app_plugin_example_tests SOURCES plugin_example_test.cpp
  LIBS nlohmann_json::nlohmann_json LABELS slow)
target_compile_definitions(app_plugin_example_tests PRIVATE
  CMAKE_COMMAND="${CMAKE_COMMAND}" CMAKE_CXX_COMPILER="${CMAKE_CXX_COMPILER}")
add_dependencies(app_plugin_example_tests lipbench lipbench_harness lipbench_llm lipbench_metrics)

# The built-in planners through the openai backend against a chat-only server on 127.0.0.1.
lipbench_add_test(NAME chat_only_server_tests SOURCES chat_only_server_test.cpp
  LIBS lipbench::planners lipbench::scenarios lipbench::llm_backends)

# `lipbench plan` as the README writes it, and its text printer for every planner's events.
lipbench_add_test(NAME plan_command_tests SOURCES plan_command_test.cpp
  LIBS nlohmann_json::nlohmann_json)
add_dependencies(plan_command_tests lipbench test_good_plugin)
target_compile_definitions(plan_command_tests PRIVATE
  TEST_GOOD_PLUGIN="$<TARGET_FILE:test_good_plugin>")

# `lipbench scenarios validate FILE` run as a program: the missing-minimal-steps report and
# --update-min-steps.
lipbench_add_test(NAME scenarios_command_tests SOURCES scenarios_command_test.cpp
  LIBS nlohmann_json::nlohmann_json)
add_dependencies(scenarios_command_tests lipbench)

# `lipbench --help` and each command's --help against README and each other.
lipbench_add_test(NAME app_help_tests SOURCES help_test.cpp)
add_dependencies(app_help_tests lipbench)
