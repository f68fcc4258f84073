#!/usr/bin/python3
"""Work-precision charts: the error of a set-up against its wall time.

Every point is one run; every curve one family of set-ups that differ in a
single resolution knob (the mesh, or the time tolerance) at a fixed scheme,
degree and mesh kind. Scenes:

  pfhub_1b       PFHub benchmark 1b to t = 1e3 (prm/verification/
                 pfhub_bm1b.prm, np = 2); the error is |F(t) - F_ref(t)| at
                 t = 1e2 and 1e3, F_ref from --reference (a run directory or a
                 number per time). The FEniCSx peer
                 (postprocess/peers/fenicsx_pfhub1b.py, P1 x P1, theta = 1/2,
                 Newton + MUMPS, adaptive dt) is its own curve.
  pfhub_1b_1e4   five of those set-ups to t = 1e4, the error |F - F_ref| at
                 t = 1e4 (--reference "1e4=F"): shown, not used to rank, since
                 late times are decided by discrete coarsening events.
  static_bridge  an axisymmetric bridge at R0 = 75 µm, C = 0.2, theta = 120
                 deg (prm/verification/static_bridge.prm, np = 1) relaxed to
                 equilibrium; the error is max(|R1/R1_YL - 1|, |r_c/r_c_YL - 1|)
                 against the quasi-static level's Young-Laplace bridge of the
                 volume the user set, 4/3 pi R0^3; the same case at the
                 quasi-static level (the reference) and in 3D on coarse
                 meshes.
  small_bridge, bridge, cylinder_limit, forced_rupture
                 the living-bridge scenes of prm/ at every model level: the
                 cylinder ODE, the quasi-static level and the phase field at
                 several eps; the error is |x / x_ref - 1| of each observable
                 (t_rupture and R1*, k, k, the gap at tearing and t_rupture)
                 against the phase field's epsilon -> 0 value.
  levels         no runs: the model-level chart of the four living scenes
                 and the static bridge from their CSVs, and the cheapest
                 set-up per observable that meets the scene's accuracy
                 target.
  sessile_cap    a 120-degree cap of a 40 µm aggregate (prm/verification/
                 sessile_drop.prm, np = 1); the error is |angle - 120 deg|, the
                 angle of the spherical cap with the volume of {phi > 1/2} and
                 its contact radius.

The wall time is the run's elapsed time as this script measures it (the
process from start to exit, output included). Time the charts on an idle
machine: the script prints the load average before and after. A failed run
is a point of the CSV with its status and reason, drawn as a cross on the top
edge of the chart and counted in the legend; it never stops the script.

  work_precision.py --scene pfhub_1b|pfhub_1b_1e4|static_bridge|sessile_cap|
                            small_bridge|bridge|cylinder_limit|
                            forced_rupture|levels
      [--out DIR] [--reference RUN_DIR | --reference "1e2=129.84,1e3=74.25"]
      [--family NAME [--point LABEL]...]... [--from-csv]

Writes DIR/work_precision_<scene>.csv and .png and prints a table.
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import livebridge_io as lio  # noqa: E402
import sharp_interface_study as sis  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PEER = os.path.join(ROOT, "postprocess", "peers", "fenicsx_pfhub1b.py")


def levels(n):
    """--sets of a uniform mesh of 2^n x 2^n cells on the PFHub square."""
    return ["Mesh/Min level=%d" % n, "Mesh/Max level=%d" % n,
            "Mesh/Refinement interval=0"]


def tol(value):
    return ["Phase field/Time stepping/Tolerance=%g" % value]


def scheme(name):
    return ["Phase field/Time stepping/Scheme=" + name]


def degree(p):
    return ["Phase field/Degree=%d" % p]


#: The static scenes' accuracy target for R1 and r_c (relative).
STATIC_TARGET = 0.005


#: The static bridge's families on the model-level chart.
STATIC_LEVEL_FAMILIES = ("obstacle Q2, 4 cells/2eps",
                         "obstacle Q2, 4 cells/2eps, nested (shipped)",
                         "quasistatic",
                         "3D obstacle Q2, 2 cells/2eps",
                         "3D obstacle Q1, cubic cells, 2 cells/2eps")


#: 3D on the cylinder of about cubic coarse cells, whose coarse cells are
#: already small (THREE_D_CUBIC below).
CUBIC = ["Mesh/Cylinder cells=cubic cells", "Mesh/Min level=0"]


#: The static bridge's runs without the scene's nested iteration.
DIRECT = ["Mesh/Coarse levels first=0"]


def static_3d(p, width):
    """--sets of the static bridge in 3D at degree p, eps = width."""
    return ["Geometry/Dimension=3", "Mesh/Min level=1",
            "Mesh/Cells per interface=2", "Phase field/Degree=%d" % p,
            "Phase field/Interface width=%g" % width]


#: scene -> families: name -> list of (point label, --sets); a family whose
#: name starts with "FEniCSx" is run by the peer script with the sets as its
#: command-line options.
PFHUB_TIMES = (100.0, 1000.0)
SCENES = {
    "pfhub_1b": dict(
        prm="prm/verification/pfhub_bm1b.prm", np=2,
        common=["Time/End time=1000", "Output/Interval=100"],
        families={
            "bdf2 Q3 uniform, Tol 1e-3": [
                ("16x16", scheme("bdf2") + levels(3) + tol(1e-3)),
                ("32x32", scheme("bdf2") + levels(4) + tol(1e-3))],
            "bdf2 Q3 32x32, Tol 1e-2 ... 1e-4": [
                ("Tol 1e-2", scheme("bdf2") + levels(4) + tol(1e-2)),
                ("Tol 3e-3", scheme("bdf2") + levels(4) + tol(3e-3)),
                ("Tol 1e-4", scheme("bdf2") + levels(4) + tol(1e-4))],
            "bdf2 Q2 uniform, Tol 1e-3": [
                ("32x32", scheme("bdf2") + degree(2) + levels(4) + tol(1e-3)),
                ("64x64", scheme("bdf2") + degree(2) + levels(5) + tol(1e-3))],
            "bdf2 Q2 adaptive 16x16-64x64, Tol 1e-3": [
                ("64x64", scheme("bdf2") + degree(2) + tol(1e-3) + [
                    "Mesh/Min level=3", "Mesh/Max level=5",
                    "Mesh/Refinement interval=5"])],
            "bdf2 Q1 uniform, Tol 1e-3": [
                ("64x64", scheme("bdf2") + degree(1) + levels(5) + tol(1e-3)),
                ("128x128", scheme("bdf2") + degree(1) + levels(6) + tol(1e-3))],
            "implicit Q3 32x32, Tol 1e-2, 1e-3": [
                ("Tol 1e-2", scheme("implicit") + levels(4) + tol(1e-2)),
                ("Tol 1e-3", scheme("implicit") + levels(4) + tol(1e-3))],
            "ida Q3 32x32, Tol 1e-3 ... 1e-6": [
                ("Tol 1e-3", scheme("ida") + levels(4) + tol(1e-3)),
                ("Tol 1e-4", scheme("ida") + levels(4) + tol(1e-4)),
                ("Tol 1e-5", scheme("ida") + levels(4) + tol(1e-5)),
                ("Tol 1e-6", scheme("ida") + levels(4) + tol(1e-6))],
            "ida Q2 64x64, Tol 1e-5": [
                ("64x64", scheme("ida") + degree(2) + levels(5) + tol(1e-5))],
            "FEniCSx P1 triangles, Tol 1e-3": [
                ("100x100", ["--cells", "100", "--tolerance", "1e-3"]),
                ("200x200", ["--cells", "200", "--tolerance", "1e-3"])],
            "FEniCSx P1 200x200, Tol 1e-2, 1e-4": [
                ("Tol 1e-2", ["--cells", "200", "--tolerance", "1e-2"]),
                ("Tol 1e-4", ["--cells", "200", "--tolerance", "1e-4"])],
        }),
    # t = 1e4: decided by coarsening events, so shown, not used to rank
    "pfhub_1b_1e4": dict(
        prm="prm/verification/pfhub_bm1b.prm", np=2,
        common=["Time/End time=10000", "Output/Interval=100"],
        times=(10000.0,),
        families={
            "ida Q3 32x32, Tol 1e-3, 1e-5 (shipped)": [
                ("Tol 1e-3", scheme("ida") + levels(4) + tol(1e-3)),
                ("Tol 1e-5", scheme("ida") + levels(4) + tol(1e-5))],
            "bdf2 Q3 16x16, Tol 1e-3": [
                ("16x16", scheme("bdf2") + levels(3) + tol(1e-3))],
            "bdf2 Q2 32x32, Tol 1e-3": [
                ("32x32", scheme("bdf2") + degree(2) + levels(4) + tol(1e-3))],
            "FEniCSx P1 triangles, Tol 1e-3": [
                ("100x100", ["--cells", "100", "--tolerance", "1e-3"])],
        }),
    "static_bridge": dict(
        prm="prm/verification/static_bridge.prm", np=1, common=[],
        case=(75, 0.2, 120),
        families={
            "obstacle Q2, 4 cells/2eps": [
                ("eps 8", DIRECT + ["Phase field/Interface width=8"]),
                ("eps 4", DIRECT + ["Phase field/Interface width=4"]),
                ("eps 2", DIRECT + ["Phase field/Interface width=2"])],
            # the scene as shipped: the transient two interface levels
            # coarser (Mesh/Coarse levels first = 2)
            "obstacle Q2, 4 cells/2eps, nested (shipped)": [
                ("eps 8", ["Phase field/Interface width=8"]),
                ("eps 4", ["Phase field/Interface width=4"]),
                ("eps 2", ["Phase field/Interface width=2"])],
            "obstacle Q1, 4 cells/2eps": [
                ("eps 8", DIRECT + degree(1) + ["Phase field/Interface width=8"]),
                ("eps 4", DIRECT + degree(1) + ["Phase field/Interface width=4"]),
                ("eps 2", DIRECT + degree(1) + ["Phase field/Interface width=2"])],
            "obstacle Q2, eps 4, cells/2eps": [
                ("2 cells", DIRECT + ["Mesh/Cells per interface=2"]),
                ("8 cells", DIRECT + ["Mesh/Cells per interface=8"])],
            "quartic Q2, 4 cells/2eps": [
                ("eps 8", DIRECT + ["Phase field/Free energy=tissue",
                           "Phase field/Interface width=8"]),
                ("eps 4", DIRECT + ["Phase field/Free energy=tissue",
                           "Phase field/Interface width=4"]),
                ("eps 2", DIRECT + ["Phase field/Free energy=tissue",
                           "Phase field/Interface width=2"])],
            # the sharp-interface level is the reference itself; the cylinder
            # ODE has only theta = 90 deg and cannot run this case
            "quasistatic": [("quasistatic", ["Model/Level=quasistatic"])],
            # 3D on the full cylinder: coarse cells far from the bridge (Min
            # level 1) and 2 cells per 2 eps keep it to minutes on 2 cores
            "3D obstacle Q1, 2 cells/2eps": [
                ("eps 12", DIRECT + static_3d(1, 12))],
            "3D obstacle Q2, 2 cells/2eps": [
                ("eps 12", DIRECT + static_3d(2, 12)),
                ("eps 8", DIRECT + static_3d(2, 8))],
            # Q2 on the cubic cells (about 1.4e5 DoFs) took 158 s for its
            # first step, so the cubic-cell cylinder runs Q1
            "3D obstacle Q1, cubic cells, 2 cells/2eps": [
                ("eps 12", DIRECT + static_3d(1, 12) + CUBIC),
                ("eps 8", DIRECT + static_3d(1, 8) + CUBIC)],
        }),
    "sessile_cap": dict(
        prm="prm/verification/sessile_drop.prm", np=1, common=[],
        angle=120.0,
        families={
            "obstacle Q2, 4 cells/2eps": [
                ("eps 6", ["Phase field/Interface width=6"]),
                ("eps 3", ["Phase field/Interface width=3"]),
                ("eps 1.5", ["Phase field/Interface width=1.5"])],
            "obstacle Q1, 4 cells/2eps": [
                ("eps 6", degree(1) + ["Phase field/Interface width=6"]),
                ("eps 3", degree(1) + ["Phase field/Interface width=3"]),
                ("eps 1.5", degree(1) + ["Phase field/Interface width=1.5"])],
            "quartic Q2, 4 cells/2eps": [
                ("eps 6", ["Phase field/Free energy=tissue",
                           "Phase field/Interface width=6"]),
                ("eps 3", ["Phase field/Free energy=tissue",
                             "Phase field/Interface width=3"]),
                ("eps 1.5", ["Phase field/Free energy=tissue",
                              "Phase field/Interface width=1.5"])],
        }),
}


def eps(value, *extra):
    return ["Phase field/Interface width=%g" % value] + list(extra)


#: A living scene in 3D on a coarse mesh of the full cylinder, with MUMPS.
#: "Cells per interface = 2" puts 2 cells across 2 eps along the shortest
#: cell edge, the vertical one: the cylinder's cells are flat, and the band
#: cells' radial edges are 17-37 µm, 0.4-1.4 cells across 2 eps (measured on
#: the VTU files; docs/speed_accuracy.md). The coarse profile relaxes
#: after every mesh transfer, and the step controller follows that
#: relaxation (cylinder_limit at its Tolerance 1e-3: steps of 1e-3 h, 2e5 s
#: projected), so 3D adapts the mesh every 25 steps, accepts the steps after
#: it untested and steps at a Tolerance of at least 1e-2. In 2D the three
#: together change k of cylinder_limit by 0.3 % at eps = 12 µm.
THREE_D_COARSE = ["Geometry/Dimension=3", "Mesh/Cells per interface=2",
                  "Phase field/Linear solver=mumps",
                  "Mesh/Refinement interval=25",
                  "Phase field/Time stepping/Test steps after remeshing=false"]
#: The same on the cylinder built of about cubic coarse cells (edges between
#: h/2 and 2h, h = b / Coarse cells across gap): the interface cells are about
#: as wide as they are tall, so Cells per interface holds in every direction
#: to within a factor 2. The coarse cells are already small, so Min level 0
#: where the number of coarse layers is even (R1 is measured on the mesh
#: plane z = 0, which must span the cylinder).
THREE_D_CUBIC = THREE_D_COARSE + CUBIC


#: The living-bridge scenes of prm/ at every model level. Each observable is
#: (summary key, converged value, its error bar, where it comes from, the
#: scene's accuracy target as a relative error); the
#: error of a run is |x / x_ref - 1| per observable, and "error" is the
#: largest of them. The converged values are the phase-field level's
#: epsilon -> 0 estimates of docs/validation.md ("epsilon-convergence of the
#: living bridge"). A level that does not predict an observable (the cylinder
#: model has no capillary instability, so no tearing) leaves it empty; a run
#: that predicts none of them is a "no prediction" point.
LEVELS = [("ode", ["Model/Level=ode"]),
          ("quasistatic", ["Model/Level=quasistatic"])]
LIVING = {
    "small_bridge": dict(
        prm="prm/small_bridge.prm", np=1,
        common=["Model/Stop at rupture=true"],
        observables=[
            # eps = 1 µm (shipped), bar = the eps = 2 -> 1 difference
            ("t_rupture_h", 11.559, 0.014, "obstacle, eps = 1 µm", 0.02),
            ("R1_star_um", 24.44, 1.23, "obstacle, eps = 1 µm", 0.05)],
        families={
            "ode": LEVELS[:1], "quasistatic": LEVELS[1:],
            "phasefield 2D obstacle Q1, 4 cells/2eps": [
                ("eps 4", eps(4)), ("eps 3", eps(3)),
                ("eps 2", eps(2))],
            "phasefield 3D obstacle Q1, coarse": [
                ("eps 8", THREE_D_COARSE + eps(8) + [
                    "Phase field/Time stepping/Tolerance=1e-2"])],
            # three coarse layers: Min level 1 puts a mesh plane at z = 0
            "phasefield 3D obstacle Q1, cubic cells": [
                ("eps 8", THREE_D_CUBIC + eps(8) + [
                    "Mesh/Min level=1",
                    "Phase field/Time stepping/Tolerance=1e-2"])],
        }),
    "bridge": dict(
        prm="prm/bridge.prm", np=1, common=[],
        observables=[
            ("k_um_per_h", -0.2351, 0.0015, "quartic, eps = 4, 2, 1 µm",
             0.02)],
        families={
            "ode": LEVELS[:1], "quasistatic": LEVELS[1:],
            "phasefield 2D quartic Q1, 4 cells/2eps": [
                ("eps 8", eps(8)), ("eps 6", eps(6)),
                ("eps 4 (shipped)", eps(4)), ("eps 2", eps(2))],
            "phasefield 3D quartic Q1, coarse": [
                ("eps 12", THREE_D_COARSE + eps(12))],
            "phasefield 3D quartic Q1, cubic cells": [
                ("eps 12", THREE_D_CUBIC + eps(12))],
            # the axisymmetric run's film model, on the same 3D mesh
            "phasefield 3D quartic Q1, cubic cells, radial film": [
                ("eps 12, radial film", THREE_D_CUBIC + eps(12) +
                 ["Film/Plate film=radial"])],
        }),
    "cylinder_limit": dict(
        prm="prm/cylinder_limit.prm", np=1, common=[],
        observables=[
            ("k_um_per_h", -0.5201, 0.0005, "quartic, eps = 4, 2, 1 µm",
             0.02)],
        families={
            "ode": LEVELS[:1], "quasistatic": LEVELS[1:],
            "phasefield 2D quartic Q1, 4 cells/2eps": [
                ("eps 8", eps(8)), ("eps 6 (shipped)", eps(6)),
                ("eps 4", eps(4)), ("eps 2", eps(2))],
            "phasefield 3D quartic Q1, coarse": [
                ("eps 12", THREE_D_COARSE + eps(12) + [
                    "Phase field/Time stepping/Tolerance=1e-2"])],
            "phasefield 3D quartic Q1, cubic cells": [
                ("eps 12", THREE_D_CUBIC + eps(12) + [
                    "Phase field/Time stepping/Tolerance=1e-2"])],
        }),
    "forced_rupture": dict(
        prm="prm/forced_rupture.prm", np=1, common=[],
        observables=[
            ("gap_at_tearing_over_b", 2.2892, 0.0010,
             "quartic, eps = 4, 2, 1 µm", 0.02),
            ("t_rupture_h", 12.377, 0.010, "quartic, eps = 4, 2, 1 µm",
             0.02)],
        families={
            "ode": LEVELS[:1], "quasistatic": LEVELS[1:],
            "phasefield 2D quartic Q1": [
                ("eps 8", eps(8)), ("eps 6", eps(6)),
                ("eps 3 (shipped)", eps(3))],
        }),
}
SCENES.update(LIVING)


def load_average():
    return "%.2f %.2f %.2f" % os.getloadavg()


def run_dir(out, scene, family, label):
    safe = "".join(ch if ch.isalnum() else "_" for ch in family + "_" + label)
    return os.path.join(out, "runs", scene + "_" + safe)


def run_peer(options, directory, np_, end_time=1000.0):
    """The FEniCSx peer; returns (wall_s, status, reason, energies)."""
    command = (["mpirun", "-np", str(np_)] if np_ > 1 else []) + [
        "/usr/bin/python3", PEER, "--end-time", "%g" % end_time,
        "--interval", "100",
        "--output", directory] + list(options)
    env = dict(os.environ, **(lio.MPI_ENVIRONMENT if np_ > 1 else {}))
    start = time.perf_counter()
    with open(directory + ".log", "w") as log:
        process = subprocess.run(command, stdout=log, stderr=subprocess.STDOUT,
                                 env=env)
    wall = time.perf_counter() - start
    try:
        with open(os.path.join(directory, "summary.json")) as f:
            summary = json.load(f)
    except (OSError, ValueError) as e:
        return wall, "failed", "exit %d, %s" % (process.returncode, e), {}
    energies = {float(t): F for t, F in summary["energy"].items()}
    return wall, summary["status"], summary["failure_reason"], energies


def run_livebridge(scene, sets, directory):
    """One livebridge run; returns (wall_s, status, reason)."""
    start = time.perf_counter()
    reason = ""
    try:
        lio.run_livebridge(os.path.join(ROOT, scene["prm"]), directory,
                           list(scene["common"]) + list(sets), np=scene["np"],
                           log=directory + ".log", timeout=7200)
    except lio.LivebridgeError as e:
        reason = str(e)
    wall = time.perf_counter() - start
    try:
        summary = lio.read_summary(directory)
        status = summary.get("status") or ("failed" if reason else "completed")
        reason = summary.get("failure_reason") or reason
    except lio.RunFileError as e:
        status, reason = "failed", reason or str(e)
    return wall, status, reason


def times_of(name):
    """The output times at which a PFHub scene measures F."""
    return SCENES[name].get("times", PFHUB_TIMES)


def pfhub_energies(directory):
    series = lio.read_timeseries(directory, required=("t_h", "energy"))
    return {float(t): float(F) for t, F in zip(series["t_h"], series["energy"])}


def parse_reference(text, times=PFHUB_TIMES):
    """--reference: a run directory (its F at the times) or "t=F,t=F"."""
    if os.path.isdir(text):
        energies = pfhub_energies(text)
        missing = [t for t in times if t not in energies]
        if missing:
            sys.exit("work_precision.py: --reference %s has no F at t = %s"
                     % (text, missing))
        return {t: energies[t] for t in times}, text
    try:
        pairs = dict(item.split("=") for item in text.split(","))
        reference = {float(t): float(F) for t, F in pairs.items()}
        missing = [t for t in times if t not in reference]
        if missing:
            sys.exit("work_precision.py: --reference %r has no F at t = %s"
                     % (text, missing))
        return reference, "given"
    except ValueError:
        sys.exit("work_precision.py: --reference must be a run directory or "
                 "'1e2=F,1e3=F', not %r" % text)


def run_point(name, scene, family, label, sets, out, reference):
    directory = run_dir(out, name, family, label)
    row = dict(scene=name, family=family, point=label, status="",
               reason="", wall_s=math.nan, load_before=load_average())
    if family.startswith("FEniCSx"):
        wall, status, reason, energies = run_peer(
            sets, directory, scene["np"], max(times_of(name)))
    else:
        wall, status, reason = run_livebridge(scene, sets, directory)
        energies = None
    row.update(wall_s=wall, status=status, reason=reason,
               load_after=load_average())
    if status != "completed":
        return row
    try:
        if name.startswith("pfhub_1b"):
            if energies is None:
                energies = pfhub_energies(directory)
            for t in times_of(name):
                F = energies.get(t, math.nan)
                row["F_%g" % t] = F
                row["error_%g" % t] = abs(F - reference[t])
            row["error"] = row["error_%g" % times_of(name)[-1]]
        elif name == "static_bridge":
            row.update(measure_bridge(directory, scene["case"], out))
        elif name in LIVING:
            row.update(measure_living(directory, scene["observables"]))
        else:
            row.update(measure_cap(directory, scene["angle"]))
        if not math.isfinite(row.get("error", math.nan)):
            if name in LIVING:
                row.update(status="no prediction", reason="this level "
                           "predicts none of the observables")
            else:
                row.update(status="no shape", reason="nothing to measure at "
                           "the end (the region phi > 1/2 is empty)")
        phase_field = energies is None and \
            os.path.exists(os.path.join(directory, "solver_statistics.json"))
        stats = lio.read_solver_statistics(directory) if phase_field else {}
        row["n_dofs"] = stats.get("n_dofs", "")
        row["steps"] = stats.get("steps", "")
    except (lio.RunFileError, KeyError, ValueError) as e:
        row.update(status="failed", reason="unreadable output: %s" % e)
    return row


def young_laplace(case, out):
    """R1 and r_c of the sharp-interface bridge of V0 = 4/3 pi R0^3."""
    R0, C, theta = case
    directory = os.path.join(out, "runs", "static_bridge_young_laplace")
    lio.run_livebridge(
        os.path.join(ROOT, "prm/verification/static_bridge.prm"), directory,
        ["Geometry/Aggregate radius=%g" % R0,
         "Geometry/Compression ratio=%g" % C,
         "Mechanics/Contact angle=%g" % theta, "Model/Level=quasistatic",
         "Time/End time=0"])
    series = lio.read_timeseries(directory, required=("R1_um",))
    return series["R1_um"][0], series["r_contact_top_um"][0]


def measure_bridge(directory, case, out):
    R1_yl, rc_yl = young_laplace(case, out)
    row = sis.last_row(directory)
    e1 = row["R1_um"] / R1_yl - 1
    e2 = row["r_contact_top_um"] / rc_yl - 1
    return dict(R1=row["R1_um"], r_c=row["r_contact_top_um"], R1_YL=R1_yl,
                r_c_YL=rc_yl, R1_error=e1, r_c_error=e2,
                error=max(abs(e1), abs(e2)))


def living_errors(row, observables):
    """Set the relative error of each observable the row holds, and "error",
    the largest of them (NaN if it predicts none)."""
    errors = []
    for key, reference, _, _, _ in observables:
        value = row.get(key)
        if isinstance(value, float) and math.isfinite(value):
            row["error_" + key] = abs(value / reference - 1)
            errors.append(row["error_" + key])
    row["error"] = max(errors) if errors else math.nan
    return row


def measure_living(directory, observables):
    """Each observable of summary.json and its relative error."""
    summary = lio.read_summary(directory)
    row = {}
    for key, _, _, _, _ in observables:
        value = summary.get(key)
        row[key] = math.nan if value is None else float(value)
    return living_errors(row, observables)


def measure_cap(directory, theta):
    row = sis.last_row(directory)
    V, r_c = row["V_bridge_um3"], row["r_contact_bottom_um"]
    angle = math.degrees(sis.cap_angle(V, r_c)) if r_c and V > 0 else math.nan
    return dict(angle=angle, error=abs(angle - theta))


def case_sets(name, scene):
    """The --sets that put the scene's case into every run."""
    if name == "static_bridge":
        R0, C, theta = scene["case"]
        return ["Geometry/Aggregate radius=%g" % R0,
                "Geometry/Compression ratio=%g" % C,
                "Mechanics/Contact angle=%g" % theta]
    if name == "sessile_cap":
        return ["Mechanics/Contact angle=%g" % scene["angle"],
                "Initial condition/Cap radius=%g" % sis.CAP_RADIUS_UM,
                "Geometry/Domain radius=%g" % sis.CAP_DOMAIN_RADIUS_UM]
    return []


def read_csv(path):
    with open(path, newline="", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    for row in rows:
        for key, value in row.items():
            try:
                row[key] = float(value)
            except (TypeError, ValueError):
                pass
    return rows


def error_keys(name):
    if name.startswith("pfhub_1b"):
        return [("error_%g" % t, "|F - F_ref| at t = %g" % t)
                for t in times_of(name)]
    if name == "static_bridge":
        return [("error", "max(|R1/R1_YL - 1|, |r_c/r_c_YL - 1|)")]
    if name in LIVING:
        return [("error_" + key, "|%s / %g - 1|" % (key, reference))
                for key, reference, _, _, _ in LIVING[name]["observables"]]
    return [("error", "|angle - 120°| (°)")]


def plot(name, rows, path, note):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    keys = error_keys(name)
    fig, axes = plt.subplots(1, len(keys), figsize=(6.2 * len(keys), 4.8),
                             squeeze=False)
    families = list(dict.fromkeys(r["family"] for r in rows))
    markers = "osD^v<>ph*"
    for ax, (key, label) in zip(axes[0], keys):
        top = max([r[key] for r in rows if isinstance(r.get(key), float)
                   and r[key] > 0] + [1e-12]) * 3
        for k, family in enumerate(families):
            good = [r for r in rows if r["family"] == family and
                    r["status"] == "completed" and
                    isinstance(r.get(key), float) and r[key] > 0]
            failed = [r for r in rows if r["family"] == family and
                      r["status"] not in ("completed", "no prediction")]
            style = "--" if family.startswith("FEniCSx") else "-"
            good.sort(key=lambda r: r["wall_s"])
            exact = [r for r in rows if r["family"] == family and
                     r["status"] == "completed" and r.get(key) == 0.0]
            text = family + (" (%d failed)" % len(failed) if failed else "") \
                + (" (the reference: error 0, %.1f s)" % exact[0]["wall_s"]
                   if exact and not good else "")
            line, = ax.loglog([r["wall_s"] for r in good],
                              [r[key] for r in good], style,
                              marker=markers[k % len(markers)], label=text)
            for r in good:
                ax.annotate(r["point"], (r["wall_s"], r[key]), fontsize=6,
                            xytext=(3, 3), textcoords="offset points")
            if failed:
                ax.plot([r["wall_s"] for r in failed], [top] * len(failed),
                        "x", color=line.get_color(), markersize=9)
        if name in LIVING:
            for key_, reference, bar, _, target in LIVING[name]["observables"]:
                if key == "error_" + key_:
                    ax.axhline(abs(bar / reference), color="grey", lw=0.8,
                               ls=":")
                    ax.annotate("reference error bar",
                                (ax.get_xlim()[0], abs(bar / reference)),
                                fontsize=6, color="grey", xytext=(4, 2),
                                textcoords="offset points")
                    ax.axhline(target, color="red", lw=0.8, ls="--")
                    ax.annotate("scene's target", (ax.get_xlim()[0], target),
                                fontsize=6, color="red", xytext=(4, 2),
                                textcoords="offset points")
        if name == "static_bridge":
            ax.axhline(STATIC_TARGET, color="red", lw=0.8, ls="--")
            ax.annotate("scene's target", (ax.get_xlim()[0], STATIC_TARGET),
                        fontsize=6, color="red", xytext=(4, 2),
                        textcoords="offset points")
        if name.startswith("pfhub_1b") and note:
            ax.axhline(note, color="grey", lw=0.8, ls=":")
            ax.annotate("reference error bar", (ax.get_xlim()[0], note),
                        fontsize=6, color="grey", xytext=(4, 2),
                        textcoords="offset points")
        ax.set_xlabel("wall time (s, this machine)")
        ax.set_ylabel(label)
        ax.grid(True, which="both", lw=0.3)
    handles, labels = axes[0][0].get_legend_handles_labels()
    columns = max(1, min(2 * len(keys), len(labels)))
    fig.legend(handles, labels, fontsize=7, loc="lower center",
               ncol=columns, frameon=False)
    fig.suptitle("work-precision: %s" % name)
    rows_of_legend = math.ceil(len(labels) / columns)
    fig.tight_layout(rect=(0, 0.045 * rows_of_legend + 0.02, 1, 1))
    fig.savefig(path, dpi=130)


def level_of(family):
    """The model level of a family: its first word if that names a reduced
    level, else the phase field: 3D if "3D" is a word of the name before its
    first comma (on the cubic-cell cylinder if the name says so), 2D
    otherwise."""
    first = family.split(" ")[0]
    if first in ("ode", "quasistatic"):
        return first
    if "3D" not in family.split(",")[0].split():
        return "phasefield"
    return "phasefield 3D, cubic cells" if "cubic cells" in family \
        else "phasefield 3D"


def cheapest(rows, key, target, bar=0.0):
    """The cheapest completed row whose error on key meets target even if
    the reference is off by its error bar."""
    good = [r for r in rows if r["status"] == "completed" and
            isinstance(r.get(key), float) and r[key] + bar <= target]
    return min(good, key=lambda r: r["wall_s"]) if good else None


def levels_chart(out, path):
    """All living scenes on one chart: the error of each observable against
    the wall time, one marker per model level; prints, per observable, the
    cheapest set-up that meets the scene's target (with the reference's
    error bar added to its error)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    # (scene, CSV error column, title, relative error bar of the reference,
    # target); the static bridge's reference is the sharp-interface bridge
    # itself, solved to round-off
    panels = [(name, "error_" + key, "%s: %s" % (name, key),
               abs(bar / reference), target)
              for name in LIVING
              for key, reference, bar, _, target in
              LIVING[name]["observables"]]
    panels.append(("static_bridge", "error", "static_bridge: R1 and r_c",
                   0.0, STATIC_TARGET))
    columns = 3
    fig, axes = plt.subplots(math.ceil(len(panels) / columns), columns,
                             figsize=(4.2 * columns, 3.4 *
                                      math.ceil(len(panels) / columns)),
                             squeeze=False)
    style = {"ode": ("s", "tab:green"), "quasistatic": ("D", "tab:orange"),
             "phasefield": ("o", "tab:blue"), "phasefield 3D": ("^", "tab:red"),
             "phasefield 3D, cubic cells": ("v", "darkred")}
    drawn = set()
    print("| scene | observable | target | cheapest set-up that meets it | "
          "error | wall s |")
    print("|---|---|---|---|---|---|")
    for ax, (name, error_key, title, bar, target) in zip(axes.flat, panels):
        csv_path = os.path.join(out, "work_precision_%s.csv" % name)
        rows = read_csv(csv_path) if os.path.exists(csv_path) else []
        if name == "static_bridge":
            # one curve per level: the scene's own set-up at each eps
            rows = [r for r in rows if r["family"] in STATIC_LEVEL_FAMILIES]
        for level, (marker, colour) in style.items():
            points = sorted([r for r in rows if level_of(r["family"]) == level
                             and r["status"] == "completed" and
                             isinstance(r.get(error_key), float) and
                             r[error_key] > 0], key=lambda r: r["wall_s"])
            if points:
                ax.loglog([r["wall_s"] for r in points],
                          [r[error_key] for r in points], "-" + marker,
                          color=colour, label=level)
                for r in points:
                    ax.annotate(r["point"] if level.startswith("phasefield")
                                else "",
                                (r["wall_s"], r[error_key]), fontsize=6,
                                xytext=(3, 3), textcoords="offset points")
            if points:
                drawn.add(level)
            missing = [r for r in rows if level_of(r["family"]) == level
                       and r["status"] in ("completed", "no prediction") and
                       not (isinstance(r.get(error_key), float) and
                            math.isfinite(r[error_key]))]
            exact = [r for r in rows if level_of(r["family"]) == level
                     and r["status"] == "completed" and
                     r.get(error_key) == 0.0]
            note = "%s: not predicted" % level if missing else \
                "%s: the reference itself, %.1f s" % (
                    level, exact[0]["wall_s"]) if exact else ""
            if note:
                ax.annotate(note, (0.02, 0.02 + 0.07 *
                            list(style).index(level)), xycoords="axes fraction",
                            fontsize=6, color=colour)
        ax.axhline(target, color="red", lw=0.8, ls="--")
        if bar > 0:
            ax.axhline(bar, color="grey", lw=0.8, ls=":")
        ax.set_title(title, fontsize=8)
        ax.set_xlabel("wall time (s)", fontsize=7)
        ax.set_ylabel("relative error", fontsize=7)
        ax.tick_params(labelsize=6)
        ax.grid(True, which="both", lw=0.3)
        best = cheapest(rows, error_key, target, bar)
        print("| %s | %s | %g %% | %s | %s | %s |" % (
            name, title.split(": ", 1)[1], 100 * target,
            "%s, %s" % (best["family"], best["point"]) if best else "none",
            "%.2g %%" % (100 * best[error_key]) if best else "-",
            "%.1f" % best["wall_s"] if best else "-"))
    for ax in list(axes.flat)[len(panels):]:
        ax.axis("off")
    handles = [plt.Line2D([], [], marker=m, color=c, label=level)
               for level, (m, c) in style.items() if level in drawn] + [
        plt.Line2D([], [], color="red", ls="--", label="scene's target"),
        plt.Line2D([], [], color="grey", ls=":",
                   label="error bar of the converged value")]
    fig.legend(handles=handles, fontsize=7, loc="lower center", ncol=6,
               frameon=False)
    fig.suptitle("model levels: error against cost on the scenes of prm/")
    fig.tight_layout(rect=(0, 0.05, 1, 1))
    fig.savefig(path, dpi=130)
    print("wrote %s" % path)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scene", required=True,
                        choices=sorted(SCENES) + ["levels"],
                        help="'levels': the model-level chart of the living "
                        "scenes, drawn from their CSVs in --out")
    parser.add_argument("--out", default=os.path.join(ROOT, "output",
                                                      "work_precision"))
    parser.add_argument("--reference", default=None,
                        help="PFHub F_ref: a run directory or '1e2=F,1e3=F'")
    parser.add_argument("--reference-error", type=float, default=None,
                        help="PFHub: the reference's error bar (drawn)")
    parser.add_argument("--family", action="append",
                        help="run only these families (by name) and merge "
                        "them into the CSV")
    parser.add_argument("--point", action="append",
                        help="with --family: run only these points (by "
                        "label) and merge them into the CSV")
    parser.add_argument("--from-csv", action="store_true",
                        help="redraw from the CSV without running (the "
                        "living scenes' errors are recomputed against the "
                        "converged values above)")
    args = parser.parse_args()
    if args.scene == "levels":
        levels_chart(args.out, os.path.join(args.out, "model_levels.png"))
        return 0
    scene = SCENES[args.scene]
    os.makedirs(os.path.join(args.out, "runs"), exist_ok=True)
    csv_path = os.path.join(args.out, "work_precision_%s.csv" % args.scene)
    png_path = os.path.join(args.out, "work_precision_%s.png" % args.scene)

    if args.from_csv:
        rows = read_csv(csv_path)
        if args.scene.startswith("pfhub_1b") and args.reference:
            # the errors against another reference, from the F in the CSV
            times = times_of(args.scene)
            reference, source = parse_reference(args.reference, times)
            print("F_ref: %s (%s)" % (reference, source))
            for row in rows:
                for t in times:
                    F = row.get("F_%g" % t)
                    if isinstance(F, float):
                        row["error_%g" % t] = abs(F - reference[t])
                if isinstance(row.get("error_%g" % times[-1]), float):
                    row["error"] = row["error_%g" % times[-1]]
            sis.write_csv(csv_path, rows)
        if args.scene in LIVING:
            # the errors against the converged values of this script, from
            # the observables in the CSV
            for row in rows:
                if row["status"] == "completed":
                    living_errors(row, scene["observables"])
            sis.write_csv(csv_path, rows)
    else:
        reference = None
        if args.scene.startswith("pfhub_1b"):
            if not args.reference:
                parser.error("%s needs --reference" % args.scene)
            reference, source = parse_reference(args.reference,
                                                times_of(args.scene))
            print("F_ref: %s (%s)" % (reference, source))
        print("load average before: %s" % load_average())
        rows = []
        order = list(scene["families"])
        kept = []
        def selected(family, point):
            return (not args.family or family in args.family) and \
                (not args.point or point in args.point)
        if args.family and os.path.exists(csv_path):
            # merge: the other rows stay as they were measured
            kept = [r for r in read_csv(csv_path)
                    if not selected(r["family"], r["point"])]
        for family, points in scene["families"].items():
            if args.family and family not in args.family:
                continue
            for label, sets in points:
                if not selected(family, label):
                    continue
                if not family.startswith("FEniCSx"):
                    sets = case_sets(args.scene, scene) + list(sets)
                row = run_point(args.scene, scene, family, label, sets,
                                args.out, reference)
                rows.append(row)
                print("%-42s %-10s %-9s %8.1f s  error %s  (load %s)" % (
                    family, label, row["status"], row["wall_s"],
                    row.get("error", "-"), row["load_after"]), flush=True)
                # after every run: a stopped sweep keeps what it measured
                sis.write_csv(csv_path, sorted(
                    kept + rows, key=lambda r: order.index(r["family"])
                    if r["family"] in order else len(order)))
        print("load average after: %s" % load_average())
        rows = read_csv(csv_path)
    plot(args.scene, rows, png_path, args.reference_error)
    print("wrote %s and %s" % (csv_path, png_path))
    keys = [k for k, _ in error_keys(args.scene)]
    print("| family | point | status | wall s | " + " | ".join(keys) + " |")
    print("|---" * (4 + len(keys)) + "|")
    for r in rows:
        print("| %s | %s | %s | %.1f | %s |" % (
            r["family"], r["point"], r["status"], r["wall_s"], " | ".join(
                "%.3g" % r[k] if isinstance(r.get(k), float) else "-"
                for k in keys)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
