#!/usr/bin/env bash
# The event queue against std::priority_queue in the hold benchmark, in one run: CPU time per
# operation of each at 10, 1 000, 100 000 and 1 000 000 pending events and their ratio (below 1:
# the event queue is faster). Usage: bench/hold_ratio.sh [LIPBENCH_BENCH] [REPETITIONS]
# Defaults: build/release/bench/lipbench_bench, 3 repetitions (the medians are compared).
set -euo pipefail
bench="${1:-build/release/bench/lipbench_bench}"
repetitions="${2:-3}"
out=$(mktemp)
trap 'rm -f "$out"' EXIT
"$bench" --benchmark_filter='Hold' --benchmark_repetitions="$repetitions" \
         --benchmark_report_aggregates_only=true --benchmark_format=json > "$out"
python3 - "$out" <<'PY'
import json, sys
runs = json.load(open(sys.argv[1]))["benchmarks"]
median = {}
for r in runs:
    if r.get("aggregate_name", "median") != "median":
        continue
    name, pending = r["run_name"].split("/")
    median[(name, int(pending))] = r["cpu_time"]  # ns per iteration (one pop and one push)
print(f"{'pending':>9} {'EventQueue ns':>14} {'priority_queue ns':>18} {'ratio':>6}")
for pending in sorted({p for _, p in median}):
    ours = median.get(("BM_EventQueueHold", pending))
    base = median.get(("BM_StdPriorityQueueHoldBaseline", pending))
    if ours is None or base is None:
        continue
    print(f"{pending:>9} {ours:>14.1f} {base:>18.1f} {ours / base:>6.2f}")
PY
