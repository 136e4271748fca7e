# libFuzzer targets, one per parser of outside text (docs/reliability.md, "Fuzzing"). Built only
# with clang and -DLIPBENCH_FUZZ=ON (the `asan` and `fuzz` presets), where every library is
# compiled with -fsanitize=fuzzer-no-link,address,undefined; scripts/fuzz.sh runs them for a
# bounded time from the seed corpus of the shipped files (fuzz/make_seeds.py).

# [s] fuzzing time of each target's ctest test (fuzz.NAME, label `slow`); scripts/fuzz.sh
# --seconds N runs them for longer.
set(LIPBENCH_FUZZ_SECONDS 10 CACHE STRING "Seconds each fuzz.* ctest test fuzzes its target")
# libFuzzer seed of the fuzz.* ctest tests: fixed, so that one revision fuzzes the same inputs on
# every run (in the time given) and a finding can be reproduced; scripts/fuzz.sh alone draws one.
set(LIPBENCH_FUZZ_SEED 1 CACHE STRING "libFuzzer -seed of the fuzz.* ctest tests (0: a new one each run)")

# lipbench_add_fuzzer(NAME LIBS...): NAME_fuzz from NAME_fuzz.cpp, linked with libFuzzer, and,
# in a build with tests, the ctest test fuzz.NAME that fuzzes it for LIPBENCH_FUZZ_SECONDS.
function(lipbench_add_fuzzer name)
  add_executable(${name}_fuzz ${name}_fuzz.cpp)
  target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name}_fuzz PRIVATE ${ARGN})
  if(LIPBENCH_BUILD_TESTS)
    add_test(NAME fuzz.${name}
             COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/fuzz.sh --build ${PROJECT_BINARY_DIR}
                     --seconds ${LIPBENCH_FUZZ_SECONDS} --seed ${LIPBENCH_FUZZ_SEED} ${name})
    set_tests_properties(fuzz.${name} PROPERTIES LABELS slow
                         TIMEOUT 600)
  endif()
endfunction()

lipbench_add_fuzzer(skill_string lipbench::scenarios)
lipbench_add_fuzzer(plan_file lipbench::scenarios)
lipbench_add_fuzzer(scenario_document lipbench::scenarios)
lipbench_add_fuzzer(dependency_answer lipbench::planners lipbench::scenarios)
lipbench_add_fuzzer(roco_execute lipbench::planners lipbench::scenarios)
lipbench_add_fuzzer(smart_llm_plan lipbench::planners lipbench::scenarios)
lipbench_add_fuzzer(openai_response lipbench::llm_backends)
lipbench_add_fuzzer(cache_rows lipbench::llm_cache nlohmann_json::nlohmann_json SQLite::SQLite3)
lipbench_add_fuzzer(trials_record lipbench::metrics)
lipbench_add_fuzzer(assignment_problem lipbench::allocation)
lipbench_add_fuzzer(command_line lipbench_app_options)
