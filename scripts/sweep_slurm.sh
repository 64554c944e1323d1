#!/usr/bin/env bash
# A `lyapkit sweep` as a Slurm job array, one shard per array task, and a merge job that runs
# when every task has succeeded (README "Sweeps at scale").
#
#   scripts/sweep_slurm.sh --shards N --dir DIR [--wait] [--lyapkit PATH]
#                          [--sbatch "SBATCH OPTIONS"] -- SWEEP_OPTIONS...
#
# Submits `sbatch --array=0-(N-1)`: task SLURM_ARRAY_TASK_ID = K runs `lyapkit sweep
# SWEEP_OPTIONS --shard K/N --threads SLURM_CPUS_PER_TASK --resume --out DIR/shard-K.jsonl`
# (a requeued task completes its shard); then a job depending on the array (afterok) writes
# DIR/merged.jsonl with `lyapkit sweep-merge`. DIR must be on a file system the nodes share.
# Prints the two job ids; with --wait, returns when the merge job has ended (non-zero if a
# task or the merge failed).
set -euo pipefail

if [ "${1:-}" = "--task" ]; then  # inside an array task: --task N DIR LYAPKIT SWEEP_OPTIONS...
  n="$2" dir="$3" lyapkit="$4"; shift 4
  exec "$lyapkit" sweep "$@" --shard "${SLURM_ARRAY_TASK_ID:?not in a Slurm array task}/$n" \
    --threads "${SLURM_CPUS_PER_TASK:-1}" --resume --out "$dir/shard-$SLURM_ARRAY_TASK_ID.jsonl"
fi

usage() { sed -n '5,6p' "$0" | sed 's/^# *//' >&2; exit 2; }
shards="" dir="" wait="" sbatch_opts="" lyapkit="$(cd "$(dirname "$0")/.." && pwd)/build/bin/lyapkit"
while [ $# -gt 0 ]; do
  case "$1" in
    --shards) shards="${2:?--shards needs N}"; shift 2 ;;
    --dir) dir="${2:?--dir needs DIR}"; shift 2 ;;
    --wait) wait=--wait; shift ;;
    --lyapkit) lyapkit="${2:?--lyapkit needs PATH}"; shift 2 ;;
    --sbatch) sbatch_opts="${2?--sbatch needs options}"; shift 2 ;;
    --) shift; break ;;
    *) echo "sweep_slurm.sh: unknown option '$1'" >&2; usage ;;
  esac
done
[[ "$shards" =~ ^[1-9][0-9]*$ ]] || { echo "sweep_slurm.sh: --shards must be a positive integer, got '$shards'" >&2; exit 2; }
[ -n "$dir" ] || { echo "sweep_slurm.sh: --dir DIR is required" >&2; exit 2; }
command -v sbatch >/dev/null || { echo "sweep_slurm.sh: sbatch not found (Debian package slurm-client or slurm-wlm)" >&2; exit 1; }
[ -x "$lyapkit" ] || { echo "sweep_slurm.sh: no lyapkit program at $lyapkit (build it, or pass --lyapkit)" >&2; exit 1; }
mkdir -p "$dir"
dir="$(cd "$dir" && pwd)" lyapkit="$(cd "$(dirname "$lyapkit")" && pwd)/$(basename "$lyapkit")"
script="$(cd "$(dirname "$0")" && pwd)/$(basename "$0")"

# shellcheck disable=SC2086  # --sbatch holds several options
array=$(sbatch --parsable $sbatch_opts --job-name=lyapkit-sweep --array="0-$((shards - 1))" \
  --output="$dir/slurm-%A_%a.log" --chdir="$dir" \
  "$script" --task "$shards" "$dir" "$lyapkit" "$@")
array=${array%%;*}
echo "array job $array"
q_dir=$(printf '%q' "$dir")
# shellcheck disable=SC2086
merge=$(sbatch --parsable $sbatch_opts $wait --job-name=lyapkit-sweep-merge \
  --dependency="afterok:$array" --kill-on-invalid-dep=yes --output="$dir/slurm-merge-%j.log" \
  --chdir="$dir" --wrap="$(printf '%q' "$lyapkit") sweep-merge $q_dir/shard-*.jsonl --out $q_dir/merged.jsonl") ||
  { echo "sweep_slurm.sh: the array or the merge failed; see $dir/slurm-*.log" >&2; exit 1; }
echo "merge job ${merge%%;*}"
