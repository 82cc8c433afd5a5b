"""Mission replay: one self-contained HTML page showing a trace's world, trajectory, statechart and
signals together, with a timeline (issue 13).

It joins a simulator trace (:mod:`sim.trace`) with a chart diagram (:mod:`statecharts.render`), so
it lives outside both. :func:`replay_html` builds the page, :func:`write_replay` writes it;
:func:`chart_for_trace` and :func:`world_for_trace` recover the chart and world a trace names.
"""

from __future__ import annotations

from hillclimb.replay.page import chart_matches, replay_html, write_replay
from hillclimb.replay.sources import chart_for_trace, world_for_trace, write_trace_replay

__all__ = ["chart_for_trace", "chart_matches", "replay_html", "world_for_trace", "write_replay",
           "write_trace_replay"]
