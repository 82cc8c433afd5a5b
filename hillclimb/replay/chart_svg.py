"""The chart diagram of the replay page: the project's own Graphviz rendering, with stable element ids.

The diagram is :func:`statecharts.render.dot.to_dot` of :func:`statecharts.render.graph.build_graph`
(what ``hillclimb render`` draws). Here each state's node or cluster and each transition's edge gets
a Graphviz ``id`` (which becomes the SVG element id) set on the pydot graph after it is built, so the
renderer itself is unchanged; the page highlights elements by these ids.
"""

from __future__ import annotations

import re
import shutil
from collections import deque
from dataclasses import dataclass, field

import pydot

from statecharts.model import ChartModel
from statecharts.render.dot import RenderError, to_dot
from statecharts.render.graph import Cluster, Edge, build_graph


@dataclass
class ChartPicture:
    """SVG text plus the maps from state names and transition labels to SVG element ids."""

    svg: str
    states: dict[str, str] = field(default_factory=dict)
    transitions: dict[str, list[str]] = field(default_factory=dict)
    parents: dict[str, list[str]] = field(default_factory=dict)


def _unquote(name: str | None) -> str:
    name = name or ""
    return name[1:-1] if len(name) >= 2 and name[0] == name[-1] == '"' else name


def _walk(graph: pydot.Dot | pydot.Subgraph) -> list[pydot.Dot | pydot.Subgraph]:
    out: list[pydot.Dot | pydot.Subgraph] = [graph]
    for sub in graph.get_subgraphs():
        out += _walk(sub)
    return out


def chart_picture(model: ChartModel, *, rankdir: str = "TB") -> ChartPicture:
    """Draw ``model`` as SVG with ids ``hc_state_N`` (states) and ``hc_edge_N`` (transitions).

    :raises RenderError: Graphviz is missing or fails.
    """
    graph = build_graph(model)
    element: dict[str, str] = {}  # Graphviz node / cluster name → state name

    def collect(cluster: Cluster) -> None:
        element[cluster.id] = cluster.title
        for node in cluster.nodes:
            if node.kind not in ("initial", "shallow_history", "deep_history"):
                element[node.id] = node.title
        for child in cluster.clusters:
            collect(child)

    collect(graph.top)
    names = list(model.states)
    picture = ChartPicture(svg="")
    dot = to_dot(graph, rankdir=rankdir)
    for sub in _walk(dot):
        if isinstance(sub, pydot.Subgraph):
            name = _unquote(sub.get_name())
            if name in element and element[name] in model.states:
                ident = f"hc_state_{names.index(element[name])}"
                sub.set("id", ident)
                picture.states[element[name]] = ident
        for node in sub.get_nodes():
            name = _unquote(node.get_name())
            if name in element and element[name] in model.states:
                ident = f"hc_state_{names.index(element[name])}"
                node.set("id", ident)
                picture.states[element[name]] = ident
    by_index = {t.index: t for t in model.transitions}
    # pair drawn edges with the graph's by their end points, in order (parallel edges keep their
    # order), so anything else the renderer draws (e.g. a legend) cannot shift the mapping
    pending: dict[tuple[str, str], deque[Edge]] = {}
    for edge in graph.edges:
        pending.setdefault((edge.source, edge.target), deque()).append(edge)
    for k, pedge in enumerate(dot.get_edges()):
        queue = pending.get((_unquote(str(pedge.get_source())), _unquote(str(pedge.get_destination()))))
        if not queue:
            continue
        edge = queue.popleft()
        ident = f"hc_edge_{k}"
        pedge.set("id", ident)
        if edge.index in by_index:
            picture.transitions.setdefault(by_index[edge.index].label, []).append(ident)
    for name in model.states:
        picture.parents[name] = [picture.states[a] for a in model.ancestors(name) if a in picture.states]
    if shutil.which("dot") is None:
        raise RenderError("Graphviz 'dot' is not on PATH, needed for the chart diagram (install it: "
                          "apt-get install graphviz)")
    try:
        svg = dot.create(format="svg", prog="dot")
    except Exception as exc:  # pydot raises bare exceptions carrying Graphviz's stderr
        raise RenderError(f"Graphviz failed: {str(exc).strip()[-300:]}") from None
    text = svg.decode("utf-8") if isinstance(svg, bytes) else str(svg)
    # inline in HTML: no XML prolog/doctype; the page scales the drawing to its panel
    text = text[text.index("<svg"):]
    text = re.sub(r'<svg width="[^"]*" height="[^"]*"', '<svg class="hc-chart"', text, count=1)
    picture.svg = text
    return picture
