#!/bin/sh
# slurm.sh -- run the pipeline's job list as a Slurm job array.
#
#   make -s -C pipelines PRESET=paper jobs > jobs.txt
#   sbatch --array=1-$(wc -l < jobs.txt) pipelines/slurm.sh jobs.txt
#   # when the array is done:
#   make -C pipelines PRESET=paper
#
# Each array task runs one line of the list (one simulation) from pipelines/
# on a shared filesystem; the final make finds the trajectories in place and
# goes on with the analysis.
#SBATCH --job-name=granular
#SBATCH --cpus-per-task=1
#SBATCH --time=04:00:00
set -eu
list=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
cd "${SLURM_SUBMIT_DIR:-.}/pipelines" 2>/dev/null || cd "$(dirname "$0")"
line=$(sed -n "${SLURM_ARRAY_TASK_ID:?run me as a Slurm array task}p" "$list")
[ -n "$line" ] || { echo "slurm.sh: no job $SLURM_ARRAY_TASK_ID in $list" >&2; exit 1; }
exec sh -c "$line"
