"""The improved controller's ninth-round change BLIND_FOLLOW (docs/improved.md), driven tick by tick with
scripted inputs under sismic (tests/chart_bench.py, as tests/test_improved_follow_loop.py): a bump whose
obstacle the wall sensor never sees while Bump Turn turns BUMP_TURN_LIMIT (an obstacle below the sensor,
mostly a ramp board's low side) is followed, starting with the veer toward it (an option,
not the default: it lost on its fresh sets); the default turns to the grid's heading (the eighth round)."""

from __future__ import annotations

from test_improved_follow_loop import bump_to_bump_turn
from test_improved_recovery import Bench

BUMP_TURN_LIMIT = 90


def turn_unseen(b: Bench) -> str:
    """Bump Turn through BUMP_TURN_LIMIT degrees with the wall sensor dark; the state after."""
    start = int(b.inputs["netAngle"][0])
    assert b.tick(netAngle=start + BUMP_TURN_LIMIT // 2, wallSignal=0) == "Bump Turn"
    return b.tick(netAngle=start + BUMP_TURN_LIMIT, wallSignal=0)


def test_blind_follow_follows_a_bump_the_wall_sensor_never_saw() -> None:
    b = Bench(BLIND_FOLLOW="true")
    bump_to_bump_turn(b, grid_turn_first=True)
    assert turn_unseen(b) == "Follow Toward"  # veering right, toward what was bumped
    assert b.ctx["follow_next"] is False
    assert (b.ctx["fx"], b.ctx["fy"]) == (b.ctx["x"], b.ctx["y"])  # where the follow began (FOLLOW_CLOSE)
    assert b.ctx["f0"] == int(b.inputs["netDistance"][0])


def test_the_default_turns_to_the_grid_heading() -> None:
    b = Bench()  # BLIND_FOLLOW false: the eighth round's chart
    bump_to_bump_turn(b, grid_turn_first=True)
    assert turn_unseen(b) == "Turn"


def test_blind_follow_waits_for_the_grid_turn_as_every_follow_does() -> None:
    b = Bench(BLIND_FOLLOW="true")
    bump_to_bump_turn(b, grid_turn_first=False)  # no grid turn since the start: nothing is followed
    assert turn_unseen(b) == "Turn"


def test_a_bump_the_wall_sensor_sees_is_followed_as_before() -> None:
    b = Bench(BLIND_FOLLOW="true")
    bump_to_bump_turn(b, grid_turn_first=True)
    assert b.tick(netAngle=int(b.inputs["netAngle"][0]) + 20, wallSignal=900) == "Follow Straight"
