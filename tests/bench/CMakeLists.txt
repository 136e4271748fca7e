# The bench scripts that watch one `lipbench run` (bench/run_phases.sh, bench/thread_states.sh)
# and their shared argument handling (bench/lib/observed_run.sh), run by bash; the runs under
# strace and perf sched are skipped, with the reason, where those tools cannot trace.
add_test(NAME bench_scripts_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench_scripts_test.sh $<TARGET_FILE:lipbench>
          ${PROJECT_SOURCE_DIR})
set_tests_properties(bench_scripts_test PROPERTIES LABELS unit TIMEOUT 300)
add_dependencies(unit_tests lipbench)
# LeakSanitizer stops with a fatal error under ptrace, and the scripts run the sanitized lipbench
# under strace: leaks are checked by every other sanitized test.
if(LIPBENCH_SANITIZE)
  set_tests_properties(bench_scripts_test PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
endif()
