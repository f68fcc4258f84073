#!/usr/bin/python3
"""PFHub benchmark 1b in FEniCSx: the peer curve of the work-precision chart.

The algorithm of DOLFINx's Cahn-Hilliard demo, adapted to PFHub 1b: mixed
P1 x P1 elements for (c, mu) on a triangulated square [0,200]^2 (each square
of an n x n grid cut into two triangles), the theta-method in time (theta =
1/2, Crank-Nicolson: mu at t_{n+theta} in the flux, the chemical potential
equation at t_{n+1}), Newton's method with an incremental convergence
criterion and MUMPS LU for every Newton update. It solves
    dc/dt = div(M grad mu),   mu = f'(c) - kappa lap c,
with f = rho (c - c_alpha)^2 (c_beta - c)^2, rho = 5, c_alpha = 0.3,
c_beta = 0.7, kappa = 2, M = 5, no-flux boundaries and the benchmark's
cosine initial field, and writes F(t) = int f + kappa/2 |grad c|^2.

The demo takes fixed steps; the time step here is adaptive, so the peer is
not handicapped by a step chosen for the early transient: the local error is
estimated from the difference between the Crank-Nicolson solution and the
quadratic extrapolation of the last three levels (both O(dt^3) per step, a
Milne-type device), a step whose max-norm estimate in c exceeds --tolerance
is rejected, and the next step is dt (tolerance/estimate)^(1/3) times 0.9,
limited to [0.2, 2] dt. A step whose Newton iteration fails is cut by 4.

  mpirun -np 2 /usr/bin/python3 postprocess/peers/fenicsx_pfhub1b.py \
      --cells 100 --tolerance 1e-3 --end-time 1000 --output DIR

Writes DIR/timeseries.csv (t, F, dt, Newton iterations) at the output times
(every --interval, default 100) and DIR/summary.json (wall time, steps,
rejected steps, Newton iterations, DoFs, F at the output times, status).
Needs Debian's python3-dolfinx (DOLFINx 0.5).
"""
import argparse
import json
import logging
import os
import sys
import time

import numpy as np
from mpi4py import MPI
from petsc4py import PETSc

import ufl
from dolfinx import fem, log, mesh
import dolfinx.fem.petsc  # noqa: F401 (fem.petsc)
from dolfinx.fem.petsc import NonlinearProblem
from dolfinx.nls.petsc import NewtonSolver

RHO, C_ALPHA, C_BETA, KAPPA, MOBILITY = 5.0, 0.3, 0.7, 2.0, 5.0
LENGTH = 200.0


def initial_c(x):
    """The benchmark's initial field, x measured from the lower left corner."""
    return 0.5 + 0.01 * (
        np.cos(0.105 * x[0]) * np.cos(0.11 * x[1])
        + (np.cos(0.13 * x[0]) * np.cos(0.087 * x[1])) ** 2
        + np.cos(0.025 * x[0] - 0.15 * x[1]) * np.cos(0.07 * x[0] - 0.02 * x[1]))


def parse_arguments():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cells", type=int, default=100,
                        help="squares per side (each cut into 2 triangles)")
    parser.add_argument("--tolerance", type=float, default=1e-3,
                        help="local error tolerance (max norm of c) per step")
    parser.add_argument("--fixed-dt", type=float, default=None,
                        help="take fixed steps of this size instead")
    parser.add_argument("--initial-dt", type=float, default=1e-2)
    parser.add_argument("--max-dt", type=float, default=50.0)
    parser.add_argument("--end-time", type=float, default=1000.0)
    parser.add_argument("--interval", type=float, default=100.0)
    parser.add_argument("--newton-tolerance", type=float, default=1e-6,
                        help="relative tolerance of the Newton update")
    parser.add_argument("--output", required=True)
    args = parser.parse_args()
    for name in ("cells", "tolerance", "initial_dt", "max_dt", "end_time",
                 "interval", "newton_tolerance"):
        if not getattr(args, name) > 0:
            parser.error("--%s must be > 0" % name.replace("_", "-"))
    if args.fixed_dt is not None and not args.fixed_dt > 0:
        parser.error("--fixed-dt must be > 0")
    return args


class Problem:
    """The theta-method residual and the energy on one mesh."""

    def __init__(self, n):
        comm = MPI.COMM_WORLD
        self.mesh = mesh.create_rectangle(
            comm, [np.array([0.0, 0.0]), np.array([LENGTH, LENGTH])], [n, n],
            mesh.CellType.triangle)
        P1 = ufl.FiniteElement("Lagrange", self.mesh.ufl_cell(), 1)
        self.space = fem.FunctionSpace(self.mesh, P1 * P1)
        self.u = fem.Function(self.space)       # (c, mu) at t_{n+1}
        self.u0 = fem.Function(self.space)      # at t_n
        self.u1 = fem.Function(self.space)      # at t_{n-1}
        self.u2 = fem.Function(self.space)      # at t_{n-2}
        self.dt = fem.Constant(self.mesh, PETSc.ScalarType(1.0))
        theta = 0.5

        q, v = ufl.TestFunctions(self.space)
        c, mu = ufl.split(self.u)
        c0, mu0 = ufl.split(self.u0)
        c_var = ufl.variable(c)
        f = RHO * (c_var - C_ALPHA) ** 2 * (C_BETA - c_var) ** 2
        dfdc = ufl.diff(f, c_var)
        mu_mid = (1.0 - theta) * mu0 + theta * mu
        residual = (
            ufl.inner(c - c0, q) * ufl.dx
            + self.dt * MOBILITY * ufl.inner(ufl.grad(mu_mid), ufl.grad(q)) * ufl.dx
            + ufl.inner(mu, v) * ufl.dx
            - ufl.inner(dfdc, v) * ufl.dx
            - KAPPA * ufl.inner(ufl.grad(c), ufl.grad(v)) * ufl.dx)
        self.problem = NonlinearProblem(residual, self.u)

        c_e, _ = ufl.split(self.u)
        energy = (RHO * (c_e - C_ALPHA) ** 2 * (C_BETA - c_e) ** 2
                  + 0.5 * KAPPA * ufl.inner(ufl.grad(c_e), ufl.grad(c_e))) * ufl.dx
        self.energy_form = fem.form(energy)

        self.c_space, self.c_dofs = self.space.sub(0).collapse()
        self.n_dofs = self.space.dofmap.index_map.size_global * \
            self.space.dofmap.index_map_bs

    def set_initial(self):
        """c from the benchmark; mu = f'(c) - kappa lap c as its L2
        projection (the first Crank-Nicolson step uses mu at t = 0)."""
        self.u.sub(0).interpolate(initial_c)
        self.u.x.scatter_forward()
        mu_space, mu_dofs = self.space.sub(1).collapse()
        c0 = self.u.sub(0)
        c_var = ufl.variable(c0)
        dfdc = ufl.diff(RHO * (c_var - C_ALPHA) ** 2 * (C_BETA - c_var) ** 2,
                        c_var)
        w, v = ufl.TrialFunction(mu_space), ufl.TestFunction(mu_space)
        projection = fem.petsc.LinearProblem(
            ufl.inner(w, v) * ufl.dx,
            (ufl.inner(dfdc, v) + KAPPA * ufl.inner(ufl.grad(c0), ufl.grad(v)))
            * ufl.dx,
            petsc_options={"ksp_type": "preonly", "pc_type": "lu",
                           "pc_factor_mat_solver_type": "mumps"})
        mu0 = projection.solve()
        self.u.x.array[mu_dofs] = mu0.x.array
        self.u.x.scatter_forward()
        for w in (self.u0, self.u1, self.u2):
            w.x.array[:] = self.u.x.array

    def energy(self):
        local = fem.assemble_scalar(self.energy_form)
        return self.mesh.comm.allreduce(local, op=MPI.SUM)

    def max_c_difference(self, a):
        """max |c - a_c| over the owned nodes (a is an array on the space)."""
        local = np.max(np.abs(self.u.x.array[self.c_dofs] - a[self.c_dofs]),
                       initial=0.0)
        return self.mesh.comm.allreduce(local, op=MPI.MAX)


def make_solver(problem, rtol):
    solver = NewtonSolver(MPI.COMM_WORLD, problem.problem)
    solver.convergence_criterion = "incremental"
    solver.rtol = rtol
    solver.max_it = 25
    solver.report = False
    ksp = solver.krylov_solver
    opts = PETSc.Options()
    prefix = ksp.getOptionsPrefix()
    opts[f"{prefix}ksp_type"] = "preonly"
    opts[f"{prefix}pc_type"] = "lu"
    opts[f"{prefix}pc_factor_mat_solver_type"] = "mumps"
    ksp.setFromOptions()
    return solver


def extrapolate(p, t_levels, t_new):
    """Quadratic (or, with two levels, linear) extrapolation of the c part."""
    a = p.u0.x.array
    if len(t_levels) < 2:
        return a.copy()
    b = p.u1.x.array
    t0, t1 = t_levels[-1], t_levels[-2]
    if len(t_levels) < 3:
        return a + (t_new - t0) / (t0 - t1) * (a - b)
    c = p.u2.x.array
    t2 = t_levels[-3]
    l0 = (t_new - t1) * (t_new - t2) / ((t0 - t1) * (t0 - t2))
    l1 = (t_new - t0) * (t_new - t2) / ((t1 - t0) * (t1 - t2))
    l2 = (t_new - t0) * (t_new - t1) / ((t2 - t0) * (t2 - t1))
    return l0 * a + l1 * b + l2 * c


def main():
    args = parse_arguments()
    comm = MPI.COMM_WORLD
    rank = comm.rank
    log.set_log_level(log.LogLevel.WARNING)
    logging.getLogger().setLevel(logging.WARNING)  # FFCx's JIT messages
    if rank == 0:
        os.makedirs(args.output, exist_ok=True)
    comm.barrier()

    start = time.perf_counter()
    p = Problem(args.cells)
    p.set_initial()
    solver = make_solver(p, args.newton_tolerance)

    fixed = args.fixed_dt is not None
    dt = args.fixed_dt if fixed else args.initial_dt
    t, steps, rejected, newton = 0.0, 0, 0, 0
    t_levels = [0.0]
    rows = [(0.0, p.energy(), 0.0, 0)]
    next_output = args.interval
    status, reason = "completed", ""
    min_dt = 1e-10

    while t < args.end_time * (1 - 1e-12):
        step = min(dt, args.max_dt if not fixed else dt, next_output - t,
                   args.end_time - t)
        p.dt.value = step
        predicted = extrapolate(p, t_levels, t + step)
        p.u.x.array[:] = predicted
        try:
            iterations, converged = solver.solve(p.u)
        except RuntimeError:
            iterations, converged = solver.max_it, False
        newton += iterations
        if not converged or not np.all(np.isfinite(p.u.x.array)):
            if fixed:
                status, reason = "failed", "Newton did not converge at t = %g" % t
                break
            rejected += 1
            dt = step / 4
            p.u.x.array[:] = p.u0.x.array
            if dt < min_dt:
                status, reason = "failed", "time step below %g at t = %g" % (min_dt, t)
                break
            continue
        if not fixed and len(t_levels) >= 3:
            error = p.max_c_difference(predicted)
            factor = 0.9 * (args.tolerance / max(error, 1e-300)) ** (1.0 / 3.0)
            factor = min(2.0, max(0.2, factor))
            if error > args.tolerance:
                rejected += 1
                dt = step * factor
                p.u.x.array[:] = p.u0.x.array
                continue
            # a step shortened to land on an output time does not shrink dt
            dt = step * factor if step >= dt * (1 - 1e-12) else max(
                dt, step * factor)
        # accept
        t += step
        steps += 1
        p.u2.x.array[:] = p.u1.x.array
        p.u1.x.array[:] = p.u0.x.array
        p.u0.x.array[:] = p.u.x.array
        t_levels = (t_levels + [t])[-3:]
        if abs(t - next_output) <= 1e-9 * max(1.0, t):
            rows.append((t, p.energy(), step, newton))
            next_output += args.interval
            if rank == 0:
                print("t = %10.4g  F = %.6f  steps = %d (%d rejected)" %
                      (t, rows[-1][1], steps, rejected), flush=True)
    wall = time.perf_counter() - start

    if rank == 0:
        with open(os.path.join(args.output, "timeseries.csv"), "w") as f:
            f.write("t,energy,dt,newton_iterations\n")
            for row in rows:
                f.write("%.10g,%.10g,%.6g,%d\n" % row)
        summary = dict(
            code="FEniCSx %s, P1xP1 triangles, theta = 1/2, Newton + MUMPS"
            % __import__("dolfinx").__version__,
            cells=args.cells, n_dofs=int(p.n_dofs), ranks=comm.size,
            tolerance=None if fixed else args.tolerance,
            fixed_dt=args.fixed_dt, end_time=args.end_time, t_final=t,
            steps=steps, rejected_steps=rejected, newton_iterations=newton,
            wall_s=wall, status=status, failure_reason=reason,
            energy={"%g" % r[0]: r[1] for r in rows})
        with open(os.path.join(args.output, "summary.json"), "w") as f:
            json.dump(summary, f, indent=1)
    return 0 if status == "completed" else 1


if __name__ == "__main__":
    sys.exit(main())
