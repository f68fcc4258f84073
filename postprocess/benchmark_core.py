#!/usr/bin/python3
"""Run the phase-field verification scenes and print a timing table.

usage: benchmark_core.py [--livebridge PATH] [--np N]... [--scene NAME]...
                         [--workdir DIR] [--set "Section/Name=value"]...
                         [--markdown]

Scenes (prm/verification/): static_bridge (axisymmetric, to equilibrium),
sessile_drop, pfhub_bm1b (PFHub 1b to t = 1e4); (prm/) bridge (100 h of
biology, target 300 s), small_bridge, single_plate_spreading,
forced_rupture, cylinder_limit. Each run writes into
WORKDIR/<scene>_np<N>; the table is built from its summary.json,
solver_statistics.json and timeseries.csv: wall time, accepted and rejected
steps, DoFs, cells, Newton iterations and linear iterations per step, the
final time and (PFHub) the final free energy.
"""
import argparse
import math
import os
import sys
import time

import livebridge_io as lio

SCENES = {
    "static_bridge": "prm/verification/static_bridge.prm",
    "sessile_drop": "prm/verification/sessile_drop.prm",
    "pfhub_bm1b": "prm/verification/pfhub_bm1b.prm",
    # the living-bridge scenes
    "bridge": "prm/bridge.prm",
    "small_bridge": "prm/small_bridge.prm",
    "single_plate_spreading": "prm/single_plate_spreading.prm",
    "forced_rupture": "prm/forced_rupture.prm",
    "cylinder_limit": "prm/cylinder_limit.prm",
}
TARGETS = {"static_bridge": 60.0, "pfhub_bm1b": 300.0, "bridge": 300.0}


def read_or_empty(read, path):
    """read(path), or {} if the file is missing or malformed."""
    try:
        return read(path)
    except lio.RunFileError:
        return {}


def last_row(out):
    """The last row of a run's timeseries.csv, {} if there is none."""
    series = read_or_empty(lio.read_timeseries, out)
    return {key: (None if math.isnan(values[-1]) else float(values[-1]))
            for key, values in series.items()}


def run_scene(exe, scene, np_, workdir, sets):
    out = os.path.join(workdir, f"{scene}_np{np_}")
    os.makedirs(out, exist_ok=True)
    prm = os.path.join(lio.ROOT, SCENES[scene])
    cmd = lio.livebridge_command(prm, out, sets, np_, exe)
    t0 = time.time()
    try:
        lio.run_livebridge(prm, out, sets, np_, exe,
                           log=os.path.join(out, "log.txt"))
        rc = 0
    except lio.LivebridgeError as e:
        rc = 1 if e.returncode is None else e.returncode
    wall = time.time() - t0
    st = read_or_empty(lio.read_solver_statistics, out)
    last = last_row(out)
    steps = st.get("steps", 0) or 0
    return {
        "scene": scene,
        "np": np_,
        "rc": rc,
        "wall": wall,
        "wall_internal": st.get("wall_s"),
        "steps": steps,
        "rejected": st.get("rejected_steps"),
        "dofs": st.get("n_dofs"),
        "cells": st.get("n_cells"),
        "newton_per_step": (st.get("newton_iterations", 0) / steps
                            if steps else None),
        "linear_per_step": st.get("linear_iterations_per_step"),
        "solve_share": (st.get("linear_solve_s", 0) / st["wall_s"]
                        if st.get("wall_s") else None),
        "t_end": st.get("final_time_h"),
        "F_end": st.get("final_energy"),
        "R1": last.get("R1_um"),
        "cmd": " ".join(cmd),
    }


def fmt(v, spec):
    if v is None or v == "":
        return "-"
    try:
        return format(float(v), spec)
    except (TypeError, ValueError):
        return str(v)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--livebridge",
                    help="the executable (default: $LIVEBRIDGE, else "
                    "build/livebridge)")
    ap.add_argument("--np", action="append", type=int, default=None)
    ap.add_argument("--scene", action="append", choices=sorted(SCENES),
                    default=None)
    ap.add_argument("--workdir", default=os.path.join(lio.ROOT, "output",
                                                      "benchmark_core"))
    ap.add_argument("--set", action="append", default=[],
                    help="parameter override passed to every run")
    ap.add_argument("--markdown", action="store_true",
                    help="print a markdown table")
    args = ap.parse_args(argv)
    try:
        args.livebridge = lio.find_livebridge(args.livebridge)
    except lio.LivebridgeError as e:
        raise SystemExit(str(e))
    scenes = args.scene or ["static_bridge", "sessile_drop", "pfhub_bm1b"]
    nps = args.np or [1]
    results = []
    for scene in scenes:
        for np_ in nps:
            r = run_scene(args.livebridge, scene, np_, args.workdir, args.set)
            results.append(r)
            print(f"# {scene} np={np_}: rc={r['rc']} wall={r['wall']:.1f} s "
                  f"({r['cmd']})", file=sys.stderr, flush=True)

    cols = ["scene", "np", "wall [s]", "target [s]", "steps", "rejected",
            "DoFs", "cells", "Newton/step", "lin.it/step", "solve share",
            "t_end", "F_end / R1"]
    rows = []
    for r in results:
        F_or_R1 = (fmt(r["F_end"], ".4g") if r["scene"] == "pfhub_bm1b"
                   else fmt(r["R1"], ".5g"))
        rows.append([r["scene"], str(r["np"]), fmt(r["wall"], ".1f"),
                     fmt(TARGETS.get(r["scene"]), ".0f"), fmt(r["steps"], ".0f"),
                     fmt(r["rejected"], ".0f"), fmt(r["dofs"], ".0f"),
                     fmt(r["cells"], ".0f"), fmt(r["newton_per_step"], ".2f"),
                     fmt(r["linear_per_step"], ".2f"),
                     fmt(r["solve_share"], ".2f"), fmt(r["t_end"], ".4g"),
                     F_or_R1 + ("" if r["rc"] == 0 else f" (rc {r['rc']})")])
    if args.markdown:
        print("| " + " | ".join(cols) + " |")
        print("|" + "---|" * len(cols))
        for row in rows:
            print("| " + " | ".join(row) + " |")
    else:
        w = [max(len(c), *(len(row[i]) for row in rows))
             for i, c in enumerate(cols)]
        print("  ".join(c.rjust(w[i]) for i, c in enumerate(cols)))
        for row in rows:
            print("  ".join(v.rjust(w[i]) for i, v in enumerate(row)))
    return 0 if all(r["rc"] == 0 for r in results) else 1


if __name__ == "__main__":
    sys.exit(main())
