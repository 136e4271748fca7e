#!/bin/bash
# The wall-clock phases of one `lipbench run` (docs/performance.md, "The serial part"): the time
# before the first trial starts (program start, catalog and min-steps, models, git revision),
# the trials (each trial's page is written as it ends, on its worker thread), and the tables with
# report.html (rendered at once at --jobs 2 and more) and the exit. Timestamps come from strace
# (Debian's `strace`): the opening of trials.jsonl for appending, the first of tables.md and
# report.html to be opened (or their PATH.tmp, which util/text_file.h's replace_file writes and
# renames over them), and the exit.
#
# Usage: bench/run_phases.sh LIPBENCH JOBS [more run flags...]
#   e.g. bench/run_phases.sh build/release/app/lipbench 1 --experiment exp1,exp2
set -euo pipefail
# shellcheck source=bench/lib/observed_run.sh
source "$(dirname "$0")/lib/observed_run.sh" "$@"
run_under strace -f -ttt -e trace=openat,clone3,exit_group -e signal=none -o "$work/trace"
python3 - "$work/trace" "$run_dir" <<'PY'
import sys

lines = open(sys.argv[1]).read().splitlines()
run = sys.argv[2]
stamp = lambda line: float(line.split()[1])
def first(predicate):
    return min(stamp(l) for l in lines if predicate(l))
start, end = stamp(lines[0]), max(stamp(l) for l in lines)
trials = first(lambda l: f'{run}/trials.jsonl"' in l and "O_APPEND" in l)
tables = first(lambda l: any(f'{run}/{name}{tmp}"' in l for name in ("tables.md", "report.html")
                             for tmp in ("", ".tmp")))
phases = [("before the first trial", trials - start), ("trials and their pages", tables - trials),
          ("tables, report.html and exit", end - tables)]
total = end - start
print(f"total {total:.3f} s")
for name, seconds in phases:
    print(f"  {name:30s} {seconds:7.3f} s  {100 * seconds / total:5.1f} %")
PY
