# Pictures and pages (report/): one executable per component.
lipbench_add_test(NAME report_svg_tests SOURCES svg_test.cpp LIBS lipbench::report)
lipbench_add_test(NAME report_trial_graph_tests SOURCES trial_graph_test.cpp LIBS lipbench::report)
lipbench_add_test(NAME report_gantt_tests SOURCES gantt_test.cpp LIBS lipbench::report)
lipbench_add_test(NAME report_charts_tests SOURCES charts_test.cpp LIBS lipbench::report)
lipbench_add_test(NAME report_curve_chart_tests SOURCES curve_chart_test.cpp LIBS lipbench::report)
lipbench_add_test(NAME report_html_tests SOURCES html_report_test.cpp LIBS lipbench::report)

# `lipbench plan --out` and `lipbench report` run as a program on real trials.
lipbench_add_test(NAME report_files_tests SOURCES report_files_test.cpp LIBS lipbench::report)
add_dependencies(report_files_tests lipbench)

# report.html and trial.html loaded in headless Chromium (needs the chromium package).
lipbench_add_test(NAME report_browser_tests SOURCES browser_test.cpp LIBS lipbench::report
  LABELS slow)
add_dependencies(report_browser_tests lipbench)
