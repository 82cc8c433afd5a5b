"""Closed-loop speed of the sismic controller in NHC1: simulated seconds per wall second.

Run: ``.venv/bin/python benchmarks/sismic_speed.py [--seconds 300] [--robots 1]``. Goal (issue):
≥ 100× real time with contracts off (15 ms ticks → ≤ ~150 µs per tick, simulator included).
"""

from __future__ import annotations

import argparse
import time

from runtime.sismic_controller import SismicController
from sim.mission import run_missions
from sim.world.builtin import load_world


def measure(*, seconds: float, robots: int, contracts: bool) -> tuple[float, float]:
    """(simulated s per wall s per robot, µs per robot tick) for one batch."""
    world = load_world("nhc1")
    ctl = SismicController(robots, contracts=contracts)
    start = time.perf_counter()
    results = run_missions(world, ctl, seeds=list(range(robots)), max_time=seconds)
    wall = time.perf_counter() - start
    simulated = sum(r.mission_time for r in results)
    ticks = sum(r.ticks for r in results)
    return simulated / wall, wall / max(ticks, 1) * 1e6


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=300.0, help="simulated time per robot")
    parser.add_argument("--robots", type=int, default=1)
    args = parser.parse_args()
    measure(seconds=5.0, robots=1, contracts=False)  # warm-up: the simulator's JIT compilation
    for contracts in (False, True):
        speed, per_tick = measure(seconds=args.seconds, robots=args.robots, contracts=contracts)
        print(f"contracts {'on ' if contracts else 'off'}: {speed:7.1f} x real time "
              f"({per_tick:6.1f} us per robot tick, {args.robots} robot(s), {args.seconds:g} s in nhc1)")


if __name__ == "__main__":
    main()
