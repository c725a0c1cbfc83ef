#!/usr/bin/env bash
# A single-node Slurm (Debian 12 slurm-wlm 22.05) on localhost for tests and small runs,
# without systemd or cgroups (research/ecosystem_slurm_hdf5.md §1). Run as root.
#   scripts/slurm_local.sh up|down|status
#   SLURM_BASE   state, logs and slurm.conf (default: ${TMPDIR:-/var/tmp}/lemca-slurm)
#   SLURM_FRESH  1 = forget the saved queue on up
# Clients: export SLURM_CONF=$SLURM_BASE/etc/slurm.conf
set -euo pipefail
base=${SLURM_BASE:-${TMPDIR:-/var/tmp}/lemca-slurm}
conf=$base/etc/slurm.conf
export SLURM_CONF=$conf

need_root() {
  if [[ $(id -u) -ne 0 ]]; then echo "slurm_local.sh: run as root" >&2; exit 1; fi
}

alive() {  # pid file names a running (not zombie) process
  local f=$1 pid
  [[ -f $f ]] || return 1
  pid=$(cat "$f")
  kill -0 "$pid" 2>/dev/null || return 1
  [[ $(awk '{print $3}' "/proc/$pid/stat" 2>/dev/null) != Z ]]
}

write_conf() {
  # the node line carries slurmd's own view of the hardware, so it does not reconfigure.
  local hw
  hw=$(/usr/sbin/slurmd -C | head -1 | sed 's/^NodeName=[^ ]* //')
  cat > "$conf" <<CONF
ClusterName=lemca
SlurmctldHost=localhost
SlurmUser=slurm
AuthType=auth/munge
SlurmctldPort=6817
SlurmdPort=6818
StateSaveLocation=$base/spool/ctld
SlurmdSpoolDir=$base/spool/d
SlurmctldPidFile=$base/run/slurmctld.pid
SlurmdPidFile=$base/run/slurmd.pid
SlurmctldLogFile=$base/log/slurmctld.log
SlurmdLogFile=$base/log/slurmd.log
MailProg=/bin/true
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
DefMemPerCPU=1024
SchedulerType=sched/backfill
SchedulerParameters=batch_sched_delay=0,sched_min_interval=0
ReturnToService=2
NodeName=localhost NodeAddr=127.0.0.1 $hw State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
}

up() {
  need_root
  if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
    DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends slurm-wlm munge
  fi
  # munge: the package makes the key; munged must run as munge, in a /run/munge we create.
  [[ -s /etc/munge/munge.key ]] || runuser -u munge -- /usr/sbin/mungekey --create
  install -d -o munge -g munge -m 0755 /run/munge
  alive /run/munge/munged.pid || runuser -u munge -- /usr/sbin/munged
  munge -n | unmunge >/dev/null

  [[ ${SLURM_FRESH:-0} == 1 ]] && rm -rf "$base/spool"
  install -d -m 0755 "$base/etc" "$base/spool/d"
  install -d -o slurm -g slurm -m 0755 "$base/spool/ctld" "$base/log" "$base/run"
  write_conf
  alive "$base/run/slurmctld.pid" || /usr/sbin/slurmctld -f "$conf"
  alive "$base/run/slurmd.pid" || /usr/sbin/slurmd -f "$conf"
  # ready once the node registered (busy with recovered jobs counts).
  for _ in $(seq 1 80); do
    case "$(sinfo -h -n localhost -o %T 2>/dev/null)" in
      idle|mixed|allocated|completing) return 0 ;;
    esac
    sleep 0.25
  done
  echo "slurm_local.sh: the node did not come up; see $base/log/" >&2
  return 1
}

stop() {  # one daemon, by the pid in its pid file
  local f=$1 pid
  [[ -f $f ]] || return 0
  pid=$(cat "$f")
  if kill -0 "$pid" 2>/dev/null; then
    kill -TERM "$pid"
    for _ in $(seq 1 40); do alive "$f" || break; sleep 0.25; done
  fi
  rm -f "$f"
}

down() {
  # job steps outlive the daemons: cancel everything and let the queue drain first.
  if alive "$base/run/slurmctld.pid"; then
    scancel --partition=debug 2>/dev/null || true
    for _ in $(seq 1 60); do [[ -z $(squeue -h 2>/dev/null) ]] && break; sleep 0.5; done
  fi
  stop "$base/run/slurmd.pid"
  stop "$base/run/slurmctld.pid"
  stop /run/munge/munged.pid
}

status() {
  for f in "$base/run/slurmctld.pid" "$base/run/slurmd.pid" /run/munge/munged.pid; do
    if alive "$f"; then echo "$f: running ($(cat "$f"))"; else echo "$f: not running"; fi
  done
  sinfo 2>/dev/null || true
}

case ${1:-status} in
  up) up ;;
  down) down ;;
  status) status ;;
  *) echo "usage: slurm_local.sh up|down|status" >&2; exit 2 ;;
esac
