#!/usr/bin/env -S /usr/bin/python3
"""Independent sanity check of a btit problem descriptor (and optionally a solution).

Usage:
    /usr/bin/python3 analysis/worldcheck.py PROBLEM.json [--solution SOLUTION.json] [--quiet]

The problem's system may be a built-in model (its names, dimensions and default bounds are read
from dynamics/builtin_systems.json, which btit prints from its one table of models), a system
file or an inline system object: names, dimensions and bounds come from the problem file.

Reports, for the start and the goal, whether the robot (a disc in 2D, a sphere in 3D) lies
fully inside the world bounds and is free of every obstacle, and its clearance (distance from
the robot's surface to the nearest obstacle and to the bounds). With --solution it also checks
every state of the solution's dense trajectory and its waypoints.

The geometry is an exact, independent Python re-implementation (it shares no code with the
C++ environments module): the signed distance from the robot centre to a (possibly rotated)
box is computed from the closest point in the box frame; the robot collides with a box when
that distance is below its radius.

Exit status: 0 all checked states free and inside the bounds, 1 some state collides or leaves
the bounds, 2 bad input (missing file, bad JSON, missing or malformed field).

This module also holds the loading and validation code used by analysis/render.py.
"""

import argparse
import json
import math
import os
import sys

# The built-in models, as `btit list systems --json` prints them from the one table in
# dynamics/Models.cpp (a test keeps the file equal to that output): names, dimensions, state
# names and default bounds come from there or from the problem's own system object.
BUILTIN_SYSTEMS_FILE = os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir,
                                    "dynamics", "builtin_systems.json")
SYSTEM_KEYS = {"name", "description", "A", "B", "c", "R", "state_names", "position_dimension"}
_builtin_cache = None


def builtin_systems():
    """{name: {"system": system object, "state_bounds": {"lower", "upper"}}} of the models."""
    global _builtin_cache
    if _builtin_cache is None:
        data = load_json(BUILTIN_SYSTEMS_FILE, "built-in systems file")
        _builtin_cache = {e["name"]: e for e in data["systems"]}
    return _builtin_cache

WORLD_KEYS = {"name", "dimension", "bounds", "robot", "obstacles"}
BOX_KEYS = {"type", "center", "size", "yaw", "rpy"}


class InputError(Exception):
    """Bad input: names the file and the field."""

    def __init__(self, path, field, message):
        self.path = path
        self.field = field
        self.message = message
        where = path if field is None else "%s: field '%s'" % (path, field)
        super().__init__("%s: %s" % (where, message))


# ---------------------------------------------------------------------------------------------
# loading and validation


def load_json(path, what="file"):
    if not os.path.isfile(path):
        raise InputError(path, None, "%s not found" % what)
    try:
        with open(path, "r", encoding="utf-8") as f:
            return json.load(f)
    except json.JSONDecodeError as e:
        raise InputError(path, None, "invalid JSON: %s" % e)
    except (OSError, UnicodeDecodeError) as e:
        raise InputError(path, None, "cannot read: %s" % e)


def _is_number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _vector(path, obj, key, n=None, field=None):
    field = field or key
    if key not in obj:
        raise InputError(path, field, "missing")
    v = obj[key]
    if not isinstance(v, list) or not all(_is_number(x) for x in v):
        raise InputError(path, field, "expected a list of numbers")
    if n is not None and len(v) != n:
        raise InputError(path, field, "expected %d numbers, got %d" % (n, len(v)))
    return [float(x) for x in v]


def validate_world(path, w, prefix=""):
    """Validates a world object (docs/ARCHITECTURE.md "World (JSON)"); returns it with floats."""
    p = prefix
    if not isinstance(w, dict):
        raise InputError(path, p.rstrip(".") or None, "world must be a JSON object")
    for k in w:
        if k not in WORLD_KEYS:
            raise InputError(path, p + k, "unknown key")
    for k in ("name", "dimension", "bounds", "robot", "obstacles"):
        if k not in w:
            raise InputError(path, p + k, "missing")
    if not isinstance(w["name"], str):
        raise InputError(path, p + "name", "expected a string")
    dim = w["dimension"]
    if dim not in (2, 3) or isinstance(dim, bool):
        raise InputError(path, p + "dimension", "expected 2 or 3")
    b = w["bounds"]
    if not isinstance(b, dict):
        raise InputError(path, p + "bounds", "expected an object with 'lower' and 'upper'")
    for k in b:
        if k not in ("lower", "upper"):
            raise InputError(path, p + "bounds." + k, "unknown key")
    lo = _vector(path, b, "lower", dim, p + "bounds.lower")
    hi = _vector(path, b, "upper", dim, p + "bounds.upper")
    if any(l >= h for l, h in zip(lo, hi)):
        raise InputError(path, p + "bounds", "lower must be below upper on every axis")
    r = w["robot"]
    if not isinstance(r, dict):
        raise InputError(path, p + "robot", "expected an object with 'radius'")
    for k in r:
        if k != "radius":
            raise InputError(path, p + "robot." + k, "unknown key")
    if "radius" not in r:
        raise InputError(path, p + "robot.radius", "missing")
    if not _is_number(r["radius"]) or r["radius"] < 0:
        raise InputError(path, p + "robot.radius", "expected a number >= 0")
    obs = w["obstacles"]
    if not isinstance(obs, list):
        raise InputError(path, p + "obstacles", "expected a list")
    boxes = []
    for i, o in enumerate(obs):
        f = "%sobstacles[%d]" % (p, i)
        if not isinstance(o, dict):
            raise InputError(path, f, "expected an object")
        for k in o:
            if k not in BOX_KEYS:
                raise InputError(path, f + "." + k, "unknown key")
        if o.get("type") != "box":
            raise InputError(path, f + ".type", "expected \"box\"")
        c = _vector(path, o, "center", dim, f + ".center")
        s = _vector(path, o, "size", dim, f + ".size")
        if any(x <= 0 for x in s):
            raise InputError(path, f + ".size", "side lengths must be > 0")
        yaw = 0.0
        rpy = [0.0, 0.0, 0.0]
        if "yaw" in o:
            if dim != 2:
                raise InputError(path, f + ".yaw", "only in 2D worlds (use rpy in 3D)")
            if not _is_number(o["yaw"]):
                raise InputError(path, f + ".yaw", "expected a number")
            yaw = float(o["yaw"])
        if "rpy" in o:
            if dim != 3:
                raise InputError(path, f + ".rpy", "only in 3D worlds (use yaw in 2D)")
            rpy = _vector(path, o, "rpy", 3, f + ".rpy")
        boxes.append(Box(c, s, yaw if dim == 2 else None, rpy if dim == 3 else None))
    return {"name": w["name"], "dimension": dim, "lower": lo, "upper": hi,
            "radius": float(r["radius"]), "boxes": boxes}


def _matrix(path, obj, key, rows, cols, field):
    """A rows x cols list of lists of finite numbers (rows/cols None: any, at least 1)."""
    if key not in obj:
        raise InputError(path, field, "missing")
    m = obj[key]
    if not isinstance(m, list) or not m or not all(isinstance(r, list) for r in m):
        raise InputError(path, field, "expected a matrix (a list of rows)")
    if rows is not None and len(m) != rows:
        raise InputError(path, field, "expected %d rows, got %d" % (rows, len(m)))
    cols = len(m[0]) if cols is None else cols
    for i, r in enumerate(m):
        if len(r) != cols or not all(_is_number(x) for x in r) or not r:
            raise InputError(path, "%s[%d]" % (field, i), "expected a row of %d numbers" % cols)
    return [[float(x) for x in r] for r in m]


def validate_system(path, obj, prefix="system."):
    """Checks a system object's keys and shapes (docs/ARCHITECTURE.md "System object"); btit
    itself checks R and controllability. Returns {name, A, B, c, R, state_names, pos_dim}."""
    if not isinstance(obj, dict):
        raise InputError(path, prefix.rstrip(".") or None, "expected a system object")
    for k in obj:
        if k not in SYSTEM_KEYS:
            raise InputError(path, prefix + k, "unknown key")
    if not isinstance(obj.get("name"), str) or not obj["name"]:
        raise InputError(path, prefix + "name", "expected a non-empty string")
    A = _matrix(path, obj, "A", None, None, prefix + "A")
    n = len(A)
    if len(A[0]) != n:
        raise InputError(path, prefix + "A", "expected a square matrix, got %d rows of %d"
                         % (n, len(A[0])))
    B = _matrix(path, obj, "B", n, None, prefix + "B")
    m = len(B[0])
    R = _matrix(path, obj, "R", m, m, prefix + "R")
    c = _vector(path, obj, "c", n, prefix + "c") if "c" in obj else [0.0] * n
    names = obj.get("state_names", ["x%d" % (i + 1) for i in range(n)])
    if (not isinstance(names, list) or len(names) != n
            or not all(isinstance(x, str) and x for x in names)):
        raise InputError(path, prefix + "state_names", "expected %d names" % n)
    d = obj.get("position_dimension")
    if not isinstance(d, int) or isinstance(d, bool) or not 1 <= d <= n:
        raise InputError(path, prefix + "position_dimension", "expected an integer in [1, %d]" % n)
    return {"name": obj["name"], "A": A, "B": B, "c": c, "R": R, "state_names": list(names),
            "pos_dim": d}


def resolve_system(path, ref):
    """A problem's "system": a built-in name, a system file (.json, relative to the problem)
    or an inline object. Returns (system, default bounds or None)."""
    if isinstance(ref, dict):
        return validate_system(path, ref), None
    if not isinstance(ref, str):
        raise InputError(path, "system", "expected a built-in name, a system file or an object")
    if ref.endswith(".json"):
        spath = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(path)), ref))
        if not os.path.isfile(spath):
            raise InputError(path, "system", "system file %s not found" % spath)
        return validate_system(spath, load_json(spath, "system file"), ""), None
    known = builtin_systems()
    if ref not in known:
        raise InputError(path, "system", "unknown system %r (built in: %s; or a system file or "
                         "object)" % (ref, ", ".join(sorted(known))))
    entry = known[ref]
    return (validate_system(BUILTIN_SYSTEMS_FILE, entry["system"], ref + "."),
            entry["state_bounds"])


def load_problem(path):
    """Loads and validates a problem descriptor; resolves its world (path or inline)."""
    prob = load_json(path, "problem file")
    if not isinstance(prob, dict):
        raise InputError(path, None, "problem must be a JSON object")
    for k in ("system", "world", "start", "goal"):
        if k not in prob:
            raise InputError(path, k, "missing")
    system, defaults = resolve_system(path, prob["system"])
    n, d = len(system["A"]), system["pos_dim"]
    wref = prob["world"]
    if isinstance(wref, str):
        wpath = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(path)), wref))
        if not os.path.isfile(wpath):
            raise InputError(path, "world", "world file %s not found" % wpath)
        world = validate_world(wpath, load_json(wpath, "world file"))
    elif isinstance(wref, dict):
        world = validate_world(path, wref, "world.")
    else:
        raise InputError(path, "world", "expected a path (string) or an inline world object")
    if world["dimension"] != d:
        raise InputError(path, "world", "system %s needs a %dD world, got %dD"
                         % (system["name"], d, world["dimension"]))
    start = _vector(path, prob, "start", n)
    goal = _vector(path, prob, "goal", n)
    if "state_bounds" in prob:
        sb = prob["state_bounds"]
        if not isinstance(sb, dict):
            raise InputError(path, "state_bounds", "expected an object with 'lower' and 'upper'")
        slo = _vector(path, sb, "lower", n, "state_bounds.lower")
        shi = _vector(path, sb, "upper", n, "state_bounds.upper")
    elif defaults is not None:
        slo = list(world["lower"]) + [float(x) for x in defaults["lower"][d:]]
        shi = list(world["upper"]) + [float(x) for x in defaults["upper"][d:]]
    else:
        raise InputError(path, "state_bounds", "required with system %s, which is not built in"
                         % system["name"])
    return {"path": path, "system": system["name"], "system_definition": system,
            "state_names": system["state_names"], "state_dim": n, "pos_dim": d, "world": world,
            "start": start, "goal": goal, "state_lower": slo, "state_upper": shi}


def load_solution(path, problem=None):
    """Loads and validates a solution file (docs/ARCHITECTURE.md "Solution file")."""
    sol = load_json(path, "solution file")
    if not isinstance(sol, dict):
        raise InputError(path, None, "solution must be a JSON object")
    n = problem["state_dim"] if problem else None
    if "system" in sol and problem and sol["system"] != problem["system"]:
        raise InputError(path, "system", "solution is for %r, problem is %r"
                         % (sol["system"], problem["system"]))
    if "system_definition" in sol:
        system = validate_system(path, sol["system_definition"], "system_definition.")
        if problem and len(system["A"]) != n:
            raise InputError(path, "system_definition", "has %d states, the problem's system %d"
                             % (len(system["A"]), n))
    for k in ("planner", "cost", "duration", "waypoints", "trajectory"):
        if k not in sol:
            raise InputError(path, k, "missing")
    if not isinstance(sol["planner"], str):
        raise InputError(path, "planner", "expected a string")
    for k in ("cost", "duration"):
        if sol[k] is not None and not _is_number(sol[k]):
            raise InputError(path, k, "expected a number or null")
    wps = sol["waypoints"]
    if not isinstance(wps, list):
        raise InputError(path, "waypoints", "expected a list of states")
    waypoints = []
    for i, x in enumerate(wps):
        f = "waypoints[%d]" % i
        if not isinstance(x, list) or not all(_is_number(v) for v in x):
            raise InputError(path, f, "expected a list of numbers")
        if n is not None and len(x) != n:
            raise InputError(path, f, "expected %d numbers, got %d" % (n, len(x)))
        waypoints.append([float(v) for v in x])
    tr = sol["trajectory"]
    if not isinstance(tr, list):
        raise InputError(path, "trajectory", "expected a list of {\"t\", \"x\"}")
    traj = []
    for i, e in enumerate(tr):
        f = "trajectory[%d]" % i
        if not isinstance(e, dict):
            raise InputError(path, f, "expected an object {\"t\", \"x\"}")
        if "t" not in e:
            raise InputError(path, f + ".t", "missing")
        if not _is_number(e["t"]):
            raise InputError(path, f + ".t", "expected a number")
        x = _vector(path, e, "x", n, f + ".x")
        traj.append((float(e["t"]), x))
    if "segments" in sol and not isinstance(sol["segments"], list):
        raise InputError(path, "segments", "expected a list")
    return {"path": path, "planner": sol["planner"], "cost": sol["cost"],
            "duration": sol["duration"], "waypoints": waypoints, "trajectory": traj,
            "segments": sol.get("segments", [])}


# ---------------------------------------------------------------------------------------------
# geometry


def rotation(yaw=None, rpy=None):
    """Rotation matrix (rows) of a box: 2x2 for yaw, 3x3 R = Rz(yaw) Ry(pitch) Rx(roll)."""
    if rpy is None:
        c, s = math.cos(yaw or 0.0), math.sin(yaw or 0.0)
        return [[c, -s], [s, c]]
    r, p, y = rpy
    cr, sr = math.cos(r), math.sin(r)
    cp, sp = math.cos(p), math.sin(p)
    cy, sy = math.cos(y), math.sin(y)
    return [[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr]]


class Box:
    def __init__(self, center, size, yaw=None, rpy=None):
        self.center = list(center)
        self.size = list(size)
        self.yaw = yaw
        self.rpy = rpy
        self.R = rotation(yaw, rpy)
        self.half = [s / 2.0 for s in size]

    def to_local(self, p):
        d = [pi - ci for pi, ci in zip(p, self.center)]
        n = len(d)
        # R^T d
        return [sum(self.R[j][i] * d[j] for j in range(n)) for i in range(n)]

    def to_world(self, q):
        n = len(q)
        return [self.center[i] + sum(self.R[i][j] * q[j] for j in range(n)) for i in range(n)]

    def signed_distance(self, p):
        """Exact signed distance from point p to the box (negative inside)."""
        q = self.to_local(p)
        d = [abs(qi) - hi for qi, hi in zip(q, self.half)]
        outside = math.sqrt(sum(max(di, 0.0) ** 2 for di in d))
        inside = min(max(d), 0.0)
        return outside + inside

    def closest_point(self, p):
        q = self.to_local(p)
        c = [min(max(qi, -hi), hi) for qi, hi in zip(q, self.half)]
        return self.to_world(c)

    def corners(self):
        n = len(self.half)
        out = []
        for k in range(2 ** n):
            q = [self.half[i] if (k >> i) & 1 else -self.half[i] for i in range(n)]
            out.append(self.to_world(q))
        return out


def clearance(world, p):
    """(obstacle clearance, bounds clearance, index of the nearest obstacle) of a robot at p.

    Clearances are measured from the robot's surface: negative means collision / outside."""
    r = world["radius"]
    d = len(world["lower"])
    cb = min(min(p[i] - world["lower"][i], world["upper"][i] - p[i]) for i in range(d)) - r
    co, idx = math.inf, None
    for i, b in enumerate(world["boxes"]):
        s = b.signed_distance(p[:d]) - r
        if s < co:
            co, idx = s, i
    return co, cb, idx


def state_ok(problem, x):
    """(free, obstacle clearance, bounds clearance, nearest obstacle, within state bounds)."""
    w = problem["world"]
    co, cb, idx = clearance(w, x[:problem["pos_dim"]])
    within = all(l - 1e-9 <= v <= u + 1e-9
                 for v, l, u in zip(x, problem["state_lower"], problem["state_upper"]))
    # touching counts as collision (FCL reports contact at zero distance)
    return co > 0 and cb >= 0, co, cb, idx, within


def _seg_point(p, a, b):
    ax, ay = b[0] - a[0], b[1] - a[1]
    L = ax * ax + ay * ay
    t = 0.0 if L == 0 else max(0.0, min(1.0, ((p[0] - a[0]) * ax + (p[1] - a[1]) * ay) / L))
    return math.hypot(p[0] - a[0] - t * ax, p[1] - a[1] - t * ay)


def _overlap(P, Q):
    """Separating-axis test of two convex polygons (touching counts as overlap)."""
    for poly in (P, Q):
        for k in range(len(poly)):
            a, b = poly[k], poly[(k + 1) % len(poly)]
            n = (b[1] - a[1], a[0] - b[0])
            pa = [n[0] * v[0] + n[1] * v[1] for v in P]
            pb = [n[0] * v[0] + n[1] * v[1] for v in Q]
            if max(pa) < min(pb) - 1e-12 or max(pb) < min(pa) - 1e-12:
                return False
    return True


def polygon_distance(P, Q):
    """Exact distance between two convex polygons (0 if they overlap or touch)."""
    if _overlap(P, Q):
        return 0.0
    d = math.inf
    for A, B in ((P, Q), (Q, P)):
        for v in A:
            for k in range(len(B)):
                d = min(d, _seg_point(v, B[k], B[(k + 1) % len(B)]))
    return d


def box_polygon(b):
    """Corners of a 2D box in counter-clockwise order."""
    h = b.half
    return [b.to_world(q) for q in ([-h[0], -h[1]], [h[0], -h[1]], [h[0], h[1]], [-h[0], h[1]])]


def gaps_2d(world, limit):
    """Free widths (between obstacles, and obstacles and bounds) narrower than limit: a list of
    (width, name_a, name_b). A passage admits the robot iff width > 2 radius."""
    polys = [box_polygon(b) for b in world["boxes"]]
    out = []
    for i in range(len(polys)):
        for j in range(i + 1, len(polys)):
            d = polygon_distance(polys[i], polys[j])
            if 0 < d < limit:
                out.append((d, "obstacles[%d]" % i, "obstacles[%d]" % j))
        for ax in range(2):
            lo = min(v[ax] for v in polys[i]) - world["lower"][ax]
            hi = world["upper"][ax] - max(v[ax] for v in polys[i])
            for d, side in ((lo, "lower"), (hi, "upper")):
                if 0 < d < limit:
                    out.append((d, "obstacles[%d]" % i, "bounds.%s[%s]" % (side, "xy"[ax])))
    return sorted(out)


# ---------------------------------------------------------------------------------------------
# command line


def _fmt(v):
    return "inf" if v == math.inf else "%.3f" % v


def check(problem, solution=None, out=sys.stdout, quiet=False):
    ok = True
    w = problem["world"]

    def say(s):
        if not quiet:
            print(s, file=out)

    say("world %s (%dD, %d obstacles, robot radius %.3f), system %s"
        % (w["name"], w["dimension"], len(w["boxes"]), w["radius"], problem["system"]))
    for name in ("start", "goal"):
        x = problem[name]
        free, co, cb, idx, within = state_ok(problem, x)
        ok = ok and free and within
        say("%-5s %s: %s, %s; clearance to obstacles %s (nearest %s), to bounds %s"
            % (name, [round(v, 4) for v in x[:problem["pos_dim"]]],
               "free" if free else "IN COLLISION",
               "within state bounds" if within else "OUTSIDE STATE BOUNDS",
               _fmt(co), "none" if idx is None else "obstacles[%d]" % idx, _fmt(cb)))
    if solution is not None:
        states = [x for _, x in solution["trajectory"]] + solution["waypoints"]
        worst, worst_i, bad, outside = math.inf, None, 0, 0
        for i, x in enumerate(states):
            free, co, cb, idx, within = state_ok(problem, x)
            c = min(co, cb)
            if c < worst:
                worst, worst_i = c, i
            bad += 0 if free else 1
            outside += 0 if within else 1
        ok = ok and bad == 0 and outside == 0
        say("solution %s: %d trajectory states + %d waypoints; %d in collision, %d outside "
            "state bounds; minimum clearance %s (state %s)"
            % (solution["path"], len(solution["trajectory"]), len(solution["waypoints"]), bad,
               outside, _fmt(worst), worst_i))
        if solution["waypoints"]:
            for name, x, y in (("start", solution["waypoints"][0], problem["start"]),
                               ("goal", solution["waypoints"][-1], problem["goal"])):
                err = max(abs(a - b) for a, b in zip(x, y))
                if err > 1e-6:
                    ok = False
                    say("solution %s waypoint differs from the problem's by %.3g" % (name, err))
    say("OK" if ok else "PROBLEM FOUND")
    return ok


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("problem", help="problem descriptor (JSON)")
    ap.add_argument("--solution", help="solution file to check too")
    ap.add_argument("--quiet", action="store_true", help="only the exit status")
    ap.add_argument("--gaps", type=float, metavar="W",
                    help="2D only: also list free widths between obstacles/bounds below W m")
    args = ap.parse_args(argv)
    try:
        problem = load_problem(args.problem)
        solution = load_solution(args.solution, problem) if args.solution else None
    except InputError as e:
        print("worldcheck.py: error: %s" % e, file=sys.stderr)
        return 2
    ok = check(problem, solution, quiet=args.quiet)
    if args.gaps:
        if problem["pos_dim"] != 2:
            print("worldcheck.py: --gaps is for 2D worlds only", file=sys.stderr)
        else:
            w = problem["world"]
            for d, a, b in gaps_2d(w, args.gaps):
                print("gap %.3f m between %s and %s%s" % (
                    d, a, b, "" if d > 2 * w["radius"] else "  (robot does NOT fit)"))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
