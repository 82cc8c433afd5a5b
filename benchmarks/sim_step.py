"""Simulator speed: single-robot µs per tick (and real-time factor) and batch robot-ticks/s, both
with the built-in bounce controller, in the thesis world ``nhc1`` (or a stand-in world if the
built-in worlds are missing).

Run: ``.venv/bin/python benchmarks/sim_step.py [--ticks N] [--batch N]``. Compilation is excluded
(a warm-up run comes first); figures are printed, never asserted.
"""

from __future__ import annotations

import argparse
import math
import time

from sim.bounce import BounceController
from sim.config import SimConfig
from sim.mission import run_missions
from sim.world.model import Box, Solid, StartPose, World


def bench_world() -> World:
    try:
        from sim.world.builtin import load_world

        return load_world("nhc1")
    except Exception:  # the built-in worlds are another module's; fall back to a comparable world
        walls = tuple(Solid(f"b{i}", ((x, y), (x + 0.4, y), (x + 0.4, y + 0.4), (x, y + 0.4)), 0.3)
                      for i, (x, y) in enumerate([(1, 1), (4, 2), (2, 5), (5, 5)]))
        ramp = Box("ramp", (3.2, 3.2, 0.1), (1, 0, 0), -math.radians(11.17), (1.5, 4.0, 0.01), role="ramp")
        return World("bench", (0.0, 0.0, 6.4, 6.4), StartPose(0.8, 0.5, 1.2), solids=walls, boxes=(ramp,))


def measure(world: World, n: int, ticks: int) -> float:
    """Seconds of wall time for ``ticks`` control periods of ``n`` bounce robots."""
    config = SimConfig(stuck_time=1e9)
    t0 = time.perf_counter()
    res = run_missions(world, BounceController(n), seeds=list(range(n)), config=config,
                       max_time=ticks * config.dt)
    elapsed = time.perf_counter() - t0
    ended_early = sum(r.ticks < ticks for r in res)
    if ended_early:
        outcomes = sorted({r.outcome for r in res})
        print(f"  ({ended_early} of {n} robots ended before the time cap: {outcomes})")
    return elapsed


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ticks", type=int, default=40_000, help="single-robot ticks (default 600 s)")
    parser.add_argument("--batch", type=int, default=1024)
    parser.add_argument("--batch-ticks", type=int, default=2_000)
    args = parser.parse_args()
    world = bench_world()
    dt = SimConfig().dt
    measure(world, 2, 100)  # warm-up: load / compile the kernels
    elapsed = measure(world, 1, args.ticks)
    us = elapsed / args.ticks * 1e6
    print(f"world {world.name}: single robot, bounce controller, {args.ticks} ticks")
    print(f"  {us:.2f} µs per tick  ->  {dt / (us * 1e-6):.0f}x real time at {dt * 1000:.0f} ms")
    elapsed = measure(world, args.batch, args.batch_ticks)
    rate = args.batch * args.batch_ticks / elapsed
    print(f"batch N = {args.batch}, {args.batch_ticks} ticks")
    print(f"  {rate:,.0f} robot-ticks/s  ({elapsed / args.batch_ticks * 1e3:.2f} ms per batch tick)")


if __name__ == "__main__":
    main()
