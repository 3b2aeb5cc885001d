#!/usr/bin/env bash
# Everything needed to run every btit test on a fresh Debian 12 machine: installs the Debian
# packages (scripts/install-deps.sh), builds, and runs the whole suite through CTest (C++
# GoogleTest suites, the Python analysis tests, the repository checks).
#
# --sanitize: builds with AddressSanitizer + UndefinedBehaviorSanitizer into build-sanitize/
# (scripts/build.sh --sanitize) and runs the whole suite there, every report fatal (about 7
# minutes on 2 busy cores). Further arguments go to ctest (e.g. -R planners).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
sanitize=0
if [ "${1:-}" = "--sanitize" ]; then sanitize=1; shift; fi
"$root/scripts/install-deps.sh"
if [ "$sanitize" -eq 0 ]; then
  "$root/scripts/build.sh"
  cd "${BTIT_BUILD_DIR:-$root/build}"
  ctest --output-on-failure -j "${BTIT_JOBS:-$(nproc)}" "$@"
  exit 0
fi

"$root/scripts/build.sh" --sanitize
cd "${BTIT_BUILD_DIR:-$root/build-sanitize}"
# halt_on_error: the first report ends the process with a failure; detect_leaks: LeakSanitizer
# too; UBSan is compiled with -fno-sanitize-recover, the options add its stack traces.
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:check_initialization_order=1:strict_init_order=1:detect_stack_use_after_return=1:print_summary=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
ctest --output-on-failure -j "${BTIT_JOBS:-$(nproc)}" "$@"
