"""The improved controller's ninth-round change BLIND_FOLLOW (docs/improved.md), driven tick by tick with
scripted inputs under sismic (tests/chart_bench.py, as tests/test_improved_follow_loop.py): a bump whose
obstacle the wall sensor never sees while Bump Turn turns BUMP_TURN_LIMIT (an obstacle below the sensor,
mostly a ramp board's low side) is followed, starting with the veer toward it (an option,
not the default: it lost on its fresh sets); the default turns to the grid's heading (the eighth round)."""

from __future__ import annotations

import dataclasses

from chart_bench import design_lockstep
from test_improved_follow_loop import bump_to_bump_turn
from test_improved_recovery import Bench

from hillclimb.experiments.spec import load_spec
from hillclimb.experiments.tasks import MissionTask, run_missions_of
from sim.config import SimConfig
from sim.mission import MissionResult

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


def test_closed_loop_the_unseen_low_corner_is_followed_onto_the_foot() -> None:
    """Design world 2039 (seed 0, as improved-ablation-round9 runs it): at 80.2 s a grid leg bumps the hill
    board's low corner and Bump Turn turns 90 deg without a wall signal. The eighth round's chart turns to
    the grid (the climb begins at 308 s); with BLIND_FOLLOW the robot veers toward the corner and is on the
    foot within 10 s. Then sismic and C in lockstep over the same 100 s (generator.equivalence)."""
    spec = load_spec("improved-ablation-round9")
    runs: dict[str, MissionResult] = {}
    for key in ("BLIND_FOLLOW=false", "BLIND_FOLLOW=true"):
        task = dataclasses.replace(MissionTask.find(spec, 2039, key), max_time=400.0)
        (runs[key],) = run_missions_of(task, record=True)
    off, on = runs["BLIND_FOLLOW=false"], runs["BLIND_FOLLOW=true"]
    assert off.search_time is not None and off.search_time > 300.0
    assert on.search_time is not None and 80.0 < on.search_time < 90.0
    assert on.trace is not None
    labels = list(on.trace.state_labels)
    before = on.trace.state[on.trace.time < on.search_time]
    blind = [i for i in range(1, len(before)) if labels[before[i - 1]] == "Bump Turn"
             and labels[before[i]] == "Follow Toward"]
    assert len(blind) == 1  # the follow that reached the foot began as a blind one
    config = SimConfig()
    lockstep = design_lockstep(2039, {"BLIND_FOLLOW": "true"}, 100.0)
    assert lockstep.divergence is None, lockstep.divergence
    assert int(lockstep.compared[0]) >= int(on.search_time / config.dt)
