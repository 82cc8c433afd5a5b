"""CyberSim's "Ramps and hills" as the world ``ramps-and-hills``, imported from the CyberSim folder when
first used (its terrain grid is not committed), the sweep specs that run the controllers there, and the
referee's terrain hill (raised or tilted ground; a top at least ``TERRAIN_TOP_MIN`` up)."""

from __future__ import annotations

import math
import sqlite3
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from hillclimb.errors import WorldError
from hillclimb.experiments.spec import load_spec
from sim.controllers import ScriptedController
from sim.interface import PHASE_CLIMB, PHASE_DONE, PHASE_SEARCH
from sim.mission import run_missions
from sim.world.builtin import load_world
from sim.world.limits import physical_limit
from sim.world.model import StartPose, World


def test_without_the_cybersim_folder_the_name_is_one_clear_error(tmp_path: Path, monkeypatch) -> None:  # type: ignore[no-untyped-def]
    monkeypatch.setenv("HILLCLIMB_CYBERSIM", str(tmp_path))
    with pytest.raises(WorldError, match="imported from the CyberSim reference file") as info:
        load_world("ramps-and-hills")
    assert "HILLCLIMB_CYBERSIM" in info.value.message and info.value.location.field == "world"


def test_ramps_and_hills_is_terrain_with_no_boards(cybersim_dir: Path) -> None:
    world = load_world("ramps-and-hills")
    assert world.terrain is not None and world.ramps() == () and world.hill() is None
    assert world.arena[2] - world.arena[0] == pytest.approx(20.5, abs=0.6)
    with pytest.raises(WorldError, match="mesh terrain, not a ramp board"):
        physical_limit(world)


@pytest.mark.parametrize("name", ["cybersim-terrain-thesis", "cybersim-terrain-improved"])
def test_the_terrain_specs_run(name: str, cybersim_dir: Path, tmp_path: Path) -> None:
    spec = load_spec(name)
    assert [w.source for w in spec.worlds] == ["ramps-and-hills"] and spec.seeds == tuple(range(50))
    assert spec.max_time == 3600 and spec.faults == "thesis"
    db = tmp_path / "t.db"
    run = subprocess.run([sys.executable, "-m", "hillclimb.cli", "sweep", name, "-o", str(db), "--seeds", "2",
                          "--max-time", "20", "--workers", "1", "--controller", "sismic", "-q"],
                         capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stderr
    rows = sqlite3.connect(db).execute("SELECT world, seed, outcome FROM runs ORDER BY seed").fetchall()
    assert [(w, s) for w, s, _ in rows] == [("ramps-and-hills", 0), ("ramps-and-hills", 1)]
    assert all(o in ("timeout", "fell", "stuck", "false_hill", "climb_failed") for _, _, o in rows), rows


def _landing_world(top: float) -> tuple[World, float]:
    """Floor 0…8 × 0…4 m; a 10° slope rising in +x from x = 2 to ``top`` m, a flat landing at that
    height to x = 5, where it ends in a drop back to the floor. Returns the world and the slope length."""
    from test_terrain import quad, world_of

    run = top / math.tan(math.radians(10.0))
    e = 2.0 + run
    tris = np.asarray(
        quad((0, 0, 0), (2, 0, 0), (2, 4, 0), (0, 4, 0))
        + quad((2, 0, 0), (e, 0, top), (e, 4, top), (2, 4, 0))
        + quad((e, 0, top), (5, 0, top), (5, 4, top), (e, 4, top))
        + [[(5, 0, 0), (5, 4, top), (5, 0, top)], [(5, 0, 0), (5, 4, 0), (5, 4, top)]]
        + quad((5, 0, 0), (8, 0, 0), (8, 4, 0), (5, 4, 0))
    )
    return world_of(tris, StartPose(1.0, 2.0, 0.0)), run / math.cos(math.radians(10.0))


def _up_over_and_back(top: float):  # type: ignore[no-untyped-def]
    """Scripted: to the slope (search), climb it and cross the landing to 0.1 m short of its edge, back
    down to the floor, Done."""
    world, along = _landing_world(top)
    # the climb starts 0.36 m past the foot; 0.2 m/s; the centre stops 0.1 m before the drop at x = 5
    up = (along - 0.36 + (5.0 - 0.1 - (2.0 + top / math.tan(math.radians(10.0))))) / 0.2
    ctl = ScriptedController([(7.0, 200, 200, PHASE_SEARCH), (up, 200, 200, PHASE_CLIMB),
                              (1.0, 0, 0, PHASE_CLIMB), (up + 9.0, -200, -200, PHASE_CLIMB),
                              (1.0, 0, 0, PHASE_DONE)], n=1)
    return run_missions(world, ctl, seeds=[0], max_time=120.0, record=True)[0]


def test_a_terrain_hills_flat_top_is_the_hill_and_a_low_step_is_no_top() -> None:
    # a 0.26 m hill with a flat landing: crossing the landing is still on the hill (no climb_failed where
    # the ground flattens), the drop at its end is the top (front cliff sensors over it, 0.26 m up)
    high = _up_over_and_back(0.26)
    assert high.outcome == "success", high.outcome
    pose = np.asarray(high.trace.pose)
    assert pose[:, 0].max() == pytest.approx(4.9, abs=0.05)
    assert pose[:, 2].max() == pytest.approx(0.26, abs=0.01)
    rec = high.trace.inputs
    assert (rec["cliffFrontLeft"] & rec["cliffFrontRight"]).any()
    # the same shape 5 cm high: the drop ahead is a step of a mound, not a hill's top (TERRAIN_TOP_MIN)
    low = _up_over_and_back(0.05)
    assert low.outcome == "climb_failed", low.outcome
    assert np.asarray(low.trace.pose)[:, 2].max() == pytest.approx(0.05, abs=0.01)
