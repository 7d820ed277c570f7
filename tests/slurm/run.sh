#!/bin/bash
# A Monte Carlo as a real Slurm job array on one node (localhost), merged by an afterok job,
# compared bit for bit with the same Monte Carlo run unsharded.
#
#   tests/slurm/run.sh [path/to/maglaunch]
#
# Installs Debian's Slurm 22.05 into a scratch directory (apt-get download + dpkg-deb -x, no
# system install, no munge: auth/none on the loopback address), starts slurmctld and slurmd,
# submits `maglaunch mc plan --slurm`'s scripts, waits for the merge, compares, and stops the
# two daemons by the PIDs it started. Where Slurm cannot be installed it prints SKIPPED with
# the reason and exits 0: a skip is reported, never a silent pass.
set -euo pipefail

BIN=$(realpath "${1:-target/release/maglaunch}")
[ -x "$BIN" ] || { echo "slurm test: no maglaunch binary at $BIN" >&2; exit 2; }
S=$(mktemp -d /tmp/maglaunch-slurm.XXXXXX)
R=$S/root
mkdir -p "$R" "$S/state" "$S/spool" "$S/debs"
CTLD_PID=""; SLURMD_PID=""

stop() {
  # Only the daemons this script started, by their PIDs.
  for pid in $SLURMD_PID $CTLD_PID; do
    if kill -0 "$pid" 2>/dev/null; then kill "$pid"; fi
  done
  for pid in $SLURMD_PID $CTLD_PID; do
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
  done
}
trap stop EXIT

skip() { echo "SKIPPED: slurm test: $*"; exit 0; }

echo "slurm test: scratch $S"
cd "$S/debs"
PKGS="slurmctld slurmd slurm-client slurm-wlm-basic-plugins munge libmunge2 libhwloc15 liblua5.1-0"
if ! apt-get download $PKGS >"$S/apt.log" 2>&1; then
  (apt-get update -qq >>"$S/apt.log" 2>&1 && apt-get download $PKGS >>"$S/apt.log" 2>&1) \
    || skip "cannot download Debian's slurm packages ($(tail -1 "$S/apt.log"))"
fi
for d in *.deb; do dpkg-deb -x "$d" "$R"; done
export LD_LIBRARY_PATH=$R/usr/lib/x86_64-linux-gnu/slurm-wlm:$R/usr/lib/x86_64-linux-gnu
export PATH=$R/usr/bin:$R/usr/sbin:$PATH
export SLURM_CONF=$S/slurm.conf
MEM=$(awk '/MemAvailable/ {print int($2 / 1024 * 0.8)}' /proc/meminfo)
cat >"$SLURM_CONF" <<EOF
ClusterName=local
SlurmctldHost=localhost(127.0.0.1)
AuthType=auth/none
CredType=cred/none
PluginDir=$R/usr/lib/x86_64-linux-gnu/slurm-wlm
StateSaveLocation=$S/state
SlurmdSpoolDir=$S/spool
SlurmctldPidFile=$S/ctld.pid
SlurmdPidFile=$S/d.pid
SlurmctldLogFile=$S/ctld.log
SlurmdLogFile=$S/d.log
SlurmctldPort=16817
SlurmdPort=16818
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
MaxArraySize=100001
NodeName=localhost NodeAddr=127.0.0.1 CPUs=2 RealMemory=$MEM
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
slurmctld-wlm -f "$SLURM_CONF" -i || skip "slurmctld does not start ($(tail -3 "$S/ctld.log" 2>/dev/null))"
for _ in $(seq 50); do [ -s "$S/ctld.pid" ] && break; sleep 0.1; done
CTLD_PID=$(cat "$S/ctld.pid")
slurmd-wlm -f "$SLURM_CONF" -N localhost -d "$R/usr/sbin/slurmstepd-wlm" || skip "slurmd does not start"
for _ in $(seq 50); do [ -s "$S/d.pid" ] && break; sleep 0.1; done
SLURMD_PID=$(cat "$S/d.pid")
echo "slurm test: slurmctld pid $CTLD_PID, slurmd pid $SLURMD_PID"
state=""
for _ in $(seq 100); do
  state=$(sinfo -h -o %T 2>/dev/null || true)
  [ "$state" = idle ] && break
  sleep 0.2
done
[ "$state" = idle ] || { echo "slurm test: node never idle (state '$state')"; tail -5 "$S/ctld.log" "$S/d.log"; exit 1; }
sinfo

# A small calm-air Monte Carlo (40 runs, 4 array tasks).
cat >"$S/mc.toml" <<'EOF'
[montecarlo]
runs = 40
seed = 99
[[montecarlo.dispersion]]
path = "uav.mass_kg"
normal = { sd = 0.0127 }
[[montecarlo.dispersion]]
path = "motor.thrust_profile.0.thrust_n"
uniform = { lo = 45.0, hi = 55.0 }
[[montecarlo.dispersion]]
path = "wind.constant_m_s.0"
uniform = { lo = -5.0, hi = 5.0 }
EOF
cd "$S"
"$BIN" mc plan paper-takeoff-calm --config "$S/mc.toml" --shards 4 --slurm --out "$S/array"
ids=$(bash "$S/array/slurm/submit.sh")
echo "slurm test: submitted array and merge jobs: $ids"
merge_id=${ids##* }
for _ in $(seq 600); do
  [ -f "$S/array/mc.json" ] && break
  if scontrol show job "$merge_id" 2>/dev/null | grep -Eq "JobState=(FAILED|CANCELLED|TIMEOUT|NODE_FAIL)"; then
    echo "slurm test: the merge job failed"; scontrol show job "$merge_id"; cat "$S"/array/slurm/*.log; exit 1
  fi
  sleep 0.5
done
[ -f "$S/array/mc.json" ] || { echo "slurm test: no merged result after 300 s"; squeue || true; cat "$S"/array/slurm/*.log || true; exit 1; }
for log in "$S"/array/slurm/*.log; do echo "--- $(basename "$log")"; cat "$log"; done

"$BIN" mc paper-takeoff-calm --config "$S/mc.toml" --out "$S/unsharded" >/dev/null
for f in runs.parquet runs.csv mc.json report.md figures/histograms.png figures/margin_cdf.png figures/scatter.png; do
  cmp "$S/array/$f" "$S/unsharded/$f" || { echo "slurm test: $f differs between the job array and the unsharded run"; exit 1; }
done
ls "$S/array"/shard-*.parquet | wc -l | grep -qx 4 || { echo "slurm test: expected 4 shard files"; exit 1; }
echo "slurm test: 4 array tasks + afterok merge; runs.parquet, runs.csv, mc.json, report.md and its figures identical to the unsharded run"

# Injection: a scenario name and an output path holding quotes, $(...), backticks, ';' and
# (the path) a newline must give scripts that run the intended commands only. Every marker
# such a command would create is looked for afterwards.
python3 - "$S/array/scenario.toml" "$S/hostile.toml" <<'PY'
import json, sys
text = open(sys.argv[1]).read()
name = "inj $(touch MARK_DOLLAR) `touch MARK_TICK` ' \" ; touch MARK_SEMI"
lines = [("name = " + json.dumps(name)) if l.startswith("name = ") else l for l in text.splitlines()]
open(sys.argv[2], "w").write("\n".join(lines) + "\n")
PY
# (Markers relative to the working directory: the path itself must have no other '/'.)
HOSTILE_OUT="$S/out \$(touch MARK_OUT_DOLLAR) \`touch MARK_OUT_TICK\` ' \" ;touch MARK_OUT_SEMI
touch MARK_OUT_NEWLINE #"
"$BIN" mc plan "$S/hostile.toml" --shards 2 --slurm --set montecarlo.runs=6 --out "$HOSTILE_OUT"
ids=$(cd "$S" && bash "$HOSTILE_OUT/slurm/submit.sh")
merge_id=${ids##* }
for _ in $(seq 600); do
  [ -f "$HOSTILE_OUT/mc.json" ] && break
  if scontrol show job "$merge_id" 2>/dev/null | grep -Eq "JobState=(FAILED|CANCELLED|TIMEOUT|NODE_FAIL)"; then
    echo "slurm test: the hostile plan's merge job failed"; scontrol show job "$merge_id"; cat "$HOSTILE_OUT"/slurm/*.log; exit 1
  fi
  sleep 0.5
done
[ -f "$HOSTILE_OUT/mc.json" ] || { echo "slurm test: the hostile plan gave no merged result"; cat "$HOSTILE_OUT"/slurm/*.log || true; exit 1; }
markers=$(find "$S" -type f -name 'MARK_*' 2>/dev/null; find / -maxdepth 1 -type f -name 'MARK_*' 2>/dev/null)
[ -z "$markers" ] || { echo "slurm test: an injected command ran: $markers"; exit 1; }
grep -q '"runs": 6' "$HOSTILE_OUT/mc.json" || { echo "slurm test: the hostile plan's merge is not the 6 runs asked for"; exit 1; }
echo "slurm test: PASSED: 4 array tasks + afterok merge identical to the unsharded run; a hostile scenario name and output path ran the intended commands only"
