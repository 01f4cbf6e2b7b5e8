#!/usr/bin/env bash
# CTest `slurm`: starts a one-node Slurm cluster on this machine (munged,
# slurmctld and slurmd with a private configuration, key, state and ports),
# runs a 4-shard campaign through scripts/slurm-campaign.sh, checks that the
# merged JSON equals the unsharded campaign's (wall times aside), and stops
# the daemons. Exits 77 (skipped) where Slurm or munge is not installed.
#
#   slurm_cluster_test.sh STRATA_BINARY SOURCE_DIR
set -euo pipefail

strata="$1"
src="$2"
for tool in munged slurmctld slurmd sbatch scontrol sinfo; do
  if ! command -v "$tool" > /dev/null 2>&1; then
    echo "skipped: '$tool' not found; Slurm and munge come with scripts/install-deps.sh --slurm"
    exit 77
  fi
done
if [ "$(id -u)" -ne 0 ]; then
  echo "skipped: the one-node cluster's daemons need root (slurmd runs jobs as their user)"
  exit 77
fi

work="$(mktemp -d /tmp/strata_slurm_test_XXXXXX)"
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2> /dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2> /dev/null || true; done
  rm -rf "$work"
}
trap cleanup EXIT

host="$(hostname -s)"
cpus="$(nproc)"
mkdir -p "$work"/{munge,state,spool,log,campaign}
chmod 711 "$work/munge"
dd if=/dev/urandom of="$work/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$work/munge/munge.key"
munged --key-file="$work/munge/munge.key" --socket="$work/munge/munge.socket" \
  --pid-file="$work/munge/munged.pid" --log-file="$work/log/munged.log" \
  --seed-file="$work/munge/munged.seed" --foreground --force > "$work/log/munged.out" 2>&1 &
pids+=($!)

# Ports away from Slurm's defaults (6817/6818), so a real cluster on this
# machine is not disturbed.
cat > "$work/slurm.conf" <<CONF
ClusterName=strata-test
SlurmctldHost=$host
SlurmctldPort=16817
SlurmdPort=16818
AuthType=auth/munge
AuthInfo=socket=$work/munge/munge.socket
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
SchedulerType=sched/backfill
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
NodeName=$host CPUs=$cpus State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$work/slurm.conf"

for i in $(seq 50); do [ -S "$work/munge/munge.socket" ] && break; sleep 0.1; done
slurmctld -D -f "$SLURM_CONF" > "$work/log/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" > "$work/log/slurmd.out" 2>&1 &
pids+=($!)
up=0
for i in $(seq 100); do
  if sinfo -h -o '%T' 2> /dev/null | grep -Eq '^(idle|mixed|allocated)'; then up=1; break; fi
  sleep 0.2
done
if [ "$up" -ne 1 ]; then
  echo "FAIL: the one-node cluster did not come up"
  tail -n 20 "$work"/log/*.log "$work"/log/*.out || true
  exit 1
fi

campaign=(scenarios/kitchen.yaml --seeds 4 --first-seed 10021 --jobs 1 --no-experience --set executive.max_mission_s=120)
cd "$src"
"$src/scripts/slurm-campaign.sh" --shards 4 --dir "$work/campaign" --strata "$strata" --wait \
  -- "${campaign[@]}"
"$strata" campaign "${campaign[@]}" --json > "$work/whole.json"
if ! diff <(grep -v '"wall_time_s"' "$work/whole.json") \
          <(grep -v '"wall_time_s"' "$work/campaign/campaign.json"); then
  echo "FAIL: the merged campaign differs from the unsharded one"
  exit 1
fi
for i in 1 2 3 4; do grep -q "\"shard\": \"$i/4\"" "$work/campaign/shard-$i.json"; done
echo "ok: 4 shards through Slurm merged into the unsharded campaign"
