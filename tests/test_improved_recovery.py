"""The improved controller's recovery changes, driven tick by tick with scripted inputs under sismic
(tests/chart_bench.py; contracts off: the chart's context holds ``math``, which sismic's contract
snapshots cannot copy): STALL_TICKS (a back-up blocked from behind ends), TILT_HOLD (no
wall-signal turn while tilted samples are counted), GIVE_UP (a dead-end ramp: back down, remember its
foot, search on; its foot met again is an obstacle) and SEARCH_CLIFFS (a cliff sensor in the search is
an obstacle). The thesis value of each parameter turns it off,
which is checked too. docs/improved.md gives the trace evidence for each."""

from __future__ import annotations

from chart_bench import CHARTS, ChartBench

from runtime.sismic_controller import SismicController
from sim.interface import empty_inputs

TILT = {"accelX": 0.15, "accelY": 0.0}  # 0.0225 g^2 >= HILL_THRESHOLD: tilted, uphill straight ahead
FLAT = {"accelX": 0.0, "accelY": 0.0}


class Bench(ChartBench):
    """One robot running ``improved.yaml``, started (one press of play)."""

    def __init__(self, **params: str) -> None:
        self.ctl = SismicController(1, chart=CHARTS / "improved.yaml", params=params, contracts=False)
        self.inputs = empty_inputs(1)
        assert self.press() == "Drive"


def bump_into_backup(b: Bench) -> None:
    b.tick(netDistance=1000)
    assert b.tick(bumpLeft=1) == "Bump Backup"
    b.tick(bumpLeft=0)


def test_a_backup_blocked_from_behind_ends_after_stall_ticks() -> None:
    b = Bench(STALL_TICKS="50")
    bump_into_backup(b)
    # netDistance never changes: the robot cannot move back (design world 92 pushed for 600 s)
    states = [b.tick() for _ in range(60)]
    assert states[:48] == ["Bump Backup"] * 48
    assert "Bump Turn" in states[48:52]


def test_a_backup_that_moves_is_not_cut_short() -> None:
    b = Bench(STALL_TICKS="50")
    bump_into_backup(b)
    for k in range(1, 24):  # 1 mm per tick, less than the 25 mm back-up, longer than 50 ticks in all
        for _ in range(3):
            assert b.tick(netDistance=1000 + k) == "Bump Backup"
    assert b.tick(netDistance=1025) == "Bump Turn"


def test_stall_ticks_zero_is_the_thesis_backup() -> None:
    b = Bench(STALL_TICKS="0")
    bump_into_backup(b)
    assert {b.tick() for _ in range(1500)} == {"Bump Backup"}


def test_tilt_hold_keeps_test_for_hill_while_tilted() -> None:
    b = Bench(HILL_TICKS="8")
    assert b.tick(wall=1) == "Test for Hill"
    b.tick(**TILT)  # the first tilted sample: counting
    # the wall sensor sees the board's foot as a wall: no turn away while the tilt is being counted;
    # the eighth tilted sample is the hill
    states = [b.tick(wallSignal=900) for _ in range(7)]
    assert states == ["Test for Hill"] * 6 + ["Climb Hill"]


def test_tilt_hold_false_turns_away_at_once() -> None:
    b = Bench(HILL_TICKS="8", TILT_HOLD="false")
    b.tick(wall=1)
    b.tick(**TILT)
    assert b.tick(wallSignal=900) == "Turn"


def climb_to_drive_up(b: Bench) -> None:
    """From Drive: a lasting tilt, Aim (straight up: no turn), Drive Up."""
    states = [b.tick(**TILT) for _ in range(8)]
    assert states[-1] == "Climb Hill"
    for _ in range(200):
        if b.tick() == "Drive Up":
            return
    raise AssertionError(b.ctl.states())


def avoid_once(b: Bench, distance: int, angle: int) -> tuple[int, int]:
    """Drive Up -> bump -> back up 25 mm -> turn 60 deg -> drive 200 mm -> Turn Up -> Drive Up."""
    assert b.tick(bumpLeft=1) == "Up Avoid Backup"
    b.tick(bumpLeft=0)
    distance += 30
    assert b.tick(netDistance=distance) == "Up Avoid Turn"
    angle -= 60  # bumped on the left: turned CW
    assert b.tick(netAngle=angle) == "Up Avoid Drive"
    distance += 200
    assert b.tick(netDistance=distance) == "Turn Up"
    angle += 60
    assert b.tick(netAngle=angle) == "Drive Up"
    return distance, angle


def test_give_up_backs_down_a_dead_end_and_remembers_its_foot() -> None:
    b = Bench(GIVE_UP="3", DOWN_SETTLE="5", FLAT_TICKS="5")
    b.tick(netDistance=700)  # 2 cells along the start heading
    climb_to_drive_up(b)
    foot = (b.ctx["x"], b.ctx["y"])
    distance, angle = 700, 0
    for _ in range(2):
        distance, angle = avoid_once(b, distance, angle)
    assert b.ctx["climb_bumps"] == 2
    # the third bump on the way up: a dead end - back down instead of a third detour
    assert b.tick(bumpRight=1) == "Turn Down"
    assert b.ctx["retreat"] is True
    b.tick(bumpRight=0)
    assert b.tick(netAngle=angle + 180) == "Drive Down"
    # off the board: not Done but the search again, the foot remembered, the grid chooses a heading
    states = [b.tick(**FLAT) for _ in range(8)]
    assert "Done" not in states and "Turn" in states
    assert (b.ctx["decoys"], b.ctx["dx1"], b.ctx["dy1"]) == (1, *foot)
    assert b.ctx["retreat"] is False
    assert b.grid.min() == -1  # the cell toward the dead end is marked
    # the same foot met again (dead reckoning unchanged): an obstacle, not a hill - backed away from
    b.tick(netAngle=b.ctx["target"])
    assert b.tick() == "Drive"
    states = [b.tick(**TILT) for _ in range(8)]
    assert "Climb Hill" not in states and states[-1] == "Bump Backup"
    assert b.ctx["backup"] == 300  # DECOY_BACKUP


def test_give_up_counts_only_bumps_without_clear_driving_between() -> None:
    b = Bench(GIVE_UP="3")
    climb_to_drive_up(b)
    distance, angle = 0, 0
    for _ in range(2):
        distance, angle = avoid_once(b, distance, angle)
    distance += 300  # AVOID_CLEAR of Drive Up without a bump: the box was passed
    b.tick(netDistance=distance)
    assert b.ctx["climb_bumps"] == 0
    distance, angle = avoid_once(b, distance, angle)
    assert b.ctx["retreat"] is False and b.ctx["climb_bumps"] == 1


def test_a_cliff_in_the_search_is_an_obstacle() -> None:
    b = Bench()
    b.tick(netDistance=500)
    assert b.tick(cliffFrontRight=1) == "Bump Backup"  # e.g. the side edge of a decoy's low corner
    b2 = Bench(SEARCH_CLIFFS="false")
    assert b2.tick(cliffFrontRight=1) == "Drive"


def test_give_up_zero_keeps_avoiding() -> None:
    b = Bench(GIVE_UP="0")
    climb_to_drive_up(b)
    distance, angle = 0, 0
    for _ in range(6):
        distance, angle = avoid_once(b, distance, angle)
    assert b.ctx["climb_bumps"] == 6 and b.ctx["retreat"] is False
