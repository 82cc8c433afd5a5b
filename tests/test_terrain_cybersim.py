"""CyberSim's "Ramps and hills" imported as drivable terrain (skipped without ../shared/cybersim)."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import sim.mission as mission
from runtime.sismic_controller import SismicController
from sim.world.cybersim import import_cybersim
from sim.world.format import load_world_file, save_world
from sim.world.model import StartPose, World

RAMPS_AND_HILLS = "Environment - Ramps and hills.xml"


@pytest.fixture(scope="module")
def ramps_and_hills() -> tuple[World, list[str]]:
    from tests.conftest import CYBERSIM_DIR

    path = CYBERSIM_DIR / RAMPS_AND_HILLS
    if not path.is_file():
        pytest.skip(f"CyberSim reference file not found: {path}")
    return import_cybersim(path)


def height(world: World, x: float, y: float) -> float:
    t = world.terrain
    assert t is not None
    return float(t.heights[int(round((y - t.origin[1]) / t.cell)), int(round((x - t.origin[0]) / t.cell))])


def slope_deg(world: World, x: float, y: float) -> float:
    t = world.terrain
    assert t is not None
    j, i = int(round((y - t.origin[1]) / t.cell)), int(round((x - t.origin[0]) / t.cell))
    return float(t.slopes_deg()[j, i])


def test_the_playground_becomes_terrain_not_prisms(ramps_and_hills: tuple[World, list[str]]) -> None:
    world, warnings = ramps_and_hills
    t = world.terrain
    assert t is not None
    assert world.solids == () and world.boxes == ()
    assert t.heights.shape == (1025, 1025) and t.cell == 0.02
    assert world.arena == (0.0, 0.0, 20.48, 20.48)
    assert not any("not drivable" in w for w in warnings)
    assert any("downward facet(s) above the ground" in w for w in warnings)
    # the ground of the mesh (z = 0.2368 m, the largest flat area) is the floor; the curved ramp's
    # top end is 2.43 m in the mesh
    assert height(world, 3.0, 3.0) == 0.0
    assert float(t.heights.max()) == pytest.approx(2.4317611 - 0.236837, abs=1e-4)
    assert float(t.heights.min()) > -0.01
    # the straight ramp north of the platform: 10.8° from the floor at y ≈ 14.4 up to 0.40 m
    assert slope_deg(world, 11.0, 13.0) == pytest.approx(10.8, abs=0.3)
    assert height(world, 11.0, 11.5) == pytest.approx(0.397, abs=0.002)
    # the curved ramp from the floor (5.3, 7.0) up to the platform rises at about 7.7°
    assert 6.0 < slope_deg(world, 7.0, 9.3) < 8.5
    # the steep-sided hills and the perimeter wall are walls (steeper than the 20° limit)
    assert slope_deg(world, 3.9, 12.2) > 45.0
    steep = t.slopes_deg() > t.max_slope_deg
    assert 0.05 < steep.mean() < 0.2


def test_the_imported_world_round_trips(ramps_and_hills: tuple[World, list[str]], tmp_path: Path) -> None:
    world, _ = ramps_and_hills
    save_world(world, tmp_path / "rh.yaml")
    assert load_world_file(tmp_path / "rh.yaml") == world


def test_the_thesis_controller_drives_up_the_ramp(ramps_and_hills: tuple[World, list[str]]) -> None:
    # Start 0.9 m north of the foot of the 10.8° ramp, facing it (the file's own start, (3, 3), leads
    # the robot up the 7.7° curved ramp and off its side: see the README). The search machine's Drive
    # goes straight up the slope: its IR sees the slope only weakly (the body pitches onto it), so
    # Test for Hill is not entered here; the robot reaches the 0.40 m landing on top.
    world = replace(ramps_and_hills[0], start=StartPose(11.2, 15.3, math.radians(-90.0)))
    result = mission.run_missions(world, SismicController(1), seeds=[0], max_time=100.0, record=True)[0]
    assert result.trace is not None
    z = result.trace.pose[:, 2]
    assert z.max() > 0.15
    assert z.max() == pytest.approx(0.397, abs=0.002)
    assert result.outcome == "timeout" and result.collisions == 0
    assert set(result.trace.states()) == {"Resuming", "Drive"}
    # on the slope the accelerometer reads its tilt: ax² + ay² = sin²(10.8°)
    rec = result.trace.inputs
    on_slope = (z > 0.05) & (z < 0.3)
    tilt2 = rec["accelX"][on_slope] ** 2 + rec["accelY"][on_slope] ** 2
    assert np.allclose(tilt2, math.sin(math.radians(10.8)) ** 2, rtol=0.03)
    assert not rec["cliffFrontLeft"][on_slope].any()


def unexplained_still_runs(world: World, trace: Any, seconds: float) -> list[tuple[float, float, str]]:
    """Runs of at least ``seconds`` in which the wheels command motion, the pose (x, y) does not change,
    and nothing explains it: no front bumper pressed while driving forward (a wall the robot faces),
    and not both drive wheels held — over a drop, or spinning on ground steeper than the traction limit
    in their direction of travel (sim.terrain.wheel_grip)."""
    from sim.engine import Simulator
    from sim.terrain import wheel_grip

    cfg = Simulator(world, seeds=[0]).cfg
    pose, rec = trace.pose, trace.inputs
    left, right = trace.left.astype(float), trace.right.astype(float)
    step = np.r_[np.inf, np.hypot(np.diff(pose[:, 0]), np.diff(pose[:, 1]))]
    runs, start = [], None
    for k in range(len(trace)):
        sl, sr = wheel_grip(cfg, pose[k, 0], pose[k, 1], pose[k, 3], left[k], right[k])
        held_l = left[k] == 0 or sl == 0 or rec["wheeldropLeft"][k]
        held_r = right[k] == 0 or sr == 0 or rec["wheeldropRight"][k]
        faces_wall = left[k] + right[k] > 0 and (rec["bumpLeft"][k] or rec["bumpRight"][k])
        frozen = (left[k] != 0 or right[k] != 0) and step[k] < 1e-9 and not (faces_wall or held_l and held_r)
        if frozen and start is None:
            start = k
        elif not frozen and start is not None:
            if trace.time[k - 1] - trace.time[start] >= seconds:
                runs.append((float(trace.time[start]), float(trace.time[k - 1]), trace.states()[start]))
            start = None
    if start is not None and trace.time[-1] - trace.time[start] >= seconds:
        runs.append((float(trace.time[start]), float(trace.time[-1]), trace.states()[start]))
    return runs


def test_no_freeze_on_ground_steeper_than_the_limit(ramps_and_hills: tuple[World, list[str]]) -> None:
    # cybersim-terrain-thesis seed 3 (C controller, thesis faults, the spec's start jitter): Drive took
    # the robot up a 21.9° mound side (the rim test let ground steeper than the limit be climbed where it
    # steepens gradually) until it bumped a 39° face; then in Bump Backup the pose did not change for
    # 600 s with the wheels turning backwards — the slope behind it counted as a wall — and the referee
    # said `stuck` at 818 s. Now traction stops the climb at the limit and backing off is free. (Seeds
    # 19, 22, 27 and 33 froze the same way for the other reasons sim.terrain.resolve_terrain names.)
    from sim.controllers import create_controller
    from sim.faults import FaultProfile
    from sim.mission import start_jitter

    world = ramps_and_hills[0]
    seeds = [3, 19, 22, 27, 33]  # the last four froze between 256 s and 771 s with traction alone
    poses = [start_jitter(world, seed=s, position_sd=0.05, heading_sd=math.radians(10.0)) for s in seeds]
    results = mission.run_missions(world, create_controller("c", n=len(seeds)), seeds=seeds,
                                   start_poses=poses, faults=FaultProfile.named("thesis"), max_time=800.0,
                                   record=True)
    for seed, result in zip(seeds, results, strict=True):
        assert result.trace is not None
        assert unexplained_still_runs(world, result.trace, 20.0) == [], seed
    # seed 3 met the mound at 220 s: it bumped, and the backup moved it off again
    trace = results[0].trace
    assert trace is not None
    bumped = int(np.argmax(np.array(trace.states()) == "Bump Backup"))
    assert 200.0 < trace.time[bumped] < 240.0
    assert np.hypot(*(trace.pose[bumped + 100, :2] - trace.pose[bumped, :2])) > 0.01
    assert trace.pose[:, 2].max() < 0.1


def test_skipping_blocks_changes_no_result(ramps_and_hills: tuple[World, list[str]],
                                           monkeypatch: pytest.MonkeyPatch) -> None:
    # the IR ray skips samples above their block's highest node, the rim and bumper tests skip ground
    # far from steep cells (sim.terrain.BLOCK_SKIP): every trace array is the same bit for bit without
    import hashlib

    import sim.terrain
    from sim.controllers import create_controller
    from sim.mission import start_jitter

    world = ramps_and_hills[0]
    seeds = [0, 3, 9, 11]
    poses = [start_jitter(world, seed=s, position_sd=0.05, heading_sd=math.radians(10.0)) for s in seeds]

    def digests() -> list[dict[str, str]]:
        results = mission.run_missions(world, create_controller("c", n=len(seeds)), seeds=seeds,
                                       start_poses=poses, faults="thesis", max_time=300.0, record=True)
        out = []
        for r in results:
            assert r.trace is not None
            out.append({k: hashlib.sha256(getattr(r.trace, k).tobytes()).hexdigest()
                        for k in ("pose", "inputs", "left", "right", "state")})
            out[-1]["outcome"] = r.outcome
            # the wall IR saw rising ground: samples after skipped ones took part in a hit
            assert (r.trace.inputs["wallSignal"] > 0).any()
        return out

    assert sim.terrain.BLOCK_SKIP
    skipped = digests()
    monkeypatch.setattr(sim.terrain, "BLOCK_SKIP", False)
    assert digests() == skipped
