"""Trace properties: each holds on a real trace (nhc3, clean sensors) and fails on a doctored one."""

from __future__ import annotations

import copy

import numpy as np
import pytest

from runtime.sismic_controller import SismicController
from runtime.trace_properties import PROPERTIES, check_trace
from sim.mission import run_missions
from sim.world.builtin import load_world


@pytest.fixture(scope="module")
def trace():
    """A whole successful mission in nhc3 (≈ 1000 simulated s, a few wall seconds): start jitter seed 3."""
    import math

    from sim.mission import start_jitter

    world = load_world("nhc3")
    pose = start_jitter(world, seed=3, position_sd=0.02, heading_sd=math.radians(2.0))
    result = run_missions(world, SismicController(1), seeds=[3], max_time=1500.0, start_poses=[pose],
                          record=True)[0]
    assert result.outcome == "success"
    return result.trace


def doctor(trace):
    """A deep copy of ``trace`` to tamper with."""
    return copy.deepcopy(trace)


def first(trace, label: str) -> int:
    """First tick at which transition ``label`` fired."""
    return next(k for k, f in enumerate(trace.transitions()) if label in f.split(";"))


def entered_before(trace, k: int, state: str) -> int:
    """Last tick before ``k`` at which ``state`` was entered."""
    fired = trace.transitions()
    return max(j for j in range(k) if any(f.endswith("->" + state) for f in fired[j].split(";")))


def only(trace, name: str) -> list:
    return check_trace(trace, only=[name])


def test_at_least_ten_properties_and_all_hold_on_a_real_trace(trace) -> None:
    assert len(PROPERTIES) >= 10
    assert check_trace(trace) == []


def test_wheel_limits(trace) -> None:
    t = doctor(trace)
    t.left[100] = 501
    assert [v.tick for v in only(t, "wheel_limits")] == [100]


def test_moore_outputs(trace) -> None:
    t = doctor(trace)
    fired = t.transitions()
    k = next(k for k in range(1, len(t)) if fired[k] == "" and fired[k - 1] == "")
    t.right[k] += 1
    assert k in [v.tick for v in only(t, "moore_outputs")]


def test_paused_stopped(trace) -> None:
    t = doctor(trace)
    k = t.states().index("Resuming")
    t.left[k] = t.right[k] = 10
    assert only(t, "paused_stopped")[0].tick == k


def test_resume_returns(trace) -> None:
    t = doctor(trace)
    k = first(t, "Resuming->Run History")
    t.state_labels = [*t.state_labels, "Turn"]
    t.state[k] = len(t.state_labels) - 1
    assert only(t, "resume_returns")[0].tick == k


def test_bump_backs_up(trace) -> None:
    t = doctor(trace)
    states = t.states()
    k = next(k for k in range(1, len(t)) if states[k - 1] == "Drive" and states[k] == "Drive")
    t.inputs["bumpLeft"][k] = 1
    assert only(t, "bump_backs_up")[0].tick == k


def test_backup_distance(trace) -> None:
    t = doctor(trace)
    k = first(t, "Bump Backup->Bump Turn")
    start = entered_before(t, k, "Bump Backup")
    t.inputs["netDistance"][k] = t.inputs["netDistance"][start] + 10
    assert only(t, "backup_distance")[0].tick == k


def test_avoid_turn_angle(trace) -> None:
    t = doctor(trace)
    k = first(t, "Up Avoid Turn->Up Avoid Drive")
    start = entered_before(t, k, "Up Avoid Turn")
    t.inputs["netAngle"][k] = t.inputs["netAngle"][start] + 30
    assert k in [v.tick for v in only(t, "avoid_turn_angle")]


def test_avoid_drive_distance(trace) -> None:
    t = doctor(trace)
    k = first(t, "Up Avoid Drive->Turn Up")
    start = entered_before(t, k, "Up Avoid Drive")
    t.inputs["netDistance"][k] = t.inputs["netDistance"][start] + 150
    assert k in [v.tick for v in only(t, "avoid_drive_distance")]


def test_turn_on_lattice(trace) -> None:
    t = doctor(trace)
    k = first(t, "Turn->Drive")
    t.inputs["netAngle"][k] += 7
    assert only(t, "turn_on_lattice")[0].tick == k


def test_test_for_hill_needs_wall(trace) -> None:
    t = doctor(trace)
    k = first(t, "Drive->Test for Hill")
    t.inputs["wall"][k] = 0
    assert only(t, "test_for_hill_needs_wall")[0].tick == k


def test_climb_needs_hill(trace) -> None:
    t = doctor(trace)
    k = first(t, "Test for Hill->Climb Hill")
    t.inputs["accelX"][k] = t.inputs["accelY"][k] = 0.0
    assert only(t, "climb_needs_hill")[0].tick == k


def test_done_after_top(trace) -> None:
    t = doctor(trace)
    k = first(t, "Drive Up->Turn Down")
    t.inputs["cliffFrontLeft"][k] = t.inputs["cliffFrontRight"][k] = 0
    ticks = [v.tick for v in only(t, "done_after_top")]
    assert k in ticks and first(t, "Drive Down->Done") in ticks


def test_phases_in_order(trace) -> None:
    t = doctor(trace)
    t.phase[-1] = 0
    assert only(t, "phases_in_order")[-1].tick == len(t) - 1


def test_back_from_climb_to_search_is_in_order(trace) -> None:
    # a controller may leave its climb machine for the search (a dead end, issue 11 item 3): climb -> search
    # in a search state is in order, done -> search is not
    t = doctor(trace)
    k = int(np.argmax(np.asarray(t.phase) == 1)) // 2  # the middle of the search
    t.phase[k - 50:k] = 1
    assert only(t, "phases_in_order") == []
    t.phase[k - 50:k] = 2
    assert [v.tick for v in only(t, "phases_in_order")] == [k]


def test_violation_reports_tick_time_state(trace) -> None:
    t = doctor(trace)
    t.left[5] = -600
    v = only(t, "wheel_limits")[0]
    assert (v.tick, v.time, v.state) == (5, float(t.time[5]), t.states()[5])
    assert "wheel_limits" in str(v) and v.to_dict()["tick"] == 5


def test_recorded_params_are_used(trace) -> None:
    t = doctor(trace)
    t.metadata = {**t.metadata, "params": {"BACKUP_DISTANCE": "1000"}}
    assert only(t, "backup_distance")  # every backup was shorter than 1000 mm
    assert check_trace(t, params={"BACKUP_DISTANCE": 25}, only=["backup_distance"]) == []
    assert np.all(np.abs(t.left) <= 500)
