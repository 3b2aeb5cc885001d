#!/usr/bin/env -S /usr/bin/python3
"""Generates the btit worlds and problem descriptors in this folder.

    /usr/bin/python3 environments/worlds/make_worlds.py

The JSON files are the source of truth that the C++ loads; this script documents how they were
laid out (walls as thin boxes, walls with doors/windows split into boxes around the openings)
and regenerates them byte-for-byte. See README.md for the features of each world.
"""

import json
import os

HERE = os.path.dirname(os.path.abspath(__file__))
T = 0.2  # wall thickness in the 2D lab [m]


def r6(v):
    return round(float(v), 6)


def box2(cx, cy, sx, sy, yaw=None):
    b = {"type": "box", "center": [r6(cx), r6(cy)], "size": [r6(sx), r6(sy)]}
    if yaw:
        b["yaw"] = r6(yaw)
    return b


def hwall(y, x0, x1, gaps=(), t=T):
    """Horizontal wall at y from x0 to x1, with doors gaps = [(a, b), ...] left open."""
    out, x = [], x0
    for a, b in sorted(gaps) + [(x1, x1)]:
        if a > x + 1e-9:
            out.append(box2((x + a) / 2, y, a - x, t))
        x = b
    return out


def vwall(x, y0, y1, gaps=(), t=T):
    """Vertical wall at x from y0 to y1, with doors gaps left open."""
    out, y = [], y0
    for a, b in sorted(gaps) + [(y1, y1)]:
        if a > y + 1e-9:
            out.append(box2(x, (y + a) / 2, t, a - y))
        y = b
    return out


def box3(c, s, rpy=None):
    b = {"type": "box", "center": [r6(v) for v in c], "size": [r6(v) for v in s]}
    if rpy and any(rpy):
        b["rpy"] = [r6(v) for v in rpy]
    return b


def slab(axis, at, lo, hi, holes=(), t=0.3):
    """A slab perpendicular to `axis` (0 x, 1 y, 2 z) at coordinate `at`, covering the
    rectangle lo..hi in the other two axes (in increasing axis order), minus rectangular
    holes [((u0, v0), (u1, v1)), ...]. Returns axis-aligned boxes (strips)."""
    others = [a for a in range(3) if a != axis]
    us = sorted(set([lo[0], hi[0]] + [h[0][0] for h in holes] + [h[1][0] for h in holes]))
    strips = []
    for u0, u1 in zip(us[:-1], us[1:]):
        if u1 - u0 < 1e-9:
            continue
        um = (u0 + u1) / 2
        cover = sorted((h[0][1], h[1][1]) for h in holes if h[0][0] < um < h[1][0])
        ivs, v = [], lo[1]
        for a, b in cover + [(hi[1], hi[1])]:
            if a > v + 1e-9:
                ivs.append((v, a))
            v = max(v, b)
        strips.append([u0, u1, ivs])
    # merge neighbouring strips with the same solid intervals
    merged = []
    for s in strips:
        if merged and merged[-1][2] == s[2] and abs(merged[-1][1] - s[0]) < 1e-9:
            merged[-1][1] = s[1]
        else:
            merged.append(s)
    out = []
    for u0, u1, ivs in merged:
        for v0, v1 in ivs:
            c, s = [0.0] * 3, [0.0] * 3
            c[axis], s[axis] = at, t
            c[others[0]], s[others[0]] = (u0 + u1) / 2, u1 - u0
            c[others[1]], s[others[1]] = (v0 + v1) / 2, v1 - v0
            out.append(box3(c, s))
    return out


# ---------------------------------------------------------------------------------------------
# 2D lab for the double integrator (14 x 8 m)


def lab_dir():
    obs = []
    # -- start enclosure (south-west room), interior [0, 2.9] x [0, 2.6]
    obs += vwall(3.0, 0.0, 2.8, gaps=[(1.7, 2.5)])          # east door, 0.8 m
    obs += hwall(2.7, 0.0, 3.1, gaps=[(0.35, 1.15)])        # north door, 0.8 m
    obs.append(box2(2.05, 1.05, 0.9, 0.45, yaw=0.6))        # cabinet beside the start
    # -- goal enclosure (north-east room), interior [11.1, 14] x [5.4, 8]
    obs += vwall(11.0, 5.2, 8.0, gaps=[(5.55, 6.35)])       # west door, 0.8 m
    obs += hwall(5.3, 11.1, 14.0, gaps=[(11.45, 12.25)])    # south door, 0.8 m
    obs.append(box2(12.3, 6.6, 0.9, 0.35, yaw=-0.7))        # bench inside the goal room
    # -- west hall [0, 2.9] x [2.8, 8]: wall to the centre with a narrow door
    obs += vwall(3.0, 2.6, 7.1, gaps=[(3.55, 4.35)])        # west door, 0.8 m
    obs.append(box2(0.9845, 5.0, 2.0, 0.5, yaw=-0.55))       # shelf: 0.9 m bottleneck
    # -- south aisle [3.1, 11] x [0, 2.6] with a chicane (sharp S-turn, 0.9 m gaps)
    obs += hwall(2.7, 3.1, 9.6)                             # south divider
    obs += vwall(5.0, 0.0, 1.7)                             # baffle from the floor
    obs += vwall(6.6, 0.9, 2.6)                             # baffle from the divider
    # -- central island of lab benches (irregular, rotated), with a diagonal slot
    obs.append(box2(5.25, 4.35, 2.3, 1.0, yaw=0.35))        # bench A
    obs.append(box2(8.55, 4.3, 2.5, 0.9, yaw=-0.30))       # bench B
    obs.append(box2(6.85, 6.1, 0.8, 0.8, yaw=0.785398))    # pillar C (diamond)
    obs.append(box2(4.35, 6.45, 0.7, 0.5, yaw=0.3))         # crate in the north aisle
    obs.append(box2(6.4, 7.75, 1.8, 0.5))                    # desk against the north wall
    # -- north aisle, split near the goal room: the upper lane is a dead end aimed at the goal
    obs += hwall(6.9, 8.3, 10.9)
    # -- east hall [9.6, 14] x [0, 5.2]: crates and a dead-end lane along the east wall
    obs += vwall(13.0, 1.3, 5.2)                            # east lane, closed at its top
    obs.append(box2(11.4, 2.6, 1.3, 0.6, yaw=0.5))          # crate
    obs.append(box2(10.2, 1.0, 0.6, 0.6, yaw=0.3))          # small crate
    return {"name": "lab_dir", "dimension": 2,
            "bounds": {"lower": [0, 0], "upper": [14, 8]},
            "robot": {"radius": 0.2}, "obstacles": obs}


def empty_2d():
    return {"name": "empty_2d", "dimension": 2, "bounds": {"lower": [0, 0], "upper": [10, 10]},
            "robot": {"radius": 0.2}, "obstacles": []}


def wall_gap_2d():
    # wall across the middle (x = 5, 0.3 m thick) with a 1.5 m gap centred at y = 5
    obs = vwall(5.0, 0.0, 10.0, gaps=[(4.25, 5.75)], t=0.3)
    return {"name": "wall_gap_2d", "dimension": 2,
            "bounds": {"lower": [0, 0], "upper": [10, 10]},
            "robot": {"radius": 0.2}, "obstacles": obs}


def empty_3d():
    return {"name": "empty_3d", "dimension": 3,
            "bounds": {"lower": [0, 0, 0], "upper": [10, 10, 10]},
            "robot": {"radius": 0.25}, "obstacles": []}


def wall_gap_3d():
    # slab at x = 5 (0.3 m thick) with a 2 x 2 m square gap centred at (y, z) = (5, 5)
    obs = slab(0, 5.0, (0, 0), (10, 10), holes=[((4, 4), (6, 6))])
    return {"name": "wall_gap_3d", "dimension": 3,
            "bounds": {"lower": [0, 0, 0], "upper": [10, 10, 10]},
            "robot": {"radius": 0.25}, "obstacles": obs}


# ---------------------------------------------------------------------------------------------
# 3D lab for the linearized quadrotor (18 x 10 x 8 m)


def lab_lq():
    t = 0.3  # wall / floor thickness
    obs = []
    # -- zone A (x < 6): start bay [0, 3.6] x [0, 3.4] x [0, 3] with a low east window and a
    #    ceiling hatch; crates and a tilted beam outside it
    obs += slab(0, 3.6, (0, 0), (3.4, 3.0), holes=[((0.9, 0.9), (2.1, 2.1))], t=t)
    obs += slab(1, 3.4, (0, 0), (3.75, 3.0), t=t)
    obs += slab(2, 3.0, (0, 0), (3.75, 3.55), holes=[((2.2, 2.0), (3.4, 3.2))], t=t)
    obs.append(box3((4.9, 1.7, 0.7), (1.0, 1.4, 1.4), rpy=(0, 0, 0.45)))      # crate
    obs.append(box3((2.0, 6.8, 0.8), (2.2, 1.0, 1.6), rpy=(0, 0, -0.3)))      # bench
    obs.append(box3((4.3, 5.6, 3.6), (0.35, 0.35, 7.0), rpy=(0.45, 0, 0)))    # tilted beam
    obs.append(box3((1.6, 5.0, 5.2), (1.8, 1.8, 0.3), rpy=(0.25, -0.2, 0.5)))  # tilted panel
    # -- partition P1 (x = 6): low south window W1a, high north window W1b (1.2 x 1.2 m)
    obs += slab(0, 6.0, (0, 0), (10, 8),
                holes=[((1.0, 1.0), (2.2, 2.2)), ((7.6, 5.4), (8.8, 6.6))], t=t)
    # -- zone B (6 < x < 13): a mezzanine floor at z = 4 splits it into two levels
    obs += slab(2, 4.0, (6.15, 0), (12.85, 10), holes=[((6.6, 7.4), (7.8, 8.6))], t=t)
    #    lower level: divider y = 5 attached to P1 -> U-shaped channel around its east end
    obs += slab(1, 5.0, (6.15, 0), (11.2, 3.85), t=t)
    obs.append(box3((9.0, 2.6, 0.6), (1.4, 0.8, 1.2), rpy=(0, 0, 0.6)))      # crate, south leg
    #    upper level: divider y = 5 attached to P2 -> the north side is a dead end at P2
    obs += slab(1, 5.0, (8.5, 4.15), (12.85, 8), t=t)
    obs.append(box3((10.5, 7.3, 4.8), (1.6, 1.0, 1.0), rpy=(0, 0, 0.35)))    # crate, upper
    obs.append(box3((9.6, 2.4, 6.0), (3.6, 0.3, 0.3), rpy=(0.3, 0.25, -0.5)))  # slanted pipe
    # -- partition P2 (x = 13): low north window W2a, high south window W2b (1.2 x 1.2 m)
    obs += slab(0, 13.0, (0, 0), (10, 8),
                holes=[((6.4, 1.0), (7.6, 2.2)), ((1.4, 5.4), (2.6, 6.6))], t=t)
    # -- zone C (x > 13): goal cage [15.2, 18] x [6.6, 10] x [4.6, 8] with a west window and a
    #    floor hatch; a slanted ramp and crates below it
    obs += slab(2, 4.6, (15.05, 6.45), (18, 10), holes=[((15.9, 7.0), (17.1, 8.2))], t=t)
    obs += slab(0, 15.2, (6.45, 4.45), (10, 8), holes=[((7.8, 5.7), (8.8, 6.7))], t=t)
    obs += slab(1, 6.6, (15.05, 4.45), (18, 8), t=t)
    obs.append(box3((15.6, 3.0, 1.6), (4.0, 2.4, 0.3), rpy=(0, -0.55, 0.2)))  # ramp
    obs.append(box3((14.6, 8.4, 0.9), (1.2, 1.2, 1.8), rpy=(0, 0, 0.7)))      # crate
    obs.append(box3((17.0, 5.0, 3.0), (0.5, 0.5, 6.0)))                        # column
    return {"name": "lab_lq", "dimension": 3,
            "bounds": {"lower": [0, 0, 0], "upper": [18, 10, 8]},
            "robot": {"radius": 0.25}, "obstacles": obs}



# ---------------------------------------------------------------------------------------------
# Held-out worlds: laid out once for measuring planners on maps nobody tuned a parameter on.
# Their layouts were fixed before any planner ran on them; do not adjust them to a result.


def office_di():
    """12 x 9 m office floor: two rows of offices on either side of a corridor that bends."""
    obs = []
    # south row of offices (y 0..3.6), doors onto the corridor at uneven positions
    obs += hwall(3.6, 0.0, 12.0, gaps=[(1.0, 1.8), (5.3, 6.1), (9.9, 10.7)])
    obs += vwall(3.5, 0.0, 3.5)
    obs += vwall(7.8, 0.0, 3.5, gaps=[(0.4, 1.2)])          # connecting door near the floor
    # north row of offices (y 5.4..9), doors elsewhere
    obs += hwall(5.4, 0.0, 12.0, gaps=[(2.6, 3.4), (7.0, 7.8), (10.8, 11.6)])
    obs += vwall(4.6, 5.5, 9.0)
    obs += vwall(8.9, 5.5, 9.0, gaps=[(7.9, 8.7)])
    # furniture: desks rotated in the offices, a copier block in the corridor
    obs.append(box2(2.0, 1.6, 1.4, 0.6, yaw=0.5))
    obs.append(box2(5.7, 2.2, 1.6, 0.6, yaw=-0.4))
    obs.append(box2(10.0, 1.8, 1.2, 1.2, yaw=0.785398))
    obs.append(box2(6.4, 4.5, 0.8, 0.6))                    # copier: corridor narrows to 0.6 m
    obs.append(box2(2.3, 7.3, 1.8, 0.7, yaw=-0.3))
    obs.append(box2(6.8, 7.2, 1.0, 1.4, yaw=0.2))
    obs.append(box2(10.4, 7.6, 1.5, 0.5, yaw=0.6))
    return {"name": "office_di", "dimension": 2,
            "bounds": {"lower": [0, 0], "upper": [12, 9]},
            "robot": {"radius": 0.2}, "obstacles": obs}


def warehouse_di():
    """16 x 10 m warehouse: shelving rows with cross aisles at different heights."""
    obs = []
    xs = [2.5, 4.5, 6.5, 8.5, 10.5, 12.5]
    cross = [(3.0, 4.0), (6.2, 7.2), (1.2, 2.2), (4.6, 5.6), (7.4, 8.4), (2.8, 3.8)]
    for x, gap in zip(xs, cross):
        obs += vwall(x, 0.9, 9.1, gaps=[gap], t=0.6)        # a shelving row, 0.6 m deep
    obs.append(box2(1.2, 5.0, 0.8, 0.8, yaw=0.4))           # pallets in the aisles
    obs.append(box2(7.5, 2.0, 0.7, 0.9, yaw=-0.5))
    obs.append(box2(9.5, 8.2, 0.9, 0.6, yaw=0.3))
    obs.append(box2(14.3, 4.4, 1.6, 0.5, yaw=-0.6))
    return {"name": "warehouse_di", "dimension": 2,
            "bounds": {"lower": [0, 0], "upper": [16, 10]},
            "robot": {"radius": 0.2}, "obstacles": obs}


def atrium_lq():
    """16 x 10 x 7 m two-storey hall: a floor at z = 3.5 with a stairwell opening and an
    atrium hole, a wall across each storey with windows, start low, goal high."""
    t = 0.3
    obs = []
    obs += slab(2, 3.5, (0, 0), (16, 10),
                holes=[((2.0, 6.5), (3.4, 7.9)), ((9.0, 1.5), (11.0, 3.5))], t=t)
    obs += slab(0, 7.0, (0, 0), (10, 3.35), holes=[((4.0, 1.0), (5.3, 2.3))], t=t)   # ground
    obs += slab(0, 5.5, (0, 3.65), (10, 7), holes=[((7.5, 4.6), (8.8, 5.9))], t=t)    # upper
    obs.append(box3((3.5, 2.0, 0.8), (1.2, 2.0, 1.6), rpy=(0, 0, 0.4)))     # crates below
    obs.append(box3((12.5, 6.5, 1.2), (2.0, 1.0, 2.4), rpy=(0, 0, -0.3)))
    obs.append(box3((8.0, 8.0, 5.2), (0.3, 0.3, 3.2), rpy=(0.5, 0, 0)))    # slanted strut
    obs.append(box3((13.0, 3.0, 5.0), (2.0, 1.5, 0.3), rpy=(0.2, 0.3, 0.1)))
    return {"name": "atrium_lq", "dimension": 3,
            "bounds": {"lower": [0, 0, 0], "upper": [16, 10, 7]},
            "robot": {"radius": 0.25}, "obstacles": obs}

# Enclosure family: one 14 x 8 m lab, start and goal rooms whose doors narrow from absent to
# tight, the rest fixed. It isolates what enclosures around start and goal do to planners
# (the paper's DI lab has them): the door faces away from the other room, so the straight
# line to the other root always hits the room's wall.
ENCLOSURE_DOORS = [None, 1.6, 1.1, 0.8, 0.6]  # door width [m]; None: no rooms at all


def enclosure_di(door):
    obs = []
    if door is not None:
        # start room [0, 3] x [0, 2.5]: door in its north wall at the west end
        obs += vwall(3.1, 0.0, 2.7)
        obs += hwall(2.6, 0.0, 3.2, gaps=[(0.3, 0.3 + door)])
        # goal room [11, 14] x [5.5, 8]: door in its south wall at the east end
        obs += vwall(10.9, 5.3, 8.0)
        obs += hwall(5.4, 10.8, 14.0, gaps=[(13.7 - door, 13.7)])
    # the fixed middle: a few islands between the rooms
    obs.append(box2(6.0, 3.2, 2.2, 0.8, yaw=0.4))
    obs.append(box2(8.6, 5.2, 1.6, 0.8, yaw=-0.5))
    obs.append(box2(9.0, 1.8, 1.0, 1.0, yaw=0.785398))
    obs.append(box2(4.2, 6.2, 1.4, 0.7, yaw=-0.2))
    name = "enclosure_di_open" if door is None else "enclosure_di_%03d" % round(door * 100)
    return name, {"name": name, "dimension": 2,
                  "bounds": {"lower": [0, 0], "upper": [14, 8]},
                  "robot": {"radius": 0.2}, "obstacles": obs}


# ---------------------------------------------------------------------------------------------


def problem(system, world, start, goal):
    return {"system": system, "world": world, "start": start, "goal": goal}


def hover(p):
    return list(p) + [0.0] * 7


def write(name, obj):
    text = json.dumps(obj, indent=None, separators=(", ", ": "))
    # one obstacle per line keeps the files reviewable
    if "obstacles" in obj:
        head = dict(obj)
        obs = head.pop("obstacles")
        lines = ["{"]
        for k, v in head.items():
            lines.append("  %s: %s," % (json.dumps(k), json.dumps(v)))
        lines.append('  "obstacles": [')
        for i, o in enumerate(obs):
            lines.append("    %s%s" % (json.dumps(o), "," if i + 1 < len(obs) else ""))
        lines.append("  ]")
        lines.append("}")
        text = "\n".join(lines)
    else:
        text = "{\n" + ",\n".join("  %s: %s" % (json.dumps(k), json.dumps(v))
                                  for k, v in obj.items()) + "\n}"
    with open(os.path.join(HERE, name), "w") as f:
        f.write(text + "\n")


def main():
    write("lab_dir.json", lab_dir())
    write("lab_lq.json", lab_lq())
    write("empty_2d.json", empty_2d())
    write("wall_gap_2d.json", wall_gap_2d())
    write("empty_3d.json", empty_3d())
    write("wall_gap_3d.json", wall_gap_3d())
    di = "double_integrator_2d"
    lq = "linearized_quadrotor"
    write("lab_dir.problem.json",
          problem(di, "lab_dir.json", [1.0, 1.0, 0.0, 0.0], [13.0, 7.0, 0.0, 0.0]))
    write("lab_lq.problem.json",
          problem(lq, "lab_lq.json", hover([1.5, 1.5, 1.5]), hover([16.5, 8.5, 6.5])))
    write("wall_gap_di.problem.json",
          problem(di, "wall_gap_2d.json", [2.0, 2.0, 0.0, 0.0], [8.0, 8.0, 0.0, 0.0]))
    write("wall_gap_lq.problem.json",
          problem(lq, "wall_gap_3d.json", hover([2.0, 3.0, 3.0]), hover([8.0, 7.0, 7.0])))
    write("empty_di.problem.json",
          problem(di, "empty_2d.json", [2.0, 2.0, 0.0, 0.0], [8.0, 8.0, 0.0, 0.0]))
    write("office_di.json", office_di())
    write("warehouse_di.json", warehouse_di())
    write("atrium_lq.json", atrium_lq())
    write("office_di.problem.json",
          problem(di, "office_di.json", [1.0, 1.0, 0.0, 0.0], [11.2, 6.3, 0.0, 0.0]))
    write("warehouse_di.problem.json",
          problem(di, "warehouse_di.json", [0.8, 0.6, 0.0, 0.0], [15.2, 9.4, 0.0, 0.0]))
    write("atrium_lq.problem.json",
          problem(lq, "atrium_lq.json", hover([1.5, 1.5, 1.5]), hover([14.5, 8.5, 5.5])))
    for door in ENCLOSURE_DOORS:
        name, world = enclosure_di(door)
        write(name + ".json", world)
        write(name + ".problem.json",
              problem(di, name + ".json", [1.0, 1.0, 0.0, 0.0], [13.0, 7.0, 0.0, 0.0]))
    write("empty_lq.problem.json",
          problem(lq, "empty_3d.json", hover([2.0, 2.0, 2.0]), hover([8.0, 8.0, 8.0])))


if __name__ == "__main__":
    main()
