# libFuzzer targets, one per parser of outside text (docs/reliability.md, "Fuzzing"). Built only
# with clang and -DLIPBENCH_FUZZ=ON (the `fuzz` preset), where every library is compiled with
# -fsanitize=fuzzer-no-link,address,undefined; scripts/fuzz.sh runs them for a bounded time.

# lipbench_add_fuzzer(NAME LIBS...): NAME_fuzz from NAME_fuzz.cpp, linked with libFuzzer.
function(lipbench_add_fuzzer name)
  add_executable(${name}_fuzz ${name}_fuzz.cpp)
  target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name}_fuzz PRIVATE ${ARGN})
endfunction()

lipbench_add_fuzzer(skill_string lipbench::scenarios)
lipbench_add_fuzzer(plan_file lipbench::scenarios)
lipbench_add_fuzzer(scenario_document lipbench::scenarios)
lipbench_add_fuzzer(dependency_answer lipbench::planners lipbench::scenarios)
lipbench_add_fuzzer(roco_execute lipbench::planners lipbench::scenarios)
lipbench_add_fuzzer(smart_llm_plan lipbench::planners lipbench::scenarios)
lipbench_add_fuzzer(openai_response lipbench::llm_backends)
lipbench_add_fuzzer(cache_rows lipbench::llm_cache nlohmann_json::nlohmann_json)
lipbench_add_fuzzer(trials_record lipbench::metrics)
lipbench_add_fuzzer(assignment_problem lipbench::allocation)
