"""Robots of different worlds in one batch (issue 9, "Speed of the step"): every robot's results and
trace are bit-identical to running it alone in its world, and a sweep's grouped tasks store the rows
the tasks give one by one."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from hillclimb.experiments.executor import plan_tasks
from hillclimb.experiments.spec import load_spec
from hillclimb.experiments.tasks import group_tasks, run_task, run_task_group
from sim.controllers import create_controller
from sim.mission import MissionResult, run_missions
from sim.world.builtin import load_world
from sim.world.generate import generate_world

TRACE_FIELDS = ("time", "pose", "inputs", "left", "right", "phase", "state", "fired")


def _alone(world: Any, seed: int, cap: float, *, record: bool) -> MissionResult:
    (result,) = run_missions(world, create_controller("c", n=1), seeds=[seed], faults="thesis", max_time=cap,
                             record=record)
    return result


def _same(batched: MissionResult, alone: MissionResult) -> None:
    assert batched.to_dict() == alone.to_dict()
    assert batched.distance.hex() == alone.distance.hex()


def test_generated_worlds_in_one_batch_match_each_alone() -> None:
    """8 generated worlds, one robot each, closed loop (C core inside the numba loop), 300 s with
    thesis faults: the same outcome, ticks, collisions and distance to the last bit as alone."""
    worlds = [generate_world(seed=s) for s in range(8)]
    seeds = [11 + s for s in range(8)]
    batched = run_missions(worlds, create_controller("c", n=8), seeds=seeds, faults="thesis", max_time=300.0)
    alone = [_alone(w, s, 300.0, record=False) for w, s in zip(worlds, seeds, strict=True)]
    for b, a in zip(batched, alone, strict=True):
        _same(b, a)
    assert len({r.outcome for r in alone}) > 1 or len({r.ticks for r in alone}) > 1  # not 8 copies of one run


def test_interleaved_worlds_traces_match_each_alone() -> None:
    """Robots of three worlds interleaved (the kernel switches world between neighbours), recorded
    tick by tick: every trace array is identical to the robot's trace alone."""
    nhc1, nhc3, gen = load_world("nhc1"), load_world("nhc3"), generate_world(seed=5)
    worlds = [nhc1, gen, nhc3, gen, nhc1]
    seeds = [1, 2, 3, 4, 5]
    batched = run_missions(worlds, create_controller("c", n=5), seeds=seeds, faults="thesis", max_time=40.0,
                           record=True)
    for world, seed, b in zip(worlds, seeds, batched, strict=True):
        a = _alone(world, seed, 40.0, record=True)
        _same(b, a)
        assert b.trace is not None and a.trace is not None
        assert b.trace.metadata["world"] == world.name
        for name in TRACE_FIELDS:
            assert np.array_equal(getattr(b.trace, name), getattr(a.trace, name)), name


SPEC = """\
name: grouped-small
controller: {kind: c}
worlds: [nhc1, {generate: {seeds: [20, 25]}}]
seeds: 2
faults: thesis
start_jitter: {position_sd: 0.02, heading_sd_deg: 2.0}
max_time: 120
batch: 2
"""


def _result(row: dict[str, Any]) -> dict[str, Any]:
    return {k: v for k, v in row.items() if k != "run_time"}


def test_grouped_tasks_store_the_rows_of_each_task(tmp_path: Path) -> None:
    """A sweep groups the tasks that differ only in world into one batch: the rows are those of the
    tasks run one by one (all columns but the wall time per run)."""
    path = tmp_path / "spec.yaml"
    path.write_text(SPEC)
    spec = load_spec(path)
    tasks = plan_tasks(spec, set())
    assert len(tasks) == 6
    groups = group_tasks(tasks, robots=8)
    assert [len(g) for g in groups] == [4, 2]  # 8 runs, then the remaining 4
    assert [t for g in groups for t in g] == tasks
    grouped = [_result(r) for g in groups for r in run_task_group(g)]
    alone = [_result(r) for t in tasks for r in run_task(t)]
    assert grouped == alone


def test_one_world_per_seed_or_a_clear_error() -> None:
    import pytest

    from hillclimb.errors import SimulationError
    from sim.engine import Simulator

    nhc1 = load_world("nhc1")
    with pytest.raises(SimulationError, match="expected one world or 3 worlds") as err:
        Simulator([nhc1, nhc1], seeds=[1, 2, 3])
    assert err.value.location.field == "world"
    with pytest.raises(SimulationError, match="expected one world"):
        Simulator([nhc1, "nhc3"], seeds=[1, 2])  # type: ignore[list-item]
