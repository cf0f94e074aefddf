#!/usr/bin/env bash
# The README's test command: installs the Debian packages, builds everything, runs every
# GoogleTest suite through ctest (unit tests per kernel and node, end-to-end tests of the CLI).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
cd "${ZSM_BUILD_DIR:-build}"
ctest --output-on-failure -j"${ZSM_TEST_JOBS:-2}" --timeout 900
