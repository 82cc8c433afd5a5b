"""Robot-steps per second of CController over the test core: batch path vs Open Interface stream path.

Run: ``.venv/bin/python benchmarks/c_controller_step.py`` (prints one line per configuration).
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

import numpy as np

from generator.build import build
from generator.c_layout import assemble
from generator.controller import CController
from sim.interface import empty_inputs

FIXTURE_CORE = Path(__file__).resolve().parent.parent / "tests" / "fixtures" / "c"


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        library = build(assemble(FIXTURE_CORE, Path(tmp) / "src"), cache_dir=Path(tmp) / "cache")
        rng = np.random.default_rng(0)
        for n in (1, 100, 1000):
            rec = empty_inputs(n)
            rec["play"] = rng.random(n) < 0.5
            active = np.ones(n, dtype=bool)
            for via_stream in (False, True):
                ctl = CController(n, library=library, via_stream=via_stream)
                ticks = max(200, 200_000 // n)
                start = time.perf_counter()
                for _ in range(ticks):
                    ctl.step(rec, active)
                elapsed = time.perf_counter() - start
                path = "stream" if via_stream else "batch "
                print(f"n={n:5d} {path}: {ticks * n / elapsed:12,.0f} robot-steps/s "
                      f"({elapsed / ticks * 1e6:8.1f} us per tick)")


if __name__ == "__main__":
    main()
