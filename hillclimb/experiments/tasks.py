"""The unit of work a sweep sends to a worker: several seeds of one setting on one world, run together
in the simulator's batch mode (issue 6: batching keeps scheduling overhead small).

A task is a small frozen dataclass (picklable for process pools and Dask); :func:`run_task` is a plain
module-level function, so any ``concurrent.futures`` executor can run it. Each run depends only on
(spec, setting, world, seed), never on which other seeds share its batch.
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
    from sim.controllers import create_controller
    from sim.mission import run_missions

    world = load_task_world(task.world)
    config, profile = sim_of(task)
    controller = create_controller(
        task.controller,
        n=len(task.seeds),
        chart=None if task.chart is None else Path(task.chart),
        params=controller_params(task.setting),
        contracts=task.contracts,
        seed=0,
    )
    return list(
        run_missions(
            world,
            controller,
            seeds=list(task.seeds),
            config=config,
            faults=profile,
            max_time=task.max_time,
            start_poses=_start_poses(task, world),
            record=record,
        )
    )


@lru_cache(maxsize=1)
def _versions() -> tuple[str, str, str]:
    def version(dist: str) -> str:
        try:
            return metadata.version(dist)
        except metadata.PackageNotFoundError:
            return "unknown"

    return version("hillclimb"), version("sismic"), version("numpy")


def _number(value: Any) -> float | None:
    return None if value is None else float(value)


def run_task(task: MissionTask) -> list[dict[str, Any]]:
    """Run one task and return its result rows (the columns of :data:`store.RUN_COLUMNS`).

    ``run_time`` is the task's wall time divided by its number of runs: the runs of a batch advance in
    lockstep, so a per-run wall time does not exist.
    """
    t0 = time.perf_counter()
    results = run_missions_of(task)
    per_run = (time.perf_counter() - t0) / max(1, len(results))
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
