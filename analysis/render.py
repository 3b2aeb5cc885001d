#!/usr/bin/env -S /usr/bin/python3
"""Render a btit world (from a problem descriptor) and, optionally, a solution.

Usage:
    /usr/bin/python3 analysis/render.py PROBLEM.json [--solution SOLUTION.json] -o OUT.png
        [-o OUT.svg] [--views xy,xz[,yz]] [--slice z=1.5 ...] [--title TEXT] [--dpi N]

The same way to pass a problem and a solution as worldcheck.py: the problem first, the solution
with --solution (the old `render.py PROBLEM SOLUTION` still works and warns).

2D worlds: top view, every box (rotated ones exactly), the robot's disc at the start (green)
and the goal (red). 3D worlds: top (x-y) and side (x-z) views side by side (add yz for a front
view); each box is drawn as the exact outline of its projection (convex hull of its 8
corners), translucent so that stacked obstacles look darker. --slice AXIS=VALUE adds a section
view: the exact cross-sections of the boxes with that plane (this shows windows in walls and
holes in floors, which projections hide).

With a solution file (docs/ARCHITECTURE.md "Solution file"), the dense trajectory is drawn as a
line and the waypoints as dots; the title gives planner, cost and duration.

The output format follows each -o file's extension (.png, .svg, .pdf). Exit status 2 on bad
input (missing file, bad JSON, missing field), naming the file and the field.
"""

import argparse
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from worldcheck import InputError, load_problem, load_solution  # noqa: E402

AXES = {"x": 0, "y": 1, "z": 2}
OBSTACLE_FACE = "#7f8c99"
OBSTACLE_EDGE = "#2c3e50"
START_COLOR = "#1a9e3a"
GOAL_COLOR = "#d62728"
PATH_COLOR = "#1f4fd6"


def hull(points):
    """Convex hull (counter-clockwise) of 2D points, Andrew's monotone chain."""
    pts = sorted(set((round(p[0], 12), round(p[1], 12)) for p in points))
    if len(pts) <= 2:
        return pts

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower, upper = [], []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return lower[:-1] + upper[:-1]


def box_edges(box):
    """The 12 edges of a 3D box as pairs of corner points."""
    c = box.corners()
    edges = []
    for i in range(8):
        for k in range(3):
            j = i ^ (1 << k)
            if j > i:
                edges.append((c[i], c[j]))
    return edges


def section(box, axis, value):
    """Exact cross-section polygon of a 3D box with the plane p[axis] = value (other two axes,
    in increasing axis order), or None."""
    pts = []
    for a, b in box_edges(box):
        da, db = a[axis] - value, b[axis] - value
        if abs(da) < 1e-12:
            pts.append(a)
        if abs(db) < 1e-12:
            pts.append(b)
        if da * db < 0:
            t = da / (da - db)
            pts.append([a[i] + t * (b[i] - a[i]) for i in range(3)])
    keep = [i for i in range(3) if i != axis]
    poly = hull([(p[keep[0]], p[keep[1]]) for p in pts])
    return poly if len(poly) >= 3 else None


def _fmt_num(v, unit=""):
    if v is None:
        return "none"
    return ("%.4g" % v) + unit


def draw_panel(ax, problem, solution, view, show_labels=True, label_obstacles=False):
    import matplotlib.patches as mpatches

    w = problem["world"]
    dim = w["dimension"]
    lo, hi = w["lower"], w["upper"]
    r = w["radius"]
    if dim == 2:
        i, j, kind, value = 0, 1, "proj", None
    elif view[0] == "slice":
        axis, value = view[1], view[2]
        i, j = [a for a in range(3) if a != axis]
        kind = "slice"
    else:
        i, j = AXES[view[0]], AXES[view[1]]
        kind, value = "proj", None
    names = "xyz"

    ax.add_patch(mpatches.Rectangle((lo[i], lo[j]), hi[i] - lo[i], hi[j] - lo[j], fill=False,
                                    edgecolor="black", linewidth=1.5, zorder=1))
    alpha = 1.0 if (dim == 2 or kind == "slice") else 0.35
    for b in w["boxes"]:
        if kind == "slice":
            poly = section(b, view[1], value)
            if poly is None:
                continue
        else:
            poly = hull([(c[i], c[j]) for c in b.corners()])
        ax.add_patch(mpatches.Polygon(poly, closed=True, facecolor=OBSTACLE_FACE,
                                      edgecolor=OBSTACLE_EDGE, linewidth=0.6, alpha=alpha,
                                      zorder=2))
        if label_obstacles:
            cx = sum(p[0] for p in poly) / len(poly)
            cy = sum(p[1] for p in poly) / len(poly)
            ax.text(cx, cy, str(w["boxes"].index(b)), fontsize=6, ha="center", va="center",
                    color="#b00000", zorder=8)

    def robot(x, color, label):
        p = (x[i], x[j])
        if kind == "slice":
            d = x[view[1]] - value
            if abs(d) >= r and r > 0:
                ax.plot(*p, marker="x", color=color, markersize=6, zorder=6)
                return
        ax.add_patch(mpatches.Circle(p, max(r, 1e-3), facecolor=color, edgecolor="black",
                                     linewidth=0.8, alpha=0.85, zorder=5))
        ax.plot(*p, marker="o", color="black", markersize=2, zorder=6)
        if show_labels:
            ax.annotate(label, p, xytext=(7, 7), textcoords="offset points", fontsize=8,
                        color=color, fontweight="bold", zorder=7)

    if solution is not None:
        tr = solution["trajectory"]
        if tr:
            ax.plot([x[i] for _, x in tr], [x[j] for _, x in tr], color=PATH_COLOR,
                    linewidth=1.4, zorder=3, label="trajectory")
        wps = solution["waypoints"]
        if wps:
            ax.plot([x[i] for x in wps], [x[j] for x in wps], linestyle="none", marker="o",
                    markersize=3.5, color="#ff9f1c", markeredgecolor="black",
                    markeredgewidth=0.5, zorder=4, label="waypoints")
    robot(problem["start"], START_COLOR, "start")
    robot(problem["goal"], GOAL_COLOR, "goal")

    pad = 0.02 * max(hi[i] - lo[i], hi[j] - lo[j])
    ax.set_xlim(lo[i] - pad, hi[i] + pad)
    ax.set_ylim(lo[j] - pad, hi[j] + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("%s [m]" % names[i])
    ax.set_ylabel("%s [m]" % names[j])
    ax.grid(True, linewidth=0.3, alpha=0.5, zorder=0)
    ax.set_axisbelow(True)
    if dim == 3:
        if kind == "slice":
            ax.set_title("section %s = %g m" % (names[view[1]], value), fontsize=9)
        else:
            ax.set_title({"xy": "top view (x-y)", "xz": "side view (x-z)",
                          "yz": "front view (y-z)"}.get(view[0] + view[1],
                                                        "%s-%s" % view), fontsize=9)


def parse_views(text):
    out = []
    for v in text.split(","):
        v = v.strip().lower()
        if len(v) != 2 or v[0] not in AXES or v[1] not in AXES or v[0] == v[1]:
            raise ValueError("bad view %r (use xy, xz, yz, ...)" % v)
        out.append((v[0], v[1]))
    return out


def parse_slice(text):
    try:
        a, v = text.split("=")
        a = a.strip().lower()
        if a not in AXES:
            raise ValueError
        return ("slice", AXES[a], float(v))
    except ValueError:
        raise ValueError("bad slice %r (use AXIS=VALUE, e.g. z=1.5)" % text)


def render(problem, solution, outputs, views=None, slices=(), title=None, dpi=150,
           label_obstacles=False):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    w = problem["world"]
    if w["dimension"] == 2:
        panels = [None]
    else:
        panels = list(views or [("x", "y"), ("x", "z")]) + list(slices)
    lo, hi = w["lower"], w["upper"]

    def extent(p):
        if p is None:
            return hi[0] - lo[0], hi[1] - lo[1]
        if p[0] == "slice":
            a, b = [k for k in range(3) if k != p[1]]
        else:
            a, b = AXES[p[0]], AXES[p[1]]
        return hi[a] - lo[a], hi[b] - lo[b]

    ext = [extent(p) for p in panels]
    ncol = len(panels) if len(panels) <= 3 else int(math.ceil(len(panels) / 2.0))
    nrow = int(math.ceil(len(panels) / float(ncol)))
    unit = 7.0 / max(e[0] for e in ext) if w["dimension"] == 2 else 5.0 / max(e[0] for e in ext)
    width = sum(e[0] for e in ext[:ncol]) * unit + 1.2 * ncol
    height = max(e[1] for e in ext) * unit * nrow + 1.4 * nrow + 0.8
    fig, axes = plt.subplots(nrow, ncol, figsize=(width, height), squeeze=False,
                             layout="constrained")
    for k, p in enumerate(panels):
        draw_panel(axes[k // ncol][k % ncol], problem, solution, p,
                   label_obstacles=label_obstacles)
    for k in range(len(panels), nrow * ncol):
        axes[k // ncol][k % ncol].axis("off")

    if title is None:
        title = "%s — %s" % (w["name"], problem["system"])
        if solution is not None:
            title += "\nplanner %s, cost %s, duration %s" % (
                solution["planner"], _fmt_num(solution["cost"]),
                _fmt_num(solution["duration"], " s"))
    fig.suptitle(title, fontsize=10)
    for out in outputs:
        d = os.path.dirname(os.path.abspath(out))
        os.makedirs(d, exist_ok=True)
        fig.savefig(out, dpi=dpi)
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(
        description="Render a btit world and optionally a solution trajectory.")
    ap.add_argument("problem", help="problem descriptor (JSON)")
    ap.add_argument("--solution", help="solution file (JSON) to draw too (as worldcheck.py)")
    ap.add_argument("old_solution", nargs="?", metavar="SOLUTION",
                    help=argparse.SUPPRESS)
    ap.add_argument("-o", "--out", action="append", required=True,
                    help="output file (.png, .svg, .pdf); repeat for several formats")
    ap.add_argument("--views", default="xy,xz",
                    help="3D only: comma-separated projections, e.g. xy,xz,yz (default xy,xz)")
    ap.add_argument("--slice", action="append", default=[],
                    help="3D only: add a section view AXIS=VALUE, e.g. z=1.5 (repeatable)")
    ap.add_argument("--title", help="figure title (default: world, system, solution summary)")
    ap.add_argument("--dpi", type=int, default=150)
    ap.add_argument("--label-obstacles", action="store_true",
                    help="write each obstacle's index (obstacles[i]) on it")
    args = ap.parse_args(argv)
    if args.old_solution is not None:
        # The old form, `render.py PROBLEM SOLUTION`: still accepted, with a warning, so that
        # existing scripts keep working while they move to the one convention.
        if args.solution is not None:
            print("render.py: error: give the solution once, with --solution FILE",
                  file=sys.stderr)
            return 2
        print("render.py: warning: a solution as second argument is deprecated; use "
              "--solution %s (the form worldcheck.py takes)" % args.old_solution, file=sys.stderr)
        args.solution = args.old_solution

    outs = []
    for o in args.out:
        outs.extend(x for x in o.split(",") if x)
    for o in outs:
        ext = os.path.splitext(o)[1].lower()
        if ext not in (".png", ".svg", ".pdf"):
            print("render.py: error: output %s: unsupported extension %r (use .png, .svg, .pdf)"
                  % (o, ext), file=sys.stderr)
            return 2
    try:
        views = parse_views(args.views)
        slices = [parse_slice(s) for s in args.slice]
    except ValueError as e:
        print("render.py: error: %s" % e, file=sys.stderr)
        return 2
    try:
        problem = load_problem(args.problem)
        solution = load_solution(args.solution, problem) if args.solution else None
    except InputError as e:
        print("render.py: error: %s" % e, file=sys.stderr)
        return 2
    render(problem, solution, outs, views, slices, args.title, args.dpi, args.label_obstacles)
    for o in outs:
        print(o)
    return 0


if __name__ == "__main__":
    sys.exit(main())
