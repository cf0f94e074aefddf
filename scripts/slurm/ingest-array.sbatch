#!/usr/bin/env bash
# One shard of a sharded ingest: task I of an `sbatch --array=0-(N-1)` job catalogues the
# intervals of shard I/N of the corpus into its own catalog, ZSM_SHARD_DIR/shard-I.db
# (`zsm-pipeline ingest --shard slurm`: I and N from SLURM_ARRAY_TASK_ID/_MIN/_COUNT). A task
# killed or failed and resubmitted completes its shard as a rerun of ingest does.
#
# Environment (scripts/slurm/submit-ingest.sh sets it; or pass --export=ALL,ZSM_CORPUS=...):
#   ZSM_CORPUS     PATS folder to ingest (as the nodes see it: a shared file system)
#   ZSM_SHARD_DIR  folder for the shard catalogs (shared, writable)
#   ZSM_PIPELINE   the zsm-pipeline binary (default: zsm-pipeline on PATH)
#   ZSM_INGEST_ARGS  more ingest flags, e.g. "--hop 10" (the same for every task)
# Exit status: 0 when the shard's catalog is complete, also when some of its intervals failed
# (they are recorded in it, as a single ingest records them); otherwise that of ingest.
#SBATCH --job-name=zsm-ingest
#SBATCH --ntasks=1
set -uo pipefail

: "${ZSM_CORPUS:?set ZSM_CORPUS to the PATS folder}"
: "${ZSM_SHARD_DIR:?set ZSM_SHARD_DIR to the folder of the shard catalogs}"
: "${SLURM_ARRAY_TASK_ID:?run this as a job array: sbatch --array=0-(N-1)}"
pipeline="${ZSM_PIPELINE:-zsm-pipeline}"
task=$((SLURM_ARRAY_TASK_ID - ${SLURM_ARRAY_TASK_MIN:-0}))
db="$ZSM_SHARD_DIR/shard-$task.db"
report="$ZSM_SHARD_DIR/shard-$task.json"

# shellcheck disable=SC2086  # ZSM_INGEST_ARGS is a list of flags
"$pipeline" ingest "$ZSM_CORPUS" --db "$db" --shard slurm --jobs "${SLURM_CPUS_PER_TASK:-1}" \
  ${ZSM_INGEST_ARGS:-} --json > "$report.tmp"
status=$?
# 1 with a report: the run finished and some intervals failed (named in the report and the
# catalog); 1 without one, or anything else: the run itself failed.
if [ "$status" -eq 1 ] && grep -q '"intervals_failed"' "$report.tmp"; then
  echo "zsm-ingest: shard $task: complete; some intervals failed, recorded in $db (zsm-pipeline catalog stats --db $db)" >&2
  status=0
fi
mv "$report.tmp" "$report"
exit "$status"
