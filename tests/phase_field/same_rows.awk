# Compare two timeseries.csv pasted side by side (paste -d,): the columns
# named in `names` (space separated) must agree to `tol` relative (absolute
# below 1) in every row; at least `min_rows` rows, the last at t_h >= `t_end`.
# Usage: paste -d, A.csv B.csv | awk -F, -v names="t_h R1_um" -v tol=1e-6 \
#          -v min_rows=2 -v t_end=0 -f same_rows.awk
NR == 1 {
  n = NF / 2
  split(names, wanted, " ")
  for (k in wanted) {
    for (i = 1; i <= n; ++i) if ($i == wanted[k]) cols[k] = i
    if (!(k in cols)) { print "FAIL: no column " wanted[k]; bad = 1 }
  }
  next
}
{
  for (k in cols) {
    i = cols[k]; a = $i; b = $(i + n)
    if (a == "" && b == "") continue
    d = a - b; if (d < 0) d = -d
    s = (a < 0 ? -a : a); if (s < 1) s = 1
    if (d > tol * s) { printf "FAIL row %d %s: %s vs %s\n", NR, wanted[k], a, b; bad = 1 }
  }
  rows++; t = $1
}
END {
  if (rows < min_rows || t < t_end * (1 - 1e-9)) { print "FAIL: the series ends early"; bad = 1 }
  if (bad) exit 1
  printf "ok   %d rows agree between the runs\n", rows
}
