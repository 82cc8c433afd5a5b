"""Worlds with a hill and a decoy ramp (issue 11 item 3): the referee's rules on scripted controllers, a
controller that goes back from its climb machine to the search (sismic and generated C report the same
phases), and the thesis controller driven onto a decoy in closed loop."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation
from test_sim_support import RAMP_LENGTH, TILT, ramp_box, script

from generator.build import build
from generator.controller import CController
from generator.generate import generate
from runtime.sismic_controller import SismicController
from sim.interface import PHASE_CLIMB, PHASE_DONE, PHASE_SEARCH, empty_inputs
from sim.mission import run_missions
from sim.world.model import Box, Solid, StartPose, World

S, C, D = PHASE_SEARCH, PHASE_CLIMB, PHASE_DONE
BACK_TO_SEARCH = Path(__file__).parent / "fixtures" / "charts" / "back_to_search.yaml"
#: the decoy's high end (x) abuts a 0.6 m block; the board's top edge is 0.39 m up
DECOY_TOP_X = 1.0 + RAMP_LENGTH * math.cos(TILT)


ORIGIN = StartPose(0.0, 0.0, 0.0)


def decoy_world(start: StartPose = ORIGIN) -> World:
    """The decoy rises along +x from x = 1 (the simulator tests' ramp) and ends against a backstop; the
    hill is its mirror image, rising along -x from x = -1 to a free top edge (a drop) at x = -2.96."""
    decoy = replace(ramp_box(), name="decoy", hill=False)
    stop = Solid("backstop", ((DECOY_TOP_X, -1.0), (DECOY_TOP_X + 0.4, -1.0), (DECOY_TOP_X + 0.4, 1.0),
                              (DECOY_TOP_X, 1.0)), 0.6)
    tilt = Rotation.from_rotvec(np.asarray(decoy.axis) * decoy.angle)
    rot = Rotation.from_rotvec([0.0, 0.0, math.pi]) * tilt
    rotvec = rot.as_rotvec()
    angle = float(np.linalg.norm(rotvec))
    hill = Box("hill", (-decoy.position[0], -decoy.position[1], decoy.position[2]),
               (float(rotvec[0] / angle), float(rotvec[1] / angle), float(rotvec[2] / angle)), angle,
               decoy.size, "ramp", hill=True)
    return World("decoy", (-5.0, -5.0, 5.0, 5.0), start, solids=(stop,), boxes=(hill, decoy))


def one(*segments: tuple[float, int, int, int], seconds: float = 120.0):  # type: ignore[no-untyped-def]
    return run_missions(decoy_world(), script(*segments), seeds=[0], max_time=seconds, record=True)[0]


#: onto the decoy (foot at x = 1) and 0.36 m up it, then the climb phase
ONTO_DECOY = ((7.0, 200, 200, S), (1.0, 0, 0, C))
#: up the decoy into its backstop (the bumper meets it 0.165 m short of the top edge), then down to the floor
UP_AND_BACK = ((8.0, 200, 200, C), (1.0, 0, 0, C), (14.0, -200, -200, C))


def test_the_geometry_hill_and_decoy() -> None:
    hill, decoy = decoy_world().ramps()
    assert (hill.name, hill.hill, decoy.name, decoy.hill) == ("hill", True, "decoy", False)
    assert hill.top_height == pytest.approx(decoy.top_height) == pytest.approx(RAMP_LENGTH * math.sin(TILT))
    assert hill.foot()[0] == pytest.approx(-1.0) and decoy.foot()[0] == pytest.approx(1.0)


def test_leaving_a_decoy_in_the_climb_is_no_failure_and_the_hill_after_it_is_a_success() -> None:
    res = one(*ONTO_DECOY, *UP_AND_BACK, (1.0, 0, 0, S),
              # back in the search: reverse onto the hill, climb it backwards into the top zone, down, Done
              (7.0, -200, -200, S), (1.0, 0, 0, C), (7.5, -200, -200, C), (1.0, 0, 0, C), (11.0, 200, 200, C),
              (1.0, 0, 0, D))
    assert res.outcome == "success"
    pose, phase = np.asarray(res.trace.pose), np.asarray(res.trace.phase)
    # the trace: up the decoy into the backstop (one collision), its top zone reached but not counted
    stop = int(np.argmax(pose[:, 0]))
    assert pose[stop, 0] == pytest.approx(DECOY_TOP_X - 0.165 * math.cos(TILT), abs=0.01)
    assert res.collisions == 1
    assert pose[stop, 4] == 2 and phase[stop] == C
    # back on the floor in the climb phase (no climb_failed), then searching again, then up the hill
    floor_climb = np.flatnonzero((pose[:, 4] == 0) & (phase == C) & (pose[:, 0] > 0))
    assert len(floor_climb) > 100 and (phase[floor_climb[-1]:] == S).any()
    assert pose[:, 0].min() < -1.0 - 1.8 * math.cos(TILT)  # within 0.2 m of the hill's top edge
    assert res.search_time == pytest.approx(round(7.0 / 0.015) * 0.015)  # the first climb: on the decoy


def test_done_after_a_decoy_is_a_wrong_hill() -> None:
    assert one(*ONTO_DECOY, *UP_AND_BACK, (1.0, 0, 0, D)).outcome == "wrong_hill"
    # Done against the backstop, still on the decoy: the controller took the dead end for the hill
    assert one(*ONTO_DECOY, (8.0, 200, 200, C), (1.0, 0, 0, D)).outcome == "wrong_hill"


def test_leaving_the_hill_after_a_decoy_is_a_failed_climb() -> None:
    res = one(*ONTO_DECOY, *UP_AND_BACK, (1.0, 0, 0, S), (7.0, -200, -200, S), (1.0, 0, 0, C),
              (6.0, 200, 200, C), (5.0, 0, 0, C))
    assert res.outcome == "climb_failed"
    pose = np.asarray(res.trace.pose)
    # it ended the moment it left the hill: the last pose recorded (before that tick's motion) is at its foot
    assert pose[-1, 4] == 1 and pose[-1, 0] == pytest.approx(-1.0, abs=0.01)


def test_climbing_again_on_the_floor_after_a_decoy_is_a_false_hill() -> None:
    res = one(*ONTO_DECOY, *UP_AND_BACK, (1.0, 0, 0, S), (2.0, 0, 0, C))
    assert res.outcome == "false_hill"
    assert res.mission_time == pytest.approx(round((7 + 1 + 8 + 1 + 14 + 1) / 0.015) * 0.015, abs=0.02)


def test_driving_off_a_decoys_side_is_a_fall() -> None:
    # onto the decoy, a quarter turn to the left on the spot, then straight off its side edge (0.75 m)
    res = one(*ONTO_DECOY, (1.885, -100, 100, C), (8.0, 200, 200, C))
    assert res.outcome == "fell"
    assert np.asarray(res.trace.pose)[-1, 4] == 2  # it fell from the decoy


def _phase_inputs(n: int) -> list[np.ndarray]:
    """Inputs of the back-to-search chart: tilted (climb), a bump (back to search), tilted again, a press
    of play while climbing (paused: the phase stays), released, then level until Done."""
    out = []
    plan = ([("accelX", 0.0)] * 3 + [("accelX", 0.2)] * 3 + [("bumpLeft", 1)] + [("accelX", 0.0)] * 3
            + [("accelX", 0.2)] * 2 + [("play", 1)] * 2 + [("accelX", 0.2)] * 2 + [("accelX", 0.0)] * 25)
    for name, value in plan:
        rec = empty_inputs(n)
        rec[name] = value
        out.append(rec)
    return out


def test_a_chart_may_go_back_from_climb_to_search_in_sismic_and_c(tmp_path: Path) -> None:
    generate(BACK_TO_SEARCH, tmp_path / "src")
    cee = CController(1, library=build(tmp_path / "src", cache_dir=tmp_path / "cache"))
    sismic = SismicController(1, chart=BACK_TO_SEARCH)
    phases = []
    for rec in _phase_inputs(1):
        everyone = np.ones(1, dtype=bool)
        wheels_s, wheels_c = sismic.step(rec, everyone), cee.step(rec, everyone)
        assert sismic.states() == cee.states() and np.array_equal(wheels_s[0], wheels_c[0])
        assert np.array_equal(sismic.phases(), cee.phases()), sismic.states()
        phases.append(int(sismic.phases()[0]))
    runs = [p for i, p in enumerate(phases) if i == 0 or phases[i - 1] != p]
    # search, climb, search again after the bump, climb, (paused: still climb), done
    assert runs == [S, C, S, C, D]
    assert phases[13:15] == [C, C]  # the pause (play held) keeps the phase


def test_the_thesis_controller_is_caught_by_a_decoy() -> None:
    # closed loop (sismic, clean sensors): the wall sensor sees the decoy's foot 1 m ahead, Test for Hill
    # finds the tilt, the climb machine drives up into the backstop and then repeats its obstacle
    # manoeuvre (Up Avoid Backup / Turn / Drive, thesis 3.3.2) against it until the cap: it never sees a
    # top edge, never gives up, and the referee calls neither success nor a failed climb
    ctl = SismicController(1)
    res = run_missions(decoy_world(), ctl, seeds=[1], max_time=150.0, record=True)[0]
    assert res.outcome == "timeout"
    trace = res.trace
    pose, phase = np.asarray(trace.pose), np.asarray(trace.phase)
    labels = [trace.state_labels[s] for s in np.asarray(trace.state)]
    climb = int(np.argmax(phase == C))
    assert pose[climb, 4] == 2 and labels[climb - 1].endswith("Climb Hill")  # the climb began on the decoy
    assert (pose[climb:, 4] == 2).all() and (phase[climb:] == C).all()  # and never left it
    up = labels.index("Drive Up")
    at_stop = pose[up:, 0] > DECOY_TOP_X - 0.165 * math.cos(TILT) - 0.005
    assert at_stop.any() and pose[up:, 0].max() < DECOY_TOP_X  # the backstop, never the top edge
    avoid = [k for k in range(up, len(labels)) if labels[k].endswith("Up Avoid Backup")
             and not labels[k - 1].endswith("Up Avoid Backup")]
    assert len(avoid) >= 5 and res.collisions >= 5
