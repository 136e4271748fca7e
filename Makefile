# The two set-up commands of the README. Both install missing Debian packages first.
# `make test` runs the release suite, then the sanitized step (`test-asan`); `make test ASAN=0`
# runs the release suite alone (docs/reliability.md, "Sanitizers").
PRESET ?= release
BUILD := build/$(PRESET)
LIPBENCH := $(BUILD)/app/lipbench
ASAN ?= 1
# [s] how long the sanitized step fuzzes each target (fuzz/CMakeLists.txt, fuzz.* tests).
FUZZ_SECONDS ?= 10

.PHONY: deps configure build test test-release test-asan reproduce bench format clean

deps:
	@bash scripts/install-deps.sh

configure: deps
	@cmake --preset $(PRESET) >/dev/null

build: configure
	@cmake --build --preset $(PRESET)

test: test-release
ifeq ($(ASAN)$(PRESET),1release)
	@$(MAKE) --no-print-directory test-asan
endif

# The whole suite of the preset's build (unit and slow tests).
test-release: build
	@cd $(BUILD) && ctest --output-on-failure -j2 --timeout 600

# The `asan` preset (clang 14, AddressSanitizer + UndefinedBehaviorSanitizer, libFuzzer
# coverage): every unit test (the `unit_tests` target: each test executable of label `unit` and
# the `lipbench` program their tests run), then every fuzz target for FUZZ_SECONDS from the
# shipped seed corpus. The slow tests stay in the release suite (docs/reliability.md,
# "Sanitizers").
FUZZ_TARGETS := skill_string_fuzz plan_file_fuzz scenario_document_fuzz dependency_answer_fuzz \
  roco_execute_fuzz smart_llm_plan_fuzz openai_response_fuzz cache_rows_fuzz trials_record_fuzz \
  assignment_problem_fuzz command_line_fuzz
test-asan: deps
	@cmake --preset asan -DLIPBENCH_FUZZ_SECONDS=$(FUZZ_SECONDS) >/dev/null
	@start=$$(date +%s) && \
	  cmake --build build/asan -j2 --target unit_tests $(FUZZ_TARGETS) && \
	  built=$$(date +%s) && \
	  (cd build/asan && UBSAN_OPTIONS=print_stacktrace=1 \
	     ctest --output-on-failure -j2 --timeout 600 -L unit -E '_NOT_BUILT$$') && \
	  tested=$$(date +%s) && \
	  (cd build/asan && ctest --output-on-failure -j2 --timeout 600 -R '^fuzz\.') && \
	  echo "test-asan: build $$((built - start)) s, unit tests $$((tested - built)) s," \
	       "fuzzing $$(($$(date +%s) - tested)) s"

reproduce: build
	@$(LIPBENCH) reproduce

bench: build
	@$(BUILD)/bench/lipbench_bench

format:
	@git ls-files '*.cpp' '*.h' | xargs clang-format -i

clean:
	@rm -rf build
