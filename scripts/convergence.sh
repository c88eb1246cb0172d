#!/usr/bin/env bash
# The full convergence grid: the study's 8 speeds × ump-only, nbb-only, coupled, for
# e_u = 10 µm, e_u = 400 µm and e_u = 400 µm with computed thermal state; each point run at the
# default settings and at half the step (Newmark) or a tenfold tighter tolerance (DOP853), and
# then Newmark against DOP853 within 0.3 %. Prints the worst change per scalar of each grid.
# Usage: scripts/convergence.sh [extra motordyn flags, e.g. --threads 2]
set -uo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet || exit 1
bin=target/release/motordyn
status=0
grids=(
  "--set rotor.unbalance_eccentricity_um=10"
  "--set rotor.unbalance_eccentricity_um=400"
  "--set rotor.unbalance_eccentricity_um=400 --set thermal.mode=\"computed\""
)
for method in dop853 newmark; do
  for grid in "${grids[@]}"; do
    echo "=== ${method}, refined step or tolerance: ${grid}"
    # shellcheck disable=SC2086 # each grid is a list of flags
    eval "$bin" convergence --set "solver.method=\\\"$method\\\"" $grid "$@" || status=1
    echo
  done
done
for grid in "${grids[@]}"; do
  echo "=== dop853 against newmark (bound 0.3 %): ${grid}"
  # shellcheck disable=SC2086
  eval "$bin" convergence --against other-method --relative-bound 0.003 $grid "$@" || status=1
  echo
done
exit $status
