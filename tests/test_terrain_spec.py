"""CyberSim's "Ramps and hills" as the world ``ramps-and-hills``, imported from the CyberSim folder when
first used (its terrain grid is not committed), and the sweep specs that run the controllers there."""

from __future__ import annotations

import sqlite3
import subprocess
import sys
from pathlib import Path

import pytest

from hillclimb.errors import WorldError
from hillclimb.experiments.spec import load_spec
from sim.world.builtin import load_world
from sim.world.limits import physical_limit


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
