#!/usr/bin/python3
"""Run the living-bridge scenes and compare them with the paper.

    validation.py [--livebridge PATH] [--runs DIR] [--figures DIR]
                  [--jobs N] [--only PART...] [--reuse]

PART is any of: bridge, small, spreading, forced, cylinder, rupture. For each it runs
livebridge (phase-field level and, for bridge and small, also the ode and
quasistatic levels of the same prm file) into RUNS/<name>, then draws

  validation_bridge.png   R1, R2, R_film, V against t (paper's Fig. 2)
  validation_small.png    the same for the small bridge (Fig. 3)
  validation_spreading.png, validation_forced.png
  validation_cylinder.png fitted k against b, PDE and ODE (b_crit)
  (rupture: small_bridge.prm at several R0 and C for 100 h, table only)

into FIGURES and prints the figures that docs/validation.md quotes
(markdown). --reuse skips runs whose summary.json exists. Exit code 0, or 1
if a run failed, 2 on bad arguments.
"""
import argparse
import concurrent.futures
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import livebridge_io as lio  # noqa: E402

ROOT = lio.ROOT
CYLINDER_GAPS = (126, 160, 203, 240, 270, 300)
# rupture map at the paper's compression (R0 [µm], C): 100 h, stop at rupture,
# with the quartic well at eps = 4 µm (the set-up of docs/validation.md's
# table; at the scene's own eps the six runs take hours each)
RUPTURE_SETUP = ("Phase field/Free energy=tissue",
                 "Phase field/Interface width=4")
RUPTURE_CASES = ((80, 0.35), (100, 0.35), (120, 0.35), (140, 0.35),
                 (100, 0.3), (100, 0.4))


def run(exe, prm, out, sets=(), reuse=False):
    """Run one scene; return (out, ok, message)."""
    if reuse and os.path.isfile(os.path.join(out, "summary.json")):
        return out, True, "reused"
    try:
        lio.run_livebridge(os.path.join(lio.PRM_DIR, prm), out, sets,
                           exe=exe)
    except lio.LivebridgeError as e:
        return out, False, str(e)
    return out, True, ""


def read(out):
    """(summary, timeseries) of a run."""
    run = lio.Run(out)
    return run.summary, run.series


def plot_levels(runs, title, path):
    fig, axes = plt.subplots(2, 2, figsize=(10, 7))
    styles = {"ode": ("k--", "ode"), "quasistatic": ("b-.", "quasi-static"),
              "phasefield": ("r-", "phase field")}
    for level, (summary, c) in runs.items():
        style, label = styles[level]
        t = c["t_h"]
        axes[0, 0].plot(t, c["R1_um"], style, label=label)
        if level != "ode":
            # meridional curvature 1/R2: > 0 convex, < 0 concave, 0 flat
            axes[0, 1].plot(t, 1e3 / c["R2_um"], style, label=label)
        axes[1, 0].plot(t, c["R_film_bottom_um"], style, label=label)
        axes[1, 1].plot(t, c["V_bridge_um3"] / 1e6, style, label=label)
        if summary.get("ruptured"):
            for ax in axes.flat:
                ax.axvline(summary["t_rupture_h"], color=style[0], lw=0.5)
    axes[0, 1].axhline(0, color="grey", lw=0.5)
    for ax, ylabel in zip(axes.flat, ("R1 [µm]", "1/R2 [1/mm] (> 0 convex)",
                                      "R_film [µm]", "V_bridge [1e6 µm³]")):
        ax.set_xlabel("t [h]")
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
    axes[0, 0].legend()
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_panels(c, panels, title, path):
    """One panel per (y label, curves) of panels against t; a curve is
    (column, style, label), left out if the run has no such column; volumes
    (V_*) in 1e6 µm³."""
    fig, axes = plt.subplots(1, len(panels), figsize=(5 * len(panels) + 1, 4),
                             squeeze=False)
    for ax, (ylabel, curves) in zip(axes.flat, panels):
        for column, style, label in curves:
            if column not in c:
                continue
            scale = 1e-6 if column.startswith("V_") else 1.0
            ax.plot(c["t_h"], scale * c[column], style, label=label)
        ax.set_xlabel("t [h]")
        ax.set_ylabel(ylabel)
        ax.legend()
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--livebridge",
                        help="the executable (default: $LIVEBRIDGE, else "
                        "build/livebridge)")
    parser.add_argument("--runs", default=os.path.join(ROOT, "output",
                                                       "validation"))
    parser.add_argument("--figures", default=os.path.join(ROOT, "docs",
                                                          "figures"))
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--only", nargs="*",
                        choices=("bridge", "small", "spreading", "forced",
                                 "cylinder", "rupture"))
    parser.add_argument("--reuse", action="store_true")
    args = parser.parse_args()
    try:
        args.livebridge = lio.find_livebridge(args.livebridge)
    except lio.LivebridgeError as e:
        print("validation.py: %s" % e, file=sys.stderr)
        return 2
    parts = args.only or ("bridge", "small", "spreading", "forced",
                          "cylinder", "rupture")
    os.makedirs(args.figures, exist_ok=True)
    jobs = []
    for name, prm in (("bridge", "bridge.prm"), ("small", "small_bridge.prm")):
        if name in parts:
            for level in ("ode", "quasistatic", "phasefield"):
                jobs.append((prm, os.path.join(args.runs, name, level),
                             ["Model/Level=" + level]))
    if "spreading" in parts:
        jobs.append(("single_plate_spreading.prm",
                     os.path.join(args.runs, "spreading"), []))
    if "forced" in parts:
        jobs.append(("forced_rupture.prm", os.path.join(args.runs, "forced"),
                     []))
    if "cylinder" in parts:
        for b in CYLINDER_GAPS:
            jobs.append(("cylinder_limit.prm",
                         os.path.join(args.runs, "cylinder", "b%d" % b),
                         ["Geometry/Plate gap=%g" % b]))
    if "rupture" in parts:
        for R0, C in RUPTURE_CASES:
            jobs.append(("small_bridge.prm",
                         os.path.join(args.runs, "rupture",
                                      "R%d_C%.2f" % (R0, C)),
                         ["Geometry/Aggregate radius=%g" % R0,
                          "Geometry/Compression ratio=%g" % C,
                          "Geometry/Domain radius=%g" % (3 * R0 + 50),
                          "Time/End time=100", "Output/Interval=1",
                          "Model/Stop at rupture=true",
                          *RUPTURE_SETUP]))
    failed = 0
    with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
        futures = [pool.submit(run, args.livebridge, prm, out, sets,
                               args.reuse) for prm, out, sets in jobs]
        for f in concurrent.futures.as_completed(futures):
            out, ok, msg = f.result()
            print("%-60s %s" % (out, "ok" if ok else "FAILED: " + msg))
            failed += not ok
    if failed:
        return 1

    for name, title in (("bridge", "bridge.prm: R0 = 180 µm, C = 0.3"),
                        ("small", "small_bridge.prm: R0 = 80 µm, C = 0.4")):
        if name not in parts:
            continue
        runs = {level: read(os.path.join(args.runs, name, level))
                for level in ("ode", "quasistatic", "phasefield")}
        plot_levels(runs, title,
                    os.path.join(args.figures, "validation_%s.png" % name))
        print("\n### %s" % name)
        print("| level | ruptured | t_rupture [h] | R1* [µm] | k [µm/h] | "
              "R1(end) [µm] | max mass balance | wall [s] |")
        print("|---|---|---|---|---|---|---|---|")
        for level, (s, c) in runs.items():
            R1 = c["R1_um"]
            last = R1[np.isfinite(R1)][-1]
            print("| %s | %s | %s | %s | %s | %.1f | %.1e | %.1f |" % (
                level, s["ruptured"], s["t_rupture_h"],
                None if s["R1_star_um"] is None else "%.1f" % s["R1_star_um"],
                None if s["k_um_per_h"] is None else "%.3f" % s["k_um_per_h"],
                last, s["max_mass_balance_error"], s["wall_s"]))
        s, c = runs["phasefield"]
        t, Rf = c["t_h"], c["R_film_bottom_um"]
        t_stop = s["t_rupture_h"] if s.get("ruptured") else t[-1]
        v_film = lio.fitted_slope(t, Rf, t_min=5, t_max=t_stop)
        if np.isfinite(v_film):
            print("film front speed (5 h <= t <= t_rupture or end, bottom "
                  "plate): %.3f µm/h (paper: %g µm/h)" %
                  (v_film, lio.SPREADING_VELOCITY_UM_PER_H))
        R2 = c["R2_um"]
        concave = np.where(np.isfinite(R2) & (R2 < 0))[0]
        print("first R2 < 0 at t = %s h (paper: quasi-static after about "
              "%g h)" % (t[concave[0]] if len(concave) else "never",
                         lio.QUASI_STATIC_AFTER_H))
        if s.get("ruptured"):
            print("paper: R1* = %g ± %g µm; rupture only for R0 <= %g µm" %
                  (lio.R1_STAR_UM, lio.R1_STAR_SPREAD_UM,
                   lio.RUPTURE_MAX_R0_UM))

    if "spreading" in parts:
        s, c = read(os.path.join(args.runs, "spreading"))
        t = c["t_h"]
        plot_panels(c, (("radius [µm]",
                         (("R_film_bottom_um", "r-", "R_film bottom"),
                          ("r_contact_bottom_um", "b-", "r_contact"))),
                        ("volume [1e6 µm³]",
                         (("V_bridge_um3", "b-", "aggregate (phi > 1/2)"),
                          ("V_tissue_um3", "b--", "tissue (int phi)"),
                          ("V_film_um3", "r-", "film")))),
                    "single_plate_spreading.prm: R0 = 100 µm on one plate",
                    os.path.join(args.figures, "validation_spreading.png"))
        print("\n### spreading: film front speed %.3f µm/h, top film: %s, "
              "max mass balance %.1e, wall %.1f s" % (
                  lio.fitted_slope(t, c["R_film_bottom_um"], t_min=5),
                  "none" if np.all(np.isnan(c["R_film_top_um"])) else "yes",
                  s["max_mass_balance_error"], s["wall_s"]))

    if "forced" in parts:
        s, c = read(os.path.join(args.runs, "forced"))
        plot_panels(c, (("radius [µm]", (("R1_um", "r-", "R1"),
                                         ("R_neck_um", "b-", "R_neck"))),),
                    "forced_rupture.prm: plates pulled at 30 µm/h",
                    os.path.join(args.figures, "validation_forced.png"))
        print("\n### forced: ruptured %s at t = %s h, gap at tearing %s b "
              "(paper: about %g b), max mass balance %.1e, wall %.1f s" % (
                  s["ruptured"], s["t_rupture_h"],
                  s.get("gap_at_tearing_over_b"), lio.TEARING_GAP_OVER_B,
                  s["max_mass_balance_error"],
                  s["wall_s"]))

    if "cylinder" in parts:
        gaps, ks = [], []
        print("\n### cylinder limit\n| b [µm] | k PDE [µm/h] | k ODE [µm/h] |"
              " difference / (alpha lambda) | max mass balance | wall [s] |")
        print("|---|---|---|---|---|---|")
        for b in CYLINDER_GAPS:
            out = os.path.join(args.runs, "cylinder", "b%d" % b)
            s, c = read(out)
            bio = lio.Run(out).biology
            k = lio.fitted_slope(c["t_h"], c["R1_um"], t_min=1.0)
            k_ode = lio.cylinder_k(bio, b)
            growth = bio.growth_rate * bio.proliferation_depth
            gaps.append(b)
            ks.append(k)
            print("| %d | %.3f | %.3f | %+.3f | %.1e | %.1f |" % (
                b, k, k_ode, (k - k_ode) / growth,
                s["max_mass_balance_error"], s["wall_s"]))
        b_crit_ode = lio.critical_gap(bio)
        # k is linear in 1/b: k = A - B / b, so b_crit = B / A
        A, minus_B = np.polyfit(1 / np.array(gaps), np.array(ks), 1)[::-1]
        b_crit = -minus_B / A
        print("b_crit: PDE %.1f µm (fit k = %.3f - %.1f / b), ODE %.1f µm, "
              "difference %+.1f %%" % (b_crit, A, -minus_B, b_crit_ode,
                                       100 * (b_crit / b_crit_ode - 1)))
        fig, ax = plt.subplots(figsize=(6, 4))
        bb = np.linspace(100, 320, 200)
        ax.plot(bb, lio.cylinder_k(bio, bb), "k--", label="ODE")
        ax.plot(gaps, ks, "r^", label="phase field (fit of R1(t))")
        ax.plot(bb, A + minus_B / bb, "r:", lw=0.8)
        ax.axhline(0, color="grey", lw=0.5)
        ax.axvline(b_crit_ode, color="k", lw=0.5)
        ax.set_xlabel("b [µm]")
        ax.set_ylabel("k [µm/h]")
        ax.legend()
        ax.set_title("cylinder_limit.prm: k = alpha lambda - 2 h v_s / b")
        fig.tight_layout()
        fig.savefig(os.path.join(args.figures, "validation_cylinder.png"),
                    dpi=110)
        plt.close(fig)
    if "rupture" in parts:
        print("\n### rupture within 100 h\n| R0 [µm] | C | b [µm] | k ODE "
              "[µm/h] | ruptured | t_rupture [h] | R1* [µm] | wall [s] |")
        print("|---|---|---|---|---|---|---|---|")
        for R0, C in RUPTURE_CASES:
            out = os.path.join(args.runs, "rupture", "R%d_C%.2f" % (R0, C))
            if not os.path.isfile(os.path.join(out, "summary.json")):
                print("| %d | %.2f | – | – | not run | | | |" % (R0, C))
                continue
            rupture_run = lio.Run(out)
            s = rupture_run.summary
            print("| %d | %.2f | %.0f | %.3f | %s | %s | %s | %.0f |" % (
                R0, C, s["b_um"], rupture_run.model.k(), s["ruptured"],
                s["t_rupture_h"],
                None if s["R1_star_um"] is None else "%.1f" % s["R1_star_um"],
                s["wall_s"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
