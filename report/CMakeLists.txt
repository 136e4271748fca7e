# Pictures and pages of trials and runs: dependency graphs (DOT, SVG), Gantt charts, bar charts
# and the self-contained HTML report (docs/report.md). Sits between planners/ and app/.
add_library(lipbench_report
  svg.cpp
  trial_view.cpp
  trial_graph.cpp
  gantt.cpp
  charts.cpp
  curve_chart.cpp
  html_report.cpp
  tables_html.cpp
)
add_library(lipbench::report ALIAS lipbench_report)
target_include_directories(lipbench_report PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/lipbench>)
target_link_libraries(lipbench_report
  PUBLIC lipbench::scenarios lipbench::harness lipbench::metrics lipbench::util nlohmann_json::nlohmann_json
  PRIVATE fmt::fmt)
