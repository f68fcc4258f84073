#!/usr/bin/python3
"""Compare R1(t) of LiveBridge runs with the paper's cylinder model, eq. (2).

    compare_ode.py RUN_DIR... [--output PNG] [--doubling-time H]
                   [--proliferation-depth UM] [--film-thickness UM]
                   [--spreading-velocity UM_PER_H]

Each RUN_DIR must hold the summary.json and timeseries.csv that livebridge
writes. For every run the script plots R1(t) and the cylinder-model line

    R1(t) = k t + R1(0),  k = alpha lambda - 2 h v_s / b,
    R1(0) = sqrt(V0 / (pi b)),  V0 = 4/3 pi R0^3,  alpha = 1 / t_d,

with R0 and b from the run's summary.json and the biology (t_d, lambda, h,
v_s and the early spreading phase, if any) from its parameters.prm; runs
without a parameters.prm get the paper's values. The flags override one
biology parameter for every run. It prints one line per run with the fitted
thinning velocity (least squares on R1(t); over the first half of the run if
it ruptured, as livebridge's k_um_per_h) next to the model's, fitted the same
way (with no early phase: k itself).

Exit codes: 0 success, 2 bad input (missing or unreadable run files).
"""
import argparse
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import livebridge_io as lio  # noqa: E402

LEVEL_STYLES = {
    "ode": {"marker": "o", "size": 6.5, "hollow": True},
    "quasistatic": {"marker": "s", "size": 3.5, "hollow": False},
    "phasefield": {"marker": "^", "size": 4.5, "hollow": False},
    "other": {"marker": "D", "size": 4.0, "hollow": False},
}
SPARE_MARKERS = ("^", "v", "D", "P", "X", "<", ">", "*")
def read_run(directory, overrides):
    """(summary, series, CylinderModel, biology from parameters.prm?) of one
    run; raises lio.RunFileError."""
    run = lio.Run(directory)
    summary, series = run.summary, run.series
    from_prm = run.has("parameters.prm")
    biology = run.biology if from_prm else lio.Biology()
    biology = biology._replace(**overrides)
    model = lio.CylinderModel(biology, summary["R0_um"], summary["b_um"])
    return summary, series, model, from_prm


def model_velocity(model, t, summary):
    """The model's k fitted as the run's: at the run's output times, over
    the same window (k itself when v_s is constant)."""
    t = t[np.isfinite(t)]
    return lio.fitted_slope(t, model.radius(t), *lio.fit_window(summary))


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
    lio.add_biology_options(
        parser, "the run's parameters.prm, else the paper's %g")
    args = parser.parse_args()
    overrides = lio.biology_options(args, parser)

    try:
        runs = [read_run(d, overrides) for d in args.runs]
    except lio.RunFileError as e:
        print("compare_ode.py: error: %s" % e, file=sys.stderr)
        return 2
    for directory, (_, _, _, from_prm) in zip(args.runs, runs):
        if not from_prm:
            print("compare_ode.py: note: %s has no parameters.prm: the "
                  "paper's biology" % directory, file=sys.stderr)
    names = run_names(args.runs)

    plt.rcParams.update({
        "font.size": 10, "axes.labelsize": 11, "legend.fontsize": 8.5,
        "axes.spines.top": False, "axes.spines.right": False,
    })
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    palette = plt.rcParams["axes.prop_cycle"].by_key()["color"]

    # Runs of one geometry and biology share a colour and one model line,
    # drawn over the longest of them.
    biologies = {model.biology for _, _, model, _ in runs}
    geometries = {}
    for summary, series, model, _ in runs:
        key = (model.R0, model.b, model.biology)
        t = series["t_h"]
        t_end = float(np.nanmax(t)) if np.any(np.isfinite(t)) else 0.0
        g = geometries.setdefault(
            key, {"colour": palette[len(geometries) % len(palette)],
                  "t_end": 0.0, "model": model})
        g["t_end"] = max(g["t_end"], t_end)

    used_markers = {}   # geometry -> markers already used
    print("%-28s %-12s %8s %10s %10s %10s %10s" %
          ("run", "level", "b_um", "k_fit", "k_summary", "k_ode", "k_fit-ode"))
    for index, (name, (summary, series, model, _)) in enumerate(
            zip(names, runs)):
        key = (model.R0, model.b, model.biology)
        level = str(summary["level"])
        t, R1 = series["t_h"], series["R1_um"]
        k_fit = lio.thinning_velocity(series, summary)
        k_summary = summary.get("k_um_per_h")
        k_summary = math.nan if k_summary is None else float(k_summary)
        k_ode = model_velocity(model, t, summary)
        print("%-28s %-12s %8.2f %10s %10s %10s %10s" %
              (name, level, model.b, fmt(k_fit), fmt(k_summary), fmt(k_ode),
               fmt(k_fit - k_ode, "%+.2e")))

        colour = geometries[key]["colour"]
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
        seen = used_markers.setdefault(key, set())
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
    for g in geometries.values():
        model = g["model"]
        t_end = g["t_end"]
        t_gone = model.rupture_time(0.0)   # the cylinder vanishes
        if t_gone is not None:
            t_end = min(t_end, t_gone)
        tt = np.linspace(0.0, t_end, 200)
        label = (r"eq. (2): $R_0$=%g µm, $b$=%g µm, $k$=%+.3g µm/h"
                 % (model.R0, model.b, model.k()))
        if len(biologies) > 1:
            label += "\n" + model.biology.describe()
        ax.plot(tt, model.radius(tt), linestyle="-", linewidth=1.2,
                color=g["colour"], zorder=2,
                label=label.replace("-", "\u2212"))

    ax.set_xlabel(r"time $t$ (h)")
    ax.set_ylabel(r"mid-plane radius $R_1$ (µm)")
    ax.set_xlim(0, max(t_max_all, 1e-9) * 1.02)
    ax.set_ylim(bottom=0)
    handles, labels = ax.get_legend_handles_labels()
    if any(run[0].get("ruptured") for run in runs):
        handles.append(plt.Line2D([], [], marker="x", color="0.3",
                                  linestyle="none", markersize=7,
                                  markeredgewidth=1.6))
        labels.append("rupture")
    ax.legend(handles, labels, frameon=False, loc="best")
    ax.set_title("Cylinder model: " + (
        biologies.pop().describe() if len(biologies) == 1
        else "the biology of each run"), fontsize=9.5)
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
