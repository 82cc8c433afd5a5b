"""Diagrams of a chart: Graphviz (``.svg``/``.png``/``.pdf``/``.dot``) and PlantUML (``.puml``).

``render_chart`` runs the pipeline ``ChartModel`` → :func:`~statecharts.render.graph.build_graph` →
:func:`~statecharts.render.dot.write_dot` (or sismic's PlantUML exporter for ``.puml``).
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

from statecharts.model import ChartModel
from statecharts.render.dot import FORMATS, RenderError, write_dot
from statecharts.render.graph import build_graph
from statecharts.render.plantuml import to_plantuml

__all__ = ["RenderError", "render_chart", "svg_text"]


def svg_text(model: ChartModel, *, rankdir: str = "TB") -> str:
    """The Graphviz SVG of ``model`` as text (what ``render -o chart.svg`` writes).

    :raises RenderError: Graphviz missing or failing.
    """
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "chart.svg"
        write_dot(build_graph(model), path, rankdir=rankdir)
        return path.read_text(encoding="utf-8")


def render_chart(
    model: ChartModel,
    path: str | Path,
    *,
    rankdir: str = "TB",
    states: Mapping[str, bool] | None = None,
    transitions: Mapping[int, bool] | None = None,
) -> Path:
    """Draw ``model`` into ``path``, format from the suffix.

    :param rankdir: Graphviz layout direction (``TB`` or ``LR``).
    :param states: coverage colouring, state name → covered (``None``: no colouring).
    :param transitions: coverage colouring, transition index → covered.
    :raises RenderError: unknown format, Graphviz missing (for svg/png/pdf) or failing.
    """
    path = Path(path)
    if path.suffix.lower() == ".puml":
        path.write_text(to_plantuml(model), encoding="utf-8")
        return path
    if path.suffix.lstrip(".").lower() not in FORMATS:
        raise RenderError(
            f"unknown diagram format {path.suffix!r}; use .svg, .png, .pdf, .dot or .puml", file=path
        )
    write_dot(build_graph(model, coverage=states, fired=transitions), path, rankdir=rankdir)
    return path
