#!/usr/bin/env bash
# Configures and builds zsm-pipeline into build/ (Release). Extra args go to cmake --build.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${ZSM_BUILD_DIR:-build}
JOBS=${ZSM_JOBS:-$(nproc)}
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release ${ZSM_CMAKE_ARGS:-} >/dev/null
cmake --build "$BUILD_DIR" -j"$JOBS" "$@"
