#!/usr/bin/env bash
# A throw-away one-node Slurm cluster on this machine, for tests of the cluster recipes.
#
#   scripts/slurm-local.sh start DIR   # munged, slurmctld and slurmd with their files in DIR
#   export SLURM_CONF=DIR/slurm.conf   # then sbatch, squeue, scontrol talk to it
#   scripts/slurm-local.sh stop DIR    # stops all three; nothing is left running
#
# Needs root (slurmd runs jobs as their submitter) and Debian's slurm-wlm and munge. Exit 77 (a
# skip for ctest) when the machine cannot run it, 1 when starting fails. Nothing outside DIR is
# touched: the munge socket, key and logs, Slurm's config, state, spool and logs all live there.
set -euo pipefail

usage() { echo "usage: $0 start|stop DIR" >&2; exit 2; }
[[ $# -eq 2 ]] || usage
action=$1
dir=$(realpath -m "$2")

can_run() {
  if [[ $(id -u) -ne 0 ]]; then echo "slurm-local: skipped: needs root (slurmd runs jobs as their user)"; return 1; fi
  local tool
  for tool in munged mungekey slurmctld slurmd sbatch squeue scontrol; do
    if ! command -v "$tool" >/dev/null && [[ ! -x /usr/sbin/$tool ]]; then
      echo "slurm-local: skipped: $tool not found (Debian: apt-get install slurm-wlm munge)"
      return 1
    fi
  done
}

# A free TCP port from the kernel's ephemeral range (bound and released at once).
free_port() {
  python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1]); s.close()'
}

write_config() {
  local host cpus ctld_port slurmd_port
  host=$(hostname -s)
  cpus=$(nproc)
  ctld_port=$(free_port)
  slurmd_port=$(free_port)
  cat > "$dir/slurm.conf" <<EOF
ClusterName=faultnav-local
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge/munge.socket
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MpiDefault=none
SwitchType=switch/none
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
  # slurmd 22.05 initialises a cgroup plugin even when no other plugin uses it; autodetect
  # picks v1 or v2, and systemd (absent in containers) is not asked for a scope.
  printf 'CgroupPlugin=autodetect\nIgnoreSystemd=yes\n' > "$dir/cgroup.conf"
}

start_munge() {
  mkdir -p "$dir/munge"
  chmod 700 "$dir/munge"
  mungekey --create --keyfile="$dir/munge/munge.key" --force
  chmod 400 "$dir/munge/munge.key"
  munged --key-file="$dir/munge/munge.key" --socket="$dir/munge/munge.socket" \
    --pid-file="$dir/munge/munged.pid" --log-file="$dir/munge/munged.log" \
    --seed-file="$dir/munge/munged.seed" --force
}

wait_for_node() {
  local i
  for i in $(seq 60); do
    if sinfo -h -o '%T' 2>/dev/null | grep -qE '^(idle|mixed|allocated)'; then return 0; fi
    sleep 1
  done
  echo "slurm-local: the node did not come up within 60 s; logs in $dir/log" >&2
  sinfo 2>&1 >&2 || true
  tail -n 20 "$dir/log/"*.log >&2 || true
  return 1
}

start() {
  can_run || exit 77
  mkdir -p "$dir"/{state,spool,log}
  write_config
  start_munge
  export SLURM_CONF=$dir/slurm.conf
  if ! slurmctld -f "$SLURM_CONF" || ! slurmd -f "$SLURM_CONF" -N "$(hostname -s)" || ! wait_for_node; then
    echo "slurm-local: could not start the cluster; logs in $dir/log:" >&2
    tail -n 5 "$dir/log/"*.log >&2 || true
    stop
    exit 1
  fi
  echo "slurm-local: cluster up in $dir ($(nproc) CPUs); export SLURM_CONF=$SLURM_CONF"
}

stop_daemon() {
  local pid_file=$1 name=$2 pid i
  [[ -f $pid_file ]] || return 0
  pid=$(cat "$pid_file")
  if kill "$pid" 2>/dev/null; then
    for i in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.2; done
    kill -9 "$pid" 2>/dev/null && echo "slurm-local: $name did not stop; killed" >&2
  fi
  rm -f "$pid_file"
}

stop() {
  local i
  if [[ -f $dir/slurm.conf && -f $dir/slurmctld.pid ]]; then
    # Cancel what still runs and let slurmd end its job steps before it stops itself.
    export SLURM_CONF=$dir/slurm.conf
    scancel --quiet --user=root 2>/dev/null || true
    for i in $(seq 50); do
      [[ -z $(squeue -h -o %i 2>/dev/null) ]] && break
      sleep 0.2
    done
  fi
  stop_daemon "$dir/slurmd.pid" slurmd
  stop_daemon "$dir/slurmctld.pid" slurmctld
  stop_daemon "$dir/munge/munged.pid" munged
}

case $action in
  start) start ;;
  stop) stop ;;
  *) usage ;;
esac
