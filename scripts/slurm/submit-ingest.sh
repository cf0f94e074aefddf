#!/usr/bin/env bash
# Submits a sharded ingest to Slurm: an array of N ingest tasks (ingest-array.sbatch), and the
# merge (merge.sbatch) as a job that runs only when all of them succeeded (afterok). Prints the
# two job ids ("ARRAY_JOB MERGE_JOB") on stdout and returns at once; watch with squeue.
#
#   scripts/slurm/submit-ingest.sh --corpus PATS_DIR --catalog OUT.db --shards N
#       [--work DIR] [--pipeline PATH] [--cpus-per-task C] [--ingest-args "--hop 10"] [-- SBATCH_ARGS...]
#
# --work (default: OUT.db's folder/OUT.shards) holds shard-I.db, their JSON reports and the logs;
# every path must be one the compute nodes see (a shared file system). SBATCH_ARGS (partition,
# account, time, memory) go to both sbatch calls.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# shellcheck source=common.sh
. "$here/common.sh"
corpus="" catalog="" shards="" work="" pipeline="" cpus=1 ingest_args=""
usage() { sed -n '2,11p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//' >&2; exit "${1:-2}"; }
while [ $# -gt 0 ]; do
  case "$1" in
    --corpus) corpus="$2"; shift 2 ;;
    --catalog) catalog="$2"; shift 2 ;;
    --shards) shards="$2"; shift 2 ;;
    --work) work="$2"; shift 2 ;;
    --pipeline) pipeline="$2"; shift 2 ;;
    --cpus-per-task) cpus="$2"; shift 2 ;;
    --ingest-args) ingest_args="$2"; shift 2 ;;
    --) shift; break ;;
    -h|--help) usage 0 ;;
    *) echo "submit-ingest: unknown argument $1" >&2; usage ;;
  esac
done
if [ -z "$corpus" ] || [ -z "$catalog" ] || [ -z "$shards" ]; then usage; fi
[[ "$shards" =~ ^[1-9][0-9]*$ ]] || { echo "submit-ingest: --shards must be a positive number, not '$shards'" >&2; exit 2; }
[ -f "$corpus/cmu_intervals_df.csv" ] || { echo "submit-ingest: $corpus: not a PATS folder (no cmu_intervals_df.csv)" >&2; exit 2; }
command -v sbatch > /dev/null || { echo "submit-ingest: sbatch not found (Slurm's client tools)" >&2; exit 2; }

corpus="$(cd "$corpus" && pwd)"
mkdir -p "$(dirname "$catalog")"
catalog="$(absolute_file "$catalog")"
work="${work:-${catalog%.db}.shards}"
mkdir -p "$work/logs"
work="$(cd "$work" && pwd)"
pipeline="$(resolve_pipeline "$pipeline" submit-ingest)"

export ZSM_CORPUS="$corpus" ZSM_SHARD_DIR="$work" ZSM_SHARDS="$shards" ZSM_CATALOG="$catalog" \
  ZSM_PIPELINE="$pipeline" ZSM_INGEST_ARGS="$ingest_args"
jobs="$(submit_array_and_merge "$shards" "$work" "$here/ingest-array.sbatch" "$here/merge.sbatch" "$cpus" ingest "$@")"
echo "submit-ingest: ingest array job ${jobs% *} ($shards tasks), merge job ${jobs#* } -> $catalog" >&2
echo "$jobs"
