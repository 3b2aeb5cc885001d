#!/usr/bin/env -S /usr/bin/python3
"""The page of `btit view` in a real browser (CTest label `browser`; docs/RECORDING.md).

Records two batch-limited BTIT* runs with `btit plan --record` (the DI lab, plan view, and the
quadrotor lab, top and side views), writes both into one page with `btit view`, opens it from
file:// in headless Chromium (Debian's chromium and chromium-driver through python3-selenium),
moves the first pane's slider to the recorded first meeting and checks that the page shows that
step and the incumbent cost recorded there (both read from the file by analysis/recording.py,
independently of the page), that the "first meeting" button lands on the same step, that each
canvas holds both tree colours (pixels read back), that playing advances, and that the browser
logged no error. Screenshots go to BTIT_TEST_OUT.

Environment: BTIT_BINARY (the btit executable), BTIT_SOURCE_DIR (the repository),
BTIT_TEST_OUT (a folder for the recordings, the page and the screenshots).
"""

import os
import shutil
import subprocess
import sys
import tempfile
import time
import unittest

SOURCE = os.environ.get("BTIT_SOURCE_DIR",
                        os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
sys.path.insert(0, os.path.join(SOURCE, "analysis"))
import recording  # noqa: E402

BTIT = os.environ.get("BTIT_BINARY", os.path.join(SOURCE, "build", "bin", "btit"))
OUT = os.environ.get("BTIT_TEST_OUT", os.path.join(SOURCE, "build", "tests", "view"))
CHROMIUM = "/usr/bin/chromium"
CHROMEDRIVER = "/usr/bin/chromedriver"

RUNS = [
    ("lab_dir", ["environments/worlds/lab_dir.problem.json", "--planner", "btitstar", "--seed",
                 "7", "--time", "60", "--set", "max_batches=3", "--set", "samples_per_batch=200"]),
    ("lab_lq", ["environments/worlds/lab_lq.problem.json", "--planner", "btitstar", "--seed", "3",
                "--time", "60", "--set", "max_batches=2", "--set", "samples_per_batch=300"]),
]

# The tree colours of page.js (forward #1f5fd6, backward #e8590c), recognised with some slack
# for antialiased lines; obstacles (#7f8c99), invalid edges (#d62728), start, goal and
# incumbent (greens and reds) fall outside both.
COUNT_COLOURS = """
const counts = [];
for (const canvas of document.querySelectorAll(arguments[0] + ' canvas')) {
  const ctx = canvas.getContext('2d');
  const d = ctx.getImageData(0, 0, canvas.width, canvas.height).data;
  let forward = 0, backward = 0;
  for (let k = 0; k < d.length; k += 4) {
    const r = d[k], g = d[k + 1], b = d[k + 2];
    if (b > 150 && b - r > 70 && b - g > 40) ++forward;
    if (r > 180 && r - b > 120 && g - b > 30 && r - g > 80) ++backward;
  }
  counts.push([forward, backward, canvas.width, canvas.height]);
}
return counts;
"""

NEXT_FRAMES = """
const done = arguments[arguments.length - 1];
requestAnimationFrame(() => requestAnimationFrame(() => done(true)));
"""


def start_browser(profile):
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service
    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    # As root in a closed network: no sandbox, and no background connections (which the
    # network refuses, and which would otherwise log errors).
    for flag in ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                 "--no-first-run", "--disable-background-networking",
                 "--disable-component-update", "--disable-sync", "--disable-dev-shm-usage",
                 "--window-size=1400,1000", "--user-data-dir=" + profile]:
        options.add_argument(flag)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    return webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)


class ViewInTheBrowser(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        os.makedirs(OUT, exist_ok=True)
        cls.files = []
        for name, args in RUNS:
            path = os.path.join(OUT, name + ".btitrec")
            subprocess.run([BTIT, "plan"] + args + ["--record", path], cwd=SOURCE, check=True,
                           stdout=subprocess.DEVNULL)
            cls.files.append(path)
        cls.page = os.path.join(OUT, "view.html")
        subprocess.run([BTIT, "view"] + cls.files + ["-o", cls.page], check=True,
                       stdout=subprocess.DEVNULL)
        cls.profile = tempfile.mkdtemp(prefix="btit-chromium-")
        cls.driver = start_browser(cls.profile)
        started = time.monotonic()
        cls.driver.get("file://" + os.path.abspath(cls.page))
        cls.wait_ready(cls.driver)
        cls.load_seconds = time.monotonic() - started

    @classmethod
    def tearDownClass(cls):
        cls.driver.quit()
        shutil.rmtree(cls.profile, ignore_errors=True)

    @staticmethod
    def wait_ready(driver, timeout=120):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            state = driver.execute_script(
                "return window.btitView ? [window.btitView.ready, window.btitView.error] : null")
            if state and state[0]:
                return
            if state and state[1]:
                raise AssertionError("the page failed: " + state[1])
            time.sleep(0.05)
        raise AssertionError("the page did not get ready in %d s" % timeout)

    def text(self, element_id):
        return self.driver.find_element("id", element_id).text

    def frames(self):
        self.driver.execute_async_script(NEXT_FRAMES)

    def test_first_meeting_shows_the_recorded_step_and_incumbent_cost(self):
        for pane, path in enumerate(self.files):
            s = recording.summary(recording.read(path))
            meeting = s["first_meeting"]
            self.assertIsNotNone(meeting, path)
            # The incumbent in force at the meeting's step: the last one at or before it.
            cost = [i for i in s["incumbents"] if i["step"] <= meeting["step"]][-1]["cost"]
            self.assertEqual(cost, meeting["cost"], path)  # eager: the meeting made it
            self.driver.execute_script(
                "const s = document.getElementById(arguments[0]);"
                "s.value = arguments[1]; s.dispatchEvent(new Event('input'));",
                "p%d-slider" % pane, meeting["step"])
            self.frames()
            self.assertEqual(self.text("p%d-step" % pane),
                             "%d of %d" % (meeting["step"], s["events"]))
            self.assertEqual(self.text("p%d-cost" % pane), "%g" % cost)
            self.assertEqual(self.text("p%d-cost-full" % pane), repr(cost))
            self.assertIn("meets the other tree", self.text("p%d-event" % pane))
            counts = self.driver.execute_script(COUNT_COLOURS, "#pane%d" % pane)
            self.assertEqual(len(counts), 1 if s["system"] == "double_integrator_2d" else 2)
            for forward, backward, width, height in counts:
                self.assertGreater(forward, 50, (path, counts))
                self.assertGreater(backward, 50, (path, counts))
            self.driver.save_screenshot(os.path.join(OUT, "view_first_meeting_%d.png" % pane))
            # The button goes to the same step.
            self.driver.find_element("id", "p%d-start" % pane).click()
            self.frames()
            self.assertEqual(self.text("p%d-cost" % pane), "none")
            self.driver.find_element("id", "p%d-first-meeting" % pane).click()
            self.frames()
            self.assertTrue(self.text("p%d-step" % pane).startswith("%d of" % meeting["step"]))
            self.assertEqual(self.text("p%d-cost" % pane), "%g" % cost)

    def test_steps_and_playing_move_the_replay(self):
        get = "return window.btitView.panes[0].position()"
        self.driver.find_element("id", "p0-start").click()
        self.driver.find_element("id", "p0-batch-next").click()
        after_batch = self.driver.execute_script(get)
        self.driver.find_element("id", "p0-exp-next").click()
        after_expansion = self.driver.execute_script(get)
        self.assertGreater(after_expansion, after_batch)
        self.frames()
        self.assertIn("expands", self.text("p0-event"))
        self.driver.find_element("id", "p0-play").click()
        time.sleep(0.5)
        self.driver.find_element("id", "p0-play").click()
        self.assertGreater(self.driver.execute_script(get), after_expansion)
        self.driver.find_element("id", "p0-end").click()
        self.frames()
        self.driver.save_screenshot(os.path.join(OUT, "view_end.png"))

    def test_zz_no_console_errors(self):
        errors = [entry for entry in self.driver.get_log("browser")
                  if entry.get("level") == "SEVERE"]
        self.assertEqual(errors, [])
        print("page %s: %d bytes, ready in %.2f s after navigation" % (
            self.page, os.path.getsize(self.page), self.load_seconds))


if __name__ == "__main__":
    unittest.main(verbosity=2)
