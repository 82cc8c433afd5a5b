"""PlantUML text through sismic's own exporter (:func:`sismic.io.export_to_plantuml`)."""

from __future__ import annotations

from sismic.io import export_to_plantuml

from statecharts.model import ChartModel
from statecharts.to_sismic import to_sismic


def to_plantuml(model: ChartModel) -> str:
    """PlantUML source of ``model`` (composed, parameter values applied), as sismic writes it."""
    return export_to_plantuml(to_sismic(model, checked=False))  # drawn, never run
