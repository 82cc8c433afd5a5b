"""Coverage over traces: counts, table, coloured diagram, CLI and bad labels."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from hillclimb.cli import main
from hillclimb.errors import TraceError
from sim.interface import INPUTS_DTYPE
from sim.trace import Trace
from statecharts.coverage import coverage_from_labels
from statecharts.loader import load_chart
from statecharts.render.dot import to_dot
from statecharts.render.graph import build_graph

CHARTS = Path(__file__).parent / "fixtures" / "charts"


def model():
    return load_chart(CHARTS / "include_outer.yaml")


def test_coverage_from_labels_counts_states_and_transitions() -> None:
    cov = coverage_from_labels(
        model(), ["Forward", "Forward", "Back", "Forward"], ["", "Forward->Back", "Back->Search", ""]
    )
    assert cov.state_ticks == {"controller": 4, "Search": 4, "Forward": 3, "Back": 1, "Done": 0}
    assert cov.transition_fired == {0: 0, 1: 1, 2: 1}  # Search->Done never fired
    assert cov.ratio() == (4 / 5, 2 / 3)
    table = cov.table()
    assert "✗   Done                                     0" in table.splitlines()
    assert "✗ Search->Done                               0" in table.splitlines()
    assert table.splitlines()[-1] == "state coverage 4/5 (80.0 %), transition coverage 2/3 (66.7 %)"


def test_parallel_labels_and_multiple_fired() -> None:
    m = load_chart(CHARTS / "sismic_microwave.yaml", lenient=True)
    cov = coverage_from_labels(m, ["closed+idle+off", "cooking+on+open"], ["", "closed->open;cooking->idle"])
    assert cov.states["cooking"] and cov.states["open"] and cov.states["oven"]
    assert cov.state_ticks["idle"] == 1 and cov.state_ticks["microwave"] == 2
    fired = {m.transitions[i].label for i, ok in cov.transitions.items() if ok}
    # a trace written before labels had ordinals: its 'cooking->idle' covers both such transitions
    assert fired == {"closed->open", "cooking->idle#1", "cooking->idle#2"}
    assert sum(cov.transitions.values()) == 3


def test_transitions_with_the_same_source_and_target_are_distinct_rows() -> None:
    m = load_chart(CHARTS / "sismic_microwave.yaml", lenient=True)
    one, two = (t for t in m.transitions if t.source == "cooking" and t.target == "idle")
    assert (one.label, two.label, one.display) == ("cooking->idle#1", "cooking->idle#2", "cooking->idle #1")
    cov = coverage_from_labels(m, ["closed+idle+off"], ["cooking->idle#2"])
    assert (cov.transitions[one.index], cov.transitions[two.index]) == (False, True)
    rows = [line for line in cov.table().splitlines() if "cooking->idle" in line]
    assert rows == [f"✗ {'cooking->idle #1':<36} {0:>7}", f"  {'cooking->idle #2':<36} {1:>7}"]


def test_the_initial_configuration_and_fired_sources_count_as_visited() -> None:
    # the thesis controller starts in Paused/Paused Ready; the first recorded tick is already after
    # Paused Ready -> Resuming fired (the bug of issue 10): both states were active
    m = load_chart(Path(__file__).parents[1] / "statecharts" / "charts" / "controller.yaml")
    first = next(t for t in m.transitions if t.source == "Paused Ready")
    cov = coverage_from_labels(m, [f"{first.target}"], [first.label])
    assert cov.states["Paused"] and cov.states["Paused Ready"]
    assert cov.state_ticks["Paused Ready"] == 0  # no recorded tick, still covered
    assert "  (covered with 0 ticks: active only before the first recorded step, or as the" in cov.table()


def test_internal_transitions_are_named_as_such() -> None:
    m = load_chart(Path(__file__).parents[1] / "statecharts" / "charts" / "controller.yaml")
    internal = [t for t in m.transitions if t.internal]
    assert internal and all(t.display.startswith(f"{t.source} (internal)") for t in internal)
    rows = coverage_from_labels(m, [], []).table().splitlines()
    assert not [r for r in rows if r.rstrip(" 0").endswith("->")]
    assert f"✗ {internal[0].source + ' (internal)':<36} {0:>7}" in rows


def test_unknown_labels_name_the_trace() -> None:
    with pytest.raises(TraceError) as err:
        coverage_from_labels(model(), ["Nowhere"], [""], source="t.npz")
    assert err.value.message == "state 'Nowhere' is not a state of chart 'include outer' (wrong --chart?)"
    with pytest.raises(TraceError, match="transition 'Back->Done' is not a transition"):
        coverage_from_labels(model(), ["Back"], ["Back->Done"])


def test_coverage_diagram_marks_uncovered() -> None:
    m = model()
    cov = coverage_from_labels(m, ["Forward"], ["Forward->Back"])
    dot = to_dot(build_graph(m, coverage=cov.states, fired=cov.transitions)).to_string()
    assert "dashed" in dot and "#c62828" in dot and "#2e7d32" in dot


def write_trace(path: Path, states: list[str], fired: list[str]) -> Path:
    n = len(states)
    labels_s = list(dict.fromkeys(states))
    labels_f = list(dict.fromkeys(["", *fired]))
    trace = Trace(
        time=np.arange(n) * 0.1,
        pose=np.zeros((n, 5)),
        inputs=np.zeros(n, INPUTS_DTYPE),
        left=np.zeros(n, np.int16),
        right=np.zeros(n, np.int16),
        phase=np.zeros(n, np.int8),
        state=np.array([labels_s.index(s) for s in states], np.int32),
        fired=np.array([labels_f.index(f) for f in fired], np.int32),
        state_labels=labels_s,
        fired_labels=labels_f,
    )
    return trace.save(path)


def test_cli_over_two_traces(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    a = write_trace(tmp_path / "a.npz", ["Forward", "Back"], ["", "Forward->Back"])
    b = write_trace(tmp_path / "b.npz", ["Forward", "Done"], ["", "Search->Done"])
    out = tmp_path / "cov.dot"
    code = main(["coverage", str(a), str(b), "--chart", str(CHARTS / "include_outer.yaml"), "-o", str(out)])
    assert code == 0
    text = capsys.readouterr().out
    assert "state coverage 5/5 (100.0 %), transition coverage 2/3 (66.7 %)" in text
    assert out.read_text().count("#c62828") >= 1  # Back->Search uncovered
