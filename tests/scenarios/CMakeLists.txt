lipbench_add_test(NAME scenarios_goal_tests SOURCES goal_test.cpp LIBS lipbench::scenarios)
lipbench_add_test(NAME scenarios_catalog_tests SOURCES scenario_test.cpp LIBS lipbench::scenarios)
lipbench_add_test(NAME scenarios_min_steps_tests SOURCES min_steps_test.cpp LIBS lipbench::scenarios)
lipbench_add_test(NAME scenarios_min_steps_slow_tests SOURCES min_steps_slow_test.cpp LIBS lipbench::scenarios LABELS slow)
