"""The improved controller's sixth-round climb changes (docs/improved.md), driven tick by tick with
scripted inputs under sismic (tests/chart_bench.py, as tests/test_improved_fan.py):

- TURN_COARSE with DOWN_TURN_FAST / AVOID_TURN_FAST: Turn Down and Up Avoid Turn turn at the fast speed
  until TURN_COARSE degrees are left, then finish at CLIMB_TURN_SPEED (Finish Turn Down, Finish Up Avoid
  Turn); at CLIMB_TURN_SPEED alone a 180 deg Turn Down took 7-8 s;
- STOP_TICKS: the wheels rest STOP_TICKS ticks between Turn Down and Drive Down (Stop Down), so both
  start Drive Down from 0 - from a turn's -v/+v they reach the drive speed apart and turn the robot
  (11 deg at 250 mm/s, a re-aim loop with ALIGN_TOL 8, design world 3054);
- DOWN_SPEED: Drive Down's speed.
The defaults are the fifth round's (one turn speed, no stop, CLIMB_SPEED down): the sixth round's values
(SIXTH_ROUND) are an option, 11 s faster per mission, not adopted (README "A better controller").
"""

from __future__ import annotations

import numpy as np
from test_improved_recovery import Bench, climb_to_drive_up
from test_sim_climb_heading import near_the_foot

from generator.controller import from_chart
from sim.mission import run_missions
from sim.world.builtin import load_world
from tests.chart_bench import CHARTS

CHART = CHARTS / "improved.yaml"

SIXTH_ROUND = {"DOWN_TURN_FAST": "100", "AVOID_TURN_FAST": "150", "STOP_TICKS": "10", "DOWN_SPEED": "250",
               "TURN_COARSE": "20"}


def to_turn_down(b: Bench) -> None:
    """Drive Up (facing up, netAngle 0) meets the top edge, backs up TOP_BACKUP: Turn Down begins."""
    climb_to_drive_up(b)
    assert b.tick(cliffFrontLeft=1) == "Top Backup"
    b.tick(cliffFrontLeft=0)
    assert b.tick(netDistance=int(b.inputs["netDistance"][0]) - 40) == "Turn Down"


def turn_states(b: Bench, until: str, limit: int = 400) -> list[tuple[int, str, tuple[int, int]]]:
    """Turn 1 deg per tick the way the wheels say until state ``until``; returns (deg turned, state,
    wheels) per tick."""
    left, right = b.wheels
    step = 1 if right > left else -1
    angle = int(b.inputs["netAngle"][0])
    out = []
    for k in range(1, limit + 1):
        angle += step
        state = b.tick(netAngle=angle)
        out.append((k, state, b.wheels))
        if state == until:
            return out
    raise AssertionError(f"no {until} after {limit} deg: {b.ctl.states()}")


def test_turn_down_is_fast_until_turn_coarse_then_slow_then_rests() -> None:
    b = Bench(**SIXTH_ROUND)
    to_turn_down(b)
    assert abs(b.wheels[0]) == 100 and b.wheels[0] == -b.wheels[1]
    ticks = turn_states(b, "Stop Down")
    # down is 180 deg away: fast for the first 160 deg, slow for the rest (to within TURN_TOLERANCE 3)
    fast = [k for k, s, w in ticks if s == "Turn Down"]
    slow = [k for k, s, w in ticks if s == "Finish Turn Down"]
    assert fast[-1] == 159 and slow[0] == 160 and slow[-1] == 176
    assert {abs(w[0]) for k, s, w in ticks if s == "Finish Turn Down"} == {50}
    assert ticks[-1][2] == (0, 0)
    # at rest for STOP_TICKS ticks, then Drive Down at DOWN_SPEED
    states = [b.tick() for _ in range(12)]
    assert states[:10] == ["Stop Down"] * 10 and states[10] == "Drive Down"
    assert b.wheels == (250, 250)


def test_the_defaults_turn_down_at_one_speed_and_drive_at_once() -> None:
    b = Bench()
    to_turn_down(b)
    ticks = turn_states(b, "Drive Down")
    assert {abs(w[0]) for k, s, w in ticks if s != "Drive Down"} == {50}
    assert "Stop Down" not in {s for k, s, w in ticks}
    assert b.wheels == (150, 150)


def test_up_avoid_turn_is_fast_until_turn_coarse() -> None:
    b = Bench(AVOID_TURN_FAST="150", TURN_COARSE="20", AVOID_TURN="30", AVOID_FAN_MAX="150", GIVE_UP="0")
    climb_to_drive_up(b)
    assert b.tick(bumpLeft=1, bumpRight=1) == "Up Avoid Backup"
    b.tick(bumpLeft=0, bumpRight=0)
    assert b.tick(netDistance=int(b.inputs["netDistance"][0]) - 30) == "Up Avoid Turn"
    assert abs(b.wheels[0]) == 150
    ticks = turn_states(b, "Up Avoid Drive")
    # a 30 deg avoid turn: 10 deg fast, the last 20 slow
    assert [s for k, s, w in ticks[:11]] == ["Up Avoid Turn"] * 9 + ["Finish Up Avoid Turn"] * 2
    assert ticks[-1][0] == 30 and {abs(w[0]) for k, s, w in ticks if s == "Finish Up Avoid Turn"} == {50}


def test_a_cliff_in_the_slow_part_of_an_avoid_turn_still_sets_the_side() -> None:
    b = Bench(AVOID_TURN_FAST="150", TURN_COARSE="20", GIVE_UP="0")
    climb_to_drive_up(b)
    assert b.tick(bumpLeft=1, bumpRight=1) == "Up Avoid Backup"
    b.tick(bumpLeft=0, bumpRight=0)
    assert b.tick(netDistance=int(b.inputs["netDistance"][0]) - 30) == "Up Avoid Turn"
    angle = int(b.inputs["netAngle"][0])
    for _ in range(12):
        angle -= 1
        state = b.tick(netAngle=angle)
    assert state == "Finish Up Avoid Turn" and b.ctx["prefer"] == 0
    b.tick(cliffLeft=1)
    assert b.ctx["prefer"] == -1


def descent_reaims(params: dict[str, str]) -> tuple[list[int], list[str]]:
    """Closed loop, thesis faults, 10 starts before the foot in nhc1 and nhc3 each (as
    tests/test_improved_chart.py): Drive Down -> Turn Down re-aims per run, and the outcomes."""
    reaims: list[int] = []
    outcomes: list[str] = []
    for name in ("nhc1", "nhc3"):
        world = load_world(name)
        seeds = list(range(10))
        starts = near_the_foot(world, len(seeds), seed=0)
        runs = run_missions(world, from_chart(CHART, n=len(seeds), params=params), seeds=seeds,
                            faults="thesis", max_time=300.0, start_poses=starts, record=True)
        for run in runs:
            assert run.trace is not None
            outcomes.append(run.outcome)
            reaims.append(sum(1 for label in run.trace.transitions() if "Drive Down->Turn Down" in label))
    return reaims, outcomes


def test_the_stop_before_drive_down_ends_the_reaim_loop() -> None:
    # at DOWN_SPEED 250 without the stop, the wheels' unequal start turns the robot ~12 deg (over ALIGN_TOL)
    # and Drive Down re-aims every second all the way down (design world 3054)
    reaims, outcomes = descent_reaims(SIXTH_ROUND)
    assert outcomes.count("success") >= 17, outcomes
    assert max(reaims) <= 1, reaims  # measured: 0 in all 20
    loop, _ = descent_reaims(SIXTH_ROUND | {"STOP_TICKS": "0"})
    assert float(np.median(loop)) >= 10, loop  # measured: 15-42 re-aims, median 38.5
