#!/usr/bin/python3
"""Stability map of the phase-field time schemes: where each one fails.

For each scheme, runs a scene with fixed steps (Initial = Minimum = Maximum
time step = dt, so no step is rejected or adapted) over a grid of dt
(log-spaced) x meshes, to the end time T (and on to the first multiple of T
with at least 200 steps: an explicit instability grows from round-off and
needs steps to show), and classifies every run:

  accurate               completed, relative error of the energy change
                         |F(T) - F_ref(T)| / |F_ref(T) - F(0)| below --threshold
  inaccurate             completed, error above the threshold (stable but
                         inaccurate)
  energy rises           completed, but F rose at some step of the run by
                         more than 1e-10 |F(0)| (solver_statistics.json)
  solver fails           exit 1 (at any time of the run): Newton did not
                         converge or diverged, or the linear solver failed
                         (summary.json: status, failure_reason)
  blows up               exit 1: explicit Euler's update diverged, or NaN

The dotted line on the implicit panels is dt = 4 kappa / (M f''_min^2),
below which a backward Euler step minimises a convex functional (PFHub 1b:
f''_min = -0.8 at c = 0.5). F_ref(T) is the bdf2 run at the smallest dt on the same mesh (so the error
is the time-discretisation error alone). A failed run is a cell of the map,
never a stop of the script. For explicit Euler the measured limit (the
largest dt that completed without a rising energy) is set against the
estimate dt_max = 2 / (M lam (f''_max + kappa lam)), lam = 24/h^2 the largest
eigenvalue of the Q1 stiffness against the mass matrix in 2D.

  stability_map.py [--scene pfhub_1b|sessile_cap]... [--decades-from 1e-3]
      [--out DIR] [--jobs N] [--threshold 0.01] [--exe LIVEBRIDGE]

Writes DIR/<scene>.csv and DIR/<scene>.png (one panel per scheme, dt on x,
the mesh on y, one colour per class) and prints a table per scene.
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

SCHEMES = ["explicit euler", "implicit", "convex splitting",
           "stabilised linear", "bdf2"]

#: scene -> prm, --sets of every run, T, meshes: (label, h [length],
#: --sets), and the explicit-limit estimate's M, kappa, f''_max
SCENES = {
    # PFHub 1b at Q1 on uniform meshes of 8^2, 16^2, 32^2 cells (h = 200/n)
    "pfhub_1b": dict(
        prm="prm/verification/pfhub_bm1b.prm",
        sets=["Phase field/Degree=1", "Phase field/Linear solver=direct",
              "Mesh/Refinement interval=0"],
        T=10.0,
        meshes=[("8x8", 25.0, ["Mesh/Min level=2", "Mesh/Max level=2"]),
                ("16x16", 12.5, ["Mesh/Min level=3", "Mesh/Max level=3"]),
                ("32x32", 6.25, ["Mesh/Min level=4", "Mesh/Max level=4"])],
        M=5.0, kappa=2.0, fpp=2 * 5.0 * 0.4 ** 2, fpp_min=-0.8),
    # a 60-degree cap of the quartic tissue energy relaxing to 90 degrees
    # (eps = 4 um, Q1, the mesh refined at the initial interface and then
    # fixed), meshes by cells across 2 eps
    "sessile_cap": dict(
        prm="prm/verification/sessile_drop.prm",
        sets=["Phase field/Free energy=tissue", "Phase field/Degree=1",
              "Phase field/Interface width=4", "Initial condition/Cap angle=60",
              "Mesh/Refinement interval=0"],
        T=0.2,
        meshes=[("2 cells/2eps", 4.0, ["Mesh/Cells per interface=2"]),
                ("4 cells/2eps", 2.0, ["Mesh/Cells per interface=4"]),
                ("8 cells/2eps", 1.0, ["Mesh/Cells per interface=8"])],
        # the estimate with M = Mobility alone (the Korteweg part K s^2 only
        # lowers the limit), kappa = 3 sigma eps/2, f''_max = 12 sigma/eps
        M=1e4, kappa=36.0, fpp=18.0),
}

CLASSES = ["accurate", "inaccurate", "energy rises", "solver fails",
           "blows up"]
COLOURS = {"accurate": "#1a9850", "inaccurate": "#fee08b",
           "energy rises": "#fc8d59", "solver fails": "#7b3294",
           "blows up": "#d73027"}


def time_steps(T, smallest, per_decade=2):
    """dt from T down to smallest, per_decade points a decade, T/dt integer."""
    n = int(round(math.log10(T / smallest) * per_decade))
    steps = sorted({int(round(10 ** (k / per_decade))) for k in range(n + 1)})
    return [T / s for s in steps]


def end_time(T, dt, min_steps=200):
    """T, or the first multiple of T with at least min_steps steps of dt: an
    instability that grows from round-off needs steps to show."""
    per_T = max(1, int(round(T / dt)))
    return T * max(1, math.ceil(min_steps / per_T))


def run_one(exe, scene, mesh, scheme, dt, out_dir):
    """One cell of the map: a dict of what the run left behind."""
    name = "%s_%s_%s_%.3e" % (scene["key"], mesh[0].replace("/", "_").replace(
        " ", ""), scheme.replace(" ", "_"), dt)
    directory = os.path.join(out_dir, "runs", name)
    sets = list(scene["sets"]) + list(mesh[2]) + [
        "Phase field/Time stepping/Scheme=" + scheme,
        "Phase field/Time stepping/Initial time step=%.17g" % dt,
        "Phase field/Time stepping/Minimum time step=%.17g" % dt,
        "Phase field/Time stepping/Maximum time step=%.17g" % dt,
        "Phase field/Time stepping/Steady state change=0",
        "Time/End time=%.17g" % (end_time(scene["T"], dt)),
        "Output/Interval=%.17g" % scene["T"]]
    row = dict(scene=scene["key"], mesh=mesh[0], h=mesh[1], scheme=scheme,
               dt=dt, status="", reason="", F0=math.nan, FT=math.nan,
               max_energy_rise=math.nan, steps=0, wall_s=math.nan)
    try:
        lio.run_livebridge(os.path.join(ROOT, scene["prm"]), directory, sets,
                           exe=exe, timeout=3600,
                           log=os.path.join(out_dir, "runs", name + ".log"))
    except lio.LivebridgeError as e:
        row["reason"] = str(e)
    try:
        summary = lio.read_summary(directory)
        series = lio.read_timeseries(directory)
        row["status"] = summary.get("status") or ""
        row["reason"] = summary.get("failure_reason") or row["reason"]
        row["steps"] = summary.get("steps") or 0
        row["wall_s"] = summary.get("wall_s") or math.nan
        row["F0"] = float(series["energy"][0])
        at_T = [k for k, t in enumerate(series["t_h"])
                if abs(t - scene["T"]) < 1e-9 * scene["T"]]
        if row["status"] == "completed" and at_T:
            row["FT"] = float(series["energy"][at_T[0]])
        stats = lio.read_solver_statistics(directory)
        row["max_energy_rise"] = float(
            stats.get("max_relative_energy_increase_per_step", math.nan))
    except lio.RunFileError as e:
        row["status"] = "failed"
        row["reason"] = row["reason"] or str(e)
    return row


def classify(row, F_ref, threshold):
    if row["status"] != "completed":
        reason = row["reason"].lower()
        # explicit Euler's phi^{n+1} is a mass solve, so its divergence is
        # the solution's; an implicit scheme's diverging Newton iteration
        # is a solver failure unless the numbers themselves broke down
        if " nan" in reason or "inf " in reason or (
                row["scheme"] == "explicit euler" and "diverged" in reason):
            return "blows up"
        return "solver fails"
    if row["max_energy_rise"] > 1e-10:
        return "energy rises"
    error = abs(row["FT"] - F_ref) / abs(F_ref - row["F0"])
    row["error"] = error
    return "accurate" if error < threshold else "inaccurate"


def read_rows(path):
    """The runs of a CSV written by this script, numbers as floats."""
    rows = []
    with open(path, encoding="utf-8") as f:
        for r in csv.DictReader(f):
            for key in ("h", "dt", "error", "max_energy_rise", "F0", "FT",
                        "wall_s"):
                r[key] = float(r[key]) if r[key] not in ("", None) else \
                    math.nan
            r["steps"] = int(float(r["steps"] or 0))
            rows.append(r)
    return rows


def convexity_limit(scene):
    """dt below which the backward Euler step minimises a convex functional
    (unique solution): 4 kappa / (M f''_min^2)."""
    if not scene.get("fpp_min"):
        return None
    return 4 * scene["kappa"] / (scene["M"] * scene["fpp_min"] ** 2)


def explicit_limit(scene, h):
    if scene["M"] is None:
        return None
    lam = 24.0 / h ** 2
    return 2.0 / (scene["M"] * lam * (scene["fpp"] + scene["kappa"] * lam))


def plot(scene, rows, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    schemes = [s for s in SCHEMES if any(r["scheme"] == s for r in rows)]
    meshes = [m[0] for m in scene["meshes"]]
    fig, axes = plt.subplots(len(schemes), 1, sharex=True,
                             figsize=(7, 1.1 + 0.55 * len(meshes) *
                                      len(schemes)))
    axes = axes if len(schemes) > 1 else [axes]
    for ax, scheme in zip(axes, schemes):
        for r in rows:
            if r["scheme"] != scheme:
                continue
            ax.scatter(r["dt"], meshes.index(r["mesh"]), s=90, marker="s",
                       color=COLOURS[r["class"]], edgecolor="k",
                       linewidth=0.4)
        convex = convexity_limit(scene)
        if convex and scheme in ("implicit", "bdf2"):
            ax.axvline(convex, color="k", ls=":", lw=1)
        if scheme == "explicit euler":
            for k, m in enumerate(scene["meshes"]):
                limit = explicit_limit(scene, m[1])
                if limit:
                    ax.plot([limit, limit], [k - 0.4, k + 0.4], "k--", lw=1)
        ax.set_xscale("log")
        ax.set_yticks(range(len(meshes)))
        ax.set_yticklabels(meshes, fontsize=8)
        ax.set_ylim(-0.6, len(meshes) - 0.4)
        ax.set_title(scheme, fontsize=9, loc="left")
    axes[-1].set_xlabel("fixed time step dt")
    handles = [plt.Line2D([], [], marker="s", ls="", color=COLOURS[c],
                          markeredgecolor="k", label=c) for c in CLASSES]
    fig.legend(handles=handles, loc="upper center", ncol=5, fontsize=7,
               frameon=False)
    fig.tight_layout(rect=(0, 0, 1, 0.96))
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scene", action="append", choices=sorted(SCENES))
    parser.add_argument("--smallest-dt", type=float, default=None,
                        help="smallest dt (default T/1e4: four decades)")
    parser.add_argument("--threshold", type=float, default=0.01)
    parser.add_argument("--out", default=os.path.join(ROOT, "output",
                                                      "stability_map"))
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--exe", default=None)
    parser.add_argument("--scheme", action="append", choices=SCHEMES)
    parser.add_argument("--from-csv", action="store_true",
                        help="classify and draw the runs of DIR/<scene>.csv "
                        "again instead of running livebridge")
    args = parser.parse_args()
    exe = None if args.from_csv else lio.find_livebridge(args.exe)
    schemes = args.scheme or SCHEMES
    os.makedirs(os.path.join(args.out, "runs"), exist_ok=True)
    for key in args.scene or ["pfhub_1b"]:
        scene = dict(SCENES[key], key=key)
        smallest = args.smallest_dt or scene["T"] / 1e4
        dts = time_steps(scene["T"], smallest)
        jobs = [(mesh, scheme, dt) for mesh in scene["meshes"]
                for scheme in schemes for dt in dts]
        if args.from_csv:
            rows = read_rows(os.path.join(args.out, key + ".csv"))
            dts = sorted({r["dt"] for r in rows}, reverse=True)
            schemes = [x for x in SCHEMES if any(r["scheme"] == x
                                                 for r in rows)]
        else:
            with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
                rows = list(pool.map(
                    lambda j: run_one(exe, scene, j[0], j[1], j[2], args.out),
                    jobs))
        for mesh in scene["meshes"]:
            ref = [r for r in rows if r["mesh"] == mesh[0] and
                   r["scheme"] == "bdf2" and r["dt"] == min(dts)]
            F_ref = ref[0]["FT"] if ref else math.nan
            for r in rows:
                if r["mesh"] == mesh[0]:
                    r["error"] = math.nan
                    r["class"] = classify(r, F_ref, args.threshold)
        path = os.path.join(args.out, key + ".csv")
        fields = ["scene", "mesh", "h", "scheme", "dt", "steps", "class",
                  "status", "reason", "error", "max_energy_rise", "F0", "FT",
                  "wall_s"]
        with open(path, "w", newline="", encoding="utf-8") as f:
            w = csv.DictWriter(f, fieldnames=fields, extrasaction="ignore")
            w.writeheader()
            w.writerows(rows)
        plot(scene, rows, os.path.join(args.out, key + ".png"))
        print("## %s (T = %g, %d runs, threshold %g): %s" % (
            key, scene["T"], len(rows), args.threshold, path))
        counts = {c: sum(r["class"] == c for r in rows) for c in CLASSES}
        print("classes: " + ", ".join("%s %d" % kv for kv in counts.items()))
        print("| mesh | scheme | " + " | ".join("%.3g" % dt for dt in dts) +
              " |")
        print("|---|---|" + "---|" * len(dts))
        short = {"accurate": "ok", "inaccurate": "inacc",
                 "energy rises": "F↑", "solver fails": "fail",
                 "blows up": "blow"}
        for mesh in scene["meshes"]:
            for scheme in schemes:
                cells = {r["dt"]: r for r in rows if r["mesh"] == mesh[0]
                         and r["scheme"] == scheme}
                print("| %s | %s | " % (mesh[0], scheme) + " | ".join(
                    short[cells[dt]["class"]] for dt in dts) + " |")
        for mesh in scene["meshes"]:
            ok = [r["dt"] for r in rows if r["mesh"] == mesh[0] and
                  r["scheme"] == "explicit euler" and
                  r["class"] in ("accurate", "inaccurate")]
            bad = [r["dt"] for r in rows if r["mesh"] == mesh[0] and
                   r["scheme"] == "explicit euler" and
                   r["class"] not in ("accurate", "inaccurate")]
            if "explicit euler" in schemes:
                limit = explicit_limit(scene, mesh[1])
                print("explicit euler, %s: stable up to dt = %s, first "
                      "unstable dt = %s, estimate %s" % (
                          mesh[0], "%.3g" % max(ok) if ok else "-",
                          "%.3g" % min(bad) if bad else "-",
                          "%.3g" % limit if limit else "-"))


if __name__ == "__main__":
    main()
