#!/usr/bin/python3
"""Free energy F(t) of one or more phase-field runs, log-log.

usage: plot_energy.py RUN_DIR... [--output PNG] [--label NAME]... [--at T]...

Reads RUN_DIR/timeseries.csv (columns t_h and energy) of each run, plots F
against t on log-log axes (t = 0 is left out) and prints F at the times given
by --at (default 1e2 1e3 1e4; linear interpolation between output rows).
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import livebridge_io as lio  # noqa: E402


def read_energy(run_dir):
    try:
        series = lio.read_timeseries(run_dir, required=("t_h", "energy"))
    except lio.RunFileError as e:
        raise SystemExit(str(e))
    keep = np.isfinite(series["energy"])
    if not np.any(keep):
        raise SystemExit(f"{run_dir}: no energy column values")
    return series["t_h"][keep], series["energy"][keep]


def energy_at(t, F, when):
    if when < t[0] or when > t[-1] * (1 + 1e-12):
        return float("nan")
    return float(np.interp(when, t, F))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+", metavar="RUN_DIR")
    ap.add_argument("--output", default="energy.png", help="PNG file")
    ap.add_argument("--label", action="append", default=None,
                    help="legend entry per run (default: directory name)")
    ap.add_argument("--at", action="append", type=float, default=None,
                    help="times at which F is printed")
    ap.add_argument("--title", default="")
    args = ap.parse_args(argv)
    labels = args.label or [os.path.basename(os.path.normpath(r))
                            for r in args.runs]
    if len(labels) != len(args.runs):
        raise SystemExit("give one --label per RUN_DIR")
    times = args.at or [1e2, 1e3, 1e4]

    fig, ax = plt.subplots(figsize=(6, 4.2), dpi=100)
    print("run".ljust(28) + "".join(f"F(t={w:g})".rjust(14) for w in times))
    for run, label in zip(args.runs, labels):
        t, F = read_energy(run)
        keep = t > 0
        ax.loglog(t[keep], F[keep], label=label, lw=1.2)
        print(label.ljust(28) +
              "".join(f"{energy_at(t, F, w):14.6g}" for w in times))
    ax.set_xlabel("t")
    ax.set_ylabel("free energy F")
    if args.title:
        ax.set_title(args.title)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.output)
    print(f"wrote {args.output}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
