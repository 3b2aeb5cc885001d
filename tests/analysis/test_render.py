"""Tests of analysis/render.py, analysis/worldcheck.py and the worlds in environments/worlds.

Run: /usr/bin/python3 -m unittest discover -s tests/analysis
"""

import glob
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
WORLDS = os.path.join(ROOT, "environments", "worlds")
RENDER = os.path.join(ROOT, "analysis", "render.py")
WORLDCHECK = os.path.join(ROOT, "analysis", "worldcheck.py")
PYTHON = sys.executable

sys.path.insert(0, os.path.join(ROOT, "analysis"))
import worldcheck as wc  # noqa: E402

PROBLEMS = sorted(glob.glob(os.path.join(WORLDS, "*.problem.json")))
REQUIRED_PROBLEMS = ["lab_dir", "lab_lq", "wall_gap_di", "wall_gap_lq", "empty_di", "empty_lq"]


def run(*args):
    p = subprocess.run([PYTHON] + [str(a) for a in args], capture_output=True, text=True,
                       timeout=300)
    return p.returncode, p.stdout, p.stderr


def synthetic_solution(problem_path, n=60):
    """A straight start -> mid -> goal motion (not collision-free; only for drawing)."""
    with open(problem_path) as f:
        prob = json.load(f)
    s, g = prob["start"], prob["goal"]
    mid = [(a + b) / 2 for a, b in zip(s, g)]
    mid[1] += 0.5
    traj = []
    for k in range(n + 1):
        u = k / n
        a, b, v = (s, mid, 2 * u) if u <= 0.5 else (mid, g, 2 * u - 1)
        traj.append({"t": 0.1 * k, "x": [x + v * (y - x) for x, y in zip(a, b)]})
    return {"system": wc.load_problem(problem_path)["system"], "planner": "synthetic",
            "cost": 12.5, "duration": 6.0,
            "waypoints": [s, mid, g],
            "segments": [{"duration": 3.0, "cost": 6.0}, {"duration": 3.0, "cost": 6.5}],
            "trajectory": traj}


def png_is_nontrivial(path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.image as mpimg
    import numpy as np
    img = mpimg.imread(path)
    if img.ndim != 3 or img.shape[0] < 200 or img.shape[1] < 200:
        return False
    rgb = (img[:, :, :3] * 255).astype(int)
    colors = np.unique(rgb.reshape(-1, 3) // 16, axis=0)
    nonwhite = (rgb.sum(axis=2) < 700).mean()
    return len(colors) >= 6 and nonwhite > 0.01


class TestWorldFiles(unittest.TestCase):
    def test_required_files_exist(self):
        for name in REQUIRED_PROBLEMS:
            self.assertTrue(os.path.isfile(os.path.join(WORLDS, name + ".problem.json")), name)
        for name in ["lab_dir", "lab_lq", "empty_2d", "wall_gap_2d", "empty_3d", "wall_gap_3d"]:
            self.assertTrue(os.path.isfile(os.path.join(WORLDS, name + ".json")), name)

    def test_worlds_use_only_contract_keys(self):
        for path in glob.glob(os.path.join(WORLDS, "*.json")):
            if path.endswith(".problem.json"):
                continue
            with open(path) as f:
                w = json.load(f)
            self.assertEqual(set(w), {"name", "dimension", "bounds", "robot", "obstacles"}, path)
            self.assertEqual(w["name"] + ".json", os.path.basename(path))
            for o in w["obstacles"]:
                allowed = {"type", "center", "size", "yaw" if w["dimension"] == 2 else "rpy"}
                self.assertLessEqual(set(o), allowed, path)
            wc.validate_world(path, w)  # raises on anything malformed

    def test_problem_descriptors_are_valid(self):
        systems = {"lab_dir": "double_integrator_2d", "wall_gap_di": "double_integrator_2d",
                   "empty_di": "double_integrator_2d", "lab_lq": "linearized_quadrotor",
                   "wall_gap_lq": "linearized_quadrotor", "empty_lq": "linearized_quadrotor"}
        for name, system in systems.items():
            p = wc.load_problem(os.path.join(WORLDS, name + ".problem.json"))
            self.assertEqual(p["system"], system)
            n = p["state_dim"]
            # at rest: every non-position coordinate is zero
            self.assertEqual(p["start"][p["pos_dim"]:], [0.0] * (n - p["pos_dim"]), name)
            self.assertEqual(p["goal"][p["pos_dim"]:], [0.0] * (n - p["pos_dim"]), name)

    def test_paper_dimensions(self):
        di = wc.load_problem(os.path.join(WORLDS, "lab_dir.problem.json"))["world"]
        self.assertEqual((di["lower"], di["upper"]), ([0, 0], [14, 8]))
        lq = wc.load_problem(os.path.join(WORLDS, "lab_lq.problem.json"))["world"]
        self.assertEqual((lq["lower"], lq["upper"]), ([0, 0, 0], [18, 10, 8]))
        self.assertTrue(any(b.yaw for b in di["boxes"]), "lab_dir needs rotated boxes")
        self.assertTrue(any(any(b.rpy) for b in lq["boxes"]), "lab_lq needs rotated boxes")

    def test_wall_gap_start_goal_on_opposite_sides(self):
        for name in ("wall_gap_di", "wall_gap_lq"):
            p = wc.load_problem(os.path.join(WORLDS, name + ".problem.json"))
            self.assertLess(p["start"][0], 5.0)
            self.assertGreater(p["goal"][0], 5.0)


class TestWorldcheck(unittest.TestCase):
    def test_every_problem_start_and_goal_free(self):
        self.assertGreaterEqual(len(PROBLEMS), 6)
        for path in PROBLEMS:
            rc, out, err = run(WORLDCHECK, path)
            self.assertEqual(rc, 0, "%s:\n%s%s" % (path, out, err))
            self.assertIn("OK", out)
            p = wc.load_problem(path)
            for x in (p["start"], p["goal"]):
                free, co, cb, _, within = wc.state_ok(p, x)
                self.assertTrue(free and within)
                self.assertGreater(min(co, cb), 0.25, "%s: start/goal not well clear" % path)

    def test_signed_distance_rotated_box(self):
        b = wc.Box([0, 0], [2, 1], yaw=math.pi / 4)
        # along the box's local x axis (rotated 45 degrees) the face is 1 m away
        u = [math.cos(math.pi / 4), math.sin(math.pi / 4)]
        self.assertAlmostEqual(b.signed_distance([2 * u[0], 2 * u[1]]), 1.0)
        self.assertAlmostEqual(b.signed_distance([0, 0]), -0.5)
        # corner distance
        c = b.to_world([1, 0.5])
        self.assertAlmostEqual(b.signed_distance([c[0] + 3 * u[0], c[1] + 3 * u[1]]), 3.0)
        # 3D: R = Rz(yaw) Ry(pitch) Rx(roll); a pure yaw of 90 deg swaps x and y extents
        b3 = wc.Box([0, 0, 0], [4, 1, 1], rpy=[0, 0, math.pi / 2])
        self.assertAlmostEqual(b3.signed_distance([0, 3, 0]), 1.0)
        self.assertAlmostEqual(b3.signed_distance([3, 0, 0]), 2.5)
        # pitch of 90 deg turns the long x side vertical
        b4 = wc.Box([0, 0, 0], [4, 1, 1], rpy=[0, math.pi / 2, 0])
        self.assertAlmostEqual(b4.signed_distance([0, 0, 3]), 1.0)
        # roll then yaw: the composition order matters, check against the closed form
        R = wc.rotation(rpy=[0.3, -0.2, 0.7])
        b5 = wc.Box([1, 2, 3], [1, 2, 3], rpy=[0.3, -0.2, 0.7])
        q = [0.5 + 0.4, 0.0, 0.0]  # 0.4 beyond the +x face in the box frame
        p = [1 + R[0][0] * q[0], 2 + R[1][0] * q[0], 3 + R[2][0] * q[0]]
        self.assertAlmostEqual(b5.signed_distance(p), 0.4)

    def test_colliding_state_is_reported(self):
        tmp = tempfile.mkdtemp()
        try:
            prob = {"system": "double_integrator_2d",
                    "world": os.path.join(WORLDS, "wall_gap_2d.json"),
                    "start": [5.0, 1.0, 0, 0], "goal": [8, 8, 0, 0]}
            path = os.path.join(tmp, "p.json")
            with open(path, "w") as f:
                json.dump(prob, f)
            rc, out, _ = run(WORLDCHECK, path)
            self.assertEqual(rc, 1)
            self.assertIn("IN COLLISION", out)
            prob["start"] = [0.1, 5.0, 0, 0]  # disc leaves the bounds
            with open(path, "w") as f:
                json.dump(prob, f)
            self.assertEqual(run(WORLDCHECK, path)[0], 1)
            prob["start"] = [2.0, 5.0, 3.0, 0]  # velocity outside [-2, 2]
            with open(path, "w") as f:
                json.dump(prob, f)
            rc, out, _ = run(WORLDCHECK, path)
            self.assertEqual(rc, 1)
            self.assertIn("OUTSIDE STATE BOUNDS", out)
        finally:
            shutil.rmtree(tmp)

    def test_solution_check(self):
        tmp = tempfile.mkdtemp()
        try:
            path = os.path.join(WORLDS, "wall_gap_di.problem.json")
            sol = synthetic_solution(path)
            sp = os.path.join(tmp, "s.json")
            with open(sp, "w") as f:
                json.dump(sol, f)
            rc, out, _ = run(WORLDCHECK, path, "--solution", sp)
            self.assertEqual(rc, 1)  # the straight line crosses the wall
            self.assertIn("in collision", out)
            path = os.path.join(WORLDS, "empty_di.problem.json")
            with open(sp, "w") as f:
                json.dump(synthetic_solution(path), f)
            rc, out, _ = run(WORLDCHECK, path, "--solution", sp)
            self.assertEqual(rc, 0, out)
        finally:
            shutil.rmtree(tmp)

    def test_gap_widths_lab_dir(self):
        p = wc.load_problem(os.path.join(WORLDS, "lab_dir.problem.json"))
        w = p["world"]
        gaps = [d for d, _, _ in wc.gaps_2d(w, 1.0)]
        passable = [d for d in gaps if d > 2 * w["radius"]]
        # the narrow passages: the robot (0.4 m) fits, but only with little room
        self.assertGreaterEqual(len([d for d in passable if 0.6 <= d <= 0.95]), 10)


def _grid_components(world, res, extra=()):
    """Labels of the free cells of the robot centre on a grid (exact disc/sphere-vs-box test at
    each cell centre, from worldcheck's signed distance, vectorised)."""
    import numpy as np
    from scipy import ndimage
    lo, hi, r = world["lower"], world["upper"], world["radius"]
    d = len(lo)
    axes = [np.arange(lo[i] + res / 2, hi[i], res) for i in range(d)]
    G = np.meshgrid(*axes, indexing="ij")
    free = np.ones(G[0].shape, bool)
    for i in range(d):
        free &= (G[i] - lo[i] >= r) & (hi[i] - G[i] >= r)
    for b in list(world["boxes"]) + list(extra):
        R = np.array(b.R)
        diff = [G[i] - b.center[i] for i in range(d)]
        e = [np.abs(sum(R[j][k] * diff[j] for j in range(d))) - b.half[k] for k in range(d)]
        outside = np.sqrt(sum(np.maximum(v, 0) ** 2 for v in e))
        inside = np.minimum(np.maximum.reduce(e), 0)
        free &= outside + inside > r
    lab, _ = ndimage.label(free)
    return lab, axes


def _connected(problem, res, extra=()):
    import numpy as np
    lab, axes = _grid_components(problem["world"], res, extra)
    d = problem["pos_dim"]
    ia = tuple(int(np.abs(axes[i] - problem["start"][i]).argmin()) for i in range(d))
    ib = tuple(int(np.abs(axes[i] - problem["goal"][i]).argmin()) for i in range(d))
    return lab[ia] != 0 and lab[ia] == lab[ib]


class TestLabTopology(unittest.TestCase):
    """The homotopy classes documented in environments/worlds/README.md exist: closing the
    other routes' doors with plugs leaves start and goal connected."""

    def test_lab_dir_routes(self):
        p = wc.load_problem(os.path.join(WORLDS, "lab_dir.problem.json"))

        def B(cx, cy, sx, sy):
            return wc.Box([cx, cy], [sx, sy])

        plug = {"start_N": B(0.75, 2.7, 1.0, 0.3), "start_E": B(3.0, 2.1, 0.3, 1.0),
                "west_door": B(3.0, 3.95, 0.3, 1.0), "west_top": B(3.0, 7.5, 0.3, 1.2),
                "goal_W": B(11.0, 5.95, 0.3, 1.0), "goal_S": B(11.85, 5.3, 1.0, 0.3),
                "east_gap": B(10.3, 4.0, 1.6, 0.2)}
        self.assertTrue(_connected(p, 0.025))
        routes = {  # route -> doors closed
            "H1 north": ["start_E", "west_door", "goal_S"],
            "H2 middle": ["start_E", "west_top", "goal_S"],
            "H3 south": ["start_N", "goal_W"],
            "H4 south-then-west": ["start_N", "goal_S"],
        }
        for name, closed in routes.items():
            self.assertTrue(_connected(p, 0.025, [plug[c] for c in closed]), name)
        # each enclosure is closed apart from its doors
        self.assertFalse(_connected(p, 0.025, [plug["start_N"], plug["start_E"]]))
        self.assertFalse(_connected(p, 0.025, [plug["goal_W"], plug["goal_S"]]))
        self.assertFalse(_connected(p, 0.025, [plug["start_E"], plug["west_door"],
                                               plug["west_top"]]))

    def test_lab_lq_routes(self):
        p = wc.load_problem(os.path.join(WORLDS, "lab_lq.problem.json"))

        def B(c, s):
            return wc.Box(c, s, rpy=[0, 0, 0])

        plug = {"W1a": B([6, 1.6, 1.6], [0.6, 1.6, 1.6]), "W1b": B([6, 8.2, 6.0], [0.6, 1.6, 1.6]),
                "hole": B([7.2, 8.0, 4.0], [1.6, 1.6, 0.6]),
                "W2a": B([13, 7, 1.6], [0.6, 1.6, 1.6]), "W2b": B([13, 2, 6], [0.6, 1.6, 1.6])}
        res = 0.125
        self.assertTrue(_connected(p, res))
        # L1: low route, L2: high route, L3: low then up through the mezzanine hole (U-turn)
        self.assertTrue(_connected(p, res, [plug["W1b"], plug["W2b"]]))
        self.assertTrue(_connected(p, res, [plug["W1a"], plug["W2a"]]))
        self.assertTrue(_connected(p, res, [plug["W1b"], plug["W2a"]]))
        # both windows of a partition closed: disconnected (the windows are the bottlenecks)
        self.assertFalse(_connected(p, res, [plug["W1a"], plug["W1b"]]))


class TestRender(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp()

    def tearDown(self):
        shutil.rmtree(self.tmp)

    def write(self, name, obj):
        path = os.path.join(self.tmp, name)
        with open(path, "w") as f:
            if isinstance(obj, str):
                f.write(obj)
            else:
                json.dump(obj, f)
        return path

    def test_render_every_world_with_solution(self):
        for path in PROBLEMS:
            name = os.path.basename(path).replace(".problem.json", "")
            sol = self.write(name + ".sol.json", synthetic_solution(path))
            out = os.path.join(self.tmp, name + ".png")
            rc, stdout, err = run(RENDER, path, "--solution", sol, "-o", out)
            self.assertEqual(rc, 0, err)
            self.assertTrue(os.path.isfile(out))
            self.assertGreater(os.path.getsize(out), 10000)
            with open(out, "rb") as f:
                self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")
            self.assertTrue(png_is_nontrivial(out), out)

    def test_render_without_solution_png_and_svg(self):
        path = os.path.join(WORLDS, "lab_lq.problem.json")
        png = os.path.join(self.tmp, "sub", "a.png")
        svg = os.path.join(self.tmp, "a.svg")
        rc, _, err = run(RENDER, path, "-o", png, "-o", svg, "--slice", "z=1.6")
        self.assertEqual(rc, 0, err)
        self.assertTrue(png_is_nontrivial(png))
        with open(svg) as f:
            self.assertIn("<svg", f.read(2000))

    def test_inline_world(self):
        with open(os.path.join(WORLDS, "wall_gap_2d.json")) as f:
            world = json.load(f)
        prob = {"system": "double_integrator_2d", "world": world,
                "start": [2, 2, 0, 0], "goal": [8, 8, 0, 0]}
        path = self.write("inline.json", prob)
        out = os.path.join(self.tmp, "inline.png")
        rc, _, err = run(RENDER, path, "-o", out)
        self.assertEqual(rc, 0, err)
        self.assertTrue(png_is_nontrivial(out))

    def assertBadInput(self, args, *needles):
        rc, _, err = run(RENDER, *args)
        self.assertEqual(rc, 2, err)
        for n in needles:
            self.assertIn(n, err)
        self.assertNotIn("Traceback", err)

    def test_bad_inputs_exit_2(self):
        out = os.path.join(self.tmp, "x.png")
        good = os.path.join(WORLDS, "wall_gap_di.problem.json")
        missing = os.path.join(self.tmp, "nope.json")
        self.assertBadInput([missing, "-o", out], missing, "not found")
        bad = self.write("bad.json", "{not json")
        self.assertBadInput([bad, "-o", out], bad, "invalid JSON")
        nostart = self.write("nostart.json", {"system": "double_integrator_2d",
                                              "world": os.path.join(WORLDS, "empty_2d.json"),
                                              "goal": [1, 1, 0, 0]})
        self.assertBadInput([nostart, "-o", out], nostart, "'start'", "missing")
        badsys = self.write("badsys.json", {"system": "unicycle", "world": "x.json",
                                            "start": [1, 1], "goal": [2, 2]})
        self.assertBadInput([badsys, "-o", out], "'system'")
        nowf = self.write("nowf.json", {"system": "double_integrator_2d", "world": "none.json",
                                        "start": [1, 1, 0, 0], "goal": [2, 2, 0, 0]})
        self.assertBadInput([nowf, "-o", out], "'world'", "none.json")
        shortx = self.write("short.json", {"system": "linearized_quadrotor",
                                           "world": os.path.join(WORLDS, "empty_3d.json"),
                                           "start": [1, 1, 1], "goal": [2] * 10})
        self.assertBadInput([shortx, "-o", out], "'start'", "expected 10")
        # world problems: unknown key, missing field, yaw in 3D, bad size
        w = {"name": "w", "dimension": 2, "bounds": {"lower": [0, 0], "upper": [1, 1]},
             "robot": {"radius": 0.1}, "obstacles": []}
        for mutate, needle in [
                (lambda w: w.update(colour="red"), "'colour'"),
                (lambda w: w.pop("robot"), "'robot'"),
                (lambda w: w["obstacles"].append({"type": "box", "center": [0.5, 0.5],
                                                  "size": [0.1, -1]}), "obstacles[0].size"),
                (lambda w: w["obstacles"].append({"type": "box", "center": [0.5, 0.5],
                                                  "size": [0.1, 0.1], "rpy": [0, 0, 1]}),
                 "obstacles[0].rpy"),
                (lambda w: w["obstacles"].append({"type": "sphere", "center": [0.5, 0.5]}),
                 "obstacles[0].type"),
                (lambda w: w["bounds"].update(lower=[0]), "bounds.lower")]:
            ww = json.loads(json.dumps(w))
            mutate(ww)
            wf = self.write("w.json", ww)
            pf = self.write("p.json", {"system": "double_integrator_2d", "world": "w.json",
                                       "start": [0.5, 0.5, 0, 0], "goal": [0.6, 0.6, 0, 0]})
            self.assertBadInput([pf, "-o", out], wf, needle)
        # solution problems
        sol = synthetic_solution(good)
        del sol["trajectory"]
        sf = self.write("sol.json", sol)
        self.assertBadInput([good, "--solution", sf, "-o", out], sf, "'trajectory'", "missing")
        sol = synthetic_solution(good)
        sol["trajectory"][3]["x"] = [1, 2]
        sf = self.write("sol2.json", sol)
        self.assertBadInput([good, "--solution", sf, "-o", out], sf, "trajectory[3].x")
        sol = synthetic_solution(good)
        sol["system"] = "linearized_quadrotor"
        sf = self.write("sol3.json", sol)
        self.assertBadInput([good, "--solution", sf, "-o", out], sf, "'system'")
        self.assertBadInput([good, "--solution", os.path.join(self.tmp, "nosol.json"), "-o", out],
                            "nosol.json", "not found")
        self.assertBadInput([good, "-o", os.path.join(self.tmp, "x.jpg2")], "extension")
        self.assertFalse(os.path.exists(out))

    def test_worldcheck_bad_input_exit_2(self):
        rc, _, err = run(WORLDCHECK, os.path.join(self.tmp, "missing.json"))
        self.assertEqual(rc, 2)
        self.assertIn("missing.json", err)


if __name__ == "__main__":
    unittest.main()
