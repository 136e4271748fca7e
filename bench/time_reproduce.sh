#!/usr/bin/env bash
# Times the default reproduction (`lipbench reproduce`: 513 trials x 3 planners with the reference
# model) and the CPU time of a trial per planner. Usage:
#   bench/time_reproduce.sh [LIPBENCH] [JOBS] [--quick]
# Defaults: build/release/app/lipbench and 2 jobs. Prints the wall time, CPU time (user + sys) and
# peak memory of the whole run, then runs each planner alone on all 513 trials and prints its CPU
# time per trial (the whole process's CPU time over the trials, so the fixed cost of loading the
# scenarios and writing the report is included), the planner's own compute time, its LLM calls
# and its modelled LLM time per trial. --quick skips the per-planner runs. Goals
# (docs/performance.md): at most 3 s of CPU for the 1539 trials, --jobs 2 at least 1.8x faster in
# wall time than --jobs 1.
set -euo pipefail
lipbench="${1:-build/release/app/lipbench}"
jobs="${2:-2}"
quick="${3:-}"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

# Runs a lipbench command; prints "wall user sys peak_kib".
timed() {
  /usr/bin/time -f "%e %U %S %M" -o "$out/time" "$lipbench" "$@" >/dev/null
  cat "$out/time"
}

read -r wall user sys peak < <(timed reproduce --jobs "$jobs" --out "$out/all")
trials=$(wc -l < "$out/all/trials.jsonl")
python3 -c "
wall, user, sys_s, peak, n = $wall, $user, $sys, $peak, $trials
print(f'lipbench reproduce --jobs $jobs: {n} trials, wall {wall:.2f} s, CPU {user + sys_s:.2f} s '
      f'({user:.2f} user + {sys_s:.2f} sys), {1000 * (user + sys_s) / n:.2f} ms of CPU per trial, '
      f'peak {peak / 1024:.0f} MiB')"
echo "(load average at the end: $(cut -d' ' -f1-3 /proc/loadavg))"

[[ "$quick" == "--quick" ]] && exit 0

planners=$(python3 -c "import json; print(' '.join(json.load(open('$out/all/manifest.json'))['run']['planners']))")
printf '%-10s %6s %13s %15s %10s %15s\n' planner trials "CPU ms/trial" "own compute ms" "LLM calls" "modelled LLM s"
for planner in $planners; do
  read -r wall user sys peak < <(timed run --experiment all --planners "$planner" --jobs "$jobs" \
                                     --out "$out/$planner")
  python3 - "$out/$planner" "$planner" "$user" "$sys" <<'PY'
import json, sys
run, planner, user, sys_s = sys.argv[1], sys.argv[2], float(sys.argv[3]), float(sys.argv[4])
records = [json.loads(line) for line in open(run + "/trials.jsonl")]
n = len(records)
own = sum(r["planner_time_s"] for r in records) / n
calls = sum(r["llm_calls"] for r in records) / n
llm = sum(r["llm_time_s"] for r in records) / n
print(f"{planner:<10} {n:>6} {1000 * (user + sys_s) / n:>13.2f} {1000 * own:>15.2f} "
      f"{calls:>10.1f} {llm:>15.1f}")
PY
done
