#!/usr/bin/python3
"""Compare R1(t) of LiveBridge runs with the paper's cylinder model, eq. (2).

    compare_ode.py RUN_DIR... [--output PNG] [--doubling-time H]
                   [--proliferation-depth UM] [--film-thickness UM]
                   [--spreading-velocity UM_PER_H]

Each RUN_DIR must hold the summary.json and timeseries.csv that livebridge
writes. For every run the script plots R1(t) and the cylinder-model line

    R1(t) = k t + R1(0),  k = alpha lambda - 2 h v_s / b,
    R1(0) = sqrt(V0 / (pi b)),  V0 = 4/3 pi R0^3,  alpha = 1 / t_d,

with R0 and b taken from the run's summary.json. The biology parameters are
not in summary.json: pass them with the flags if the runs did not use the
paper's values (the defaults). It prints one line per run with the fitted
thinning velocity (least squares on R1(t); over the first half of the run if
it ruptured, as livebridge's k_um_per_h) next to the model's.

Exit codes: 0 success, 2 bad input (missing or unreadable run files).
"""
import argparse
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

LEVEL_STYLES = {
    "ode": {"marker": "o", "size": 6.5, "hollow": True},
    "quasistatic": {"marker": "s", "size": 3.5, "hollow": False},
    "phasefield": {"marker": "^", "size": 4.5, "hollow": False},
    "other": {"marker": "D", "size": 4.0, "hollow": False},
}
SPARE_MARKERS = ("^", "v", "D", "P", "X", "<", ">", "*")


class InputError(Exception):
    pass


def read_run(directory):
    """Return (summary dict, {column: numpy array}) of one run directory."""
    if not os.path.isdir(directory):
        raise InputError("%s: no such directory" % directory)
    summary_path = os.path.join(directory, "summary.json")
    series_path = os.path.join(directory, "timeseries.csv")
    missing = [p for p in (summary_path, series_path) if not os.path.isfile(p)]
    if missing:
        raise InputError("%s: not a livebridge run directory (missing %s)" %
                         (directory, ", ".join(os.path.basename(p)
                                               for p in missing)))
    try:
        with open(summary_path, encoding="utf-8") as f:
            summary = json.load(f)
    except (OSError, ValueError) as e:
        raise InputError("%s: cannot read: %s" % (summary_path, e))
    for key in ("level", "R0_um", "b_um", "ruptured"):
        if key not in summary:
            raise InputError("%s: no key '%s'" % (summary_path, key))

    try:
        with open(series_path, newline="", encoding="utf-8") as f:
            rows = list(csv.reader(f))
    except OSError as e:
        raise InputError("%s: cannot read: %s" % (series_path, e))
    if len(rows) < 2:
        raise InputError("%s: no data rows" % series_path)
    header = [h.strip() for h in rows[0]]
    for column in ("t_h", "R1_um"):
        if column not in header:
            raise InputError("%s: no column '%s'" % (series_path, column))
    columns = {h: [] for h in header}
    for line, row in enumerate(rows[1:], start=2):
        if not row:
            continue
        if len(row) != len(header):
            raise InputError("%s:%d: %d fields, header has %d" %
                             (series_path, line, len(row), len(header)))
        for h, cell in zip(header, row):
            cell = cell.strip()
            try:
                columns[h].append(float(cell) if cell else math.nan)
            except ValueError:
                raise InputError("%s:%d: column %s: not a number: '%s'" %
                                 (series_path, line, h, cell))
    return summary, {h: np.array(v) for h, v in columns.items()}


def fitted_velocity(t, R1, summary):
    """Least-squares slope of R1(t); over the first half if it ruptured."""
    ok = np.isfinite(t) & np.isfinite(R1)
    t, R1 = t[ok], R1[ok]
    if summary.get("ruptured") and summary.get("t_rupture_h") is not None:
        half = t <= 0.5 * summary["t_rupture_h"] + 1e-9
        if np.count_nonzero(half) >= 2:
            t, R1 = t[half], R1[half]
    if len(t) < 2 or np.ptp(t) == 0:
        return math.nan
    return float(np.polyfit(t, R1, 1)[0])


def cylinder_model(R0, b, args):
    """(k, R1(0)) of the paper's eq. (2) for aggregate radius R0 and gap b."""
    alpha = 1.0 / args.doubling_time
    k = (alpha * args.proliferation_depth
         - 2.0 * args.film_thickness * args.spreading_velocity / b)
    V0 = 4.0 / 3.0 * math.pi * R0 ** 3
    return k, math.sqrt(V0 / (math.pi * b))


def run_names(directories):
    """Short, unique names: the last path component(s) of each directory."""
    parts = [os.path.normpath(os.path.abspath(d)).split(os.sep)
             for d in directories]
    for depth in range(1, max(len(p) for p in parts) + 1):
        names = [os.path.join(*p[-depth:]) for p in parts]
        if len(set(names)) == len(names):
            return names
    return [os.path.normpath(d) for d in directories]


def fmt(x, spec="%+.4f"):
    return "n/a" if x is None or not math.isfinite(x) else spec % x


def main():
    parser = argparse.ArgumentParser(
        description="Compare R1(t) of livebridge runs with the cylinder "
        "model R1 = k t + R1(0) (the paper's eq. 2).")
    parser.add_argument("runs", nargs="+", metavar="RUN_DIR",
                        help="livebridge output directories")
    parser.add_argument("--output", default="compare_ode.png", metavar="PNG",
                        help="figure to write (default: %(default)s)")
    parser.add_argument("--doubling-time", type=float, default=18.0,
                        metavar="H", help="t_d in h, alpha = 1/t_d "
                        "(default: %(default)g, the paper's)")
    parser.add_argument("--proliferation-depth", type=float, default=42.0,
                        metavar="UM", help="lambda in µm "
                        "(default: %(default)g)")
    parser.add_argument("--film-thickness", type=float, default=14.0,
                        metavar="UM", help="h in µm (default: %(default)g)")
    parser.add_argument("--spreading-velocity", type=float, default=20.0,
                        metavar="UM_PER_H", help="v_s in µm/h "
                        "(default: %(default)g)")
    args = parser.parse_args()
    for name in ("doubling_time", "proliferation_depth", "film_thickness"):
        if not getattr(args, name) > 0:
            parser.error("--%s must be > 0" % name.replace("_", "-"))

    try:
        runs = [read_run(d) for d in args.runs]
    except InputError as e:
        print("compare_ode.py: error: %s" % e, file=sys.stderr)
        return 2
    names = run_names(args.runs)

    plt.rcParams.update({
        "font.size": 10, "axes.labelsize": 11, "legend.fontsize": 8.5,
        "axes.spines.top": False, "axes.spines.right": False,
    })
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    palette = plt.rcParams["axes.prop_cycle"].by_key()["color"]

    # Runs of one geometry (R0, b) share a colour and one model line, drawn
    # over the longest of them.
    geometries = {}
    for summary, series in runs:
        key = (float(summary["R0_um"]), float(summary["b_um"]))
        t = series["t_h"]
        t_end = float(np.nanmax(t)) if np.any(np.isfinite(t)) else 0.0
        g = geometries.setdefault(
            key, {"colour": palette[len(geometries) % len(palette)],
                  "t_end": 0.0})
        g["t_end"] = max(g["t_end"], t_end)

    used_markers = {}   # (R0, b) -> markers already used
    print("%-28s %-12s %8s %10s %10s %10s %10s" %
          ("run", "level", "b_um", "k_fit", "k_summary", "k_ode", "k_fit-ode"))
    for index, (name, (summary, series)) in enumerate(zip(names, runs)):
        R0, b = float(summary["R0_um"]), float(summary["b_um"])
        level = str(summary["level"])
        t, R1 = series["t_h"], series["R1_um"]
        k_fit = fitted_velocity(t, R1, summary)
        k_summary = summary.get("k_um_per_h")
        k_summary = math.nan if k_summary is None else float(k_summary)
        k_ode, _ = cylinder_model(R0, b, args)
        print("%-28s %-12s %8.2f %10s %10s %10s %10s" %
              (name, level, b, fmt(k_fit), fmt(k_summary), fmt(k_ode),
               fmt(k_fit - k_ode, "%+.2e")))

        colour = geometries[(R0, b)]["colour"]
        ok = np.isfinite(t) & np.isfinite(R1)
        if not np.any(ok):
            continue
        # Markers only (the model line is the reference); thin them on long
        # series and stagger them so that runs of one geometry stay visible.
        n = int(np.count_nonzero(ok))
        every = max(1, n // 25)
        shown = sorted({0, n - 1} | set(range(index % every, n, every)))
        style = dict(LEVEL_STYLES.get(level, LEVEL_STYLES["other"]))
        # Several runs of one level and geometry (say, different contact
        # angles): give each further one its own marker.
        seen = used_markers.setdefault((R0, b), set())
        if style["marker"] in seen:
            style["marker"] = next(
                (m for m in SPARE_MARKERS if m not in seen), "D")
            style.update(size=5.0, hollow=False)
        seen.add(style["marker"])
        ax.plot(t[ok], R1[ok], linestyle="none", color=colour,
                marker=style["marker"], markersize=style["size"],
                markevery=shown,
                markerfacecolor="white" if style["hollow"] else colour,
                markeredgecolor=colour, markeredgewidth=1.0, zorder=3,
                label="%s (%s)" % (name, level))
        if summary.get("ruptured") and summary.get("t_rupture_h") is not None:
            t_r = float(summary["t_rupture_h"])
            ax.plot([t_r], [float(np.interp(t_r, t[ok], R1[ok]))], marker="x",
                    color=colour, markersize=8, markeredgewidth=1.8,
                    linestyle="none", zorder=5, clip_on=False)

    t_max_all = max(g["t_end"] for g in geometries.values())
    for (R0, b), g in geometries.items():
        k_ode, R1_0 = cylinder_model(R0, b, args)
        t_end = g["t_end"]
        if k_ode < 0:   # the cylinder vanishes at t = R1(0) / |k|
            t_end = min(t_end, R1_0 / -k_ode)
        tt = np.linspace(0.0, t_end, 200)
        ax.plot(tt, k_ode * tt + R1_0, linestyle="-", linewidth=1.2,
                color=g["colour"], zorder=2,
                label=(r"eq. (2): $R_0$=%g µm, $b$=%g µm, $k$=%+.3g µm/h"
                       % (R0, b, k_ode)).replace("-", "\u2212"))

    ax.set_xlabel(r"time $t$ (h)")
    ax.set_ylabel(r"mid-plane radius $R_1$ (µm)")
    ax.set_xlim(0, max(t_max_all, 1e-9) * 1.02)
    ax.set_ylim(bottom=0)
    handles, labels = ax.get_legend_handles_labels()
    if any(s.get("ruptured") for s, _ in runs):
        handles.append(plt.Line2D([], [], marker="x", color="0.3",
                                  linestyle="none", markersize=7,
                                  markeredgewidth=1.6))
        labels.append("rupture")
    ax.legend(handles, labels, frameon=False, loc="best")
    ax.set_title(r"Cylinder model: $t_d$=%g h, $\lambda$=%g µm, $h$=%g µm, "
                 r"$v_s$=%g µm/h" % (args.doubling_time,
                                     args.proliferation_depth,
                                     args.film_thickness,
                                     args.spreading_velocity),
                 fontsize=9.5)
    fig.tight_layout()
    try:
        fig.savefig(args.output, dpi=150)
    except OSError as e:
        print("compare_ode.py: error: cannot write %s: %s" % (args.output, e),
              file=sys.stderr)
        return 2
    print("wrote %s" % args.output)
    return 0


if __name__ == "__main__":
    sys.exit(main())
