"""The C controller's per-process library cache (generator/controller.py ``from_chart``): a chart is
loaded and built once per (path, params) while the files the loader read for it are unchanged, and an
edit of an *included* file builds anew (the cache keys on the loader's own record of the files)."""

from __future__ import annotations

import shutil
from pathlib import Path

from generator.controller import from_chart

CHARTS = Path(__file__).resolve().parent.parent / "statecharts" / "charts"


def _copy_thesis_chart(tmp_path: Path) -> Path:
    for name in ("controller.yaml", "search.yaml", "climb.yaml"):
        shutil.copy(CHARTS / name, tmp_path / name)
    return tmp_path / "controller.yaml"


def _library(chart: Path, **params: str) -> Path:
    return Path(from_chart(chart, n=1, params=params).library._name)  # the loaded file


def test_same_chart_reuses_its_library_and_an_included_edit_rebuilds(tmp_path: Path) -> None:
    chart = _copy_thesis_chart(tmp_path)
    first = _library(chart)
    assert _library(chart) == first
    assert _library(chart, DRIVE_SPEED="60") != first  # other params: another build
    search = tmp_path / "search.yaml"
    text = search.read_text()
    assert "BUMP_TURN_LIMIT: int = 90" in text
    search.write_text(text.replace("BUMP_TURN_LIMIT: int = 90", "BUMP_TURN_LIMIT: int = 80"))
    edited = _library(chart)
    assert edited != first  # the included file changed: generated and built again
    assert _library(chart) == edited
