#!/usr/bin/python3
"""The calibration study's steps (workflows/calibration/Snakefile).

    calibrate.py --config YAML --root DIR --out DIR screen --output CSV
    calibrate.py ... quasistatic --set-name NAME --output JSON
    calibrate.py ... report --screen CSV --output CSV QUASISTATIC_JSON...
    calibrate.py ... confirm --calibration CSV [--jobs N] --output JSON

The observations (the paper; postprocess/livebridge_io.py holds the numbers):
  O1 bridges of R0 <= 100 um at C = 0.3-0.4 rupture within 48 h;
  O2 bridges of R0 >= 160 um survive beyond 96 h;
  O3 R1 two hours before rupture is R1* = 55 +- 11 um;
  O4 R2 of the large bridge (R0 = 180 um, C = 0.3) changes sign within 48 h;
  O5 R1 and V of the large bridge are steady after 50 h (within 5 %
     between 50 h and 96 h).
The points are the config's rupture_points, survival_points and
large_bridge. A level that cannot predict an observation reports it as not
resolved (the cylinder has no R2; its R1* is b/pi by construction).
"""
import argparse
import csv
import itertools
import json
import math
import os
import sys

import numpy as np

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..",
                                    ".."))
sys.path.insert(0, os.path.join(ROOT, "postprocess"))
import livebridge_io as lio  # noqa: E402

KEYS = ("doubling_time_h", "early_phase_h", "film_thickness_um",
        "proliferation_depth_um", "contact_angle_deg")
RUPTURE_BY_H = 48.0
SURVIVE_BEYOND_H = 96.0
STEADY_TOLERANCE = 0.05


def read_config(path):
    import yaml
    with open(path) as f:
        return yaml.safe_load(f)


def parameter_sets(config):
    grid = config["sets"]
    for values in itertools.product(*(grid[k] for k in KEYS)):
        name = "td%g_early%g_h%g_lambda%g_theta%g" % values
        yield name, dict(zip(KEYS, values))


def biology_of(values):
    return lio.Biology(
        doubling_time=values["doubling_time_h"],
        proliferation_depth=values["proliferation_depth_um"],
        film_thickness=values["film_thickness_um"],
        spreading_velocity=lio.SPREADING_VELOCITY_UM_PER_H,
        early_spreading_velocity=lio.EARLY_SPREADING_VELOCITY_UM_PER_H,
        early_phase_duration=values["early_phase_h"])


def gap(R0, C):
    return 2 * R0 * (1 - C)


# ---------------------------------------------------------------------------
# The observations from per-point results


def observe(points, config):
    """Residuals and verdicts of O1-O5 from the results of one set at one
    level: points = {"R0,C": {ruptured, t_rupture_h, R1_star_um}, "large":
    {t_h, R1_um, V_um3, R2_um} or None}."""
    def key(p):
        return "%g,%g" % tuple(p)
    out = {}
    rup = [points[key(p)] for p in config["rupture_points"]]
    times = [r["t_rupture_h"] if r["ruptured"] else math.inf for r in rup]
    out["O1_latest_rupture_h"] = max(times)
    out["O1_met"] = max(times) <= RUPTURE_BY_H
    surv = [points[key(p)] for p in config["survival_points"]]
    times = [r["t_rupture_h"] if r["ruptured"] else math.inf for r in surv]
    out["O2_earliest_rupture_h"] = min(times)
    out["O2_met"] = min(times) > SURVIVE_BEYOND_H
    stars = [r["R1_star_um"] for r in rup + surv
             if r["ruptured"] and r["R1_star_um"] is not None]
    if stars and points.get("R1_star_resolved", True):
        mean = float(np.mean(stars))
        out["O3_R1_star_um"] = mean
        out["O3_met"] = abs(mean - lio.R1_STAR_UM) <= lio.R1_STAR_SPREAD_UM
    else:
        out["O3_R1_star_um"] = None
        out["O3_met"] = None
    large = points.get("large")
    if large is None:
        out.update(O4_R2_sign_change_h=None, O4_met=None, O5_R1_drop_um=None,
                   O5_R1_change=None, O5_V_change=None, O5_met=None)
    else:
        t = np.asarray(large["t_h"])
        R2 = np.asarray(large["R2_um"], float) if large.get("R2_um") \
            is not None else None
        if R2 is not None and np.any(np.isfinite(R2)):
            flips = np.where(np.isfinite(R2) & (np.sign(R2) !=
                                                np.sign(R2[0])))[0]
            out["O4_R2_sign_change_h"] = float(t[flips[0]]) if len(flips) \
                else None
            out["O4_met"] = bool(len(flips)) and t[flips[0]] <= 48.0
        else:
            out["O4_R2_sign_change_h"] = None
            out["O4_met"] = None
        # the dynamic phase thins the bridge: R1 at 50 h below R1 at 1 h
        # (after a phase-field run's first relaxation)
        R1 = np.asarray(large["R1_um"], float)
        if t[-1] >= lio.QUASI_STATIC_AFTER_H:
            out["O5_R1_drop_um"] = float(np.interp(1.0, t, R1) - np.interp(
                lio.QUASI_STATIC_AFTER_H, t, R1))
        else:
            out["O5_R1_drop_um"] = None
        changes = []
        for column in ("R1_um", "V_um3"):
            y = np.asarray(large[column], float)
            if t[-1] < SURVIVE_BEYOND_H * (1 - 1e-9) or not np.all(
                    np.isfinite(y)):
                changes.append(math.inf)  # ruptured or ended early
                continue
            y50 = np.interp(lio.QUASI_STATIC_AFTER_H, t, y)
            changes.append(abs(y[-1] - y50) / abs(y50))
        out["O5_R1_change"], out["O5_V_change"] = changes
        out["O5_met"] = max(changes) <= STEADY_TOLERANCE and \
            (out["O5_R1_drop_um"] or 0) > 0
    verdicts = [out[k] for k in ("O1_met", "O2_met", "O3_met", "O4_met",
                                 "O5_met")]
    out["met"] = sum(1 for v in verdicts if v)
    out["resolved"] = sum(1 for v in verdicts if v is not None)
    return out


# ---------------------------------------------------------------------------
# Steps


def screen(config, args):
    """Every set at the ode level: the cylinder model with rupture at
    R1 = b/pi (the Plateau-Rayleigh limit of a cylinder of length b)."""
    rows = screen_rows(config)
    write_rows(args.output, rows)
    print("screen: %d sets at the ode level -> %s" % (len(rows), args.output))


def screen_rows(config):
    rows = []
    for name, values in parameter_sets(config):
        bio = biology_of(values)
        points = {}
        for p in config["rupture_points"] + config["survival_points"]:
            R0, C = p
            b = gap(R0, C)
            model = lio.CylinderModel(bio, R0, b)
            t = model.rupture_time(b / math.pi)
            ruptured = t is not None and t <= config["end_time_h"]
            points["%g,%g" % (R0, C)] = {
                "ruptured": ruptured, "t_rupture_h": t if ruptured else None,
                "R1_star_um": float(model.radius(max(t - 2.0, 0)))
                if ruptured else None}
        R0, C = config["large_bridge"]
        b = gap(R0, C)
        model = lio.CylinderModel(bio, R0, b)
        t = np.linspace(0, config["end_time_h"], 97)
        R1 = np.maximum(model.radius(t), 0)
        points["large"] = {"t_h": t, "R1_um": R1, "V_um3": math.pi * R1**2 * b,
                           "R2_um": None}
        rows.append(dict(set=name, level="ode", **values,
                         **observe(points, config)))
    return rows


def run_point(config, args, values, R0, C, directory, level="quasistatic",
              extra=(), np_=1, end_time=None):
    bio = biology_of(values)
    sets = dict(bio.sets())
    sets.update({"Model/Level": level,
                 "Geometry/Aggregate radius": "%g" % R0,
                 "Geometry/Compression ratio": "%g" % C,
                 "Geometry/Plate gap": "0",
                 "Mechanics/Contact angle": "%g" % values["contact_angle_deg"],
                 "Time/End time": "%g" % (end_time or config["end_time_h"])})
    sets = ["%s=%s" % kv for kv in sets.items()] + list(extra)
    os.makedirs(os.path.dirname(os.path.abspath(directory)), exist_ok=True)
    lio.run_livebridge(os.path.join(args.root, config["prm"]), directory,
                       sets=sets, np=np_,
                       exe=os.path.join(args.root, config["livebridge"]),
                       log=directory + ".log" if level == "phasefield"
                       else None)
    run = lio.Run(directory)
    s = run.summary
    return run, {"ruptured": bool(s["ruptured"]),
                 "t_rupture_h": s.get("t_rupture_h"),
                 "R1_star_um": s.get("R1_star_um")}


def large_trace(run):
    s = run.series
    return {"t_h": list(map(float, s["t_h"])),
            "R1_um": list(map(float, s["R1_um"])),
            "V_um3": list(map(float, s["V_bridge_um3"])),
            "R2_um": list(map(float, s["R2_um"])) if "R2_um" in s else None}


def quasistatic(config, args):
    values = dict(parameter_sets(config))[args.set_name]
    base = os.path.join(args.out, "quasistatic", args.set_name)
    points = {}
    for p in config["rupture_points"] + config["survival_points"]:
        _, points["%g,%g" % tuple(p)] = run_point(
            config, args, values, p[0], p[1],
            os.path.join(base, "R0_%g_C_%g" % tuple(p)))
    R0, C = config["large_bridge"]
    run, _ = run_point(config, args, values, R0, C,
                       os.path.join(base, "large"))
    points["large"] = large_trace(run)
    result = dict(set=args.set_name, level="quasistatic", **values,
                  **observe(points, config))
    result["points"] = {k: v for k, v in points.items() if k != "large"}
    with open(args.output, "w") as f:
        json.dump(result, f, indent=1, default=float)
    print("quasistatic %s: %d of %d observations met" %
          (args.set_name, result["met"], result["resolved"]))


def score(row):
    """Rank: more observations met first, then the smaller residuals."""
    penalty = 0.0
    t1 = row["O1_latest_rupture_h"]
    penalty += 0 if t1 <= RUPTURE_BY_H else min(t1, 200) - RUPTURE_BY_H
    t2 = row["O2_earliest_rupture_h"]
    penalty += 0 if t2 > SURVIVE_BEYOND_H else SURVIVE_BEYOND_H - t2
    if row.get("O3_R1_star_um") is not None:
        penalty += abs(row["O3_R1_star_um"] - lio.R1_STAR_UM)
    return (-row["met"], penalty)


def report(config, args):
    # the observations are scored again from the runs (the rules of
    # observe() may be newer than a step's file)
    rows = screen_rows(config)
    for path in args.quasistatic:
        with open(path) as f:
            r = json.load(f)
        points = r.pop("points")
        large = os.path.join(os.path.dirname(path), r["set"], "large")
        points["large"] = large_trace(lio.Run(large))
        r.update(observe(points, config))
        rows.append(r)
    for level in ("ode", "quasistatic"):
        ranked = sorted((r for r in rows if r["level"] == level), key=score)
        for i, r in enumerate(ranked):
            r["rank"] = i + 1
    write_rows(args.output, rows)
    plot(rows, args.output[:-4] + ".png")
    for level in ("ode", "quasistatic"):
        ranked = sorted((r for r in rows if r["level"] == level),
                        key=lambda r: r["rank"])
        print("%s: best sets" % level)
        for r in ranked[:5]:
            print("  %-32s met %d/%d  latest small rupture %s h, earliest "
                  "large rupture %s h, R1* %s um, R2 flips %s h, "
                  "R1 drop 1-50 h %s um, R1/V change after 50 h %s/%s" % (
                      r["set"], r["met"], r["resolved"],
                      fmt(r["O1_latest_rupture_h"]),
                      fmt(r["O2_earliest_rupture_h"]),
                      fmt(r["O3_R1_star_um"]), fmt(r["O4_R2_sign_change_h"]),
                      fmt(r["O5_R1_drop_um"]), fmt(r["O5_R1_change"]),
                      fmt(r["O5_V_change"])))


def confirm(config, args):
    rows = [r for r in read_rows(args.calibration)
            if r["level"] == "quasistatic"]
    best = min(rows, key=lambda r: r["rank"])
    values = {k: float(best[k]) for k in KEYS}
    base = os.path.join(args.out, "phasefield", best["set"])
    todo = [tuple(p) for p in config["rupture_points"][:1] +
            config["survival_points"][:1]] + [tuple(config["large_bridge"])]
    from concurrent.futures import ThreadPoolExecutor
    with ThreadPoolExecutor(max(1, args.jobs)) as pool:
        runs = list(pool.map(lambda p: run_point(
            config, args, values, p[0], p[1],
            os.path.join(base, "R0_%g_C_%g" % p), level="phasefield",
            extra=config.get("confirm_sets", []),
            end_time=config.get("confirm_end_time_h")), todo))
    result = {"set": best["set"], **values, "points": {}}
    for p, (run, point) in zip(todo, runs):
        point["wall_s"] = run.summary.get("wall_s")
        result["points"]["%g,%g" % p] = point
    large = large_trace(runs[-1][0])
    t = np.asarray(large["t_h"])
    R2 = np.asarray(large["R2_um"] or [math.nan] * len(t), float)
    flips = np.where(np.isfinite(R2) & (np.sign(R2) != np.sign(R2[0])))[0]
    result["large_R2_sign_change_h"] = float(t[flips[0]]) if len(flips) \
        else None
    result["large_R1_um"] = {"0": large["R1_um"][0], "50": float(np.interp(
        50, t, large["R1_um"])), "end": large["R1_um"][-1]}
    with open(args.output, "w") as f:
        json.dump(result, f, indent=1, default=float)
    print(json.dumps(result, indent=1, default=float))


# ---------------------------------------------------------------------------
# Files and figure


def fmt(v):
    if v is None or v == "":
        return "-"
    v = float(v)
    return "none" if math.isinf(v) else "%.3g" % v


def write_rows(path, rows):
    fields = []
    for r in rows:
        fields += [k for k in r if k not in fields]
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        for r in rows:
            w.writerow({k: ("" if r.get(k) is None else r.get(k))
                        for k in fields})


def read_rows(path):
    rows = []
    with open(path) as f:
        for r in csv.DictReader(f):
            row = {}
            for k, v in r.items():
                if v == "":
                    row[k] = None
                elif v in ("True", "False"):
                    row[k] = v == "True"
                else:
                    try:
                        row[k] = float(v)
                    except ValueError:
                        row[k] = v
            rows.append(row)
    return rows


def plot(rows, path):
    """O1 against O2 per level, and at the quasistatic level the R1* (O3)
    against the earliest rupture of the large bridges (O2)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.6))

    def draw(ax, sel, x, y):
        for h, marker in ((14, "o"), (7, "s")):
            part = [r for r in sel if r["film_thickness_um"] == h]
            if not part:
                continue
            sc = ax.scatter([x(r) for r in part], [y(r) for r in part],
                            c=[r["doubling_time_h"] for r in part],
                            cmap="viridis", vmin=16, vmax=30, marker=marker,
                            s=36, edgecolors="k", linewidths=0.3,
                            label="h = %g um" % h)
        return sc

    def capped(v):
        return min(float(v), 150.0)

    for ax, level in zip(axes[:2], ("ode", "quasistatic")):
        sel = [r for r in rows if r["level"] == level]
        if not sel:
            continue
        sc = draw(ax, sel, lambda r: capped(r["O1_latest_rupture_h"]),
                  lambda r: capped(r["O2_earliest_rupture_h"]))
        ax.fill_between([0, RUPTURE_BY_H], SURVIVE_BEYOND_H, 152,
                        color="g", alpha=0.12, label="O1 and O2 met")
        ax.set_xlim(0, 152)
        ax.set_ylim(0, 152)
        ax.set_xlabel("latest rupture, R0 <= 100 um [h] (150: none)")
        ax.set_ylabel("earliest rupture, R0 >= 160 um [h] (150: none)")
        ax.set_title("%s level: O1 against O2" % level, fontsize=9)
        ax.legend(loc="lower right", fontsize=7)
    sel = [r for r in rows if r["level"] == "quasistatic" and
           r.get("O3_R1_star_um") is not None]
    ax = axes[2]
    if sel:
        sc = draw(ax, sel, lambda r: float(r["O3_R1_star_um"]),
                  lambda r: capped(r["O2_earliest_rupture_h"]))
        ax.axvspan(lio.R1_STAR_UM - lio.R1_STAR_SPREAD_UM,
                   lio.R1_STAR_UM + lio.R1_STAR_SPREAD_UM, color="g",
                   alpha=0.12, label="paper: R1* = 55 +- 11 um")
        ax.axhline(SURVIVE_BEYOND_H, color="r", lw=0.8)
        ax.set_xlabel("mean R1* of the ruptured bridges [um]")
        ax.set_ylabel("earliest rupture, R0 >= 160 um [h] (150: none)")
        ax.set_title("quasistatic level: O3 against O2", fontsize=9)
        ax.set_ylim(0, 152)
        ax.legend(loc="lower left", fontsize=7)
        fig.colorbar(sc, ax=axes, label="doubling time t_d [h]",
                     shrink=0.8, pad=0.01)
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", required=True)
    parser.add_argument("--root", default=ROOT)
    parser.add_argument("--out", required=True)
    sub = parser.add_subparsers(dest="step", required=True)
    p = sub.add_parser("screen")
    p.add_argument("--output", required=True)
    p = sub.add_parser("quasistatic")
    p.add_argument("--set-name", required=True)
    p.add_argument("--output", required=True)
    p = sub.add_parser("report")
    p.add_argument("--screen", required=True)
    p.add_argument("--output", required=True)
    p.add_argument("quasistatic", nargs="*")
    p = sub.add_parser("confirm")
    p.add_argument("--calibration", required=True)
    p.add_argument("--jobs", type=int, default=1)
    p.add_argument("--output", required=True)
    args = parser.parse_args()
    config = read_config(args.config)
    try:
        {"screen": screen, "quasistatic": quasistatic, "report": report,
         "confirm": confirm}[args.step](config, args)
    except lio.LivebridgeError as e:
        print("calibrate: %s" % e, file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
