# The two set-up commands of the README. Both install missing Debian packages first.
PRESET ?= release
BUILD := build/$(PRESET)
LIPBENCH := $(BUILD)/app/lipbench

.PHONY: deps configure build test reproduce bench format clean

deps:
	@bash scripts/install-deps.sh

configure: deps
	@cmake --preset $(PRESET) >/dev/null

build: configure
	@cmake --build --preset $(PRESET)

test: build
	@cd $(BUILD) && ctest --output-on-failure -j2 --timeout 600

reproduce: build
	@$(LIPBENCH) reproduce

bench: build
	@$(BUILD)/bench/lipbench_bench

format:
	@git ls-files '*.cpp' '*.h' | xargs clang-format -i

clean:
	@rm -rf build
