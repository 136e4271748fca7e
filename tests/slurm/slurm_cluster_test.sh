#!/usr/bin/env bash
# A real Slurm on this machine runs a sharded lipbench run through scripts/slurm/lipbench-slurm:
# munged, slurmctld and slurmd are started from a generated minimal configuration (one node of
# 2 CPUs on 127.0.0.1, process tracking without cgroups, state and logs in a temporary
# directory), 4 shards and their merge job are submitted, one shard is interrupted mid-run with
# `scancel --signal=TERM --batch` and requeues itself, and the merged run must equal an unsharded
# run apart from timing and revision fields (scripts/compare-runs.py), with every trial run
# exactly once. The daemons are stopped by their PIDs at exit.
#
#   tests/slurm/slurm_cluster_test.sh LIPBENCH SOURCE_DIR
#
# Exit status 77 (ctest: skipped) with the reason when Slurm or munge is not installed or the
# daemons cannot run here; 1 on a failed check, with the logs.
set -euo pipefail

[[ $# -eq 2 ]] || { echo "usage: $0 LIPBENCH SOURCE_DIR" >&2; exit 2; }
lipbench=$(realpath "$1")
source_dir=$(realpath "$2")
tool=$source_dir/scripts/slurm/lipbench-slurm
compare=$source_dir/scripts/compare-runs.py

# Experiment 1, Environment A, groups G1 and G2, three planners: 270 trials, about 68 per shard,
# which keeps a shard running long enough (a second or more with one job) to be interrupted.
# --cache-mode rw: the reference model is not cached by default, and the merged cache is checked.
# shellcheck disable=SC2054 # commas separate the values of one option
selection=(--experiment exp1 --env A --groups G1,G2 --planners lip-llm,roco,smart-llm --cache-mode rw)
shards=4
deadline_s=200 # the shards and the merge job must be done this long after submission

skip() {
  echo "SKIPPED: $*"
  exit 77
}

for command in munged munge unmunge slurmctld slurmd sbatch scontrol scancel squeue sinfo python3; do
  command -v "$command" >/dev/null ||
    skip "$command is not installed (Debian packages slurm-wlm and munge, see scripts/install-deps.sh)"
done
[[ $(id -u) == 0 ]] ||
  skip "this test runs slurmd with SlurmdUser=root, which needs root; it runs as $(id -un)"

work=$(mktemp -d "${TMPDIR:-/tmp}/lipbench-slurm-test.XXXXXX")
chmod 755 "$work"
mkdir -p "$work/munge" "$work/log" "$work/state" "$work/spool"
chmod 700 "$work/munge"
daemons=() # PIDs of the daemons this test started, in start order
jobs_submitted=()

show_logs() {
  for f in "$work"/log/*.log "$work"/run/logs/*.out; do
    [[ -f $f ]] || continue
    echo "----- $f (last 40 lines)" >&2
    tail -n 40 "$f" >&2
  done
}

fail() {
  echo "FAILED: $*" >&2
  show_logs
  exit 1
}

cleanup() {
  local status=$?
  set +e
  if ((${#jobs_submitted[@]})); then
    scancel "${jobs_submitted[@]}" 2>/dev/null
    for _ in $(seq 50); do
      [[ -z $(squeue -h -j "$(IFS=,; echo "${jobs_submitted[*]}")" 2>/dev/null) ]] && break
      sleep 0.2
    done
  fi
  for ((i = ${#daemons[@]} - 1; i >= 0; i--)); do
    kill -TERM "${daemons[i]}" 2>/dev/null
  done
  for pid in "${daemons[@]}"; do
    for _ in $(seq 50); do
      kill -0 "$pid" 2>/dev/null || break
      sleep 0.1
    done
    kill -0 "$pid" 2>/dev/null && kill -KILL "$pid" 2>/dev/null
    wait "$pid" 2>/dev/null
  done
  if [[ $status == 0 || $status == 77 ]]; then
    rm -rf "$work"
  else
    echo "kept $work for inspection" >&2
  fi
  exit "$status"
}
trap cleanup EXIT

# Two free TCP ports for slurmctld and slurmd.
read -r ctld_port slurmd_port < <(python3 - <<'EOF'
import random, socket
def free(port):
    s = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    try:
        s.bind(("", port))
        return True
    except OSError:
        return False
    finally:
        s.close()
for _ in range(200):
    p = random.randrange(36000, 39000, 2)
    if free(p) and free(p + 1):
        print(p, p + 1)
        break
EOF
)
[[ -n ${slurmd_port:-} ]] || fail "no two free TCP ports in 36000-39000"

# munge: a fresh key, socket, PID, log and seed file in the temporary directory.
head -c 1024 /dev/urandom >"$work/munge/munge.key"
chmod 400 "$work/munge/munge.key"
socket=$work/munge/munge.socket
munged --foreground --force --key-file="$work/munge/munge.key" --socket="$socket" \
  --pid-file="$work/munge/munged.pid" --log-file="$work/log/munged.log" \
  --seed-file="$work/munge/munged.seed" 2>>"$work/log/munged.log" &
daemons+=($!)
for _ in $(seq 50); do
  munge -n -S "$socket" 2>/dev/null | unmunge -S "$socket" >/dev/null 2>&1 && break
  kill -0 "${daemons[-1]}" 2>/dev/null ||
    skip "munged cannot run here: $(tail -n 3 "$work/log/munged.log" | tr '\n' ' ')"
  sleep 0.2
done
munge -n -S "$socket" | unmunge -S "$socket" >/dev/null || skip "munged does not answer on $socket"

node=$(hostname -s)
export SLURM_CONF=$work/slurm.conf
cat >"$SLURM_CONF" <<EOF
ClusterName=lipbenchtest
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
# cred_expire is also how long a requeued job waits before it starts again (default 120 s).
AuthInfo=socket=$socket,cred_expire=5
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
SchedulerParameters=sched_interval=2,bf_interval=1
MpiDefault=none
ReturnToService=2
MailProg=/bin/true
NodeName=$node NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=test Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF

slurmctld -D -i -f "$SLURM_CONF" >>"$work/log/slurmctld.stderr.log" 2>&1 &
daemons+=($!)
slurmd -D -f "$SLURM_CONF" >>"$work/log/slurmd.stderr.log" 2>&1 &
daemons+=($!)
node_state=""
for _ in $(seq 150); do
  for i in 1 2; do
    kill -0 "${daemons[i]}" 2>/dev/null || {
      name=$([[ $i == 1 ]] && echo slurmctld || echo slurmd)
      skip "$name cannot run here; it exited: $(cat "$work/log/$name.stderr.log" \
        "$work/log/$name.log" 2>/dev/null | tail -n 4 | tr '\n' ' ')"
    }
  done
  node_state=$(sinfo -h -n "$node" -o %T 2>/dev/null || true)
  [[ $node_state == idle ]] && break
  sleep 0.2
done
[[ $node_state == idle ]] ||
  skip "slurmd did not register an idle node within 30 s (state '${node_state}'): $(tail -n 4 \
    "$work/log/slurmd.log" 2>/dev/null | tr '\n' ' ')"
echo "Slurm up: node $node, slurmctld port $ctld_port, slurmd port $slurmd_port"

# The reference: the same selection unsharded, outside Slurm.
"$lipbench" run "${selection[@]}" --jobs 1 --out "$work/single" >"$work/log/single.log" 2>&1 ||
  fail "the unsharded run failed: $(tail -n 5 "$work/log/single.log")"

started=$SECONDS
"$tool" --shards "$shards" --out "$work/run" --lipbench "$lipbench" --cpus 1 --jobs 1 \
  --time 00:10:00 --grace 30 --job-name lipbench-test -- "${selection[@]}" ||
  fail "lipbench-slurm did not submit"
array=$(sed -n 's/^shards=//p' "$work/run/job/job-ids")
merge=$(sed -n 's/^merge=//p' "$work/run/job/job-ids")
[[ -n $array && -n $merge ]] || fail "no job ids in $work/run/job/job-ids"
jobs_submitted=("$array" "$merge")

job_field() { # job_field JOB FIELD: one field of `scontrol show job`
  scontrol -o show job "$1" 2>/dev/null | tr ' ' '\n' | sed -n "s/^$2=//p" | head -n 1
}
lines() { # complete lines in a file, 0 when it does not exist
  if [[ -f $1 ]]; then wc -l <"$1"; else echo 0; fi
}
manifest_field() { # manifest_field DIR EXPR: a Python expression of the manifest m
  python3 -c "import json,sys; m=json.load(open(sys.argv[1]+'/manifest.json')); print($2)" "$1"
}

# Interrupt one shard mid-run: once it has written a trial, freeze its processes (SIGSTOP to the
# whole batch step), check that trials remain, send SIGTERM to the batch shell as Slurm does
# before a time limit, and let it go on (SIGCONT). A shard that finished before it was frozen is
# let go and the next one is tried.
victim=""
tried=()
while [[ -z $victim ]]; do
  ((SECONDS - started < deadline_s)) || fail "no shard could be interrupted within $deadline_s s"
  for ((k = 1; k <= shards; k++)); do
    dir=$work/run/shards/shard-$k
    [[ -z ${tried[k]:-} && -s $dir/trials.jsonl ]] || continue
    tried[k]=1
    scancel --signal=STOP --full "${array}_$k" 2>/dev/null || continue
    # listpids takes the task's own job id, not ARRAY_TASK.
    pids=$(scontrol listpids "$(job_field "${array}_$k" JobId)" 2>/dev/null |
      awk 'NR > 1 && $1 ~ /^[0-9]+$/ {print $1}' || true)
    for _ in $(seq 50); do
      stopped=1
      for pid in $pids; do
        state=$(awk '/^State:/ {print $2}' "/proc/$pid/status" 2>/dev/null || true)
        [[ -z $state || $state == T ]] || stopped=0
      done
      ((stopped)) && break
      sleep 0.05
    done
    done_now=$(lines "$dir/trials.jsonl")
    in_shard=$(manifest_field "$dir" "m['trials_in_shard']")
    if [[ -n $pids && $(manifest_field "$dir" "m['status']") == running ]] &&
      ((done_now >= 1 && done_now < in_shard)); then
      scancel --signal=TERM --batch "${array}_$k"
      sleep 1 # the signal reaches the stopped shell and waits there until it continues
      victim=$k
      echo "interrupted shard $k after $done_now of $in_shard trials"
    else
      echo "shard $k had finished ($done_now of $in_shard trials) when it stopped; trying another"
    fi
    scancel --signal=CONT --full "${array}_$k"
    [[ -n $victim ]] && break
  done
  ((${#tried[@]} < shards)) || [[ -n $victim ]] ||
    fail "every shard finished before one could be interrupted"
  [[ -n $victim ]] || sleep 0.02
done

# The merge job runs after every shard succeeded, the interrupted one included.
while :; do
  merge_state=$(job_field "$merge" JobState)
  case $merge_state in
    COMPLETED) break ;;
    FAILED | CANCELLED | TIMEOUT | NODE_FAIL | OUT_OF_MEMORY) fail "the merge job ended $merge_state" ;;
  esac
  ((SECONDS - started < deadline_s)) ||
    fail "the shards and the merge job did not finish within $deadline_s s (merge job $merge_state)"
  sleep 0.5
done
echo "shards and merge done $((SECONDS - started)) s after submission"

# The interrupted shard: requeued once, two sessions (interrupted, then complete), no trial run
# twice, and its log says so.
victim_dir=$work/run/shards/shard-$victim
restarts=$(job_field "${array}_$victim" Restarts)
[[ $restarts == 1 ]] || fail "shard $victim was restarted $restarts times, not once"
sessions=$(manifest_field "$victim_dir" "' '.join(s['status'] for s in m['sessions'])")
[[ $sessions == "interrupted complete" ]] ||
  fail "shard $victim's sessions are '$sessions', not 'interrupted complete'"
first=$(manifest_field "$victim_dir" "m['sessions'][0]['trials_run']")
total=$(manifest_field "$victim_dir" "sum(s['trials_run'] for s in m['sessions'])")
in_shard=$(manifest_field "$victim_dir" "m['trials_in_shard']")
((first >= 1 && first < in_shard)) || fail "the first session of shard $victim ran $first trials"
((total == in_shard)) || fail "shard $victim ran $total trials for $in_shard"
grep -q "requeued ${array}_$victim" "$work/run/logs/shard-$victim.out" ||
  fail "shard $victim's log does not say it requeued itself"
for ((k = 1; k <= shards; k++)); do
  [[ $(manifest_field "$work/run/shards/shard-$k" "m['status']") == complete ]] ||
    fail "shard $k is not complete"
  [[ $(job_field "${array}_$k" ExitCode) == 0:0 ]] || fail "shard $k's job did not exit 0"
done

# The merged run equals the unsharded one; its cache holds every request once.
python3 "$compare" "$work/single" "$work/run/merged" || fail "merged run differs from the unsharded run"
entries() {
  "$lipbench" cache stats --cache "$1" --json | python3 -c "import json,sys; print(json.load(sys.stdin)['entries'])"
}
single_entries=$(entries "$work/single/llm-cache.sqlite")
merged_entries=$(entries "$work/run/merged/llm-cache.sqlite")
((merged_entries == single_entries)) ||
  fail "the merged cache holds $merged_entries entries, the unsharded run's $single_entries"
echo "PASSED: $shards shards, shard $victim interrupted after $first of $in_shard trials and resumed;" \
  "merged run equals the unsharded run; merged cache $merged_entries entries"
