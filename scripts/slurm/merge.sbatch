#!/usr/bin/env bash
# The merge of a sharded ingest, submitted with --dependency=afterok:<array job> so that it runs
# once every shard is complete: `zsm-pipeline catalog merge` of ZSM_SHARD_DIR/shard-0..N-1.db
# into ZSM_CATALOG (a catalog equal to a single ingest of the corpus), then its stats.
#
# Environment (scripts/slurm/submit-ingest.sh sets it):
#   ZSM_SHARD_DIR  folder of the shard catalogs
#   ZSM_SHARDS     N, the number of shards
#   ZSM_CATALOG    merged catalog to write (replaced when the merge is complete)
#   ZSM_PIPELINE   the zsm-pipeline binary (default: zsm-pipeline on PATH)
#SBATCH --job-name=zsm-merge
#SBATCH --ntasks=1
set -euo pipefail

: "${ZSM_SHARD_DIR:?set ZSM_SHARD_DIR to the folder of the shard catalogs}"
: "${ZSM_SHARDS:?set ZSM_SHARDS to the number of shards}"
: "${ZSM_CATALOG:?set ZSM_CATALOG to the merged catalog to write}"
pipeline="${ZSM_PIPELINE:-zsm-pipeline}"
shards=()
for ((i = 0; i < ZSM_SHARDS; i++)); do shards+=("$ZSM_SHARD_DIR/shard-$i.db"); done

"$pipeline" catalog merge --out "$ZSM_CATALOG" "${shards[@]}" --json > "$ZSM_SHARD_DIR/merge.json"
"$pipeline" catalog stats --db "$ZSM_CATALOG"
