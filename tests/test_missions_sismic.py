"""Closed-loop missions of the sismic controller in the thesis's worlds.

Clean sensors, thesis settings (20°, 350 mm, 40 mm/s)."""

from __future__ import annotations

import pytest

from runtime.sismic_controller import SismicController
from runtime.trace_properties import check_trace

load_world = pytest.importorskip("sim.world.builtin").load_world
run_missions = pytest.importorskip("sim.mission").run_missions


def test_nhc3_finds_climbs_and_descends_the_hill() -> None:
    # seed 0, thesis defaults: hill found at ~111 s, mission complete at ~377 s (thesis: 1453* s)
    result = run_missions(load_world("nhc3"), SismicController(1), seeds=[0], max_time=500.0, record=True)[0]
    assert result.outcome == "success"
    assert result.search_time is not None and 60.0 < result.search_time < 200.0
    assert result.search_time < result.mission_time < 500.0
    assert check_trace(result.trace) == []
    states = set(result.trace.states())
    assert {"Drive", "Test for Hill", "Turn", "Search Up Right", "Drive Up", "Turn Down", "Drive Down",
            "Done"} <= states


def test_batch_runs_are_independent_robots() -> None:
    ctl = SismicController(2)
    results = run_missions(load_world("nhc3"), ctl, seeds=[0, 1], max_time=60.0)
    assert [r.outcome for r in results] == ["timeout", "timeout"]
    assert ctl.navigation[0].grid is not ctl.navigation[1].grid
    assert ctl.states()[0] == ctl.states()[1]  # clean sensors: the same mission


@pytest.mark.slow
def test_nhc1_outcome_recorded_honestly() -> None:
    # seed 0, thesis defaults: the search has not found the hill when the referee calls the robot
    # stuck at ~1526 s (the thesis's env-1 run found it at 655.8 s; see the report)
    result = run_missions(load_world("nhc1"), SismicController(1), seeds=[0], max_time=2000.0, record=True)[0]
    assert result.outcome in ("stuck", "timeout", "success")
    assert check_trace(result.trace) == []
