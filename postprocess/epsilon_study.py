#!/usr/bin/python3
"""epsilon-convergence of the living-bridge scenes at the phase-field level.

Runs each scene of prm/ at several interface widths eps (the cells per 2 eps
of the scene kept, so h shrinks with eps), reads its observables from
summary.json and timeseries.csv, and prints a markdown table per scene with
the Richardson extrapolation of the three finest rows (a constant eps ratio
r, 2 for 4,2,1): observed order p = log_r(d2/d1) with d1 = x2 - x1,
d2 = x3 - x2, extrapolated value x1 - d1/(r^p - 1), error bar = the
extrapolation's distance from the finest row. A failed run
is a row with its reason; it does not stop the study.

  epsilon_study.py [--scene small_bridge|bridge|cylinder_limit|forced_rupture]...
      [--eps 4,2,1] [--set "Section/Name=value"]... [--out DIR] [--jobs N]

Every --set applies to every run (the free energy, degree, ... under study).
Writes DIR/<scene>.csv.
"""
import argparse
import concurrent.futures
import csv
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import livebridge_io as lio  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

#: scene -> (prm file, extra --set, observables: (column, summary key or
#: callable(series, summary)))
SCENES = {
    "small_bridge": (
        "prm/small_bridge.prm",
        ["Model/Stop at rupture=true", "Time/End time=13"],
        [("t_rupture_h", "t_rupture_h"), ("R1_star_um", "R1_star_um"),
         ("k_um_per_h", "k_um_per_h")]),
    "bridge": (
        "prm/bridge.prm", [],
        [("k_um_per_h", "k_um_per_h"),
         ("R1_100h_um", lambda s, m: s["R1_um"][-1])]),
    "cylinder_limit": (
        "prm/cylinder_limit.prm", [],
        [("k_um_per_h", "k_um_per_h")]),
    "forced_rupture": (
        "prm/forced_rupture.prm", [],
        [("gap_at_tearing_over_b", "gap_at_tearing_over_b"),
         ("t_rupture_h", "t_rupture_h")]),
}


def run_row(scene, eps, sets, out):
    prm, extra, observables = SCENES[scene]
    directory = os.path.join(out, "%s_eps%g" % (scene, eps))
    row = {"eps_um": eps}
    try:
        lio.run_livebridge(
            os.path.join(ROOT, prm), directory,
            extra + ["Phase field/Interface width=%g" % eps] + list(sets),
            log=directory + ".log")
        row["status"] = "ok"
    except lio.LivebridgeError as e:
        row["status"] = "failed: %s" % e
    try:
        summary = lio.read_summary(directory)
        series = lio.read_timeseries(directory, required=("t_h", "R1_um"))
    except Exception as e:  # a run that wrote nothing
        row["status"] += " (no outputs: %s)" % e
        return row
    for column, source in observables:
        value = source(series, summary) if callable(source) else \
            summary.get(source)
        row[column] = float("nan") if value is None else float(value)
    row["defect"] = float(summary.get("max_bridge_volume_defect", "nan"))
    # the same maximum over the outputs where the neck is still wider than
    # 10 eps: the trace, without the O((eps/R)^2) profile asymmetry of a
    # neck a few eps wide
    t_r = summary.get("t_rupture_h")
    wide = [abs(vb - vt) / vt for t, rn, vb, vt in zip(
        series["t_h"], series["R_neck_um"], series["V_bridge_um3"],
        series["V_tissue_um3"])
        if rn is not None and rn >= 10 * eps and vt and
        (t_r is None or t < t_r)]
    row["defect_wide_neck"] = max(wide) if wide else float("nan")
    row["wall_s"] = float(summary.get("wall_s", "nan"))
    return row


def extrapolate(values, ratio):
    """(value, error bar, order) from the three finest rows (finest first)
    at the eps ratio @p ratio, or None if they do not converge
    monotonically."""
    x1, x2, x3 = values
    d1, d2 = x2 - x1, x3 - x2
    if d1 == 0:
        return x1, 0.0, math.inf
    if d2 == 0 or d1 / d2 <= 0 or abs(d1) >= abs(d2):
        return None
    p = math.log(d2 / d1) / math.log(ratio)
    x = x1 - d1 / (ratio ** p - 1)
    return x, abs(x - x1), p


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scene", action="append", choices=list(SCENES))
    parser.add_argument("--eps", default="4,2,1",
                        help="interface widths [µm], comma separated")
    parser.add_argument("--set", action="append", default=[])
    parser.add_argument("--out", default="epsilon_study")
    parser.add_argument("--jobs", type=int, default=1)
    args = parser.parse_args()
    eps = sorted((float(e) for e in args.eps.split(",")), reverse=True)
    scenes = args.scene or list(SCENES)
    os.makedirs(args.out, exist_ok=True)
    with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
        futures = {(s, e): pool.submit(run_row, s, e, args.set, args.out)
                   for s in scenes for e in eps}
        rows = {key: f.result() for key, f in futures.items()}
    for scene in scenes:
        columns = [c for c, _ in SCENES[scene][2]]
        table = [rows[(scene, e)] for e in eps]
        with open(os.path.join(args.out, scene + ".csv"), "w",
                  newline="") as f:
            fields = ["eps_um"] + columns + ["defect", "defect_wide_neck",
                                             "wall_s", "status"]
            writer = csv.DictWriter(f, fields, extrasaction="ignore")
            writer.writeheader()
            writer.writerows(table)
        print("\n%s (%s)\n" % (scene, " ".join(args.set) or "defaults"))
        print("| eps µm | " + " | ".join(columns) +
              " | defect | defect (neck > 10 eps) | wall s |")
        print("|---" * (len(columns) + 4) + "|")
        for r in table:
            if not r["status"].startswith("ok") and columns[0] not in r:
                print("| %g | %s |" % (r["eps_um"], r["status"]))
                continue
            cells = ["%.4g" % r.get(c, float("nan")) for c in columns]
            print("| %g | %s | %.2f %% | %.2f %% | %.0f |%s" % (
                r["eps_um"], " | ".join(cells), 100 * r["defect"],
                100 * r["defect_wide_neck"], r["wall_s"],
                "" if r["status"] == "ok" else " " + r["status"]))
        ratios = [eps[i] / eps[i + 1] for i in range(len(eps) - 1)]
        if len(table) >= 3 and abs(ratios[-1] - ratios[-2]) < 1e-6:
            cells = []
            for c in columns:
                finest = [r.get(c, float("nan")) for r in table[::-1][:3]]
                result = None if any(map(math.isnan, finest)) else \
                    extrapolate(finest, ratios[-1])
                cells.append("not monotone" if result is None else
                             "%.4g ± %.2g (p = %.2f)" % result)
            print("| extrapolated | " + " | ".join(cells) + " | | | |")


if __name__ == "__main__":
    main()
