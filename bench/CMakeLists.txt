# One Google Benchmark executable for the whole suite: `make bench` runs it.
# Each component adds its own source file here.
add_executable(lipbench_bench
  harness_bench.cpp
  allocation_bench.cpp
  llm_bench.cpp
  reading_bench.cpp
  scenarios_bench.cpp
  trial_bench.cpp
)
target_link_libraries(lipbench_bench PRIVATE lipbench::planners lipbench::scenarios lipbench::harness lipbench::allocation lipbench::llm_backends lipbench::llm_cache lipbench::llm benchmark::benchmark_main)

# The reference model's reading accuracy on the scenario trials (bench/measure_reading.py).
add_executable(lipbench_reading_check reading_check.cpp)
target_link_libraries(lipbench_reading_check PRIVATE lipbench::scenarios lipbench::harness lipbench::llm_backends nlohmann_json::nlohmann_json)
