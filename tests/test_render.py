"""Diagrams: DOT structure (clusters, edges, labels), PlantUML, one real Graphviz run, errors."""

from __future__ import annotations

import shutil
from pathlib import Path

import pydot
import pytest

from hillclimb.cli import main
from hillclimb.errors import ChartError
from statecharts.loader import load_chart
from statecharts.render import RenderError, render_chart
from statecharts.render.dot import to_dot
from statecharts.render.graph import build_graph, transition_text

CHARTS = Path(__file__).parent / "fixtures" / "charts"


def dot_of(name: str, tmp_path: Path) -> pydot.Dot:
    model = load_chart(CHARTS / f"{name}.yaml", lenient=True)
    render_chart(model, tmp_path / "c.dot")  # the file is written from the same pydot graph
    return to_dot(build_graph(model))


def clusters(g: pydot.Graph) -> list[pydot.Subgraph]:
    out = []
    for sub in g.get_subgraphs():
        out.append(sub)
        out += clusters(sub)
    return out


def test_composed_chart_clusters_edges_and_labels(tmp_path: Path) -> None:
    g = dot_of("include_outer", tmp_path)
    assert g.get_compound() == "true"
    names = [c.get_name() for c in clusters(g)]
    assert names == ["cluster_s0_controller", "cluster_s1_Search"]
    edges = {(e.get_source(), e.get_destination()): e for e in g.get_edges()}
    # initial pseudo-states point at the initial child; the composite Search is clipped at its border
    assert ("s0_controller_init", "s1_Search_init") in edges
    assert edges[("s0_controller_init", "s1_Search_init")].get_lhead() == "cluster_s1_Search"
    stop = edges[("s1_Search_init", "s4_Done")]
    assert (stop.get_label(), stop.get_ltail()) == ('"stop"', "cluster_s1_Search")
    back = edges[("s3_Back", "s1_Search_init")]
    assert back.get_label() == '"tick\\n/ legs += 1"' and back.get_lhead() is None
    done = g.get_node("s4_Done") or [n for c in clusters(g) for n in c.get_node("s4_Done")]
    assert done[0].get_peripheries() == "2"
    assert "left = 0" in done[0].get_label()


def test_edge_text_is_shortened_with_full_tooltip(tmp_path: Path) -> None:
    model = load_chart(CHARTS / "search_machine.yaml")
    t = next(t for t in model.transitions if t.source == "Test for Hill" and t.target == "Climb Hill")
    assert transition_text(t) == "«high» [accelX * accelX + accelY *\naccelY >= HILL_THRESHOLD]"
    t = next(t for t in model.transitions if t.source == "Test for Hill" and t.target == "Drive")
    assert (
        transition_text(t, limit=None)
        == "[not wall and wallSignal < WALL_THRESHOLD and not (bumpLeft or bumpRight)]"
    )
    assert transition_text(t).endswith("…]")
    edge = next(e for e in build_graph(model).edges if e.index == t.index)
    assert "not (bumpLeft or bumpRight)" in edge.tooltip


def test_parallel_history_and_internal_transitions(tmp_path: Path) -> None:
    g = dot_of("sismic_microwave", tmp_path)
    regions = [c for c in clusters(g) if "dashed" in (c.get("style") or "")]
    assert sorted(c.get_name() for c in regions) == ["cluster_s1_oven", "cluster_s4_door", "cluster_s7_lamp"]
    cooking = [n for c in clusters(g) for n in c.get_node("s3_cooking")][0]
    assert "tick / timer = timer - 1" in cooking.get_label()  # internal transition inside the box
    g = dot_of("sismic_elevator", tmp_path)
    history = [n for c in clusters(g) for n in c.get_node("s3_history")][0]
    assert (history.get_shape(), history.get_label()) == ("circle", "H*")


def test_machine_option_and_unknown_machine(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "m.dot"
    assert main(["render", str(CHARTS / "include_outer.yaml"), "--machine", "Search", "-o", str(out)]) == 0
    text = out.read_text()
    assert "Forward" in text and "Done" not in text
    assert main(["render", str(CHARTS / "include_outer.yaml"), "--machine", "Nope", "-o", str(out)]) == 2
    assert "no compound state 'Nope' to show as a machine; compound states are: controller, Search" in (
        capsys.readouterr().err
    )


def test_plantuml_through_sismic(tmp_path: Path) -> None:
    out = render_chart(load_chart(CHARTS / "include_outer.yaml"), tmp_path / "c.puml")
    text = out.read_text()
    assert text.startswith("@startuml") and 'state "Search" as Search {' in text


def test_graphviz_renders_svg_with_tooltips(tmp_path: Path) -> None:
    out = render_chart(load_chart(CHARTS / "search_machine.yaml"), tmp_path / "c.svg")
    svg = out.read_text()
    assert svg.lstrip().startswith("<?xml") and "<svg" in svg
    assert "Bump Backup" in svg and "not (bumpLeft or bumpRight)" in svg


def test_missing_graphviz_message(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(shutil, "which", lambda name: None)
    model = load_chart(CHARTS / "search_machine.yaml")
    with pytest.raises(RenderError, match="apt-get install graphviz"):
        render_chart(model, tmp_path / "c.png")
    render_chart(model, tmp_path / "c.dot")  # still works without Graphviz
    with pytest.raises(ChartError, match="unknown diagram format '.gif'"):
        render_chart(model, tmp_path / "c.gif")
