"""Replay page of a long mission: page size and build time.

A 7 200 s mission (480 000 ticks) of the generated C controller in ``nhc1`` that never finds the hill
(``HILL_THRESHOLD=0.9``; the stuck rule is switched off, and play is pressed again at 1 000 s and
1 060 s so the trace has a pause), recorded, then turned into a replay page. The page keeps every
tick (decimate drawing, not data), so its size is the figure to watch.

Run: ``.venv/bin/python benchmarks/replay_size.py [--max-time S] [--controller c|sismic]
[--faults clean|thesis] [--keep DIR]``. Figures are printed, never asserted.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from hillclimb.replay import chart_for_trace, replay_html
from sim.config import SimConfig
from sim.controllers import create_controller
from sim.mission import run_missions
from sim.world.builtin import load_world


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--max-time", type=float, default=7200.0)
    parser.add_argument("--controller", choices=("c", "sismic"), default="c")
    parser.add_argument("--faults", choices=("clean", "thesis"), default="clean",
                        help="thesis: noisy accelerometer and wall sensor (the least compressible trace)")
    parser.add_argument("--keep", type=Path, help="write the trace and the page into this folder")
    args = parser.parse_args()
    world = load_world("nhc1")
    params = {"HILL_THRESHOLD": "0.9"}
    ctl = create_controller(args.controller, n=1, params=params, seed=1)
    config = SimConfig(stuck_time=1e9, play_presses=(0.0, 1000.0, 1060.0))
    t0 = time.perf_counter()
    result = run_missions(world, ctl, seeds=[1], config=config, faults=args.faults, max_time=args.max_time,
                          record=True)[0]
    t_run = time.perf_counter() - t0
    trace = result.trace
    assert trace is not None
    t0 = time.perf_counter()
    page = replay_html(trace, world=world, model=chart_for_trace(trace, params=params))
    t_page = time.perf_counter() - t0
    size = len(page.encode("utf-8"))
    print(f"mission: {result.outcome} after {result.mission_time:.0f} s, {len(trace)} ticks "
          f"({t_run:.1f} s to simulate and record)")
    print(f"state changes: {int((trace.state[1:] != trace.state[:-1]).sum())}, "
          f"fired transitions: {int((trace.fired != trace.fired_labels.index('')).sum())}")
    print(f"replay page: {size / 1e6:.2f} MB ({size / len(trace):.2f} bytes per tick), "
          f"built in {t_page:.1f} s")
    if args.keep is not None:
        args.keep.mkdir(parents=True, exist_ok=True)
        trace.save(args.keep / "long.npz")
        (args.keep / "long.html").write_text(page, encoding="utf-8")
        print(f"wrote {args.keep / 'long.npz'} and {args.keep / 'long.html'}")


if __name__ == "__main__":
    main()
