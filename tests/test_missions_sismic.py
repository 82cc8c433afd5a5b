"""Closed-loop missions of the sismic controller in the thesis's worlds.

Clean sensors, thesis settings (20°, 350 mm, 40 mm/s), the start jittered by 2 cm / 2°
(``sim.mission.start_jitter``, as the sweeps do). Seeds picked from
``benchmarks/mission_outcomes.py`` runs where the hill is found early, to keep the tests fast; the
benchmark prints the rates over many seeds (docs/navigation.md). The times changed with issue 9
(Drive marks its track along its final heading, the climb's search sweeps; same seeds)."""

from __future__ import annotations

import math

import sim.mission as mission
from runtime.sismic_controller import SismicController
from runtime.trace_properties import check_trace
from sim.interface import PHASE_CLIMB
from sim.world.builtin import load_world


def jittered(world_name: str, seed: int, max_time: float):
    world = load_world(world_name)
    pose = mission.start_jitter(world, seed=seed, position_sd=0.02, heading_sd=math.radians(2.0))
    return mission.run_missions(world, SismicController(1), seeds=[seed], max_time=max_time,
                                start_poses=[pose], record=True)[0]


def test_nhc3_finds_climbs_and_descends_the_hill() -> None:
    # jitter seed 3: hill found at ~820.2 s, mission complete at ~1002.8 s (thesis: 1453* s)
    result = jittered("nhc3", 3, 1200.0)
    assert result.outcome == "success"
    assert result.search_time is not None and 810.0 < result.search_time < 830.0
    assert result.search_time < result.mission_time < 1020.0
    assert check_trace(result.trace) == []
    states = set(result.trace.states())
    assert {"Drive", "Test for Hill", "Turn", "Search Up Right", "Drive Up", "Turn Down", "Drive Down",
            "Done"} <= states


def test_nhc1_finds_the_hill_after_walls_and_bumps() -> None:
    # jitter seed 32: hill found at ~780.7 s, mission complete at ~970.5 s (thesis: 655.8* s). Before the
    # obstacle-marking fix every NHC1 run ended "stuck" in a two-heading cycle against a wall.
    result = jittered("nhc1", 32, 1200.0)
    assert result.outcome == "success"
    assert result.search_time is not None and 770.0 < result.search_time < 790.0
    assert check_trace(result.trace) == []
    states = set(result.trace.states())
    assert {"Bump Backup", "Bump Turn", "Turn", "Test for Hill", "Done"} <= states


def test_batch_runs_are_independent_robots() -> None:
    ctl = SismicController(2)
    results = mission.run_missions(load_world("nhc3"), ctl, seeds=[0, 1], max_time=60.0)
    assert [r.outcome for r in results] == ["timeout", "timeout"]
    assert ctl.navigation[0].grid is not ctl.navigation[1].grid
    assert ctl.states()[0] == ctl.states()[1]  # clean sensors: the same mission


def test_at_100_mm_s_a_collision_in_test_for_hill_is_taken_for_the_hill() -> None:
    # Thesis 4.3: "at this speed, the acceleration when colliding with an obstacle will be so big that
    # the control algorithm believes it has found the hill". Test for Hill drives at 50 mm/s; the 30 ms
    # collision deceleration reads as ax² + ay² ≈ 0.029 ≥ 0.02 on flat ground.
    world = load_world("nhc3")
    result = mission.run_missions(world, SismicController(1, params={"DRIVE_SPEED": "100"}), seeds=[1],
                                  max_time=300.0, record=True)[0]
    assert result.outcome == "false_hill"
    trace = result.trace
    states = trace.states()
    k = states.index("Climb Hill")  # the tick whose inputs made the search machine take the hill
    assert states[k - 1] == "Test for Hill" and trace.pose[k, 4] == 0  # on the floor
    assert trace.phase[k + 1] == PHASE_CLIMB
    tilt = trace.inputs["accelX"][k] ** 2 + trace.inputs["accelY"][k] ** 2
    assert tilt >= 0.02
    assert result.collisions >= 1


def test_at_40_mm_s_the_same_start_finds_no_false_hill() -> None:
    world = load_world("nhc3")
    result = mission.run_missions(world, SismicController(1), seeds=[1], max_time=300.0)[0]
    assert result.outcome != "false_hill"
