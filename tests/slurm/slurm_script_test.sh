#!/usr/bin/env bash
# scripts/slurm/lipbench-slurm without a scheduler: the job scripts of --dry-run (array,
# requeue, SIGTERM before the time limit, per-shard directories and caches, the afterok merge),
# its refusals, and the generated shard script run by bash as Slurm would run array task 1: a
# SIGTERM to the shell mid-run makes lipbench finish its trial in flight and stop (status 130;
# with no Slurm job to requeue the task ends), and the next attempt resumes the shard. Then
# scripts/compare-runs.py on runs that are equal, differ only in timing, or differ in a result.
#
#   tests/slurm/slurm_script_test.sh LIPBENCH SOURCE_DIR
set -euo pipefail

[[ $# -eq 2 ]] || { echo "usage: $0 LIPBENCH SOURCE_DIR" >&2; exit 2; }
lipbench=$(realpath "$1")
source_dir=$(realpath "$2")
tool=$source_dir/scripts/slurm/lipbench-slurm
compare=$source_dir/scripts/compare-runs.py
# Experiment 1, Environment A, G1 under C1, three planners: 45 trials.
selection=(--experiment exp1 --env A --groups G1 --constraints C1)

work=$(mktemp -d "${TMPDIR:-/tmp}/lipbench-slurm-script-test.XXXXXX")
trap 'rm -rf "$work"' EXIT
# shellcheck source=tests/shell_checks.sh
source "$source_dir/tests/shell_checks.sh"
refused() { # refused MESSAGE ARGS...: lipbench-slurm exits non-zero naming MESSAGE
  local message=$1 err
  shift
  if err=$("$tool" "$@" 2>&1); then return 1; fi
  contains "$err" "$message"
}

# --- the generated scripts
out=$work/run
dry=$("$tool" --shards 3 --out "$out" --lipbench "$lipbench" --cpus 2 --time 01:30:00 \
  --grace 120 --partition gpu --gres gpu:1 --max-running 2 --cache-dir "$work/caches" --paper \
  --dry-run -- "${selection[@]}" --llm reference)
shard_script=$(awk '/^# .*\/job\/shard.sbatch$/ {on = 1; next} /^# .*\/job\/merge.sbatch$/ {on = 0} on' <<<"$dry")
merge_script=$(awk '/^# .*\/job\/merge.sbatch$/ {on = 1; next} /^# submission$/ {on = 0} on' <<<"$dry")
check "dry run writes nothing" test ! -e "$out"
for directive in "--array=1-3%2" "--cpus-per-task=2" "--time=01:30:00" "--signal=B:TERM@120" \
  "--requeue" "--open-mode=append" "--output=$out/logs/shard-%a.out" "--partition=gpu" \
  "--gres=gpu:1"; do
  check "shard script has #SBATCH $directive" contains "$shard_script" "#SBATCH $directive"
done
check "shard script passes the run options" contains "$shard_script" \
  "run_args=(--experiment exp1 --env A --groups G1 --constraints C1 --llm reference)"
check "shard script resumes an earlier attempt" contains "$shard_script" "resume=(--resume)"
check "shard script is valid bash" bash -n <(echo "$shard_script")
check "merge script is valid bash" bash -n <(echo "$merge_script")
check "merge job is killed when a shard fails" contains "$merge_script" "#SBATCH --kill-on-invalid-dep=yes"
check "merge job gets the partition" contains "$merge_script" "#SBATCH --partition=gpu"
check "merge job imports every shard cache" contains "$merge_script" \
  "shard_caches=($work/caches/shard-1.sqlite $work/caches/shard-2.sqlite $work/caches/shard-3.sqlite)"
check "merge job merges with --paper" contains "$merge_script" "merge_flags=(--paper)"
check "merge job runs after the shards" contains "$dry" \
  "sbatch --parsable --dependency=afterok:<shard array job id> $out/job/merge.sbatch"

# --- refusals
check "refuses --shard in the run options" refused "--shard is set by lipbench-slurm" \
  --shards 2 --out "$out" --lipbench "$lipbench" --dry-run -- "${selection[@]}" --shard 1/2
check "refuses more shards than trials" refused "the run has 45 trials, fewer than --shards 46" \
  --shards 46 --out "$out" --lipbench "$lipbench" --dry-run -- "${selection[@]}"
check "refuses a selection lipbench refuses" refused "--env Q matches no trial" \
  --shards 2 --out "$out" --lipbench "$lipbench" --dry-run -- --experiment exp1 --env Q
check "refuses --shards 0" refused "--shards 0 is not a positive whole number" \
  --shards 0 --out "$out" --lipbench "$lipbench" --dry-run -- "${selection[@]}"
check "needs --out" refused "--out DIR is required" --shards 2 --lipbench "$lipbench" --dry-run

# --- the shard script as Slurm would run task 1 of 2, interrupted by SIGTERM mid-run
"$tool" --shards 2 --out "$out" --lipbench "$lipbench" --jobs 1 --dry-run -- "${selection[@]}" |
  awk '/^# .*\/job\/shard.sbatch$/ {on = 1; next} /^# .*\/job\/merge.sbatch$/ {on = 0} on' \
    >"$work/shard.sbatch"
dir=$out/shards/shard-1
SLURM_ARRAY_TASK_ID=1 SLURM_ARRAY_JOB_ID=999999 bash "$work/shard.sbatch" >"$work/attempt-1.log" 2>&1 &
shell=$!
for _ in $(seq 600); do
  [[ -s $dir/trials.jsonl ]] && break
  sleep 0.02
done
# Freeze the shell and lipbench, so that the signal lands while trials remain.
child=$(ps -o pid= --ppid "$shell" | head -n 1 | tr -d ' ')
kill -STOP "$shell" ${child:+"$child"} 2>/dev/null || true
written=$(wc -l <"$dir/trials.jsonl")
kill -TERM "$shell"
kill -CONT ${child:+"$child"} "$shell" 2>/dev/null || true
status=0
wait "$shell" || status=$?
if ((written < 23)); then
  check "an interrupted shard ends with status 130" test "$status" = 130
  check "an interrupted shard's manifest says so" grep -q '"status": "interrupted"' "$dir/manifest.json"
  check "the shell passed SIGTERM on" grep -q "SIGTERM: shard 1 finishes its trials in flight" \
    "$work/attempt-1.log"
else
  echo "note: shard 1 had finished before the signal ($written trials); resume checked only"
fi
SLURM_ARRAY_TASK_ID=1 SLURM_ARRAY_JOB_ID=999999 SLURM_RESTART_COUNT=1 \
  bash "$work/shard.sbatch" >"$work/attempt-2.log" 2>&1
check "the next attempt resumes and completes the shard" \
  grep -q '"status": "complete"' "$dir/manifest.json"
check "the next attempt ran with --resume" grep -q "from before)" "$work/attempt-2.log"
check "every trial of the shard ran once" python3 -c '
import json, sys
keys = [(r["trial"], r["planner"]) for r in map(json.loads, open(sys.argv[1]))]
sys.exit(not (len(keys) == len(set(keys)) == 23))' "$dir/trials.jsonl"

# --- compare-runs.py
"$lipbench" run "${selection[@]}" --jobs 1 --shard 2/2 --out "$out/shards/shard-2" >/dev/null
"$lipbench" merge "$out/shards/shard-1" "$out/shards/shard-2" --out "$work/merged" >/dev/null
"$lipbench" run "${selection[@]}" --jobs 1 --out "$work/single" >/dev/null
check "merged shards equal the unsharded run" python3 "$compare" -q "$work/single" "$work/merged"
check "the measured times do differ" bash -c \
  "! python3 '$compare' -q --no-default-ignores '$work/single' '$work/merged' 2>/dev/null"
cp -r "$work/single" "$work/changed"
python3 - "$work/changed/trials.jsonl" <<'EOF'
import json, sys
lines = open(sys.argv[1]).read().splitlines()
first = json.loads(lines[0])
first["steps"] += 1
lines[0] = json.dumps(first)
open(sys.argv[1], "w").write("\n".join(lines) + "\n")
EOF
differs=0
report=$(python3 "$compare" "$work/single" "$work/changed" 2>&1) || differs=$?
check "a changed record is a difference (status 1)" test "$differs" = 1
check "the difference names the record and field" contains "$report" ".steps:"
missing=0
python3 "$compare" "$work/single" "$work/nothing" 2>/dev/null || missing=$?
check "a missing run directory is an error (status 2)" test "$missing" = 2

checks_done
