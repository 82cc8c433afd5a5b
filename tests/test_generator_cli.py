"""``hillclimb generate`` / ``hillclimb build``: libraries for Linux (gcc, clang) and Windows (mingw),
export tables, and one clear message with exit status 2 for every bad argument."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from generator.build import build, exported_symbols
from generator.c_layout import assemble
from hillclimb.cli import main
from hillclimb.errors import BuildError

REPO = Path(__file__).resolve().parent.parent
CHART = REPO / "statecharts" / "charts" / "controller.yaml"
FIXTURE_CORE = Path(__file__).parent / "fixtures" / "c"
NAV_EXPORTS = {"hc_nav_setup", "hc_nav_choose_heading", "hc_nav_mark_track",
               "irobotNavigationStatechartSimulation"}


@pytest.fixture
def cache(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.setenv("HILLCLIMB_CACHE", str(tmp_path / "cache"))
    return tmp_path / "cache"


def run(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    code = main(argv)
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize(("target", "cc", "name"), [("linux", "gcc", "libstatechart.so"),
                                                    ("linux", "clang", "libstatechart.so"),
                                                    ("windows", "gcc", "libstatechart.dll"),
                                                    ("windows32", "gcc", "libstatechart32.dll")])
def test_build_command_writes_library_with_exports(tmp_path: Path, cache: Path,
                                                   capsys: pytest.CaptureFixture[str],
                                                   target: str, cc: str, name: str) -> None:
    folder = assemble(FIXTURE_CORE, tmp_path / "ctl")
    code, out, err = run(["build", str(folder), "--target", target, "--cc", cc], capsys)
    assert (code, err) == (0, "")
    assert (folder / name).is_file() and f"built {folder / name}" in out
    assert exported_symbols(folder / name, target=target) >= NAV_EXPORTS
    assert (folder / "Makefile").is_file()


def test_generate_then_build_the_thesis_controller(tmp_path: Path, cache: Path,
                                                   capsys: pytest.CaptureFixture[str]) -> None:
    out_dir = tmp_path / "gen"
    code, out, err = run(["generate", str(CHART), "-o", str(out_dir), "--param", "N_DIRECTIONS=72"], capsys)
    assert (code, err) == (0, ""), err
    assert (out_dir / "irobotNavigationStatechart.c").is_file() and (out_dir / "navigation.c").is_file()
    generated = "".join(p.read_text() for p in out_dir.glob("hc_*.[ch]"))
    assert re.search(r"#define \w*N_DIRECTIONS\W+(INT64_C\()?72\b", generated)  # the override is compiled in
    code, out, err = run(["build", str(out_dir)], capsys)
    assert (code, err) == (0, ""), err


@pytest.mark.parametrize(("argv", "message"), [
    (["build", "/no/such/folder"], "DIR: expected a folder"),
    (["build", ".", "--target", "windows", "--cc", "clang"], "--cc: the Windows DLL is built with"),
    (["build", ".", "--target", "windows32", "--cc", "clang"], "--cc: the Windows DLL is built with i686"),
    (["generate", "/no/such/chart.yaml", "-o", "x"], "CHART: no such chart file"),
    (["generate", str(CHART), "-o", "x", "--param", "DRIVE_SPEED"], "--param: expected NAME=VALUE"),
    (["generate", str(CHART), "-o", "x", "--lab-headers", str(FIXTURE_CORE)], "missing lab header(s)"),
    (["equivalence", "--faults", "noisy"], "unknown fault profile 'noisy'"),
])
def test_bad_arguments_exit_2_with_one_line(argv: list[str], message: str, tmp_path: Path,
                                            monkeypatch: pytest.MonkeyPatch,
                                            capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.chdir(tmp_path)
    code, out, err = run(argv, capsys)
    assert code == 2
    assert err.startswith("error: ") and message in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "x").exists()  # nothing written on a bad argument


def test_missing_compiler_is_a_build_error_naming_the_package(tmp_path: Path, cache: Path,
                                                              monkeypatch: pytest.MonkeyPatch) -> None:
    folder = assemble(FIXTURE_CORE, tmp_path / "ctl")
    monkeypatch.setenv("PATH", str(tmp_path / "empty"))
    with pytest.raises(BuildError, match="apt-get install gcc-mingw-w64"):
        build(folder, target="windows")


def _improved_copy(tmp_path: Path, ray_line: str | None) -> Path:
    """The improved chart (and the charts it includes) in ``tmp_path``, its RAY_MIN_FREE line replaced by
    ``ray_line`` (None: removed)."""
    charts = REPO / "statecharts" / "charts"
    for f in charts.glob("*.yaml"):
        (tmp_path / f.name).write_text(f.read_text())
    chart = tmp_path / "improved.yaml"
    lines = chart.read_text().splitlines(keepends=True)
    (i,) = [k for k, line in enumerate(lines) if line.lstrip().startswith("RAY_MIN_FREE:")]
    lines[i:i + 1] = [] if ray_line is None else [f"    {ray_line}\n"]
    chart.write_text("".join(lines))
    return chart


def test_ray_min_free_is_set_up_only_when_declared(tmp_path: Path,
                                                   capsys: pytest.CaptureFixture[str]) -> None:
    """A chart that declares RAY_MIN_FREE gets hc_nav_set_ray_min_free in hc_init; one that does not keeps
    the thesis's ray score (no call) and still generates."""
    (tmp_path / "a").mkdir()
    declared = _improved_copy(tmp_path / "a", "RAY_MIN_FREE: int = 3  # cells [0, 1000]")
    assert run(["generate", str(declared), "-o", str(tmp_path / "out-a")], capsys)[0] == 0
    source = "\n".join(p.read_text() for p in (tmp_path / "out-a").rglob("*.c"))
    assert "hc_nav_set_ray_min_free(&c->nav, (int32_t)" in source
    (tmp_path / "b").mkdir()
    absent = _improved_copy(tmp_path / "b", None)
    assert run(["generate", str(absent), "-o", str(tmp_path / "out-b")], capsys)[0] == 0
    source = "\n".join(p.read_text() for p in (tmp_path / "out-b").rglob("*.c"))
    assert "hc_nav_set_ray_min_free(&c->nav" not in source


@pytest.mark.parametrize("line", ["RAY_MIN_FREE: float = 3.0  # cells", "RAY_MIN_FREE: bool = True",
                                  "RAY_MIN_FREE: int = -2  # cells"])
def test_a_bad_ray_min_free_is_one_clear_error(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                               line: str) -> None:
    chart = _improved_copy(tmp_path, line)
    code, _out, err = run(["generate", str(chart), "-o", str(tmp_path / "out")], capsys)
    assert code != 0 and "RAY_MIN_FREE" in err and "Traceback" not in err
    assert not (tmp_path / "out").exists() or not list((tmp_path / "out").rglob("*.c"))
