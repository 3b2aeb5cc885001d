"""worldcheck.py and render.py follow any system: built-in models (from
dynamics/builtin_systems.json), system files and inline system objects, and the example systems
in environments/systems; and the one way of passing a problem and a solution to both scripts.

Run: /usr/bin/python3 -m unittest discover -s tests/analysis
"""

import glob
import json
import os
import shutil
import tempfile
import unittest

from test_render import RENDER, ROOT, WORLDCHECK, png_is_nontrivial, run, synthetic_solution, wc

SYSTEMS = os.path.join(ROOT, "environments", "systems")
EXAMPLES = sorted(glob.glob(os.path.join(SYSTEMS, "*.problem.json")))

DRAG = {"name": "drag",
        "A": [[0, 0, 1, 0], [0, 0, 0, 1], [0, 0, -0.5, 0], [0, 0, 0, -0.5]],
        "B": [[0, 0], [0, 0], [1, 0], [0, 1]],
        "R": [[1, 0], [0, 1]],
        "state_names": ["px", "py", "vx", "vy"],
        "position_dimension": 2}


class TestBuiltinSystemsFile(unittest.TestCase):
    def test_the_built_in_models_with_their_dimensions_and_bounds(self):
        systems = wc.builtin_systems()
        self.assertGreaterEqual(set(systems), {"double_integrator_2d", "double_integrator_3d",
                                               "linearized_quadrotor"})
        for name, entry in systems.items():
            s = wc.validate_system(wc.BUILTIN_SYSTEMS_FILE, entry["system"], name + ".")
            self.assertEqual(len(entry["state_bounds"]["lower"]), len(s["A"]), name)
            self.assertTrue(entry["summary"], name)
        lq = systems["linearized_quadrotor"]
        self.assertEqual(len(lq["system"]["A"]), 10)
        self.assertEqual(lq["system"]["position_dimension"], 3)
        self.assertEqual(lq["state_bounds"]["upper"][3:], [2.5, 2.5, 2.5, 1.5, 1.5, 4, 4])


class TestExampleSystems(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp()

    def tearDown(self):
        shutil.rmtree(self.tmp)

    def test_the_three_examples_exist(self):
        names = {wc.load_problem(p)["system"] for p in EXAMPLES}
        self.assertEqual(names, {"triple_integrator_2d", "damped_di_2d",
                                 "double_integrator_2d_r01"})

    def test_worldcheck_and_render_read_names_dimensions_and_bounds_from_the_problem(self):
        for path in EXAMPLES:
            rc, out, err = run(WORLDCHECK, path)
            self.assertEqual(rc, 0, "%s:\n%s%s" % (path, out, err))
            p = wc.load_problem(path)
            self.assertIn("system %s" % p["system"], out)
            self.assertEqual(len(p["state_names"]), p["state_dim"])
            self.assertEqual(len(p["state_lower"]), p["state_dim"])
            sol = os.path.join(self.tmp, "sol.json")
            with open(sol, "w") as f:
                json.dump(synthetic_solution(path), f)
            png = os.path.join(self.tmp, "out.png")
            rc, _, err = run(RENDER, path, "--solution", sol, "-o", png)
            self.assertEqual(rc, 0, err)
            self.assertTrue(png_is_nontrivial(png), path)
        triple = wc.load_problem(os.path.join(SYSTEMS, "triple_integrator_2d.problem.json"))
        self.assertEqual((triple["state_dim"], triple["pos_dim"]), (6, 2))
        self.assertEqual(triple["state_names"][4:], ["ax", "ay"])
        self.assertEqual(triple["state_upper"][4:], [3.0, 3.0])


class TestInlineSystems(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp()

    def tearDown(self):
        shutil.rmtree(self.tmp)

    def write(self, name, obj):
        path = os.path.join(self.tmp, name)
        with open(path, "w") as f:
            json.dump(obj, f)
        return path

    def problem(self, system, **extra):
        prob = {"system": system, "world": os.path.join(ROOT, "environments", "worlds",
                                                        "empty_2d.json"),
                "start": [2, 2, 0, 0], "goal": [8, 8, 0, 0],
                "state_bounds": {"lower": [0, 0, -2, -2], "upper": [10, 10, 2, 2]}}
        prob.update(extra)
        return prob

    def test_inline_object_and_system_file(self):
        p = wc.load_problem(self.write("inline.json", self.problem(DRAG)))
        self.assertEqual((p["system"], p["state_dim"], p["pos_dim"]), ("drag", 4, 2))
        self.write("drag.system.json", DRAG)
        p = wc.load_problem(self.write("file.json", self.problem("drag.system.json")))
        self.assertEqual(p["state_names"], ["px", "py", "vx", "vy"])
        rc, out, err = run(WORLDCHECK, os.path.join(self.tmp, "file.json"))
        self.assertEqual(rc, 0, out + err)

    def assertBad(self, prob, *needles, solution=None):
        path = self.write("bad.json", prob)
        args = [WORLDCHECK, path] + (["--solution", solution] if solution else [])
        rc, _, err = run(*args)
        self.assertEqual(rc, 2, err)
        for needle in needles:
            self.assertIn(needle, err)
        self.assertNotIn("Traceback", err)

    def test_bad_systems_exit_2_naming_the_field(self):
        bounds_missing = self.problem(DRAG)
        del bounds_missing["state_bounds"]
        self.assertBad(bounds_missing, "'state_bounds'", "not built in")
        self.assertBad(self.problem(dict(DRAG, D=1)), "'system.D'", "unknown key")
        self.assertBad(self.problem(dict(DRAG, A=[[0, 1], [0, 0], [0, 0], [0, 0]])),
                       "'system.A'", "square")
        self.assertBad(self.problem(dict(DRAG, position_dimension=3)), "'world'", "3D world")
        self.assertBad(self.problem("nope.system.json"), "'system'", "not found")
        self.assertBad(self.problem("unicycle"), "'system'", "unknown system", "built in")

    def test_solution_system_definition_must_fit_the_problem(self):
        path = self.write("p.json", self.problem(DRAG))
        sol = synthetic_solution(path)
        sol["system_definition"] = dict(DRAG, A=[[0, 1, 0], [0, 0, 1], [0, 0, 0]],
                                        B=[[0], [0], [1]], R=[[1]], state_names=["p", "v", "a"],
                                        position_dimension=1)
        sf = self.write("sol.json", sol)
        self.assertBad(self.problem(DRAG), "'system_definition'", "3 states", solution=sf)


class TestOneConvention(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp()
        self.problem = os.path.join(ROOT, "environments", "worlds", "empty_di.problem.json")
        self.solution = os.path.join(self.tmp, "sol.json")
        with open(self.solution, "w") as f:
            json.dump(synthetic_solution(self.problem), f)

    def tearDown(self):
        shutil.rmtree(self.tmp)

    def test_render_takes_the_solution_as_worldcheck_does(self):
        out = os.path.join(self.tmp, "a.png")
        rc, _, err = run(RENDER, self.problem, "--solution", self.solution, "-o", out)
        self.assertEqual(rc, 0, err)
        self.assertNotIn("deprecated", err)
        rc, _, err = run(WORLDCHECK, self.problem, "--solution", self.solution)
        self.assertIn(rc, (0, 1), err)  # the synthetic motion may collide: not bad input

    def test_the_old_positional_form_still_works_with_a_warning(self):
        out = os.path.join(self.tmp, "b.png")
        rc, _, err = run(RENDER, self.problem, self.solution, "-o", out)
        self.assertEqual(rc, 0, err)
        self.assertIn("deprecated", err)
        self.assertIn("--solution", err)
        self.assertTrue(png_is_nontrivial(out))
        rc, _, err = run(RENDER, self.problem, self.solution, "--solution", self.solution,
                         "-o", out)
        self.assertEqual(rc, 2, err)
        self.assertIn("once", err)


if __name__ == "__main__":
    unittest.main()
