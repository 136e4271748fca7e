#!/bin/bash
# The wall-clock phases of one `lipbench run` (docs/performance.md, "The serial part"): the time
# before the first trial starts (program start, catalog and min-steps, models, git revision),
# the trials, the records read back with the tables, the trial pages, and report.html with the
# exit. Timestamps come from strace (Debian's `strace`): the first worker thread's creation, the
# opening of trials.jsonl for reading, the first and last trial page and report.html.
#
# Usage: bench/run_phases.sh LIPBENCH JOBS [more run flags...]
#   e.g. bench/run_phases.sh build/release/app/lipbench 1 --experiment exp1,exp2
set -euo pipefail
if [[ $# -lt 2 ]]; then
  sed -n '2,10p' "$0" >&2
  exit 2
fi
bin=$1
jobs=$2
shift 2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
strace -f -ttt -e trace=openat,clone3,exit_group -e signal=none -o "$work/trace" \
  "$bin" run --jobs "$jobs" --out "$work/run" "$@" >/dev/null
python3 - "$work/trace" "$work/run" <<'PY'
import sys

lines = open(sys.argv[1]).read().splitlines()
run = sys.argv[2]
stamp = lambda line: float(line.split()[1])
def first(predicate):
    return next(stamp(l) for l in lines if predicate(l))
start, end = stamp(lines[0]), stamp(lines[-1])
workers = first(lambda l: "clone3(" in l and "CLONE_THREAD" in l)
read_back = first(lambda l: f'{run}/trials.jsonl", O_RDONLY' in l)
pages = [stamp(l) for l in lines if f"{run}/trials/" in l]
report = first(lambda l: f"{run}/report.html" in l)
first_page, last_page = (pages[0], pages[-1]) if pages else (report, report)
phases = [("before the first trial", workers - start), ("trials", read_back - workers),
          ("records read back and tables", first_page - read_back),
          ("trial pages", last_page - first_page), ("report.html and exit", end - last_page)]
total = end - start
print(f"total {total:.3f} s")
for name, seconds in phases:
    print(f"  {name:30s} {seconds:7.3f} s  {100 * seconds / total:5.1f} %")
PY
