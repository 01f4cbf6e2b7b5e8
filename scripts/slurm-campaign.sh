#!/usr/bin/env bash
# Runs a `strata campaign` as a Slurm job array of N shards and merges them.
#
#   scripts/slurm-campaign.sh [--shards N] [--dir DIR] [--strata BIN] [--wait]
#                             [--sbatch-arg ARG]... -- CAMPAIGN-ARGS...
#
# Shard I of N runs `strata campaign CAMPAIGN-ARGS --shard I/N --json` and
# writes DIR/shard-I.json (its log DIR/shard-I.log); a job that depends on
# the whole array (afterok) runs `strata campaign-merge` into
# DIR/campaign.json, exactly the JSON of the unsharded campaign (wall times
# summed). With --wait the script returns when the merge has ended, with its
# exit status. DIR must be on a file system every node sees.
set -euo pipefail

shards=4
dir="campaign-$(date +%Y%m%d-%H%M%S)"
strata="$(command -v strata || true)"
wait_flag=()
sbatch_args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --shards) shards="$2"; shift 2 ;;
    --dir) dir="$2"; shift 2 ;;
    --strata) strata="$2"; shift 2 ;;
    --wait) wait_flag=(--wait); shift ;;
    --sbatch-arg) sbatch_args+=("$2"); shift 2 ;;
    --) shift; break ;;
    *) echo "slurm-campaign: unknown option '$1' (campaign arguments go after --)" >&2; exit 2 ;;
  esac
done
if ! [[ "$shards" =~ ^[1-9][0-9]*$ ]]; then
  echo "slurm-campaign: --shards must be a positive integer, got '$shards'" >&2
  exit 2
fi
if [ -z "$strata" ] || [ ! -x "$strata" ]; then
  echo "slurm-campaign: no strata binary (install it or pass --strata BIN)" >&2
  exit 2
fi
if ! command -v sbatch > /dev/null; then
  echo "slurm-campaign: sbatch not found (Slurm: scripts/install-deps.sh --slurm)" >&2
  exit 2
fi
for a in "$@"; do
  case "$a" in
    --shard|--shard=*|--json|--out|--out=*)
      echo "slurm-campaign: '$a' is set by the script" >&2; exit 2 ;;
  esac
done

mkdir -p "$dir"
dir="$(cd "$dir" && pwd)"
strata="$(cd "$(dirname "$strata")" && pwd)/$(basename "$strata")"
args="$(printf '%q ' "$@")"

array_id=$(sbatch --parsable "${sbatch_args[@]}" --job-name=strata-campaign \
  --array="1-$shards" --chdir="$PWD" --output="$dir/shard-%a.log" \
  --wrap="$(printf '%q' "$strata") campaign $args --shard \${SLURM_ARRAY_TASK_ID}/$shards --json > $(printf '%q' "$dir")/shard-\${SLURM_ARRAY_TASK_ID}.json")
array_id="${array_id%%;*}"

files=""
for i in $(seq 1 "$shards"); do files+="$(printf '%q' "$dir/shard-$i.json") "; done
merge_id=$(sbatch --parsable "${sbatch_args[@]}" "${wait_flag[@]}" --job-name=strata-merge \
  --dependency="afterok:$array_id" --kill-on-invalid-dep=yes --chdir="$PWD" \
  --output="$dir/merge.log" \
  --wrap="$(printf '%q' "$strata") campaign-merge $files > $(printf '%q' "$dir")/campaign.json")
echo "slurm-campaign: shards job $array_id, merge job ${merge_id%%;*}, results in $dir/campaign.json"
