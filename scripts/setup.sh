#!/usr/bin/env bash
# Installs exactly the Debian (bookworm) packages zsm-pipeline needs to build, test and run.
# Idempotent and non-interactive: packages already installed are left alone.
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config git
  # model: libtorch (CPU) + a fast BLAS for it (reference BLAS is ~12x slower)
  libtorch-dev libopenblas0-pthread
  # data-parallel training: the Gloo headers that libtorch's c10d ProcessGroupGloo.hpp includes
  libgloo-dev
  # cblas.h for the style bank's cosine scans and PCA (libblas.so.3: OpenBLAS when installed)
  libblas-dev
  # dataflow
  libtbb-dev
  # media: decode/encode, resample, scale; drawing
  libavformat-dev libavcodec-dev libavutil-dev libswresample-dev libswscale-dev ffmpeg
  libopencv-dev
  # DSP
  libfftw3-dev
  # storage
  libsqlite3-dev sqlite3 libhdf5-dev
  # content hashes of interval files and checkpoints
  libxxhash-dev
  # synthetic speech for the synthetic corpus
  libespeak-ng-dev espeak-ng-data
  # CLI, JSON
  libcli11-dev nlohmann-json3-dev
  # evaluation: linear algebra of the Frechet distance; the report's charts (gnuplot as a child process)
  libeigen3-dev gnuplot-nox
  # what a style bank's distances follow (scripts/style_space_structure.py, standard library only)
  python3
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev libmatio-dev
  # benchmarks only: style_index_bench compares the bank's exact scan with faiss's indexes
  libfaiss-dev
  # the study page tested in a real browser (headless, from file://)
  chromium
  # the libFuzzer targets (fuzz/, scripts/fuzz.sh): clang builds them with -fsanitize=fuzzer, which
  # links libFuzzer's engine from libclang-rt-14-dev (libclang_rt.fuzzer, with ASan's and UBSan's
  # runtimes); clang only recommends that package and recommends are not installed here, so it is
  # named. (libfuzzer-14-dev, the standalone libFuzzer.a, is not used by -fsanitize=fuzzer.)
  clang libclang-rt-14-dev
  # sharded batch work on Slurm (scripts/slurm/): the client tools (sbatch, squeue, scontrol), and
  # for the test that starts a one-node cluster on this machine the controller, the node daemon and
  # munge (Slurm's authentication)
  slurm-client slurmctld slurmd munge
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  echo "setup: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "setup: all ${#PACKAGES[@]} packages already installed"
fi
