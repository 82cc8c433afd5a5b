"""The replay page in a real headless browser (Debian's chromium + chromedriver, through selenium):
it loads from file:// without console errors, play advances time, and moving the slider moves the
robot and changes the highlighted state to the trace's state at that time (issue 13)."""

from __future__ import annotations

import shutil
import tempfile
import time
from collections.abc import Iterator
from pathlib import Path

import pytest
from selenium import webdriver
from selenium.webdriver.chrome.options import Options
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.by import By
from selenium.webdriver.common.keys import Keys

from hillclimb.replay import chart_for_trace, write_replay
from runtime.sismic_controller import SismicController
from sim.config import SimConfig
from sim.mission import run_missions
from sim.trace import Trace
from sim.world.builtin import load_world

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
DRIVER = shutil.which("chromedriver")
pytestmark = pytest.mark.skipif(
    CHROMIUM is None or DRIVER is None,
    reason="chromium and chromium-driver are not installed (scripts/bootstrap.sh installs them)")
#: headless flags that work in a container without a display, GPU or network
FLAGS = ("--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--window-size=1400,1000")


@pytest.fixture(scope="module")
def page(tmp_path_factory: pytest.TempPathFactory) -> tuple[Trace, Path]:
    """60 s of the thesis controller in NHC1 (bumps, turns, tests for hill) with a pause at 30 s."""
    result = run_missions(load_world("nhc1"), SismicController(1), seeds=[1], max_time=60.0,
                          config=SimConfig(play_presses=(0.0, 30.0, 34.0)), record=True)[0]
    assert result.trace is not None
    out = tmp_path_factory.mktemp("browser") / "replay.html"
    write_replay(result.trace, out, world=load_world("nhc1"), model=chart_for_trace(result.trace))
    return result.trace, out


@pytest.fixture(scope="module")
def browser(tmp_path_factory: pytest.TempPathFactory) -> Iterator[webdriver.Chrome]:
    options = Options()
    options.binary_location = str(CHROMIUM)
    for flag in FLAGS:
        options.add_argument(flag)
    options.add_argument("--user-data-dir=" + tempfile.mkdtemp(dir=tmp_path_factory.mktemp("chromium")))
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(options=options, service=Service(str(DRIVER)))
    try:
        yield driver
    finally:
        driver.quit()


def _wait(condition, timeout: float = 20.0) -> None:  # type: ignore[no-untyped-def]
    end = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > end:
            raise AssertionError("timed out waiting for the page")
        time.sleep(0.05)


def _active(driver: webdriver.Chrome) -> list[str]:
    highlighted = driver.find_elements(By.CSS_SELECTOR, ".hc-active")
    return [el.get_attribute("data-state") or "" for el in highlighted]


def _robot(driver: webdriver.Chrome) -> tuple[float, float]:
    robot = driver.find_element(By.ID, "hc-robot")
    return float(robot.get_attribute("data-x") or "nan"), float(robot.get_attribute("data-y") or "nan")


def test_page_plays_and_scrubs(browser: webdriver.Chrome, page: tuple[Trace, Path]) -> None:
    trace, path = page
    states = trace.states()
    browser.get(path.resolve().as_uri())
    _wait(lambda: browser.execute_script("return document.body.dataset.ready") == "1")
    severe = [e for e in browser.get_log("browser") if e["level"] == "SEVERE"]
    assert severe == []
    # the first tick: robot at the start, the trace's first state highlighted in the chart
    assert browser.execute_script("return window.hcReplay.tick()") == 0
    assert _active(browser) == states[0].split("+")
    assert _robot(browser) == pytest.approx(tuple(trace.pose[0, :2]), abs=1e-3)
    # play: time advances, pause: it stops
    browser.find_element(By.ID, "hc-play").click()
    _wait(lambda: browser.execute_script("return window.hcReplay.tick()") > 50)
    browser.find_element(By.ID, "hc-play").click()
    stopped = browser.execute_script("return window.hcReplay.tick()")
    time.sleep(0.3)
    assert browser.execute_script("return window.hcReplay.tick()") == stopped
    assert browser.find_element(By.ID, "hc-state").text == states[stopped]
    # the slider with the keyboard: End goes to the last tick
    slider = browser.find_element(By.ID, "hc-scrub")
    slider.send_keys(Keys.END)
    last = len(trace) - 1
    assert browser.execute_script("return window.hcReplay.tick()") == last
    assert _robot(browser) == pytest.approx(tuple(trace.pose[last, :2]), abs=1e-3)
    assert _active(browser) == states[last].split("+")
    # the slider dragged to a tick in another state: the robot moves there, the highlight follows
    before = _robot(browser)
    target = next(k for k in range(len(trace)) if states[k] not in (states[last], states[0]))
    target += 7  # inside that state, not on its first tick
    assert states[target] not in (states[last], states[0])
    browser.execute_script("arguments[0].value = arguments[1];"
                           "arguments[0].dispatchEvent(new Event('input', {bubbles: true}))", slider, target)
    assert browser.execute_script("return window.hcReplay.tick()") == target
    assert _active(browser) == states[target].split("+")
    after = _robot(browser)
    assert after == pytest.approx(tuple(trace.pose[target, :2]), abs=1e-3)
    assert _distance(before, after) > 0.05
    # the last fired transition at that time is the one the chart marks
    fired = [k for k in range(target + 1) if trace.transitions()[k]][-1]
    assert browser.find_element(By.ID, "hc-fired").text.startswith(trace.transitions()[fired] + " at ")
    assert browser.find_elements(By.CSS_SELECTOR, ".hc-fired")
    # a click on the time plots seeks too
    plots = browser.find_element(By.ID, "hc-plots")
    webdriver.ActionChains(browser).move_to_element_with_offset(plots, -plots.size["width"] // 2 + 2, 0) \
        .click().perform()
    assert browser.execute_script("return window.hcReplay.tick()") < len(trace) * 0.02
    assert [e for e in browser.get_log("browser") if e["level"] == "SEVERE"] == []


def _distance(a: tuple[float, float], b: tuple[float, float]) -> float:
    return float(((a[0] - b[0]) ** 2 + (a[1] - b[1]) ** 2) ** 0.5)
