#!/usr/bin/env bash
# Everything needed to run every btit test on a fresh Debian 12 machine: installs the Debian
# packages (scripts/install-deps.sh), builds, and runs the whole suite through CTest (C++
# GoogleTest suites and the Python analysis tests).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh"
cd "${BTIT_BUILD_DIR:-$root/build}"
ctest --output-on-failure -j "${BTIT_JOBS:-$(nproc)}" "$@"
