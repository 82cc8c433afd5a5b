"""Model → graph description: what a diagram shows, independent of the drawing backend.

The pipeline is ``ChartModel`` → :class:`ChartGraph` (this module) → renderer (``render/dot.py`` for
Graphviz), like python-statemachine's extract → model → renderer. A :class:`ChartGraph` is a tree of
:class:`Cluster` (composite states) holding :class:`Node` (basic/final/history states and the initial
pseudo-states), plus :class:`Edge` for every external transition. Internal transitions are listed in
their state's box, as in UML. Each state shows its entry action (the Moore outputs, thesis 3.1).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Literal

from statecharts.model import ChartModel, StateModel, TransitionModel

#: longest code fragment shown on an edge before it is shortened (full text goes to the tooltip).
EDGE_TEXT = 28
#: longest entry-action line shown in a state box.
BOX_TEXT = 34
Coverage = Literal["covered", "uncovered", None]


@dataclass(frozen=True)
class Node:
    """A drawn node: a state (``kind`` its state kind) or an initial pseudo-state (``kind="initial"``)."""

    id: str
    kind: str
    title: str
    lines: tuple[str, ...] = ()
    tooltip: str = ""
    coverage: Coverage = None
    #: coverage diagrams: ticks the state was active (``None``: not a coverage diagram)
    count: int | None = None


@dataclass
class Cluster:
    """A composite state: its title/lines, child clusters and nodes; ``orthogonal`` regions are dashed."""

    id: str
    title: str
    lines: tuple[str, ...] = ()
    orthogonal: bool = False
    region: bool = False
    nodes: list[Node] = field(default_factory=list)
    clusters: list[Cluster] = field(default_factory=list)
    tooltip: str = ""
    coverage: Coverage = None
    count: int | None = None


@dataclass(frozen=True)
class Edge:
    """An external transition between two anchors; ``lhead``/``ltail`` clip it at a cluster border."""

    source: str
    target: str
    label: str
    tooltip: str
    index: int
    lhead: str | None = None
    ltail: str | None = None
    coverage: Coverage = None
    #: coverage diagrams: times the transition fired
    count: int | None = None


@dataclass
class ChartGraph:
    """The whole diagram; ``legend`` is set for coverage diagrams (what colours and counts mean)."""

    name: str
    top: Cluster
    edges: list[Edge] = field(default_factory=list)
    legend: bool = False


def shorten(text: str, limit: int) -> str:
    """One line of at most ``limit`` characters (``…`` marks a cut)."""
    flat = " ".join(text.split())
    return flat if len(flat) <= limit else flat[: limit - 1].rstrip() + "…"


def wrap(text: str, limit: int, *, lines: int = 2) -> str:
    """Word-wrap ``text`` to at most ``lines`` lines of ``limit`` characters, ``…`` marking a cut."""
    out: list[str] = []
    words = text.split()
    while words and len(out) < lines:
        line = words.pop(0)
        while words and len(line) + 1 + len(words[0]) <= limit:
            line += " " + words.pop(0)
        out.append(line)
    if words or any(len(line) > limit for line in out):
        out[-1] = shorten(out[-1] + " " + " ".join(words), limit)
    return "\n".join(out)


def transition_text(t: TransitionModel, *, limit: int | None = EDGE_TEXT) -> str:
    """UML label ``event [guard] / action``, each part wrapped/shortened to ``limit`` characters
    per line (``None``: the full text on one line)."""

    def cut(code: str, lines: int = 2) -> str:
        flat = "; ".join(line.strip() for line in code.splitlines() if line.strip())
        return " ".join(flat.split()) if limit is None else wrap(flat, limit, lines=lines)

    parts = []
    if t.priority:
        parts.append({1: "«high»", -1: "«low»"}.get(t.priority, f"«{t.priority}»"))
    if t.event:
        parts.append(t.event)
    if t.guard:
        parts.append(f"[{cut(t.guard)}]")
    if t.action:
        action = f"/ {cut(t.action, 1)}"
        # on a diagram the action goes on its own line, under the trigger and guard
        return " ".join(parts) + ("\n" if limit is not None and parts else " " if parts else "") + action
    return " ".join(parts)


def _entry_lines(state: StateModel) -> tuple[str, ...]:
    lines: list[str] = []
    if state.on_entry:
        # labelled "entry /" like the exit line (UML); the first line carries the prefix, the others
        # are indented under it so a two-assignment Moore output still reads as one action
        entry = [shorten(_compact(line), BOX_TEXT) for line in state.on_entry.splitlines() if line.strip()]
        lines += ["entry / " + entry[0], *("\u00a0" * 8 + line for line in entry[1:])] if entry else []
    if state.on_exit:
        lines += ["exit / " + shorten(state.on_exit, BOX_TEXT - 7)]
    return tuple(lines)


def _compact(line: str) -> str:
    """Moore outputs shown as ``left``/``right`` so state boxes stay narrow (full text in the tooltip)."""
    return line.replace("leftWheelSpeed", "left").replace("rightWheelSpeed", "right")


def _tooltip(state: StateModel, internal: list[TransitionModel]) -> str:
    parts = [state.name]
    if state.on_entry:
        parts.append("entry / " + state.on_entry)
    if state.on_exit:
        parts.append("exit / " + state.on_exit)
    parts += [transition_text(t, limit=None) for t in internal]
    return "\n".join(parts)


def build_graph(
    model: ChartModel,
    *,
    coverage: Mapping[str, bool] | None = None,
    fired: Mapping[int, bool] | None = None,
    state_counts: Mapping[str, int] | None = None,
    fired_counts: Mapping[int, int] | None = None,
) -> ChartGraph:
    """Describe ``model`` as a graph.

    :param coverage: state name → covered, to colour states (``hillclimb coverage``).
    :param fired: transition index → covered, to colour edges.
    :param state_counts: state name → ticks active, shown in the state (coverage diagrams).
    :param fired_counts: transition index → times fired, shown on each edge: every transition is its
        own edge, so two transitions with the same source and target show their own counts.
    """

    def count_text(t: TransitionModel) -> str:
        return "" if fired_counts is None else f"  ×{fired_counts.get(t.index, 0)}"

    ids = {name: _stable_id(name, i) for i, name in enumerate(model.states)}
    anchor: dict[str, str] = {}  # composite state → node id that edges attach to
    cluster_of: dict[str, str] = {}

    def cov(flag: bool | None) -> Coverage:
        return None if flag is None else ("covered" if flag else "uncovered")

    def visit(name: str, *, region: bool = False) -> Cluster | Node:
        s = model.states[name]
        internal = [t for t in model.transitions_from(name) if t.internal]
        lines = _entry_lines(s) + tuple(
            shorten(transition_text(t), 2 * EDGE_TEXT) + count_text(t) for t in internal
        )
        state_cov = cov(coverage.get(name) if coverage is not None else None)
        count = state_counts.get(name) if state_counts is not None else None
        if not s.is_composite:
            title = {"shallow_history": "H", "deep_history": "H*"}.get(s.kind, s.name)
            return Node(ids[name], s.kind, title, lines, _tooltip(s, internal), state_cov, count)
        cluster = Cluster(
            "cluster_" + ids[name],
            s.name,
            lines,
            orthogonal=s.kind == "orthogonal",
            region=region,
            tooltip=_tooltip(s, internal),
            coverage=state_cov,
            count=count,
        )
        cluster_of[name] = cluster.id
        if s.kind == "compound" and s.initial is not None:
            # no dot for a compound state without `initial` (entered only through its children)
            start = Node(ids[name] + "_init", "initial", "")
            cluster.nodes.append(start)
            anchor[name] = start.id
        for child in s.children:
            part = visit(child, region=s.kind == "orthogonal")
            if isinstance(part, Cluster):
                cluster.clusters.append(part)
            else:
                cluster.nodes.append(part)
        if name not in anchor:  # orthogonal, or no initial: attach to the first child's anchor
            first = s.children[0]
            anchor[name] = anchor.get(first, ids[first])
        return cluster

    top = visit(model.root)
    if isinstance(top, Node):
        top = Cluster("cluster_" + ids[model.root], model.root, nodes=[top])
    graph = ChartGraph(model.name, top, legend=coverage is not None or fired is not None)
    for s in model.states.values():
        if s.kind == "compound" and s.initial is not None and s.initial in model.states:
            graph.edges.append(
                Edge(
                    anchor[s.name],
                    _end(s.initial, ids, anchor),
                    "",
                    f"initial of {s.name}",
                    -1,
                    lhead=cluster_of.get(s.initial),
                )
            )
    for t in model.transitions:
        if t.internal:
            continue
        target: str = t.target  # type: ignore[assignment]
        # clip at a cluster border only when the other end lies outside that cluster
        lhead = cluster_of.get(target) if target not in (t.source, *model.ancestors(t.source)) else None
        ltail = cluster_of.get(t.source) if t.source not in (target, *model.ancestors(target)) else None
        graph.edges.append(
            Edge(
                _end(t.source, ids, anchor),
                _end(target, ids, anchor),
                transition_text(t),
                f"{t.source} → {target}\n{transition_text(t, limit=None)}",
                t.index,
                lhead=lhead,
                ltail=ltail,
                coverage=cov(fired.get(t.index) if fired is not None else None),
                count=fired_counts.get(t.index, 0) if fired_counts is not None else None,
            )
        )
    return graph


def _stable_id(name: str, index: int) -> str:
    return f"s{index}_" + "".join(c if c.isalnum() else "_" for c in name)


def _end(name: str, ids: Mapping[str, str], anchor: Mapping[str, str]) -> str:
    return anchor.get(name, ids[name])
