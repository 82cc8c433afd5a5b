"""The generated world family (sim.world.family) and the physical limit of a mission (sim.world.limits):
every kind is solvable, deterministic and has its features; the limit is a shortest path, not a guess."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from shapely.geometry import Point, Polygon

from hillclimb.errors import WorldError
from hillclimb.experiments.spec import load_spec
from hillclimb.experiments.tasks import load_task_world
from sim.world.builtin import load_world
from sim.world.family import FAMILY_NAMES, KINDS, kind_for
from sim.world.format import world_from_yaml, world_to_yaml
from sim.world.generate import (
    ROBOT_RADIUS,
    _walls,
    generate_world,
    obstacle_union,
    ramp_top_reachable,
    reaches_ramp_foot,
)
from sim.world.limits import V_MAX, physical_limit
from sim.world.model import Box, Solid, StartPose, World, vector3

SEEDS = range(8)


def _open_room(start_back: float) -> tuple[World, np.ndarray]:
    """An empty 8 m room with a 12° ramp whose foot is at (4, 3) and which rises towards +y; the start is
    ``start_back`` metres in front of the foot, facing it. Returns the world and the foot."""
    from scipy.spatial.transform import Rotation

    length, board_w, slope = 3.0, 1.0, math.radians(12.0)
    foot = np.array([4.0, 3.0, 0.0])
    rot = Rotation.from_euler("ZX", [0.0, slope])
    mat = rot.as_matrix()
    e_u, normal = mat[:, 1], mat[:, 2]
    centre = foot + e_u * (length / 2) - normal * 0.005
    rotvec = rot.as_rotvec()
    angle = float(np.linalg.norm(rotvec))
    ramp = Box("ramp-1", vector3(centre), vector3(rotvec / angle), angle, (board_w, length, 0.01), "ramp")
    world = World("open", (0.0, 0.0, 8.0, 8.0), StartPose(4.0, 3.0 - start_back, math.pi / 2),
                  solids=tuple(_walls(8.0, 8.0)), boxes=(ramp,))
    return world, foot[:2]


@pytest.fixture(scope="module")
def family() -> dict[tuple[str, int], object]:
    return {(kind, seed): generate_world(seed=seed, family=kind) for kind in KINDS for seed in SEEDS}


@pytest.mark.parametrize("kind", sorted(KINDS))
def test_every_kind_is_solvable_and_has_its_features(kind: str, family) -> None:  # type: ignore[no-untyped-def]
    recipe = KINDS[kind]
    for seed in SEEDS:
        world = family[(kind, seed)]
        assert reaches_ramp_foot(world) and ramp_top_reachable(world), (kind, seed)
        width, depth = world.arena[2], world.arena[3]
        assert recipe.room[0] <= width <= recipe.room[1] and recipe.room[0] <= depth <= recipe.room[1]
        on_ramp = [b for b in world.boxes if b.role == "block"]
        assert recipe.boxes_on_ramp[0] <= len(on_ramp) <= recipe.boxes_on_ramp[1]
        partitions = [s for s in world.solids if s.name.startswith("partition")]
        if recipe.partitions[1] == 0:
            assert not partitions
        disc = Point(world.start.x, world.start.y).buffer(ROBOT_RADIUS)
        assert not disc.intersects(obstacle_union(world))
        assert world_from_yaml(world_to_yaml(world)) == world
        assert generate_world(seed=seed, family=kind) == world


def test_passages_have_narrow_doorways(family) -> None:  # type: ignore[no-untyped-def]
    gaps = []
    for seed in SEEDS:
        solids = family[("passages", seed)].solids
        walls = [Polygon(s.footprint) for s in solids if s.name.startswith("partition")]
        assert walls, seed  # at least one interior wall in every passages world
        for a, b in zip(walls[::2], walls[1::2], strict=False):
            gaps.append(a.distance(b))
    assert gaps and all(0.45 - 1e-9 <= g <= 0.7 + 1e-9 for g in gaps)


def test_large_rooms_reach_fifteen_metres_with_many_blocks(family) -> None:  # type: ignore[no-untyped-def]
    large = [family[("large", s)] for s in SEEDS]
    assert max(max(w.arena[2], w.arena[3]) for w in large) > 12.0
    assert max(sum(s.name.startswith("block") for s in w.solids) for w in large) >= 10


def test_mixed_draws_every_kind_and_kinds_are_independent() -> None:
    drawn = {kind_for(seed, "mixed").name for seed in range(60)}
    assert drawn == set(KINDS)
    large, passages = generate_world(seed=1, family="large"), generate_world(seed=1, family="passages")
    assert large.boxes[0] != passages.boxes[0]
    assert set(FAMILY_NAMES) == {*KINDS, "mixed"}


def test_unknown_family_is_a_clear_error() -> None:
    with pytest.raises(WorldError, match="unknown world family 'hills'"):
        generate_world(seed=0, family="hills")


def test_a_blocked_ramp_top_is_not_solvable() -> None:
    world = generate_world(seed=3, box_on_ramp=False, n_blocks=0)
    assert ramp_top_reachable(world)
    face = world.ramps()[0]
    # a wall of boxes across the middle of the board: nothing passes
    from sim.world.model import Box

    wall = Box("barrier", tuple(face.point(face.length / 2, face.width / 2)), face.e_u, 0.0,
               (face.width + 0.2, 0.3, 0.2), "block")
    blocked = replace(world, boxes=(*world.boxes, _aligned(wall, face)))
    assert not ramp_top_reachable(blocked)


def _aligned(box, face):  # type: ignore[no-untyped-def]
    """``box`` rotated so its local x runs across the board (along e_v)."""
    from sim.world.model import Box

    ev = np.asarray(face.e_v[:2])
    yaw = math.atan2(ev[1], ev[0])
    angle = yaw if yaw > 0 else yaw + 2 * math.pi
    return Box(box.name, box.position, (0.0, 0.0, 1.0), angle, box.size, "block")


def test_limit_is_the_straight_run_in_an_empty_room() -> None:
    world, _ = _open_room(2.0)
    face = world.ramps()[0]
    limit = physical_limit(world)
    # the goal lies ROBOT_RADIUS + 2 cells in front of where the board has risen by the 1.5 cm step
    raised = 0.015 / math.sin(face.tilt)
    straight = 2.0 + raised - (ROBOT_RADIUS + 0.08)
    assert straight - 0.06 <= limit.floor_path <= straight + 0.06
    up = face.length - 0.15 - (raised - ROBOT_RADIUS - 0.08)
    assert limit.ramp_run == pytest.approx(up + face.length - 0.15 + ROBOT_RADIUS)
    assert limit.seconds == pytest.approx((limit.floor_path + limit.ramp_run) / V_MAX + limit.turns)


def test_an_obstacle_lengthens_the_path_and_an_enclosed_start_has_no_limit() -> None:
    open_world, _ = _open_room(2.5)
    # a 1.6 m plate across the straight line, 1.3 m in front of the foot
    plate = ((3.2, 1.65), (4.8, 1.65), (4.8, 1.75), (3.2, 1.75))
    walled = replace(open_world, solids=(*open_world.solids, Solid("plate", plate, 0.3)))
    detour = physical_limit(walled).floor_path
    straight = physical_limit(open_world).floor_path
    # around the plate's end: at least the two legs of the triangle through its inflated corner
    corner = (4.8 + ROBOT_RADIUS, 1.7)
    legs = math.dist((4.0, 0.5), corner) + math.dist(corner, (4.0, 3.0 - 0.2))
    assert detour > straight + 0.3 and detour >= legs - 0.2
    ring = Point(4.0, 0.5).buffer(0.45).exterior.coords
    boxed = replace(open_world, solids=(*open_world.solids, Solid("ring", tuple(ring)[:-1], 0.3)))
    with pytest.raises(WorldError, match="cannot reach the foot"):
        physical_limit(boxed)


def test_thesis_worlds_have_a_limit_of_tens_of_seconds() -> None:
    for name in ("nhc1", "nhc3"):
        limit = physical_limit(load_world(name))
        assert 10.0 < limit.seconds < 40.0, (name, limit)
    with pytest.raises(WorldError, match="no ramp"):
        physical_limit(load_world("obstacle-front"))


def test_sweep_specs_generate_family_worlds(tmp_path: Path) -> None:
    spec_path = tmp_path / "family.yaml"
    spec_path.write_text(
        "name: fam\ncontroller: {kind: bounce}\nworlds:\n  - generate: {seeds: [3, 5], family: passages}\n"
        "seeds: 1\nmax_time: 10\n"
    )
    spec = load_spec(spec_path)
    assert [w.label for w in spec.worlds] == [f'generated:{s}{{"family": "passages"}}' for s in (3, 4)]
    assert load_task_world(spec.worlds[0]) == generate_world(seed=3, family="passages")
    spec_path.write_text(spec_path.read_text().replace("passages", "caves"))
    with pytest.raises(Exception, match="family"):
        load_spec(spec_path)
