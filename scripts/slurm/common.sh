# shellcheck shell=bash
# Shared by the submit scripts (submit-ingest.sh, submit-style-build.sh): sourced, not run.

# The absolute path of FILE (its folder must exist).
absolute_file() { echo "$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"; }

# The zsm-pipeline binary to give the jobs: $1 when given, else zsm-pipeline on PATH; exits 2
# naming the script ($2) when there is none.
resolve_pipeline() {
  local pipeline="$1"
  if [ -z "$pipeline" ]; then pipeline="$(command -v zsm-pipeline || true)"; fi
  [ -x "$pipeline" ] || { echo "$2: no zsm-pipeline binary (pass --pipeline PATH)" >&2; exit 2; }
  absolute_file "$pipeline"
}

# Submits ARRAY_SCRIPT as an array of N tasks and MERGE_SCRIPT as a job that runs only when all of
# them succeeded (afterok; killed when one fails), logs under WORK/logs, the environment exported;
# prints "ARRAY_JOB MERGE_JOB". Arguments: N WORK ARRAY_SCRIPT MERGE_SCRIPT CPUS_PER_TASK NAME
# [SBATCH_ARGS...] (given to both sbatch calls).
submit_array_and_merge() {
  local shards="$1" work="$2" array_script="$3" merge_script="$4" cpus="$5" name="$6"
  shift 6
  local array_job merge_job
  array_job="$(sbatch --parsable --array="0-$((shards - 1))" --cpus-per-task="$cpus" \
    --output="$work/logs/$name-%A_%a.out" --export=ALL "$@" "$array_script")"
  array_job="${array_job%%;*}"
  merge_job="$(sbatch --parsable --dependency="afterok:$array_job" --kill-on-invalid-dep=yes \
    --output="$work/logs/merge-%j.out" --export=ALL "$@" "$merge_script")"
  merge_job="${merge_job%%;*}"
  echo "$array_job $merge_job"
}
