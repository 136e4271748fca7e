lipbench_add_test(NAME util_tests SOURCES durations_test.cpp LIBS lipbench::util)
