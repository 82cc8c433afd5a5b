"""Jupyter display of a trace: its replay page inside an ``<iframe srcdoc>`` (the page's ids, CSS and
script stay isolated from the notebook's)."""

from __future__ import annotations

import html

from hillclimb.errors import HillclimbError
from hillclimb.replay.page import replay_html
from hillclimb.replay.sources import chart_for_trace, world_for_trace
from sim.trace import Trace

#: height of the notebook frame, px (the page lays itself out in it).
FRAME_HEIGHT = 1100


def trace_frame(trace: Trace) -> str:
    """The replay of ``trace`` as an iframe; the world and chart are the ones the trace names, left
    out (with the page still working) when they cannot be found, e.g. a generated world."""
    try:
        world = world_for_trace(trace)
    except HillclimbError:
        world = None
    try:
        model = chart_for_trace(trace)
        page = replay_html(trace, world=world, model=model)
    except HillclimbError:  # a chart the trace does not match: replay without the diagram
        page = replay_html(trace, world=world, model=None)
    return (f'<iframe srcdoc="{html.escape(page, quote=True)}" title="hillclimb replay" '
            f'style="width:100%;height:{FRAME_HEIGHT}px;border:1px solid #ddd"></iframe>')
