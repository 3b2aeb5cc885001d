#!/usr/bin/env bash
# Configures and builds btit (Release) into build/. Used by main.sh and test.sh.
# --sanitize: the same with AddressSanitizer + UndefinedBehaviorSanitizer (CMake option
# BTIT_SANITIZE) into build-sanitize/ (BTIT_BUILD_DIR overrides either directory).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
sanitize=OFF
build_default="$root/build"
for arg in "$@"; do
  case "$arg" in
    --sanitize) sanitize=ON; build_default="$root/build-sanitize" ;;
    *) echo "build.sh: error: unknown argument '$arg' (only --sanitize)" >&2; exit 2 ;;
  esac
done
build="${BTIT_BUILD_DIR:-$build_default}"
generator=()
if command -v ninja >/dev/null 2>&1 && [ ! -f "$build/CMakeCache.txt" ]; then generator=(-G Ninja); fi
cmake -S "$root" -B "$build" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release -DBTIT_SANITIZE="$sanitize" >/dev/null
cmake --build "$build" -j "${BTIT_JOBS:-$(nproc)}"
