#!/usr/bin/env bash
# Submits a sharded style build to Slurm: an array of N `style build --shard` tasks
# (style-build-array.sbatch) and the merge (style-merge.sbatch) as a job that runs only when all
# of them succeeded (afterok). Prints the two job ids ("ARRAY_JOB MERGE_JOB") on stdout and
# returns at once; watch with squeue.
#
#   scripts/slurm/submit-style-build.sh --catalog CATALOG.db --model MODEL.zsm --bank OUT.bank --shards N
#       [--work DIR] [--pipeline PATH] [--cpus-per-task C] [--style-args "--split train"] [-- SBATCH_ARGS...]
#
# --work (default: OUT.bank's folder/OUT.shards) holds shard-I.bank, their JSON reports and the
# logs; every path must be one the compute nodes see (a shared file system). SBATCH_ARGS
# (partition, account, time, memory) go to both sbatch calls.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# shellcheck source=common.sh
. "$here/common.sh"
catalog="" model="" bank="" shards="" work="" pipeline="" cpus=1 style_args=""
usage() { sed -n '2,12p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//' >&2; exit "${1:-2}"; }
while [ $# -gt 0 ]; do
  case "$1" in
    --catalog) catalog="$2"; shift 2 ;;
    --model) model="$2"; shift 2 ;;
    --bank) bank="$2"; shift 2 ;;
    --shards) shards="$2"; shift 2 ;;
    --work) work="$2"; shift 2 ;;
    --pipeline) pipeline="$2"; shift 2 ;;
    --cpus-per-task) cpus="$2"; shift 2 ;;
    --style-args) style_args="$2"; shift 2 ;;
    --) shift; break ;;
    -h|--help) usage 0 ;;
    *) echo "submit-style-build: unknown argument $1" >&2; usage ;;
  esac
done
if [ -z "$catalog" ] || [ -z "$model" ] || [ -z "$bank" ] || [ -z "$shards" ]; then usage; fi
[[ "$shards" =~ ^[1-9][0-9]*$ ]] || { echo "submit-style-build: --shards must be a positive number, not '$shards'" >&2; exit 2; }
[ -f "$catalog" ] || { echo "submit-style-build: $catalog: no such catalog" >&2; exit 2; }
[ -f "$model" ] || { echo "submit-style-build: $model: no such checkpoint" >&2; exit 2; }
command -v sbatch > /dev/null || { echo "submit-style-build: sbatch not found (Slurm's client tools)" >&2; exit 2; }

catalog="$(absolute_file "$catalog")"
model="$(absolute_file "$model")"
mkdir -p "$(dirname "$bank")"
bank="$(absolute_file "$bank")"
work="${work:-${bank%.*}.shards}"
mkdir -p "$work/logs"
work="$(cd "$work" && pwd)"
pipeline="$(resolve_pipeline "$pipeline" submit-style-build)"

export ZSM_CATALOG="$catalog" ZSM_MODEL="$model" ZSM_BANK="$bank" ZSM_SHARD_DIR="$work" ZSM_SHARDS="$shards" \
  ZSM_PIPELINE="$pipeline" ZSM_STYLE_ARGS="$style_args"
jobs="$(submit_array_and_merge "$shards" "$work" "$here/style-build-array.sbatch" "$here/style-merge.sbatch" "$cpus" style "$@")"
echo "submit-style-build: style build array job ${jobs% *} ($shards tasks), merge job ${jobs#* } -> $bank" >&2
echo "$jobs"
