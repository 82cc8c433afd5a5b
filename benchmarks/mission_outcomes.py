"""Mission outcomes of the thesis controller in the thesis's worlds with small start jitter.

Runs ``--seeds`` jittered starts (``sim.mission.start_jitter``, 2 cm / 2°) per world as one batch of
the sismic controller (clean sensors unless ``--faults``) and prints the outcome counts, the median
search time (hill found) and the wall-clock time.

    .venv/bin/python benchmarks/mission_outcomes.py --seeds 10 --max-time 3600 --worlds nhc1 nhc3
    .venv/bin/python benchmarks/mission_outcomes.py --param DRIVE_SPEED=100
"""

from __future__ import annotations

import argparse
import math
import statistics
import time
from collections import Counter

from sim.controllers import create_controller
from sim.mission import run_missions, start_jitter
from sim.world.builtin import load_world


def run_world(name: str, *, seeds: list[int], max_time: float, controller: str, faults: str,
              params: dict[str, str]) -> None:
    """Run one batch in world ``name`` and print its figures."""
    world = load_world(name)
    poses = [start_jitter(world, seed=s, position_sd=0.02, heading_sd=math.radians(2.0)) for s in seeds]
    ctl = create_controller(controller, n=len(seeds), params=params or None)
    t0 = time.perf_counter()
    results = run_missions(world, ctl, seeds=seeds, max_time=max_time, start_poses=poses, faults=faults)
    wall = time.perf_counter() - t0
    counts = Counter(r.outcome for r in results)
    # a false hill (tilt read off the ramp, thesis 4.3) has a search time but found nothing
    found = [r.search_time for r in results if r.search_time is not None and r.outcome != "false_hill"]
    median = f"{statistics.median(found):.1f} s" if found else "-"
    print(f"{name}: {len(seeds)} runs, hill found {len(found)}/{len(seeds)}, median search {median}, "
          f"outcomes {dict(sorted(counts.items()))}  [{wall:.0f} s wall]")
    for r in results:
        st = f"{r.search_time:.1f}" if r.search_time is not None else "-"
        print(f"  seed {r.seed:3d}: {r.outcome:8s} search {st:>7s} s  end {r.mission_time:7.1f} s")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=10, help="jittered starts per world (seeds 0..N-1)")
    ap.add_argument("--first-seed", type=int, default=0)
    ap.add_argument("--max-time", type=float, default=3600.0, help="simulated seconds per mission")
    ap.add_argument("--worlds", nargs="+", default=["nhc1", "nhc3"])
    ap.add_argument("--controller", default="sismic", choices=["sismic", "c"])
    ap.add_argument("--faults", default="clean")
    ap.add_argument("--param", action="append", default=[], metavar="NAME=VALUE")
    args = ap.parse_args()
    params = dict(p.split("=", 1) for p in args.param)
    seeds = list(range(args.first_seed, args.first_seed + args.seeds))
    for name in args.worlds:
        run_world(name, seeds=seeds, max_time=args.max_time, controller=args.controller,
                  faults=args.faults, params=params)


if __name__ == "__main__":
    main()
