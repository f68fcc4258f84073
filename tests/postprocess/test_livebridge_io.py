#!/usr/bin/python3
"""Tests of postprocess/livebridge_io.py against real livebridge runs.

Runs livebridge (from $LIVEBRIDGE, else build/livebridge) at level ode:
the parameters.prm parser must give back what the run was given, the
Python cylinder model must reproduce the C++ one (R1(t), k_um_per_h,
rupture time), and the timeseries.csv reader must keep empty cells as NaN.
Also the Richardson extrapolation of postprocess/epsilon_study.py.
"""
import os
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "postprocess"))

import numpy as np  # noqa: E402

import epsilon_study  # noqa: E402
import livebridge_io as lio  # noqa: E402

BRIDGE = os.path.join(lio.PRM_DIR, "bridge.prm")
SMALL = os.path.join(lio.PRM_DIR, "small_bridge.prm")


class RealRuns(unittest.TestCase):
    """Three ode runs: a growing bridge with non-default biology and an
    early spreading phase, the same without it, and a rupturing one."""

    @classmethod
    def setUpClass(cls):
        cls.work = tempfile.TemporaryDirectory(prefix="livebridge_io_test_", dir=os.getcwd())
        biology = {"Biology/Doubling time": "21",
                   "Biology/Proliferation depth": "35",
                   "Biology/Film thickness": "12",
                   "Biology/Spreading velocity": "17"}
        cls.early = os.path.join(cls.work.name, "early")
        lio.run_livebridge(BRIDGE, cls.early, dict(
            biology, **{"Model/Level": "ode",
                        "Biology/Early phase duration": "10",
                        "Biology/Early spreading velocity": "9",
                        "Output/Interval": "0.5"}))
        cls.plain = os.path.join(cls.work.name, "plain")
        lio.run_livebridge(BRIDGE, cls.plain, dict(
            biology, **{"Model/Level": "ode"}))
        cls.small = os.path.join(cls.work.name, "small")
        lio.run_livebridge(SMALL, cls.small, [
            "Model/Level=ode", "Model/Rupture radius=20",
            "Biology/Early phase duration=10"])

    @classmethod
    def tearDownClass(cls):
        cls.work.cleanup()

    # -- the parser ---------------------------------------------------------

    def test_parameters_are_those_of_the_run(self):
        p = lio.read_parameters(self.early)
        self.assertEqual(p["Model/Level"], "ode")
        self.assertEqual(p.float("Biology/Doubling time"), 21.0)
        self.assertEqual(p.float("Biology/Early phase duration"), 10.0)
        self.assertEqual(p.float("Output/Interval"), 0.5)
        # not overridden: the value of prm/bridge.prm
        source = lio.read_parameters(BRIDGE)
        self.assertEqual(p.float("Geometry/Aggregate radius"),
                         source.float("Geometry/Aggregate radius"))
        # nested subsections, booleans
        self.assertGreater(
            p.float("Phase field/Time stepping/Initial time step"), 0)
        self.assertIn(p.get("Model/Stop at rupture", bool), (True, False))
        with self.assertRaises(lio.RunFileError):
            p.get("Biology/No such parameter")
        with self.assertRaises(lio.RunFileError):
            p.float("Model/Level")

    def test_biology_of_the_run(self):
        bio = lio.Run(self.early).biology
        self.assertEqual(bio, lio.Biology(21.0, 35.0, 12.0, 17.0, 9.0, 10.0))

    def test_parser_syntax(self):
        p = lio.parse_parameters(
            "# comment\n"
            "subsection A  B   # trailing comment\n"
            "  set  x y = 1.5 # default: 2\n"
            "  set text = a\\#b\n"
            "  set long = 1, \\\n"
            "             2\n"
            "  subsection C\n"
            "    set z =\n"
            "  end\n"
            "end\n"
            "set top = yes\n")
        self.assertEqual(p.values, {"A B/x y": "1.5", "A B/text": "a#b",
                                    "A B/long": "1, 2", "A B/C/z": "",
                                    "top": "yes"})
        self.assertTrue(p.get("top", bool))
        for text in ("subsection A\nset x = 1\n", "end\n",
                     "subsection A\nx = 1\nend\n"):
            with self.assertRaises(lio.RunFileError):
                lio.parse_parameters(text)

    # -- the cylinder model against the C++ one ------------------------------

    def test_model_k_is_the_summary_k(self):
        run = lio.Run(self.plain)
        self.assertFalse(run.summary["ruptured"])
        k = run.model.k()
        self.assertAlmostEqual(run.summary["k_um_per_h"], k, delta=1e-9)
        bio = run.biology
        self.assertAlmostEqual(
            k, bio.proliferation_depth / bio.doubling_time
            - 2 * bio.film_thickness * bio.spreading_velocity
            / run.summary["b_um"], delta=1e-12)

    def test_model_radius_with_early_phase(self):
        run = lio.Run(self.early)
        t, R1 = run.series["t_h"], run.series["R1_um"]
        model = run.model
        self.assertEqual(model.biology.early_phase_duration, 10.0)
        self.assertLess(np.max(np.abs(model.radius(t) - R1)), 1e-8)
        # k_um_per_h fits R1(t) of the piecewise-linear model
        self.assertAlmostEqual(
            lio.fitted_slope(t, model.radius(t)),
            run.summary["k_um_per_h"], delta=1e-9)
        self.assertNotAlmostEqual(model.k(0.0), model.k(), delta=1e-3)

    def test_model_rupture_time(self):
        run = lio.Run(self.small)
        self.assertTrue(run.summary["ruptured"])
        rupture_radius = run.parameters.float("Model/Rupture radius")
        self.assertAlmostEqual(run.model.rupture_time(rupture_radius),
                               run.summary["t_rupture_h"], delta=1e-9)
        self.assertAlmostEqual(
            lio.thinning_velocity(run.series, run.summary),
            run.summary["k_um_per_h"], delta=1e-9)

    def test_critical_gap_of_the_paper(self):
        # alpha = 1/t_d: with the paper's values b_crit = 240 µm (its text
        # on eq. 2); alpha = ln 2 / t_d would give 346 µm.
        bio = lio.Biology()
        self.assertAlmostEqual(lio.critical_gap(bio), 240.0, delta=1e-9)
        self.assertAlmostEqual(lio.cylinder_k(bio, lio.critical_gap(bio)),
                               0.0, delta=1e-12)
        self.assertAlmostEqual(lio.critical_aggregate_radius(bio, 0.2),
                               150.0, delta=1e-9)

    # -- the csv reader --------------------------------------------------------

    def test_timeseries_columns_and_empty_cells(self):
        series = lio.read_timeseries(self.plain)
        with open(os.path.join(self.plain, "timeseries.csv")) as f:
            header = f.readline().strip().split(",")
            rows = [line.rstrip("\n").split(",") for line in f]
        self.assertEqual(list(series), header)
        for i, name in enumerate(header):
            self.assertEqual(len(series[name]), len(rows))
            empty = np.array([row[i] == "" for row in rows])
            self.assertTrue(np.array_equal(np.isnan(series[name]), empty),
                            name)
        # the ode level computes no mesh and no R2: those cells are empty
        self.assertTrue(np.all(np.isnan(series["n_cells"])))
        self.assertTrue(np.all(np.diff(series["t_h"]) > 0))
        R1 = header.index("R1_um")
        self.assertEqual(float(series["R1_um"][3]), float(rows[3][R1]))

    def test_timeseries_errors(self):
        with tempfile.TemporaryDirectory(dir=os.getcwd()) as d:
            path = os.path.join(d, "timeseries.csv")
            for text in ("t_h,R1_um\n1,2\n3\n", "t_h,R1_um\n1,x\n",
                         "R1_um\n1\n2\n", "t_h,R1_um\n"):
                with open(path, "w") as f:
                    f.write(text)
                with self.assertRaises(lio.RunFileError):
                    lio.read_timeseries(d)

    # -- run_info.json and the runner -----------------------------------------

    def test_run_info(self):
        info = lio.read_run_info(self.plain)
        self.assertEqual(info["ranks"], 1)
        self.assertEqual(info["parameter_file"], os.path.abspath(BRIDGE))
        self.assertEqual(info["command_line"][-3:],
                         ["--output", self.plain, BRIDGE])

    def test_runner_reports_bad_input(self):
        out = os.path.join(self.work.name, "bad")
        with self.assertRaises(lio.LivebridgeError) as caught:
            lio.run_livebridge(BRIDGE, out, {"Biology/Doubling time": "-1"})
        self.assertEqual(caught.exception.returncode, 2)
        self.assertIn("Doubling time", caught.exception.message)
        self.assertFalse(os.path.exists(out))


class Extrapolation(unittest.TestCase):
    """epsilon_study.extrapolate: Richardson from three rows."""

    def test_recovers_limit_and_order(self):
        for ratio, p in ((2.0, 1.0), (2.0, 2.0), (2 ** 0.5, 1.5)):
            eps = [1.0, ratio, ratio * ratio]  # finest first
            values = [3.0 - 0.7 * e ** p for e in eps]
            x, bar, order = epsilon_study.extrapolate(values, ratio)
            self.assertAlmostEqual(x, 3.0, places=10)
            self.assertAlmostEqual(order, p, places=10)
            self.assertAlmostEqual(bar, 0.7, places=10)

    def test_refuses_diverging_or_oscillating_rows(self):
        self.assertIsNone(epsilon_study.extrapolate([1.0, 1.5, 1.7], 2))
        self.assertIsNone(epsilon_study.extrapolate([1.0, 1.2, 0.9], 2))


if __name__ == "__main__":
    unittest.main()
