"""The wheel (issue 13): distribution name hillclimb-statecharts, the ``hillclimb`` command, and every data
file the tool reads at run time (charts, worlds, schemas, templates, C sources) inside it — checked by
building the wheel and running a mission from its unpacked contents, outside the repository."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent
#: data files the tool opens at run time, as globs relative to the repository (= to the wheel's root)
DATA = (
    "statecharts/charts/*.yaml",
    "sim/worlds/*.yaml",
    "sim/world/schema.json",
    "generator/templates/*.j2",
    "generator/c/*.c",
    "generator/c/*.h",
    "generator/c/lab/*.h",
    "hillclimb/experiments/specs/*.yaml",
    "hillclimb/experiments/spec.schema.json",
    "hillclimb/experiments/templates/*.j2",
)


@pytest.fixture(scope="module")
def wheel(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("wheel")
    build = subprocess.run(
        [sys.executable, "-m", "pip", "wheel", str(REPO), "--no-deps", "-q", "-w", str(out)],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert build.returncode == 0, build.stderr
    (path,) = out.glob("*.whl")
    return path


def test_wheel_name_command_and_data_files(wheel: Path) -> None:
    assert wheel.name.startswith("hillclimb_statecharts-")
    with zipfile.ZipFile(wheel) as z:
        names = set(z.namelist())
        dist_info = next(n.split("/")[0] for n in names if n.endswith(".dist-info/METADATA"))
        metadata = z.read(f"{dist_info}/METADATA").decode()
        entry_points = z.read(f"{dist_info}/entry_points.txt").decode()
    assert "\nName: hillclimb-statecharts\n" in metadata
    assert "hillclimb = hillclimb.cli:main" in entry_points
    for pattern in DATA:
        in_repo = {p.relative_to(REPO).as_posix() for p in REPO.glob(pattern)}
        assert in_repo, pattern
        assert in_repo <= names, (pattern, sorted(in_repo - names))
    assert not any(n.startswith(("tests/", "docs/", "results/")) for n in names)


def test_mission_runs_from_the_unpacked_wheel(wheel: Path, tmp_path: Path) -> None:
    """A pure-Python wheel unpacked is what pip installs into site-packages; run from there, in a folder
    outside the repository, so any data file missing from the wheel fails the mission."""
    site = tmp_path / "site"
    with zipfile.ZipFile(wheel) as z:
        z.extractall(site)
    env = {**os.environ, "PYTHONPATH": str(site)}
    where = subprocess.run(
        [sys.executable, "-c", "import sim, statecharts; print(sim.__file__, statecharts.__file__)"],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        check=True,
    )
    assert all(Path(p).is_relative_to(site) for p in where.stdout.split())
    run = subprocess.run(
        [sys.executable, "-c", "import sys; from hillclimb.cli import main; sys.exit(main())",
         "run", "--world", "nhc1", "--max-time", "30", "--json", "--plot", "m.png"],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert run.returncode == 0, run.stderr
    result = json.loads(run.stdout)
    assert result["world"] == "nhc1" and result["outcome"] == "timeout" and result["ticks"] == 2000
    assert (tmp_path / "m.png").stat().st_size > 10_000
