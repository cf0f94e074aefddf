#!/usr/bin/env bash
# The README's main job on the embedded default: installs the Debian packages, builds, generates
# the default synthetic corpus, ingests it into the SQLite catalog and trains the `cpu` model.
# Every step is rerunnable: a finished step is skipped or completes what a killed run left.
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${ZSM_OUT:-out}
bash scripts/setup.sh
bash scripts/build.sh --target zsm-pipeline
BIN=${ZSM_BUILD_DIR:-build}/cli/zsm-pipeline
mkdir -p "$OUT"

if [ ! -f "$OUT/corpus/.complete" ]; then
  "$BIN" synth-corpus --out "$OUT/corpus"
  touch "$OUT/corpus/.complete"
fi
"$BIN" ingest "$OUT/corpus" --db "$OUT/catalog.db"
"$BIN" catalog stats --db "$OUT/catalog.db"
"$BIN" train --db "$OUT/catalog.db" --config cpu --out "$OUT/model.zsm" --threads "$(nproc)"
echo "main job done: corpus $OUT/corpus, catalog $OUT/catalog.db, model $OUT/model.zsm"
