"""Experiment specs: validation errors name file, line and field; expansion and hashing."""

from __future__ import annotations

from pathlib import Path

import pytest

from hillclimb.errors import ExperimentError
from hillclimb.experiments.executor import plan_tasks
from hillclimb.experiments.spec import builtin_specs, load_spec, spec_from_json

GOOD = """\
name: small
controller:
  kind: bounce
base:
  DRIVE_SPEED: 40
grid:
  CELL_SIZE: [250, 350]
  N_DIRECTIONS: [12, 18]
worlds: [nhc1]
seeds: {start: 5, count: 3}
max_time: 60
batch: 2
"""


def write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "spec.yaml"
    path.write_text(text)
    return path


def error_of(tmp_path: Path, text: str) -> ExperimentError:
    with pytest.raises(ExperimentError) as info:
        load_spec(write(tmp_path, text))
    return info.value


def test_grid_expands_to_every_combination(tmp_path: Path) -> None:
    spec = load_spec(write(tmp_path, GOOD))
    assert [s.as_dict() for s in spec.settings] == [
        {"CELL_SIZE": 250, "DRIVE_SPEED": 40, "N_DIRECTIONS": 12},
        {"CELL_SIZE": 250, "DRIVE_SPEED": 40, "N_DIRECTIONS": 18},
        {"CELL_SIZE": 350, "DRIVE_SPEED": 40, "N_DIRECTIONS": 12},
        {"CELL_SIZE": 350, "DRIVE_SPEED": 40, "N_DIRECTIONS": 18},
    ]
    assert spec.seeds == (5, 6, 7) and spec.max_time == 60.0
    assert spec.settings[0].key == "CELL_SIZE=250,DRIVE_SPEED=40,N_DIRECTIONS=12"


def test_hash_ignores_seeds_and_settings_but_not_conditions(tmp_path: Path) -> None:
    spec = load_spec(write(tmp_path, GOOD))
    assert spec.with_overrides(seeds=50).hash == spec.hash
    assert spec.with_overrides(max_time=61).hash != spec.hash
    assert spec_from_json(spec.to_json()) == spec


def test_tasks_batch_seeds_and_skip_done(tmp_path: Path) -> None:
    spec = load_spec(write(tmp_path, GOOD))
    tasks = plan_tasks(spec, set())
    assert sum(len(t.seeds) for t in tasks) == 4 * 1 * 3 and max(len(t.seeds) for t in tasks) == 2
    first = spec.settings[0].key
    tasks = plan_tasks(spec, {(first, "nhc1", 5), (first, "nhc1", 6)})
    assert sum(len(t.seeds) for t in tasks) == 10
    assert [t.seeds for t in tasks if t.setting.key == first] == [(7,)]


def test_builtin_thesis_specs_reproduce_the_tables() -> None:
    assert {"thesis-4.1", "thesis-4.2", "thesis-4.3"} <= set(builtin_specs())
    spec = load_spec("thesis-4.1")
    assert [s.as_dict()["N_DIRECTIONS"] for s in spec.settings] == [72, 24, 18, 12, 8]
    assert [w.label for w in spec.worlds] == ["nhc1", "nhc3"]
    assert len(spec.seeds) == 100 and spec.max_time == 7200.0
    speeds = load_spec("thesis-4.3")
    assert [s.as_dict()["DRIVE_SPEED"] for s in speeds.settings] == [20, 40, 60, 80, 100]
    # the thesis default is in every table and, under the same conditions, shares its runs
    assert load_spec("thesis-4.2").hash == spec.hash == speeds.hash


@pytest.mark.parametrize(
    ("text", "line", "field", "words"),
    [
        (GOOD.replace("kind: bounce", "kind: lisp"), 3, "controller.kind", "'lisp' is not one of"),
        (GOOD.replace("max_time: 60", "max_time: -1"), 11, "max_time", "-1"),
        (
            GOOD.replace("  CELL_SIZE: [250, 350]", "  CELL_SIZE: 250"),
            7,
            "grid.CELL_SIZE",
            "not of type 'array'",
        ),
        (GOOD.replace("seeds: {start: 5, count: 3}", "seeds: many"), 10, "seeds", "not a valid entry"),
        (GOOD + "colour: red\n", 1, "(top level)", "'colour' was unexpected"),
        (GOOD.replace("worlds: [nhc1]", "worlds:\n  - nhc1\n  - 7"), 11, "worlds.1", "not a valid entry"),
    ],
)
def test_validation_errors_name_line_and_field(
    tmp_path: Path, text: str, line: int, field: str, words: str
) -> None:
    err = error_of(tmp_path, text)
    assert err.location.line == line
    assert err.location.field == field
    assert words in err.message
    assert err.location.file is not None and err.location.file.endswith("spec.yaml")


def test_bad_yaml_and_unknown_spec(tmp_path: Path) -> None:
    err = error_of(tmp_path, "controller: {kind: bounce\nworlds: [a]\n")
    assert err.location.line is not None and "YAML" in err.message
    with pytest.raises(ExperimentError, match="built-in: .*thesis-4.1"):
        load_spec("no-such-spec")


def test_grid_and_settings_exclusive(tmp_path: Path) -> None:
    err = error_of(tmp_path, GOOD + "settings:\n  - {CELL_SIZE: 100}\n")
    assert err.location.field == "settings" and err.location.line == 13


def test_explicit_settings_and_generated_worlds(tmp_path: Path) -> None:
    text = GOOD.replace(
        "grid:\n  CELL_SIZE: [250, 350]\n  N_DIRECTIONS: [12, 18]\n",
        "settings:\n  - {CELL_SIZE: 100}\n  - {CELL_SIZE: 100}\n  - {DRIVE_SPEED: 20}\n",
    )
    text = text.replace("worlds: [nhc1]", "worlds:\n  - nhc1\n  - generate: {seeds: [3, 5]}")
    spec = load_spec(write(tmp_path, text))
    assert [s.as_dict() for s in spec.settings] == [
        {"CELL_SIZE": 100, "DRIVE_SPEED": 40},
        {"DRIVE_SPEED": 20},
    ]
    assert [w.label for w in spec.worlds] == ["nhc1", "generated:3", "generated:4"]
    assert [w.seed for w in spec.worlds] == [None, 3, 4]


def test_overrides_are_checked() -> None:
    spec = load_spec("thesis-4.1")
    with pytest.raises(ExperimentError) as info:
        spec.with_overrides(seeds=0)
    assert info.value.location.field == "--seeds"
