#!/usr/bin/env bash
# Installs every Debian package btit needs to build, test and run. Idempotent: when all
# packages are present it only runs dpkg-query and exits (no apt-get update).
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libompl-dev libboost-serialization-dev libboost-filesystem-dev libboost-system-dev
  libboost-program-options-dev ompl-demos
  libeigen3-dev libfcl-dev libccd-dev libceres-dev
  libbenchmark-dev libgtest-dev libgmock-dev googletest
  nlohmann-json3-dev zlib1g-dev
  python3 python3-numpy python3-scipy python3-matplotlib
  sqlite3 parallel
  clang-format
  # scripts/slurm-local.sh and the Slurm test (tests/slurm/): a single-node cluster
  slurm-wlm munge
  # the browser test of btit view (CTest label browser): headless Chromium through Selenium
  chromium chromium-driver python3-selenium
  # scripts/fuzz.sh: clang++-14, libFuzzer and the sanitizer runtimes, llvm-symbolizer
  clang-14 libclang-rt-14-dev llvm-14
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-deps: done"
