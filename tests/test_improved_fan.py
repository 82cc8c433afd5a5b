"""The improved controller's fifth-round climb changes (docs/improved.md), driven tick by tick with
scripted inputs under sismic (tests/chart_bench.py, as tests/test_improved_recovery.py):

- AVOID_FAN: a bump during an avoid drive, with no edge met yet, turns AVOID_TURN further than the last
  avoid turn, the other way - the detour tries the headings -1, +1, -2, +2, -3 AVOID_TURN round the
  blocked one, each turn at most AVOID_FAN_MAX; AVOID_FAN=false swings back to the heading just bumped
  (design world 13052: 30 bumps between two blocked headings, then the hill given up);
- AVOID_GIVE_UP: GIVE_UP counts the bumps of the avoid drive too, so a detour that bumps at every
  heading (a decoy's backstop) backs down; AVOID_GIVE_UP=false checks only in Drive Up;
- AVOID_EDGES: a cliff sensor read while backing up or turning in a detour sets the side to avoid by
  (and so ends the fan), as an edge met in the avoid drive does; AVOID_EDGES=false ignores it there.
"""

from __future__ import annotations

from test_improved_recovery import Bench, climb_to_drive_up


def first_avoid(b: Bench) -> int:
    """Drive Up bumped straight ahead (both bumpers: turned CW), backed up; returns the blocked
    heading (netAngle, deg)."""
    blocked = int(b.inputs["netAngle"][0])
    assert b.tick(bumpLeft=1, bumpRight=1) == "Up Avoid Backup"
    b.tick(bumpLeft=0, bumpRight=0)
    assert b.tick(netDistance=int(b.inputs["netDistance"][0]) - 30) == "Up Avoid Turn"
    return blocked


def turn_until_drive(b: Bench, limit: int = 200) -> int:
    """Turn 1 deg per tick the way the wheels say until Up Avoid Drive; returns the degrees turned
    (signed: + CCW)."""
    left, right = b.wheels
    step = 1 if right > left else -1
    angle = int(b.inputs["netAngle"][0])
    for k in range(1, limit + 1):
        angle += step
        if b.tick(netAngle=angle) == "Up Avoid Drive":
            return k * step
    raise AssertionError(f"still turning after {limit} deg: {b.ctl.states()}")


def rebump(b: Bench) -> None:
    """A short avoid drive, bumped again, backed up: the next avoid turn starts."""
    b.tick(netDistance=int(b.inputs["netDistance"][0]) + 40)
    assert b.tick(bumpLeft=1) == "Up Avoid Backup"
    b.tick(bumpLeft=0)
    assert b.tick(netDistance=int(b.inputs["netDistance"][0]) - 30) == "Up Avoid Turn"


def fan_headings(b: Bench, tries: int) -> list[int]:
    """The headings (deg off the blocked one) of the first ``tries`` avoid drives."""
    blocked = first_avoid(b)
    headings = []
    for k in range(tries):
        turn_until_drive(b)
        headings.append(int(b.inputs["netAngle"][0]) - blocked)
        if k < tries - 1:
            rebump(b)
    return headings


def test_avoid_fan_tries_headings_round_the_blocked_one() -> None:
    b = Bench(GIVE_UP="0")
    climb_to_drive_up(b)
    # AVOID_TURN 30: -30, +30, -60, +60, -90, then turns capped at AVOID_FAN_MAX 150: +60, -90
    assert fan_headings(b, 7) == [-30, 30, -60, 60, -90, 60, -90]


def test_avoid_fan_max_caps_the_turn() -> None:
    b = Bench(GIVE_UP="0", AVOID_FAN_MAX="90")
    climb_to_drive_up(b)
    assert fan_headings(b, 5) == [-30, 30, -60, 30, -60]


def test_avoid_fan_false_swings_back_to_the_heading_just_bumped() -> None:
    b = Bench(GIVE_UP="0", AVOID_FAN="false")
    climb_to_drive_up(b)
    assert fan_headings(b, 4) == [-30, 0, -30, 0]


def test_avoid_fan_keeps_the_side_once_an_edge_was_met() -> None:
    b = Bench(GIVE_UP="0")
    climb_to_drive_up(b)
    blocked = first_avoid(b)
    turn_until_drive(b)
    # the avoid drive meets an edge on the left: from now on avoided CW, AVOID_TURN at a time
    assert b.tick(cliffLeft=1) == "Up Avoid Backup"
    b.tick(cliffLeft=0)
    assert b.tick(netDistance=int(b.inputs["netDistance"][0]) - 30) == "Up Avoid Turn"
    assert turn_until_drive(b) == -30
    rebump(b)
    assert turn_until_drive(b) == -30
    assert int(b.inputs["netAngle"][0]) - blocked == -90


def test_avoid_give_up_counts_the_bumps_of_the_avoid_drive() -> None:
    b = Bench(GIVE_UP="3")
    climb_to_drive_up(b)
    first_avoid(b)  # bump 1 (Drive Up)
    turn_until_drive(b)
    rebump(b)  # bump 2 (avoid drive)
    turn_until_drive(b)
    b.tick(netDistance=int(b.inputs["netDistance"][0]) + 40)
    assert b.tick(bumpLeft=1) == "Turn Down"  # bump 3, in the avoid drive: a dead end
    assert b.ctx["retreat"] is True


def test_avoid_give_up_false_checks_only_in_drive_up() -> None:
    b = Bench(GIVE_UP="3", AVOID_GIVE_UP="false")
    climb_to_drive_up(b)
    first_avoid(b)
    for _ in range(4):  # bumps 2 to 5, all in avoid drives: never given up
        turn_until_drive(b)
        rebump(b)
    assert b.ctx["climb_bumps"] == 5 and b.ctx["retreat"] is False


def test_avoid_edges_remembers_an_edge_seen_while_backing_up() -> None:
    b = Bench(GIVE_UP="0")
    climb_to_drive_up(b)
    blocked = int(b.inputs["netAngle"][0])
    assert b.tick(bumpLeft=1, bumpRight=1) == "Up Avoid Backup"
    b.tick(bumpLeft=0, bumpRight=0, cliffFrontRight=1)  # the back-up passes a side edge on the right
    assert b.ctx["prefer"] == 1
    assert b.tick(cliffFrontRight=0, netDistance=int(b.inputs["netDistance"][0]) - 30) == "Up Avoid Turn"
    assert turn_until_drive(b) == -30  # this turn was chosen before: CW, as the bump said
    rebump(b)
    # from now on away from the edge (CCW), AVOID_TURN at a time: no fan
    assert turn_until_drive(b) == 30
    rebump(b)
    assert turn_until_drive(b) == 30
    assert int(b.inputs["netAngle"][0]) - blocked == 30


def test_avoid_edges_remembers_an_edge_seen_while_turning() -> None:
    b = Bench(GIVE_UP="0")
    climb_to_drive_up(b)
    first_avoid(b)
    assert b.tick(cliffLeft=1) == "Up Avoid Turn"  # the turn swings the left side over an edge
    assert b.ctx["prefer"] == -1
    b.tick(cliffLeft=0)


def test_avoid_edges_false_keeps_fanning() -> None:
    b = Bench(GIVE_UP="0", AVOID_EDGES="false")
    climb_to_drive_up(b)
    assert b.tick(bumpLeft=1, bumpRight=1) == "Up Avoid Backup"
    b.tick(bumpLeft=0, bumpRight=0, cliffFrontRight=1)
    assert b.ctx["prefer"] == 0
    b.tick(cliffFrontRight=0, netDistance=int(b.inputs["netDistance"][0]) - 30)
    assert turn_until_drive(b) == -30
    rebump(b)
    assert turn_until_drive(b) == 60
