"""Top-view pictures: PNG/SVG by extension, with trajectory and markers; bad suffix is an error."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from hillclimb.errors import WorldError
from sim.world.builtin import load_world
from sim.world.generate import generate_world
from sim.world.picture import draw_world, save_world_picture


def test_png_and_svg(tmp_path: Path) -> None:
    world = load_world("nhc1")
    track = np.array([[2.79, 0.92], [2.79, 2.0], [2.3, 3.3], [2.6, 4.2]])
    save_world_picture(
        world, tmp_path / "w.png", trajectory=track, title="nhc1 run", markers={"hill found": (2.3, 3.3)}
    )
    assert (tmp_path / "w.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    save_world_picture(generate_world(seed=1, box_on_ramp=True), tmp_path / "g.svg")
    svg = (tmp_path / "g.svg").read_text()
    assert svg.lstrip().startswith("<?xml") and "<svg" in svg and "random-1" in svg


def test_draw_world_returns_height_scale() -> None:
    fig = Figure()
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    mapping = draw_world(ax, load_world("nhc3"))
    assert mapping.norm.vmax == pytest.approx(0.557419)  # the tallest block of the NHC scene
    assert ax.get_xlim()[0] < 0.0 < 6.4 < ax.get_xlim()[1]


def test_bad_suffix(tmp_path: Path) -> None:
    with pytest.raises(WorldError, match="not supported"):
        save_world_picture(load_world("obstacle-front"), tmp_path / "w.jpg")
