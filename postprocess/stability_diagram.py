#!/usr/bin/python3
"""Stability diagram of living capillary bridges in the (R0, C) plane.

    stability_diagram.py [--livebridge PATH] [--prm FILE] [--n-R0 N] [--n-C N]
                         [--contact-angle DEG] [--end-time H] [--jobs N]
                         [--output PNG] [--csv FILE] [--from-csv FILE]

Draws, for R0 = 40-250 µm and C = 0.1-0.6,
  * the cylinder model's stability line k = 0, i.e. b = 2 R0 (1 - C) = b_crit,
    R0 = h v_s / (alpha lambda (1 - C)), alpha = 1 / t_d (the paper's eq. 2);
  * the quasi-static level's rupture map: livebridge is run once per grid
    point (Model/Level = quasistatic, in a temporary directory, --jobs runs at
    a time) and summary.json's "ruptured" and t_rupture_h are plotted;
  * the paper's observation: at C = 0.3-0.4 bridges ruptured only for
    R0 <= 100 µm (R0 = 50-200 µm were tried).

The biology flags set both the model line and the runs (--set Biology/...),
so that the two always use the same parameters. --csv saves the grid results,
--from-csv redraws a saved grid without running livebridge.

Exit codes: 0 success (grid points whose run failed are marked in the plot),
1 every run failed, 2 bad input (livebridge or the parameter file not found,
bad flags, or livebridge rejected the input of every point).
"""
import argparse
import concurrent.futures
import csv
import os
import sys
import tempfile
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Rectangle  # noqa: E402

import livebridge_io as lio  # noqa: E402

R0_RANGE = (40.0, 250.0)
C_RANGE = (0.1, 0.6)
CSV_FIELDS = ("R0_um", "C", "b_um", "status", "ruptured", "t_rupture_h",
              "R1_star_um", "k_um_per_h", "wall_s", "message")


def run_point(args, R0, C, workdir):
    """Run livebridge at (R0, C); return one result row (a dict)."""
    out = os.path.join(workdir, "R0_%g_C_%g" % (R0, C))
    sets = {
        "Model/Level": "quasistatic",
        "Geometry/Aggregate radius": "%.10g" % R0,
        "Geometry/Compression ratio": "%.10g" % C,
        "Geometry/Plate gap": "0",
        "Mechanics/Contact angle": "%.10g" % args.contact_angle,
        "Time/End time": "%.10g" % args.end_time,
    }
    sets.update(args.biology_sets)
    row = {"R0_um": R0, "C": C, "b_um": 2 * R0 * (1 - C), "status": "failed",
           "ruptured": "", "t_rupture_h": "", "R1_star_um": "",
           "k_um_per_h": "", "wall_s": "", "message": ""}
    start = time.time()
    try:
        lio.run_livebridge(args.prm, out, sets, exe=args.livebridge,
                           timeout=args.timeout)
        summary = lio.read_summary(out)
    except (lio.LivebridgeError, lio.RunFileError) as e:
        row["message"] = str(e)
        return row
    finally:
        row["wall_s"] = "%.2f" % (time.time() - start)
    row["status"] = "ok"
    row["b_um"] = float(summary.get("b_um", row["b_um"]))
    row["ruptured"] = bool(summary.get("ruptured"))
    for key in ("t_rupture_h", "R1_star_um", "k_um_per_h"):
        value = summary.get(key)
        row[key] = "" if value is None else float(value)
    return row


def run_grid(args):
    R0s = np.linspace(R0_RANGE[0], R0_RANGE[1], args.n_R0)
    Cs = np.linspace(C_RANGE[0], C_RANGE[1], args.n_C)
    points = [(float(R0), float(C)) for C in Cs for R0 in R0s]
    rows = []
    print("running %d quasistatic points, %d at a time ..." %
          (len(points), args.jobs), file=sys.stderr)
    with tempfile.TemporaryDirectory(prefix="livebridge_stability_") as work:
        with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
            futures = {pool.submit(run_point, args, R0, C, work): (R0, C)
                       for R0, C in points}
            for n, future in enumerate(
                    concurrent.futures.as_completed(futures), start=1):
                row = future.result()
                rows.append(row)
                print("  [%2d/%d] R0 = %5.1f µm, C = %.2f: %s" %
                      (n, len(points), row["R0_um"], row["C"],
                       describe(row)), file=sys.stderr)
    rows.sort(key=lambda r: (r["C"], r["R0_um"]))
    return rows


def describe(row):
    if row["status"] != "ok":
        return "FAILED (%s)" % row["message"]
    if row["ruptured"]:
        return "ruptured at t = %.1f h" % row["t_rupture_h"]
    return "no rupture"


def read_csv(path):
    rows = []
    with open(path, newline="", encoding="utf-8") as f:
        for r in csv.DictReader(f):
            row = dict(r)
            for key in ("R0_um", "C", "b_um"):
                row[key] = float(row[key])
            row["ruptured"] = row["ruptured"] == "True"
            for key in ("t_rupture_h", "R1_star_um", "k_um_per_h"):
                row[key] = float(row[key]) if row[key] else ""
            rows.append(row)
    return rows


def write_csv(path, rows):
    with open(path, "w", newline="", encoding="utf-8") as f:
        writer = csv.DictWriter(f, fieldnames=CSV_FIELDS)
        writer.writeheader()
        for row in rows:
            writer.writerow({k: row[k] for k in CSV_FIELDS})


def print_table(rows, args):
    b_crit = lio.critical_gap(args.biology)
    print("quasistatic rupture map (contact angle %g°, end time %g h); "
          "b_crit = %.1f µm" % (args.contact_angle, args.end_time, b_crit))
    print("%8s %6s %8s %10s %12s %12s %12s  %s" %
          ("R0_um", "C", "b_um", "k_ode", "k_um_per_h", "t_rupture_h",
           "R1_star_um", "result"))

    def num(x, spec):
        return "-" if x == "" or x is None else spec % x

    for r in rows:
        k_ode = lio.cylinder_k(args.biology, r["b_um"])
        result = ("FAILED" if r["status"] != "ok" else
                  "rupture" if r["ruptured"] else "no rupture")
        print("%8.1f %6.2f %8.1f %+10.3f %12s %12s %12s  %s" %
              (r["R0_um"], r["C"], r["b_um"], k_ode,
               num(r["k_um_per_h"], "%+.3f"), num(r["t_rupture_h"], "%.1f"),
               num(r["R1_star_um"], "%.1f"), result))
    n_ok = sum(r["status"] == "ok" for r in rows)
    n_rupt = sum(r["status"] == "ok" and r["ruptured"] for r in rows)
    print("%d points: %d ruptured, %d did not, %d failed" %
          (len(rows), n_rupt, n_ok - n_rupt, len(rows) - n_ok))


def plot(rows, args):
    plt.rcParams.update({
        "font.size": 10, "axes.labelsize": 11, "legend.fontsize": 8.5,
    })
    fig, ax = plt.subplots(figsize=(6.8, 5.6))
    xlim = (R0_RANGE[0] - 8, R0_RANGE[1] + 8)
    ylim = (C_RANGE[0] - 0.03, C_RANGE[1] + 0.03)

    # Cylinder model: k = 0 on R0 = h v_s / (alpha lambda (1 - C)); shade
    # the thinning side k < 0.
    b_crit = lio.critical_gap(args.biology)
    C_line = np.linspace(ylim[0], ylim[1], 400)
    R0_line = b_crit / (2 * (1 - C_line))
    ax.fill_betweenx(C_line, xlim[0], np.clip(R0_line, xlim[0], xlim[1]),
                     color="0.92", zorder=0, linewidth=0)
    ax.plot(R0_line, C_line, color="k", linewidth=1.5, zorder=2,
            label=r"cylinder model $k=0$: $R_0 = h v_s/(\alpha\lambda(1-C))$"
                  "\n" r"($b = b_\mathrm{crit}$ = %.0f µm)" % b_crit)
    ax.text(48, 0.135, r"$k<0$: thinning", fontsize=9, color="0.35",
            zorder=2)
    ax.text(252, 0.135, r"$k>0$: growing", fontsize=9, color="0.35",
            ha="right", zorder=2)

    # The paper's observation (Table S1): C = 0.3-0.4, R0 = 50-200 µm tried,
    # rupture only for R0 <= 100 µm.
    R0_low, R0_high = lio.AGGREGATE_RADIUS_RANGE_UM
    R0_max = lio.RUPTURE_MAX_R0_UM
    C_low, C_high = lio.COMPRESSION_RATIO_RANGE
    C_text = r"experiments, $C$ ≈ %g–%g: " % (C_low, C_high)
    ax.add_patch(Rectangle((R0_low, C_low), R0_max - R0_low, C_high - C_low,
                           facecolor="none", edgecolor="tab:red",
                           hatch="////", linewidth=1.0, alpha=0.7, zorder=1,
                           label=C_text + r"rupture ($R_0 \leq %g$ µm)"
                           % R0_max))
    ax.add_patch(Rectangle((R0_max, C_low), R0_high - R0_max, C_high - C_low,
                           facecolor="none", edgecolor="tab:blue",
                           hatch="\\\\\\\\", linewidth=1.0, alpha=0.5,
                           zorder=1, label=C_text + r"no rupture ($R_0 > %g$ "
                           "µm)" % R0_max))

    ok = [r for r in rows if r["status"] == "ok"]
    rupt = [r for r in ok if r["ruptured"]]
    stable = [r for r in ok if not r["ruptured"]]
    failed = [r for r in rows if r["status"] != "ok"]
    if rupt:
        t_r = np.array([r["t_rupture_h"] for r in rupt])
        sc = ax.scatter([r["R0_um"] for r in rupt], [r["C"] for r in rupt],
                        c=t_r, cmap="plasma", vmin=0, vmax=args.end_time,
                        s=55, edgecolors="k", linewidths=0.6, zorder=4,
                        label="quasistatic: ruptures")
        bar = fig.colorbar(sc, ax=ax, pad=0.02)
        bar.set_label(r"rupture time $t_\mathrm{rupture}$ (h)")
    if stable:
        ax.scatter([r["R0_um"] for r in stable], [r["C"] for r in stable],
                   s=55, facecolors="white", edgecolors="k", linewidths=1.0,
                   zorder=4, label="quasistatic: no rupture in %g h"
                   % args.end_time)
    if failed:
        ax.scatter([r["R0_um"] for r in failed], [r["C"] for r in failed],
                   s=45, marker="x", color="tab:gray", zorder=4,
                   label="quasistatic: run failed")

    ax.set_xlim(*xlim)
    ax.set_ylim(*ylim)
    ax.set_xlabel(r"aggregate radius $R_0$ (µm)")
    ax.set_ylabel(r"compression ratio $C = 1 - b/2R_0$")
    ax.set_title(r"Bridge stability: $\theta$ = %g°, $t_d$ = %g h, "
                 r"$\lambda$ = %g µm, $h$ = %g µm, $v_s$ = %g µm/h"
                 % (args.contact_angle, args.biology.doubling_time,
                    args.biology.proliferation_depth,
                    args.biology.film_thickness,
                    args.biology.spreading_velocity), fontsize=9)
    handles, labels = ax.get_legend_handles_labels()
    if rupt:   # a legend marker in the middle of the colour map
        handles[labels.index("quasistatic: ruptures")] = plt.Line2D(
            [], [], linestyle="none", marker="o", markersize=7.5,
            markerfacecolor=plt.get_cmap("plasma")(0.5),
            markeredgecolor="k", markeredgewidth=0.6)
    ax.legend(handles, labels, loc="upper center", ncol=2, frameon=False,
              bbox_to_anchor=(0.5, -0.13), columnspacing=1.2)
    fig.tight_layout()
    fig.savefig(args.output, dpi=150)


def main():
    parser = argparse.ArgumentParser(
        description="Rupture map of the quasistatic level in the (R0, C) "
        "plane with the cylinder model's stability line and the paper's "
        "observation.")
    parser.add_argument("--livebridge",
                        help="the executable (default: $LIVEBRIDGE, else "
                        "../build/livebridge next to this script)")
    parser.add_argument("--prm",
                        default=os.path.join(lio.PRM_DIR, "bridge.prm"),
                        help="scene parameter file (default: prm/bridge.prm)")
    for flag, default, axis in (("--n-R0", 8, "R0 = %g-%g µm" % R0_RANGE),
                                ("--n-C", 6, "C = %g-%g" % C_RANGE)):
        parser.add_argument(flag, type=int, default=default, metavar="N",
                            help="grid points in %s (default: %%(default)s)"
                            % axis)
    parser.add_argument("--contact-angle", type=float, default=90.0,
                        metavar="DEG", help="Mechanics/Contact angle "
                        "(default: %(default)g)")
    parser.add_argument("--end-time", type=float, default=100.0, metavar="H",
                        help="Time/End time in h (default: %(default)g)")
    lio.add_biology_options(parser, "the paper's %g")
    parser.add_argument("--jobs", type=int, default=2, metavar="N",
                        help="livebridge runs at a time (default: "
                        "%(default)s)")
    parser.add_argument("--timeout", type=float, default=600.0, metavar="S",
                        help="seconds per run before it counts as failed "
                        "(default: %(default)g)")
    parser.add_argument("--output", default="stability_diagram.png",
                        metavar="PNG", help="figure (default: %(default)s)")
    parser.add_argument("--csv", metavar="FILE",
                        help="also write the grid results to FILE")
    parser.add_argument("--from-csv", metavar="FILE",
                        help="plot a grid saved with --csv, run nothing")
    args = parser.parse_args()
    if args.n_R0 < 1 or args.n_C < 1 or args.jobs < 1:
        parser.error("--n-R0, --n-C and --jobs must be >= 1")
    if not args.end_time > 0:
        parser.error("--end-time must be > 0")
    given = lio.biology_options(args, parser)
    args.biology = lio.Biology()._replace(**given)
    # the runs get the biology options, so that they and the model line
    # always use the same parameters
    args.biology_sets = args.biology.sets(
        [field for _, field, _, _ in lio.BIOLOGY_OPTIONS])

    if args.from_csv:
        try:
            rows = read_csv(args.from_csv)
        except (OSError, KeyError, ValueError) as e:
            print("stability_diagram.py: error: cannot read %s: %s" %
                  (args.from_csv, e), file=sys.stderr)
            return 2
    else:
        args.prm = os.path.abspath(args.prm)
        try:
            args.livebridge = lio.find_livebridge(args.livebridge)
        except lio.LivebridgeError as e:
            print("stability_diagram.py: error: %s" % e, file=sys.stderr)
            return 2
        if not os.path.isfile(args.prm):
            print("stability_diagram.py: error: no parameter file %s" %
                  args.prm, file=sys.stderr)
            return 2
        rows = run_grid(args)
        if all(r["status"] != "ok" for r in rows):
            print_table(rows, args)
            print("stability_diagram.py: error: every run failed, e.g. %s" %
                  rows[0]["message"], file=sys.stderr)
            bad_input = all(r["message"].startswith("exit 2:") for r in rows)
            return 2 if bad_input else 1

    print_table(rows, args)
    if args.csv:
        write_csv(args.csv, rows)
        print("wrote %s" % args.csv)
    try:
        plot(rows, args)
    except OSError as e:
        print("stability_diagram.py: error: cannot write %s: %s" %
              (args.output, e), file=sys.stderr)
        return 2
    print("wrote %s" % args.output)
    return 0


if __name__ == "__main__":
    sys.exit(main())
