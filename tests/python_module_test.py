#!/usr/bin/env python3
"""The Python module `pullbounds` against the C++ stage binaries and against
tools/read_table.py (an independent h5py + numpy reader), and the README's
Python examples run as written.

usage: python_module_test.py BUILD_DIR SOURCE_DIR WORK_DIR
(ctest runs it with PYTHONPATH=BUILD_DIR/python).
"""
import json
import os
import re
import shutil
import subprocess
import sys
import unittest
import warnings

import numpy as np

BUILD, SOURCE, WORK = (os.path.abspath(p) for p in sys.argv[1:4])
del sys.argv[1:4]
BIN = os.path.join(BUILD, "bin")
ACRYLIC = os.path.join(SOURCE, "tables", "acrylic.h5")

import pullbounds as pb  # noqa: E402
from pullbounds import read_table  # noqa: E402  (the package carries tools/read_table.py)


def run(*args):
    p = subprocess.run([os.path.join(BIN, args[0]), *args[1:]], capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr


class TableAndCurves(unittest.TestCase):
    def setUp(self):
        self.t = pb.Table.open(ACRYLIC)
        self.ref = read_table.Table(ACRYLIC)

    def test_fits_equal_the_independent_reader(self):
        rho = np.linspace(-7.0, 7.0, 1001)
        obj = self.t.objects()[0]
        checked = 0
        for k in range(len(self.t.contacts(obj))):
            for key in self.t.class_keys:
                c, r = self.t.curves(obj, k, key), self.ref.curves(obj, k, key)
                self.assertEqual(c.feasible, r.feasible)
                self.assertEqual(c.dominates, r.dominates)  # the shipped acrylic table: "outer"
                if r.outer_rho is not None:
                    np.testing.assert_array_equal(c.outer_cell_rho, r.outer_rho)
                np.testing.assert_array_equal(c.omega_lo, r.omega_lo)
                np.testing.assert_array_equal(c.omega_hi, r.omega_hi)
                np.testing.assert_array_equal(c.rho, r.rho)
                if not c.feasible:
                    continue
                np.testing.assert_allclose(c.upper(rho), r.upper(rho), rtol=0, atol=1e-11)
                np.testing.assert_allclose(c.lower(rho), r.lower(rho), rtol=0, atol=1e-11)
                # Certified curves: the module's (tabulated fit, ~1e-8 above the
                # series) against the reader's own envelope (the series itself).
                cu, cl = c.certified_upper(rho), c.certified_lower(rho)
                np.testing.assert_allclose(cu, r.certified_upper(rho), rtol=0, atol=1e-6)
                np.testing.assert_allclose(cl, r.certified_lower(rho), rtol=0, atol=1e-6)
                self.assertTrue(np.all(cu <= c.upper(rho) + 1e-6) and np.all(cl >= c.lower(rho) - 1e-6))
                self.assertTrue(np.all(c.certified_upper(c.rho) >= c.omega_hi - 1e-9))
                self.assertTrue(np.all(c.certified_lower(c.rho) <= c.omega_lo + 1e-9))
                checked += 1
        self.assertGreater(checked, 8)

    def test_scalars_and_shapes(self):
        c = self.t.curves(self.t.objects()[0], 0, "fraction:0.25")
        grid = np.array([[0.1, 0.2, 0.3], [-1.0, 2.0, 3.0]])
        out = c.upper(grid)
        self.assertEqual(out.shape, grid.shape)
        self.assertIsInstance(c.upper(0.2), float)
        self.assertIsInstance(c.lower(1), float)
        self.assertEqual(c.upper(0.2), out[0, 1])
        self.assertEqual(c.upper(np.float64(-1.0)), out[1, 0])
        self.assertEqual(c.lower([0.1, 0.2]).shape, (2,))
        with self.assertRaises(TypeError):
            c.upper("north")

    def test_errors_carry_the_cpp_message(self):
        with self.assertRaises(pb.TableError) as e:
            self.t.curves("nosuch", 0, "exact")
        self.assertIn("nosuch", str(e.exception))
        self.assertTrue(issubclass(pb.TableError, RuntimeError))
        os.makedirs(WORK, exist_ok=True)
        broken = os.path.join(WORK, "truncated.h5")
        with open(ACRYLIC, "rb") as f, open(broken, "wb") as g:
            g.write(f.read()[:5000])
        with self.assertRaises(pb.TableError) as e:
            pb.Table.open(broken)
        self.assertIn(broken, str(e.exception))


class Propagate(unittest.TestCase):
    def test_same_numbers_as_the_cpp_propagator(self):
        t = pb.Table.open(ACRYLIC)
        c = t.curves("acrylic", 2, "fraction_0.25")
        path = np.array([[0.05, 0.3], [0.1, -0.2], [0.0, 1.0], [0.2, 2.0]])
        os.makedirs(WORK, exist_ok=True)
        csv = os.path.join(WORK, "path.csv")
        np.savetxt(csv, path, delimiter=",", fmt="%.17g")
        out = os.path.join(WORK, "sim.csv")
        rc, _, err = run("pullbounds-simulate", "--table", ACRYLIC, "--object", "acrylic", "--contact", "2",
                         "--class", "fraction:0.25", "--path", csv, "--start", "0.3,0.2,0.1",
                         "--start-bounds", "-0.2,0.4", "--tolerance", "1e-7", "-o", out)
        self.assertEqual(rc, 0, err)
        sim = np.genfromtxt(out, delimiter=",", names=True)
        got = pb.propagate(c, (0.3, 0.2), (-0.2, 0.4), path)
        self.assertEqual(got.shape, (len(path) + 1, 5))
        for j, name in enumerate(("s", "x", "y", "lower", "upper")):
            np.testing.assert_allclose(got[:, j], sim[name], rtol=1e-12, atol=1e-12, err_msg=name)
        # The bounds contain each other's order and never cross.
        self.assertTrue(np.all(got[:, 3] <= got[:, 4]))
        # Dormand-Prince on the fits agrees with the CLI's --rates fits as well.
        out_fits = os.path.join(WORK, "sim_fits.csv")
        rc, _, err = run("pullbounds-simulate", "--table", ACRYLIC, "--object", "acrylic", "--contact", "2",
                         "--class", "fraction:0.25", "--path", csv, "--start", "0.3,0.2,0.1",
                         "--start-bounds", "-0.2,0.4", "--tolerance", "1e-7", "--rates", "fits", "-o", out_fits)
        self.assertEqual(rc, 0, err)
        sim_fits = np.genfromtxt(out_fits, delimiter=",", names=True)
        fits = pb.propagate(c, (0.3, 0.2), (-0.2, 0.4), path, rates="fits")
        np.testing.assert_allclose(fits[:, 4], sim_fits["upper"], rtol=1e-12, atol=1e-12)
        with self.assertRaises(ValueError):
            pb.propagate(c, (0.3, 0.2), (-0.2, 0.4), path, rates="exact")

    def test_bad_paths_raise_value_error(self):
        c = pb.Table.open(ACRYLIC).curves("acrylic", 0, "exact")
        for bad in (np.array([[-0.1, 0.0]]), np.array([[0.1, np.nan]]), np.zeros((3, 3)), np.zeros((0, 2))):
            with self.assertRaises(ValueError):
                pb.propagate(c, (0, 0), (0, 0), bad)


class Plan(unittest.TestCase):
    def test_same_plan_as_the_cli(self):
        t = pb.Table.open(ACRYLIC)
        r = pb.plan(t, "acrylic", (0.3, 0.3, 0.0), (0.5, 0.35, 1.0), workspace=(0.91, 0.61), steps=40)
        rc, out, err = run("pullbounds-plan", "--table", ACRYLIC, "--start", "0.3,0.3,0", "--goal", "0.5,0.35,1",
                           "--workspace", "0.91,0.61", "--steps", "40")
        self.assertEqual(rc, 0, err)
        js = json.loads(out)
        self.assertEqual(r.status, js["status"])
        self.assertEqual(r.contact, js["contact"])
        self.assertAlmostEqual(r.cost, js["cost"], delta=1e-8 * (1 + abs(js["cost"])))
        self.assertEqual(r.controls.shape, (40, 2))
        self.assertEqual(r.predicted.shape, (41, 5))
        lo, hi = js["theta_interval"]
        self.assertAlmostEqual(r.predicted[-1, 3], lo, delta=1e-8)
        self.assertAlmostEqual(r.predicted[-1, 4], hi, delta=1e-8)
        self.assertTrue(r.usable())

    def test_invalid_options_list_the_rule(self):
        t = pb.Table.open(ACRYLIC)
        with self.assertRaises(ValueError) as e:
            pb.plan(t, "acrylic", (0.3, 0.3, 0.0), (0.5, 0.35, 1.0), steps=0, d_max=5.0)
        self.assertIn("PlannerOptions::steps = 0", str(e.exception))
        self.assertIn("PlannerOptions::ddp.d_max = 5", str(e.exception))

    def test_obstacles_goal_tolerance_and_footprints(self):
        t = pb.Table.open(ACRYLIC)
        wall = np.array([[0.44, 0.0], [0.47, 0.0], [0.47, 0.42], [0.44, 0.42]])
        r = pb.plan(t, "acrylic", (0.25, 0.2, 0.0), (0.7, 0.2, 0.0), (0.91, 0.61), obstacles=[wall],
                    finger_radius=0.005)
        self.assertEqual(r.status, "planned", r.message)
        self.assertEqual(r.clearance, "clear")
        self.assertIn(r.method, ("sst", "sst+ddp"))
        self.assertEqual(len(r.footprints), len(r.controls))
        # Every node's contact lies in the cover of its segments (the finger
        # holds the object: the contact is a point of the object).
        for i, pieces in enumerate(r.footprints):
            x, y = r.predicted[i, 1], r.predicted[i, 2]
            best = min(max(0.0, float(np.min(np.hypot(h[:, 0] - x, h[:, 1] - y))) - rad) for h, rad in pieces)
            self.assertLessEqual(best, 0.2)  # loose: the hull vertices are not the nearest points
        r = pb.plan(t, "acrylic", (0.25, 0.2, 0.0), (0.7, 0.3, 1.0), (0.91, 0.61), goal_tolerance_deg=1.0)
        self.assertEqual(r.status, "planned", r.message)
        self.assertLessEqual(r.goal_deviation_deg, 1.0)
        self.assertLessEqual(r.predicted[-1, 4] - r.predicted[-1, 3], np.radians(2.0))
        with self.assertRaises(ValueError) as e:
            pb.plan(t, "acrylic", (0.25, 0.2, 0.0), (0.7, 0.3, 1.0), obstacles=[np.zeros((2, 2))])
        self.assertIn("Scene::obstacles[0]", str(e.exception))

    def test_start_outside_the_workspace_is_a_status(self):
        t = pb.Table.open(ACRYLIC)
        r = pb.plan(t, "acrylic", (2.0, 0.3, 0.0), (0.5, 0.35, 1.0), workspace=(0.91, 0.61))
        self.assertEqual(r.status, "no_plan_inside_workspace")
        self.assertIsNone(r.contact)
        self.assertEqual(r.controls.shape, (0, 2))
        self.assertFalse(r.usable())


TRIANGLE = np.array([[0.045, 0.045], [-0.0809, 0.045], [0.045, -0.08087]])


class OnlineObject(unittest.TestCase):
    def config(self, cop_yaml):
        os.makedirs(WORK, exist_ok=True)
        path = os.path.join(WORK, "tri.yaml")
        verts = ", ".join(f"[{x!r}, {y!r}]" for x, y in TRIANGLE)
        with open(path, "w") as f:
            f.write(f"""name: tri
rho: {{count: 5}}
classes: [exact, "fraction:0.5", peshkin]
objects:
  - name: tri
    outline: {{type: polygon, vertices: [{verts}]}}
    grid_spacing: 0.006
    cop: {cop_yaml}
    contacts: {{rule: points, points: [[0.045, 0.0]]}}
""")
        return path

    def test_bounds_equal_pullbounds_query(self):
        for cop_py, cop_yaml in (("centroid", "{rule: centroid}"),
                                 (("press_pull", 1 / 3), "{rule: press_pull, weight: 0.3333333333333333}"),
                                 ((0.0, 0.01), "{rule: point, point: [0.0, 0.01]}")):
            obj = pb.Object(TRIANGLE, grid_spacing=0.006, cop=cop_py)
            cfg = self.config(cop_yaml)
            supp = os.path.join(WORK, "support.csv")
            for cls in ("exact", "fraction:0.5", "peshkin"):
                rhos = np.array([-2.5, -0.3, 0.0, 1e-6, 1.2, 3.1])
                lo, hi = obj.bounds((0.045, 0.0), rhos, cls)
                for j, rho in enumerate(rhos):
                    rc, out, err = run("pullbounds-query", "--config", cfg, "--object", "tri", "--contact", "0",
                                       "--rho", repr(float(rho)), "--class", cls,
                                       *(["--support-csv", supp] if cls == "exact" else []))
                    self.assertEqual(rc, 0, err)
                    q = json.loads(out)
                    if q["status"] != "ok":
                        self.assertTrue(np.isnan(lo[j]) and np.isnan(hi[j]))
                        continue
                    tol = 1e-8 * (1 + abs(q["omega_lo"]) + abs(q["omega_hi"]))
                    self.assertAlmostEqual(lo[j], q["omega_lo"], delta=tol, msg=f"{cop_py} {cls} {rho}")
                    self.assertAlmostEqual(hi[j], q["omega_hi"], delta=tol, msg=f"{cop_py} {cls} {rho}")
                    np.testing.assert_allclose(obj.cop((0.045, 0.0)), q["cop"], rtol=0, atol=1e-15)
            np.testing.assert_array_equal(obj.support_points(), np.loadtxt(supp, delimiter=",", skiprows=1))

    def test_query_polygon_mode_equals_object_bounds(self):
        os.makedirs(WORK, exist_ok=True)
        out = os.path.join(WORK, "curve.csv")
        poly = " ".join(f"{x!r},{y!r}" for x, y in TRIANGLE)
        rc, _, err = run("pullbounds-query", "--polygon", poly, "--contact", "0.045,0", "--rho-count", "9",
                         "--class", "fraction:0.5", "--cop", "press_pull:0.25", "--grid-spacing", "0.005",
                         "--csv", out)
        self.assertEqual(rc, 0, err)
        q = np.genfromtxt(out, delimiter=",", names=True, dtype=None, encoding="utf-8")
        obj = pb.Object(TRIANGLE, grid_spacing=0.005, cop=("press_pull", 0.25))
        lo, hi = obj.bounds((0.045, 0.0), q["rho"], "fraction:0.5")
        np.testing.assert_allclose(q["rho"], np.linspace(-np.pi, np.pi, 9), rtol=0, atol=1e-15)
        np.testing.assert_allclose(lo, q["omega_lo"], rtol=0, atol=1e-8)
        np.testing.assert_allclose(hi, q["omega_hi"], rtol=0, atol=1e-8)

    def test_scalar_rho_gives_floats_and_empty_classes_nan(self):
        obj = pb.Object([TRIANGLE], cop=(0.04, 0.04))
        lo, hi = obj.bounds((0.045, 0.0), 0.4, "exact")
        self.assertIsInstance(lo, float)
        self.assertLessEqual(lo, hi)
        lo, hi = obj.bounds((0.045, 0.0), [0.4, 1.0], "fraction:0.95")
        self.assertTrue(np.all(np.isnan(lo)) and np.all(np.isnan(hi)))

    def test_rules_raise_value_error_with_the_cpp_message(self):
        bowtie = np.array([[0, 0], [0.1, 0.1], [0.1, 0], [0, 0.1]], dtype=float)
        with self.assertRaises(ValueError) as e:
            pb.Object(bowtie)
        self.assertEqual(str(e.exception), "outline[0]: polygon is not simple (edges cross or vertices repeat)")
        with self.assertRaises(ValueError):
            pb.Object(TRIANGLE, grid_spacing=-1)
        with self.assertRaises(ValueError):
            pb.Object(TRIANGLE, cop="middle")
        with self.assertRaises(ValueError):
            pb.Object(np.zeros((4, 3)))
        obj = pb.Object(TRIANGLE)
        with self.assertRaises(ValueError) as e:
            obj.bounds((1.0, 1.0), 0.1, "exact")
        self.assertIn("lies outside the object", str(e.exception))
        with self.assertRaises(ValueError):
            obj.bounds((0.045, 0.0), 0.1, "fraction:2")

    def test_cop_near_the_contact_warns_and_is_proven_outermost(self):
        # docs/theory.md 4.3's public example: the monotone searches stopped at
        # -291.9 rad/m; the true omega_lo is -429.835 (an exact LP says so).
        square = np.array([[-0.045, -0.045], [0.045, -0.045], [0.045, 0.045], [-0.045, 0.045]])
        obj = pb.Object(square, grid_spacing=0.004, cop=("press_pull", 0.99))
        self.assertIn("closer than the grid spacing", obj.advice((-0.009, -0.045)))
        self.assertEqual(pb.Object(square).advice((-0.009, -0.045)), "")
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            lo, hi = obj.bounds((-0.009, -0.045), 0.14)
        self.assertTrue(any("closer than the grid spacing" in str(w.message) for w in caught))
        self.assertLessEqual(lo, -429.8)
        self.assertGreaterEqual(lo, -429.9)
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            with self.assertRaises(UserWarning):
                obj.bounds((-0.009, -0.045), 0.14)

    def test_cop_on_the_outline_gives_bounds(self):
        # A review found 'failed (numerical)' here (singular pivots next to a
        # COR breakpoint): valid input gives bounds.
        square = np.array([[-0.045, -0.045], [0.045, -0.045], [0.045, 0.045], [-0.045, 0.045]])
        obj = pb.Object(square, grid_spacing=0.004, cop=(0.040744215107907586, 0.045))
        lo, hi = obj.bounds((-0.045, -0.027166930677336762), np.linspace(-np.pi, np.pi, 801), "exact")
        self.assertTrue(np.all(np.isfinite(lo)) and np.all(lo <= hi))

    def test_no_silent_conversions(self):
        # numpy alone would parse '0.5' and take True as 1; the CLI refuses
        # non-finite numbers, and a C string would end at a NUL.
        obj = pb.Object(TRIANGLE)
        for bad in ("0.5", b"0.5", True, ["0.5"], [0.1, True]):
            with self.assertRaises(TypeError, msg=repr(bad)):
                obj.bounds((0.045, 0.0), bad)
        for bad in (float("inf"), float("nan"), [0.1, float("inf")]):
            with self.assertRaises(ValueError, msg=repr(bad)):
                obj.bounds((0.045, 0.0), bad)
        with self.assertRaises(TypeError):
            obj.bounds(("0.045", 0.0), 0.1)
        with self.assertRaises(TypeError):
            pb.Object(TRIANGLE, cop=("press_pull", "0.5"))
        t = pb.Table.open(ACRYLIC)
        c = t.curves("acrylic", 0, "fraction:0.25")
        with self.assertRaises(TypeError):
            c.upper("0.5")
        with self.assertRaises(ValueError):
            c.upper(float("inf"))
        with self.assertRaises(TypeError):
            t.curves("acrylic", True, "fraction:0.25")
        with self.assertRaises(TypeError):
            t.curves("acrylic", 1.0, "fraction:0.25")
        self.assertEqual(t.curves("acrylic", np.int64(1), "fraction:0.25").contact, t.curves("acrylic", 1, "fraction:0.25").contact)
        with self.assertRaises(ValueError):
            pb.Table.open(ACRYLIC + "\0.txt")

    def test_class_rule_is_the_cli_rule(self):
        obj = pb.Object(TRIANGLE)
        with self.assertRaises(ValueError) as e:
            obj.bounds((0.045, 0.0), 0.1, "fraction:1e-20")
        self.assertIn("f N >= 1", str(e.exception))

    def test_in_memory_curves_propagate(self):
        obj = pb.Object(TRIANGLE, grid_spacing=0.01)
        c = obj.curves((0.045, 0.0), "fraction:0.5", samples=41)
        self.assertTrue(c.feasible)
        rho = np.linspace(-np.pi, np.pi, 301)
        lo, hi = obj.bounds((0.045, 0.0), rho, "fraction:0.5")
        self.assertTrue(np.all(c.upper(rho) >= hi - 1e-9))
        self.assertTrue(np.all(c.lower(rho) <= lo + 1e-9))
        out = pb.propagate(c, (0.0, 0.0), (0.5, 0.5), np.array([[0.3, 0.0]]))
        self.assertLessEqual(out[-1, 3], out[-1, 4])

    def test_empty_class_is_one_exception_type(self):
        # The CoP (0.04, 0.04) is near a corner: no fraction-0.95 distribution has it.
        obj = pb.Object([TRIANGLE], cop=(0.04, 0.04), grid_spacing=0.01)
        c = obj.curves((0.045, 0.0), "fraction:0.95", samples=9)
        self.assertFalse(c.feasible)
        with self.assertRaises(pb.EmptyClassError) as e:
            pb.propagate(c, (0.0, 0.0), (0.5, 0.5), np.array([[0.3, 0.0]]))
        self.assertIsInstance(e.exception, ValueError)
        self.assertIn("is empty", str(e.exception))


class Readme(unittest.TestCase):
    def test_python_examples_run_as_written(self):
        # The Python blocks of README.md and docs/python.md, as written.
        blocks = []
        for doc in ("README.md", "docs/python.md"):
            with open(os.path.join(SOURCE, doc)) as f:
                blocks += re.findall(r"```python\n(.*?)```", f.read(), re.S)
        self.assertGreater(len(blocks), 0)
        cwd = os.getcwd()
        os.makedirs(WORK, exist_ok=True)
        os.chdir(SOURCE)
        try:
            for i, code in enumerate(blocks):
                env = {"__name__": f"readme_{i}", "MPLBACKEND": "Agg"}
                os.environ["MPLBACKEND"] = "Agg"
                exec(compile(code, f"README.md python block {i}", "exec"), env)
        finally:
            os.chdir(cwd)
        for stray in ("pull.png",):
            if os.path.exists(os.path.join(SOURCE, stray)):
                shutil.move(os.path.join(SOURCE, stray), os.path.join(WORK, stray))


if __name__ == "__main__":
    unittest.main(verbosity=1)
