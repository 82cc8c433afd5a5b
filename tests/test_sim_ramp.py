"""Ramps: tilt in the accelerometer, entering across the low end, drops at the edges, and the
collision deceleration that reads as tilt (thesis 4.3)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from test_sim_support import RAMP_LENGTH, RAMP_WIDTH, TILT, drive, ramp_point, ramp_world, script, wall_world

from sim.config import SimConfig
from sim.interface import PHASE_SEARCH
from sim.mission import run_missions
from sim.robot import BODY_RADIUS
from sim.world.model import StartPose


def run(world, ctl, *, seconds, **kw):  # type: ignore[no-untyped-def]
    return run_missions(world, ctl, seeds=[0], max_time=seconds, record=True, **kw)[0]


@pytest.mark.parametrize("heading_deg", [0, 37, 90, 145, 180, 260, -30])
def test_accelerometer_on_the_ramp_shows_sin2_of_the_tilt_whatever_the_heading(heading_deg: float) -> None:
    # floor heading h -> face heading: uphill component cos h·cos θ, across sin h
    x, y = ramp_point(1.0, 0.0)
    res = run(ramp_world(StartPose(x, y, math.radians(heading_deg))), script(drive(0)), seconds=0.045)
    rec = res.trace.inputs[0]
    assert res.trace.pose[0, 4] == 1  # on the ramp
    assert rec["accelX"] ** 2 + rec["accelY"] ** 2 == pytest.approx(math.sin(TILT) ** 2, abs=1e-12)
    assert rec["accelZ"] == pytest.approx(math.cos(TILT), abs=1e-12)
    assert math.sin(TILT) ** 2 == pytest.approx(0.0375, abs=5e-4)  # SPEC §3: the CyberSim ramp


def test_driving_up_across_the_low_end_and_the_front_cliffs_at_the_top_edge() -> None:
    class UntilTop:
        n = 1

        def __init__(self) -> None:
            self.stopped = False

        def step(self, inputs, active):  # type: ignore[no-untyped-def]
            self.stopped = self.stopped or bool(inputs["cliffFrontLeft"][0] or inputs["cliffFrontRight"][0])
            v = 0 if self.stopped else 100
            return np.array([v], np.int16), np.array([v], np.int16)

        def phases(self) -> np.ndarray:
            return np.array([PHASE_SEARCH], np.int8)

        def states(self) -> list[str]:
            return ["stop" if self.stopped else "up"]

        def fired(self) -> list[str]:
            return [""]

    res = run(ramp_world(), UntilTop(), seconds=40.0)
    tr = res.trace
    assert res.outcome == "timeout"  # it stopped at the edge and did not fall
    first = int(np.argmax(tr.inputs["cliffFrontLeft"] | tr.inputs["cliffFrontRight"]))
    rec = tr.inputs[first]
    assert rec["cliffFrontLeft"] == rec["cliffFrontRight"] == 1
    assert rec["cliffLeft"] == rec["cliffRight"] == 0  # the side sensors are only 7 cm ahead
    assert rec["cliffFrontLeftSignal"] == 0
    # the front sensors are 0.15 m ahead: they pass the top edge when the centre is 0.15 m below it
    top_height = RAMP_LENGTH * math.sin(TILT)
    z = tr.pose[first, 2]
    assert (top_height - z) / math.sin(TILT) == pytest.approx(0.15, abs=0.002)
    # before that, on the ramp the whole way: entered across the low end, tilt shown
    on_ramp = tr.pose[:, 4] == 1
    assert on_ramp[first] and not on_ramp[0]
    climbing = on_ramp & (np.arange(len(tr)) <= first)  # (braking at the top reads less)
    tilt = tr.inputs["accelX"][climbing] ** 2 + tr.inputs["accelY"][climbing] ** 2
    assert np.all(tilt >= 0.02)


def test_driving_off_the_top_edge_falls() -> None:
    res = run(ramp_world(), script(drive(200)), seconds=60.0)
    assert res.outcome == "fell"
    # the centre went over the top edge: 0.5 m to the foot + 2 m of slope at 0.2 m/s, plus the time lost
    # accelerating: v / (2a) (0.2 s at 0.5 m/s²)
    lost = 0.2 / (2 * SimConfig().wheel_accel)
    assert res.mission_time == pytest.approx((0.5 + RAMP_LENGTH) / 0.2 + lost, abs=0.02)


def test_wheel_drop_and_fall_off_the_side() -> None:
    # on the ramp heading across it (floor heading +90°): the caster leaves first, then the centre
    x, y = ramp_point(1.0, 0.0)
    res = run(ramp_world(StartPose(x, y, math.pi / 2)), script(drive(100)), seconds=30.0)
    tr = res.trace
    assert res.outcome == "fell"
    caster = np.nonzero(tr.inputs["wheeldropCaster"])[0]
    assert caster.size > 0
    # the caster (0.13 m ahead) leaves at v = W, the centre 0.13 m later: ~1.3 s at 100 mm/s
    assert res.mission_time - tr.time[caster[0]] == pytest.approx(0.13 / 0.1, abs=0.1)
    # a wheel over the side edge while the centre stays on: only that wheel drops
    x, y = ramp_point(1.0, RAMP_WIDTH / 2 - 0.05)
    side = run(ramp_world(StartPose(x, y, 0.0)), script(drive(0)), seconds=0.03)
    rec = side.trace.inputs[0]
    assert (rec["wheeldropLeft"], rec["wheeldropRight"], rec["wheeldropCaster"]) == (1, 0, 0)
    assert rec["cliffLeft"] == 1 and rec["cliffRight"] == 0
    assert side.outcome == "timeout"


def test_raised_side_edge_is_a_wall_for_a_floor_robot() -> None:
    # approach the ramp's side 1.5 m up the slope (edge 0.29 m high) from the floor
    x, _ = ramp_point(1.5, 0.0)
    res = run(ramp_world(StartPose(x, -1.5, math.pi / 2)), script(drive(150)), seconds=10.0)
    tr = res.trace
    assert np.all(tr.pose[:, 4] == 0)
    assert tr.pose[-1, 1] == pytest.approx(-RAMP_WIDTH / 2 - BODY_RADIUS, abs=1e-9)
    assert tr.inputs[-1]["bumpLeft"] == tr.inputs[-1]["bumpRight"] == 1
    assert res.collisions == 1


def test_the_foot_of_the_ramp_lights_the_wall_sensor_before_the_robot_mounts_it() -> None:
    res = run(ramp_world(StartPose(0.3, 0.0, 0.0)), script(drive(50)), seconds=20.0)
    tr = res.trace
    lit = np.nonzero(tr.inputs["wall"])[0]
    mount = int(np.argmax(tr.pose[:, 4] == 1))
    assert lit.size and lit[0] < mount
    # still lit, and below the 500 "obstacle" threshold, when the tilt first shows
    assert tr.inputs["wall"][mount] == 1 and tr.inputs["wallSignal"][mount] < 500
    assert tr.inputs["accelX"][mount] ** 2 >= 0.02


@pytest.mark.parametrize(("speed", "reads_as_tilt"), [(50, True), (40, False), (20, False)])
def test_collision_deceleration_reads_as_tilt_only_at_50_mm_s(speed: int, reads_as_tilt: bool) -> None:
    # thesis 4.3: Test for Hill runs at half the drive speed; 100 mm/s -> 50 hits the wall and the
    # 30 ms stop (1.67 m/s² = 0.17 g, 0.029 g²) reads as tilt; 40 -> 20 and 80 -> 40 (0.0185) do not
    world = wall_world(StartPose(0.6, 0.0, 0.0))
    ctl = script((2.0, 2 * speed, 2 * speed, 0), drive(speed))  # slow down from the drive speed first
    res = run(world, ctl, seconds=12.0)
    a2 = res.trace.inputs["accelX"] ** 2 + res.trace.inputs["accelY"] ** 2
    assert res.collisions == 1
    expected = (speed / 1000 / 0.03 / 9.80665) ** 2
    hit = int(np.argmax(res.trace.pose[:, 0] >= 1.0 - BODY_RADIUS - 1e-9))
    # 30 ms = two 15 ms samples show the stop, then nothing
    assert a2[hit] == pytest.approx(expected, rel=1e-6) and a2[hit + 1] == pytest.approx(expected, rel=1e-6)
    assert a2[hit + 2:].max() == 0.0
    assert bool(a2.max() >= 0.02) is reads_as_tilt
    # the slowdown from twice the speed (the wheel acceleration limit: 0.0026 g² at 0.5 m/s²) never
    # reads as tilt
    assert a2[:hit].max() == pytest.approx((SimConfig().wheel_accel / 9.80665) ** 2, rel=1e-6)


def test_a_box_lying_on_the_ramp_blocks_a_robot_on_the_ramp() -> None:
    from sim.world.model import Box, World

    base = ramp_world()
    face = base.ramps()[0]
    centre = face.point(1.4, RAMP_WIDTH / 2) + 0.1 * np.asarray(face.normal)
    block = Box("support", tuple(float(c) for c in centre), (0.0, 1.0, 0.0), -TILT, (0.3, 0.3, 0.2))
    world = World(name="ramp+box", arena=base.arena, start=StartPose(*ramp_point(0.6, 0.0), 0.0),
                  boxes=(*base.boxes, block))
    res = run(world, script(drive(100)), seconds=15.0)
    tr = res.trace
    assert res.outcome == "timeout" and res.collisions == 1
    assert np.all(tr.pose[:, 4] == 1)
    assert tr.inputs[-1]["bumpLeft"] == tr.inputs[-1]["bumpRight"] == 1
    # stopped with the body touching the box's low face at u = 1.4 - 0.15
    z = tr.pose[-1, 2]
    assert z / math.sin(TILT) == pytest.approx(1.4 - 0.15 - BODY_RADIUS, abs=1e-6)


@pytest.mark.parametrize("u", [0.03, 0.10])
def test_a_robot_steps_down_a_board_side_no_higher_than_fall_depth(u: float) -> None:
    # heading across the board near its low end: the side edge there is u·sin θ high (0.6 / 1.9 cm).
    # The centre passes the edge, the robot straddles it with its wheels on the floor and drives straight
    # on until its body clears the board, then it is on the floor - no fall, no pivot, no teleport.
    # (Before: the wheel past the edge read the board's plane extended over the floor, spun free, the
    # robot pivoted up the slope and `fell` once the edge there passed 1.5 cm.)
    x, y = ramp_point(u, 0.0)
    res = run(ramp_world(StartPose(x, y, math.pi / 2)), script(drive(100)), seconds=12.0)
    tr = res.trace
    assert res.outcome == "timeout"
    assert tr.pose[-1, 4] == 0 and tr.pose[-1, 2] == 0.0  # on the floor
    assert np.all(np.abs(tr.pose[:, 3] - math.pi / 2) < 1e-9)  # straight across, never turned
    assert tr.pose[:, 2].max() <= u * math.sin(TILT) + 1e-9  # never climbed toward a higher edge
    step = np.hypot(np.diff(tr.pose[:, 0]), np.diff(tr.pose[:, 1]))
    assert step.max() <= 0.1 * 0.015 + 1e-9  # no jump onto the floor
    # it left the board once its body cleared the board's side where that is a floor wall (higher than
    # the body clearance): about a body radius past the side
    first = int(np.argmax(tr.pose[:, 4] == 0))
    assert 0.9 * BODY_RADIUS < tr.pose[first, 1] - RAMP_WIDTH / 2 < BODY_RADIUS + 0.002


def test_a_side_edge_higher_than_fall_depth_is_a_fall() -> None:
    x, y = ramp_point(0.10, 0.0)  # edge 1.9 cm high where the centre leaves
    start = StartPose(x, y, math.pi / 2)
    assert run(ramp_world(start), script(drive(100)), seconds=12.0).outcome == "timeout"
    low = run(ramp_world(start), script(drive(100)), seconds=12.0, config=SimConfig(fall_depth=0.015))
    assert low.outcome == "fell" and low.trace.pose[-1, 1] == pytest.approx(RAMP_WIDTH / 2, abs=0.002)
    x, y = ramp_point(0.12, 0.0)  # 2.3 cm
    high = run(ramp_world(StartPose(x, y, math.pi / 2)), script(drive(100)), seconds=12.0)
    assert high.outcome == "fell" and high.trace.pose[-1, 2] == pytest.approx(0.12 * math.sin(TILT), abs=1e-3)
