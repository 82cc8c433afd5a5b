"""Kinematics, odometry and contacts against hand-computed values."""

from __future__ import annotations

import math

import numpy as np
import pytest
from test_sim_support import drive, open_world, script, wall_world

from sim.config import SimConfig
from sim.mission import run_missions
from sim.robot import BODY_RADIUS, WHEEL_TRACK, wall_ray_body_exit
from sim.world.model import StartPose

#: the wheel acceleration limit every hand computation below uses (SimConfig default, m/s²)
A = SimConfig().wheel_accel


def run(world, ctl, *, seconds, config=None):  # type: ignore[no-untyped-def]
    return run_missions(world, ctl, seeds=[0], config=config, max_time=seconds, record=True)[0]


def test_straight_drive_distance_includes_the_acceleration_ramp() -> None:
    # 333 ticks of 15 ms = 4.995 s at 200 mm/s, minus the ramp: v²/(2a) (0.04 m at 0.5 m/s²)
    res = run(open_world(), script(drive(200)), seconds=333 * 0.015)
    ramp = 0.2**2 / (2 * A)
    expected = 0.2 * 4.995 - ramp
    assert res.outcome == "timeout"
    assert res.distance == pytest.approx(expected, abs=1e-9)
    final = res.trace.inputs[-1]
    # the trace's last row is the inputs of tick 332; its odometry sums the displacements so far
    assert res.trace.pose[-1, 0] == pytest.approx(0.2 * 4.98 - ramp, abs=1e-9)
    travelled_mm = round(1000 * (0.2 * 4.98 - ramp))
    assert int(res.trace.inputs["distance"].sum()) == final["netDistance"] == travelled_mm


def test_turn_in_place_angle() -> None:
    # wheels ∓100 mm/s for 3 s: angle = 2 v t / 0.24 minus the ramp 2 (v² / 2a) / 0.24
    config = SimConfig(dt=0.01)
    res = run(open_world(), script((1e9, -100, 100, 0), dt=0.01), seconds=3.0, config=config)
    rows = res.trace
    heading = rows.pose[-1, 3]  # pose of tick 299 = after 2.99 s
    expected = (2 * 0.1 * 2.99 - 2 * 0.1**2 / (2 * A)) / WHEEL_TRACK
    assert math.remainder(heading - expected, 2 * math.pi) == pytest.approx(0.0, abs=1e-9)
    assert rows.pose[-1, 0] == pytest.approx(0.0, abs=1e-12)
    assert res.distance == pytest.approx(0.0, abs=1e-12)


@pytest.mark.parametrize(("mode", "net_distance", "net_angle"), [("thesis", 800, 286 - 360), ("lab", 0, 286)])
def test_odometry_conventions(mode: str, net_distance: int, net_angle: int) -> None:
    # dt = 10 ms: the 1 m/s² ramps to 200 mm/s take exactly 20 ticks. forward 2 s + stop: 0.4 m,
    # back 2 s + stop: -0.4 m, turn ±100 mm/s 6 s + stop: 2·0.1·6 / 0.24 = 5 rad = 286.48°
    config = SimConfig(dt=0.01, odometry=mode)
    ctl = script((2, 200, 200, 0), (1, 0, 0, 0), (2, -200, -200, 0), (1, 0, 0, 0), (6, -100, 100, 0),
                 (1.5, 0, 0, 0), dt=0.01)
    res = run(open_world(), ctl, seconds=13.5, config=config)
    last = res.trace.inputs[-1]
    assert last["netDistance"] == net_distance
    assert last["netAngle"] == net_angle
    assert int(res.trace.inputs["angle"].sum()) == 286  # rounding carry: per-tick ints sum exactly
    assert res.distance == pytest.approx(0.8, abs=1e-9)
    assert res.trace.pose[-1, 3] == pytest.approx(math.remainder(5.0, 2 * math.pi), abs=1e-9)


def test_no_penetration_when_driving_into_a_wall() -> None:
    res = run(wall_world(), script(drive(300)), seconds=10.0)
    x = res.trace.pose[:, 0]
    assert x.max() <= 1.0 - BODY_RADIUS + 1e-9
    assert x[-1] == pytest.approx(1.0 - BODY_RADIUS, abs=1e-9)
    assert res.collisions == 1
    last = res.trace.inputs[-1]
    assert last["bumpLeft"] == 1 and last["bumpRight"] == 1
    # pressed against the wall the wheels still turn, but the odometer counts only real motion
    assert last["netDistance"] == round(1000 * (1.0 - BODY_RADIUS))


@pytest.mark.parametrize(("heading_deg", "left", "right"), [(-45, 1, 0), (45, 0, 1), (0, 1, 1), (10, 1, 1)])
def test_bumper_side_from_the_contact_direction(heading_deg: float, left: int, right: int) -> None:
    # heading 45° (up-right) into the wall x = 1: the contact is 45° to the robot's right
    world = wall_world(StartPose(0.5, 0.0, math.radians(heading_deg)))
    res = run(world, script(drive(100)), seconds=6.0)
    last = res.trace.inputs[-1]
    assert (last["bumpLeft"], last["bumpRight"]) == (left, right)
    # sliding along the wall: y keeps changing at v·sin(heading) while x stays at the wall
    assert res.trace.pose[-1, 0] == pytest.approx(1.0 - BODY_RADIUS, abs=1e-9)


def test_wall_signal_curve_against_a_wall_ahead() -> None:
    # wallSignal = 4095 (k / (k + g))², k = 0.075, g = distance along the ray beyond the body rim:
    # a wall straight ahead at bumper gap b is met √2 (0.165 + b) from the mount
    for gap, roughly in ((0.0, 1668), (0.07, 490), (0.19, 150), (3.0, 0)):
        world = wall_world(StartPose(1.0 - BODY_RADIUS - gap, 0.0, 0.0))
        res = run(world, script(drive(0)), seconds=0.03)
        g = math.sqrt(2) * (BODY_RADIUS + gap) - wall_ray_body_exit()
        expected = round(4095 * (0.075 / (0.075 + g)) ** 2) if g + wall_ray_body_exit() <= 4.0 else 0
        assert abs(int(res.trace.inputs[0]["wallSignal"]) - expected) <= 1
        assert abs(expected - roughly) <= 10
    close = run(wall_world(StartPose(1.0 - BODY_RADIUS - 0.15, 0, 0)), script(drive(0)), seconds=0.03)
    far = run(wall_world(StartPose(1.0 - BODY_RADIUS - 0.30, 0, 0)), script(drive(0)), seconds=0.03)
    assert close.trace.inputs[0]["wall"] == 1 and far.trace.inputs[0]["wall"] == 0


def test_play_button_is_held_for_the_first_ticks() -> None:
    res = run(open_world(), script(drive(0)), seconds=0.3, config=SimConfig(advance_presses=(0.15,)))
    play = res.trace.inputs["play"]
    advance = res.trace.inputs["advance"]
    assert play[:5].tolist() == [1] * 5 and play[5:].sum() == 0
    assert np.nonzero(advance)[0].tolist() == [10, 11, 12, 13, 14]
