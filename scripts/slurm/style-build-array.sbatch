#!/usr/bin/env bash
# One shard of a sharded style build: task I of an `sbatch --array=0-(N-1)` job writes the style
# vectors of shard I/N of the catalog's segments (those of the intervals whose id hashes to I)
# into its own bank, ZSM_SHARD_DIR/shard-I.bank (`zsm-pipeline style build --shard slurm`). A task
# killed or failed and resubmitted completes its shard as a rerun of style build does.
#
# Environment (scripts/slurm/submit-style-build.sh sets it):
#   ZSM_CATALOG    the catalog (`ingest`, or `catalog merge` of a sharded ingest)
#   ZSM_MODEL      the checkpoint (`train`)
#   ZSM_SHARD_DIR  folder for the shard banks (shared, writable)
#   ZSM_PIPELINE   the zsm-pipeline binary (default: zsm-pipeline on PATH)
#   ZSM_STYLE_ARGS more style build flags, e.g. "--split train --batch 64" (the same for every task)
# Exit status: 0 when the shard's bank is complete, also when some of its segments could not be
# read (named in the task's log and report, as a whole build names them); otherwise that of
# style build.
#SBATCH --job-name=zsm-style
#SBATCH --ntasks=1
set -uo pipefail

: "${ZSM_CATALOG:?set ZSM_CATALOG to the catalog}"
: "${ZSM_MODEL:?set ZSM_MODEL to the checkpoint}"
: "${ZSM_SHARD_DIR:?set ZSM_SHARD_DIR to the folder of the shard banks}"
: "${SLURM_ARRAY_TASK_ID:?run this as a job array: sbatch --array=0-(N-1)}"
pipeline="${ZSM_PIPELINE:-zsm-pipeline}"
task=$((SLURM_ARRAY_TASK_ID - ${SLURM_ARRAY_TASK_MIN:-0}))
bank="$ZSM_SHARD_DIR/shard-$task.bank"
report="$ZSM_SHARD_DIR/shard-$task.json"
cpus="${SLURM_CPUS_PER_TASK:-1}"

# shellcheck disable=SC2086  # ZSM_STYLE_ARGS is a list of flags
"$pipeline" style build --db "$ZSM_CATALOG" --model "$ZSM_MODEL" --bank "$bank" --shard slurm \
  --jobs "$cpus" --threads "$cpus" ${ZSM_STYLE_ARGS:-} --json > "$report.tmp"
status=$?
# 1 with a report: the build ran to its end and some segments or speakers failed (the report
# lists them); 1 without one, or anything else: the run itself failed.
if [ "$status" -eq 1 ] && grep -q '"vectors_written"' "$report.tmp"; then
  echo "zsm-style: shard $task: complete; some segments failed, listed in $report" >&2
  status=0
fi
mv "$report.tmp" "$report"
exit "$status"
