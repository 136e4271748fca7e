#!/usr/bin/env bash
# Times the default reproduction (`lipbench reproduce`: 513 trials x 3 planners with the reference
# model) and breaks the cost of a trial down by planner. Usage:
#   bench/time_reproduce.sh [LIPBENCH] [JOBS] [--per-planner]
# Defaults: build/release/app/lipbench and 2 jobs. Prints the wall and CPU time of the whole run
# and, per planner, the planner's own compute time, LLM calls and modelled LLM time of a trial;
# with --per-planner it also runs each planner alone to measure its CPU time per trial. The goal
# (docs/running-experiments.md): at most 60 s wall with --jobs 2 on a 2-core machine.
set -euo pipefail
lipbench="${1:-build/release/app/lipbench}"
jobs="${2:-2}"
per_planner="${3:-}"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

# Runs a lipbench command; prints "wall user sys" in seconds.
timed() {
  /usr/bin/time -f "%e %U %S" -o "$out/time" "$lipbench" "$@" >/dev/null
  cat "$out/time"
}

read -r wall user sys < <(timed reproduce --jobs "$jobs" --out "$out/all")
echo "lipbench reproduce --jobs $jobs: wall ${wall} s, CPU ${user} s user + ${sys} s sys" \
     "(load average at the end: $(cut -d' ' -f1-3 /proc/loadavg))"

python3 - "$out/all" "$wall" "$user" "$sys" <<'PY'
import json, sys, collections
out, wall, user, sys_s = sys.argv[1], *map(float, sys.argv[2:])
per = collections.defaultdict(lambda: {"n": 0, "planner": 0.0, "calls": 0, "llm": 0.0})
for line in open(out + "/trials.jsonl"):
    r = json.loads(line)
    p = per[r["planner"]]
    p["n"] += 1
    p["planner"] += r["planner_time_s"]
    p["calls"] += r["llm_calls"]
    p["llm"] += r["llm_time_s"]
n = sum(p["n"] for p in per.values())
print(f"{n} trials: {1000 * (user + sys_s) / n:.1f} ms of CPU per trial on average")
print(f"{'planner':<10} {'trials':>6} {'own compute ms':>15} {'LLM calls':>10} {'modelled LLM s':>15}")
for name, p in sorted(per.items()):
    print(f"{name:<10} {p['n']:>6} {1000 * p['planner'] / p['n']:>15.2f} "
          f"{p['calls'] / p['n']:>10.1f} {p['llm'] / p['n']:>15.1f}")
PY

if [[ "$per_planner" == "--per-planner" ]]; then
  for planner in $(python3 -c "import json; print(' '.join(json.load(open('$out/all/manifest.json'))['run']['planners']))"); do
    read -r wall user sys < <(timed run --experiment all --planners "$planner" --jobs "$jobs" \
                                  --out "$out/$planner")
    python3 -c "print(f'{\"$planner\":<10} alone: wall $wall s, {1000 * ($user + $sys) / 513:.1f} ms of CPU per trial')"
  done
fi
