# The experiments library without starting the program: selection and sharding, the run
# directory (torn-line policy, validation, resume, lock) and the executor's errored-trial policy.
lipbench_add_test(NAME experiments_tests
  SOURCES selection_test.cpp run_directory_test.cpp executor_test.cpp experiment_runner_test.cpp
    sweep_test.cpp studies_test.cpp
  LIBS lipbench::experiments lipbench::planners lipbench::llm_backends)
