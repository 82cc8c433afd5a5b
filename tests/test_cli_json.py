"""CLI output conventions (issue 13): ``--json`` prints exactly one JSON document on stdout, ``render -o -``
writes the diagram to stdout, flags show no ``<bool>`` metavar, help texts list the accepted values."""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET
from pathlib import Path

import pydot
import pytest

from hillclimb.cli import main
from sim.trace import Trace

CHART = Path(__file__).resolve().parent.parent / "statecharts" / "charts" / "search.yaml"
SPEC = """\
name: bounce-json
controller: {kind: bounce}
worlds: [obstacle-front]
seeds: 2
max_time: 20
batch: 2
"""


def stdout_json(capsys: pytest.CaptureFixture[str], argv: list[str], *, code: int = 0) -> object:
    """Run ``hillclimb argv``; stdout must be a single JSON document and nothing else."""
    capsys.readouterr()
    assert main(argv) == code
    out = capsys.readouterr().out
    return json.loads(out)  # raises if anything else was printed to stdout


@pytest.fixture(scope="module")
def trace_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("trace") / "t.npz"
    assert main(["run", "--world", "obstacle-front", "--max-time", "20", "--trace", str(path), "--json"]) == 0
    return path


def test_worlds_list_json(capsys: pytest.CaptureFixture[str]) -> None:
    worlds = stdout_json(capsys, ["worlds", "list", "--json"])
    assert isinstance(worlds, list)
    by_name = {w["name"]: w for w in worlds}
    assert {"nhc1", "nhc3", "obstacle-front", "south-ramp-left"} <= set(by_name)
    assert by_name["nhc1"]["width"] == pytest.approx(6.4) and by_name["nhc1"]["ramps"] == 1
    assert by_name["obstacle-front"]["ramps"] == 0


def test_trace_show_json(capsys: pytest.CaptureFixture[str], trace_file: Path) -> None:
    summary = stdout_json(capsys, ["trace", "show", str(trace_file), "--json"])
    assert isinstance(summary, dict)
    tr = Trace.load(trace_file)
    assert summary["ticks"] == len(tr) > 1000  # 20 s of 15 ms ticks
    assert summary["metadata"]["world"] == tr.metadata["world"]
    assert sum(summary["states"].values()) == len(tr)
    assert any("Drive" in label for label in summary["states"])


def test_coverage_json_and_diagram_with_counts(
    capsys: pytest.CaptureFixture[str], trace_file: Path, tmp_path: Path
) -> None:
    dot_path = tmp_path / "cov.dot"
    cov = stdout_json(capsys, ["coverage", str(trace_file), "--json", "-o", str(dot_path)])
    assert isinstance(cov, dict)
    states = {s["name"]: s for s in cov["states"]}
    assert states["Drive"]["covered"] and states["Drive"]["ticks"] > 0
    assert not states["Done"]["covered"] and states["Done"]["ticks"] == 0
    fired = [t for t in cov["transitions"] if t["fired"]]
    assert fired and all(t["covered"] for t in fired)
    assert 0 < cov["transition_coverage"] < 1
    # the diagram shows the same counts: a legend, ticks in the states, ×N on every transition's edge
    graph = pydot.graph_from_dot_data(dot_path.read_text())[0]
    text = graph.to_string()
    assert "coverage_legend" in text and "times the transition fired" in text
    assert f"{states['Drive']['ticks']:,} ticks" in text
    edge_labels = [e.get_label() or "" for e in graph.get_edges()]
    counted = [label for label in edge_labels if label.startswith('"×')]
    # every external transition carries its count (internal ones are listed in their state box)
    assert len(counted) == sum(1 for t in cov["transitions"] if t["target"])
    for t in fired:
        if t["target"]:
            assert any(label.startswith(f'"×{t["fired"]:,}') for label in counted), t


def test_render_to_stdout(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["render", str(CHART), "-o", "-", "--format", "dot"]) == 0
    dot = capsys.readouterr().out
    assert pydot.graph_from_dot_data(dot)[0].get_compound() == "true"
    assert main(["render", str(CHART), "-o", "-", "--format", "puml"]) == 0
    puml = capsys.readouterr().out
    assert puml.startswith("@startuml") and puml.rstrip().endswith("@enduml")
    assert main(["render", str(CHART), "-o", "-", "-f", "svg"]) == 0
    svg = ET.fromstring(capsys.readouterr().out)
    assert svg.tag.endswith("svg")
    assert "Bump Backup" in ET.tostring(svg, encoding="unicode")


def test_render_to_stdout_needs_a_format(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    assert main(["render", str(CHART), "-o", "-"]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert captured.err.strip() == (
        "error: --format: writing to stdout (-o -) needs --format svg|png|pdf|dot|puml"
    )
    assert main(["render", str(CHART), "-o", str(tmp_path / "c.svg"), "--format", "dot"]) == 2
    assert "--format dot does not match the file name 'c.svg'" in capsys.readouterr().err


def test_sweep_json_summary(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    spec = tmp_path / "spec.yaml"
    spec.write_text(SPEC)
    db = tmp_path / "r.db"
    summary = stdout_json(capsys, ["sweep", str(spec), "-o", str(db), "--workers", "1", "--json"])
    assert isinstance(summary, dict)
    assert summary["spec"] == "bounce-json" and summary["database"] == str(db)
    assert (summary["total"], summary["skipped"], summary["ran"]) == (2, 0, 2)
    again = stdout_json(capsys, ["sweep", str(spec), "-o", str(db), "--workers", "1", "--json", "-q"])
    assert isinstance(again, dict)
    assert (again["skipped"], again["ran"]) == (2, 0)


def test_equivalence_json(capsys: pytest.CaptureFixture[str]) -> None:
    argv = ["equivalence", "--worlds", "obstacle-front", "--generated", "0", "--faults", "clean",
            "--max-time", "3", "--json"]
    report = stdout_json(capsys, argv)
    assert isinstance(report, dict)
    assert (report["missions"], report["identical"]) == (1, 1)
    (mission,) = report["results"]
    assert mission["world"] == "obstacle-front" and mission["identical"] and mission["divergence"] is None
    assert mission["ticks"] == report["ticks"] == 200  # 3 s of 15 ms ticks


def test_flags_have_no_bool_metavar(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("COLUMNS", "160")
    for argv in (["--help"], ["run", "--help"], ["coverage", "--help"], ["worlds", "list", "--help"]):
        assert main(argv) == 0
        out = capsys.readouterr().out
        assert "--help" in out and "<bool>" not in out, argv
    assert main(["run", "--help"]) == 0
    out = capsys.readouterr().out
    # every accepted value is listed: enum choices in the type column, worlds in the help text
    for values in ("sismic|c|bounce", "clean|thesis", "thesis|lab", "nhc1, nhc3, obstacle-front"):
        assert values in out, values
    # the worlds imported from the CyberSim folder too (sim/cli.py names them without importing the loader)
    from sim.world.builtin import IMPORTED

    assert all(name in out for name in IMPORTED), list(IMPORTED)
    assert main(["render", "--help"]) == 0
    assert "svg|png|pdf|dot|puml" in capsys.readouterr().out
