"""The improved chart's eighth-round option RAY_MIN_FREE (docs/navigation.md), closed loop.

Figure 3.5 prices a ray that meets an obstacle mark at the grid's highest count per missing cell. Late in a
long search that count is 20 and more, so every ray into a room interior fenced by a few marks costs more
than one along the robot's own corridors: on design world ``mixed`` 2134 (seed 0, thesis faults, 5 cm /
10 deg jitter) the robot comes near the hill once, at 28 s, and times out. With RAY_MIN_FREE 3 a ray that
runs 3 cells free is scored by the mean visits of its cells and the robot goes in. Held-out worlds are not
used here.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import shapely
from shapely.geometry import Polygon

from hillclimb.experiments.spec import load_spec
from hillclimb.experiments.tasks import MissionTask, run_missions_of
from sim.config import SimConfig
from sim.mission import MissionResult
from sim.world.generate import generate_world
from tests.chart_bench import design_lockstep

WORLD = 2134


def mission(setting: str, max_time: float = 3600.0) -> MissionResult:
    """Seed 0 of design world 2134 as the sweep ``improved-ablation-round8`` runs it under ``setting``."""
    task = MissionTask.find(load_spec("improved-ablation-round8"), WORLD, setting)
    (result,) = run_missions_of(dataclasses.replace(task, max_time=max_time), record=True)
    return result


def hill_distance(result: MissionResult) -> np.ndarray:
    """Per tick, the distance (m) from the robot's centre to the hill board's outline seen from above."""
    assert result.trace is not None
    hill = generate_world(seed=WORLD, family="mixed").hill()
    assert hill is not None
    outline = Polygon(hill.corners()[:, :2])
    return np.asarray(shapely.distance(outline, shapely.points(result.trace.pose[:, :2])))


def test_the_thesis_score_never_sends_the_robot_back_to_the_hill() -> None:
    result = mission("")
    assert result.outcome == "timeout" and result.search_time is None
    assert result.trace is not None
    near = result.trace.time[hill_distance(result) < 0.3]
    assert near.size and near.max() < 60.0  # one pass in the first minute, then an hour elsewhere


def test_scoring_free_rays_by_their_mean_reaches_it() -> None:
    result = mission("RAY_MIN_FREE=3")
    assert result.outcome == "success"
    assert result.search_time is not None and result.search_time > 60.0


def test_sismic_and_c_agree_with_ray_min_free() -> None:
    """Lockstep (generator.equivalence) on design world 2134 with RAY_MIN_FREE 3 for 1 200 s: past the first
    grid choice the mean score decides differently from Figure 3.5 (at 1 099.9 s; the two C runs are
    compared first, so the lockstep is known to cover the new branch)."""
    until = 1200.0
    thesis, option = mission("", until), mission("RAY_MIN_FREE=3", until)
    assert thesis.trace is not None and option.trace is not None
    n = min(len(thesis.trace.time), len(option.trace.time))
    differ = np.flatnonzero(np.any(thesis.trace.pose[:n] != option.trace.pose[:n], axis=1))
    assert differ.size and thesis.trace.time[differ[0]] < until - 50.0
    config = SimConfig()
    lockstep = design_lockstep(WORLD, {"RAY_MIN_FREE": "3"}, until)
    assert lockstep.divergence is None, lockstep.divergence
    assert int(lockstep.compared[0]) >= int(until / config.dt) - 1
