#!/usr/bin/env bash
# A one-node Slurm cluster for the sweep's test: munged, slurmctld and slurmd of Debian's
# slurm-wlm packages with a minimal slurm.conf in WORK_DIR, started here and stopped on exit.
# Runs `ridge_dem sweep SWEEP --slurm` into WORK_DIR/out, submits the array with `sbatch --wait`,
# then `ridge_dem sweep --collect`. Needs root (slurmd starts the jobs) and free TCP ports.
# Usage: slurm_one_node.bash RIDGE_DEM_BINARY SWEEP.yaml WORK_DIR
set -euo pipefail
binary="$1"
sweep="$2"
work="$3"
rm -rf "${work}"
mkdir -p "${work}/munge" "${work}/state" "${work}/spool" "${work}/log"
chmod 700 "${work}/munge"
# Stops the daemons this script started (by the pids they wrote) and waits until they are gone.
stop() {
  local pidfile pid pids=()
  for pidfile in "${work}/slurmd.pid" "${work}/slurmctld.pid" "${work}/munge/munged.pid"; do
    [ -s "${pidfile}" ] && pids+=("$(cat "${pidfile}")")
  done
  for pid in "${pids[@]}"; do kill "${pid}" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do
    for _ in $(seq 1 100); do kill -0 "${pid}" 2>/dev/null || break; sleep 0.1; done
  done
}
trap stop EXIT

for tool in munged slurmctld slurmd sbatch sinfo; do
  command -v "${tool}" >/dev/null || { echo "error: ${tool} is missing (Debian packages munge, slurmctld, slurmd, slurm-client)" >&2; exit 1; }
done
[ "$(id -u)" -eq 0 ] || { echo "error: the one-node cluster needs root (slurmd starts the jobs)" >&2; exit 1; }

dd if=/dev/urandom of="${work}/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "${work}/munge/munge.key"
munged --force --socket="${work}/munge/munge.sock" --key-file="${work}/munge/munge.key" \
  --log-file="${work}/munge/munged.log" --pid-file="${work}/munge/munged.pid" --seed-file="${work}/munge/munged.seed"

host="$(hostname -s)"
port=$((20000 + ($$ % 5000) * 2))  # two ports of this test's own, away from Slurm's default 6817/6818
cat >"${work}/slurm.conf" <<EOF
ClusterName=ridgetest
SlurmctldHost=${host}
SlurmctldPort=${port}
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=${work}/munge/munge.sock
CredType=cred/munge
StateSaveLocation=${work}/state
SlurmdSpoolDir=${work}/spool
SlurmctldPidFile=${work}/slurmctld.pid
SlurmdPidFile=${work}/slurmd.pid
SlurmctldLogFile=${work}/log/slurmctld.log
SlurmdLogFile=${work}/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
NodeName=${host} CPUs=$(nproc) State=UNKNOWN
PartitionName=ridge Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="${work}/slurm.conf"
slurmctld -i
slurmd
for _ in $(seq 1 60); do
  [ "$(sinfo -h -o %T 2>/dev/null)" = "idle" ] && break
  sleep 0.5
done
sinfo

"${binary}" sweep "${sweep}" --out "${work}/out" --slurm
cd "${work}"  # Slurm's own task logs (slurm-JOB_TASK.out) land here
timeout 600 sbatch --wait "${work}/out/sweep.sbatch"
"${binary}" sweep --collect "${work}/out"
