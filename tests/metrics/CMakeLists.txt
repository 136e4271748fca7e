lipbench_add_test(NAME metrics_tests
  SOURCES metrics_test.cpp outcome_test.cpp tables_test.cpp fidelity_test.cpp
  LIBS lipbench::metrics lipbench::report)
