#!/usr/bin/env bash
# Times the default reproduction (`lipbench reproduce`: 513 trials x 3 planners with the reference
# model) and breaks the cost of a trial down by planner. Usage:
#   bench/time_reproduce.sh [LIPBENCH] [JOBS] [OUT]
# Defaults: build/release/app/lipbench, 2 jobs, a temporary directory. Prints the wall time of the
# whole run and, per planner, the mean planner compute time of a trial, its LLM calls and the
# per-trial share of the wall time; docs/running-experiments.md explains the figures.
set -euo pipefail
lipbench="${1:-build/release/app/lipbench}"
jobs="${2:-2}"
out="${3:-}"
if [[ -z "$out" ]]; then
  out=$(mktemp -d)
  trap 'rm -rf "$out"' EXIT
fi

start=$(date +%s.%N)
"$lipbench" reproduce --jobs "$jobs" --out "$out" >/dev/null
end=$(date +%s.%N)
wall=$(echo "$end - $start" | bc -l)

python3 - "$out" "$wall" "$jobs" <<'PY'
import json, sys, collections
out, wall, jobs = sys.argv[1], float(sys.argv[2]), int(sys.argv[3])
per = collections.defaultdict(lambda: {"n": 0, "planner": 0.0, "calls": 0, "llm": 0.0})
for line in open(out + "/trials.jsonl"):
    r = json.loads(line)
    p = per[r["planner"]]
    p["n"] += 1
    p["planner"] += r["planner_time_s"]
    p["calls"] += r["llm_calls"]
    p["llm"] += r["llm_time_s"]
manifest = json.load(open(out + "/manifest.json"))
session = manifest["sessions"][-1]
n = sum(p["n"] for p in per.values())
print(f"reproduce: {n} trials in {wall:.1f} s wall with {jobs} jobs "
      f"(runner {session['wall_s']:.1f} s; {1000 * wall * jobs / n:.1f} ms of CPU-slot time per trial)")
print(f"{'planner':<10} {'trials':>6} {'compute ms/trial':>17} {'LLM calls/trial':>16} "
      f"{'modelled LLM s/trial':>21}")
for name, p in sorted(per.items()):
    print(f"{name:<10} {p['n']:>6} {1000 * p['planner'] / p['n']:>17.2f} "
          f"{p['calls'] / p['n']:>16.1f} {p['llm'] / p['n']:>21.1f}")
PY
