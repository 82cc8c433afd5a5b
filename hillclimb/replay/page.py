"""Assemble the self-contained replay page: one HTML file, CSS/JS/SVG inlined, nothing fetched."""

from __future__ import annotations

import json
from importlib import resources
from pathlib import Path
from typing import Any

import jinja2

from hillclimb.errors import TraceError
from hillclimb.replay.chart_svg import chart_picture
from hillclimb.replay.data import (
    BITS,
    PHASES,
    events,
    tick_arrays,
    tick_phases,
    timeline,
    trajectory_paths,
)
from hillclimb.replay.world_svg import scale_stops, world_bounds, world_layers
from sim.trace import Trace
from sim.world.model import World
from statecharts.model import ChartModel

#: the hill threshold of thesis 3.2.3 (ax² + ay² in g²) and the wall-signal obstacle threshold (3.2.4).
HILL_THRESHOLD = 0.02
WALL_THRESHOLD = 500


def chart_matches(model: ChartModel, trace: Trace, *, source: str | None = None) -> None:
    """Check that every state and transition label of ``trace`` belongs to ``model``.

    :raises TraceError: naming the first label that is not in the chart (wrong ``--chart``?).
    """
    for label in trace.state_labels:
        for leaf in filter(None, label.split("+")):
            if leaf not in model.states:
                raise TraceError(f"state {leaf!r} is not a state of chart {model.name!r} (wrong --chart?)",
                                 file=source, field="states")
    known = {t.label for t in model.transitions}
    for label in trace.fired_labels:
        for one in filter(None, label.split(";")):
            if one not in known:
                raise TraceError(f"transition {one!r} is not a transition of chart {model.name!r} "
                                 "(wrong --chart?)", file=source, field="fired")


def _asset(name: str) -> str:
    return resources.files("hillclimb.replay").joinpath("templates", name).read_text(encoding="utf-8")


def _title(trace: Trace) -> str:
    m = trace.metadata
    duration = len(trace) * float(m.get("dt", 0.015))
    parts = [str(m.get("world", "?")), str(m.get("controller", "?")), f"seed {m.get('seed', '?')}"]
    return f"{' · '.join(parts)}: {m.get('outcome', '?')} after {duration:.0f} s"


def replay_html(trace: Trace, *, world: World | None = None, model: ChartModel | None = None,
                title: str | None = None) -> str:
    """The replay page of ``trace`` as one HTML string.

    :param world: the world the mission ran in (``None``: the trajectory on a blank floor).
    :param model: the chart the controller ran (``None``: no diagram, e.g. the bounce controller);
        checked with :func:`chart_matches`.
    """
    if not len(trace):
        raise TraceError("the trace has no ticks: nothing to replay", field="time")
    if model is not None:
        chart_matches(model, trace)
    phases = tick_phases(trace)
    line = timeline(trace, phases)
    layers, tops = world_layers(world)
    bounds = world_bounds(world, trace.xy())
    picture = chart_picture(model) if model is not None else None
    hill, wall = HILL_THRESHOLD, WALL_THRESHOLD
    if model is not None:  # the thresholds in force for this run's chart (--param)
        decl = model.declarations
        hill = float(decl["HILL_THRESHOLD"].value) if "HILL_THRESHOLD" in decl else hill
        wall = int(decl["WALL_THRESHOLD"].value) if "WALL_THRESHOLD" in decl else wall
    payload: dict[str, Any] = {
        "title": title or _title(trace),
        "n": len(trace),
        "dt": float(trace.metadata.get("dt", 0.015)),
        "t0": float(trace.time[0]) if len(trace) else 0.0,
        "arrays": tick_arrays(trace),
        "bits": list(BITS),
        "phases": list(PHASES),
        "stateLabels": trace.state_labels,
        "firedLabels": trace.fired_labels,
        "timeline": line.__dict__,
        "events": events(trace, phases),
        "paths": trajectory_paths(trace, phases),
        "chart": None if picture is None else {
            "states": picture.states, "transitions": picture.transitions, "parents": picture.parents},
        "hill": hill,
        "wallThreshold": wall,
        "metadata": trace.metadata,
    }
    env = jinja2.Environment(autoescape=jinja2.select_autoescape(default=True),
                             undefined=jinja2.StrictUndefined)
    template = env.from_string(_asset("replay.html.j2"))
    xmin, ymin, xmax, ymax = bounds
    return template.render(
        title=payload["title"],
        css=_asset("replay.css"),
        js=_asset("replay.js"),
        # "</" cannot end the script element early: JSON allows the escaped form
        payload=json.dumps(payload, separators=(",", ":"), default=str).replace("</", "<\\/"),
        view=f"{xmin:.3f} {-ymax:.3f} {xmax - xmin:.3f} {ymax - ymin:.3f}",
        world=layers,
        chart_svg=picture.svg if picture is not None else "",
        phases=PHASES,
        solid_stops=scale_stops("solid", tops["solid"]) if world is not None else [],
        ramp_stops=scale_stops("ramp", tops["ramp"]) if world is not None and world.ramps() else [],
        decoys=world is not None and any(not f.hill for f in world.ramps()),
        no_chart="" if picture is not None else "no statechart for this controller",
    )


def write_replay(trace: Trace, path: str | Path, **kwargs: Any) -> Path:
    """Write :func:`replay_html` to ``path`` (parent folders created).

    :raises TraceError: the page cannot be written there.
    """
    path = Path(path)
    page = replay_html(trace, **kwargs)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(page, encoding="utf-8")
    except OSError as exc:
        raise TraceError(f"cannot write the replay page: {exc.strerror or exc}", file=path) from None
    return path
