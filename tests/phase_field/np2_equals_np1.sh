#!/usr/bin/env bash
# The phase-field level gives the same time series on 1 and 2 MPI ranks
# (within solver tolerance): static bridge at theta = 60, coarse variant.
# Usage: np2_equals_np1.sh LIVEBRIDGE SOURCE_DIR
set -eu
exe=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
sets=(--set "Mechanics/Contact angle=60" --set "Output/Interval=2e4"
      --set "Phase field/Interface width=6" --set "Time/End time=6e4")
mpirun --allow-run-as-root --oversubscribe -np 1 "$exe" "${sets[@]}" \
  --output "$work/np1" "$src/prm/verification/static_bridge.prm" >/dev/null
mpirun --allow-run-as-root --oversubscribe -np 2 "$exe" "${sets[@]}" \
  --output "$work/np2" "$src/prm/verification/static_bridge.prm" >/dev/null
ls "$work/np2"/solution_0000.*.vtu | wc -l | grep -qx 2 ||
  { echo "FAIL: expected one .vtu per rank"; exit 1; }
# columns: t, R1, R_neck, r_contact_top, r_contact_bottom, V_bridge, energy,
# n_cells, n_dofs must agree to 1e-6 relative.
paste -d, "$work/np1/timeseries.csv" "$work/np2/timeseries.csv" | awk -F, '
  NR == 1 { n = NF / 2; next }
  { for (c in cols) ; }
  {
    split("1 2 3 5 6 9 11 13 14", cols, " ")
    for (k in cols) {
      i = cols[k]; a = $i; b = $(i + n)
      if (a == "" && b == "") continue
      d = a - b; if (d < 0) d = -d
      s = (a < 0 ? -a : a); if (s < 1) s = 1
      if (d > 1e-6 * s) { printf "FAIL row %d column %d: %s vs %s\n", NR, i, a, b; bad = 1 }
    }
    rows++
  }
  END { if (bad || rows < 2) { if (rows < 2) print "FAIL: too few rows"; exit 1 }
        printf "ok   %d rows agree between np=1 and np=2\n", rows }'
