"""The physical limit of a mission: how fast an ideal robot that knew the world could find, climb and
descend the hill (issue 11's yardstick for a controller's mission time).

The ideal robot drives the shortest collision-free floor path from the start to the foot of the ramp,
straight up the fall line until its front cliff sensors (0.15 m ahead of the centre, SPEC §3) cross the
top edge, turns on the spot and drives back down until its whole body is on the floor, all at the
Create's top wheel speed of 500 mm/s (a turn on the spot at ±500 mm/s: ω = 2·0.5/0.24 rad/s with CyberSim's
0.24 m track, SPEC §3). Acceleration is ignored (0.5 m/s² adds 1 s per start), so this is a
lower bound up to the grid's path error: the floor path is found on the solvability check's occupancy
grid (:func:`sim.world.generate.free_space`, 4 cm cells) with 8-connected moves, at most 8 % longer
than the true shortest path.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra
from shapely.geometry import Polygon

from hillclimb.errors import WorldError
from sim.world.generate import GRID_STEP, ROBOT_RADIUS, free_space, ramp_top_reachable
from sim.world.model import World

V_MAX = 0.5  # m/s, the Create's top wheel speed (SPEC §3)
TRACK = 0.24  # m, CyberSim's wheel track (SPEC §3)
CLIFF_AHEAD = 0.15  # m, the front cliff sensors' distance ahead of the centre (SPEC §3)
MAX_STEP = 0.015  # m, a board edge lower than this is driven over (sim.config.SimConfig.max_step)


@dataclass(frozen=True)
class PhysicalLimit:
    """The ideal mission of a world; distances in metres, time in seconds."""

    floor_path: float
    ramp_run: float
    turns: float
    seconds: float

    def to_dict(self) -> dict[str, float]:
        return {
            "floor_path_m": round(self.floor_path, 3),
            "ramp_run_m": round(self.ramp_run, 3),
            "turn_s": round(self.turns, 3),
            "seconds": round(self.seconds, 2),
        }


def physical_limit(world: World, *, step: float = GRID_STEP) -> PhysicalLimit:
    """The :class:`PhysicalLimit` of ``world``: the mission on its hill ramp (decoy ramps are obstacles
    on the floor, as every other box).

    :raises WorldError: the world has no ramp, or the start cannot reach the hill's foot on the floor.
    """
    ramps = world.ramps()
    if not ramps:
        if world.terrain is not None:
            raise WorldError("the world's hills are mesh terrain, not a ramp board: no limit is computed "
                             "for terrain (its hill has no single foot and top edge)", field="terrain")
        raise WorldError("the world has no ramp, so it has no mission", field="boxes")
    face = next(f for f in ramps if f.hill)
    boards = [b for b in world.boxes if b.role == "ramp"]
    hill = boards[ramps.index(face)]
    # The board is an obstacle on the floor only where it has risen more than a step above it (a
    # CyberSim board's low end sinks into the floor, so its footprint reaches beyond the foot).
    raised_u = face.floor_u() + MAX_STEP / math.sin(face.tilt)
    corners = ((raised_u, 0.0), (raised_u, face.width), (face.length, face.width), (face.length, 0.0))
    raised = Polygon([face.point(u, v)[:2] for u, v in corners])
    others = [b for b in world.boxes if b is not hill]
    floor_world = replace(world, boxes=tuple(others))
    free, origin = free_space(floor_world, step=step, extra=raised)
    goal_u = raised_u - (ROBOT_RADIUS + 2 * step)
    goal = face.point(goal_u, face.width / 2.0)[:2]
    path = _grid_path(free, origin, step, (world.start.x, world.start.y), (float(goal[0]), float(goal[1])))
    if path is None:
        raise WorldError("the start cannot reach the foot of the ramp on the floor", field="start")
    top_u = face.length - CLIFF_AHEAD  # the front cliff sensors cross the top edge here
    up = top_u - goal_u
    down = top_u - (face.floor_u() - ROBOT_RADIUS)  # back until the whole body is on the floor
    ramp_run = up + down
    omega = 2 * V_MAX / TRACK
    # at most a half turn to face the path at the start, and the half turn at the top
    turns = 2 * math.pi / omega
    return PhysicalLimit(path, ramp_run, turns, (path + ramp_run) / V_MAX + turns)


#: resolution and largest value of :func:`ramp_clearance` (m)
CLEARANCE_STEP = 0.01
CLEARANCE_MAX = 0.2


def ramp_clearance(world: World) -> float:
    """How much room the narrowest way up the hill between the boxes on it leaves: the largest margin
    (a multiple of 1 cm, at most 0.2 m) by which the robot disc's radius can grow and still drive from
    the ramp's foot to its top edge on the board (:func:`sim.world.generate.ramp_top_reachable`, on a
    2 cm grid). The solvability check asks for 0 (the bare disc, on a 4 cm grid); a controller that
    steers by bumpers and cliff sensors needs some, and how much is what this measures (issue 11:
    the `cluttered-ramp` failures are in the worlds with the least). 0.0 also when even the bare disc
    needs the 4 cm grid's luck; ``CLEARANCE_MAX`` when nothing narrows the board below that.

    :raises WorldError: the world has no hill ramp (mesh terrain has no board to measure).
    """
    if world.hill() is None:
        raise WorldError("the world has no hill ramp, so no clearance is measured", field="boxes")
    # a larger disc fits nowhere a smaller one did not (the free set only shrinks), so the largest
    # fitting step count is found by bisection: 5 reachability checks instead of up to 20
    lo, hi = 0, int(round(CLEARANCE_MAX / CLEARANCE_STEP))  # lo fits (by definition), hi unknown
    if ramp_top_reachable(world, step=0.02, radius=ROBOT_RADIUS + hi * CLEARANCE_STEP):
        return round(hi * CLEARANCE_STEP, 3)
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if ramp_top_reachable(world, step=0.02, radius=ROBOT_RADIUS + mid * CLEARANCE_STEP):
            lo = mid
        else:
            hi = mid
    return round(lo * CLEARANCE_STEP, 3)


def _grid_path(
    free: np.ndarray, origin: tuple[float, float], step: float, start: tuple[float, float],
    goal: tuple[float, float],
) -> float | None:
    ny, nx = free.shape

    def cell(p: tuple[float, float]) -> int | None:
        ix, iy = int((p[0] - origin[0]) // step), int((p[1] - origin[1]) // step)
        return iy * nx + ix if 0 <= iy < ny and 0 <= ix < nx and free[iy, ix] else None

    s, g = cell(start), cell(goal)
    if s is None or g is None:
        return None
    index = np.arange(ny * nx).reshape(ny, nx)
    rows, cols, weights = [], [], []
    for dy, dx in ((0, 1), (1, 0), (1, 1), (1, -1)):
        ya, yb = slice(0, ny - dy), slice(dy, ny)
        xa, xb = slice(max(0, -dx), nx - max(0, dx)), slice(max(0, dx), nx - max(0, -dx))
        ok = free[ya, xa] & free[yb, xb]
        if dx and dy:  # a diagonal move may not cut the corner of a blocked cell
            ok &= free[ya, xb] & free[yb, xa]
        rows.append(index[ya, xa][ok])
        cols.append(index[yb, xb][ok])
        weights.append(np.full(int(ok.sum()), step * math.hypot(dx, dy)))
    graph = coo_matrix(
        (np.concatenate(weights), (np.concatenate(rows), np.concatenate(cols))), shape=(ny * nx, ny * nx)
    ).tocsr()
    dist = dijkstra(graph, directed=False, indices=s)
    d = float(dist[g])
    if not math.isfinite(d):
        return None
    return d
