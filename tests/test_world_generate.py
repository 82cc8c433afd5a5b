"""Random solvable worlds: solvability, determinism, slope range, ramp foot and drop, start clear."""

from __future__ import annotations

import math

import numpy as np
import pytest
from shapely.geometry import Point, Polygon, box

from hillclimb.errors import WorldError
from sim.world.format import world_from_yaml, world_to_yaml
from sim.world.generate import ROBOT_RADIUS, generate_world, obstacle_union, reaches_ramp_foot
from sim.world.model import Solid, StartPose

SEEDS = range(20)


@pytest.fixture(scope="module")
def worlds():  # type: ignore[no-untyped-def]
    return {seed: generate_world(seed=seed) for seed in SEEDS}


def test_solvable_and_well_formed(worlds) -> None:  # type: ignore[no-untyped-def]
    for seed, world in worlds.items():
        assert reaches_ramp_foot(world), seed
        (face,) = world.ramps()
        assert 9.0 <= math.degrees(face.tilt) <= 15.0
        # low edge on the floor, top edge a drop of L·sin θ
        assert face.floor_u() == pytest.approx(0.0, abs=1e-9)
        assert max(abs(face.point(0, v)[2]) for v in (0.0, face.width)) < 1e-9
        assert face.top_height == pytest.approx(face.length * math.sin(face.tilt))
        # beyond the top edge is free floor inside the room, not a wall
        e = np.asarray(face.e_u[:2]) / np.linalg.norm(face.e_u[:2])
        beyond = face.point(face.length, face.width / 2)[:2] + 0.3 * e
        assert not obstacle_union(world).contains(Point(*beyond))
        assert box(0.1, 0.1, 6.3, 6.3).contains(Point(*beyond))
        # start on the floor, clear of every obstacle and of the ramp board
        disc = Point(world.start.x, world.start.y).buffer(ROBOT_RADIUS)
        assert not disc.intersects(obstacle_union(world)), seed
        assert world_from_yaml(world_to_yaml(world)) == world
        walls = [s for s in world.solids if s.name.startswith("wall")]
        assert len(walls) == 4 and all(s.height == 0.31 for s in walls)


def test_slopes_spread_over_range(worlds) -> None:  # type: ignore[no-untyped-def]
    slopes = [math.degrees(w.ramps()[0].tilt) for w in worlds.values()]
    assert min(slopes) < 10.5 and max(slopes) > 13.5


def test_deterministic_and_seed_dependent(worlds) -> None:  # type: ignore[no-untyped-def]
    assert generate_world(seed=3) == worlds[3]
    assert generate_world(seed=4) != worlds[3]


def test_options() -> None:
    with_box = generate_world(seed=11, box_on_ramp=True, n_blocks=0, room=(4.0, 3.0), slope_deg=(12.0, 12.0))
    assert [b.role for b in with_box.boxes] == ["ramp", "block"]
    assert len(with_box.solids) == 4 and with_box.arena == (0.0, 0.0, 4.0, 3.0)
    assert math.degrees(with_box.ramps()[0].tilt) == pytest.approx(12.0)
    face = with_box.ramps()[0]
    on = with_box.blocks()[0]
    gap = ((on.corners() - np.asarray(face.origin)) @ np.asarray(face.normal)).min()
    assert gap == pytest.approx(0.0, abs=1e-9)  # lies on the ramp's surface
    without = generate_world(seed=11, box_on_ramp=False)
    assert [b.role for b in without.boxes] == ["ramp"]
    with pytest.raises(WorldError):
        generate_world(seed=1, room=(1.0, 5.0))


def test_reachability_detects_enclosed_start() -> None:
    world = generate_world(seed=2, n_blocks=0)
    # a closed square fence around the start (cut into four simple pieces)
    x, y = world.start.x, world.start.y
    fence = [
        Solid(f"fence-{i}", tuple(Polygon(p).exterior.coords)[:-1], 0.3)
        for i, p in enumerate(
            [
                [(x - 0.5, y - 0.5), (x + 0.5, y - 0.5), (x + 0.5, y - 0.4), (x - 0.5, y - 0.4)],
                [(x - 0.5, y + 0.4), (x + 0.5, y + 0.4), (x + 0.5, y + 0.5), (x - 0.5, y + 0.5)],
                [(x - 0.5, y - 0.4), (x - 0.4, y - 0.4), (x - 0.4, y + 0.4), (x - 0.5, y + 0.4)],
                [(x + 0.4, y - 0.4), (x + 0.5, y - 0.4), (x + 0.5, y + 0.4), (x + 0.4, y + 0.4)],
            ]
        )
    ]
    from dataclasses import replace

    assert reaches_ramp_foot(world)
    assert not reaches_ramp_foot(replace(world, solids=world.solids + tuple(fence)))
    assert not reaches_ramp_foot(replace(world, boxes=(), start=StartPose(x, y, 0.0)))


@pytest.mark.parametrize("margin", [0.0, 0.05, 0.12])
def test_ramp_clearance_measures_the_gap_beside_a_box(margin: float) -> None:
    """A box flush with one side edge of the hill leaves one way up, ``2 R + 2 margin`` wide: the
    clearance is that margin, to the 2 cm grid (and 1 cm steps) of the measurement."""
    from dataclasses import replace

    from scipy.spatial.transform import Rotation

    from sim.world.limits import ramp_clearance
    from sim.world.model import Box

    world = generate_world(seed=3)
    world = replace(world, boxes=tuple(b for b in world.boxes if b.role != "block"))
    board = next(b for b in world.boxes if b.role == "ramp")
    face = world.hill()
    assert face is not None
    assert ramp_clearance(world) == 0.2  # a bare board is wide: the most the measurement reports
    gap = 2 * ROBOT_RADIUS + 2 * margin + 0.005
    side = face.width - gap
    rotvec = Rotation.from_rotvec(np.asarray(board.axis) * board.angle).as_rotvec()
    centre = face.point(0.55 * face.length, face.width - side / 2) + np.asarray(face.normal) * 0.1
    angle = float(np.linalg.norm(rotvec))
    block = Box("box-on-ramp", (float(centre[0]), float(centre[1]), float(centre[2])),
                (float(rotvec[0] / angle), float(rotvec[1] / angle), float(rotvec[2] / angle)), angle,
                (side, side, 0.2), "block")
    assert abs(ramp_clearance(replace(world, boxes=(*world.boxes, block))) - margin) <= 0.021
