#!/usr/bin/env bash
# The merge of a sharded style build, submitted with --dependency=afterok:<array job> so that it
# runs once every shard is complete: `zsm-pipeline style merge` of ZSM_SHARD_DIR/shard-0..N-1.bank
# into ZSM_BANK (a bank equal to a whole build), then its speakers.
#
# Environment (scripts/slurm/submit-style-build.sh sets it):
#   ZSM_SHARD_DIR  folder of the shard banks
#   ZSM_SHARDS     N, the number of shards
#   ZSM_BANK       merged bank to write (replaced when the merge is complete)
#   ZSM_PIPELINE   the zsm-pipeline binary (default: zsm-pipeline on PATH)
#SBATCH --job-name=zsm-style-merge
#SBATCH --ntasks=1
set -euo pipefail

: "${ZSM_SHARD_DIR:?set ZSM_SHARD_DIR to the folder of the shard banks}"
: "${ZSM_SHARDS:?set ZSM_SHARDS to the number of shards}"
: "${ZSM_BANK:?set ZSM_BANK to the merged bank to write}"
pipeline="${ZSM_PIPELINE:-zsm-pipeline}"
shards=()
for ((i = 0; i < ZSM_SHARDS; i++)); do shards+=("$ZSM_SHARD_DIR/shard-$i.bank"); done

"$pipeline" style merge --out "$ZSM_BANK" "${shards[@]}" --json > "$ZSM_SHARD_DIR/merge.json"
"$pipeline" style list --bank "$ZSM_BANK"
