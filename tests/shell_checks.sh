# shellcheck shell=bash
# The checks of the tests written in bash (tests/slurm/slurm_script_test.sh,
# tests/bench/bench_scripts_test.sh), sourced by them:
#   source "$source_dir/tests/shell_checks.sh"
# `check DESCRIPTION COMMAND...` runs the command and prints "ok: DESCRIPTION" or counts a
# failure; `contains TEXT PART` is true when TEXT holds PART; `checks_done` ends the test: status 1
# when a check failed, else "PASSED".
failures=0
check() {
  local what=$1
  shift
  if "$@"; then echo "ok: $what"; else echo "FAILED: $what" >&2; failures=$((failures + 1)); fi
}
contains() { grep -qF -- "$2" <<<"$1"; }
checks_done() {
  ((failures == 0)) || { echo "$failures checks failed" >&2; exit 1; }
  echo "PASSED"
}
