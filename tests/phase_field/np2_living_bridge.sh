#!/usr/bin/env bash
# The default scene (growth, films, Darcy flow, Korteweg mobility, direct
# solver) runs on 2 MPI ranks through several remeshes in bounded memory
# and gives the time series of 1 rank. Each remesh makes a new direct
# solver on a new matrix; on 2 ranks its symbolic factorisation must not
# read vectors of the old mesh.
# Usage: np2_living_bridge.sh MPIEXEC LIVEBRIDGE SOURCE_DIR WORK_DIR
set -eu
mpiexec=$1
exe=$2
src=$3
work=$4
rm -rf "$work"
mkdir -p "$work"
# address space per process: a run of this size needs well under 1 GB; a
# runaway allocation fails here instead of filling the machine
# (not under AddressSanitizer, whose shadow memory reserves terabytes)
if ! ldd "$exe" | grep -q libasan; then
  ulimit -v 3000000
fi
# glibc fills freed memory with 0x55 (no per-thread cache, which it does
# not fill): a read of a freed vector sees a garbage size every time, not
# only when the heap happens to have reused it
export GLIBC_TUNABLES=${GLIBC_TUNABLES:+$GLIBC_TUNABLES:}glibc.malloc.tcache_count=0:glibc.malloc.perturb=85
# a tight step tolerance: at least 10 steps (two remeshes) by t = 0.003 h
sets=(--set "Time/End time=0.003" --set "Output/Interval=0.001"
  --set "Phase field/Time stepping/Tolerance=1e-3")
for np in 1 2; do
  if ! timeout 90 "$mpiexec" -np $np "$exe" "${sets[@]}" \
    --output "$work/np$np" "$src/prm/bridge.prm" >"$work/np$np.log" 2>&1; then
    echo "FAIL: the run on $np rank(s) did not finish (log: $work/np$np.log)"
    tail -n 20 "$work/np$np.log"
    exit 1
  fi
done
# several remeshes (Refinement interval = 5 steps), and the columns agree
# to 1e-5 relative (or 1e-5 absolute below 1)
grep -q '"ranks": 2' "$work/np2/run_info.json" ||
  { echo "FAIL: run_info.json of the np=2 run does not say 2 ranks"; exit 1; }
steps=$(sed -n 's/.*"steps": \([0-9]*\).*/\1/p' "$work/np2/summary.json")
[ "${steps:-0}" -ge 10 ] ||
  { echo "FAIL: only ${steps:-0} steps (want >= 10: two remeshes)"; exit 1; }
paste -d, "$work/np1/timeseries.csv" "$work/np2/timeseries.csv" |
  awk -F, -v tol=1e-5 -v min_rows=4 -v t_end=0.003 \
    -v names="t_h R1_um R_neck_um r_contact_top_um r_contact_bottom_um R_film_top_um V_bridge_um3 V_film_um3 energy n_cells" \
    -f "$(dirname "$0")/same_rows.awk"
