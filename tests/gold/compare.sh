#!/usr/bin/env bash
# Gold-output regression test: run one scene, then compare its summary.json,
# the counters of solver_statistics.json and a thinned timeseries.csv with the
# committed gold files by numdiff (a field passes if its absolute difference
# is within ABS or its relative difference within REL). Wall times are left
# out. With LIVEBRIDGE_GOLD_UPDATE=1 the new outputs replace the golds and
# the script prints what moved.
#
# usage: compare.sh NAME LIVEBRIDGE NP MPIEXEC ABS REL GOLD_DIR WORK_DIR
#                   PRM [livebridge options...]
set -uo pipefail
name=$1 exe=$2 np=$3 mpiexec=$4 abs=$5 rel=$6 gold=$7 work=$8 prm=$9
shift 9
out=$work/output
rm -rf "$work"
mkdir -p "$work"
if [ "$np" -gt 1 ]; then
  run=("$mpiexec" -np "$np" "$exe")
else
  run=("$exe")
fi
if ! "${run[@]}" --output "$out" "$@" "$prm" >"$work/screen-output" 2>&1; then
  echo "gold $name: livebridge failed; last lines of $work/screen-output:"
  tail -5 "$work/screen-output"
  exit 1
fi

# summary.json and solver_statistics.json without wall times and rank counts
filter_json() {
  grep -v -E '"(wall_s|ranks|[a-z_]*_s|[a-z_]*_s_per_[a-z_]*)":' "$1"
}
# timeseries.csv without wall_s, about 12 rows (the first, every k-th, the last)
thin_csv() {
  awk -F, -v OFS=, '
    NR == 1 { for (i = 1; i <= NF; ++i) if ($i != "wall_s") keep[++n] = i }
    { row[NR] = $0 }
    END {
      rows = NR - 1; k = int((rows + 11) / 12); if (k < 1) k = 1
      for (r = 1; r <= NR; ++r)
        if (r == 1 || (r - 2) % k == 0 || r == NR) {
          split(row[r], f, ","); line = ""
          for (i = 1; i <= n; ++i) line = line (i > 1 ? "," : "") f[keep[i]]
          print line
        }
    }' "$1"
}
mkdir -p "$work/new"
filter_json "$out/summary.json" >"$work/new/summary.json"
thin_csv "$out/timeseries.csv" >"$work/new/timeseries.csv"
files=(summary.json timeseries.csv)
if [ -f "$out/solver_statistics.json" ]; then
  filter_json "$out/solver_statistics.json" >"$work/new/solver_statistics.json"
  files+=(solver_statistics.json)
fi

status=0
for f in "${files[@]}"; do
  if [ ! -f "$gold/$f" ]; then
    echo "gold $name: no gold file $gold/$f"
    status=1
    continue
  fi
  if ! numdiff -q -s ' \t\n,:' -a "$abs" -r "$rel" "$gold/$f" "$work/new/$f" \
       >/dev/null 2>&1; then
    echo "gold $name: $f differs from the gold (abs $abs, rel $rel):"
    numdiff -s ' \t\n,:' -a "$abs" -r "$rel" -V "$gold/$f" "$work/new/$f" \
      2>&1 | grep -E '^(##|@@|<==|==>|\+\+>|-->)' | head -20
    status=1
  fi
done
if [ "${LIVEBRIDGE_GOLD_UPDATE:-0}" = 1 ]; then
  mkdir -p "$gold"
  for f in "${files[@]}"; do cp "$work/new/$f" "$gold/$f"; done
  [ $status -eq 0 ] && echo "gold $name: unchanged" ||
    echo "gold $name: golds updated"
  exit 0
fi
[ $status -eq 0 ] && echo "gold $name: matches (abs $abs, rel $rel)"
exit $status
