# filled in by its component

# `lipbench assign` run as a program (allocation).
lipbench_add_test(NAME assign_command_tests SOURCES assign_command_test.cpp
  LIBS nlohmann_json::nlohmann_json)
add_dependencies(assign_command_tests lipbench)

# `lipbench run`, `merge` and `report` run as a program (experiments and tables).
lipbench_add_test(NAME run_command_tests SOURCES run_command_test.cpp
  LIBS nlohmann_json::nlohmann_json)
add_dependencies(run_command_tests lipbench)
