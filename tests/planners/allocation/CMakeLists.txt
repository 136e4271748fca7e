lipbench_add_test(NAME allocation_tests
  SOURCES
    assignment_problem_test.cpp
    assignment_io_test.cpp
    baseline_solvers_test.cpp
    lp_solvers_test.cpp
    sap_solver_test.cpp
    solver_agreement_test.cpp
    solvers_test.cpp
    tie_break_test.cpp
  LIBS lipbench::allocation)

# The long random sweeps; they run with the rest in CI.
lipbench_add_test(NAME allocation_slow_tests
  SOURCES solver_sweep_slow_test.cpp
  LIBS lipbench::allocation
  LABELS slow)
