#!/usr/bin/env -S /usr/bin/python3
"""Measures a page of `btit view` in headless Chromium: how long it takes to be ready, and how
smoothly each recording plays (docs/RECORDING.md "Cost"). Not a test: timings depend on the
machine.

Usage:
    /usr/bin/python3 tests/view/measure_page.py PAGE.html [--play SECONDS] [--repetitions N]

Prints, per repetition, the seconds from navigation to window.btitView.ready (decoding and
preparing every recording) and, per pane, while it plays at its default speed for --play
seconds (3), the frames drawn per second and the median and 95th percentile drawing time.
"""

import argparse
import os
import shutil
import statistics
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from test_view_browser import start_browser  # noqa: E402

PLAY = """
const pane = window.btitView.panes[arguments[0]];
pane.drawTimes.length = 0;
pane.seek(0);
pane.toggle();
"""
STOP = """
const pane = window.btitView.panes[arguments[0]];
pane.stop();
return [pane.drawTimes.slice(), pane.position(), pane.r.n];
"""


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("page")
    ap.add_argument("--play", type=float, default=3.0)
    ap.add_argument("--repetitions", type=int, default=3)
    args = ap.parse_args()
    print("page %s: %.1f MB" % (args.page, os.path.getsize(args.page) / 1e6))
    for rep in range(args.repetitions):
        profile = tempfile.mkdtemp(prefix="btit-chromium-")
        driver = start_browser(profile)
        try:
            started = time.monotonic()
            driver.get("file://" + os.path.abspath(args.page))
            while not driver.execute_script("return window.btitView && window.btitView.ready"):
                time.sleep(0.01)
            ready = time.monotonic() - started
            inside = driver.execute_script("return window.btitView.loadSeconds")
            script = driver.execute_script("return window.btitView.scriptStarted")
            print("repetition %d: ready %.2f s after navigation: the script ran %.2f s after "
                  "navigation began, decoding and preparing took %.2f s" % (rep + 1, ready, script,
                                                                            inside))
            print("  phases (s): %s" % driver.execute_script("return window.btitView.phases"))
            panes = driver.execute_script("return window.btitView.panes.length")
            for pane in range(panes):
                driver.execute_script(PLAY, pane)
                time.sleep(args.play)
                times, position, events = driver.execute_script(STOP, pane)
                times.sort()
                print("  pane %d: %.0f frames/s while playing, drawing median %.1f ms, 95%% %.1f "
                      "ms (reached step %d of %d)" % (
                          pane, len(times) / args.play, statistics.median(times),
                          times[int(0.95 * (len(times) - 1))], position, events))
        finally:
            driver.quit()
            shutil.rmtree(profile, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
