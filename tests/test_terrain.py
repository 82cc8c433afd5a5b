"""Drivable mesh terrain (sim/terrain.py): height field from STL facets, tilt, walls, drops, files."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

import sim.mission as mission
from hillclimb.errors import WorldError
from sim.controllers import ScriptedController
from sim.engine import Simulator
from sim.interface import PHASE_SEARCH
from sim.terrain import MAX_SLOPE_DEG, Terrain, terrain_from_mesh
from sim.world.format import load_world_file, save_world
from sim.world.model import StartPose, World
from sim.world.picture import save_world_picture
from sim.world.stl import read_stl, write_binary_stl


def quad(p0: tuple[float, float, float], p1: tuple[float, float, float], p2: tuple[float, float, float],
         p3: tuple[float, float, float]) -> list[list[tuple[float, float, float]]]:
    """Two counter-clockwise (seen from above) triangles of the quad p0 p1 p2 p3."""
    return [[p0, p1, p2], [p0, p2, p3]]


def slope_mesh(angle_deg: float, *, foot: float = 2.0, length: float = 2.0) -> np.ndarray:
    """Floor 0…6 × 0…4 m at z = 0 with a slope of ``angle_deg`` rising in +x from x = ``foot`` over
    ``length`` m, then a plateau to x = 6."""
    top = length * math.tan(math.radians(angle_deg))
    e = foot + length
    tris = (quad((0, 0, 0), (foot, 0, 0), (foot, 4, 0), (0, 4, 0))
            + quad((foot, 0, 0), (e, 0, top), (e, 4, top), (foot, 4, 0))
            + quad((e, 0, top), (6, 0, top), (6, 4, top), (e, 4, top)))
    return np.asarray(tris, dtype=float)


def world_of(tris: np.ndarray, start: StartPose, *, cell: float = 0.02) -> World:
    terrain, _ground, _warnings = terrain_from_mesh(tris, cell=cell)
    x0, y0, x1, y1 = terrain.extent
    return World(name="terrain test", arena=(x0, y0, x1, y1), start=start, terrain=terrain)


def drive(world: World, poses: list[StartPose], speed: int, seconds: float):
    """Drive straight at ``speed`` mm/s for ``seconds``; returns the results with traces."""
    ctl = ScriptedController([(seconds, speed, speed, PHASE_SEARCH)], n=len(poses))
    return mission.run_missions(world, ctl, seeds=list(range(len(poses))), max_time=seconds,
                                start_poses=poses, record=True)


def test_tilted_plane_gives_sin2_of_its_tilt_at_every_heading(tmp_path: Path) -> None:
    # a single plane tilted 12° about an oblique axis, read back from a binary STL file
    theta = math.radians(12.0)
    n = np.array([math.sin(theta) * math.cos(0.7), math.sin(theta) * math.sin(0.7), math.cos(theta)])

    def z(x: float, y: float) -> float:
        return 1.0 - (n[0] * x + n[1] * y) / n[2]

    pts = [(0.0, 0.0), (5.0, 0.0), (5.0, 5.0), (0.0, 5.0)]
    tris = np.asarray(quad(*[(x, y, z(x, y)) for x, y in pts]))
    write_binary_stl(tmp_path / "plane.stl", tris)
    world = world_of(read_stl(tmp_path / "plane.stl"), StartPose(2.5, 2.5, 0.0), cell=0.05)
    headings = [0.0, 0.4, 1.3, 2.2, -2.9]
    sim = Simulator(world, seeds=range(len(headings)),
                    start_poses=[StartPose(2.5, 2.5, h) for h in headings])
    ax, ay, az = (sim.inputs[k].astype(float) for k in ("accelX", "accelY", "accelZ"))
    # the STL stores float32 vertices: the plane is exact to ~1e-7
    np.testing.assert_allclose(ax**2 + ay**2, math.sin(theta) ** 2, atol=1e-6)
    np.testing.assert_allclose(az, math.cos(theta), atol=1e-6)
    # facing uphill (against the normal's horizontal part) reads +sin θ forward
    up = StartPose(2.5, 2.5, math.atan2(-n[1], -n[0]))
    sim = Simulator(world, seeds=[0], start_poses=[up])
    assert sim.inputs[0]["accelX"] == pytest.approx(math.sin(theta), abs=1e-6)
    assert abs(sim.inputs[0]["accelY"]) < 1e-6
    assert sim.world_pose()[0, 2] == pytest.approx(z(2.5, 2.5), abs=1e-5)
    assert not any(sim.inputs[0][k] for k in ("cliffLeft", "cliffFrontLeft", "cliffFrontRight",
                                              "cliffRight", "wheeldropLeft", "wheeldropRight"))


def test_a_climbable_slope_is_driven_up_and_a_steep_one_is_a_wall() -> None:
    start = StartPose(1.0, 2.0, 0.0)
    gentle = drive(world_of(slope_mesh(12.0), start), [start], 100, 40.0)[0]
    steep = drive(world_of(slope_mesh(30.0), start), [start], 100, 40.0)[0]
    assert gentle.trace is not None and steep.trace is not None
    z_gentle = gentle.trace.pose[:, 2]
    # up the whole slope onto the plateau: 2 m · tan 12°
    assert z_gentle.max() == pytest.approx(2.0 * math.tan(math.radians(12.0)), abs=1e-3)
    assert gentle.collisions == 0
    on_slope = (gentle.trace.pose[:, 0] > 2.3) & (gentle.trace.pose[:, 0] < 3.7)
    ax = gentle.trace.inputs["accelX"][on_slope]
    assert np.allclose(ax, math.sin(math.radians(12.0)), atol=1e-9)
    # 30° > the 20° limit: the bumper meets the slope where it rises above the 15 mm clearance
    x_steep = steep.trace.pose[:, 0]
    assert MAX_SLOPE_DEG < 30.0
    assert x_steep.max() < 2.0 - 0.165 + 0.015 / math.tan(math.radians(30.0)) + 0.002
    assert x_steep.max() > 2.0 - 0.165
    assert steep.collisions == 1
    assert steep.trace.inputs["bumpLeft"][-1] and steep.trace.inputs["bumpRight"][-1]
    assert steep.trace.pose[:, 2].max() < 0.02


def test_the_edge_of_a_platform_is_a_cliff_then_a_fall() -> None:
    h = 0.3
    tris = np.asarray(
        quad((0, 0, 0), (6, 0, 0), (6, 4, 0), (0, 4, 0))  # floor
        + quad((1, 1, h), (4, 1, h), (4, 3, h), (1, 3, h))  # platform top
        + [[(4, 1, 0), (4, 3, h), (4, 1, h)], [(4, 1, 0), (4, 3, 0), (4, 3, h)]]  # its +x side
    )
    start = StartPose(2.0, 2.0, 0.0)
    world = world_of(tris, start)
    result = drive(world, [start], 100, 30.0)[0]
    assert result.trace is not None
    x, rec = result.trace.pose[:, 0], result.trace.inputs
    first_cliff = int(np.argmax(rec["cliffFrontLeft"] & rec["cliffFrontRight"]))
    assert rec["cliffFrontLeft"][first_cliff]
    # the front cliff sensors are 0.15 m ahead: they see the 0.3 m drop before anything else does
    assert x[first_cliff] == pytest.approx(4.0 - 0.15, abs=0.03)
    # the vertical side is one 2 cm cell wide in the height field: fully dark a cell later (1.5 mm/tick)
    assert rec["cliffFrontLeftSignal"][first_cliff + 14] == 0
    assert not rec["cliffLeft"][first_cliff] and not rec["wheeldropLeft"][first_cliff]
    assert result.trace.pose[first_cliff, 2] == pytest.approx(h, abs=1e-9)
    # driving on, the centre of mass goes over the edge
    assert result.outcome == "fell"
    assert x[-1] == pytest.approx(4.0, abs=0.03)


def test_terrain_round_trips_through_the_world_file_and_draws(tmp_path: Path) -> None:
    world = world_of(slope_mesh(12.0), StartPose(1.0, 2.0, 0.0))
    save_world(world, tmp_path / "w.yaml")
    assert (tmp_path / "w.terrain.npz").is_file()
    assert "terrain: {file: w.terrain.npz" in (tmp_path / "w.yaml").read_text()
    back = load_world_file(tmp_path / "w.yaml")
    assert back == world and back.terrain is not None and world.terrain is not None
    assert np.array_equal(back.terrain.heights, world.terrain.heights)
    save_world_picture(back, tmp_path / "w.png")
    assert (tmp_path / "w.png").stat().st_size > 10_000


@pytest.mark.parametrize(
    ("heights", "message"),
    [
        (np.zeros(10), "heights must be a 2-D grid"),
        (np.zeros((1, 5)), "heights must be a 2-D grid"),
        (np.where(np.eye(4) > 0, np.nan, 0.0), "heights must be finite, found nan at row 0, column 0"),
        (np.full((3, 3), "a"), "heights must be numbers"),
    ],
)
def test_hostile_terrain_grids_are_refused_with_the_file_and_field(tmp_path: Path, heights: np.ndarray,
                                                                   message: str) -> None:
    world = world_of(slope_mesh(12.0), StartPose(1.0, 2.0, 0.0))
    save_world(world, tmp_path / "w.yaml")
    np.savez_compressed(tmp_path / "w.terrain.npz", heights=heights)
    with pytest.raises(WorldError, match=message) as err:
        load_world_file(tmp_path / "w.yaml")
    assert err.value.location.file == str(tmp_path / "w.terrain.npz")
    assert err.value.location.field == "heights"


def test_a_missing_stale_or_foreign_terrain_file_is_refused(tmp_path: Path) -> None:
    world = world_of(slope_mesh(12.0), StartPose(1.0, 2.0, 0.0))
    save_world(world, tmp_path / "w.yaml")
    assert world.terrain is not None
    npz = tmp_path / "w.terrain.npz"
    np.savez_compressed(npz, heights=world.terrain.heights + 0.001)
    with pytest.raises(WorldError, match="does not match the world file") as err:
        load_world_file(tmp_path / "w.yaml")
    assert err.value.location.field == "terrain.digest"
    assert err.value.location.line is not None
    np.savez_compressed(npz, heights=np.zeros((5, 5)))
    with pytest.raises(WorldError, match="holds a 5 × 5 grid"):
        load_world_file(tmp_path / "w.yaml")
    np.savez_compressed(npz, elevation=np.zeros((5, 5)))
    with pytest.raises(WorldError, match="no array 'heights' \\(found: elevation\\)"):
        load_world_file(tmp_path / "w.yaml")
    npz.write_text("not a zip")
    with pytest.raises(WorldError, match="not a numpy .npz terrain file"):
        load_world_file(tmp_path / "w.yaml")
    npz.unlink()
    with pytest.raises(WorldError, match="not found") as err:
        load_world_file(tmp_path / "w.yaml")
    assert err.value.location.field == "terrain.file"


def test_terrain_equality_follows_the_grid() -> None:
    a = Terrain(origin=(0.0, 0.0), cell=0.1, heights=np.zeros((3, 3)))
    b = Terrain(origin=(0.0, 0.0), cell=0.1, heights=np.zeros((3, 3)))
    c = Terrain(origin=(0.0, 0.0), cell=0.1, heights=np.ones((3, 3)))
    assert a == b and a != c


def test_a_world_without_terrain_keeps_the_plain_settings_vector() -> None:
    world = world_of(slope_mesh(12.0), StartPose(1.0, 2.0, 0.0))
    flat = replace(world, terrain=None)
    assert Simulator(flat, seeds=[0]).cfg.shape[0] < Simulator(world, seeds=[0]).cfg.shape[0]


def plane_mesh(angle_deg: float) -> np.ndarray:
    """A 6 m × 4 m plane rising ``angle_deg`` in +x from z = 0 at x = 0."""
    top = 6.0 * math.tan(math.radians(angle_deg))
    return np.asarray(quad((0, 0, 0), (6, 0, top), (6, 4, top), (0, 4, 0)), dtype=float)


def test_on_a_plane_steeper_than_the_limit_the_robot_drives_down_and_across_not_up() -> None:
    # traction (sim.terrain.grip): on 25° > the 20° limit the wheels cannot drive up; the plane the
    # robot stands on is no wall, so every other direction is free. Before the fix it drove straight up.
    assert MAX_SLOPE_DEG < 25.0
    start = StartPose(3.0, 2.0, 0.0)
    headings = {"up": 0.0, "down": math.pi, "across": 0.5 * math.pi, "up-across": math.radians(50.0)}
    poses = [replace(start, heading=h) for h in headings.values()]
    results = drive(world_of(plane_mesh(25.0), start, cell=0.05), poses, 100, 5.0)
    moved = {}
    for name, r in zip(headings, results, strict=True):
        assert r.trace is not None and r.collisions == 0
        moved[name] = float(np.hypot(*(r.trace.pose[-1, :2] - r.trace.pose[0, :2])))
    assert moved["up"] < 1e-9
    assert moved["down"] > 0.4 and moved["across"] > 0.4
    # 50° off the fall line the path rises atan(tan 25° · cos 50°) = 16.6°: climbable
    assert moved["up-across"] > 0.4
    # wheels turning, body fixed: turning in place still works (the heading changes)
    turn = mission.run_missions(world_of(plane_mesh(25.0), start, cell=0.05),
                                ScriptedController([(3.0, -100, 100, PHASE_SEARCH)]), seeds=[0], max_time=3.0,
                                start_poses=[start], record=True)[0]
    assert turn.trace is not None and abs(turn.trace.pose[-1, 3]) > 0.5


def test_a_slope_that_steepens_gradually_is_climbed_only_to_the_traction_limit() -> None:
    # 22° steepening to 35°: each bend is gentle enough for the bumper (the 15 mm clearance clears
    # it), so only traction stops the climb. Before the fix the robot drove up onto the 35° part; it
    # then stood on 22° ground rising above its body plane behind it, which blocked backing off.
    t22, t35 = math.tan(math.radians(22.0)), math.tan(math.radians(35.0))
    z1, z2 = 0.5 * t22, 0.5 * t22 + 1.5 * t35
    tris = np.asarray(quad((0, 0, 0), (2, 0, 0), (2, 4, 0), (0, 4, 0))
                      + quad((2, 0, 0), (2.5, 0, z1), (2.5, 4, z1), (2, 4, 0))
                      + quad((2.5, 0, z1), (4, 0, z2), (4, 4, z2), (2.5, 4, z1)), dtype=float)
    start = StartPose(1.5, 2.0, 0.0)
    world = world_of(tris, start)
    up = drive(world, [start], 100, 20.0)[0]
    assert up.trace is not None
    x = up.trace.pose[:, 0]
    # the wheels (at the centre's x) stop where the ground under them reaches 20°: the first cell of
    # the 22° slope, 2 cm past its foot at most
    assert 2.0 < x.max() < 2.02
    assert up.collisions == 0 and up.outcome == "timeout"
    # placed on the 22° part with the caster on the 35° part (as a robot that had got there): it can
    # back down, and cannot drive on up
    on = StartPose(2.45, 2.0, 0.0)
    back, fwd = drive(world, [on], -100, 3.0)[0], drive(world, [on], 100, 3.0)[0]
    assert back.trace is not None and fwd.trace is not None
    assert back.trace.pose[-1, 0] < 2.45 - 0.2
    assert abs(fwd.trace.pose[-1, 0] - 2.45) < 1e-9
