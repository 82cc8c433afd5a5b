"""Closed-loop missions of the sismic controller in the thesis's worlds.

Clean sensors, thesis settings (20°, 350 mm, 40 mm/s), the start jittered by 2 cm / 2°
(``sim.mission.start_jitter``, as the sweeps do). Seeds picked from
``benchmarks/mission_outcomes.py`` runs where the hill is found early, to keep the tests fast; the
benchmark prints the rates over many seeds (docs/navigation.md)."""

from __future__ import annotations

import math

import pytest

from runtime.sismic_controller import SismicController
from runtime.trace_properties import check_trace

load_world = pytest.importorskip("sim.world.builtin").load_world
mission = pytest.importorskip("sim.mission")


def jittered(world_name: str, seed: int, max_time: float):
    world = load_world(world_name)
    pose = mission.start_jitter(world, seed=seed, position_sd=0.02, heading_sd=math.radians(2.0))
    return mission.run_missions(world, SismicController(1), seeds=[seed], max_time=max_time,
                                start_poses=[pose], record=True)[0]


def test_nhc3_finds_climbs_and_descends_the_hill() -> None:
    # jitter seed 18: hill found at ~108.6 s, mission complete at ~368 s (thesis: 1453* s)
    result = jittered("nhc3", 18, 500.0)
    assert result.outcome == "success"
    assert result.search_time is not None and 100.0 < result.search_time < 120.0
    assert result.search_time < result.mission_time < 400.0
    assert check_trace(result.trace) == []
    states = set(result.trace.states())
    assert {"Drive", "Test for Hill", "Turn", "Search Up Right", "Drive Up", "Turn Down", "Drive Down",
            "Done"} <= states


def test_nhc1_finds_the_hill_after_walls_and_bumps() -> None:
    # jitter seed 25: hill found at ~780 s, mission complete at ~985 s (thesis: 655.8* s). Before the
    # obstacle-marking fix every NHC1 run ended "stuck" in a two-heading cycle against a wall.
    result = jittered("nhc1", 25, 1100.0)
    assert result.outcome == "success"
    assert result.search_time is not None and 700.0 < result.search_time < 860.0
    assert check_trace(result.trace) == []
    states = set(result.trace.states())
    assert {"Bump Backup", "Bump Turn", "Turn", "Test for Hill", "Done"} <= states


def test_batch_runs_are_independent_robots() -> None:
    ctl = SismicController(2)
    results = mission.run_missions(load_world("nhc3"), ctl, seeds=[0, 1], max_time=60.0)
    assert [r.outcome for r in results] == ["timeout", "timeout"]
    assert ctl.navigation[0].grid is not ctl.navigation[1].grid
    assert ctl.states()[0] == ctl.states()[1]  # clean sensors: the same mission
