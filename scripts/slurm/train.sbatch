#!/usr/bin/env bash
# Data-parallel training of ZS-MSTM on a Slurm cluster: one `srun` step of N tasks, each a rank of
# `zsm-pipeline train` (model/data_parallel_group.h: a TCPStore served by rank 0 on the first node,
# ProcessGroupGloo over TCP). Ranks read WORLD_SIZE/RANK from SLURM_NTASKS/SLURM_PROCID inside srun;
# this script sets MASTER_ADDR (the first node of the job) and MASTER_PORT. Rank 0 alone writes
# the checkpoint and the losses CSV, so --out must be on a filesystem every node shares, as must
# the catalog, the corpus and the build (or an installed zsm-pipeline).
#
#   sbatch --nodes=4 --ntasks-per-node=1 --cpus-per-task=16 scripts/slurm/train.sbatch \
#          --db /shared/catalog.db --config paper --out /shared/models/paper.zsm
#
# Arguments are passed to `zsm-pipeline train` (the script adds --threads from
# SLURM_CPUS_PER_TASK). The global batch is the config's batch_size, split over the ranks: more
# ranks do not change what is trained, only how fast (with dropout 0 exactly to float rounding).
# Resubmitting with --resume continues the checkpoint at any number of tasks.
#   ZSM_BIN            zsm-pipeline to run (default: build/cli/zsm-pipeline of this checkout)
#   MASTER_PORT        rendezvous port on the first node (default: 29500 + the job id mod 1000)
#   ZSM_DIST_TIMEOUT   seconds to wait for ranks and collectives (default 600)
#   GLOO_SOCKET_IFNAME the network interface Gloo uses (e.g. ib0 or eth0) when the hostname's
#                      address is not the one the nodes reach each other on
#
# One task per node (CPU) is the tested shape here; several tasks per node work too (each gets
# --cpus-per-task threads). --device cuda with one task per GPU (--ntasks-per-node=GPUS,
# --gpus-per-task=1; each rank takes GPU SLURM_LOCALID) needs a CUDA build of libtorch and is
# untested: Debian's libtorch has no CUDA and no NCCL, so gradients go through host memory and Gloo.
#SBATCH --job-name=zsm-train
#SBATCH --nodes=2
#SBATCH --ntasks-per-node=1
#SBATCH --cpus-per-task=8
#SBATCH --time=24:00:00
#SBATCH --output=zsm-train-%j.log
set -euo pipefail

HERE="${SLURM_SUBMIT_DIR:-$(cd "$(dirname "$0")/../.." && pwd)}"
BIN=${ZSM_BIN:-$HERE/build/cli/zsm-pipeline}
[ -x "$BIN" ] || { echo "train.sbatch: $BIN is not an executable zsm-pipeline (set ZSM_BIN)" >&2; exit 2; }

MASTER_ADDR=$(scontrol show hostnames "$SLURM_JOB_NODELIST" | head -n 1)
export MASTER_ADDR
export MASTER_PORT=${MASTER_PORT:-$((29500 + ${SLURM_JOB_ID:-0} % 1000))}
THREADS=${SLURM_CPUS_PER_TASK:-1}
echo "train.sbatch: ${SLURM_NTASKS:-?} ranks on ${SLURM_JOB_NUM_NODES:-?} nodes, master $MASTER_ADDR:$MASTER_PORT, $THREADS threads per rank"

# --kill-on-bad-exit: a rank that fails ends the step at once (the others would fail at their next
# collective anyway, with a message naming the collective).
srun --kill-on-bad-exit=1 "$BIN" train --threads "$THREADS" --dist-timeout "${ZSM_DIST_TIMEOUT:-600}" "$@"
