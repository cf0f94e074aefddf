#!/usr/bin/env bash
# The main job's steps on an already built zsm-pipeline (scripts/run-main.sh sets up and builds,
# then runs this). Every step is rerunnable: a finished step is skipped or completes what a killed
# run left. Run from any folder; outputs go to $ZSM_OUT (default out/, relative to the current
# folder, as a user would type it).
#   ZSM_BIN          the zsm-pipeline binary (default build/cli/zsm-pipeline of this checkout)
#   ZSM_OUT          output folder (default out)
#   ZSM_SYNTH_ARGS   extra synth-corpus arguments (tests make a small corpus with them)
#   ZSM_TRAIN_ARGS   extra train arguments (default: --config cpu)
set -euo pipefail
HERE="$(cd "$(dirname "$0")/.." && pwd)"
BIN=${ZSM_BIN:-$HERE/${ZSM_BUILD_DIR:-build}/cli/zsm-pipeline}
OUT=${ZSM_OUT:-out}
THREADS=${ZSM_THREADS:-$(nproc)}
mkdir -p "$OUT"

if [ ! -f "$OUT/corpus/.complete" ]; then
  # shellcheck disable=SC2086
  "$BIN" synth-corpus --out "$OUT/corpus" ${ZSM_SYNTH_ARGS:-}
  touch "$OUT/corpus/.complete"
fi
"$BIN" ingest "$OUT/corpus" --db "$OUT/catalog.db"
"$BIN" catalog stats --db "$OUT/catalog.db"
# shellcheck disable=SC2086
"$BIN" train --db "$OUT/catalog.db" --out "$OUT/model.zsm" --threads "$THREADS" ${ZSM_TRAIN_ARGS:---config cpu}
echo "main job done: corpus $OUT/corpus, catalog $OUT/catalog.db, model $OUT/model.zsm"
