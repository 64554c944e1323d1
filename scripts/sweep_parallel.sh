#!/usr/bin/env bash
# A `lyapkit sweep` split into shards run by GNU parallel (Debian `parallel`), on this machine
# or over ssh, then merged (README "Sweeps at scale").
#
#   scripts/sweep_parallel.sh --shards N --dir DIR [--jobs J] [--sshlogin LOGINS]
#                             [--lyapkit PATH] -- SWEEP_OPTIONS...
#
# Shard K of N runs `lyapkit sweep SWEEP_OPTIONS --shard K/N --threads 1 --resume
# --out DIR/shard-K.jsonl`; DIR/merged.jsonl is then `lyapkit sweep-merge` of the shards (every
# point once, in point-index order). Running the same command again completes what a killed
# run left undone. With --sshlogin (parallel's syntax, e.g. "4/host1,4/host2,:") DIR and the
# lyapkit program must be at the same paths on every host (a shared file system).
set -euo pipefail

usage() { sed -n '5,6p' "$0" | sed 's/^# *//' >&2; exit 2; }
shards="" dir="" jobs="" sshlogin="" lyapkit="$(cd "$(dirname "$0")/.." && pwd)/build/bin/lyapkit"
while [ $# -gt 0 ]; do
  case "$1" in
    --shards) shards="${2:?--shards needs N}"; shift 2 ;;
    --dir) dir="${2:?--dir needs DIR}"; shift 2 ;;
    --jobs) jobs="${2:?--jobs needs J}"; shift 2 ;;
    --sshlogin) sshlogin="${2:?--sshlogin needs LOGINS}"; shift 2 ;;
    --lyapkit) lyapkit="${2:?--lyapkit needs PATH}"; shift 2 ;;
    --) shift; break ;;
    *) echo "sweep_parallel.sh: unknown option '$1'" >&2; usage ;;
  esac
done
[[ "$shards" =~ ^[1-9][0-9]*$ ]] || { echo "sweep_parallel.sh: --shards must be a positive integer, got '$shards'" >&2; exit 2; }
[ -n "$dir" ] || { echo "sweep_parallel.sh: --dir DIR is required" >&2; exit 2; }
command -v parallel >/dev/null || { echo "sweep_parallel.sh: GNU parallel is not installed (Debian package parallel; scripts/setup.sh)" >&2; exit 1; }
[ -x "$lyapkit" ] || { echo "sweep_parallel.sh: no lyapkit program at $lyapkit (build it, or pass --lyapkit)" >&2; exit 1; }
mkdir -p "$dir"
dir="$(cd "$dir" && pwd)"

opts=(--will-cite --halt now,fail=1 -q)
[ -n "$jobs" ] && opts+=(--jobs "$jobs")
[ -n "$sshlogin" ] && opts+=(--sshlogin "$sshlogin")
parallel "${opts[@]}" "$lyapkit" sweep "$@" --shard "{}/$shards" --threads 1 --resume \
  --out "$dir/shard-{}.jsonl" ::: $(seq 0 $((shards - 1)))
"$lyapkit" sweep-merge "$dir"/shard-*.jsonl --out "$dir/merged.jsonl"
