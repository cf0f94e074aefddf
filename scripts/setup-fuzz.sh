#!/usr/bin/env bash
# Opt-in extra set-up for the fuzz targets (scripts/fuzz.sh): Debian's clang and libFuzzer. Not
# part of scripts/setup.sh, so that the normal build stays on gcc and small. Idempotent.
set -euo pipefail
PACKAGES=(clang libfuzzer-14-dev)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  echo "setup-fuzz: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "setup-fuzz: all ${#PACKAGES[@]} packages already installed"
fi
