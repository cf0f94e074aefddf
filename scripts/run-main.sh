#!/usr/bin/env bash
# The README's main job on the embedded default: installs the Debian packages, builds, then runs
# scripts/main-job.sh (synthetic corpus -> ingest -> catalog stats -> train the `cpu` model) with
# its outputs in out/ (ZSM_OUT overrides), relative to this checkout.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh --target zsm-pipeline
exec bash scripts/main-job.sh
