"""hillclimb check: one fixture per defect kind, asserting the exact finding."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from hillclimb.cli import main
from statecharts.analysis import check_model
from statecharts.loader import load_chart
from statecharts.model import Finding

CHARTS = Path(__file__).parent / "fixtures" / "charts"


def findings(name: str) -> list[Finding]:
    return check_model(load_chart(CHARTS / f"{name}.yaml", lenient=True))


def only(name: str, kind: str) -> Finding:
    found = [f for f in findings(name) if f.kind == kind]
    assert len(found) == 1, found
    return found[0]


def test_unreachable_state() -> None:
    f = only("defect_unreachable", "unreachable")
    # a design defect sismic and the C both run: a warning (check exit 0 <=> generate succeeds)
    assert (f.severity, f.element, f.line, f.message) == (
        "warning",
        "state Orphan",
        11,
        "unreachable from the initial configuration",
    )


def test_trap_state() -> None:
    f = only("defect_trap", "trap")
    assert (f.severity, f.element, f.line) == ("warning", "state Stuck", 13)
    assert f.message == "trap state: no final state can be reached from it"


def test_guard_overlap_with_witness() -> None:
    f = only("defect_overlap", "overlap")
    assert f.severity == "warning"
    assert f.element == "transition Drive -> Turn and transition Drive -> Backup"
    assert f.line == 13
    # the high-priority Drive -> Done does not conflict; the witness satisfies both guards
    w = f.witness
    assert w is not None and w["bumpLeft"] is True
    assert w["wallSignal"] >= w["WALL_THRESHOLD"] and w["wallSignal"] > 100
    assert 0 <= w["WALL_THRESHOLD"] <= 4095
    assert "sismic raises NonDeterminismError" in f.message


def test_never_true_guard() -> None:
    f = only("defect_never_true", "never_true")
    assert (f.severity, f.line, f.message) == (
        "warning",
        12,
        "guard 'netDistance > LIMIT and netDistance < LIMIT' can never be true",
    )


def test_moore_violation_is_a_finding() -> None:
    f = only("moore_violation", "moore")
    assert (f.severity, f.line, f.element) == ("error", 13, "transition Drive -> Stop on bump (action)")


def test_undeclared_variable() -> None:
    f = only("defect_undeclared", "undeclared")
    assert (f.severity, f.line, f.element) == ("error", 13, "transition A -> Done on go (guard)")
    assert f.message.startswith("name 'counter' is not declared")


def test_bad_initial() -> None:
    f = only("defect_bad_initial", "initial")
    assert (f.severity, f.element, f.line, f.message) == (
        "error",
        "state root",
        4,
        "initial 'Missing' is not one of its children (A, Done)",
    )


def test_sismic_style_examples() -> None:
    micro = findings("sismic_microwave")
    assert {(f.kind, f.severity) for f in micro} == {("trap", "warning"), ("unused", "warning")}
    assert [f.message for f in micro if f.kind == "unused"] == ["variable power is declared but never used"]
    elevator = findings("sismic_elevator")
    assert [(f.kind, f.element) for f in elevator] == [("history", "state history")]


def test_clean_chart_has_no_findings() -> None:
    controller = Path(__file__).parents[1] / "statecharts" / "charts" / "controller.yaml"
    assert check_model(load_chart(controller)) == []


def test_sub_chart_without_grid_parameters_cannot_generate() -> None:
    # the search machine alone calls the navigation functions without the grid's parameters
    (f,) = findings("search_machine")
    assert (f.kind, f.severity, f.element) == ("c", "error", "preamble")
    assert "need the number parameter(s) GRID_CELLS, CELL_SIZE" in f.message


def test_cli_json_and_exit_status(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["check", str(CHARTS / "defect_trap.yaml"), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert (report["errors"], report["warnings"]) == (0, 1)
    assert main(["check", str(CHARTS / "defect_trap.yaml"), "--json", "--strict"]) == 1
    report = json.loads(capsys.readouterr().out)
    assert report["errors"] == 1
    assert report["findings"][0] == {
        "kind": "trap",
        "severity": "warning",
        "element": "state Stuck",
        "file": str(CHARTS / "defect_trap.yaml"),
        "line": 13,
        "message": "trap state: no final state can be reached from it",
        "witness": None,
    }
    assert main(["check", str(CHARTS / "sismic_elevator.yaml")]) == 0
    assert "0 error(s), 1 warning(s)" in capsys.readouterr().out


def test_cli_malformed_yaml_is_one_line(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["check", str(CHARTS / "bad_yaml.yaml")]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"error: {CHARTS / 'bad_yaml.yaml'}:8: invalid YAML")
    assert len(err.strip().splitlines()) == 1


def _write(tmp_path: Path, root: str) -> Path:
    path = tmp_path / "c.yaml"
    path.write_text("statechart:\n  name: c\n  root state:\n" + root)
    return path


def _priority_chart(tmp_path: Path, high: str) -> Path:
    return _write(
        tmp_path,
        "    name: root\n    initial: a\n    states:\n      - name: a\n        transitions:\n"
        f"          - target: b\n{high}            priority: high\n"
        "          - target: c\n            priority: low\n"
        "          - target: d\n            priority: low\n"
        "      - name: b\n      - name: c\n      - name: d\n",
    )


def test_a_higher_priority_transition_that_always_wins_is_no_overlap(tmp_path: Path) -> None:
    # sismic's tests/yaml/priority.yaml: the 'high' eventless transition with no guard always wins
    path = _priority_chart(tmp_path, "")
    assert [f for f in check_model(load_chart(path)) if f.kind == "overlap"] == []
    # when it can be disabled the two low ones clash whatever the inputs, and the message says so
    path = _priority_chart(tmp_path, "            guard: bumpLeft\n")
    (f,) = [f for f in check_model(load_chart(path)) if f.kind == "overlap"]
    assert f.witness == {}
    assert f.message.endswith("the C reports it), whatever the inputs (neither guard reads a variable)")


def test_compound_without_initial_is_what_sismic_does(tmp_path: Path) -> None:
    # entered only through its children (sismic's elevator: 'moving'): nothing to report
    inner = (
        "      - name: M\n        states:\n          - name: m1\n            transitions:\n"
        "              - target: m2\n                guard: bumpLeft\n          - name: m2\n"
    )
    path = _write(
        tmp_path,
        "    name: root\n    initial: A\n    states:\n      - name: A\n        transitions:\n"
        "          - target: m1\n            guard: wall\n" + inner,
    )
    assert [f for f in check_model(load_chart(path)) if f.kind == "initial"] == []
    # entered as a whole: sismic enters no child, a warning says so (the chart still generates)
    path.write_text(path.read_text().replace("target: m1", "target: M"))
    (f,) = [f for f in check_model(load_chart(path)) if f.kind == "initial"]
    assert (f.severity, f.element) == ("warning", "state M")
    assert "sismic then stays in it with none of its children (m1, m2) active" in f.message


def test_a_reactive_chart_gets_one_warning(tmp_path: Path) -> None:
    path = _write(
        tmp_path,
        "    name: root\n    initial: A\n    states:\n      - name: A\n        transitions:\n"
        "          - target: B\n            event: go\n      - name: B\n        transitions:\n"
        "          - target: A\n            event: go\n",
    )
    traps = [f for f in check_model(load_chart(path)) if f.kind == "trap"]
    assert [(f.severity, f.element) for f in traps] == [("warning", "state root")]


def test_a_bool_parameter_is_a_switch_both_of_whose_values_count(tmp_path: Path) -> None:
    # an option that is off by default (improved.yaml's BLIND_FOLLOW) guards a transition that runs as soon
    # as a user switches it on: not a never-true guard; a guard false under both values still is
    path = tmp_path / "c.yaml"
    path.write_text(
        "statechart:\n  name: c\n  preamble: |\n    OPTION: bool = False\n  root state:\n    name: root\n"
        "    initial: a\n    states:\n      - name: a\n        transitions:\n"
        "          - target: b\n            guard: OPTION and bumpLeft\n"
        "          - target: b\n            guard: OPTION and not OPTION\n            priority: 1\n"
        "      - name: b\n")
    found = [f for f in check_model(load_chart(path)) if f.kind == "never_true"]
    assert [f.message for f in found] == ["guard 'OPTION and not OPTION' can never be true"]
