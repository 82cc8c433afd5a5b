"""Simulator speed on mesh terrain: batch robot-ticks/s of the built-in bounce controller in a world
with terrain (e.g. the imported CyberSim "Ramps and hills") beside the same figure in ``nhc1``.

Run: ``.venv/bin/python benchmarks/terrain_step.py rh.yaml [--ticks N] [--batch N] [--no-skip]`` after
``hillclimb import-cybersim "../shared/cybersim/Environment - Ramps and hills.xml" -o rh.yaml``.
``--no-skip`` turns off the block skipping of :mod:`sim.terrain` (``BLOCK_SKIP``: same results,
slower) to show what it gains. Compilation is excluded (a warm-up run comes first); figures are
printed, never asserted.
"""

from __future__ import annotations

import argparse
import time

from sim.bounce import BounceController
from sim.config import SimConfig
from sim.mission import run_missions
from sim.world.builtin import load_world
from sim.world.model import World


def rate(world: World, n: int, ticks: int) -> tuple[float, int]:
    """Robot-ticks per second of wall time for ``n`` bounce robots, and how many ended early."""
    config = SimConfig(stuck_time=1e9)
    t0 = time.perf_counter()
    res = run_missions(world, BounceController(n), seeds=list(range(n)), config=config,
                       max_time=ticks * config.dt)
    elapsed = time.perf_counter() - t0
    return sum(r.ticks for r in res) / elapsed, sum(r.ticks < ticks for r in res)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("world", help="world YAML file with terrain")
    parser.add_argument("--ticks", type=int, default=4000)
    parser.add_argument("--batch", type=int, default=64)
    parser.add_argument("--no-skip", action="store_true", help="terrain kernels skip no blocks")
    args = parser.parse_args()
    if args.no_skip:
        import sim.terrain

        sim.terrain.BLOCK_SKIP = False
    for name in (args.world, "nhc1"):
        world = load_world(name)
        rate(world, 2, 50)  # compile
        per_s, early = rate(world, args.batch, args.ticks)
        kind = "terrain" if world.terrain is not None else "no terrain"
        if world.terrain is not None and args.no_skip:
            kind += ", no block skipping"
        print(f"{world.name} ({kind}): {per_s / 1e6:.2f} M robot-ticks/s ({args.batch} bounce robots, "
              f"{args.ticks} ticks, {early} ended early)")


if __name__ == "__main__":
    main()
