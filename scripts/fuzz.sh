#!/usr/bin/env bash
# Runs the libFuzzer targets of fuzz/ for a bounded time each, starting from the seed corpus of
# the shipped files (fuzz/make_seeds.py) plus what earlier runs found. A crash, leak, sanitizer
# report or timeout fails the script, naming the target and the saved input.
#
# Usage: scripts/fuzz.sh [--build DIR] [--seconds N] [--seed S] [TARGET...]
#   --build DIR   a build directory with LIPBENCH_FUZZ=ON (default build/asan, the `asan`
#                 preset's, which also has the sanitized unit tests; build/fuzz has the targets
#                 alone); configured with the preset of its name and built here (-j2) when it
#                 has no fuzz targets yet
#   --seconds N   fuzzing time per target (default 60: the eleven targets take about 12 minutes)
#   --seed S      libFuzzer's random seed (default 0: a new one each run); the ctest tests pass a
#                 fixed one, so that a test fails or passes alike on every run of one revision
#   TARGET        target names without the _fuzz suffix (default: all)
# The corpus grows in DIR/fuzz-corpus/<target>, crashing inputs land in DIR/fuzz-crashes/.
# Every input that once crashed a target is kept in fuzz/regressions/<target>/ and replayed
# first on every run.
# Each target's ctest test fuzz.<target> (label `slow`) runs this script for one target.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$root/build/asan"
seconds=60
seed=0
targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build="$2"; shift 2 ;;
    --seconds) seconds="$2"; shift 2 ;;
    --seed) seed="$2"; shift 2 ;;
    -h|--help) awk 'NR > 1 && /^#/ { print; next } NR > 1 { exit }' "$0"; exit 0 ;;
    -*) echo "fuzz.sh: unknown option $1" >&2; exit 2 ;;
    *) targets+=("$1"); shift ;;
  esac
done
if [ "${#targets[@]}" -eq 0 ]; then
  targets=(skill_string plan_file scenario_document dependency_answer roco_execute smart_llm_plan
           openai_response cache_rows trials_record assignment_problem command_line)
fi

missing=()
for target in "${targets[@]}"; do
  [ -x "$build/fuzz/${target}_fuzz" ] || missing+=("${target}_fuzz")
done
if [ "${#missing[@]}" -gt 0 ]; then
  if [ ! -f "$build/CMakeCache.txt" ]; then
    (cd "$root" && cmake --preset "$(basename "$build")" >/dev/null)
  fi
  cmake --build "$build" --target "${missing[@]}" -j2
fi

seeds="$(mktemp -d)"
# The targets that read files (scenario documents, trials.jsonl, cache files) write one scratch
# file per input in the temporary directory: on tmpfs when there is one, so that SQLite's syncs
# do not bound the cache target to a few inputs a second.
scratch="$(mktemp -d -p "$( [ -w /dev/shm ] && echo /dev/shm || echo "${TMPDIR:-/tmp}")")"
trap 'rm -rf "$seeds" "$scratch"' EXIT
python3 "$root/fuzz/make_seeds.py" "$seeds"

failed=()
for target in "${targets[@]}"; do
  corpus="$build/fuzz-corpus/$target"
  crashes="$build/fuzz-crashes/$target"
  mkdir -p "$corpus" "$crashes"
  inputs=("$corpus" "$seeds/$target")
  [ -d "$root/fuzz/regressions/$target" ] && inputs+=("$root/fuzz/regressions/$target")
  echo "fuzz: $target for ${seconds} s" >&2
  # -max_len 65536: the largest shipped scenario document is about 30 KB.
  if ! TMPDIR="$scratch" "$build/fuzz/${target}_fuzz" "${inputs[@]}" -max_total_time="$seconds" \
      -seed="$seed" -timeout=10 -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 \
      -artifact_prefix="$crashes/" >"$build/fuzz-$target.log" 2>&1; then
    echo "fuzz: $target FAILED; the log is $build/fuzz-$target.log, the input in $crashes/" >&2
    tail -n 30 "$build/fuzz-$target.log" >&2
    failed+=("$target")
  else
    executed=$(sed -n 's/^stat::number_of_executed_units: *//p' "$build/fuzz-$target.log")
    added=$(sed -n 's/^stat::new_units_added: *//p' "$build/fuzz-$target.log")
    echo "fuzz: $target ok: ${executed:-?} inputs in ${seconds} s, ${added:-?} new," \
      "corpus $(find "$corpus" -type f | wc -l) files" >&2
  fi
done

if [ "${#failed[@]}" -gt 0 ]; then
  echo "fuzz: failures in ${failed[*]}" >&2
  exit 1
fi
echo "fuzz: no failures in ${#targets[@]} targets" >&2
