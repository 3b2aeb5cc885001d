#!/usr/bin/env bash
# The map of btit's modules (docs/ARCHITECTURE.md): configures the project into a scratch
# directory with `cmake --graphviz` (what is drawn: CMakeGraphVizOptions.cmake, btit's own
# targets only) and writes docs/modules.dot, plus docs/modules.svg when Graphviz's `dot` is
# installed. --check: writes nothing and fails when docs/modules.dot differs from what CMake
# draws now (the test repository.module_map), so the map cannot drift from the build.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
check=0
for arg in "$@"; do
  case "$arg" in
    --check) check=1 ;;
    *) echo "module-map.sh: error: unknown argument '$arg' (only --check)" >&2; exit 2 ;;
  esac
done
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cmake -S "$root" -B "$work/build" --graphviz="$work/modules.dot" >/dev/null
if [ "$check" = 1 ]; then
  if ! diff -u "$root/docs/modules.dot" "$work/modules.dot"; then
    echo "module-map.sh: docs/modules.dot is out of date: run scripts/module-map.sh" >&2
    exit 1
  fi
  exit 0
fi
cp "$work/modules.dot" "$root/docs/modules.dot"
if command -v dot >/dev/null 2>&1; then
  dot -Tsvg "$root/docs/modules.dot" -o "$root/docs/modules.svg"
else
  echo "module-map.sh: Graphviz's dot not installed (apt-get install graphviz): docs/modules.svg not redrawn" >&2
fi
