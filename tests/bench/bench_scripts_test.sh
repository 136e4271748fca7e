#!/usr/bin/env bash
# The bench scripts that watch one `lipbench run` (bench/run_phases.sh, bench/thread_states.sh)
# and the argument handling they share (bench/lib/observed_run.sh): the usage and status 2
# without arguments, the arguments as they reach `lipbench run` (a stand-in program records
# them), a failing run's stderr and status 1, the temporary directory removed at exit; then each
# script on a small selection with the real program, when its tool (strace, perf sched) works
# here.
#
#   tests/bench/bench_scripts_test.sh LIPBENCH SOURCE_DIR
set -euo pipefail

[[ $# -eq 2 ]] || { echo "usage: $0 LIPBENCH SOURCE_DIR" >&2; exit 2; }
lipbench=$(realpath "$1")
source_dir=$(realpath "$2")
work=$(mktemp -d "${TMPDIR:-/tmp}/lipbench-bench-scripts-test.XXXXXX")
trap 'rm -rf "$work"' EXIT
# shellcheck source=tests/shell_checks.sh
source "$source_dir/tests/shell_checks.sh"
# The scripts' temporary directories go here, so that their removal can be checked.
export TMPDIR=$work/tmp
mkdir -p "$TMPDIR"
no_leftovers() { [[ -z "$(ls -A "$TMPDIR")" ]]; }

for script in run_phases thread_states; do
  status=0
  usage=$("$source_dir/bench/$script.sh" 2>&1) || status=$?
  check "$script.sh without arguments: status 2" test "$status" -eq 2
  check "$script.sh without arguments: its own usage" \
    contains "$usage" "# Usage: bench/$script.sh LIPBENCH JOBS [more run flags...]"
  check "$script.sh without arguments: nothing past its header" \
    test "$(grep -vc '^#' <<<"$usage")" -eq 0
done

# A stand-in for lipbench that records its arguments, one a line, and fails on --fail.
fake=$work/fake-lipbench
cat >"$fake" <<'SH'
#!/usr/bin/env bash
printf '%s\n' "$@" >"$RECORD"
echo "progress on stdout"
if [[ " $* " == *" --fail "* ]]; then echo "fake: the run failed" >&2; exit 3; fi
SH
chmod +x "$fake"
export RECORD=$work/arguments
observe() { # observe ARGS...: sources the shared piece with ARGS and runs `run_under env`
  bash -c 'set -euo pipefail; source "$1/bench/lib/observed_run.sh" "${@:2}"
           run_under env; echo "run_dir=$run_dir"' observe "$source_dir" "$@"
}
out=$(observe "$fake" 3 --experiment exp2 --planners "smart llm")
mapfile -t arguments <"$RECORD"
check "the run's arguments: run --jobs JOBS --out DIR, then the flags as given" \
  test "${arguments[*]:0:4} ${arguments[*]:5}" = "run --jobs 3 --out --experiment exp2 --planners smart llm"
check "a flag with a space stays one argument" test "${#arguments[@]}" -eq 9
check "--out is run_dir" contains "$out" "run_dir=${arguments[4]}"
check "the run's stdout is discarded" test "$(grep -c progress <<<"$out")" -eq 0
check "the temporary directory is removed at exit" no_leftovers
status=0
err=$(observe "$fake" 1 --fail 2>&1 >/dev/null) || status=$?
check "a failing run: status 1" test "$status" -eq 1
check "a failing run: its stderr is printed" contains "$err" "fake: the run failed"
check "a failing run: the temporary directory is removed" no_leftovers

selection=(--experiment exp2 --planners smart-llm --levels L1 --constraints C1)
# watched NAME WHY PROBE...: bench/NAME.sh on the selection, its output in `out`, when the probe
# command works here; false, with WHY, when it does not.
watched() {
  local name=$1 why=$2
  shift 2
  if ! "$@" >/dev/null 2>&1; then
    echo "skipped: $name.sh on a selection ($why)"
    return 1
  fi
  out=$("$source_dir/bench/$name.sh" "$lipbench" 2 "${selection[@]}")
  check "$name.sh: the temporary directory is removed" no_leftovers
}
if watched run_phases "strace cannot trace here" strace -f -o /dev/null true; then
  check "run_phases.sh: the total and three phases" \
    test "$(grep -cE '^total [0-9.]+ s$|^  [a-z].* s +[0-9.]+ %$' <<<"$out")" -eq 4
fi
if watched thread_states "perf sched cannot record here" \
  perf sched record -o "$work/probe.data" -- true; then
  check "thread_states.sh: the main thread and the two workers" \
    test "$(grep -c '^lipbench\[' <<<"$out")" -eq 3
fi

checks_done
