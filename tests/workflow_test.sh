#!/usr/bin/env bash
# The stability workflow (workflows/stability/Snakefile) on a 2 x 2 grid at
# the ode and quasistatic levels: every point runs once, the tables hold one
# row per point with the runs' own R0 and C, the figure is written, and a
# second invocation has nothing to do (finished points are never rerun).
# Usage: workflow_test.sh LIVEBRIDGE SOURCE_DIR WORK_DIR
set -u
exe=$1
src=$2
work=$3
rm -rf "$work"
mkdir -p "$work"
cd "$work" || exit 1
if ! command -v snakemake >/dev/null; then
  echo "FAIL: snakemake not found (scripts/install-deps installs it)"
  exit 1
fi
cfg=(--config "livebridge=$exe" "R0_um=[60,180]" "C=[0.2,0.4]"
  "levels=[ode,quasistatic]" "out=$work/results")
snakemake -s "$src/workflows/stability/Snakefile" -j 2 "${cfg[@]}" \
  >first.log 2>&1 || { echo "FAIL: the workflow failed"; tail -20 first.log; exit 1; }
fail=0
for level in ode quasistatic; do
  table=results/$level.csv
  rows=$(($(wc -l <"$table") - 1))
  [ "$rows" = 4 ] || { echo "FAIL: $table has $rows rows (want 4)"; fail=1; }
  # the small bridge ruptures within 96 h, the large one survives (both levels)
  grep -q "^$level,60,0.2,96,True," "$table" ||
    { echo "FAIL: $table: R0 = 60, C = 0.2 did not rupture"; fail=1; }
  grep -q "^$level,180,0.4,216,False," "$table" ||
    { echo "FAIL: $table: R0 = 180, C = 0.4 ruptured"; fail=1; }
done
[ -s results/stability_diagram.png ] || { echo "FAIL: no figure"; fail=1; }
snakemake -s "$src/workflows/stability/Snakefile" -j 2 "${cfg[@]}" \
  >second.log 2>&1
grep -q "Nothing to be done" second.log ||
  { echo "FAIL: the second invocation ran jobs again"; tail second.log; fail=1; }
[ $fail = 0 ] && echo "workflow test passed"
exit $fail
