#!/usr/bin/env bash
# The phase-field level gives the same time series on 1 and 2 MPI ranks
# (within solver tolerance): static bridge at theta = 60, coarse variant.
# Usage: np2_equals_np1.sh MPIEXEC LIVEBRIDGE SOURCE_DIR WORK_DIR
set -eu
mpiexec=$1
exe=$2
src=$3
work=$4
rm -rf "$work"
mkdir -p "$work"
sets=(--set "Mechanics/Contact angle=60" --set "Output/Interval=2e4"
      --set "Phase field/Interface width=6" --set "Time/End time=6e4")
for np in 1 2; do
  "$mpiexec" -np $np "$exe" "${sets[@]}" --output "$work/np$np" \
    "$src/prm/verification/static_bridge.prm" >/dev/null
done
ls "$work/np2"/solution_0000.*.vtu | wc -l | grep -qx 2 ||
  { echo "FAIL: expected one .vtu per rank"; exit 1; }
# these columns must agree to 1e-6 relative (or 1e-6 absolute below 1)
paste -d, "$work/np1/timeseries.csv" "$work/np2/timeseries.csv" |
  awk -F, -v tol=1e-6 -v min_rows=2 -v t_end=0 \
    -v names="t_h R1_um R_neck_um r_contact_top_um r_contact_bottom_um V_bridge_um3 energy n_cells n_dofs" \
    -f "$(dirname "$0")/same_rows.awk"
