#!/usr/bin/env bash
# A real Slurm on this machine: munged, slurmctld and slurmd for one node on
# 127.0.0.1, with their own configuration, ports and state in WORK. A small
# sweep goes through `autodrone-sweep run --slurm` (waiting) and again with
# --no-wait and `status`; every run's event log must equal that of the same
# run made locally. The daemons started here are stopped here.
#   slurm_test.sh BIN_DIR SOURCE_DIR WORK
# Needs root (the daemons run as root here) and Debian's slurm-wlm and munge.
set -u
BIN=$1 SRC=$2 WORK=$3
fail() { echo "FAIL: $*" >&2; [ -f "$WORK/log/slurmctld.log" ] && tail -20 "$WORK/log/slurmctld.log" >&2; [ -f "$WORK/log/slurmd.log" ] && tail -20 "$WORK/log/slurmd.log" >&2; exit 1; }
if [ "$(id -u)" -ne 0 ]; then echo "SKIP: the Slurm test starts slurmctld and slurmd as root"; exit 77; fi
for d in munged mungekey slurmctld slurmd sbatch squeue sinfo; do
  command -v "$d" >/dev/null || fail "$d not found: install slurm-wlm and munge (bash tools/autodrone.sh test does)"
done
rm -rf "$WORK" && mkdir -p "$WORK/spool" "$WORK/state" "$WORK/log"
WORK=$(cd "$WORK" && pwd)
stop_daemons() {
  for p in slurmd slurmctld munged; do
    [ -f "$WORK/$p.pid" ] && kill "$(cat "$WORK/$p.pid")" 2>/dev/null
  done
  sleep 0.5
  for p in slurmd slurmctld munged; do
    [ -f "$WORK/$p.pid" ] && kill -9 "$(cat "$WORK/$p.pid")" 2>/dev/null
  done
  return 0
}
trap stop_daemons EXIT
node=$(hostname -s)
port=$((20000 + ($$ % 5000) * 2))
mungekey -c -k "$WORK/munge.key" || fail "mungekey"
chmod 600 "$WORK/munge.key"
cat >"$WORK/slurm.conf" <<CONF
ClusterName=autodrone-test
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
AuthInfo=socket=$WORK/munge.socket
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
SlurmctldPidFile=$WORK/slurmctld.pid
SlurmdPidFile=$WORK/slurmd.pid
SlurmdSpoolDir=$WORK/spool
StateSaveLocation=$WORK/state
SlurmctldLogFile=$WORK/log/slurmctld.log
SlurmdLogFile=$WORK/log/slurmd.log
NodeName=$node NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=$node Default=YES MaxTime=60 State=UP
CONF
export SLURM_CONF=$WORK/slurm.conf
munged --socket="$WORK/munge.socket" --key-file="$WORK/munge.key" --pid-file="$WORK/munged.pid" --log-file="$WORK/log/munged.log" \
  --seed-file="$WORK/munge.seed" --force || fail "munged did not start"
slurmctld -f "$SLURM_CONF" || fail "slurmctld did not start"
slurmd -f "$SLURM_CONF" || fail "slurmd did not start"
for i in $(seq 1 60); do
  [ "$(sinfo -h -o %T 2>/dev/null)" = idle ] && break
  sleep 0.5
done
[ "$(sinfo -h -o %T 2>/dev/null)" = idle ] || fail "the node is not idle: $(sinfo 2>&1)"

cat >"$WORK/study.yaml" <<YAML
base: $SRC/scenarios/delivery/small-city.yaml
vary:
  bases[0].drones: [1, 3]
  layers: [[30], [30, 60]]
seeds: [4, 5]
metrics: [delivered, energy_wh, on_time_rate]
YAML
"$BIN/autodrone-sweep" run "$WORK/study.yaml" --out "$WORK/local" --quiet >"$WORK/local.out" 2>&1 || fail "local sweep: $(cat "$WORK/local.out")"
rc=0; "$BIN/autodrone-sweep" run "$WORK/study.yaml" --out "$WORK/slurm" --slurm --partition test --time 00:05:00 --max-parallel 2 --poll 0.5 \
  >"$WORK/slurm.out" 2>&1 || rc=$?
[ $rc -eq 0 ] || fail "slurm sweep: exit $rc: $(cat "$WORK/slurm.out")"
grep -q "slurm job [0-9]" "$WORK/slurm.out" || fail "no job id: $(cat "$WORK/slurm.out")"
ls "$WORK/slurm/slurm/"*_*.out >/dev/null 2>&1 || fail "no Slurm task output in DIR/slurm/"
same=0
for f in "$WORK/local/runs/"*.events.jsonl; do
  name=$(basename "$f")
  [ -s "$f" ] || fail "$name: empty event log"
  a=$(sha256sum <"$f") b=$(sha256sum <"$WORK/slurm/runs/$name" 2>/dev/null)
  [ "$a" = "$b" ] || fail "$name: the Slurm run's event log differs from the local one"
  same=$((same + 1))
done
[ $same -eq 8 ] || fail "expected 8 runs, compared $same"
"$BIN/autodrone-sweep" status "$WORK/slurm" >"$WORK/status.out" || fail "status after the array: $(cat "$WORK/status.out")"
grep -q "8 runs: .*, 0 failed, 0 pending" "$WORK/status.out" && grep -q "slurm job [0-9]*: " "$WORK/status.out" || fail "status: $(cat "$WORK/status.out")"

# --no-wait returns at once; status tells when it is done.
"$BIN/autodrone-sweep" run "$WORK/study.yaml" --out "$WORK/nowait" --slurm --no-wait >"$WORK/nowait.out" 2>&1 || fail "--no-wait: $(cat "$WORK/nowait.out")"
[ -s "$WORK/nowait/slurm/job_id" ] || fail "--no-wait kept no job id"
for i in $(seq 1 240); do
  "$BIN/autodrone-sweep" status "$WORK/nowait" >"$WORK/nowait-status.out" && break
  sleep 0.5
done
grep -q "8 runs: .*, 0 failed, 0 pending" "$WORK/nowait-status.out" || fail "--no-wait never finished: $(cat "$WORK/nowait-status.out")"
"$BIN/autodrone-sweep" collect "$WORK/nowait" >/dev/null || fail "collect after --no-wait"
[ "$(wc -l <"$WORK/nowait/runs.csv")" -eq 9 ] || fail "runs.csv after --no-wait"
echo "slurm sweep: 8 runs through a job array, event logs equal to the local runs'"
