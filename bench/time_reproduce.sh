#!/usr/bin/env bash
# Times the default reproduction (`lipbench reproduce`: 513 trials x 3 planners with the reference
# model) and the CPU time of a trial per planner. Usage:
#   bench/time_reproduce.sh [LIPBENCH] [JOBS] [--quick | --goals]
# Defaults: build/release/app/lipbench and 2 jobs. Prints the wall time, CPU time (user + sys) and
# peak memory of the whole run, then runs each planner alone on all 513 trials and prints its CPU
# time per trial (the whole process's CPU time over the trials, so the fixed cost of loading the
# scenarios and writing the report is included), the planner's own compute time, its LLM calls
# and its modelled LLM time per trial. --quick skips the per-planner runs. --goals prints instead
# what the goals ask: `run --experiment exp1,exp2` noiseless and paired at --jobs 1 and JOBS
# (wall, CPU, the speed-up; medians of 3) and the reproduction's wall, CPU and peak. Goals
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

if [[ "$quick" == "--goals" ]]; then
  # What the goals ask, on an idle machine: `run --experiment exp1,exp2` (1539 trials) noiseless
  # and on the paper's pairing, at --jobs 1 and --jobs $jobs, the median of 3 of each; then one
  # reproduction at --jobs $jobs with its peak memory.
  pairing="--llm-for lip-llm=reference:profile=text-davinci-003 --llm-for roco=reference:profile=gpt-4-0613 --llm-for smart-llm=reference:profile=gpt-4-0613"
  for model in noiseless paired; do
    flags=""
    [[ "$model" == "paired" ]] && flags="$pairing"
    for j in 1 "$jobs"; do
      for k in 1 2 3; do
        # shellcheck disable=SC2086
        timed run --experiment exp1,exp2 $flags --jobs "$j" --out "$out/$model-$j-$k"
        rm -rf "$out/$model-$j-$k"
      done > "$out/$model-$j.times"
    done
    python3 - "$out/$model-1.times" "$out/$model-$jobs.times" "$model" "$jobs" <<'PY'
import statistics, sys
def load(path):
    rows = [list(map(float, line.split())) for line in open(path)]
    return (statistics.median(r[0] for r in rows), statistics.median(r[1] + r[2] for r in rows),
            max(r[3] for r in rows))
one, many, model, jobs = load(sys.argv[1]), load(sys.argv[2]), sys.argv[3], sys.argv[4]
print(f"run exp1,exp2 {model:9s} --jobs 1: wall {one[0]:.2f} s, CPU {one[1]:.2f} s | --jobs {jobs}: "
      f"wall {many[0]:.2f} s, CPU {many[1]:.2f} s, peak {many[2] / 1024:.0f} MiB | "
      f"speed-up {one[0] / many[0]:.2f}x (medians of 3)")
PY
  done
  read -r wall user sys peak < <(timed reproduce --jobs "$jobs" --out "$out/all")
  python3 -c "print(f'lipbench reproduce --jobs $jobs: wall {$wall:.2f} s, CPU {$user + $sys:.2f} s, peak {$peak / 1024:.0f} MiB')"
  echo "(load average at the end: $(cut -d' ' -f1-3 /proc/loadavg); goals: noiseless CPU <= 3 s, speed-up >= 1.8x, reproduce peak <= 200 MiB)"
  exit 0
fi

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
