lipbench_add_test(NAME harness_event_queue_tests SOURCES event_queue_test.cpp LIBS lipbench::harness)
lipbench_add_test(NAME harness_motion_tests SOURCES motion_test.cpp LIBS lipbench::harness)
lipbench_add_test(NAME harness_simulator_tests SOURCES simulator_test.cpp LIBS lipbench::harness)
lipbench_add_test(NAME harness_skill_tests SOURCES skill_test.cpp LIBS lipbench::harness)
lipbench_add_test(NAME harness_plan_tests SOURCES plan_test.cpp LIBS lipbench::harness)
lipbench_add_test(NAME harness_observation_tests SOURCES observation_test.cpp LIBS lipbench::harness)

# Planner plugins (harness/plugin.h): test libraries built like out-of-tree plugins. One good,
# one without the entry point, one built for another API version, one whose registration fails,
# and a plain shared library that is no plugin at all.
foreach(plugin good no_entry wrong_version failing)
  add_library(test_${plugin}_plugin MODULE plugins/${plugin}_plugin.cpp)
  target_link_libraries(test_${plugin}_plugin PRIVATE lipbench::harness)
endforeach()
add_library(test_plain_library MODULE plugins/plain_library.cpp)
lipbench_add_test(NAME harness_plugin_tests SOURCES plugin_test.cpp LIBS lipbench::harness)
target_compile_definitions(harness_plugin_tests PRIVATE
  TEST_GOOD_PLUGIN="$<TARGET_FILE:test_good_plugin>"
  TEST_NO_ENTRY_PLUGIN="$<TARGET_FILE:test_no_entry_plugin>"
  TEST_WRONG_VERSION_PLUGIN="$<TARGET_FILE:test_wrong_version_plugin>"
  TEST_FAILING_PLUGIN="$<TARGET_FILE:test_failing_plugin>"
  TEST_PLAIN_LIBRARY="$<TARGET_FILE:test_plain_library>")
add_dependencies(harness_plugin_tests test_good_plugin test_no_entry_plugin
  test_wrong_version_plugin test_failing_plugin test_plain_library)
