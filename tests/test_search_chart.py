"""Every transition of the search machine (thesis 3.2.4, Figure 3.6), driven by scripted inputs."""

from __future__ import annotations

import pytest
from chart_bench import ChartBench


class Bench(ChartBench):
    """One robot running ``search.yaml`` (see ``tests/chart_bench.py``)."""

    def __init__(self, **params: str) -> None:
        super().__init__("search.yaml", **params)


def test_drive_is_initial_at_drive_speed() -> None:
    b = Bench()
    assert b.tick() == "Drive"
    assert b.wheels == (40, 40)
    assert Bench(DRIVE_SPEED="60").wheels == (60, 60)


def test_drive_to_test_for_hill_on_wall_marks_the_track() -> None:
    b = Bench()
    b.tick(netDistance=700)
    assert b.tick(wall=1) == "Test for Hill"
    assert b.ctl.fired() == ["Drive->Test for Hill"]
    assert b.wheels == (20, 20)  # half speed
    assert b.ctx["x"] == 2.0 and b.ctx["y"] == 0.0  # 700 mm = 2 cells along the start heading
    c = 80  # centre cell of the 161-cell grid
    assert b.grid[c:c + 4, c].tolist() == [1, 1, 1, 0]  # i = 0, 1 (i < 2) and the end cell x = 2
    assert b.ctx["d0"] == 700


def test_drive_to_bump_backup_has_priority_over_wall() -> None:
    b = Bench()
    assert b.tick(wall=1, bumpLeft=1) == "Bump Backup"
    assert b.wheels == (-40, -40)


def test_test_for_hill_back_to_drive_when_wall_goes_false() -> None:
    b = Bench()
    b.tick(wall=1)
    assert b.tick(wall=0) == "Drive"
    assert b.ctl.fired() == ["Test for Hill->Drive"]


def test_test_for_hill_to_bump_backup() -> None:
    b = Bench()
    b.tick(wall=1)
    assert b.tick(bumpRight=1) == "Bump Backup"


def test_test_for_hill_to_climb_hill_on_tilt_first() -> None:
    b = Bench()
    b.tick(wall=1)
    # 0.1^2 + 0.1^2 = 0.02: detected (>=), and checked before the bump and the wall signal
    b.tick(accelX=0.1, accelY=0.1, bumpLeft=1, wallSignal=900)
    # Climb Hill is final at the root of search.yaml: sismic ends the chart (configuration empty)
    assert b.ctl.fired() == ["Test for Hill->Climb Hill"]
    assert b.ctl.states() == [""]
    assert b.wheels == (0, 0)
    b2 = Bench()
    b2.tick(wall=1)
    assert b2.tick(accelX=0.1, accelY=0.0999) == "Test for Hill"


def test_test_for_hill_to_turn_on_strong_wall_signal_marks_and_chooses() -> None:
    b = Bench()
    b.tick(wall=1)
    assert b.tick(wallSignal=499) == "Test for Hill"
    assert b.tick(wallSignal=500, netDistance=350) == "Turn"
    c = 80
    # 350 mm driven: x = 1 (cell 81); the track marks i = 0 (i < 1) and the end cell 81. The obstacle
    # 200 mm ahead is step round(200 / 350) -> 1 of the ray from the centre of cell 81: cell 82
    assert b.grid[82, c] == -1 and b.grid[80, c] == 1 and b.grid[81, c] == 1
    target = b.ctx["target"]
    assert b.ctx["blocked"] == 0.0
    assert target != 0.0 and abs(target) % 20.0 == 0.0  # a 20-degree direction, not the blocked one
    assert b.ctx["turn_sign"] == (1 if target > 0 else -1)


def test_turn_to_drive_within_tolerance_either_way() -> None:
    b = Bench()
    b.tick(wall=1)
    b.tick(wallSignal=600)
    target, sign = b.ctx["target"], b.ctx["turn_sign"]
    assert b.wheels == (-sign * 50, sign * 50)
    assert b.tick(netAngle=int(target) - sign * 5) == "Turn"
    assert b.tick(netAngle=int(target) - sign * 1) == "Drive"  # 1 deg short: within TURN_TOLERANCE
    assert b.ctx["h0"] == float(int(target) - sign)


@pytest.mark.parametrize("convention", ["thesis", "lab"])
def test_bump_backup_to_bump_turn_after_25_mm(convention: str) -> None:
    b = Bench()
    b.tick(netDistance=100)
    b.tick(bumpLeft=1)
    b.tick(bumpLeft=0)
    back = (lambda mm: 100 + mm) if convention == "thesis" else (lambda mm: 100 - mm)  # SPEC §3
    assert b.tick(netDistance=back(24)) == "Bump Backup"
    assert b.tick(netDistance=back(25)) == "Bump Turn"
    assert b.wheels == (-50, 50)  # counter-clockwise, sweeping the wall sensor onto the obstacle
    assert b.ctx["x"] == pytest.approx((100 - 25) / 350.0)


def test_bump_turn_to_turn_on_wall_signal() -> None:
    b = Bench()
    b.tick(bumpLeft=1)
    b.tick(bumpLeft=0, netDistance=30)
    b.tick(netAngle=10)
    assert b.tick(netAngle=30, wallSignal=700) == "Turn"
    assert b.ctl.fired() == ["Bump Turn->Turn#1"]  # the first of the two Bump Turn -> Turn (wall signal)
    assert b.ctx["blocked"] == 0.0  # the heading that bumped, not the one facing the obstacle now
    # the obstacle is where the wall sensor sees it: heading 30 + WALL_SENSOR_ANGLE (-40) = -10 deg,
    # step 1 of that ray from the centre of the robot's cell 80: (1, tan(-10) = -0.18) -> cell (81, 80)
    assert b.grid[81, 80] == -1 and int((b.grid == -1).sum()) == 1


def test_bump_turn_gives_up_after_the_limit() -> None:
    b = Bench()
    b.tick(bumpRight=1)
    b.tick(bumpRight=0, netDistance=30)
    assert b.tick(netAngle=89) == "Bump Turn"
    assert b.tick(netAngle=90) == "Turn"


def test_heading_wraps_across_180_under_thesis_odometry() -> None:
    b = Bench()
    b.tick(netAngle=170)  # driving at 170 deg
    b.tick(wall=1)
    assert b.ctx["h0"] == 170.0
    b.tick(netDistance=350, netAngle=-179)  # thesis netAngle wraps to -179
    assert b.tick(wall=0) == "Drive"
    assert b.ctx["x"] == pytest.approx(-0.984807753, abs=1e-8)
    assert b.ctx["h0"] == -179.0
