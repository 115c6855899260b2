#!/usr/bin/env bash
# A real Slurm cluster on localhost: munged, slurmctld and slurmd from Debian's slurm-wlm and munge, with a
# generated minimal configuration (proctrack/linuxproc, task/none, one node with nproc CPUs) in a temporary
# directory. scripts/sweep-slurm.sh runs as a real array job of 3 tasks plus a dependent merge job; the merged
# files must equal the unsharded sweep byte for byte. The daemons it started are stopped by their pids.
# Skips (exit 77) without root, or without the packages (scripts/install-deps.sh --test installs them).
# Usage: slurm_cluster.sh FTCSIM SOURCE_DIR
set -uo pipefail
bin=$(realpath "$1")
src=$(realpath "$2")
for c in munged slurmctld slurmd sbatch squeue sinfo; do
  command -v "$c" >/dev/null || { echo "skip: $c not installed (scripts/install-deps.sh --test)"; exit 77; }
done
[[ $(id -u) -eq 0 ]] || { echo "skip: starting slurmd needs root"; exit 77; }
work=$(mktemp -d /tmp/ftcsim-slurm.XXXXXX)
chmod 755 "$work"
pids=()
stop() {
  for f in "$work"/slurmd.pid "$work"/slurmctld.pid "$work"/munge/munged.pid; do
    [[ -s $f ]] && kill "$(cat "$f")" 2>/dev/null
  done
  sleep 1
  for f in "$work"/slurmd.pid "$work"/slurmctld.pid "$work"/munge/munged.pid; do
    [[ -s $f ]] && kill -9 "$(cat "$f")" 2>/dev/null
  done
  rm -rf "$work"
}
trap stop EXIT
fail() {
  echo "FAIL: $*"
  for l in slurmctld slurmd; do [[ -f $work/$l.log ]] && { echo "--- $l.log"; tail -n 15 "$work/$l.log"; }; done
  exit 1
}

# munge: its own key, socket and files, so that nothing of the machine's is used or changed.
mkdir -p "$work/munge"
chmod 700 "$work/munge"
dd if=/dev/urandom of="$work/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$work/munge/munge.key"
sock=$work/munge/munge.socket
munged --force --socket="$sock" --key-file="$work/munge/munge.key" --pid-file="$work/munge/munged.pid" \
  --log-file="$work/munge/munged.log" --seed-file="$work/munge/munged.seed" || fail "munged did not start"

host=$(hostname -s)
port=$((20000 + RANDOM % 20000))
mkdir -p "$work/state" "$work/spool"
conf=$work/slurm.conf
cat >"$conf" <<CONF
ClusterName=ftcsimci
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
AuthInfo=socket=$sock
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=ci Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$conf
slurmctld -f "$conf" || fail "slurmctld did not start"
slurmd -f "$conf" || fail "slurmd did not start"
ready=0
for _ in $(seq 1 60); do
  state=$(sinfo -h -N -o '%t' 2>/dev/null | head -n 1)
  [[ $state == idle* ]] && { ready=1; break; }
  sleep 1
done
[[ $ready -eq 1 ]] || fail "the node did not become idle within 60 s (state '${state:-none}')"
echo "slurm: cluster up on $host (port $port), node idle"

sweep=$src/scenarios/sweeps/one_fault_all_wheels.yaml
"$bin" sweep "$sweep" -q --out "$work/ref" || fail "unsharded sweep"
out=$work/out
cd "$work" || exit 1
jid=$(FTCSIM=$bin sbatch --parsable --array=1-3 --output="$work/task-%a.log" "$src/scripts/sweep-slurm.sh" "$sweep" "$out") ||
  fail "sbatch of the array job"
mid=$(FTCSIM=$bin sbatch --parsable --dependency="afterok:$jid" --output="$work/merge.log" \
  "$src/scripts/sweep-slurm.sh" --merge "$out" 3) || fail "sbatch of the merge job"
echo "slurm: array job $jid (3 tasks) and merge job $mid submitted"
done_=0
for _ in $(seq 1 300); do
  if [[ -z $(squeue -h -j "$jid,$mid" 2>/dev/null) ]]; then done_=1; break; fi
  sleep 1
done
[[ $done_ -eq 1 ]] || fail "the jobs did not finish within 300 s: $(squeue -h -j "$jid,$mid")"
[[ -s $out/sweep.json ]] || { cat "$work"/task-*.log "$work/merge.log" 2>/dev/null | tail -n 20; fail "no merged sweep.json"; }
for f in runs.csv runs.jsonl sweep.json; do
  cmp "$work/ref/$f" "$out/$f" || fail "merged $f differs from the unsharded sweep"
done
for i in 1 2 3; do [[ -s $out/shard-$i/sweep.json ]] || fail "shard $i has no sweep.json"; done
echo "slurm: array job + dependent merge give the unsharded files byte for byte"
