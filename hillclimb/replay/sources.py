"""What a trace ran in and with: its world and its chart, from the trace metadata or the user."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import statecharts
from hillclimb.errors import WorldError
from hillclimb.replay.page import chart_matches, write_replay
from sim.trace import Trace
from sim.world.model import World
from statecharts.model import ChartModel

#: the chart of the sismic and C controllers when a run does not name one (``run --chart``).
DEFAULT_CHART = Path(statecharts.__file__).resolve().parent / "charts" / "controller.yaml"
#: controllers that run no statechart.
CHARTLESS = frozenset({"BounceController"})


def world_for_trace(trace: Trace, world: str | Path | None = None, *, source: str | None = None) -> World:
    """``world`` if given (built-in name or YAML file), else the built-in world the trace names.

    :raises WorldError: the trace's world is not built in (a generated or imported world): pass it.
    """
    from sim.world.builtin import IMPORTED, builtin_world_names, load_world

    if world is not None:
        return load_world(world)
    named = str(trace.metadata.get("world", ""))
    if named in builtin_world_names() or named in IMPORTED:
        return load_world(named)
    raise WorldError(f"the trace ran in world {named!r}, which is not built in; pass its file with --world",
                     file=source, field="--world")


def chart_for_trace(trace: Trace, chart: str | Path | None = None, *,
                    params: Mapping[str, str] | None = None) -> ChartModel | None:
    """The chart the trace's controller ran, composed with the trace's parameters (``params``
    override them); ``None`` for a controller without a chart (bounce) unless ``chart`` is given."""
    from statecharts.loader import load_chart

    if chart is None and trace.metadata.get("controller") in CHARTLESS:
        return None
    recorded = trace.metadata.get("params") or {}
    merged = {str(k): str(v) for k, v in dict(recorded).items()}
    merged.update({str(k): str(v) for k, v in dict(params or {}).items()})
    named = trace.metadata.get("chart")
    if chart is not None:
        path = Path(chart)
    else:
        path = Path(named) if isinstance(named, str) and named else DEFAULT_CHART
    return load_chart(path, params=merged, lenient=True)


def write_trace_replay(trace: Trace, path: str | Path, *, world: World | str | Path | None = None,
                       chart: str | Path | None = None, params: Mapping[str, str] | None = None,
                       source: str | None = None) -> Path:
    """Write the replay page of ``trace``: the world and chart it names (or the ones given), with
    the trace's parameters (``params`` override them).

    :param source: the trace file, for error messages.
    :raises WorldError: the trace's world is not built in and no ``world`` was given.
    :raises TraceError: the trace's states or transitions are not in the chart.
    """
    the_world = world if isinstance(world, World) else world_for_trace(trace, world, source=source)
    model = chart_for_trace(trace, chart, params=params)
    if model is not None:
        chart_matches(model, trace, source=source)
    return write_replay(trace, path, world=the_world, model=model)
