"""The README's diagrams are drawn from the current thesis charts (issue 4: a stale picture fails)."""

from __future__ import annotations

from pathlib import Path

from statecharts.render.gallery import DEFAULT_DIR, GALLERY, stale_pictures, write_gallery


def test_committed_diagrams_match_the_charts() -> None:
    stale = stale_pictures(DEFAULT_DIR)
    assert stale == [], f"stale diagrams {stale}: run `hillclimb diagrams` and commit docs/diagrams/"


def test_a_changed_picture_is_reported_stale(tmp_path: Path) -> None:
    write_gallery(tmp_path)
    assert stale_pictures(tmp_path) == []
    first = GALLERY[0].name
    (tmp_path / f"{first}.dot").write_text("digraph {}", encoding="utf-8")
    assert stale_pictures(tmp_path) == [first]
