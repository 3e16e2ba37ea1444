#!/usr/bin/env bash
# Integration test: a real single-node Slurm cluster (munge + slurmctld + slurmd, started here
# without systemd, on loopback, in a temporary folder) runs a matrix as a job array
# (`dfsr bench --emit-slurm`), the dependent job merges the shards, and the merged database
# must equal a local `dfsr bench --jobs 2` run of the same matrix: the same cells, event
# counts and checks (timings differ). Facts: /work/shared/notes/SLURM.md.
#
# Usage: slurm_integration.sh DFSR_BINARY SOURCE_DIR [MATRIX]
# Exit 0 pass, 1 fail, 77 skip (not root, or the Slurm/munge binaries are absent).
# Only the daemons this script started are stopped (by their pid files); the folder is
# always removed (trap), and every wait is bounded (timeout).
set -euo pipefail

dfsr=$(realpath "$1")
src=$(realpath "$2")
matrix=$(realpath "${3:-$src/bench/configs/smoke.json}")
compare="$src/tests/slurm/compare_results.py"
python=/usr/bin/python3
[[ -x $python ]] || python=python3

say() { echo "[slurm-test] $*"; }

if ((EUID != 0)); then
  say "SKIP: needs root (slurmd runs jobs as root here)"
  exit 77
fi
missing=()
for tool in mungekey munged slurmctld slurmd sbatch sinfo squeue scontrol; do
  command -v "$tool" >/dev/null 2>&1 || missing+=("$tool")
done
if ((${#missing[@]} > 0)); then
  say "SKIP: Slurm/munge binaries absent (${missing[*]}); install slurm-wlm slurmctld slurmd" \
    "slurm-client munge (scripts/packages.txt)"
  exit 77
fi

t0=$SECONDS
work=$(mktemp -d /tmp/dfsr-slurm.XXXXXX)
chmod 700 "$work"
pidfiles=()
ours=0  # Set once SLURM_CONF names this test's cluster: never scancel on another one.

stop_daemons() {
  local pf pid i
  for pf in "${pidfiles[@]}"; do
    [[ -s $pf ]] || continue
    pid=$(cat "$pf")
    kill "$pid" 2>/dev/null || continue
    for i in $(seq 50); do
      kill -0 "$pid" 2>/dev/null || break
      sleep 0.1
    done
    kill -9 "$pid" 2>/dev/null || true
  done
}

cleanup() {
  local rc=$?
  set +e
  if ((rc != 0 && rc != 77)); then
    say "FAILED (exit $rc); logs:"
    for f in "$work"/log/*.log "$work"/slurm/logs/*; do
      [[ -f $f ]] || continue
      echo "----- $f"
      tail -n 25 "$f"
    done
  fi
  ((ours)) && timeout 10 scancel --quiet --user=root 2>/dev/null
  stop_daemons
  rm -rf "$work"
  say "cleaned up after $((SECONDS - t0)) s"
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

mkdir -p "$work"/{munge,state,spool,log,run,out}
chmod 700 "$work/munge"

# A free TCP port on loopback, avoiding the ones given.
free_port() {
  local p
  for _ in $(seq 200); do
    p=$((20000 + RANDOM % 40000))
    [[ " $* " == *" $p "* ]] && continue
    if ! (exec 3<>"/dev/tcp/127.0.0.1/$p") 2>/dev/null; then
      echo "$p"
      return 0
    fi
  done
  return 1
}

# ---- munge --------------------------------------------------------------------------------
say "starting munged in $work"
mungekey --create --keyfile="$work/munge/munge.key" >/dev/null
chmod 600 "$work/munge/munge.key"
socket="$work/munge/munge.socket"
pidfiles+=("$work/run/munged.pid")
munged -f --socket="$socket" --key-file="$work/munge/munge.key" \
  --pid-file="$work/run/munged.pid" --seed-file="$work/munge/munge.seed" \
  --log-file="$work/log/munged.log"
for _ in $(seq 50); do [[ -S $socket ]] && break; sleep 0.1; done
[[ -S $socket ]] || { say "munged did not create its socket"; exit 1; }

# ---- slurm.conf ---------------------------------------------------------------------------
host=$(hostname -s)
ctl_port=$(free_port)
d_port=$(free_port "$ctl_port")
cpus=$(nproc)
mem_mb=$(($(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 / 2))
export SLURM_CONF="$work/slurm.conf"
ours=1
cat >"$SLURM_CONF" <<EOF
ClusterName=dfsrtest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctl_port
SlurmdPort=$d_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/run/slurmctld.pid
SlurmdPidFile=$work/run/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
MpiDefault=none
ReturnToService=2
MailProg=/bin/true
# A failed array task cancels the merge job instead of leaving it pending forever.
DependencyParameters=kill_invalid_depend
SchedulerParameters=sched_interval=2
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
PartitionName=dfsr Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF

# ---- slurmctld, slurmd ---------------------------------------------------------------------
say "starting slurmctld (port $ctl_port) and slurmd (port $d_port) on $host"
pidfiles+=("$work/run/slurmd.pid" "$work/run/slurmctld.pid")
slurmctld -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF"
state=""
for _ in $(seq 60); do
  state=$(timeout 5 sinfo -h -o %T 2>/dev/null | head -n1 || true)
  [[ $state == idle ]] && break
  sleep 0.5
done
[[ $state == idle ]] || { say "node not idle after 30 s (state '$state')"; exit 1; }
say "cluster up after $((SECONDS - t0)) s"

# ---- the matrix on Slurm --------------------------------------------------------------------
cd "$work/out"
"$dfsr" bench "$matrix" --emit-slurm "$work/slurm" --shards 4 --db "$work/out/slurm.db"
for f in array.sbatch merge.sbatch submit.sh; do
  [[ -x $work/slurm/$f ]] || { say "missing $work/slurm/$f"; exit 1; }
done
grep -q -- '--array=0-3' "$work/slurm/array.sbatch"
say "submitting $(basename "$matrix") (4 array tasks, then the merge job)"
timeout 150 "$work/slurm/submit.sh" --wait
[[ -f $work/out/slurm.db ]] || { say "merge job wrote no database"; exit 1; }
say "Slurm run and merge done after $((SECONDS - t0)) s"

# ---- the same matrix locally, then compare --------------------------------------------------
timeout 150 "$dfsr" bench "$matrix" --jobs 2 --db "$work/out/local.db" --quiet >/dev/null
timeout 60 "$python" "$compare" "$work/out/slurm.db" "$work/out/local.db"
say "PASS after $((SECONDS - t0)) s"
