"""The wall IR ray with a solid's edges one-sided (the scene as compiled) against the same scene with
every edge seen from both sides, on the poses of real robots (issue 9, "Speed of the step").

Records every 7th tick's floor poses of a 256-robot NHC1 batch (thesis controller in C, thesis faults,
300 s), then casts the wall sensor's ray from each pose through both scenes, interleaved ``--repeat``
times, and prints ns per ray (fastest of each) and whether every distance was the same.

Run: ``python benchmarks/ray_sides.py [--world nhc1] [--repeat 3]``. Figures are printed, never
asserted.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np
from numba import njit

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from sim.contacts import ray_cast  # noqa: E402
from sim.controllers import create_controller  # noqa: E402
from sim.engine import Simulator  # noqa: E402
from sim.kinematics import S_H, S_SURF, S_U, S_V  # noqa: E402
from sim.robot import WALL_SENSOR_RANGE  # noqa: E402
from sim.scene import COLLIDE, IR, ONE_SIDED  # noqa: E402
from sim.world.builtin import load_world  # noqa: E402


def recorded_poses(world_name: str, robots: int, seconds: float) -> tuple[Simulator, np.ndarray]:
    """(u, v, heading) of the floor robots every 7th tick of a closed-loop batch."""
    sim = Simulator(load_world(world_name), seeds=list(range(robots)), faults="thesis", max_time=seconds)
    controller = create_controller("c", n=robots)
    poses = []
    while sim.running:
        left, right = controller.step(sim.inputs, sim.active)
        sim.step(left, right, controller.phases())
        if sim.tick % 7 == 0:
            floor = sim.active & (sim.state[:, S_SURF] == 0)
            poses.append(sim.state[floor][:, [S_U, S_V, S_H]].copy())
    return sim, np.concatenate(poses)


@njit(cache=True)
def cast_all(poses: np.ndarray, segs: np.ndarray, bounds: np.ndarray, index: np.ndarray,
             out: np.ndarray) -> None:
    """The wall sensor's ray (as sim.sensors.sense casts it) from every pose, distances into ``out``."""
    for p in range(poses.shape[0]):
        c, s = math.cos(poses[p, 2]), math.sin(poses[p, 2])
        ox, oy = poses[p, 0] - s * 0.04, poses[p, 1] + c * 0.04
        dx, dy = (c + s) * 0.7071067811865476, (s - c) * 0.7071067811865476
        out[p] = ray_cast(ox, oy, dx, dy, segs, bounds[0, 1], bounds[0, 3], WALL_SENSOR_RANGE, index, 1)


@njit(cache=True)
def trig_only(poses: np.ndarray, out: np.ndarray) -> None:
    """The same loop without the ray: its cos/sin and the mount's arithmetic, subtracted below."""
    for p in range(poses.shape[0]):
        c, s = math.cos(poses[p, 2]), math.sin(poses[p, 2])
        out[p] = (poses[p, 0] - s * 0.04) + (poses[p, 1] + c * 0.04) + (c + s) * (s - c)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--world", default="nhc1")
    ap.add_argument("--robots", type=int, default=256)
    ap.add_argument("--time", type=float, default=300.0)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    sim, poses = recorded_poses(args.world, args.robots, args.time)
    segs, bounds, index = sim.segments, sim.seg_bounds, sim.index
    two_sided = segs.copy()
    solid = two_sided[:, 5].astype(int) == (COLLIDE | IR | ONE_SIDED)
    two_sided[solid, 5] = float(COLLIDE | IR)
    one, two, base = (np.empty(len(poses)) for _ in range(3))
    cast_all(poses[:10], segs, bounds, index, one[:10])  # compile
    trig_only(poses[:10], base[:10])
    best = {"one-sided": math.inf, "two-sided": math.inf, "trig": math.inf}
    for _ in range(args.repeat):
        for name, fn in (("one-sided", lambda: cast_all(poses, segs, bounds, index, one)),
                         ("two-sided", lambda: cast_all(poses, two_sided, bounds, index, two)),
                         ("trig", lambda: trig_only(poses, base))):
            t0 = time.perf_counter()
            fn()
            best[name] = min(best[name], time.perf_counter() - t0)
    per = {k: v / len(poses) * 1e9 for k, v in best.items()}
    same = bool(np.array_equal(one, two))
    print(f"{len(poses)} recorded floor poses in {args.world} ({int(solid.sum())} solid edges one-sided); "
          f"ns per ray, fastest of {args.repeat}, the loop's trig ({per['trig']:.1f} ns) subtracted: "
          f"one-sided {per['one-sided'] - per['trig']:.1f}, two-sided {per['two-sided'] - per['trig']:.1f}; "
          f"same distances: {same}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
