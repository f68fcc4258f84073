#!/usr/bin/python3
"""Tables and the figure of the stability workflow.

    diagram.py merge --output LEVEL.csv RUN/done.json...
    diagram.py plot --output PNG [--contact-angle DEG] [--end-time H] LEVEL.csv...

merge: one row per run (R0_um, C, b_um, ruptured, t_rupture_h, R1_star_um,
k_um_per_h, wall_s, level), the columns of postprocess/stability_diagram.py's
--csv. plot: every level's points in the (R0, C) plane (filled: ruptured
within the end time, open: survived), the cylinder model's line k = 0
(b = b_crit, from the runs' own biology in parameters.prm) and the paper's
observation (at C = 0.3-0.4 bridges of R0 <= 100 um ruptured within one to
two days, those of R0 >= 160 um survived 96 h).
"""
import argparse
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "..",
                                "postprocess"))
import livebridge_io as lio  # noqa: E402

FIELDS = ("level", "R0_um", "C", "b_um", "ruptured", "t_rupture_h",
          "R1_star_um", "k_um_per_h", "wall_s", "directory")
MARKERS = {"ode": ("s", "tab:gray"), "quasistatic": ("o", "tab:blue"),
           "phasefield": ("D", "tab:red")}


def merge(args):
    rows = []
    for done in args.runs:
        with open(done, encoding="utf-8") as f:
            s = json.load(f)
        rows.append({"level": s["level"], "R0_um": s["R0_um"], "C": s["C"],
                     "b_um": s["b_um"], "ruptured": s["ruptured"],
                     "t_rupture_h": s.get("t_rupture_h"),
                     "R1_star_um": s.get("R1_star_um"),
                     "k_um_per_h": s.get("k_um_per_h"),
                     "wall_s": s.get("wall_s"),
                     "directory": os.path.dirname(done)})
    rows.sort(key=lambda r: (r["C"], r["R0_um"]))
    with open(args.output, "w", newline="", encoding="utf-8") as f:
        w = csv.DictWriter(f, fieldnames=FIELDS)
        w.writeheader()
        for r in rows:
            w.writerow({k: "" if r[k] is None else r[k] for k in FIELDS})
    print("wrote %s (%d runs)" % (args.output, len(rows)))


def plot(args):
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    biology = None
    R0s = [40.0, 210.0]
    n = len(args.tables)
    for i, table in enumerate(args.tables):
        with open(table, newline="", encoding="utf-8") as f:
            rows = list(csv.DictReader(f))
        if not rows:
            continue
        level = rows[0]["level"]
        R0s += [float(r["R0_um"]) for r in rows]
        marker, colour = MARKERS.get(level, ("^", "k"))
        if biology is None:
            biology = lio.Biology.from_parameters(lio.read_parameters(
                os.path.join(rows[0]["directory"], "parameters.prm")))
        # side by side at each point, one level after the other
        shift = (i - (n - 1) / 2) * 2.5
        for ruptured in (True, False):
            sel = [r for r in rows if (r["ruptured"] == "True") == ruptured]
            ax.scatter([float(r["R0_um"]) + shift for r in sel],
                       [float(r["C"]) for r in sel], marker=marker, s=40,
                       facecolors=colour if ruptured else "none",
                       edgecolors=colour,
                       label="%s: %s" % (level, "ruptured" if ruptured
                                         else "survived %g h" % args.end_time))
    if biology is not None:
        C = np.linspace(0.05, 0.65, 100)
        ax.plot(lio.critical_aggregate_radius(biology, C), C, "k--",
                label="cylinder model k = 0 (b = b_crit)")
    ax.add_patch(plt.Rectangle((50, 0.3), 50, 0.1, color="tab:orange",
                               alpha=0.25, label="paper: ruptured"))
    ax.add_patch(plt.Rectangle((160, 0.3), 40, 0.1, color="tab:green",
                               alpha=0.15, label="paper: survived"))
    ax.set_xlim(min(R0s) - 15, max(R0s) + 15)
    ax.set_ylim(0.0, 0.7)
    ax.set_xlabel("aggregate radius R0 [µm]")
    ax.set_ylabel("compression ratio C")
    ax.set_title("Living bridges: rupture within %g h (θ = %g°)" %
                 (args.end_time, args.contact_angle))
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    fig.tight_layout()
    fig.savefig(args.output, dpi=150, bbox_inches="tight")
    print("wrote %s" % args.output)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    m = sub.add_parser("merge")
    m.add_argument("--output", required=True)
    m.add_argument("runs", nargs="+")
    p = sub.add_parser("plot")
    p.add_argument("--output", required=True)
    p.add_argument("--contact-angle", type=float, default=90.0)
    p.add_argument("--end-time", type=float, default=96.0)
    p.add_argument("tables", nargs="+")
    args = parser.parse_args()
    merge(args) if args.command == "merge" else plot(args)
    return 0


if __name__ == "__main__":
    sys.exit(main())
