"""Where a search's time goes (issue 11, the median bar): a spec's generated worlds re-run as its sweep
runs them, with a trace, up to the moment the climb begins.

Prints, over the successful missions of one setting:

* the time share of each chart state up to Climb Hill, and the robot's mean speed there (path length
  over time: what the state's wheel speeds deliver after accelerations, veers and bumps); the same for
  the climb and descent (from Climb Hill to the mission's end);
* when the robot first *faced the hill's foot* — its centre within ``--foot`` m in front of the middle
  70 % of the hill's low edge, on the floor, heading within 45° of up the ramp — against when the climb
  began (a robot that faces the foot and does not climb would be a detection fault; one that never
  faced it began its climb from the side, e.g. veering onto the board's low corner in a wall follow);
* when its centre first came within ``--near`` m of the low edge (any heading) against the climb: the
  search time spent after that first pass;
* when its centre first came within ``--touch`` m of the hill board's outline (its body at or on the
  board: touching its side, corner or foot) against the climb.

The same rows the sweep stores (``MissionTask.find``), so the figures are deterministic. Run::

    python benchmarks/search_anatomy.py improved-ablation-round8 --from 2000 --to 2100
    python benchmarks/search_anatomy.py SPEC --setting "FOLLOW_SPEED=325" --from 2000 --to 2040

Figures are printed, never asserted.
"""

from __future__ import annotations

import argparse
import math
import statistics
import sys
from collections import defaultdict
from pathlib import Path

import numpy as np
import shapely

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from hillclimb.errors import HillclimbError  # noqa: E402
from hillclimb.experiments.spec import load_spec  # noqa: E402
from hillclimb.experiments.tasks import MissionTask, load_task_world, run_batch_of  # noqa: E402
from sim.trace import Trace  # noqa: E402
from sim.world.model import World  # noqa: E402


def foot_distances(world: World, pose: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per trace row: distance of the centre to the hill's low edge, distance in front of it (downhill,
    ``nan`` beside or behind it), and the heading's angle off up the ramp (rad)."""
    hill = world.hill()
    assert hill is not None
    p0 = hill.point(hill.floor_u(0.0), 0.0)[:2]
    p1 = hill.point(hill.floor_u(hill.width), hill.width)[:2]
    edge = p1 - p0
    u = ((pose[:, :2] - p0) @ edge) / float(edge @ edge)
    offset = pose[:, :2] - (p0 + np.clip(u, 0.0, 1.0)[:, None] * edge)
    up = math.atan2(hill.e_u[1], hill.e_u[0])
    front = -(offset @ np.array([math.cos(up), math.sin(up)]))
    front = np.where((u > 0.15) & (u < 0.85) & (front > 0.0), front, np.nan)
    off_up = np.abs((pose[:, 3] - up + math.pi) % (2.0 * math.pi) - math.pi)
    return np.hypot(offset[:, 0], offset[:, 1]), front, off_up


def add_shares(share: defaultdict[str, float], path: defaultdict[str, float], trace: Trace,
               rows: slice) -> None:
    """Add the time (s) and path length (m) of each chart state over the trace rows ``rows``."""
    state = trace.state[rows]
    steps = np.r_[0.0, np.hypot(*np.diff(trace.pose[rows, :2], axis=0).T)]
    labels = list(trace.state_labels)
    dt = float(trace.time[1] - trace.time[0])
    for k in np.unique(state):
        mine = state == k
        share[labels[k]] += float(mine.sum()) * dt
        path[labels[k]] += float(steps[mine].sum())


def print_shares(title: str, share: dict[str, float], path: dict[str, float]) -> None:
    total = sum(share.values())
    print(title)
    for name, seconds in sorted(share.items(), key=lambda item: -item[1]):
        if seconds / total >= 0.005:
            print(f"  {name:24s} {100 * seconds / total:5.1f} %   {1000 * path[name] / seconds:4.0f} mm/s")


def board_distance(world: World, pose: np.ndarray) -> np.ndarray:
    """Per trace row: distance of the centre to the hill board's outline seen from above (0 on it)."""
    hill = world.hill()
    assert hill is not None
    board = shapely.Polygon(hill.corners()[:, :2])
    return np.asarray(shapely.distance(board, shapely.points(pose[:, 0], pose[:, 1])))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("spec", help="a built-in spec name or spec file with generated worlds")
    ap.add_argument("--setting", default="", help="a setting key of the spec ('': the chart's defaults)")
    ap.add_argument("--from", dest="lo", type=int, default=2000, help="first world seed")
    ap.add_argument("--to", dest="hi", type=int, default=2100, help="end world seed (half-open)")
    ap.add_argument("--foot", type=float, default=0.35,
                    help="m in front of the low edge that count as facing it")
    ap.add_argument("--near", type=float, default=0.5, help="m from the low edge that count as a pass")
    ap.add_argument("--touch", type=float, default=0.2,
                    help="m from the board's outline that count as touching it (body radius 0.165)")
    args = ap.parse_args()
    try:
        return anatomy(args)
    except HillclimbError as exc:  # an unknown spec or setting: one line, no traceback
        raise SystemExit(f"error: {exc}") from None


def anatomy(args: argparse.Namespace) -> int:
    """Re-run the worlds, print the figures."""
    spec = load_spec(args.spec)
    seeds = [w.seed for w in spec.worlds if w.seed is not None and args.lo <= w.seed < args.hi]
    if not seeds:
        raise SystemExit(f"{args.spec}: no generated world with a seed in [{args.lo}, {args.hi})")
    share: defaultdict[str, float] = defaultdict(float)
    path: defaultdict[str, float] = defaultdict(float)
    climb_share: defaultdict[str, float] = defaultdict(float)
    climb_path: defaultdict[str, float] = defaultdict(float)
    searches: list[float] = []
    climbs: list[float] = []
    faced_gap: list[float] = []
    near_after = 0.0
    touched_gap: list[float] = []
    failed = 0
    for lo in range(0, len(seeds), spec.batch):
        tasks = tuple(MissionTask.find(spec, s, args.setting) for s in seeds[lo:lo + spec.batch])
        for task, result in zip(tasks, run_batch_of(tasks, record=True), strict=True):
            if result.outcome != "success" or result.search_time is None or result.trace is None:
                failed += 1
                continue
            tr = result.trace
            end = int(np.searchsorted(tr.time, result.search_time))
            add_shares(share, path, tr, slice(0, end))
            add_shares(climb_share, climb_path, tr, slice(end, len(tr.time)))
            climbs.append(float(result.mission_time) - result.search_time)
            world = load_task_world(task.world)
            dist, front, off_up = foot_distances(world, tr.pose[:end + 1])
            facing = np.nonzero((front < args.foot) & (off_up < math.radians(45.0))
                                & (tr.pose[:end + 1, 2] < 0.005))[0]
            if len(facing):
                faced_gap.append(result.search_time - float(tr.time[facing[0]]))
            near = np.nonzero(dist < args.near)[0]
            if len(near):
                near_after += result.search_time - float(tr.time[near[0]])
            touch = np.nonzero(board_distance(world, tr.pose[:end + 1]) < args.touch)[0]
            touched_gap.append(result.search_time - float(tr.time[touch[0]]) if len(touch) else 0.0)
            searches.append(result.search_time)
    print(f"{spec.name} [{args.setting or 'defaults'}], worlds {args.lo}-{args.hi - 1}: {len(searches)} "
          f"successes, {failed} other outcomes; median search {statistics.median(searches):.0f} s")
    print_shares("time share of each state up to Climb Hill, and the robot's mean speed there:", share, path)
    gaps = np.array(faced_gap)
    print(f"faced the foot before the climb in {len(gaps)} of {len(searches)} (the others began it from the "
          f"side); climb began within 3 s of the first facing in {int(np.sum(gaps <= 3.0))}, "
          f"median {np.median(gaps) if len(gaps) else math.nan:.1f} s after it")
    print(f"search time after the first pass within {args.near:g} m of the low edge: "
          f"{100 * near_after / sum(searches):.0f} % of all search time")
    touched = np.array(touched_gap)
    print(f"search time after the body first touched the hill's board (within {args.touch:g} m of its "
          f"outline): {100 * touched.sum() / sum(searches):.0f} % of all search time; median "
          f"{np.median(touched):.0f} s, over 2 min in {int(np.sum(touched > 120.0))} of {len(touched)}")
    print_shares(f"from Climb Hill to the end (median {statistics.median(climbs):.0f} s; a dead end given up "
                 "searches again): time share of each state, and the robot's mean speed there:",
                 climb_share, climb_path)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
