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
paste -d, "$work/np1/timeseries.csv" "$work/np2/timeseries.csv" | awk -F, '
  NR == 1 {
    n = NF / 2
    split("t_h R1_um R_neck_um r_contact_top_um r_contact_bottom_um " \
          "V_bridge_um3 energy n_cells n_dofs", names, " ")
    for (k in names) {
      for (i = 1; i <= n; ++i) if ($i == names[k]) cols[k] = i
      if (!(k in cols)) { print "FAIL: no column " names[k]; bad = 1 }
    }
    next
  }
  {
    for (k in cols) {
      i = cols[k]; a = $i; b = $(i + n)
      if (a == "" && b == "") continue
      d = a - b; if (d < 0) d = -d
      s = (a < 0 ? -a : a); if (s < 1) s = 1
      if (d > 1e-6 * s) { printf "FAIL row %d %s: %s vs %s\n", NR, names[k], a, b; bad = 1 }
    }
    rows++
  }
  END { if (bad || rows < 2) { if (rows < 2) print "FAIL: too few rows"; exit 1 }
        printf "ok   %d rows agree between np=1 and np=2\n", rows }'
