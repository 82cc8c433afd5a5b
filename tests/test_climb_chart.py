"""Every transition of the climb machine (thesis 3.3.3, Figure 3.7), driven by scripted inputs."""

from __future__ import annotations

import pytest
from chart_bench import ChartBench
from sismic.exceptions import PreconditionError

TILT = 0.19  # accelX on the ramp facing up: sin(11 deg)


class Bench(ChartBench):
    """One robot running ``climb.yaml`` (see ``tests/chart_bench.py``); by default without the search's
    smoothing and settle angle, so scripted accelX values are compared as they are."""

    def __init__(self, **params: str) -> None:
        super().__init__("climb.yaml", **({"ACCEL_FILTER": "1.0", "SEARCH_SETTLE": "0.0"} | params))


def search_up(b: Bench) -> None:
    """Clockwise: accelX rises to 0.15 at netAngle -10 then falls; counter-clockwise: rises to 0.19 at +20.
    A sweep ends once accelX is SEARCH_MARGIN (0.01 g) below its best."""
    assert b.wheels == (50, -50)  # Search Up Right turns clockwise
    for angle, ax in ((0, 0.10), (-5, 0.13), (-10, 0.15), (-15, 0.145)):
        assert b.tick(netAngle=angle, accelX=ax) == "Search Up Right"
    assert b.tick(netAngle=-20, accelX=0.135) == "Search Up Left"
    assert b.wheels == (-50, 50)
    for angle, ax in ((-15, 0.15), (0, 0.17), (20, 0.19), (25, 0.185)):
        assert b.tick(netAngle=angle, accelX=ax) == "Search Up Left"
    assert b.tick(netAngle=30, accelX=0.175) == "Turn Up"


def to_drive_up(b: Bench) -> None:
    search_up(b)
    assert b.ctx["up_angle"] == 20.0 and b.ctx["down_angle"] == -160.0
    assert b.ctx["turn_sign"] == -1 and b.wheels == (50, -50)  # 10 deg back clockwise
    assert b.tick(netAngle=22) == "Turn Up"
    assert b.tick(netAngle=21, accelX=TILT) == "Drive Up"
    assert b.wheels == (40, 40)


def test_search_up_keeps_the_larger_maximum() -> None:
    b = Bench()
    search_up(b)
    assert (b.ctx["best_r_ax"], b.ctx["best_r_angle"]) == (0.15, -10)
    assert (b.ctx["best_l_ax"], b.ctx["best_l_angle"]) == (0.19, 20)


def test_search_up_right_max_wins_when_larger() -> None:
    b = Bench()
    b.tick(netAngle=0, accelX=0.19)
    b.tick(netAngle=-3, accelX=0.18)
    assert b.tick(netAngle=-6, accelX=0.17) == "Search Up Left"
    for angle, ax in ((-3, 0.18), (0, 0.185), (3, 0.18)):
        assert b.tick(netAngle=angle, accelX=ax) == "Search Up Left"
    assert b.tick(netAngle=6, accelX=0.17) == "Turn Up"
    assert b.ctx["up_angle"] == 0.0


def test_search_up_ignores_the_start_transient_and_smooths() -> None:
    """Default settings (issue 9 item 1): a dip of accelX while the wheels spin up (the first
    SEARCH_SETTLE = 6 degrees) and a one-sample dip of noise do not end the sweep."""
    b = Bench(ACCEL_FILTER="0.25", SEARCH_SETTLE="6.0")
    for angle, ax in ((0, 0.19), (0, 0.13), (-1, 0.14), (-3, 0.19), (-5, 0.19)):
        assert b.tick(netAngle=angle, accelX=ax) == "Search Up Right"
    assert b.ctx["best_r_ax"] == -10.0  # nothing counted while settling
    for k in range(8):
        assert b.tick(netAngle=-6 - k, accelX=0.19) == "Search Up Right"
    assert b.ctx["best_r_angle"] <= -6
    assert b.tick(netAngle=-14, accelX=0.17) == "Search Up Right"  # one low sample: smoothed 0.185
    for k in range(3):
        b.tick(netAngle=-15 - k, accelX=0.19)
    assert b.ctl.states() == ["Search Up Right"]
    ticks = 0
    while b.tick(netAngle=-18 - ticks, accelX=0.17) == "Search Up Right":
        ticks += 1
    assert 2 <= ticks <= 4  # the smoothed value needs a few low samples to fall 0.01 below 0.19


def test_search_up_ends_after_a_full_sweep_without_a_maximum() -> None:
    b = Bench()
    for k in range(1, 260):
        state = b.tick(netAngle=int(((-2 * k + 180) % 360) - 180), accelX=0.0)
        if state != "Search Up Right":
            break
    assert state == "Search Up Left" and 2 * k >= 400


def test_drive_up_to_turn_down_at_the_top_edge() -> None:
    b = Bench()
    to_drive_up(b)
    assert b.tick(cliffFrontRight=1, bumpLeft=1) == "Turn Down"  # the top edge is checked first
    assert b.ctx["turn_sign"] == 1  # from 21 to -160: 179 deg counter-clockwise is the shorter way
    for angle in (100, 179, -175, -165):
        assert b.tick(netAngle=angle, cliffFrontRight=0, bumpLeft=0) == "Turn Down"
    assert b.tick(netAngle=-161) == "Drive Down"  # 1 deg short: within TURN_TOLERANCE
    assert b.wheels == (40, 40)


def test_drive_down_to_done_when_the_tilt_is_gone() -> None:
    b = Bench()
    to_drive_up(b)
    b.tick(cliffFrontLeft=1)
    b.tick(netAngle=-160, cliffFrontLeft=0)
    assert b.tick(accelX=-0.15) == "Drive Down"  # still tilted: 0.0225 >= 0.02
    for _ in range(10):
        assert b.tick(accelX=0.0, accelY=0.0) == "Drive Down"
    assert b.tick(accelX=-0.15) == "Drive Down"  # tilted again: the count starts over
    for _ in range(19):  # FLAT_TICKS = 20 untilted samples in a row
        assert b.tick(accelX=0.0, accelY=0.0) == "Drive Down"
    b.tick()
    assert b.ctl.fired() == ["Drive Down->Done"]
    assert b.wheels == (0, 0)
    assert b.ctl.phases().tolist() == [2]


@pytest.mark.parametrize(
    ("sensor", "sign"), [("bumpLeft", -1), ("cliffLeft", -1), ("bumpRight", 1), ("cliffRight", 1)]
)
def test_up_avoid_cycle(sensor: str, sign: int) -> None:
    b = Bench()
    to_drive_up(b)
    b.tick(netDistance=500)
    assert b.tick(**{sensor: 1}) == "Up Avoid Backup"
    assert b.ctx["avoid_sign"] == sign and b.wheels == (-40, -40)
    assert b.tick(**{sensor: 0}, netDistance=524) == "Up Avoid Backup"
    assert b.tick(netDistance=525) == "Up Avoid Turn"
    assert b.wheels == (-sign * 50, sign * 50)  # away from the obstacle's side
    assert b.tick(netAngle=21 + sign * 59) == "Up Avoid Turn"
    assert b.tick(netAngle=21 + sign * 60) == "Up Avoid Drive"
    assert b.tick(netDistance=724) == "Up Avoid Drive"
    assert b.tick(netDistance=725) == "Turn Up"
    assert b.ctx["turn_sign"] == -sign  # back towards the up direction


def test_both_bumpers_avoid_clockwise() -> None:
    b = Bench()
    to_drive_up(b)
    b.tick(bumpLeft=1, bumpRight=1)
    assert b.ctx["avoid_sign"] == -1


def test_down_avoid_cycle_returns_to_turn_down() -> None:
    b = Bench()
    to_drive_up(b)
    b.tick(cliffFrontLeft=1)
    b.tick(netAngle=-160, cliffFrontLeft=0, accelX=-TILT)
    assert b.tick(netDistance=100, cliffRight=1) == "Down Avoid Backup"
    assert b.tick(netDistance=75, cliffRight=0) == "Down Avoid Turn"  # lab odometry: signed sum
    assert b.tick(netAngle=-100) == "Down Avoid Drive"
    assert b.tick(netDistance=275) == "Turn Down"
    assert b.ctx["turn_sign"] == -1  # from -100 back to -160: clockwise


def test_avoid_turn_contract_catches_a_turn_the_wrong_way() -> None:
    b = Bench()
    to_drive_up(b)
    b.tick(bumpLeft=1, netDistance=0)
    b.tick(bumpLeft=0, netDistance=30)  # -> Up Avoid Turn, should turn clockwise
    with pytest.raises(PreconditionError):
        b.tick(netAngle=21 + 60)  # turned 60 deg counter-clockwise instead
