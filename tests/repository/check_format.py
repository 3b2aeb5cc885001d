#!/usr/bin/env python3
"""Fails when a C++ file of the repository deviates from .clang-format.

Runs `clang-format --dry-run -Werror` (Debian's clang-format, scripts/install-deps.sh) over
every C++ file git tracks or would track.

usage: check_format.py [ROOT]   (default: the repository containing this file)
"""
import os
import shutil
import subprocess
import sys

EXTENSIONS = (".cpp", ".h", ".hpp", ".cc")


def main():
    root = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else
                           os.path.join(os.path.dirname(__file__), "..", ".."))
    clang_format = shutil.which("clang-format")
    if clang_format is None:
        print("check_format: clang-format not found (scripts/install-deps.sh installs it)")
        return 1
    listing = subprocess.run(["git", "-C", root, "ls-files", "-z", "--cached", "--others",
                              "--exclude-standard"], check=True, capture_output=True).stdout
    files = [f for f in listing.decode().split("\0")
             if f.endswith(EXTENSIONS) and os.path.isfile(os.path.join(root, f))]
    checked = files
    if len(checked) < 50:  # a wrong root or an empty listing must not pass
        print(f"check_format: only {len(checked)} C++ files under {root}: wrong root?")
        return 1
    result = subprocess.run([clang_format, "--dry-run", "-Werror", *checked], cwd=root,
                            capture_output=True, text=True)
    if result.returncode != 0:
        deviating = sorted({line.split(":", 1)[0] for line in result.stderr.splitlines()
                            if "-Wclang-format-violations" in line})
        print("check_format: these files deviate from .clang-format "
              "(fix with: clang-format -i FILE):")
        print("\n".join(deviating) if deviating else result.stderr)
        return 1
    print(f"check_format: {len(checked)} C++ files conform")
    return 0


if __name__ == "__main__":
    sys.exit(main())
