"""Fault profiles (thesis 4.4), and a bounce mission in the built-in thesis world."""

from __future__ import annotations

import math

import numpy as np
from test_sim_support import drive, ramp_point, ramp_world, script, wall_world

from sim.bounce import BounceController
from sim.config import SimConfig
from sim.faults import BLOCK, FaultProfile, NoiseSource
from sim.mission import run_missions
from sim.robot import BODY_RADIUS
from sim.scene import COLLIDE, compile_scene
from sim.world.builtin import load_world
from sim.world.model import StartPose


def inputs(world, faults, seconds=3.0):  # type: ignore[no-untyped-def]
    res = run_missions(world, script(drive(0)), seeds=[7], faults=faults, max_time=seconds, record=True)[0]
    return res.trace.inputs


def test_spurious_bump_needs_an_obstacle_close_behind() -> None:
    # back 2 cm from the wall x = 1, facing away from it
    behind = wall_world(StartPose(1.0 - BODY_RADIUS - 0.02, 0.0, math.pi))
    always = FaultProfile(name="t", spurious_bump_rate=1.0)
    rec = inputs(behind, always)
    assert np.all(rec["bumpLeft"] | rec["bumpRight"])
    assert not (inputs(behind, "clean")["bumpLeft"].any() or inputs(behind, "clean")["bumpRight"].any())
    # the same rate with nothing behind: no bumps
    ahead = wall_world(StartPose(0.0, 0.0, math.pi))
    rec = inputs(ahead, always)
    assert not (rec["bumpLeft"].any() or rec["bumpRight"].any())
    # half the rate: about half the ticks, and both sides
    rec = inputs(behind, FaultProfile(name="t", spurious_bump_rate=0.5), seconds=30.0)
    share = np.mean(rec["bumpLeft"] | rec["bumpRight"])
    assert 0.4 < share < 0.6 and rec["bumpLeft"].any() and rec["bumpRight"].any()
    # thesis profile: "a number of occasions" — 2e-4 per tick, 0.4 expected in 2000 ticks behind
    rec = inputs(behind, "thesis", seconds=30.0)
    assert np.sum(rec["bumpLeft"] | rec["bumpRight"]) <= 3


def test_missed_wheel_drops_and_noisy_sensors() -> None:
    x, y = ramp_point(1.0, 0.75 - 0.05)  # left wheel over the side edge
    world = ramp_world(StartPose(x, y, 0.0))
    assert np.all(inputs(world, "clean")["wheeldropLeft"] == 1)
    assert np.all(inputs(world, FaultProfile(name="t", missed_wheeldrop_rate=1.0))["wheeldropLeft"] == 0)
    thesis = inputs(world, "thesis", seconds=30.0)
    assert 0.01 < 1 - thesis["wheeldropLeft"].mean() < 0.03  # thesis profile: 2 % missed
    # accelerometer: x 0.003 g, z ten times noisier (thesis 3.2.3)
    assert 0.002 < np.std(thesis["accelX"]) < 0.004
    assert 0.02 < np.std(thesis["accelZ"]) < 0.04
    # wall IR: the apparent distance wanders slowly (10 s), it does not flicker tick to tick
    near = wall_world(StartPose(1.0 - BODY_RADIUS - 0.1, 0.0, 0.0))
    clean_signal = int(inputs(near, "clean")["wallSignal"][0])
    noisy = inputs(near, "thesis", seconds=120.0)["wallSignal"].astype(float)
    assert noisy.std() > 50 and noisy.min() < clean_signal < noisy.max()
    assert np.abs(np.diff(noisy)).mean() < 0.1 * noisy.std()


def test_wall_range_process_is_correlated_and_seeded_per_robot() -> None:
    a = FaultProfile(name="t", wall_range_sd=0.25, wall_range_time=10.0).wall_correlation(0.015)
    assert math.isclose(a, math.exp(-0.0015))
    assert FaultProfile(name="t", wall_range_sd=0.25).wall_correlation(0.015) == 0.0
    # a robot's stream depends only on its seed, not on the batch
    one, two = NoiseSource([5], enabled=True, wall_corr=a), NoiseSource([3, 5], enabled=True, wall_corr=a)
    blocks = []
    for _ in range(200):
        assert np.array_equal(one.block[0], two.block[1])
        blocks.append(one.block[0, :, 3].copy())
        one.refill()
        two.refill()
    x = np.concatenate(blocks)
    assert len(x) == 200 * BLOCK
    # unit variance, lag-one correlation a (so tick-to-tick steps have sd sqrt(2(1 - a)) = 0.055)
    assert 0.5 < x.std() < 1.5
    assert 0.04 < np.diff(x).std() < 0.07
    # without correlation the channel is the raw standard normal of before
    white = NoiseSource([5], enabled=True)
    rng = np.random.default_rng(np.random.SeedSequence([5, 0xFA]))
    assert np.array_equal(white.block[0, :, 3], rng.standard_normal((BLOCK, 4))[:, 3])


def test_bounce_mission_in_the_thesis_world_never_enters_obstacles() -> None:
    world = load_world("nhc1")
    res = run_missions(world, BounceController(2), seeds=[1, 2], faults="thesis", max_time=300.0, record=True)
    scene = compile_scene(world, SimConfig())
    segs = scene.segments[(scene.segments[:, 0] == 0) & (scene.segments[:, 5].astype(int) & COLLIDE > 0)]
    for r in res:
        assert r.outcome == "timeout" and r.collisions > 0 and r.distance > 20
        floor = r.trace.pose[r.trace.pose[:, 4] == 0, :2][::5]
        a, b = segs[:, 1:3], segs[:, 3:5]
        ab = b - a
        t = np.clip(np.einsum("tmk,mk->tm", floor[:, None, :] - a, ab) / np.einsum("mk,mk->m", ab, ab), 0, 1)
        gap = np.linalg.norm(floor[:, None, :] - (a + t[..., None] * ab), axis=2)
        assert gap.min() >= BODY_RADIUS - 1e-6
