"""The composed controller: starts paused, play toggles pause, resume with deep history, search -> climb."""

from __future__ import annotations

import pytest
from chart_bench import ChartBench

from sim.interface import PHASE_CLIMB, PHASE_DONE, PHASE_SEARCH

Bench = ChartBench  # the default chart: the complete controller


#: the climb's search compares raw samples and one untilted sample ends Drive Down, so scripted
#: values act at once (test_climb_chart.py tests the smoothing, settle angle and sample count)
RAW = {"ACCEL_FILTER": "1.0", "SEARCH_SETTLE": "0.0", "FLAT_TICKS": "1"}


def started() -> Bench:
    b = Bench(**RAW)
    assert b.ctl.states() == ["Paused Ready"] and b.wheels == (0, 0)  # starts paused
    assert b.tick() == "Paused Ready"
    assert b.tick(play=1) == "Resuming" and b.wheels == (0, 0)
    assert b.tick(play=1) == "Resuming"  # held: no second toggle
    assert b.tick(play=0) == "Drive"  # resumes on the release, fresh start in Drive
    assert b.wheels == (40, 40)
    return b


def pause_and_resume(b: Bench, state: str) -> None:
    assert b.tick(play=1) == "Paused Held"  # the press pauses at once (no transition competes)
    assert b.wheels == (0, 0)
    for _ in range(5):
        assert b.tick(play=1) == "Paused Held"  # held: toggles once
    assert b.tick(play=0) == "Paused Ready"
    assert b.tick(play=1) == "Resuming"
    assert b.tick(play=0) == state  # deep history: exactly the state it was in


def test_starts_paused_and_one_press_starts() -> None:
    started()


def test_pause_resume_in_drive_keeps_variables() -> None:
    b = started()
    b.tick(netDistance=300)
    pause_and_resume(b, "Drive")
    assert b.wheels == (40, 40)
    assert b.ctx["d0"] == 0  # the move still counts from its start
    assert b.tick(wall=1) == "Test for Hill"
    assert b.ctx["x"] == pytest.approx(300 / 350)


def test_pause_resume_in_test_for_hill_and_turn() -> None:
    b = started()
    b.tick(wall=1)
    pause_and_resume(b, "Test for Hill")
    assert b.wheels == (20, 20)
    b.tick(wallSignal=800)
    target = b.ctx["target"]
    pause_and_resume(b, "Turn")
    assert b.ctx["target"] == target
    sign = b.ctx["turn_sign"]
    assert b.wheels == (-sign * 50, sign * 50)


def test_pause_resume_in_bump_turn() -> None:
    b = started()
    b.tick(bumpLeft=1)
    b.tick(bumpLeft=0, netDistance=30)
    assert b.ctl.states() == ["Bump Turn"]
    pause_and_resume(b, "Bump Turn")


def test_press_on_a_mission_transition_tick_pauses_one_tick_later() -> None:
    b = started()
    # inner-first: Drive -> Test for Hill wins the tick, the pause follows on the next one
    assert b.tick(play=1, wall=1) == "Test for Hill"
    assert b.tick(play=1) == "Paused Held"
    assert b.tick(play=0) == "Paused Ready"
    assert b.press(1) == "Test for Hill"


def climbing() -> Bench:
    b = started()
    b.tick(wall=1)
    assert b.tick(accelX=0.1, accelY=0.12) == "Climb Hill"
    assert b.ctl.phases().tolist() == [PHASE_SEARCH]
    assert b.tick() == "Search Up Right"  # Search -> Climb
    assert b.ctl.fired() == ["Search->Climb"]
    assert b.ctl.phases().tolist() == [PHASE_CLIMB]
    return b


def test_search_to_climb_and_pause_in_search_up_keeps_the_phase() -> None:
    b = climbing()
    b.tick(accelX=0.11)
    # Search Up Right updates its maximum on every rising tick; the 'not play' guard lets the pause in
    assert b.tick(accelX=0.12, play=1) == "Paused Held"
    assert b.ctl.phases().tolist() == [PHASE_CLIMB]  # sticky while paused
    b.tick(play=0)
    b.tick(play=1)
    assert b.tick(play=0) == "Search Up Right"
    assert b.ctx["best_r_ax"] == 0.11


def test_whole_mission_to_done_and_pause_there() -> None:
    b = climbing()
    b.tick(accelX=0.10)
    b.tick(accelX=0.08, netAngle=-2)  # 0.01 below the best -> Search Up Left
    b.tick(accelX=0.09, netAngle=0)
    b.tick(accelX=0.07, netAngle=2)  # -> Turn Up
    assert b.ctl.states() == ["Turn Up"]
    b.tick(netAngle=-1)
    assert b.ctl.states() == ["Drive Up"]
    b.tick(cliffFrontLeft=1)
    assert b.ctx["turn_sign"] == -1  # from -1 to 180: clockwise
    assert b.tick(cliffFrontLeft=0, netAngle=-170) == "Turn Down"
    assert b.tick(netAngle=-179) == "Drive Down"  # wrapped: within 1 deg of 180
    assert b.tick(accelX=0.0, accelY=0.0) == "Done"
    assert b.ctl.phases().tolist() == [PHASE_DONE] and b.wheels == (0, 0)
    pause_and_resume(b, "Done")
    assert b.wheels == (0, 0)
