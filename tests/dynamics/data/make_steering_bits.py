#!/usr/bin/python3
"""Writes tests/dynamics/data/steering_bits.json: tau* and cost of random state pairs of the
built-in systems, exactly as a given btit computes them (`btit steer`), for the test that
steering's speed-ups keep every result bit for bit (SteeringBits in SteeringPropertiesTest.cpp).

  /usr/bin/python3 tests/dynamics/data/make_steering_bits.py --btit PREFIX/bin/btit \
      --label 'v0.3.0 (913444f)'

Pairs: half uniform within the state bounds, half a random state and a nearby one (the pairs a
planner's neighbourhoods steer), with a fixed seed. Values are written as hexadecimal floats
(float.hex), so that the file holds the exact doubles."""
import argparse
import json
import os
import random
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
BUILTIN = os.path.join(HERE, "..", "..", "..", "dynamics", "builtin_systems.json")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--btit", required=True)
    parser.add_argument("--label", required=True, help="which btit, e.g. 'v0.3.0 (913444f)'")
    parser.add_argument("--pairs", type=int, default=400, help="pairs per system")
    parser.add_argument("-o", "--out", default=os.path.join(HERE, "steering_bits.json"))
    args = parser.parse_args()
    rng = random.Random(2026)
    systems = {}
    with open(BUILTIN) as f:
        builtin = json.load(f)["systems"]
    for entry in builtin:
        name = entry["name"]
        lower = entry["state_bounds"]["lower"]
        upper = entry["state_bounds"]["upper"]
        pairs = []
        for k in range(args.pairs):
            x0 = [rng.uniform(lo, hi) for lo, hi in zip(lower, upper)]
            if k % 2 == 0:
                x1 = [rng.uniform(lo, hi) for lo, hi in zip(lower, upper)]
            else:
                x1 = [min(hi, max(lo, v + rng.gauss(0.0, 0.15 * (hi - lo))))
                      for v, lo, hi in zip(x0, lower, upper)]
            out = subprocess.run(
                [args.btit, "steer", "--system", name, "--from", ",".join(repr(v) for v in x0),
                 "--to", ",".join(repr(v) for v in x1)], capture_output=True, text=True)
            if out.returncode != 0:
                sys.exit(f"make_steering_bits.py: btit steer failed for {name}: {out.stderr}")
            result = json.loads(out.stdout)
            pairs.append({"from": [v.hex() for v in x0], "to": [v.hex() for v in x1],
                          "tau": float(result["tau"]).hex(), "cost": float(result["cost"]).hex()})
        systems[name] = pairs
    with open(args.out, "w") as f:  # one pair per line
        f.write('{"written_by": %s,\n "systems": {\n' % json.dumps(args.label))
        for s, (name, pairs) in enumerate(systems.items()):
            f.write('  %s: [\n' % json.dumps(name))
            f.write(",\n".join("   " + json.dumps(pair, separators=(",", ":")) for pair in pairs))
            f.write("\n  ]%s\n" % ("," if s + 1 < len(systems) else ""))
        f.write(" }\n}\n")


if __name__ == "__main__":
    main()
