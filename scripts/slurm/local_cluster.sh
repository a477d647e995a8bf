#!/usr/bin/env bash
# A throw-away single-node Slurm cluster on localhost (as root), for the end-to-end test and for
# trying the scripts of this folder without a real cluster. Everything lives in one folder: its own
# munge key and socket, slurm.conf, state, spool, logs and free ports, so that two instances (or a
# system Slurm) do not meet.
#
#   scripts/slurm/local_cluster.sh start DIR   # prints "export SLURM_CONF=DIR/slurm.conf"
#   scripts/slurm/local_cluster.sh stop DIR    # stops the daemons it started (by their PIDs)
#
# Settings that work here (Debian 12, Slurm 22.05, a container without cgroups): proctrack/linuxproc,
# task/none, no accounting, select/cons_tres with CR_Core (CR_Core_Memory hands every task the whole
# node's memory and so runs an array one task at a time), MailProg=/bin/true (slurmctld refuses the
# config without a mail program), the munge socket folder mode 755 (munged refuses others), no
# cgroup.conf.
set -euo pipefail

die() { echo "local_cluster: $*" >&2; exit 2; }

[[ $# -eq 2 ]] || die "usage: $0 start|stop DIR"
action=$1
dir=$2

stop() {
  local name pid
  for name in slurmd slurmctld munged; do
    [[ -f "$dir/$name.pid" ]] || continue
    pid=$(cat "$dir/$name.pid")
    if [[ -n "$pid" ]] && kill -0 "$pid" 2>/dev/null; then kill "$pid" 2>/dev/null || true; fi
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    if kill -0 "$pid" 2>/dev/null; then kill -9 "$pid" 2>/dev/null || true; fi
    rm -f "$dir/$name.pid"
  done
  # Job steps slurmd started and left behind (slurmstepd), found by our spool folder.
  local step
  for step in $(pgrep -f "slurmstepd.*" 2>/dev/null || true); do
    if tr '\0' ' ' <"/proc/$step/environ" 2>/dev/null | grep -q "SLURM_CONF=$dir/slurm.conf"; then
      kill -9 "$step" 2>/dev/null || true
    fi
  done
}

# A TCP port nothing listens on (bash's /dev/tcp: a refused connection means free).
free_port() {
  local p
  for _ in $(seq 200); do
    p=$((20000 + RANDOM % 20000))
    if ! (exec 3<>"/dev/tcp/127.0.0.1/$p") 2>/dev/null && ! (exec 3<>"/dev/tcp/127.0.0.1/$((p + 1))") 2>/dev/null; then
      echo "$p"
      return
    fi
  done
  die "no free port found"
}

start() {
  [[ $(id -u) -eq 0 ]] || die "needs root (slurmd runs jobs as their users)"
  for exe in munged slurmctld slurmd sinfo; do command -v "$exe" >/dev/null || die "$exe not found (scripts/setup.sh installs slurm-wlm and munge)"; done
  mkdir -p "$dir"
  dir=$(cd "$dir" && pwd)
  mkdir -p "$dir/munge" "$dir/state" "$dir/spool" "$dir/log"
  chmod 755 "$dir" "$dir/munge"
  head -c 1024 /dev/urandom >"$dir/munge.key"
  chmod 400 "$dir/munge.key"
  munged -F --force --key-file="$dir/munge.key" --socket="$dir/munge/munge.socket" \
    --pid-file="$dir/munged.pid.munge" --log-file="$dir/log/munged.log" --seed-file="$dir/munge.seed" \
    >"$dir/log/munged.out" 2>&1 &
  echo $! >"$dir/munged.pid"
  for _ in $(seq 50); do [[ -S "$dir/munge/munge.socket" ]] && break; sleep 0.1; done
  [[ -S "$dir/munge/munge.socket" ]] || { cat "$dir/log/munged.out" "$dir/log/munged.log" >&2 || true; stop; die "munged did not start"; }

  local host port cpus
  host=$(hostname -s)
  port=$(free_port)
  cpus=$(nproc)
  cat >"$dir/slurm.conf" <<CONF
ClusterName=gmaponet-local
SlurmctldHost=$host
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge/munge.socket
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid.slurm
SlurmdPidFile=$dir/slurmd.pid.slurm
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
MailProg=/bin/true
ReturnToService=2
SchedulerParameters=sched_interval=1
MinJobAge=600
NodeName=$host CPUs=$cpus State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
  export SLURM_CONF=$dir/slurm.conf
  slurmctld -D -i -f "$dir/slurm.conf" >"$dir/log/slurmctld.out" 2>&1 &
  echo $! >"$dir/slurmctld.pid"
  slurmd -D -f "$dir/slurm.conf" >"$dir/log/slurmd.out" 2>&1 &
  echo $! >"$dir/slurmd.pid"
  for _ in $(seq 200); do
    if sinfo -h -o %T 2>/dev/null | grep -qx idle; then
      echo "export SLURM_CONF=$dir/slurm.conf"
      return
    fi
    sleep 0.1
  done
  tail -n 20 "$dir/log/slurmctld.log" "$dir/log/slurmd.log" >&2 || true
  stop
  die "the node did not come up within 20 s (logs above)"
}

case "$action" in
  start) start ;;
  stop) stop ;;
  *) die "usage: $0 start|stop DIR" ;;
esac
