# shellcheck shell=bash
# Sourced by the bench scripts that watch one `lipbench run` from outside (bench/run_phases.sh,
# bench/thread_states.sh) with the script's arguments, LIPBENCH JOBS [more run flags...]:
#   source "$(dirname "$0")/lib/observed_run.sh" "$@"
# With fewer than two arguments it prints the script's header comment (its usage) to stderr and
# exits with status 2. Otherwise it sets `bin`, `jobs`, `run_flags` (an array of the rest), `work`
# (a temporary directory, removed at exit) and `run_dir` ($work/run, the run's --out), and defines
# run_under.
if [[ $# -lt 2 ]]; then
  sed -n '2,/^[^#]/{/^#/p}' "$0" >&2
  exit 2
fi
bin=$1
jobs=$2
run_flags=("${@:3}")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
run_dir="$work/run"

# Runs `"$@" LIPBENCH run --jobs JOBS --out RUN_DIR FLAGS...`: a tool and its options observing
# the run, e.g. `run_under strace -f -o "$work/trace"`. The run's output is discarded; when it
# fails, its stderr is printed and the script exits with status 1.
run_under() {
  "$@" "$bin" run --jobs "$jobs" --out "$run_dir" "${run_flags[@]}" >/dev/null 2>"$work/stderr" ||
    {
      cat "$work/stderr" >&2
      exit 1
    }
}
