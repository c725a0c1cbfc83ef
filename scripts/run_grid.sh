#!/usr/bin/env bash
# The paper's point-to-disk experiment grid: every run config in tasks/point-to-disk/runs/grid/
# as its own run folder under artifacts/grid/, then one comparison report over them.
#   scripts/run_grid.sh [GENERATIONS] [EXECUTOR]      (make grid G=8 EXECUTOR=slurm)
# Locally the cells run one after another (each uses every core); with EXECUTOR=slurm they run
# side by side and each sends its trainings to Slurm as job arrays. Every cell is resumable:
# rerunning the script continues where a killed one stopped and redoes nothing finished.
set -euo pipefail
cd "$(dirname "$0")/.."
gens=${1:-8}
executor=${2:-}
lemca=${LEMCA:-build/lemca}
out=artifacts/grid
mkdir -p "$out" artifacts/grid-logs
flags=()
[[ -n "$executor" ]] && flags=(--executor "$executor")
pids=()
for config in tasks/point-to-disk/runs/grid/*.yaml; do
  cell=$(basename "$config" .yaml)
  cmd=("$lemca" generation --run "$out/$cell" --config "$config" --gen "$gens" "${flags[@]}")
  if [[ "$executor" == slurm ]]; then
    "${cmd[@]}" > "artifacts/grid-logs/$cell.log" 2>&1 &
    pids+=($!)
  else
    "${cmd[@]}"
  fi
done
status=0
for pid in "${pids[@]}"; do wait "$pid" || status=1; done
"$lemca" report "$out"
exit $status
