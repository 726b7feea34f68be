#!/bin/bash
# mpcue on a Slurm cluster: one drive per array task (docs/scale-out.md).
#
#   ls /shared/corpus/*.csv > drives.txt        # one log path (or scenario:NAME) a line
#   sbatch --array=1-$(wc -l < drives.txt) scripts/slurm-array.sbatch drives.txt OUT CONFIG.toml --algorithm mpc
#   python3 -m mpcue.sweep --collect OUT         # every OUT/*/metrics.json -> OUT/results.csv
#
# Arguments: the drive list, the output directory (shared by the nodes), a configuration file
# or - for the defaults, then any further `mpcue run` options. The mpcue executable: env
# MPCUE_EXE (exported to the tasks by sbatch's default --export=ALL), else `mpcue` on PATH.
#SBATCH --job-name=mpcue-drive
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --output=mpcue-drive-%A_%a.out
set -euo pipefail
if [ $# -lt 3 ] || [ -z "${SLURM_ARRAY_TASK_ID:-}" ]; then
  echo "usage: sbatch --array=1-N $0 DRIVES.txt OUT CONFIG.toml|- [mpcue run options...]" >&2
  exit 2
fi
list=$1 out=$2 config=$3
shift 3
mpcue=${MPCUE_EXE:-mpcue}
drive=$(sed -n "${SLURM_ARRAY_TASK_ID}p" "$list")
if [ -z "$drive" ]; then
  echo "mpcue-drive: no line ${SLURM_ARRAY_TASK_ID} in $list" >&2
  exit 2
fi
case $drive in
  scenario:*) name=${drive#scenario:}; source_args=(--scenario "$name") ;;
  *) name=$(basename "$drive" .csv); source_args=(--input "$drive") ;;
esac
# No figures: --collect reads only the metrics.
args=(run "${source_args[@]}" --quiet --no-plots --out "$out/$name" "$@")
[ "$config" != "-" ] && args+=(--config "$config")
mkdir -p "$out"
exec "$mpcue" "${args[@]}"
