"""The hillclimb-world/1 YAML format: round trip, built-in names, errors naming line and field."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from hillclimb.errors import WorldError
from sim.world.builtin import builtin_world_names, load_world
from sim.world.format import exact_degrees, load_world_file, save_world, world_from_yaml, world_to_yaml
from sim.world.model import Box, Solid, StartPose, World

GOOD = """\
format: hillclimb-world/1
name: tiny
arena: {xmin: 0, ymin: 0, xmax: 4, ymax: 3}
start: {x: 1, y: 1, heading_deg: 90}
solids:
- name: block-1
  height: 0.2
  footprint:
  - [2, 2]
  - [2.5, 2]
  - [2.5, 2.5]
  - [2, 2.5]
boxes:
- name: ramp
  role: ramp
  position: [3, 1, 0.1]
  axis: [1, 0, 0]
  angle_deg: 10
  size: [0.8, 2.0, 0.01]
"""


def _world() -> World:
    return World(
        name="hand-made",
        arena=(0.0, 0.0, 5.0, 4.0),
        start=StartPose(1.0, 2.0, math.radians(-37.5)),
        solids=(Solid("a", ((1.0, 1.0), (2.0, 1.0), (1.5, 1.7)), 0.25),),
        boxes=(
            Box("r", (3.0, 2.0, 0.1), (0.3, -0.2, 0.9), 0.406, (1.5, 4.0, 0.01), "ramp"),
            Box("b", (1.0, 3.0, 0.1), (0.0, 0.0, 1.0), 1e-7, (0.3, 0.3, 0.2), "block"),
        ),
        source=None,
        notes=("one", "two: with colon"),
    )


def test_round_trip(tmp_path: Path) -> None:
    world = _world()
    save_world(world, tmp_path / "w.yaml")
    text = (tmp_path / "w.yaml").read_text()
    assert text.startswith("# hillclimb world file") and "metres" in text and "degrees" in text
    assert "format: hillclimb-world/1" in text and "heading_deg: -37.5" in text
    assert load_world_file(tmp_path / "w.yaml") == world


@pytest.mark.parametrize("name", ["nhc1", "nhc3", "obstacle-front", "south-ramp-left"])
def test_builtins_load_and_round_trip(name: str) -> None:
    world = load_world(name)
    assert world.name == name
    assert world_from_yaml(world_to_yaml(world)) == world


def test_builtin_names_and_unknown_name(tmp_path: Path) -> None:
    assert {"nhc1", "nhc3"} <= set(builtin_world_names())
    with pytest.raises(WorldError) as info:
        load_world("nhc2")
    assert "nhc1" in info.value.message and "nhc3" in info.value.message
    with pytest.raises(WorldError, match="not found"):
        load_world(tmp_path / "missing.yaml")
    (tmp_path / "w.yaml").write_text(GOOD)
    tiny = load_world(str(tmp_path / "w.yaml"))
    assert tiny.start.heading == math.pi / 2 and tiny.ramps()[0].tilt == pytest.approx(math.radians(10))


def test_exact_degrees() -> None:
    rng = np.random.default_rng(7)
    for rad in [0.0, math.pi / 2, 0.406, 1.5708, *rng.uniform(-math.pi, math.pi, 200)]:
        deg = exact_degrees(math.radians(math.degrees(rad)))
        assert math.radians(deg) == math.radians(math.degrees(rad))
    assert exact_degrees(math.pi / 2) == 90.0


def _error(text: str) -> WorldError:
    with pytest.raises(WorldError) as info:
        world_from_yaml(text, file="w.yaml")
    assert info.value.location.file == "w.yaml"
    return info.value


@pytest.mark.parametrize(
    ("old", "new", "line", "field", "words"),
    [
        ("size: [0.8, 2.0, 0.01]", "size: [0.8, 2.0, -0.01]", 19, "boxes[0].size[2]", "less than or equal"),
        ("  height: 0.2", "  height: tall", 7, "solids[0].height", "number"),
        ("  role: ramp", "  role: slope", 15, "boxes[0].role", "ramp, block"),
        ("  angle_deg: 10", "  angle_deg: 10\n  colour: red", 19, "boxes[0].colour", "unknown key"),
        ("format: hillclimb-world/1", "format: hillclimb-world/2", 1, "format", "hillclimb-world/1"),
        ("start: {x: 1, y: 1, heading_deg: 90}", "start: {x: 1, y: 1}", 4, "start", "heading_deg"),
        ("  - [2.5, 2.5]\n", "  - [2.5, 2.5, 1]\n", 11, "solids[0].footprint[2]", "too long"),
        ("start: {x: 1,", "start: {x: 9,", 4, "start.x", "outside the arena"),
        ("xmax: 4", "xmax: -1", 3, "arena.xmax", "greater than xmin"),
        (
            "  - [2.5, 2]\n  - [2.5, 2.5]",
            "  - [2.5, 2.5]\n  - [2.5, 2]",
            8,
            "solids[0].footprint",
            "simple polygon",
        ),
        ("- name: ramp", "- name: block-1", 14, "boxes[0].name", "duplicate"),
        ("axis: [1, 0, 0]", "axis: [0, 0, 0]", 17, "boxes[0].axis", "zero vector"),
        ("  height: 0.2", "  height: .nan", 7, "solids[0].height", "finite"),
    ],
)
def test_errors_name_line_and_field(old: str, new: str, line: int, field: str, words: str) -> None:
    assert old in GOOD
    err = _error(GOOD.replace(old, new, 1))
    assert (err.location.line, err.location.field) == (line, field), err.describe()
    assert words in err.message, err.message


def test_yaml_syntax_error_names_line() -> None:
    err = _error(GOOD.replace("  height: 0.2", "  height: [0.2"))
    assert err.location.line is not None and 7 <= err.location.line <= 9
    assert "YAML syntax error" in err.message


def test_not_a_mapping_and_empty() -> None:
    assert "mapping" in _error("- 1\n- 2\n").message
    assert "empty" in _error("").message
