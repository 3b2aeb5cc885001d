#!/usr/bin/env -S /usr/bin/python3
"""A screenshot of a page of `btit view` in headless Chromium, once the page is ready.

Usage:
    /usr/bin/python3 tests/view/screenshot.py PAGE.html OUT.png [--at HASH] [--size W,H]
        [--colors N]

--at opens the page at a place (docs/RECORDING.md "The page": e.g. incumbent=3, first-meeting,
step=1200); --colors N reduces the PNG to an N-colour palette (Pillow), which keeps a committed
picture small. The README's picture was made this way.
"""

import argparse
import os
import shutil
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from test_view_browser import start_browser  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("page")
    ap.add_argument("out")
    ap.add_argument("--at", default="")
    ap.add_argument("--size", default="1400,1000")
    ap.add_argument("--colors", type=int, default=0)
    args = ap.parse_args()
    width, height = (int(v) for v in args.size.split(","))
    profile = tempfile.mkdtemp(prefix="btit-chromium-")
    driver = start_browser(profile)
    try:
        driver.set_window_size(width, height)
        driver.get("file://" + os.path.abspath(args.page) + ("#" + args.at if args.at else ""))
        deadline = time.monotonic() + 120
        while not driver.execute_script("return window.btitView && window.btitView.ready"):
            if time.monotonic() > deadline:
                print("screenshot.py: error: the page was not ready in 120 s", file=sys.stderr)
                return 1
            time.sleep(0.05)
        driver.execute_async_script(
            "const done = arguments[0]; requestAnimationFrame(() => requestAnimationFrame(done));")
        driver.save_screenshot(args.out)
    finally:
        driver.quit()
        shutil.rmtree(profile, ignore_errors=True)
    if args.colors:
        from PIL import Image
        Image.open(args.out).convert("RGB").quantize(args.colors).save(args.out, optimize=True)
    print(args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
