include(GoogleTest)

# Every executable that the `unit` tests run (the test executables of label `unit` and the
# programs their tests start): what the sanitized step of `make test` builds (Makefile,
# test-asan; docs/reliability.md, "Sanitizers").
add_custom_target(unit_tests)

# lipbench_add_test(NAME <name> SOURCES <files...> LIBS <targets...> [LABELS <labels...>])
# One executable per component; every test case is registered with ctest individually.
# Label `slow` marks heavy checks (every other test is `unit`): CI still runs them.
function(lipbench_add_test)
  cmake_parse_arguments(T "" "NAME" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main GTest::gmock)
  target_compile_definitions(${T_NAME} PRIVATE
    LIPBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}" LIPBENCH_BINARY_DIR="${PROJECT_BINARY_DIR}")
  # One label per test (`unit` unless given): a list does not survive gtest_discover_tests'
  # generated script, so `ctest -L slow` / `-LE slow` select on exactly one value.
  if(T_LABELS)
    list(GET T_LABELS 0 label)
  else()
    set(label unit)
  endif()
  gtest_discover_tests(${T_NAME} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${label})
  if(label STREQUAL "unit")
    add_dependencies(unit_tests ${T_NAME})
  endif()
endfunction()

add_subdirectory(util)
add_subdirectory(metrics)
add_subdirectory(llm)
add_subdirectory(llm_cache)
add_subdirectory(llm_backends)
add_subdirectory(harness)
add_subdirectory(scenarios)
add_subdirectory(planners)
add_subdirectory(report)
add_subdirectory(experiments)
add_subdirectory(app)
add_subdirectory(slurm)
add_subdirectory(bench)
