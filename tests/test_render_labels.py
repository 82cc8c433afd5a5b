"""Diagram labels (issue 13): ``entry /`` like ``exit /``, no initial dot without ``initial``, every edge
label tied to its edge, and the position Graphviz gives each label lies on its edge."""

from __future__ import annotations

import json
import math
import shutil
import subprocess
from pathlib import Path

import pytest

from statecharts.loader import load_chart
from statecharts.render.dot import to_dot
from statecharts.render.graph import build_graph

CHARTS = Path(__file__).parent / "fixtures" / "charts"
THESIS = Path(__file__).resolve().parent.parent / "statecharts" / "charts"


def bezier_points(points: list[list[float]]) -> list[tuple[float, float]]:
    """Points along a Graphviz B-spline (cubic Bézier segments sharing end points)."""
    out = []
    for i in range(0, len(points) - 3, 3):
        (ax, ay), (bx, by), (cx, cy), (dx, dy) = points[i : i + 4]
        for k in range(21):
            t = k / 20
            w = ((1 - t) ** 3, 3 * t * (1 - t) ** 2, 3 * t * t * (1 - t), t**3)
            x = w[0] * ax + w[1] * bx + w[2] * cx + w[3] * dx
            out.append((x, w[0] * ay + w[1] * by + w[2] * cy + w[3] * dy))
    return out


def label_box(edge: dict) -> tuple[float, float, float, float]:
    """Bounding box (x0, y0, x1, y1) of an edge label's text lines in a ``dot -Tjson`` layout."""
    xs: list[float] = []
    ys: list[float] = []
    for op in edge["_ldraw_"]:
        if op["op"] == "T":
            (x, y), w = op["pt"], op["width"]
            x0 = {"c": x - w / 2, "l": x, "r": x - w}[op["align"]]
            xs += [x0, x0 + w]
            ys += [y - 3, y + 9]  # baseline; 9 pt font
    return min(xs), min(ys), max(xs), max(ys)


def test_entry_actions_are_labelled_like_exit_actions() -> None:
    dot = to_dot(build_graph(load_chart(CHARTS / "search_machine.yaml"))).to_string()
    drive = next(x for x in dot.splitlines() if "<b>Drive</b>" in x).split("tooltip=")[0]  # the box
    assert "entry / left = DRIVE_SPEED" in drive
    # the second Moore output is indented under the first, without a second prefix
    assert drive.count("entry /") == 1 and "right = DRIVE_SPEED" in drive


def test_no_initial_dot_in_a_compound_state_without_initial() -> None:
    model = load_chart(CHARTS / "compound_no_initial.yaml", lenient=True)
    graph = build_graph(model)
    group = graph.top.clusters[0]
    assert group.title == "Group" and [n.kind for n in group.nodes] == ["basic", "basic"]
    assert [n.kind for n in graph.top.nodes] == ["initial", "basic"]  # the root has `initial: Idle`
    reset = next(e for e in graph.edges if e.label == "reset")
    # a transition leaving the compound state starts at its first child, clipped at its border
    assert reset.ltail == group.id and reset.source == group.nodes[0].id


@pytest.mark.skipif(shutil.which("dot") is None, reason="Graphviz is not installed")
@pytest.mark.parametrize(("chart", "rankdir"), [("controller", "LR"), ("search", "TB"), ("climb", "TB")])
def test_every_edge_label_is_placed_on_its_edge(chart: str, rankdir: str) -> None:
    """Lay the chart out with Graphviz and measure, for every labelled transition, the gap between its
    label's text and its drawn spline. An edge clipped at a cluster border (``lhead``/``ltail``) is routed
    after dot placed its label, so it carries ``decorate``: a line drawn from the label to the edge."""
    graph = to_dot(build_graph(load_chart(THESIS / f"{chart}.yaml", lenient=True)), rankdir=rankdir)
    run = subprocess.run(
        ["dot", "-Tjson"], input=graph.to_string(), capture_output=True, text=True, check=True
    )
    checked = 0
    for edge in json.loads(run.stdout)["edges"]:
        if not edge.get("label"):
            continue
        checked += 1
        if "lhead" in edge or "ltail" in edge:
            assert edge.get("decorate") == "true", edge["label"]
            assert any(op["op"] == "L" for op in edge["_ldraw_"]), edge["label"]  # the joining line
            continue
        x0, y0, x1, y1 = label_box(edge)
        spline = [p for op in edge["_draw_"] if op["op"] == "b" for p in bezier_points(op["points"])]
        gap = min(math.hypot(max(x0 - x, 0.0, x - x1), max(y0 - y, 0.0, y - y1)) for x, y in spline)
        assert gap < 12.0, (edge["label"], gap)  # points; the text touches its own edge
    assert checked >= 10
