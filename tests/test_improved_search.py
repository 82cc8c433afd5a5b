"""The improved controller's second-round changes (docs/improved.md), driven tick by tick with scripted
inputs under sismic (tests/chart_bench.py, as tests/test_improved_recovery.py):

- FOLLOW_MARK: while following a wall, each grid cell the dead-reckoned track enters is visited once
  (thesis 3.2.1's increment), so the least-visited heading choice (3.2.2) knows what the follow
  covered; FOLLOW_MARK=false leaves the grid as the first round did (only the follow's bumps);
- TOP_BACKUP: at the top edge the robot backs up TOP_BACKUP mm before Turn Down (its wheels sweep a
  12 cm circle in the turn); TOP_BACKUP=0 turns at once (thesis 3.3.3).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from test_improved_recovery import TILT, Bench, climb_to_drive_up

CELLS = 161  # GRID_CELLS of improved.yaml
CELL_SIZE = 350.0


def cell(c: float) -> int:
    """The grid's cell index of a coordinate (runtime/grid.py: floor(c + cells / 2))."""
    return math.floor(c + CELLS * 0.5)


def start_following(b: Bench) -> float:
    """From Drive: a wall, a grid Turn (the next wall is followed), Drive, a wall again, Follow.
    Returns the heading (deg) the follow starts on."""
    b.tick(netDistance=700)
    assert b.tick(wall=1) == "Test for Hill"
    assert b.tick(wallSignal=900) == "Turn"
    target = float(b.ctx["target"])
    assert b.tick(netAngle=round(target), wall=0, wallSignal=0) == "Drive"
    assert b.ctx["follow_next"] is True
    assert b.tick(wall=1) == "Test for Hill"
    assert b.tick(wallSignal=900) == "Follow Away"
    assert b.tick(wallSignal=400) == "Follow Straight"  # between FOLLOW_FAR and FOLLOW_NEAR
    return float(round(target))


def follow(b: Bench, ticks: int, step_mm: int) -> list[tuple[int, int]]:
    """Follow straight for ``ticks`` ticks of ``step_mm`` each; the cells the dead reckoning entered."""
    entered: list[tuple[int, int]] = []
    last = (cell(b.ctx["x"]), cell(b.ctx["y"]))
    distance = int(b.inputs["netDistance"][0])
    for _ in range(ticks):
        distance += step_mm
        assert b.tick(netDistance=distance) == "Follow Straight"
        now = (cell(b.ctx["x"]), cell(b.ctx["y"]))
        if now != last:
            entered.append(now)
            last = now
    return entered


@pytest.mark.parametrize("heading", [0, 180, 90, -120])
def test_follow_mark_visits_each_cell_the_follow_enters_once(heading: int) -> None:
    b = Bench()
    start_following(b)
    b.tick(netAngle=heading)  # the track's direction (each way along each axis: cells entered from below
    before = b.grid.copy()    # and from above are visited once, not their neighbours)
    entered = follow(b, 400, 10)  # 4 m along the wall: about 11 cells
    assert len(entered) >= 8
    assert len(set(entered)) == len(entered)
    expected = before.copy()
    for ix, iy in entered:
        if expected[ix, iy] != -1:  # never over an obstacle (thesis 3.2.1): the wall marked at the start
            expected[ix, iy] += 1
    np.testing.assert_array_equal(b.grid, expected)


def test_follow_mark_false_leaves_the_grid_to_the_bumps() -> None:
    b = Bench(FOLLOW_MARK="false")
    start_following(b)
    before = b.grid.copy()
    assert len(follow(b, 400, 10)) >= 8
    np.testing.assert_array_equal(b.grid, before)


def test_top_backup_backs_away_from_the_top_edge_before_turning_down() -> None:
    b = Bench(TOP_BACKUP="40")
    climb_to_drive_up(b)
    distance = int(b.inputs["netDistance"][0])
    assert b.tick(cliffFrontLeft=1, **TILT) == "Top Backup"
    left, right = b.wheels
    assert left < 0 and right < 0
    b.tick(cliffFrontLeft=0)
    assert b.tick(netDistance=distance + 39) == "Top Backup"
    assert b.tick(netDistance=distance + 40) == "Turn Down"


def test_top_backup_zero_turns_down_at_once() -> None:
    b = Bench(TOP_BACKUP="0")
    climb_to_drive_up(b)
    assert b.tick(cliffFrontLeft=1, **TILT) == "Turn Down"


def wall_then_turn(b: Bench) -> str:
    """Drive -> a wall -> Test for Hill -> close: the state it leads to (Turn or Follow Away); after a
    Turn, turned to the grid's heading and back in Drive."""
    assert b.tick(wall=1, wallSignal=0) == "Test for Hill"
    state = b.tick(wallSignal=900)
    if state == "Turn":
        assert b.tick(netAngle=round(float(b.ctx["target"])), wall=0, wallSignal=0) == "Drive"
    return state


@pytest.mark.parametrize("every", [1, 2, 3])
def test_follow_every_follows_a_wall_after_that_many_grid_turns(every: int) -> None:
    b = Bench(FOLLOW_EVERY=str(every))
    b.tick(netDistance=700)
    # the first wall is always turned from (no grid turn yet), then FOLLOW_EVERY grid turns
    states = [wall_then_turn(b) for _ in range(every + 1)]
    assert states == ["Turn"] * every + ["Follow Away"]
    assert b.ctx["grid_turns"] == 0
