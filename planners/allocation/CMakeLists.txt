# The allocator of LiP-LLM: exact and reference solvers of the assignment problem (3).
add_library(lipbench_allocation
  assignment.cpp
  assignment_io.cpp
  baseline_solvers.cpp
  ipopt_solver.cpp
  lp_relaxation.cpp
  sap_solver.cpp
  simplex_solver.cpp
  solvers.cpp
  tie_break.cpp
)
add_library(lipbench::allocation ALIAS lipbench_allocation)
target_link_libraries(lipbench_allocation
  PUBLIC lipbench::util nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::IPOPT lipbench_glpk fmt::fmt)
