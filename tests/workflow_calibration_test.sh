#!/usr/bin/env bash
# The calibration workflow (workflows/calibration/Snakefile) on two parameter
# sets (t_d = 18 h and 30 h; h = 14 um, lambda = 42 um, theta = 90 deg), one
# rupture point (R0 = 60 um, C = 0.4), one survival point (R0 = 200 um,
# C = 0.3) and the large bridge: both levels score both sets, at theta = 90
# deg the quasistatic level ruptures where the cylinder model reaches b/pi
# (within 1 % in time), the small bridge ruptures within 48 h and the large
# one survives 96 h, the ranking is complete, and the phase-field
# confirmation (2 h runs) names the quasistatic level's best set. A second
# invocation has nothing to do.
# Usage: workflow_calibration_test.sh LIVEBRIDGE SOURCE_DIR WORK_DIR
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
cfg=(--configfile "$src/tests/workflow_calibration_config.yaml"
  --config "livebridge=$exe" "out=$work/results")
snakemake -s "$src/workflows/calibration/Snakefile" -j 2 "${cfg[@]}" \
  >first.log 2>&1 || { echo "FAIL: the workflow failed"; tail -30 first.log; exit 1; }
/usr/bin/python3 - <<'PY' || exit 1
import csv, json, math
rows = list(csv.DictReader(open("results/calibration.csv")))
levels = sorted((r["level"], r["set"]) for r in rows)
assert levels == [(l, "td%d_early10_h14_lambda42_theta90" % t)
                  for l in ("ode", "quasistatic") for t in (18, 30)], levels
by = {(r["level"], r["set"]): r for r in rows}
for t in (18, 30):
    name = "td%d_early10_h14_lambda42_theta90" % t
    ode, qs = by[("ode", name)], by[("quasistatic", name)]
    t_ode, t_qs = float(ode["O1_latest_rupture_h"]), float(qs["O1_latest_rupture_h"])
    assert abs(t_qs - t_ode) <= 0.01 * t_ode, (name, t_ode, t_qs)
    assert t_qs <= 48 and qs["O1_met"] == "True", (name, t_qs)
    assert math.isinf(float(qs["O2_earliest_rupture_h"])), (name, qs)
    print("%s: rupture of R0 = 60 um at %.2f h (ode) / %.2f h (quasistatic)"
          % (name, t_ode, t_qs))
ranks = sorted(int(float(r["rank"])) for r in rows if r["level"] == "quasistatic")
assert ranks == [1, 2], ranks
best = [r["set"] for r in rows if r["level"] == "quasistatic"
        and int(float(r["rank"])) == 1][0]
confirm = json.load(open("results/confirm.json"))
assert confirm["set"] == best, (confirm["set"], best)
assert len(confirm["points"]) == 3, confirm["points"]
print("confirmed at the phase-field level:", best)
PY
snakemake -s "$src/workflows/calibration/Snakefile" -j 2 "${cfg[@]}" \
  >second.log 2>&1
grep -q "Nothing to be done" second.log ||
  { echo "FAIL: the second invocation ran jobs again"; tail second.log; exit 1; }
echo "calibration workflow test passed"
