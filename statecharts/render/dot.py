"""Graph description → Graphviz (pydot): DOT text, or SVG/PNG/PDF through the ``dot`` program."""

from __future__ import annotations

import html
import shutil
from pathlib import Path
from typing import Any

import pydot

from hillclimb.errors import ChartError
from statecharts.render.graph import ChartGraph, Cluster, Edge, Node

FORMATS = ("dot", "svg", "png", "pdf")
_FONT = "Helvetica"
_COVER = {"covered": ("#2e7d32", "#e8f5e9"), "uncovered": ("#c62828", "#ffebee")}


class RenderError(ChartError):
    """A diagram cannot be written (missing Graphviz, unknown format, unwritable file)."""


def _q(text: str) -> str:
    return html.escape(text, quote=True)


def _label(title: str, lines: tuple[str, ...], *, bold: bool = True, count: int | None = None) -> str:
    head = f"<b>{_q(title)}</b>" if bold else _q(title)
    rows = [f'<tr><td align="center">{head}</td></tr>']
    if count is not None:  # coverage diagram: ticks active, under the name
        colour = _COVER["covered" if count else "uncovered"][0]
        ticks = f'<font point-size="9" color="{colour}">{count:,} ticks</font>'
        rows.append(f'<tr><td align="center">{ticks}</td></tr>')
    if lines:
        rows.append("<hr/>")
        rows += [f'<tr><td align="left"><font point-size="9">{_q(line)}</font></td></tr>' for line in lines]
    return f'<<table border="0" cellborder="0" cellspacing="1" cellpadding="1">{"".join(rows)}</table>>'


def _tooltip(text: str) -> str:
    # pydot quotes attribute values; Graphviz keeps "&#10;" as a line break in SVG titles
    return '"' + _q(text).replace("\n", "&#10;") + '"'


def _node(node: Node) -> pydot.Node:
    if node.kind == "initial":
        return pydot.Node(node.id, shape="point", width="0.14", style="filled", fillcolor="black", label="")
    colour, fill = _COVER.get(node.coverage or "", ("#37474f", "#fffde7"))
    attrs: dict[str, Any] = dict(fontname=_FONT, color=colour, fillcolor=fill, tooltip=_tooltip(node.tooltip))
    if node.coverage == "uncovered":
        attrs["style"] = '"rounded,filled,dashed"'
    if node.kind in ("shallow_history", "deep_history"):
        return pydot.Node(
            node.id,
            shape="circle",
            width="0.35",
            fixedsize="true",
            label=_q(node.title),
            style="filled",
            **{k: v for k, v in attrs.items() if k != "style"},
        )
    attrs.setdefault("style", '"rounded,filled"')
    if node.kind == "final":
        attrs["peripheries"] = "2"
    label = _label(node.title, node.lines, count=node.count)
    return pydot.Node(node.id, shape="box", margin="0.08,0.04", label=label, **attrs)


def _cluster(cluster: Cluster) -> pydot.Cluster:
    colour, fill = _COVER.get(
        cluster.coverage or "", ("#546e7a", "#f5f7f8" if not cluster.region else "white")
    )
    style = "dashed" if cluster.region else "rounded"
    if cluster.coverage == "uncovered":
        style += ",dashed" if "dashed" not in style else ""
    sub = pydot.Cluster(
        cluster.id.removeprefix("cluster_"),
        label=_label(cluster.title, cluster.lines, count=cluster.count),
        style=f'"{style},filled"',
        color=colour,
        fillcolor=fill,
        fontname=_FONT,
        labeljust="l",
        tooltip=_tooltip(cluster.tooltip or cluster.title),
        margin="10",
    )
    for node in cluster.nodes:
        sub.add_node(_node(node))
    for child in cluster.clusters:
        sub.add_subgraph(_cluster(child))  # type: ignore[arg-type]  # pydot's hint says Subgraph; it takes a Cluster
    return sub


def _edge(edge: Edge) -> pydot.Edge:
    attrs: dict[str, Any] = dict(fontname=_FONT, fontsize="9", color="#37474f", arrowsize="0.7")
    label = edge.label
    if edge.count is not None:  # coverage diagram: times fired, first on the label
        label = f"×{edge.count:,}" + ("  " + label if label else "")
    if label:
        text = label.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n")
        # a clipped edge (lhead/ltail) is routed to the cluster border after dot placed its label
        # node, which then floats away from the drawn line; an xlabel is placed on the final spline
        attrs["label"] = f'"{text}"'
        if edge.lhead or edge.ltail:
            attrs["decorate"] = "true"
    attrs["tooltip"] = attrs["labeltooltip"] = _tooltip(edge.tooltip)
    if edge.lhead:
        attrs["lhead"] = edge.lhead
    if edge.ltail:
        attrs["ltail"] = edge.ltail
    if edge.coverage is not None:
        colour = _COVER[edge.coverage][0]
        attrs.update(color=colour, fontcolor=colour)
        attrs["penwidth"] = "2" if edge.coverage == "covered" else "1"
        if edge.coverage == "uncovered":
            attrs["style"] = "dashed"
    return pydot.Edge(edge.source, edge.target, **attrs)


def to_dot(graph: ChartGraph, *, rankdir: str = "TB") -> pydot.Dot:
    """The pydot graph of a chart's graph description."""
    dot = pydot.Dot(
        graph_name='"' + graph.name.replace('"', "'") + '"',
        graph_type="digraph",
        compound="true",
        rankdir=rankdir,
        fontname=_FONT,
        nodesep="0.35",
        ranksep="0.45",
        newrank="true",
    )
    dot.set_node_defaults(fontname=_FONT, fontsize="11")
    dot.add_subgraph(_cluster(graph.top))  # type: ignore[arg-type]  # pydot's hint says Subgraph; it takes a Cluster
    for edge in graph.edges:
        dot.add_edge(_edge(edge))
    if graph.legend:
        dot.add_node(_legend())
    return dot


def _legend() -> pydot.Node:
    """The key of a coverage diagram: what the colours, dashes and numbers mean."""
    ok, never = _COVER["covered"], _COVER["uncovered"]
    rows = [
        '<tr><td colspan="2" align="left"><b>coverage</b></td></tr>',
        f'<tr><td border="1" color="{ok[0]}" bgcolor="{ok[1]}" width="28"> </td>'
        '<td align="left">state active in some tick / transition fired</td></tr>',
        f'<tr><td border="1" color="{never[0]}" bgcolor="{never[1]}" style="dashed" width="28"> </td>'
        '<td align="left">never active / never fired (dashed)</td></tr>',
        '<tr><td align="right">N ticks</td>'
        '<td align="left">ticks the state was active (summed over traces)</td></tr>',
        '<tr><td align="right">×N</td><td align="left">times the transition fired (on its edge)</td></tr>',
    ]
    table = (
        '<<font point-size="9">'
        '<table border="1" color="#90a4ae" cellborder="0" cellspacing="2" cellpadding="3">'
        f'{"".join(rows)}</table></font>>'
    )
    return pydot.Node("coverage_legend", shape="plaintext", label=table, tooltip='"legend"')


def dot_bytes(graph: ChartGraph, fmt: str, *, rankdir: str = "TB", name: str | Path = "-") -> bytes:
    """The diagram in format ``fmt`` (:data:`FORMATS`) as bytes: DOT text, or Graphviz's output.

    :param name: the file (or ``-`` for stdout) the bytes are for, named in error messages.
    :raises RenderError: unknown format, Graphviz missing for svg/png/pdf, or Graphviz failing.
    """
    if fmt not in FORMATS:
        raise RenderError(f"unknown diagram format {fmt!r}; use svg, png, pdf, dot or puml", file=name)
    dot = to_dot(graph, rankdir=rankdir)
    if fmt == "dot":
        return str(dot.to_string()).encode("utf-8")
    if shutil.which("dot") is None:
        raise RenderError(
            f"Graphviz 'dot' is not on PATH, needed for .{fmt} (install it: apt-get install "
            "graphviz); .dot and .puml output work without it",
            file=name,
        )
    try:
        data: bytes = dot.create(format=fmt, prog="dot")  # type: ignore[assignment]  # hinted str, returns bytes
    except Exception as exc:  # pydot raises bare exceptions with Graphviz's stderr
        raise RenderError(
            f"Graphviz failed: {str(exc).strip().splitlines()[-1] if str(exc).strip() else exc}", file=name
        ) from None
    return data


def write_dot(graph: ChartGraph, path: Path, *, rankdir: str = "TB") -> None:
    """Write ``graph`` to ``path`` in the format of its suffix (:data:`FORMATS`).

    :raises RenderError: unknown suffix, Graphviz missing for svg/png/pdf, or Graphviz failing.
    """
    fmt = path.suffix.lstrip(".").lower()
    if fmt not in FORMATS:
        raise RenderError(
            f"unknown diagram format {path.suffix!r}; use .svg, .png, .pdf, .dot or .puml", file=path
        )
    path.write_bytes(dot_bytes(graph, fmt, rankdir=rankdir, name=path))
