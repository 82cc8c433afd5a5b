"""The improved controller's fourth-round search changes (docs/improved.md), driven tick by tick with
scripted inputs under sismic (tests/chart_bench.py, as tests/test_improved_search.py):

- BUMP_FOLLOW: an obstacle bumped in the search, once Bump Turn has turned it onto the wall sensor (on
  the right), is followed like a wall the wall sensor met first; BUMP_FOLLOW=false turns away (the
  third round);
- FOLLOW_CLOSE: a follow whose dead-reckoned track comes back within FOLLOW_CLOSE cells of where it
  began, after FOLLOW_LOOP_MIN mm, has gone once round an obstacle and ends (the grid chooses a
  heading); FOLLOW_CLOSE=0 follows on for FOLLOW_DISTANCE.
"""

from __future__ import annotations

from test_improved_recovery import Bench
from test_improved_search import start_following

CELL_SIZE = 350.0


def bump_to_bump_turn(b: Bench, *, grid_turn_first: bool) -> None:
    """From Drive (optionally after one grid Turn, so the next obstacle is followed): a bump, the 25 mm
    back-up, Bump Turn."""
    b.tick(netDistance=700)
    if grid_turn_first:
        assert b.tick(wall=1) == "Test for Hill"
        assert b.tick(wallSignal=900) == "Turn"
        assert b.tick(netAngle=round(float(b.ctx["target"])), wall=0, wallSignal=0) == "Drive"
        assert b.ctx["follow_next"] is True
        b.tick(netDistance=int(b.inputs["netDistance"][0]) + 700)  # a drive (no pinned-bump back-up)
    assert b.tick(bumpRight=1) == "Bump Backup"
    b.tick(bumpRight=0)
    assert b.tick(netDistance=int(b.inputs["netDistance"][0]) - 25) == "Bump Turn"


def test_bump_follow_follows_the_bumped_obstacle_once_it_is_on_the_right() -> None:
    b = Bench()
    bump_to_bump_turn(b, grid_turn_first=True)
    assert b.tick(netAngle=int(b.inputs["netAngle"][0]) + 20) == "Bump Turn"  # still turning
    assert b.tick(wallSignal=900) == "Follow Straight"
    assert b.ctx["follow_next"] is False
    assert (b.ctx["fx"], b.ctx["fy"]) == (b.ctx["x"], b.ctx["y"])  # the loop's start


def test_bump_follow_false_turns_away_as_the_third_round() -> None:
    b = Bench(BUMP_FOLLOW="false")
    bump_to_bump_turn(b, grid_turn_first=True)
    assert b.tick(wallSignal=900) == "Turn"


def test_bump_follow_waits_for_the_grid_turn_as_wall_follows_do() -> None:
    b = Bench()
    bump_to_bump_turn(b, grid_turn_first=False)  # no grid turn since the start: not followed
    assert b.tick(wallSignal=900) == "Turn"


def square_loop(b: Bench, side_mm: int, *, step_mm: int = 10) -> list[str]:
    """Follow a square of ``side_mm`` (four straight sides, 90 deg right turns between them, as round a
    block on the right) and back along the first side; the states of every tick."""
    distance = int(b.inputs["netDistance"][0])
    heading = int(b.inputs["netAngle"][0])
    states = []
    for _side in range(5):
        for _ in range(side_mm // step_mm):
            distance += step_mm
            states.append(b.tick(netDistance=distance, netAngle=heading, wallSignal=400))
            if states[-1] == "Turn":
                return states
        heading -= 90  # clockwise: the obstacle stays on the right
    return states


def test_follow_close_ends_a_follow_that_went_once_round_an_obstacle() -> None:
    b = Bench()
    start_following(b)
    f0 = int(b.inputs["netDistance"][0])
    states = square_loop(b, 700)  # a 0.7 m square: 2.8 m round, under FOLLOW_DISTANCE (8 m)
    assert states[-1] == "Turn"
    followed = int(b.inputs["netDistance"][0]) - f0
    # ended when the dead reckoning came back within FOLLOW_CLOSE = 2 cells (700 mm) of the start, after 2 m
    assert 2000 <= followed <= 2800
    dx, dy = b.ctx["x"] - b.ctx["fx"], b.ctx["y"] - b.ctx["fy"]
    assert (dx * dx + dy * dy) ** 0.5 <= 2.0
    assert (2800 - followed) / CELL_SIZE <= 2.0 + 1e-9  # and no earlier than that distance allows


def test_follow_close_zero_follows_on_round_the_obstacle() -> None:
    b = Bench(FOLLOW_CLOSE="0")
    start_following(b)
    states = square_loop(b, 700)  # 3.5 m in all
    assert set(states) == {"Follow Straight"}


def test_a_loop_shorter_than_follow_loop_min_does_not_end_the_follow() -> None:
    b = Bench(FOLLOW_LOOP_MIN="4000")
    start_following(b)
    states = square_loop(b, 700)
    assert set(states) == {"Follow Straight"}
