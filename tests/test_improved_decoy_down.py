"""The improved controller's seventh-round change DECOY_DOWN (docs/improved.md), closed loop.

A lasting tilt near a remembered dead end's foot used to start a blind back-up of DECOY_BACKUP mm: it
reversed whatever heading the follower or a Turn had left on the foot and often backed up the board and
off its side (13 of the 14 falls on the 1 600 design worlds). With DECOY_DOWN the robot stands, measures
the tilt, turns down the fall line (Decoy Turn) and drives until level (Decoy Drive). Design world
``mixed`` 2025 (decoys, a fall in the sixth round's chart) and 2030 have such episodes in their first
900 s; held-out worlds are not used here. The option DECOY_EDGE (a Decoy Turn backs up when the side
cliff sensor of its forward-moving wheel fires) is tested on design world 2510.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from test_improved_recovery import Bench, bump_into_backup

from hillclimb.experiments.spec import load_spec
from hillclimb.experiments.tasks import MissionTask, run_missions_of
from sim.config import SimConfig
from sim.mission import MissionResult
from tests.chart_bench import design_lockstep

WORLDS = (2025, 2030)


def mission(world_seed: int, setting: str = "", max_time: float = 900.0) -> MissionResult:
    """Seed 0 of design world ``world_seed`` under ``setting`` (a setting key of the spec), run as the sweep
    ``improved-ablation-round7`` runs it (thesis faults, 5 cm / 10 deg jitter, C), up to ``max_time`` s."""
    task = MissionTask.find(load_spec("improved-ablation-round7"), world_seed, setting)
    (result,) = run_missions_of(dataclasses.replace(task, max_time=max_time), record=True)
    return result


def episodes(result: MissionResult, state: str) -> list[tuple[int, int]]:
    """(first tick, first tick after) of every stay in ``state``."""
    assert result.trace is not None
    labels = list(result.trace.state_labels)
    inside = np.array([labels[s] == state for s in result.trace.state])
    edges = np.flatnonzero(np.diff(np.concatenate([[False], inside, [False]]).astype(np.int8)))
    return [(int(a), int(b)) for a, b in zip(edges[::2], edges[1::2], strict=True)]


@pytest.mark.parametrize("world_seed", WORLDS)
def test_off_a_dead_ends_foot_the_robot_goes_down_never_up(world_seed: int) -> None:
    result = mission(world_seed)
    assert result.trace is not None
    z = result.trace.pose[:, 2]
    drives = episodes(result, "Decoy Drive")
    assert drives, "no dead-end foot met in the first 900 s"
    for a, b in drives:
        end = min(b, len(z) - 1)
        assert z[end] <= z[a] + 0.005, f"Decoy Drive {a}-{b} climbed {z[a]:.3f} -> {z[end]:.3f} m"
    # each Decoy Turn ends facing down: the tilt is then pitch (accelX < 0), not roll
    accel_x = result.trace.inputs["accelX"]
    for a, _ in drives:
        assert accel_x[a] < -0.05, f"Decoy Drive at tick {a} faces across the slope ({accel_x[a]:+.3f} g)"
    assert result.outcome != "fell"


def test_the_blind_back_up_it_replaces_backed_up_the_board_and_fell() -> None:
    """The defect, on the sixth round's chart (DECOY_DOWN=false): a back-up climbs ≥ 3 cm, then a fall."""
    result = mission(2025, "DECOY_DOWN=false")
    assert result.trace is not None
    z = result.trace.pose[:, 2]
    rises = [float(z[min(b, len(z) - 1)] - z[a]) for a, b in episodes(result, "Bump Backup")]
    assert max(rises) >= 0.03
    assert result.outcome == "fell"
    assert not episodes(result, "Decoy Stop")


def test_sismic_and_c_agree_through_the_decoy_states() -> None:
    """Lockstep (generator.equivalence) on design world 2025 until past its first Decoy Drive."""
    first = episodes(mission(2025), "Decoy Drive")[0][1]
    lockstep = design_lockstep(2025, {}, (first + 200) * SimConfig().dt)
    assert lockstep.divergence is None, lockstep.divergence
    assert int(lockstep.compared[0]) >= first


def test_the_decoy_edge_option_keeps_the_turning_wheel_off_the_side_edge() -> None:
    """Design 2510 (DECOY_EDGE, an option): at 1 715.6 s the Decoy Turn's forward-moving left wheel drives
    over the side edge its cliff sensor has seen since 1 714.1 s and drops (before 0.2.0 the robot then
    pivoted about it and fell; with the step-down rule, README "The simulator", it steps off the board's
    low side and the mission goes on); with DECOY_EDGE=3 the turn backs up first and no drive wheel drops
    in a Decoy Turn."""

    def dropped_in_turn(result: MissionResult) -> int:
        assert result.trace is not None
        inputs = result.trace.inputs
        drop = (inputs["wheeldropLeft"] > 0) | (inputs["wheeldropRight"] > 0)
        return sum(int(drop[a:b].sum()) for a, b in episodes(result, "Decoy Turn"))

    results = {edge: mission(2510, setting, 1800.0) for edge, setting in (("0", ""), ("3", "DECOY_EDGE=3"))}
    assert dropped_in_turn(results["0"]) > 0 and results["0"].outcome != "fell"
    assert episodes(results["3"], "Decoy Back")
    assert dropped_in_turn(results["3"]) == 0


def test_only_a_back_up_from_a_dead_ends_foot_goes_down_the_fall_line() -> None:
    """An ordinary bump's back-up stays a back-up even when its length equals DECOY_BACKUP (here
    BACKUP_DISTANCE 300): the hand-over to Decoy Stop follows where the back-up was chosen, not its mm."""
    b = Bench(BACKUP_DISTANCE="300", REBUMP_BACKUP="0")
    bump_into_backup(b)
    assert {b.tick() for _ in range(20)} == {"Bump Backup"}
