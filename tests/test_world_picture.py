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


def test_trajectory_coloured_by_phase_with_a_legend_entry_for_every_mark() -> None:
    from matplotlib.collections import LineCollection
    from matplotlib.colors import to_hex

    from sim.world.picture import PHASE_COLOURS, world_figure

    world = load_world("nhc1")
    track = np.array([[2.79, 0.92], [2.79, 1.5], [2.79, 1.5], [2.5, 3.9], [2.9, 4.6], [2.6, 4.0], [2.0, 3.6]])
    phases = np.array(["paused", "search", "paused", "climb", "descent", "descent", "done"])
    events = {"collision": np.array([[2.79, 1.5]]), "paused": track[[0, 2]]}
    fig = world_figure(world, trajectory=track, phases=phases, events=events)
    ax = fig.axes[0]
    lines = {to_hex(c.get_colors()[0]): c for c in ax.collections if isinstance(c, LineCollection)}
    # one collection per phase, holding that phase's runs: paused twice, descent once (two segments)
    assert set(lines) == {PHASE_COLOURS[p] for p in ("paused", "search", "climb", "descent", "done")}
    assert len(lines[PHASE_COLOURS["paused"]].get_segments()) == 2
    assert len(lines[PHASE_COLOURS["descent"]].get_segments()[0]) == 3  # runs end at the next run's start
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert labels == [
        "start pose (arrow: heading)",
        "ramp: up-slope direction",
        "ramp top edge (a drop)",
        "trajectory: search",
        "trajectory: climb",
        "trajectory: descent",
        "trajectory: paused",
        "trajectory: done",
        "trajectory start",
        "trajectory end",
        "collision (1)",
        "paused (2)",
    ]
    with pytest.raises(WorldError, match="3 phases for 7 trajectory points"):
        world_figure(world, trajectory=track, phases=phases[:3])


def test_walls_and_ramps_use_different_colour_scales() -> None:
    """A 0.31 m perimeter wall and the ramp surface at the same height get unrelated colours, and each
    scale has its own colour bar."""
    from matplotlib.colors import to_hex

    from sim.world.picture import OBSTACLE_CMAP, RAMP_CMAP, ramp_scale, world_figure

    world = load_world("nhc1")
    fig = world_figure(world)
    bars = sorted(ax.get_ylabel() for ax in fig.axes[1:])
    assert bars == ["ramp surface height (m)", "wall / block height (m)"]
    ramps = ramp_scale(world)
    assert ramps.get_cmap().name == RAMP_CMAP and ramps.norm.vmax == pytest.approx(0.52, abs=0.02)
    fig2 = Figure()
    FigureCanvasAgg(fig2)
    walls = draw_world(fig2.add_subplot(), world)
    assert walls.get_cmap() is OBSTACLE_CMAP
    wall, ramp = walls.to_rgba(0.31), ramps.to_rgba(0.31)
    assert to_hex(wall) != to_hex(ramp)
    # the walls are greys (r = g = b), the ramp is coloured
    assert wall[0] == pytest.approx(wall[1]) == pytest.approx(wall[2])
    assert ramp[0] - ramp[2] > 0.3


def test_run_plot_draws_phases_and_collisions(tmp_path: Path) -> None:
    """``hillclimb run --plot`` on a short NHC1 mission: the picture's phases and collision marks come
    from the mission's trace."""
    from hillclimb.cli import main
    from runtime.trace_phases import trace_events, trace_phases
    from sim.trace import Trace

    png, npz = tmp_path / "m.png", tmp_path / "m.npz"
    assert main(["run", "--world", "nhc1", "--max-time", "60", "--plot", str(png), "--trace", str(npz)]) == 0
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    trace = Trace.load(npz)
    phases = trace_phases(trace)
    assert set(phases) <= {"search", "paused"} and (phases == "search").sum() > 3000
    events = trace_events(trace)
    bumps = trace.inputs["bumpLeft"] | trace.inputs["bumpRight"]
    assert len(events["collision"]) == int(bumps[0]) + int((bumps[1:] & ~bumps[:-1]).sum()) >= 1
