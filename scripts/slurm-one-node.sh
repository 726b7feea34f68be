#!/bin/bash
# A private one-node Slurm cluster in one directory, to try the array recipe
# (scripts/slurm-array.sbatch, docs/scale-out.md) without touching /etc: its own munge key and
# socket, its own slurm.conf, state and logs, free ports. Debian's slurmctld, slurmd and munge
# (scripts/install-deps.sh). The test of the recipe (tests/python/test_slurm_recipe.py) starts
# one for itself.
#
#   scripts/slurm-one-node.sh start DIR    # prints SLURM_CONF=DIR/slurm.conf once a node is idle
#   SLURM_CONF=DIR/slurm.conf sbatch ...   # sinfo, squeue, sbatch talk to it
#   scripts/slurm-one-node.sh stop DIR
#
# The daemons run as the calling user (SlurmUser): as root the jobs may run as any user, as
# another user only as that one.
set -euo pipefail
usage() { echo "usage: $0 start|stop DIR" >&2; exit 2; }
[ $# -eq 2 ] || usage
action=$1
dir=$(mkdir -p "$2" && cd "$2" && pwd)

stop() {
  local daemon pid
  for daemon in slurmd slurmctld munged; do
    [ -f "$dir/$daemon.pid" ] || continue
    pid=$(cat "$dir/$daemon.pid")
    kill "$pid" 2>/dev/null || true
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    rm -f "$dir/$daemon.pid"
  done
}

free_port() {
  /usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}

start() {
  local tool
  for tool in munged slurmctld slurmd sinfo sbatch; do
    command -v "$tool" >/dev/null || PATH=$PATH:/usr/sbin
    command -v "$tool" >/dev/null || {
      echo "slurm-one-node: no $tool (apt-get install slurmctld slurmd slurm-client munge)" >&2
      exit 1
    }
  done
  stop
  mkdir -p "$dir/state" "$dir/spool" "$dir/log"
  # munge refuses a key others can read, and a socket directory others can write.
  chmod 700 "$dir"
  [ -f "$dir/munge.key" ] || { head -c 1024 /dev/urandom > "$dir/munge.key"; chmod 600 "$dir/munge.key"; }
  munged --socket="$dir/munge.socket" --key-file="$dir/munge.key" --pid-file="$dir/munged.pid" \
         --seed-file="$dir/munged.seed" --log-file="$dir/log/munged.log" --force
  local host cpus
  host=$(hostname -s)
  cpus=$(nproc)
  cat > "$dir/slurm.conf" <<EOF
# One node, written by scripts/slurm-one-node.sh: everything lives in $dir.
ClusterName=mpcue
SlurmctldHost=$host
SlurmctldPort=$(free_port)
SlurmdPort=$(free_port)
SlurmUser=$(id -un)
AuthType=auth/munge
AuthInfo=socket=$dir/munge.socket
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
ReturnToService=2
NodeName=$host CPUs=$cpus State=UNKNOWN
PartitionName=mpcue Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
  export SLURM_CONF=$dir/slurm.conf
  slurmctld -c
  slurmd
  # Up when the node reports idle (a few seconds).
  for _ in $(seq 100); do
    if sinfo -h -o %T 2>/dev/null | grep -q '^idle'; then
      echo "SLURM_CONF=$SLURM_CONF"
      return 0
    fi
    sleep 0.2
  done
  echo "slurm-one-node: no idle node after 20 s (logs in $dir/log)" >&2
  stop
  exit 1
}

case $action in
  start) start ;;
  stop) stop ;;
  *) usage ;;
esac
