"""Referee outcomes on scripted controllers, traces, determinism, and bad settings."""

from __future__ import annotations

import math

import numpy as np
import pytest
from test_sim_support import RAMP_LENGTH, drive, open_world, ramp_world, script

from hillclimb.errors import SimulationError, TraceError
from sim.bounce import BounceController
from sim.config import SimConfig
from sim.controllers import create_controller
from sim.engine import Simulator
from sim.faults import FaultProfile
from sim.interface import PHASE_CLIMB, PHASE_DONE, PHASE_SEARCH
from sim.mission import run_missions, start_jitter
from sim.trace import Trace
from sim.world.model import Box, StartPose, World

S, C, D = PHASE_SEARCH, PHASE_CLIMB, PHASE_DONE


def at(seconds: float) -> float:
    """The time of the control period a script segment boundary falls on (15 ms ticks)."""
    return round(seconds / 0.015) * 0.015


def one(world, ctl, *, seconds=120.0, **kw):  # type: ignore[no-untyped-def]
    return run_missions(world, ctl, seeds=[0], max_time=seconds, **kw)[0]


def test_success_climb_to_the_top_and_back() -> None:
    # 0.5 m to the foot, up 1.85 m of slope (top zone 0.2 m), back down the same way, then Done
    up = (0.5 + 1.85) / 0.2
    ctl = script((4.0, 200, 200, S), (up - 4.0, 200, 200, C), (1.0, 0, 0, C), (up + 0.5, -200, -200, C),
                 (1.0, 0, 0, D))
    res = one(ramp_world(), ctl)
    assert res.outcome == "success"
    assert res.search_time == pytest.approx(at(4.0))
    assert res.mission_time == pytest.approx(at(4.0) + at(up - 4.0) + at(1.0) + at(up + 0.5))  # at Done
    assert res.collisions == 0


def test_false_hill_when_climbing_on_flat_ground() -> None:
    res = one(open_world(), script((1.0, 100, 100, S), (5.0, 100, 100, C)))
    assert res.outcome == "false_hill" and res.search_time == res.mission_time == pytest.approx(at(1.0))
    # without ending early the run goes on until Done and is still a false hill
    res = one(open_world(), script((1.0, 100, 100, S), (1.0, 0, 0, C), (1.0, 0, 0, D)),
              config=SimConfig(end_on_false_hill=False))
    assert res.outcome == "false_hill" and res.mission_time == pytest.approx(at(1.0) + at(1.0))


def test_done_without_a_ramp_is_a_false_hill_and_done_below_the_top_is_a_failed_climb() -> None:
    assert one(open_world(), script((1.0, 100, 100, S), (1.0, 0, 0, D))).outcome == "false_hill"
    # onto the ramp (C once on it), 0.5 m up, back down, Done: the top was never reached
    ctl = script((4.0, 200, 200, S), (1.0, 0, 0, C), (6.0, -200, -200, C), (1.0, 0, 0, D))
    assert one(ramp_world(), ctl).outcome == "climb_failed"


def test_fell_timeout_stuck_and_error() -> None:
    fell = one(ramp_world(), script(drive(300)))
    assert fell.outcome == "fell" and fell.mission_time < (0.5 + RAMP_LENGTH) / 0.3 + 1
    timeout = one(open_world(), script((1e9, 100, 200, S)), seconds=10.0)
    assert (timeout.outcome, timeout.ticks) == ("timeout", 667)  # the first tick at or past 10 s
    assert timeout.mission_time == pytest.approx(667 * 0.015)
    stuck = one(open_world(), script(drive(0)), config=SimConfig(stuck_time=5.0))
    assert stuck.outcome == "stuck" and stuck.mission_time == pytest.approx(334 * 0.015)

    class Broken(BounceController):
        def step(self, inputs, active):  # type: ignore[no-untyped-def]
            if inputs["netDistance"][0] > 100:
                raise ZeroDivisionError("boom")
            return super().step(inputs, active)

    err = one(open_world(), Broken(1))
    assert err.outcome == "error" and "ZeroDivisionError: boom" in err.detail
    # 100 mm at 200 mm/s, plus the time lost accelerating: v / (2a)
    assert err.mission_time == pytest.approx(0.1 / 0.2 + 0.2 / (2 * SimConfig().wheel_accel), abs=0.05)


def box_world() -> World:
    blocks = (Box("b1", (1.0, 0.5, 0.1), (0, 0, 1), 0.4, (0.4, 0.3, 0.2)),
              Box("b2", (-1.2, -0.8, 0.1), (0, 0, 1), 0.0, (0.5, 0.5, 0.2)))
    return World(name="boxes", arena=(-2.0, -2.0, 2.0, 2.0), start=StartPose(0.0, 0.0, 0.3), boxes=blocks)


def test_same_seed_same_trace_and_batches_equal_single_runs(tmp_path) -> None:  # type: ignore[no-untyped-def]
    world = box_world()
    seeds = [3, 11, 42]
    kw = {"faults": "thesis", "max_time": 60.0, "record": True}
    batch = run_missions(world, BounceController(3), seeds=seeds, **kw)
    singles = [run_missions(world, BounceController(1), seeds=[s], **kw)[0] for s in seeds]
    again = run_missions(world, BounceController(1), seeds=[11], **kw)[0]
    assert len({r.collisions for r in batch}) > 1  # the seeds really differ
    for b, s in zip(batch, singles, strict=True):
        assert b.to_dict() == s.to_dict()
        assert np.array_equal(b.trace.inputs, s.trace.inputs)
        assert np.array_equal(b.trace.pose, s.trace.pose)
        assert b.trace.states() == s.trace.states() and b.trace.transitions() == s.trace.transitions()
    assert np.array_equal(again.trace.inputs, singles[1].trace.inputs)
    # the thesis profile's noise is there
    assert np.std(batch[0].trace.inputs["accelX"]) > 0.005


def test_trace_round_trip_and_bad_files(tmp_path) -> None:  # type: ignore[no-untyped-def]
    res = run_missions(box_world(), BounceController(1), seeds=[5], max_time=20.0, record=True)[0]
    path = res.trace.save(tmp_path / "run")
    assert path.name == "run.npz"
    back = Trace.load(path)
    assert len(back) == len(res.trace) == res.ticks
    for name in ("time", "pose", "inputs", "left", "right", "phase", "state", "fired"):
        assert np.array_equal(getattr(back, name), getattr(res.trace, name)), name
    assert back.states() == res.trace.states() and "backup" in back.states()
    assert back.metadata["seed"] == 5 and back.metadata["outcome"] == "timeout"
    assert back.metadata["config"]["dt"] == 0.015
    (tmp_path / "junk.npz").write_bytes(b"not a zip")
    with pytest.raises(TraceError, match="junk.npz"):
        Trace.load(tmp_path / "junk.npz")
    np.savez(tmp_path / "other.npz", format=np.array("something"))
    with pytest.raises(TraceError, match="not a hillclimb trace"):
        Trace.load(tmp_path / "other.npz")
    with pytest.raises(TraceError, match="no such file"):
        Trace.load(tmp_path / "missing.npz")


@pytest.mark.parametrize(("field", "value"), [
    ("dt", 0.0), ("dt", -1.0), ("dt", math.nan), ("substeps", 0), ("substeps", 1.5), ("odometry", "signed"),
    ("wheel_accel", -1.0), ("max_wheel_speed", 600.0), ("contact_decel_time", 0.0), ("wall_threshold", 5000),
    ("play_presses", (-1.0,)), ("bump_both_deg", 95.0), ("stuck_time", "long"),
])
def test_bad_config_values(field: str, value: object) -> None:
    with pytest.raises(SimulationError) as info:
        SimConfig(**{field: value})
    assert info.value.location.field == field


def test_bad_values_elsewhere() -> None:
    with pytest.raises(SimulationError, match="unknown simulator setting"):
        SimConfig.from_dict({"dtt": 0.1})
    with pytest.raises(SimulationError, match="probability"):
        FaultProfile(spurious_bump_rate=2.0)
    with pytest.raises(SimulationError, match="clean, thesis"):
        FaultProfile.named("noisy")
    with pytest.raises(SimulationError, match="bounce, sismic, c"):
        create_controller("fuzzy", n=1)
    with pytest.raises(SimulationError, match="seed"):
        Simulator(open_world(), seeds=[])
    with pytest.raises(SimulationError, match="2 robots but 3 seeds"):
        run_missions(open_world(), BounceController(2), seeds=[1, 2, 3])
    with pytest.raises(SimulationError, match="max_time"):
        Simulator(open_world(), seeds=[1], max_time=0)


def test_start_jitter_is_seeded_and_clear_of_obstacles() -> None:
    world = box_world()
    a = start_jitter(world, seed=1, position_sd=0.5, heading_sd=0.5)
    assert a == start_jitter(world, seed=1, position_sd=0.5, heading_sd=0.5)
    assert a != start_jitter(world, seed=2, position_sd=0.5, heading_sd=0.5)
    poses = [start_jitter(world, seed=s, position_sd=1.0, heading_sd=0.0) for s in range(30)]
    sim = Simulator(world, seeds=list(range(30)), start_poses=poses)
    assert not sim.inputs["bumpLeft"].any() and not sim.inputs["bumpRight"].any()
    assert all(-2 + 0.165 < p.x < 2 - 0.165 and -2 + 0.165 < p.y < 2 - 0.165 for p in poses)
