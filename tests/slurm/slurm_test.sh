#!/usr/bin/env bash
# `socnav slurm` on a real Slurm: starts a single-node cluster from Debian's slurm-wlm and munge
# entirely under a mktemp folder (generated munge key, munged on its own socket, slurmctld and
# slurmd on free non-default ports), submits a small suite as a 3-task array plus the merge job,
# and checks the merged results equal the unsharded sweep byte for byte (results.csv and every
# deterministic column of results.sqlite). Then a deleted shard and a half-deleted one are
# resubmitted alone (through a user-edited sweep.sbatch, which the rerun keeps), and the merge
# again equals the unsharded sweep; another --tasks for the folder is refused. Every daemon is
# stopped at the end, on failure too. Needs root and `scripts/install-deps`; fails (never skips)
# without them.
# Usage: slurm_test.sh PATH/TO/socnav
set -euo pipefail

socnav=$(realpath "${1:?usage: slurm_test.sh PATH/TO/socnav}")
fail() { echo "test_slurm: FAIL: $*" >&2; exit 1; }
[ -x "$socnav" ] || fail "$socnav is not built"
[ "$(id -u)" -eq 0 ] || fail "needs root (slurmd and munged run as root here)"
for p in munged mungekey slurmctld slurmd sbatch squeue sinfo scancel sqlite3; do
  command -v "$p" >/dev/null || fail "$p not found: run scripts/install-deps (slurm-wlm, munge)"
done

tmp=$(mktemp -d /tmp/socnav_slurm_test.XXXXXX)
chmod 755 "$tmp"  # munged wants every directory above its socket traversable by all
pids=()
cleanup() {
  local rc=$?
  if [ -n "${SLURM_CONF:-}" ] && [ ${#pids[@]} -gt 1 ]; then
    scancel --me >/dev/null 2>&1 || true  # no job outlives its slurmd
    for _ in $(seq 25); do [ -z "$(squeue -h --me 2>/dev/null)" ] && break; sleep 0.2; done
  fi
  if [ $rc -ne 0 ]; then
    echo "--- logs under $tmp/log and $tmp/run/slurm/logs:" >&2
    tail -n 15 "$tmp"/log/*.log "$tmp"/run/slurm/logs/* 2>/dev/null >&2 || true
  fi
  local i
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do kill "${pids[i]}" 2>/dev/null || true; done
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do wait "${pids[i]}" 2>/dev/null || true; done
  # A finished job's slurmstepd outlives slurmd by a moment: let it go before removing its files.
  for _ in $(seq 25); do
    grep -qx slurmstepd /proc/[0-9]*/comm 2>/dev/null || break
    sleep 0.2
  done
  rm -rf "$tmp"
  exit $rc
}
trap cleanup EXIT
trap 'exit 1' INT TERM
start_ns=$(date +%s%N)
elapsed() { echo "$(( ($(date +%s%N) - start_ns) / 1000000 )) ms"; }

# Polls `cmd` every 0.2 s until it succeeds; fails after `seconds`.
wait_for() {
  local seconds=$1 what=$2; shift 2
  local deadline=$(( $(date +%s) + seconds ))
  until "$@"; do
    [ "$(date +%s)" -lt "$deadline" ] || fail "timed out after ${seconds}s waiting for $what"
    sleep 0.2
  done
}

# ---- munge
mkdir -p "$tmp/munge" "$tmp/log" "$tmp/slurm/state" "$tmp/slurm/spool"
chmod 755 "$tmp/munge"
mungekey -c -k "$tmp/munge/munge.key"
chmod 400 "$tmp/munge/munge.key"
sock="$tmp/munge/munge.socket"
munged -F --socket="$sock" --key-file="$tmp/munge/munge.key" --pid-file="$tmp/munge/munged.pid" \
  --log-file="$tmp/log/munged.log" --seed-file="$tmp/munge/munged.seed" \
  >"$tmp/log/munged.out.log" 2>&1 &
pids+=($!)
wait_for 10 "munged's socket" test -S "$sock"

# ---- slurm: two free ports, a config for this host only
port_free() { ! (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }
for _ in $(seq 50); do
  cport=$(( 20000 + (RANDOM * 32768 + RANDOM) % 40000 ))
  port_free "$cport" && port_free $((cport + 1)) && break
done
host=$(uname -n | cut -d. -f1)
export SLURM_CONF="$tmp/slurm/slurm.conf"
cat >"$SLURM_CONF" <<EOF
ClusterName=socnavtest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$cport
SlurmdPort=$((cport + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$sock
StateSaveLocation=$tmp/slurm/state
SlurmdSpoolDir=$tmp/slurm/spool
SlurmctldPidFile=$tmp/slurm/slurmctld.pid
SlurmdPidFile=$tmp/slurm/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
MailProg=/bin/true
ReturnToService=2
SchedulerParameters=sched_interval=1
SlurmdParameters=config_overrides
NodeName=$host NodeAddr=127.0.0.1 CPUs=4 RealMemory=1000 State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
slurmctld -D -c -f "$SLURM_CONF" >"$tmp/log/slurmctld.out.log" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" >"$tmp/log/slurmd.out.log" 2>&1 &
pids+=($!)
node_idle() { [ "$(sinfo -h -o %T 2>/dev/null)" = idle ]; }
wait_for 30 "the node to come up idle" node_idle
echo "test_slurm: cluster up (ports $cport, $((cport + 1))) after $(elapsed)"

# ---- a small suite: 2 tiny scenarios x 2 seeds x 2 baseline policies = 8 episodes
mkdir -p "$tmp/suite"
corridor() {
  cat <<EOF
format: socnav/scenario@1
name: $1
description: A person walks past the robot in a 7 m corridor (slurm test).
map:
  walls:
    - [[0, -$2], [7, -$2]]
    - [[0, $2], [7, $2]]
robot:
  start: [1.0, 0.0, 0.0]
  goal: [6.0, 0.0]
  goal_radius: 0.3
  radius: 0.3
  max_speed: 1.0
crowd:
  model: simple
  people:
    - start: [6.5, 0.9]
      behaviour:
        type: waypoints
        waypoints: [[0.5, 0.9]]
time_limit: 8
physics_dt: 0.05
decision_period: 0.5
policy:
  name: goal-straight
EOF
}
corridor corridor_wide 1.5 >"$tmp/suite/corridor_wide.yaml"
corridor corridor_narrow 1.2 >"$tmp/suite/corridor_narrow.yaml"
cat >"$tmp/suite/suite.yaml" <<EOF
format: socnav/suite@1
name: slurm_test
scenarios: [corridor_wide.yaml, corridor_narrow.yaml]
seeds: 2
policies: [goal-straight, stop]
EOF
suite="$tmp/suite/suite.yaml"
# The straight planner: OMPL's wall-clock budget could turn a plan into a safe stop under load.
opts=(--planner straight)

# The unsharded reference, while the cluster works.
"$socnav" sweep "$suite" --out "$tmp/whole" "${opts[@]}" >"$tmp/log/whole.log" 2>&1 &
whole_pid=$!

# Bad input: one error line, exit 2.
set +e
"$socnav" slurm "$suite" --out "$tmp/run" --tasks 3 --time soon >"$tmp/bad.out" 2>&1
rc=$?
set -e
[ $rc -eq 2 ] && grep -q "^socnav: error: --time" "$tmp/bad.out" ||
  fail "bad --time gave rc $rc: $(cat "$tmp/bad.out")"

# ---- submit: 3-task array + merge
(cd "$tmp/suite" && "$socnav" slurm suite.yaml --out ../run --tasks 3 --cpus 1 --time 5 \
  "${opts[@]}" --submit) | tee "$tmp/submit1.out"
grep -q "submitted array job [0-9]* (shards 0,1,2)" "$tmp/submit1.out" || fail "no array job"
grep -q "submitted merge job [0-9]* (afterok:" "$tmp/submit1.out" || fail "no merge job"
for f in sweep.sbatch merge.sbatch; do
  [ -x "$tmp/run/slurm/$f" ] || fail "$f not written"
  grep -q "$tmp/run" "$tmp/run/slurm/$f" || fail "$f does not use the absolute output path"
done
grep -q "\"$tmp/suite/suite.yaml\"\|$tmp/suite/suite.yaml" "$tmp/run/slurm/sweep.sbatch" ||
  fail "sweep.sbatch does not use the absolute suite path"

queue_empty() { [ -z "$(squeue -h --me 2>/dev/null)" ]; }
wait_for 90 "the array and merge jobs" queue_empty
echo "test_slurm: first submission done after $(elapsed)"
wait "$whole_pid" || fail "the unsharded sweep failed: $(cat "$tmp/log/whole.log")"
ls "$tmp"/run/slurm/logs/sweep-*_2.out >/dev/null 2>&1 || fail "array task 2 left no log"

# Everything deterministic in a results database (no wall-clock columns), one line per row.
dump() {
  sqlite3 -readonly "$1/results.sqlite" \
    "SELECT idx, key, config_hash, status, outcome, error, steps, printf('%.17g', sim_time)
       FROM episodes ORDER BY idx, key;
     SELECT key, ord, name, printf('%.17g', value) FROM metrics ORDER BY key, name;
     SELECT key, data FROM trajectories ORDER BY key;
     SELECT scenario, variation, data FROM maps ORDER BY scenario, variation;"
}
same_as_whole() {
  [ -f "$tmp/run/results.sqlite" ] || fail "$1: no merged results.sqlite"
  [ -f "$tmp/run/report.html" ] || fail "$1: no report.html"
  cmp "$tmp/whole/results.csv" "$tmp/run/results.csv" || fail "$1: results.csv differ"
  dump "$tmp/whole" >"$tmp/whole.dump"
  dump "$tmp/run" >"$tmp/run.dump"
  [ "$(grep -c '|ok|' "$tmp/whole.dump")" -eq 8 ] || fail "$1: the reference has not 8 ok episodes"
  cmp "$tmp/whole.dump" "$tmp/run.dump" || fail "$1: results.sqlite contents differ"
  echo "test_slurm: $1: merged results equal the unsharded sweep"
}
same_as_whole "3-task array"

"$socnav" slurm status "$tmp/run" | tee "$tmp/status.out"
grep -q "^3/3 shards complete; merged: 8/8 episodes" "$tmp/status.out" || fail "status is wrong"
grep -q "none queued or running" "$tmp/status.out" || fail "status shows no squeue state"

# Nothing missing: a rerun submits nothing.
"$socnav" slurm "$suite" --out "$tmp/run" --tasks 3 --cpus 1 --time 5 "${opts[@]}" --submit \
  | tee "$tmp/submit2.out"
grep -q "nothing to submit" "$tmp/submit2.out" || fail "a complete sweep was resubmitted"

# Shard 1 lost, shard 2 half done: only those two are resubmitted, and resume completes them.
rm -rf "$tmp/run/shards/1"
sqlite3 "$tmp/run/shards/2/results.sqlite" \
  "DELETE FROM episodes WHERE key = (SELECT key FROM episodes ORDER BY idx LIMIT 1);"
"$socnav" slurm status "$tmp/run" | tee "$tmp/status2.out"
grep -q "^  1  0/3 episodes  not started" "$tmp/status2.out" || fail "status misses shard 1's loss"
grep -q "^  2  1/2 episodes  incomplete" "$tmp/status2.out" || fail "status misses shard 2's loss"
# Another split of the same folder is refused (exit 2, one line).
set +e
"$socnav" slurm "$suite" --out "$tmp/run" --tasks 2 "${opts[@]}" >"$tmp/bad2.out" 2>&1
rc=$?
set -e
[ $rc -eq 2 ] && grep -q "^socnav: error: .*holds shard 0/3 but --tasks 2" "$tmp/bad2.out" ||
  fail "--tasks 2 on a 3-shard folder gave rc $rc: $(cat "$tmp/bad2.out")"
# An edited script survives the rerun and is the one that runs.
sed -i 's|^set -euo pipefail$|set -euo pipefail\necho "edited by the user"|' \
  "$tmp/run/slurm/sweep.sbatch"
"$socnav" slurm "$suite" --out "$tmp/run" --tasks 3 --cpus 1 --time 5 "${opts[@]}" --submit \
  2>"$tmp/submit3.err" | tee "$tmp/submit3.out"
grep -q "sweep.sbatch differs .* kept" "$tmp/submit3.err" || fail "no note on the edited script"
grep -q "submitted array job [0-9]* (shards 1,2)" "$tmp/submit3.out" ||
  fail "the rerun did not submit exactly shards 1 and 2"
wait_for 90 "the resubmitted jobs" queue_empty
same_as_whole "resubmitted shards 1,2"
grep -q "edited by the user" "$tmp"/run/slurm/logs/sweep-*_1.out ||
  fail "the edited script did not run"
# A FIFO in place of the jobs file is one located error (exit 2), not a read that never returns.
rm "$tmp/run/slurm/jobs"
mkfifo "$tmp/run/slurm/jobs"
set +e
timeout 20 "$socnav" slurm status "$tmp/run" >"$tmp/fifo.out" 2>&1
rc=$?
set -e
[ $rc -eq 2 ] && grep -q "^socnav: error: .*slurm/jobs: is not a regular file" "$tmp/fifo.out" ||
  fail "a FIFO jobs file gave rc $rc: $(cat "$tmp/fifo.out")"
echo "test_slurm: PASS after $(elapsed)"
