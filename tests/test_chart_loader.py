"""Loader: structure, line numbers, declarations, parameters, include composition."""

from __future__ import annotations

from pathlib import Path

import pytest

from hillclimb.errors import ChartError, ParameterError
from statecharts.loader import load_chart

CHARTS = Path(__file__).parent / "fixtures" / "charts"


def chart(name: str) -> str:
    return str(CHARTS / f"{name}.yaml")


def test_declarations_are_typed_with_ranges_and_comments() -> None:
    model = load_chart(chart("declarations"))
    speed = model.declarations["DRIVE_SPEED"]
    assert (speed.type, speed.default, speed.value, speed.kind, speed.range, speed.line) == (
        "int",
        40,
        40,
        "parameter",
        (1, 500),
        5,
    )
    assert speed.comment == "mm/s [1, 500] (thesis 4.3)"
    assert model.declarations["HILL_THRESHOLD"].value == 0.02
    assert model.declarations["USE_GRID"].value is True
    turns = model.declarations["turns"]
    assert (turns.kind, turns.type, turns.range) == ("variable", "int", None)
    assert model.inputs_used == {"accelX", "accelY"}
    assert model.outputs_used == {"leftWheelSpeed", "rightWheelSpeed"}


def test_parameter_overrides_are_parsed_by_declared_type() -> None:
    model = load_chart(
        chart("declarations"), params={"DRIVE_SPEED": "80", "HILL_THRESHOLD": "0.03", "USE_GRID": "0"}
    )
    assert model.declarations["DRIVE_SPEED"].value == 80
    assert model.declarations["DRIVE_SPEED"].default == 40
    assert model.declarations["HILL_THRESHOLD"].value == 0.03
    assert model.declarations["USE_GRID"].value is False


@pytest.mark.parametrize(
    ("params", "message"),
    [
        (
            {"SPEED": "1"},
            "SPEED is not a parameter of this chart; known parameters: DRIVE_SPEED: int, "
            "HILL_THRESHOLD: float, USE_GRID: bool",
        ),
        (
            {"DRIVE_SPEED": "fast"},
            "DRIVE_SPEED='fast': expected int; known parameters: DRIVE_SPEED: int, "
            "HILL_THRESHOLD: float, USE_GRID: bool",
        ),
        ({"USE_GRID": "yes"}, "USE_GRID='yes': expected bool (true/false/1/0)"),
        ({"DRIVE_SPEED": "501"}, "DRIVE_SPEED='501': outside the declared range [1, 500]"),
        ({"turns": "3"}, "turns is a variable, not a parameter"),
    ],
)
def test_bad_parameter_overrides(params: dict[str, str], message: str) -> None:
    with pytest.raises(ParameterError) as err:
        load_chart(chart("declarations"), params=params)
    assert message in err.value.message
    assert err.value.location.field == next(iter(params))


def test_preamble_allows_only_declarations() -> None:
    with pytest.raises(ChartError) as err:
        load_chart(chart("bad_preamble"))
    assert err.value.location.line == 5
    assert "or 'name = literal' are allowed, found 'import math'" in str(
        err.value
    )


@pytest.mark.parametrize(
    ("line", "message"),
    [
        ("X: str = 'a'", "declaration of X: type must be int, float or bool, not 'str'"),
        ("X: int = 1.5", "declaration of X: 1.5 is not a int"),
        ("X: int = 2 * 3", "declaration of X: value must be a literal, not '2 * 3'"),
        ("X: int = 600  # [1, 500]", "declaration of X: default 600 is outside its range [1, 500]"),
        ("x = [1]", "or 'name = literal' are allowed, found 'x = [1]' (C has no lists"),
    ],
)
def test_bad_declarations(tmp_path: Path, line: str, message: str) -> None:
    path = tmp_path / "c.yaml"
    path.write_text(
        f"statechart:\n  name: c\n  preamble: |\n    A: int = 1\n    {line}\n  root state:\n    name: r\n"
    )
    with pytest.raises(ChartError) as err:
        load_chart(path)
    assert message in err.value.message
    assert err.value.location.line == 5


def test_bad_yaml_names_the_line() -> None:
    with pytest.raises(ChartError) as err:
        load_chart(chart("bad_yaml"))
    assert str(err.value).startswith(f"{chart('bad_yaml')}:8: invalid YAML")


def test_unknown_key_names_the_line() -> None:
    with pytest.raises(ChartError) as err:
        load_chart(chart("unknown_key"))
    assert err.value.location.line == 10
    assert err.value.message == (
        "transition 1 of state A: unknown key 'evnt' (expected one of: target, event, "
        "guard, action, priority, contract)"
    )


def test_unknown_target_and_duplicate_state(tmp_path: Path) -> None:
    path = tmp_path / "c.yaml"
    path.write_text(
        "statechart:\n  name: c\n  root state:\n    name: r\n    initial: A\n    states:\n"
        "      - name: A\n        transitions:\n          - target: Z\n      - name: A\n"
    )
    with pytest.raises(ChartError) as err:
        load_chart(path)
    assert err.value.location.line == 10
    assert "state A: duplicate state name (first defined at" in err.value.message
    path.write_text(
        "statechart:\n  name: c\n  root state:\n    name: r\n    initial: A\n    states:\n"
        "      - name: A\n        transitions:\n          - target: Z\n"
    )
    with pytest.raises(ChartError) as err:
        load_chart(path)
    assert (err.value.location.line, err.value.message) == (9, "transition A -> Z: unknown target state 'Z'")


def test_missing_file_is_a_chart_error(tmp_path: Path) -> None:
    with pytest.raises(ChartError, match="cannot read chart"):
        load_chart(tmp_path / "nope.yaml")


def test_include_composes_the_included_root_into_the_state() -> None:
    model = load_chart(chart("include_outer"))
    assert list(model.states) == ["controller", "Search", "Forward", "Back", "Done"]
    search = model.states["Search"]
    assert (search.kind, search.children, search.initial, search.parent) == (
        "compound",
        ("Forward", "Back"),
        "Forward",
        "controller",
    )
    assert search.file == chart("include_outer") and search.line == 10
    assert search.included_from == chart("include_inner")
    assert model.states["Forward"].file == chart("include_inner")
    assert model.states["Forward"].line == 10
    labels = [(t.label, t.file.endswith("inner.yaml"), t.line) for t in model.transitions]
    # the included root "search" is renamed to the including state, own transitions kept
    assert labels == [("Search->Done", False, 13), ("Forward->Back", True, 15), ("Back->Search", True, 23)]
    assert set(model.declarations) == {"DRIVE_SPEED", "legs"}
    assert model.events == {"tick", "stop"}


def test_include_conflicting_declaration_names_both_files() -> None:
    with pytest.raises(ChartError) as err:
        load_chart(chart("include_conflict"))
    assert err.value.location.file == chart("include_inner")
    assert err.value.location.line == 4
    assert err.value.message == (
        f"preamble: DRIVE_SPEED is declared as int = 40 here but as int = 50 in {chart('include_conflict')}:4"
    )


def test_include_errors_point_into_the_included_file(tmp_path: Path) -> None:
    (tmp_path / "inner.yaml").write_text(
        "statechart:\n  name: i\n  root state:\n    name: r\n    initial: A\n"
        "    states:\n      - name: A\n        colour: red\n"
    )
    (tmp_path / "outer.yaml").write_text(
        "statechart:\n  name: o\n  root state:\n    name: top\n"
        "    initial: S\n    states:\n      - name: S\n"
        "        include: inner.yaml\n"
    )
    with pytest.raises(ChartError) as err:
        load_chart(tmp_path / "outer.yaml")
    assert (err.value.location.file, err.value.location.line) == (str(tmp_path / "inner.yaml"), 8)
    (tmp_path / "inner.yaml").write_text(
        "statechart:\n  name: i\n  root state:\n    name: r\n    initial: A\n"
        "    states:\n      - name: A\n        include: outer.yaml\n"
    )
    with pytest.raises(ChartError, match="include cycle"):
        load_chart(tmp_path / "outer.yaml")


def test_model_helpers_and_machine() -> None:
    model = load_chart(chart("include_outer"))
    assert model.ancestors("Forward") == ("Search", "controller")
    assert model.descendants("controller") == ("Search", "Forward", "Back", "Done")
    assert model.leaves() == ("Forward", "Back", "Done")
    sub = model.machine("Search")
    assert list(sub.states) == ["Search", "Forward", "Back"]
    assert [t.label for t in sub.transitions] == ["Forward->Back", "Back->Search"]
    with pytest.raises(ChartError) as err:
        model.machine("Forward")
    assert err.value.message == (
        "no compound state 'Forward' to show as a machine; compound states are: controller, Search"
    )


def test_plain_sismic_preamble_infers_the_type_from_the_literal(tmp_path: Path) -> None:
    """Issue 10: sismic's own charts write 'x = 0'; the literal gives the type."""
    path = tmp_path / "c.yaml"
    path.write_text(
        "statechart:\n  name: c\n  preamble: |\n    x = 0\n    limit = 2.5\n    flag = False\n"
        "  root state:\n    name: r\n"
    )
    decls = load_chart(path).declarations
    assert [(d.name, d.type, d.value, d.kind) for d in decls.values()] == [
        ("x", "int", 0, "variable"),
        ("limit", "float", 2.5, "variable"),
        ("flag", "bool", False, "variable"),
    ]
