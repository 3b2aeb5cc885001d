#!/usr/bin/env -S /usr/bin/python3
"""Brings what is derived from btit's component registries up to date, or checks that it is.

The registries (termination policies, planners, sampling and connection strategies, systems)
are read from `btit list --json`. Three kinds of files derive from them:

- Documentation tables: in any Markdown file of the repository, the lines between
  `<!-- btit list KIND -->` and `<!-- end btit list -->` are the output of
  `btit list KIND --markdown`.
- Ablation descriptors: an `experiments/ablations/*.json` descriptor whose configurations are
  one planner each varying the same single parameter, where the planner declares that parameter
  with a list of allowed values (BTIT*'s termination, sampling, connection, heuristic_update,
  tree_reuse, edge_evaluation), has one configuration per allowed value, the planner's default
  first. Configurations already there keep their place; a missing value is appended with a
  label in the descriptor's pattern ("BTIT* termination=VALUE"); a value no longer allowed is
  dropped.
- Derived JSON files: dynamics/builtin_systems.json is `btit list systems --json`, each
  registered model's system object and default state bounds, which the Python tools read
  (analysis/worldcheck.py).

usage: scripts/sync-components.py [--check] [--btit build/bin/btit]
  Without --check it rewrites what is out of date and says which files; with --check it
  changes nothing and exits 1 naming each file that is out of date (the test
  repository.components runs it so). Exit status 2 on bad input.
"""
import argparse
import json
import os
import re
import subprocess
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
BLOCK = re.compile(r"(<!-- btit list ([a-z]+) -->\n)(.*?)(<!-- end btit list -->)", re.DOTALL)
ABLATIONS = os.path.join("experiments", "ablations")
DERIVED = {os.path.join("dynamics", "builtin_systems.json"): ("list", "systems", "--json")}


class SyncError(Exception):
    """Bad input: the message names the file and what is wrong."""


def run_btit(btit, *args):
    try:
        out = subprocess.run([btit, *args], check=True, capture_output=True, text=True)
    except OSError as e:
        raise SyncError(f"{btit}: cannot run: {e.strerror} (build btit first, or pass --btit)")
    except subprocess.CalledProcessError as e:
        raise SyncError(f"{btit} {' '.join(args)}: exit status {e.returncode}: {e.stderr.strip()}")
    return out.stdout


def markdown_files():
    listed = subprocess.run(["git", "-C", ROOT, "ls-files", "--cached", "--others",
                             "--exclude-standard", "*.md"], capture_output=True, text=True)
    files = listed.stdout.split() if listed.returncode == 0 else []
    if not files:  # not a git checkout: walk the tree
        for top, dirs, names in os.walk(ROOT):
            dirs[:] = [d for d in dirs if not d.startswith((".", "build")) and d != "results"]
            files += [os.path.relpath(os.path.join(top, n), ROOT) for n in names
                      if n.endswith(".md")]
    return sorted(f for f in files if not f.startswith("paper/results/"))


def synced_markdown(path, text, btit, tables):
    """text with every generated block replaced by btit's current table."""
    def table(match):
        kind = match.group(2)
        if kind not in tables:
            tables[kind] = run_btit(btit, "list", kind, "--markdown")
        return match.group(1) + tables[kind] + match.group(4)
    try:
        return BLOCK.sub(table, text)
    except SyncError as e:
        raise SyncError(f"{path}: {e}")


def varied_parameter(descriptor):
    """(planner, parameter) when every configuration of descriptor is of one planner and sets
    exactly the same single parameter; None otherwise."""
    configs = descriptor.get("planners")
    if not isinstance(configs, list) or not configs:
        return None
    planners = {c.get("planner") for c in configs if isinstance(c, dict)}
    keys = {tuple(sorted((c.get("parameters") or {}).keys())) for c in configs
            if isinstance(c, dict)}
    if len(planners) != 1 or len(keys) != 1 or len(next(iter(keys))) != 1:
        return None
    return next(iter(planners)), next(iter(keys))[0]


def choices(registry, planner, parameter):
    """The allowed values and the default of planner's parameter, when it declares a list of
    values ("a,b,c"; not an interval such as "1:1:100" nor a boolean's "0,1")."""
    for entry in registry["planners"]:
        if entry["name"] == planner:
            declared = entry["parameters"].get(parameter)
            if not declared or ":" in declared["range"] or "," not in declared["range"]:
                return None
            values = declared["range"].split(",")
            if set(values) == {"0", "1"}:
                return None
            return values, declared["default"]
    return None


def synced_ablation(path, descriptor, registry):
    """The descriptor with one configuration per allowed value, or None when it is not one
    component's ablation."""
    varied = varied_parameter(descriptor)
    if varied is None:
        return None
    planner, parameter = varied
    allowed = choices(registry, planner, parameter)
    if allowed is None:
        return None
    values, default = allowed
    configs = descriptor["planners"]
    first = configs[0]
    first_value = str(first["parameters"][parameter])
    suffix = f"{parameter}={first_value}"
    label = first.get("label", "")
    if not label.endswith(suffix):
        raise SyncError(f"{path}: planners[0].label: expected \"... {suffix}\", the pattern new "
                        f"configurations are labelled after, got \"{label}\"")
    prefix = label[:-len(suffix)]
    if first_value != default:
        raise SyncError(f"{path}: planners[0]: the first configuration must be {planner}'s "
                        f"default {parameter}={default} (the reference of the report's ratio "
                        f"column), got {first_value}")
    kept = [c for c in configs if str(c["parameters"][parameter]) in values]
    present = {str(c["parameters"][parameter]) for c in kept}
    for value in values:
        if value not in present:
            kept.append({"planner": planner, "label": f"{prefix}{parameter}={value}",
                         "parameters": {parameter: value}})
    return dict(descriptor, planners=kept)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--check", action="store_true", help="change nothing; exit 1 if stale")
    parser.add_argument("--btit", default=os.path.join(ROOT, "build", "bin", "btit"),
                        help="the btit program to ask (default: build/bin/btit)")
    args = parser.parse_args(argv)
    try:
        registry = json.loads(run_btit(args.btit, "list", "--json"))
        stale, blocks, tables = [], 0, {}
        for rel in markdown_files():
            path = os.path.join(ROOT, rel)
            with open(path, encoding="utf-8") as f:
                text = f.read()
            blocks += len(BLOCK.findall(text))
            new = synced_markdown(rel, text, args.btit, tables)
            if new != text:
                stale.append(rel)
                if not args.check:
                    with open(path, "w", encoding="utf-8") as f:
                        f.write(new)
        ablations = 0
        folder = os.path.join(ROOT, ABLATIONS)
        for name in sorted(os.listdir(folder)):
            if not name.endswith(".json"):
                continue
            rel = os.path.join(ABLATIONS, name)
            with open(os.path.join(ROOT, rel), encoding="utf-8") as f:
                text = f.read()
            try:
                descriptor = json.loads(text)
            except json.JSONDecodeError as e:
                raise SyncError(f"{rel}: malformed JSON: {e}")
            synced = synced_ablation(rel, descriptor, registry)
            if synced is None:
                continue
            ablations += 1
            new = json.dumps(synced, indent=2, ensure_ascii=False) + "\n"
            if new != text:
                stale.append(rel)
                if not args.check:
                    with open(os.path.join(ROOT, rel), "w", encoding="utf-8") as f:
                        f.write(new)
        for rel, command in DERIVED.items():
            path = os.path.join(ROOT, rel)
            new = run_btit(args.btit, *command)
            try:
                with open(path, encoding="utf-8") as f:
                    old = f.read()
            except FileNotFoundError:
                old = None
            if new != old:
                stale.append(rel)
                if not args.check:
                    with open(path, "w", encoding="utf-8") as f:
                        f.write(new)
    except SyncError as e:
        print(f"sync-components: error: {e}", file=sys.stderr)
        return 2
    if blocks == 0 or ablations == 0:  # a vacuous pass (wrong root, markers gone) must fail
        print(f"sync-components: found {blocks} generated tables and {ablations} component "
              "ablations: wrong root?", file=sys.stderr)
        return 1
    for rel in stale:
        print(f"{rel}: {'out of date' if args.check else 'updated'}")
    if args.check and stale:
        print("sync-components: run scripts/sync-components.py to bring these up to date "
              "(docs/EXTENDING.md)")
        return 1
    print(f"sync-components: {blocks} tables, {ablations} ablation descriptors and "
          f"{len(DERIVED)} derived files {'checked' if args.check else 'in sync'} against "
          f"{args.btit}")
    if any(rel.startswith(ABLATIONS) for rel in stale):
        # The committed study and the sizing of the experiments derive from the descriptors too.
        print("ablation descriptors changed; bring what derives from them up to date "
              "(docs/EXTENDING.md):\n"
              "  /usr/bin/python3 analysis/sizing.py --write\n"
              "  /usr/bin/python3 analysis/conformance.py paper/results\n"
              "  ./scripts/reproduce.sh --report-only --commit-results")
    return 0


if __name__ == "__main__":
    sys.exit(main())
