"""Screenshot of a replay page at a given tick with headless chromium (the README's picture).

Run: ``python scripts/replay_screenshot.py PAGE.html OUT.png [--tick K] [--size 1500x1250] [--zoom]``.
"""

from __future__ import annotations

import argparse
import shutil
import tempfile
import time
from pathlib import Path

from selenium import webdriver
from selenium.webdriver.chrome.options import Options
from selenium.webdriver.chrome.service import Service

FLAGS = ("--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--hide-scrollbars")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("page", type=Path)
    parser.add_argument("output", type=Path)
    parser.add_argument("--tick", type=int, default=0)
    parser.add_argument("--size", default="1500x1250")
    parser.add_argument("--zoom", action="store_true", help="tick 'zoom to the active machine'")
    args = parser.parse_args()
    options = Options()
    options.binary_location = shutil.which("chromium") or "chromium"
    for flag in FLAGS:
        options.add_argument(flag)
    options.add_argument("--window-size=" + args.size.replace("x", ","))
    with tempfile.TemporaryDirectory() as profile:
        options.add_argument("--user-data-dir=" + profile)
        service = Service(shutil.which("chromedriver") or "chromedriver")
        driver = webdriver.Chrome(options=options, service=service)
        try:
            driver.get(args.page.resolve().as_uri())
            end = time.monotonic() + 30
            while driver.execute_script("return document.body.dataset.ready") != "1":
                if time.monotonic() > end:
                    raise SystemExit("the page did not finish loading")
                time.sleep(0.1)
            if args.zoom:
                driver.execute_script("document.getElementById('hc-zoom').click()")
            driver.execute_script("window.hcReplay.seek(arguments[0])", args.tick)
            time.sleep(0.3)
            driver.save_screenshot(str(args.output))
        finally:
            driver.quit()
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
