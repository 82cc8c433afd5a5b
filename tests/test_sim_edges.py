"""Holes of the simulator and referee that decided outcomes (issue 9 items 2-5): a ramp robot and the
floor solids beside its board, leaving the ramp next to its raised side edges, a climb that leaves the
ramp, the top reached during the search, and a drive wheel over a drop."""

from __future__ import annotations

import math

import numpy as np
import pytest
from sim_geometry import max_step_excess, overlaps
from test_sim_support import RAMP_WIDTH, TILT, drive, ramp_box, ramp_point, script

from sim.controllers import create_controller
from sim.interface import PHASE_CLIMB, PHASE_DONE, PHASE_SEARCH
from sim.mission import run_missions, start_jitter
from sim.robot import BODY_RADIUS, WHEEL_TRACK
from sim.world.builtin import load_world
from sim.world.model import Solid, StartPose, World

S, C, D = PHASE_SEARCH, PHASE_CLIMB, PHASE_DONE


def run(world, ctl, *, seconds, **kw):  # type: ignore[no-untyped-def]
    return run_missions(world, ctl, seeds=[0], max_time=seconds, record=True, **kw)[0]


def ramp_with_block(height: float, start: StartPose) -> World:
    """The test ramp (foot at x = 1, rising along +x, |y| <= 0.75) and a block standing on the floor
    across its left side edge low down: x 1.3 ... 1.6 (board 6-12 cm up), y 0.6 ... 1.2."""
    block = Solid(name="block", footprint=((1.3, 0.6), (1.6, 0.6), (1.6, 1.2), (1.3, 1.2)), height=height)
    return World(name="ramp+block", arena=(-5.0, -5.0, 5.0, 5.0), start=start, boxes=(ramp_box(),),
                 solids=(block,))


def test_a_floor_solid_taller_than_the_board_blocks_a_ramp_robot_and_a_lower_one_does_not() -> None:
    # on the board 0.45 m up the slope (x 1.44), heading across it to the left, into the block
    x, y = ramp_point(0.45, 0.0)
    start = StartPose(x, y, math.pi / 2)
    tall = ramp_with_block(0.3, start)
    res = run(tall, script(drive(100)), seconds=8.0)
    tr = res.trace
    assert np.all(tr.pose[:, 4] == 1)  # it stays on the board
    assert overlaps(tr, tall) == []
    assert res.collisions == 1 and tr.inputs[-1]["bumpLeft"] == tr.inputs[-1]["bumpRight"] == 1
    assert tr.pose[-1, 1] == pytest.approx(0.6 - BODY_RADIUS, abs=1e-6)  # stopped by the block's face
    # a block 5 cm high lies under the board there (8.7 cm up): the robot drives on, over the side edge
    low = ramp_with_block(0.05, start)
    res = run(low, script(drive(100)), seconds=8.0)
    assert res.collisions == 0 and res.outcome == "fell" and overlaps(res.trace, low) == []


def test_leaving_the_ramp_beside_its_raised_side_edge_does_not_teleport() -> None:
    # coming down the board with its right wheel 5 mm from the side edge: at the foot the body (4 cm over
    # the edge) still overlaps the raised edge, a floor wall from 1.5 cm up; it stays on the face's
    # extended plane until it is clear, then steps down
    x, y = ramp_point(0.4, RAMP_WIDTH / 2 - WHEEL_TRACK / 2 - 0.005)
    res = run(World(name="ramp", arena=(-5.0, -5.0, 5.0, 5.0), start=StartPose(x, y, math.pi),
                    boxes=(ramp_box(),)), script(drive(100)), seconds=8.0)
    tr = res.trace
    assert tr.pose[0, 4] == 1 and tr.pose[-1, 4] == 0
    assert max_step_excess(tr) <= 1e-6  # never faster than the wheels (0.1 m/s x 15 ms)
    assert np.all(tr.pose[:, 2] >= 0.0)
    assert res.collisions == 0 and tr.pose[-1, 1] == pytest.approx(y, abs=1e-6)  # straight on, no push


def test_nhc1_seed_2_never_inside_a_solid_nor_faster_than_its_wheels() -> None:
    """The issue's case (nhc1, thesis faults, start jitter, seed 2): the centre ended inside block-3,
    which reaches into the low part of the board (387 ticks of overlap and a 3.5 cm jump before)."""
    world = load_world("nhc1")
    pose = start_jitter(world, seed=2, position_sd=0.02, heading_sd=math.radians(2.0))
    res = run_missions(world, create_controller("c", n=1), seeds=[2], faults="thesis", max_time=7200.0,
                       start_poses=[pose], record=True)[0]
    assert res.trace is not None and res.outcome != "timeout"
    assert np.any(res.trace.pose[:, 4] == 1)
    assert overlaps(res.trace, world) == []
    assert max_step_excess(res.trace) <= 1e-6


def test_a_climb_that_leaves_the_ramp_fails_at_once() -> None:
    world = World(name="ramp", arena=(-5.0, -5.0, 5.0, 5.0), start=StartPose(0.5, 0.0, 0.0),
                  boxes=(ramp_box(),))
    # onto the board (climb begins 0.5 m up), then backwards off its foot; Done would follow much later
    ctl = script((5.0, 200, 200, S), (1.0, 0, 0, C), (30.0, -200, -200, C), (1.0, 0, 0, D))
    res = run(world, ctl, seconds=60.0)
    tr = res.trace
    assert res.outcome == "climb_failed"
    # it ended on the tick its centre left the board (the last recorded tick is the one before)
    assert res.mission_time == pytest.approx(tr.time[-1] + 0.015) and tr.pose[-1, 4] == 1
    assert tr.pose[-1, 0] == pytest.approx(1.0, abs=0.01) and res.mission_time < 10.0


def test_the_top_counts_only_in_the_climb_phase() -> None:
    world = World(name="ramp", arena=(-5.0, -5.0, 5.0, 5.0), start=StartPose(0.5, 0.0, 0.0),
                  boxes=(ramp_box(),))
    # the search drives up into the top zone (1.85 m of the 2 m slope) and backs out of it (0.3 m), then
    # the climb starts and the robot backs down: the climb never reached the top itself
    up = (0.5 + 1.85) / 0.2
    ctl = script((up, 200, 200, S), (1.5, -200, -200, S), (1.0, 0, 0, C), (up, -200, -200, C), (1.0, 0, 0, D))
    assert run(world, ctl, seconds=60.0).outcome == "climb_failed"
    # the same drive with the climb begun at the foot: success
    ctl = script((4.0, 200, 200, S), (up - 4.0, 200, 200, C), (1.0, 0, 0, C), (up + 0.5, -200, -200, C),
                 (1.0, 0, 0, D))
    assert run(world, ctl, seconds=60.0).outcome == "success"


def test_a_drive_wheel_over_a_drop_has_no_traction() -> None:
    # heading up the slope 5 cm from the left side edge: the left wheel (0.12 m left) hangs over the
    # drop (board 19 cm up there), the centre is on the board
    x, y = ramp_point(1.0, RAMP_WIDTH / 2 - 0.05)
    world = World(name="ramp", arena=(-5.0, -5.0, 5.0, 5.0), start=StartPose(x, y, 0.0), boxes=(ramp_box(),))
    res = run(world, script(drive(100)), seconds=0.3)
    tr = res.trace
    assert np.all(tr.inputs["wheeldropLeft"] == 1) and np.all(tr.inputs["wheeldropRight"] == 0)
    # only the right wheel drives: the robot pivots about the hanging left wheel (it turns left), the
    # left wheel's point stays where it was; 100 mm/s on both wheels would have gone straight
    heading = np.unwrap(tr.pose[:, 3])
    travelled = tr.inputs["angle"].astype(float).sum()
    assert heading[-1] - heading[0] > 0.0 and travelled > 0
    wheel = tr.pose[:, :2] + WHEEL_TRACK / 2 * np.stack([-np.sin(tr.pose[:, 3]), np.cos(tr.pose[:, 3])], 1)
    wheel_x = (wheel[:, 0] - 1.0) / math.cos(TILT)  # floor x -> slope u of the (extended) face plane
    assert np.ptp(wheel_x) < 1e-3 and np.ptp(wheel[:, 1]) < 1e-3
    assert res.outcome == "timeout"  # its centre is still over the board: it hangs, it does not tip


@pytest.mark.parametrize("name", ["nhc1", "nhc3"])
def test_the_low_end_is_where_the_cross_tilted_board_meets_the_floor(name: str) -> None:
    """Issue 9 item 8: NHC1/3's board is also tilted 1.2 deg across; a low end square to the slope had
    a step of up to 1.6 cm at one corner (above max_step), the board 1.6 cm under the floor at the other."""
    from sim.config import SimConfig
    from sim.kinematics import entry_u, plane_height
    from sim.scene import R_WID, compile_scene

    ramp = compile_scene(load_world(name), SimConfig()).ramps[0]
    for v in (0.0, ramp[R_WID] / 2, ramp[R_WID]):
        assert abs(plane_height(ramp, entry_u(ramp, v), v)) < 1e-9
    across = abs(plane_height(ramp, entry_u(ramp, ramp[R_WID] / 2), 0.0))
    assert 0.015 < across < 0.017  # what the square line had at its corners
