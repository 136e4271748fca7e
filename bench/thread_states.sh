#!/bin/bash
# Where the threads of one `lipbench run` spend their time (docs/performance.md, "Where a worker
# of --jobs 2 waits"): for the main thread and the busiest others, the time running, blocked
# (state S: futexes, i.e. locks and memo entries another thread computes; state D: I/O and
# page faults) and runnable but not running (preempted, or woken and waiting for a CPU: the
# machine's other load). Blocked time is what keeps a worker idle on an idle machine; it is
# measured by the kernel's scheduler events (`perf sched record`, Debian's linux-perf), so it
# can be compared between binaries in the same minutes even on a loaded machine.
#
# Usage: bench/thread_states.sh LIPBENCH JOBS [more run flags...]
#   e.g. bench/thread_states.sh build/release/app/lipbench 2 --experiment exp1,exp2
set -euo pipefail
# shellcheck source=bench/lib/observed_run.sh
source "$(dirname "$0")/lib/observed_run.sh" "$@"
run_under perf sched record -o "$work/sched.data" --
cat >"$work/states.py" <<'PY'
import collections
import sys

comm = sys.argv[1][:15]  # the kernel keeps 15 characters of a command name
rows = collections.defaultdict(list)  # thread -> (time, wait, delay, run, state) per switch-out
for line in sys.stdin:
    f = line.split()
    if len(f) < 7 or not f[2].startswith(comm + "["):
        continue
    try:
        rows[f[2]].append((float(f[0]), float(f[3]), float(f[4]), float(f[5]), f[6]))
    except ValueError:
        continue
print(f"{'thread':28s} {'span':>8s} {'running':>8s} {'blocked S':>9s} {'blocked D':>9s} "
      f"{'runnable':>8s}  (ms)")
busiest = sorted(rows, key=lambda t: -sum(r[3] for r in rows[t]))[: int(sys.argv[2]) + 1]
for thread in sorted(busiest, key=lambda t: rows[t][0][0]):
    rs = rows[thread]
    running = sum(r[3] for r in rs)
    blocked = collections.Counter()
    runnable = 0.0
    # The off-CPU time before a switch-in is charged to the state of the switch-out before it:
    # R (preempted) is runnable all along; S or D is blocked until woken, then runnable.
    for before, r in zip(rs, rs[1:]):
        if before[4] in ("S", "D"):
            blocked[before[4]] += r[1] - r[2]
            runnable += r[2]
        else:
            runnable += r[1]
    span = rs[-1][0] - (rs[0][0] - rs[0][3] / 1000)
    print(f"{thread:28s} {span * 1000:8.1f} {running:8.1f} {blocked['S']:9.1f} "
          f"{blocked['D']:9.1f} {runnable:8.1f}")
PY
perf sched timehist -i "$work/sched.data" --state 2>/dev/null |
  python3 "$work/states.py" "$(basename "$bin")" "$jobs"
