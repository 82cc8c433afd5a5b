"""A solid's edges are one-sided for the wall IR ray (sim.scene): from anywhere the robot can be, the ray
meets exactly what it met when every edge was seen from both sides.

The argument (sim/scene.py, ``polygon``): the ray starts outside every solid, so along it each solid is
entered before it is left, and the nearest hit is an edge met from outside. This checks it where the
body can stand — the thesis worlds (NHC1, NHC3 from CyberSim), generated worlds, robots on the
ramps among boxes lying there — and shows the one case the rule assumes away (a ray from inside a
solid sees through its far side).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
from shapely.geometry import Point, Polygon
from shapely.ops import unary_union
from shapely.prepared import prep

from sim.config import SimConfig
from sim.contacts import clear_of, ray_cast
from sim.controllers import create_controller
from sim.engine import Simulator
from sim.kinematics import S_H, S_SURF, S_U, S_V
from sim.robot import BODY_RADIUS, WALL_SENSOR_RANGE
from sim.scene import COLLIDE, IR, ONE_SIDED, compile_scene
from sim.spatial import build_index
from sim.world.builtin import load_world
from sim.world.generate import generate_world
from sim.world.model import World

SOLID_EDGE = COLLIDE | IR | ONE_SIDED
IMPROVED = Path(__file__).resolve().parent.parent / "statecharts" / "charts" / "improved.yaml"
WORLDS: list[tuple[str, Callable[[], World]]] = [
    ("nhc1", lambda: load_world("nhc1")),
    ("nhc3", lambda: load_world("nhc3")),
    ("obstacle-front", lambda: load_world("obstacle-front")),
    *[(f"generated-{k}", lambda k=k: generate_world(seed=k)) for k in (0, 3, 11)],
    ("generated-box-on-ramp", lambda: generate_world(seed=5, box_on_ramp=True)),
    *[(f"mixed-{k}", lambda k=k: generate_world(seed=k, family="mixed")) for k in (2001, 2002, 2003, 2004)],
]


def _two_sided(segs: np.ndarray) -> np.ndarray:
    """The same scene with every solid edge seen from both sides (as before the rule)."""
    out = segs.copy()
    solid = out[:, 5].astype(int) == SOLID_EDGE
    out[solid, 5] = float(COLLIDE | IR)
    return out


def _ray(px: float, py: float, h: float) -> tuple[float, float, float, float]:
    """The wall sensor's ray at body pose (px, py, h), as sim.sensors.sense casts it."""
    c, s = math.cos(h), math.sin(h)
    return px - s * 0.04, py + c * 0.04, (c + s) * 0.7071067811865476, (s - c) * 0.7071067811865476


def _driven_poses(world: World, robots: int = 24, seconds: float = 400.0) -> np.ndarray:
    """(u, v, heading, surface) of every 4th tick of closed-loop missions (the improved chart in C,
    thesis faults): where robots really go, on the floor, against blocks and up the ramps."""
    sim = Simulator(world, seeds=list(range(robots)), faults="thesis", max_time=seconds)
    controller = create_controller("c", n=robots, chart=IMPROVED)
    poses = []
    while sim.running:
        left, right = controller.step(sim.inputs, sim.active)
        sim.step(left, right, controller.phases())
        if sim.tick % 4 == 0:
            poses.append(sim.state[sim.active][:, [S_U, S_V, S_H, S_SURF]].copy())
    return np.concatenate(poses)


@pytest.mark.parametrize(("name", "make"), WORLDS, ids=[n for n, _ in WORLDS])
def test_solid_edges_seen_from_outside_only_change_no_ray(name: str, make: Callable[[], World]) -> None:
    world = make()
    scene = compile_scene(world, SimConfig())
    segs, bounds = scene.segments, scene.seg_bounds
    both = _two_sided(segs)
    assert (segs[:, 5].astype(int) == SOLID_EDGE).sum() >= 4  # the rule is in use in this world
    index = build_index(segs, bounds, BODY_RADIUS + 0.05)
    # random floor points outside every solid, and the poses of real missions
    solids = prep(unary_union([Polygon(p) for p in scene.floor_polygons]))
    rng = np.random.default_rng(13)
    x0, y0, x1, y1 = world.arena
    sampled = []
    for _ in range(4000):
        px, py = rng.uniform(x0, x1), rng.uniform(y0, y1)
        if not solids.intersects(Point(px, py).buffer(BODY_RADIUS)):
            sampled.append((px, py, rng.uniform(-math.pi, math.pi), 0.0))
    poses = np.concatenate([np.array(sampled), _driven_poses(world)])
    hits = on_ramp = 0
    for px, py, h, surf_f in poses:
        surf = int(surf_f)
        _lo, ir_lo, _coll_hi, hi = (int(v) for v in bounds[surf])
        ox, oy, dx, dy = _ray(px, py, h)
        one = ray_cast(ox, oy, dx, dy, segs, ir_lo, hi, WALL_SENSOR_RANGE, index, 2 * surf + 1)
        two = ray_cast(ox, oy, dx, dy, both, ir_lo, hi, WALL_SENSOR_RANGE, index, 2 * surf + 1)
        assert one == two or (math.isinf(one) and math.isinf(two)), (name, surf, px, py, h)
        hits += one <= WALL_SENSOR_RANGE
        on_ramp += surf > 0
    assert len(poses) > 5000 and hits > len(poses) // 4
    if world.ramps():
        assert on_ramp > 0  # robots climbed: ramp surfaces (and boxes lying there) were compared too


def test_a_ray_from_inside_a_solid_sees_through_it() -> None:
    """The assumption the rule rests on, made visible: from inside a block the near (far-side) edge is
    not seen, so the ray reports what lies beyond — a state the push-out never leaves the body in."""
    world = load_world("nhc1")
    scene = compile_scene(world, SimConfig())
    segs, bounds = scene.segments, scene.seg_bounds
    index = build_index(segs, bounds, BODY_RADIUS + 0.05)
    lo, ir_lo, coll_hi, hi = (int(v) for v in bounds[0])
    inside = (3.42, 3.05)  # within blocks 1, 2 and 3 (they overlap, sim/worlds/nhc1.yaml)
    assert not clear_of(*inside, segs, lo, coll_hi, index, 0)
    one = ray_cast(inside[0], inside[1], 1.0, 0.0, segs, ir_lo, hi, WALL_SENSOR_RANGE, index, 1)
    two = ray_cast(inside[0], inside[1], 1.0, 0.0, _two_sided(segs), ir_lo, hi, WALL_SENSOR_RANGE, index, 1)
    assert two < 1.0 < one
