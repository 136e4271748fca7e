add_library(lipbench_metrics
  metrics.cpp
  outcome.cpp
  aggregate.cpp
  fidelity.cpp
  paper_values.cpp
  table_cells.cpp
  table_render.cpp
  tables.cpp
)
add_library(lipbench::metrics ALIAS lipbench_metrics)
target_include_directories(lipbench_metrics PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/lipbench>)
target_link_libraries(lipbench_metrics PUBLIC lipbench::util nlohmann_json::nlohmann_json
  PRIVATE fmt::fmt)
