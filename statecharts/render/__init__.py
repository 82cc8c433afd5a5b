"""Diagrams of a chart: Graphviz (``.svg``/``.png``/``.pdf``/``.dot``) and PlantUML (``.puml``).

``render_chart`` runs the pipeline ``ChartModel`` → :func:`~statecharts.render.graph.build_graph` →
:func:`~statecharts.render.dot.write_dot` (or sismic's PlantUML exporter for ``.puml``).
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING

from statecharts.model import ChartModel
from statecharts.render.dot import FORMATS, RenderError, dot_bytes, write_dot
from statecharts.render.graph import ChartGraph, build_graph
from statecharts.render.plantuml import to_plantuml

if TYPE_CHECKING:
    from statecharts.coverage import ChartCoverage

__all__ = ["RenderError", "chart_bytes", "render_chart", "svg_text"]

#: every format a diagram can be written in (Graphviz's, plus PlantUML text)
ALL_FORMATS = (*FORMATS, "puml")


def svg_text(model: ChartModel, *, rankdir: str = "TB") -> str:
    """The Graphviz SVG of ``model`` as text (what ``render -o chart.svg`` writes).

    :raises RenderError: Graphviz missing or failing.
    """
    return chart_bytes(model, "svg", rankdir=rankdir).decode("utf-8")


def render_chart(
    model: ChartModel,
    path: str | Path,
    *,
    rankdir: str = "TB",
    states: Mapping[str, bool] | None = None,
    transitions: Mapping[int, bool] | None = None,
    coverage: ChartCoverage | None = None,
) -> Path:
    """Draw ``model`` into ``path``, format from the suffix.

    :param rankdir: Graphviz layout direction (``TB`` or ``LR``).
    :param states: coverage colouring, state name → covered (``None``: no colouring).
    :param transitions: coverage colouring, transition index → covered.
    :param coverage: a coverage result: colours, ticks per state, firings per edge and a legend
        (overrides ``states`` and ``transitions``).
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
    write_dot(_graph(model, states, transitions, coverage), path, rankdir=rankdir)
    return path


def _graph(
    model: ChartModel,
    states: Mapping[str, bool] | None,
    transitions: Mapping[int, bool] | None,
    coverage: ChartCoverage | None,
) -> ChartGraph:
    if coverage is None:
        return build_graph(model, coverage=states, fired=transitions)
    return build_graph(
        model,
        coverage=coverage.states,
        fired=coverage.transitions,
        state_counts=coverage.state_ticks,
        fired_counts=coverage.transition_fired,
    )


def chart_bytes(
    model: ChartModel,
    fmt: str,
    *,
    rankdir: str = "TB",
    states: Mapping[str, bool] | None = None,
    transitions: Mapping[int, bool] | None = None,
    coverage: ChartCoverage | None = None,
) -> bytes:
    """The diagram of ``model`` in format ``fmt`` (one of :data:`ALL_FORMATS`), for ``-o -`` (stdout).

    :raises RenderError: unknown format, Graphviz missing (for svg/png/pdf) or failing.
    """
    fmt = fmt.lower()
    if fmt == "puml":
        return to_plantuml(model).encode("utf-8")
    return dot_bytes(_graph(model, states, transitions, coverage), fmt, rankdir=rankdir)
