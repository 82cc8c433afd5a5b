"""The unit of work a sweep sends to a worker: several seeds of one setting on one world, run together
in the simulator's batch mode (issue 6: batching keeps scheduling overhead small).

A task is a small frozen dataclass (picklable for process pools and Dask); :func:`run_task` is a plain
module-level function, so any ``concurrent.futures`` executor can run it. Each run depends only on
(spec, setting, world, seed), never on which other seeds share its batch; tasks that differ only in
world run as one batch of robots of different worlds (:func:`group_tasks`, issue 9).
"""

from __future__ import annotations

import json
import math
import time
from dataclasses import dataclass
from functools import lru_cache
from importlib import metadata
from pathlib import Path
from typing import Any

from hillclimb.errors import ExperimentError
from hillclimb.experiments.spec import ExperimentSpec, Setting, WorldRef, split_setting


@dataclass(frozen=True)
class MissionTask:
    """Seeds of one (setting, world) of one spec, and everything a worker needs to run them."""

    spec_hash: str
    spec_name: str
    controller: str
    chart: str | None
    contracts: bool
    setting: Setting
    world: WorldRef
    seeds: tuple[int, ...]
    faults: str
    position_sd: float
    heading_sd_deg: float
    max_time: float
    #: the spec's simulator settings (``sim:`` block), applied before the setting's own ``sim.*`` keys
    sim: tuple[tuple[str, Any], ...] = ()

    @classmethod
    def of(
        cls, spec: ExperimentSpec, setting: Setting, world: WorldRef, seeds: tuple[int, ...]
    ) -> MissionTask:
        return cls(
            spec.hash,
            spec.name,
            spec.controller,
            spec.chart,
            spec.contracts,
            setting,
            world,
            seeds,
            spec.faults,
            spec.position_sd,
            spec.heading_sd_deg,
            spec.max_time,
            spec.sim,
        )

    @classmethod
    def find(cls, spec: ExperimentSpec, world_seed: int, setting_key: str = "",
             seeds: tuple[int, ...] = (0,)) -> MissionTask:
        """The task of the spec's generated world ``world_seed`` under the setting whose key is
        ``setting_key`` (a stored row's ``setting_key``; ``""``: the chart's defaults), to re-run stored
        missions (with a trace) exactly as the sweep ran them."""
        world = next((w for w in spec.worlds if w.seed == world_seed), None)
        setting = next((s for s in spec.settings if s.key == setting_key), None)
        if world is None or setting is None:
            raise ExperimentError(f"spec {spec.name} has no generated world with seed {world_seed}"
                                  if world is None else f"spec {spec.name} has no setting {setting_key!r}")
        return cls.of(spec, setting, world, seeds)


@lru_cache(maxsize=64)
def load_task_world(ref: WorldRef) -> Any:
    """The world of a task, loaded once per worker process."""
    if ref.seed is not None:
        from sim.world.generate import generate_world

        return generate_world(seed=ref.seed, **dict(ref.params))
    from sim.world.builtin import load_world

    return load_world(ref.source)


def _start_poses(task: MissionTask, world: Any) -> list[Any] | None:
    if task.position_sd == 0.0 and task.heading_sd_deg == 0.0:
        return None
    from sim.mission import start_jitter

    return [
        start_jitter(
            world, seed=s, position_sd=task.position_sd, heading_sd=math.radians(task.heading_sd_deg)
        )
        for s in task.seeds
    ]


def controller_params(setting: Setting) -> dict[str, str] | None:
    """A setting's chart parameters as the controllers' ``NAME -> VALUE-string`` overrides (as
    ``--param`` gives them); its ``sim.*``/``faults.*`` keys are simulator settings (:func:`sim_of`)."""
    params, _ = split_setting(setting.as_dict())
    return {k: v if isinstance(v, str) else json.dumps(v) for k, v in params.items()} or None


def sim_of(task: MissionTask) -> tuple[Any, Any]:
    """The simulator settings and fault profile of a task: the spec's ``sim:`` block, then the
    setting's ``sim.*``/``faults.*`` keys, over the defaults and the named fault profile."""
    from sim.config import SimConfig, apply_settings
    from sim.faults import FaultProfile

    _, varied = split_setting(task.setting.as_dict())
    return apply_settings(dict(task.sim) | varied, SimConfig(), FaultProfile.named(task.faults))


def run_missions_of(task: MissionTask, *, record: bool = False) -> list[Any]:
    """Run the task's seeds in one batch; returns the simulator's ``MissionResult`` list."""
    return run_batch_of((task,), record=record)


def run_batch_of(tasks: tuple[MissionTask, ...], *, record: bool = False) -> list[Any]:
    """Run the seeds of ``tasks`` (which differ at most in world and seeds, :func:`group_tasks`) as one
    batch, each robot in its task's world; returns the ``MissionResult`` list in task, then seed order."""
    from sim.controllers import create_controller
    from sim.mission import run_missions

    first = tasks[0]
    worlds: list[Any] = []
    poses: list[Any] = []
    seeds: list[int] = []
    for task in tasks:
        world = load_task_world(task.world)
        worlds += [world] * len(task.seeds)
        poses += _start_poses(task, world) or [world.start] * len(task.seeds)
        seeds += task.seeds
    config, profile = sim_of(first)
    controller = create_controller(
        first.controller,
        n=len(seeds),
        chart=None if first.chart is None else Path(first.chart),
        params=controller_params(first.setting),
        contracts=first.contracts,
        seed=0,
    )
    return list(run_missions(worlds, controller, seeds=seeds, config=config, faults=profile,
                             max_time=first.max_time, start_poses=poses, record=record))


@lru_cache(maxsize=1)
def _versions() -> tuple[str, str, str]:
    def version(dist: str) -> str:
        try:
            return metadata.version(dist)
        except metadata.PackageNotFoundError:
            return "unknown"

    from hillclimb import DISTRIBUTION

    return version(DISTRIBUTION), version("sismic"), version("numpy")


def _number(value: Any) -> float | None:
    return None if value is None else float(value)


def run_task(task: MissionTask) -> list[dict[str, Any]]:
    """Run one task and return its result rows (the columns of :data:`store.RUN_COLUMNS`).

    ``run_time`` is the task's wall time divided by its number of runs: the runs of a batch advance in
    lockstep, so a per-run wall time does not exist.
    """
    t0 = time.perf_counter()
    results = run_missions_of(task)
    return task_rows(task, results, (time.perf_counter() - t0) / max(1, len(results)))


def _group_key(task: MissionTask) -> str:
    """Everything of a task but its world and seeds (as text: ``sim`` values need not be hashable):
    tasks with the same key can share a batch."""
    return repr((task.spec_hash, task.controller, task.chart, task.contracts, task.setting, task.faults,
                 task.position_sd, task.heading_sd_deg, task.max_time, task.sim))


def group_tasks(tasks: list[MissionTask], *, robots: int) -> list[tuple[MissionTask, ...]]:
    """Join tasks that differ only in world (and seeds) into groups of at most ``robots`` runs (the
    sweep passes the spec's ``batch``: a batch may now hold robots of several worlds), in order of
    each group's first task; a task with more runs stays alone. A group runs as one batch
    (:func:`run_task_group`; issue 9: a sweep over generated worlds has one run per world and task,
    which made every batch one robot)."""
    groups: list[list[MissionTask]] = []
    filling: dict[str, tuple[list[MissionTask], int]] = {}
    for task in tasks:
        key = _group_key(task)
        group, size = filling.get(key, (None, 0))
        if group is None or size + len(task.seeds) > robots:
            group, size = [], 0
            groups.append(group)
        group.append(task)
        filling[key] = (group, size + len(task.seeds))
    return [tuple(g) for g in groups]


def run_task_group(tasks: tuple[MissionTask, ...]) -> list[dict[str, Any]]:
    """Run a group of :func:`group_tasks` as one batch and return the rows of all its tasks — the rows
    :func:`run_task` gives for each (a robot's results never depend on its batch, whatever the world
    of the others), but ``run_time``, the group's wall time per run.

    A controller error ends every run of its batch (:func:`sim.mission.run_missions`), so a group with
    an ``error`` run is run again task by task: its rows are then exactly those of ungrouped tasks."""
    if len(tasks) == 1:
        return run_task(tasks[0])
    t0 = time.perf_counter()
    results = run_batch_of(tasks)
    if any(r.outcome == "error" for r in results):
        return [row for task in tasks for row in run_task(task)]
    per_run = (time.perf_counter() - t0) / len(results)
    rows: list[dict[str, Any]] = []
    k = 0
    for task in tasks:
        rows += task_rows(task, results[k:k + len(task.seeds)], per_run)
        k += len(task.seeds)
    return rows


def task_rows(task: MissionTask, results: list[Any], per_run: float) -> list[dict[str, Any]]:
    """The result rows of a task's runs (``per_run``: wall time per run, s)."""
    hc, sismic, numpy = _versions()
    rows = []
    for seed, r in zip(task.seeds, results, strict=True):
        detail = getattr(r, "detail", None)
        rows.append(
            {
                "spec_hash": task.spec_hash,
                "spec_name": task.spec_name,
                "setting_key": task.setting.key,
                "setting_json": json.dumps(task.setting.as_dict(), sort_keys=True),
                "world": task.world.label,
                "seed": int(seed),
                "outcome": str(r.outcome),
                "search_time": _number(r.search_time),
                "mission_time": _number(r.mission_time),
                "collisions": int(r.collisions),
                "distance": _number(r.distance),
                "ticks": int(r.ticks),
                "run_time": per_run,
                "controller": task.controller,
                "hillclimb_version": hc,
                "sismic_version": sismic,
                "numpy_version": numpy,
                "detail": None if detail in (None, "") else str(detail),
            }
        )
    return rows
