#!/usr/bin/python3
"""Static bridges and sessile caps of the phase-field level against the
sharp-interface limit at the volume the user set.

Bridges: prm/verification/static_bridge.prm at (R0, C, theta); reference the
quasi-static level's Young-Laplace bridge of V0 = 4/3 pi R0^3 (its t = 0
row). Caps: prm/verification/sessile_drop.prm at theta, domain radius 150 µm;
reference the spherical cap of the volume of a sphere of Cap radius. The cap's angle is
the one of the spherical cap with the volume of {phi > 1/2} and its contact
radius. Every extra --set applies to the phase-field runs only (the free
energy, degree, resolution under study).

  sharp_interface_study.py [--set "Section/Name=value"]... [--out DIR]
      [--bridges] [--caps] [--angles 20,40,...] [--jobs N]

Writes DIR/bridges.csv and DIR/caps.csv and prints markdown tables.
"""
import argparse
import concurrent.futures
import csv
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import livebridge_io as lio  # noqa: E402

#: (R0 [µm], C, theta [deg]) spanning R0 = 50-200, C = 0.2-0.4, 30-150 deg.
BRIDGES = [(50, 0.3, 90), (75, 0.2, 120), (75, 0.4, 60), (100, 0.3, 30),
           (100, 0.3, 150), (150, 0.2, 45), (150, 0.4, 135), (200, 0.3, 75)]
CAP_ANGLES = [20, 40, 60, 80, 100, 120, 140, 160]
CAP_RADIUS_UM = 40.0
#: wide enough for the 20-degree cap (contact radius 98.5 µm)
CAP_DOMAIN_RADIUS_UM = 150.0


def cap_volume(r_c, theta):
    """Volume of the spherical cap of contact radius r_c and angle theta."""
    if abs(math.sin(theta)) < 1e-12:
        return math.inf
    R = r_c / math.sin(theta)
    return math.pi * R ** 3 * (2 - 3 * math.cos(theta) +
                               math.cos(theta) ** 3) / 3


def cap_angle(volume, r_c):
    """The angle of the spherical cap of the given volume and contact radius
    (bisection: the cap volume grows with theta at fixed r_c)."""
    lo, hi = 1e-6, math.pi - 1e-6
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if cap_volume(r_c, mid) < volume:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def last_row(directory):
    series = lio.read_timeseries(directory, required=("t_h", "R1_um"))
    return {key: values[-1] for key, values in series.items()}


def run_bridge(case, sets, out):
    R0, C, theta = case
    name = "bridge_R%g_C%g_t%g" % case
    common = ["Geometry/Aggregate radius=%g" % R0,
              "Geometry/Compression ratio=%g" % C,
              "Mechanics/Contact angle=%g" % theta]
    prm = os.path.join(lio.PRM_DIR, "verification", "static_bridge.prm")
    ref_dir = os.path.join(out, name + "_yl")
    lio.run_livebridge(prm, ref_dir, common + ["Model/Level=quasistatic",
                                               "Time/End time=0"])
    ref = lio.read_timeseries(ref_dir, required=("R1_um",))
    pf_dir = os.path.join(out, name)
    try:
        lio.run_livebridge(prm, pf_dir, common + list(sets),
                           log=pf_dir + ".log")
    except lio.LivebridgeError as e:
        return dict(R0=R0, C=C, theta=theta, status="failed: %s" % e)
    row = last_row(pf_dir)
    summary = lio.read_summary(pf_dir)
    yl_R1, yl_rc = ref["R1_um"][0], ref["r_contact_top_um"][0]
    V0 = 4 / 3 * math.pi * R0 ** 3
    return dict(R0=R0, C=C, theta=theta, status="ok",
                R1=row["R1_um"], R1_yl=yl_R1,
                R1_error=row["R1_um"] / yl_R1 - 1,
                r_c=row["r_contact_top_um"], r_c_yl=yl_rc,
                r_c_error=row["r_contact_top_um"] / yl_rc - 1,
                V_bridge_over_V0=row["V_bridge_um3"] / V0,
                defect=summary["max_bridge_volume_defect"],
                steps=summary["steps"], wall_s=summary["wall_s"])


def run_cap(theta, sets, out, radius=CAP_RADIUS_UM):
    name = "cap_t%g_r%g" % (theta, radius)
    prm = os.path.join(lio.PRM_DIR, "verification", "sessile_drop.prm")
    pf_dir = os.path.join(out, name)
    try:
        lio.run_livebridge(prm, pf_dir,
                           ["Mechanics/Contact angle=%g" % theta,
                            "Initial condition/Cap radius=%g" % radius,
                            "Geometry/Domain radius=%g" % CAP_DOMAIN_RADIUS_UM] +
                           list(sets), log=pf_dir + ".log")
    except lio.LivebridgeError as e:
        return dict(theta=theta, radius=radius, status="failed: %s" % e)
    row = last_row(pf_dir)
    summary = lio.read_summary(pf_dir)
    V0 = 4 / 3 * math.pi * radius ** 3
    V = row["V_bridge_um3"]
    r_c = row["r_contact_bottom_um"]
    angle = math.degrees(cap_angle(V, r_c)) if r_c and V > 0 else math.nan
    return dict(theta=theta, radius=radius, status="ok", angle=angle,
                angle_error=angle - theta, V_bridge_over_V0=V / V0,
                V_bridge_over_V_tissue=V / row["V_tissue_um3"],
                defect=summary["max_bridge_volume_defect"],
                steps=summary["steps"], wall_s=summary["wall_s"])


def write_csv(path, rows):
    keys = []
    for row in rows:
        keys += [k for k in row if k not in keys]
    with open(path, "w", newline="", encoding="utf-8") as f:
        writer = csv.DictWriter(f, fieldnames=keys)
        writer.writeheader()
        writer.writerows(rows)


def fmt(value, spec):
    return format(value, spec) if isinstance(value, float) else str(value)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--set", action="append", default=[],
                        help="override for the phase-field runs")
    parser.add_argument("--out", default="output/sharp_interface_study")
    parser.add_argument("--bridges", action="store_true")
    parser.add_argument("--caps", action="store_true")
    parser.add_argument("--angles", default=",".join(map(str, CAP_ANGLES)),
                        help="cap angles [deg], comma separated")
    parser.add_argument("--jobs", type=int, default=2)
    args = parser.parse_args()
    if not (args.bridges or args.caps):
        args.bridges = args.caps = True
    os.makedirs(args.out, exist_ok=True)
    with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
        if args.bridges:
            rows = list(pool.map(lambda c: run_bridge(c, args.set, args.out),
                                 BRIDGES))
            write_csv(os.path.join(args.out, "bridges.csv"), rows)
            print("| R0, C, θ | R1 | YL R1 | error | r_c | YL r_c | error | "
                  "V{φ>½}/V0 | defect | steps | wall s |")
            print("|---|---|---|---|---|---|---|---|---|---|---|")
            for r in rows:
                if r["status"] != "ok":
                    print("| %g, %g, %g° | %s |" % (r["R0"], r["C"],
                                                    r["theta"], r["status"]))
                    continue
                print("| %g, %g, %g° | %.3f | %.3f | %+.2f %% | %.3f | %.3f | "
                      "%+.2f %% | %.4f | %.2f %% | %d | %.1f |" % (
                          r["R0"], r["C"], r["theta"], r["R1"], r["R1_yl"],
                          100 * r["R1_error"], r["r_c"], r["r_c_yl"],
                          100 * r["r_c_error"], r["V_bridge_over_V0"],
                          100 * r["defect"], r["steps"], r["wall_s"]))
        if args.caps:
            jobs = [(float(t), CAP_RADIUS_UM) for t in args.angles.split(",")]
            rows = list(pool.map(
                lambda j: run_cap(j[0], args.set, args.out, j[1]), jobs))
            write_csv(os.path.join(args.out, "caps.csv"), rows)
            print("\n| θ | angle of {φ>½} | error | V{φ>½}/V0 | "
                  "V{φ>½}/∫φ | defect | steps | wall s |")
            print("|---|---|---|---|---|---|---|---|")
            for r in rows:
                if r["status"] != "ok":
                    print("| %g° | %s |" % (r["theta"], r["status"]))
                    continue
                print("| %g° | %.2f° | %+.2f° | %.4f | %.4f | %.2f %% | %d | "
                      "%.1f |" % (r["theta"], r["angle"], r["angle_error"],
                                  r["V_bridge_over_V0"],
                                  r["V_bridge_over_V_tissue"],
                                  100 * r["defect"], r["steps"],
                                  r["wall_s"]))


if __name__ == "__main__":
    main()
