#!/usr/bin/env bash
# Runs COMMAND... on a throw-away single-node Slurm cluster (Debian slurm-wlm and munge): munged
# (as user munge, via runuser), slurmctld and slurmd, every file in a temp dir, SLURM_CONF
# exported for COMMAND. Every daemon it started is stopped by its pid on exit, failure included;
# the exit status is COMMAND's. Needs root (slurmd runs jobs as their users).
set -euo pipefail

[ $# -gt 0 ] || { echo "usage: single_node_cluster.sh COMMAND..." >&2; exit 2; }
[ "$(id -u)" -eq 0 ] || { echo "single_node_cluster.sh: must run as root (slurmd)" >&2; exit 1; }
for p in munged mungekey slurmctld slurmd sbatch sinfo runuser; do
  command -v "$p" >/dev/null || { echo "single_node_cluster.sh: $p not found (scripts/setup.sh installs slurm-wlm munge)" >&2; exit 1; }
done

tmp=$(mktemp -d /tmp/lyapkit_slurm.XXXXXX)
pids=()
stop() {
  local status=$?
  for ((k = ${#pids[@]} - 1; k >= 0; k--)); do kill "${pids[k]}" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do  # up to 10 s each, then SIGKILL
    for _ in $(seq 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
  done
  if [ "$status" -ne 0 ]; then
    for log in "$tmp"/*.log; do [ -f "$log" ] && { echo "--- $log" >&2; tail -n 20 "$log" >&2; }; done
  fi
  rm -rf "$tmp"
  exit "$status"
}
trap stop EXIT
trap 'exit 130' INT TERM

# A TCP port in 20000..59999 that nothing on 127.0.0.1 listens on (bash's /dev/tcp probe).
free_port() {
  local port
  while :; do
    port=$((20000 + RANDOM % 40000))
    (exec 3<>"/dev/tcp/127.0.0.1/$port") 2>/dev/null || { echo "$port"; return; }
  done
}

# munged, with its own key and socket.
mkdir -m 0711 "$tmp/munge"
mungekey --create --keyfile="$tmp/munge/munge.key" >/dev/null
chown -R munge:munge "$tmp/munge"
chmod 0711 "$tmp"
runuser -u munge -- munged --key-file="$tmp/munge/munge.key" --socket="$tmp/munge/munge.socket" \
  --pid-file="$tmp/munge/munged.pid" --log-file="$tmp/munge/munged.log" \
  --seed-file="$tmp/munge/munged.seed"
for _ in $(seq 100); do [ -s "$tmp/munge/munged.pid" ] && break; sleep 0.05; done
pids+=("$(cat "$tmp/munge/munged.pid")")

host=$(hostname -s)
ctld_port=$(free_port)
until slurmd_port=$(free_port) && [ "$slurmd_port" != "$ctld_port" ]; do :; done
mkdir -p "$tmp/state" "$tmp/spool"
cat >"$tmp/slurm.conf" <<CONF
ClusterName=lyapkit-test
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$tmp/munge/munge.socket
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
MinJobAge=5
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$tmp/slurm.conf"

slurmctld -D -i -f "$SLURM_CONF" >>"$tmp/slurmctld.log" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" >>"$tmp/slurmd.log" 2>&1 &
pids+=($!)

# Ready when the node takes jobs (up to 30 s).
for _ in $(seq 300); do
  state=$(sinfo -h -n "$host" -o %T 2>/dev/null || true)
  [ "$state" = idle ] && break
  sleep 0.1
done
[ "$state" = idle ] || { echo "single_node_cluster.sh: node $host not idle after 30 s (state '$state')" >&2; exit 1; }

"$@"
