lipbench_add_test(NAME metrics_tests SOURCES metrics_test.cpp LIBS lipbench::metrics)
