"""Worlds with several ramps (issue 11 item 3): the ``hill`` field of the world format (one clear error
naming file, line and field), the ``decoys`` family kind (one hill with a free top, dead ends against a
backstop, every foot reachable), the physical limit on the hill, and the pictures telling them apart."""

from __future__ import annotations

import math
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from shapely.geometry import LineString, Polygon

from hillclimb.errors import WorldError
from sim.controllers import ScriptedController
from sim.interface import PHASE_SEARCH
from sim.mission import run_missions
from sim.world.family import KINDS, kind_for
from sim.world.format import load_world_file, world_from_yaml, world_to_yaml
from sim.world.generate import (
    _APPROACH,
    _DROP_CLEARANCE,
    ROBOT_RADIUS,
    approach_point,
    decoy_feet_reachable,
    generate_world,
    ramp_top_reachable,
    reaches_ramp_foot,
)
from sim.world.limits import CLIFF_AHEAD, physical_limit
from sim.world.model import StartPose

TWO_RAMPS = """\
format: hillclimb-world/1
name: two
arena: {xmin: 0, ymin: 0, xmax: 8, ymax: 6}
start: {x: 1, y: 1, heading_deg: 90}
boxes:
- name: hill
  role: ramp
  hill: true
  position: [3, 3, 0.1]
  axis: [1, 0, 0]
  angle_deg: 10
  size: [0.8, 2.0, 0.01]
- name: decoy
  role: ramp
  hill: false
  position: [6, 3, 0.1]
  axis: [1, 0, 0]
  angle_deg: 10
  size: [0.8, 2.0, 0.01]
- name: box
  role: block
  position: [1, 5, 0.1]
  axis: [0, 0, 1]
  angle_deg: 0
  size: [0.3, 0.3, 0.2]
"""
SEEDS = range(6)


def _error(text: str) -> WorldError:
    with pytest.raises(WorldError) as info:
        world_from_yaml(text, file="w.yaml")
    assert info.value.location.file == "w.yaml"
    return info.value


def test_the_hill_field_round_trips_and_marks_the_ramps() -> None:
    world = world_from_yaml(TWO_RAMPS)
    assert [(f.name, f.hill) for f in world.ramps()] == [("hill", True), ("decoy", False)]
    assert world.hill() is not None and world.hill().name == "hill"  # type: ignore[union-attr]
    assert world_from_yaml(world_to_yaml(world)) == world
    # one ramp and no hill field: it is the hill (every world file written before the field existed)
    single = TWO_RAMPS.replace("  hill: true\n", "")
    single = single[: single.index("- name: decoy")] + single[single.index("- name: box"):]
    assert [(f.name, f.hill) for f in world_from_yaml(single).ramps()] == [("hill", True)]


@pytest.mark.parametrize(
    ("old", "new", "line", "field", "words"),
    [
        ("  hill: true\n", "", 6, "boxes[0].hill", "exactly one must say hill: true"),
        ("  hill: false\n", "  hill: true\n", 15, "boxes[1].hill", "exactly one may say hill: true, found 2"),
        ("  hill: true\n", "  hill: yes please\n", 8, "boxes[0].hill", "boolean"),
        ("  role: block\n", "  role: block\n  hill: false\n", 22, "boxes[2].hill", "only for ramps"),
    ],
)
def test_hill_errors_name_line_and_field(old: str, new: str, line: int, field: str, words: str) -> None:
    assert old in TWO_RAMPS
    err = _error(TWO_RAMPS.replace(old, new, 1))
    assert (err.location.line, err.location.field) == (line, field), err.describe()
    assert words in err.message, err.message


def test_the_only_ramp_cannot_be_a_decoy_and_code_worlds_are_checked_too() -> None:
    text = TWO_RAMPS[: TWO_RAMPS.index("- name: decoy")].replace("hill: true", "hill: false")
    err = _error(text)
    assert (err.location.line, err.location.field) == (8, "boxes[0].hill") and "only ramp" in err.message
    from sim.config import SimConfig
    from sim.scene import compile_scene

    world = world_from_yaml(TWO_RAMPS)
    unmarked = replace(world, boxes=tuple(replace(b, hill=None) for b in world.boxes))
    with pytest.raises(WorldError, match="exactly one must say hill: true"):
        compile_scene(unmarked, SimConfig())


def test_a_bad_hill_field_is_one_message_from_the_cli(tmp_path: Path) -> None:
    bad = tmp_path / "w.yaml"
    bad.write_text(TWO_RAMPS.replace("  hill: false\n", "  hill: true\n", 1))
    out = subprocess.run([sys.executable, "-m", "hillclimb.cli", "worlds", "limit", str(bad)],
                         capture_output=True, text=True, timeout=120)
    assert out.returncode != 0 and "Traceback" not in out.stderr
    assert "w.yaml:15" in out.stderr and "boxes[1].hill" in out.stderr, out.stderr


@pytest.fixture(scope="module")
def decoys() -> list:  # type: ignore[type-arg]
    return [generate_world(seed=seed, family="decoys") for seed in SEEDS]


def test_decoy_worlds_have_one_free_hill_and_dead_ends(decoys) -> None:  # type: ignore[no-untyped-def]
    for world in decoys:
        faces = world.ramps()
        hills, dead = [f for f in faces if f.hill], [f for f in faces if not f.hill]
        assert len(hills) == 1 and 1 <= len(dead) <= 2, world.name
        assert reaches_ramp_foot(world) and ramp_top_reachable(world) and decoy_feet_reachable(world)
        hill = hills[0]
        ehat = np.asarray(hill.e_u[:2]) / np.linalg.norm(hill.e_u[:2])
        hill_top = LineString([hill.point(hill.length, 0)[:2], hill.point(hill.length, hill.width)[:2]])
        drop_zone = Polygon([*hill_top.coords, *(np.asarray(hill_top.coords[::-1]) + ehat * _DROP_CLEARANCE)])
        approach = Polygon(hill.corners()[:, :2]).union(
            Polygon(hill.corners()[:, :2] - ehat * _APPROACH)).convex_hull
        for face in dead:
            name = face.name.replace("decoy", "backstop")
            stop = next(s for s in world.solids if s.name == name)
            foot = Polygon(stop.footprint)
            top = LineString([face.point(face.length, 0)[:2], face.point(face.length, face.width)[:2]])
            # the whole top edge lies on the backstop's face, which stands 0.15-0.30 m above it
            assert foot.buffer(1e-6).contains(top), world.name
            assert 0.15 - 1e-3 <= stop.height - face.top_height <= 0.30 + 1e-3
            assert not foot.intersects(drop_zone) and not foot.intersects(approach)
            assert not Polygon(face.corners()[:, :2]).intersects(approach)
        # nothing stands beyond the hill's top edge: it ends in a drop, as the thesis's hill
        assert not any(Polygon(s.footprint).intersects(drop_zone) for s in world.solids)
        assert world_from_yaml(world_to_yaml(world)) == world
    assert generate_world(seed=2, family="decoys") == decoys[2]


def test_mixed_includes_decoys() -> None:
    import json

    from sim.world.family import FAMILY_NAMES

    assert "decoys" in KINDS
    schema = json.loads((Path(__file__).parents[1] / "hillclimb/experiments/spec.schema.json").read_text())
    text = json.dumps(schema)
    assert f'"enum": {json.dumps(list(FAMILY_NAMES))}' in text  # specs accept exactly the family's kinds
    drawn = [kind_for(seed, "mixed").name for seed in range(200)]
    assert 0.1 < drawn.count("decoys") / len(drawn) < 0.3  # one kind in five


def test_a_generated_decoys_top_cannot_be_reached(decoys) -> None:  # type: ignore[no-untyped-def]
    # scripted: from the decoy's approach point straight up its fall line (the search phase: only the
    # physics is tested here)
    for world in decoys[:3]:
        face = next(f for f in world.ramps() if not f.hill)
        x, y = approach_point(face)
        heading = math.atan2(face.e_u[1], face.e_u[0])
        start = replace(world, start=StartPose(x, y, heading))
        ctl = ScriptedController([(60.0, 200, 200, PHASE_SEARCH)], n=1, dt=0.015)
        res = run_missions(start, ctl, seeds=[0], max_time=40.0, record=True)[0]
        assert res.outcome == "timeout" and res.collisions >= 1, (world.name, res.outcome)
        surface = 1 + world.ramps().index(face)
        pose = np.asarray(res.trace.pose)
        on = pose[:, 4] == surface
        # pressed against the backstop: the bumper (0.165 m ahead) at the top edge, the cliff sensors
        # (0.15 m ahead) never over it
        pressed = (face.length - ROBOT_RADIUS) * math.sin(face.tilt)
        assert on[-1] and np.isclose(pose[-1, 2], pressed, atol=0.01)
        assert not np.asarray(res.trace.inputs["cliffFrontLeft"])[on].any()


def test_the_limit_is_the_hills(decoys) -> None:  # type: ignore[no-untyped-def]
    world = decoys[0]
    hill = world.hill()
    assert hill is not None
    limit = physical_limit(world)
    top_u = hill.length - CLIFF_AHEAD
    # the run up and down is the hill's, whatever the decoys
    raised = hill.floor_u() + 0.015 / math.sin(hill.tilt)
    goal_u = raised - (ROBOT_RADIUS + 0.08)
    assert limit.ramp_run == pytest.approx((top_u - goal_u) + (top_u - (hill.floor_u() - ROBOT_RADIUS)))
    straight = math.dist((world.start.x, world.start.y), tuple(hill.point(goal_u, hill.width / 2)[:2]))
    assert limit.floor_path >= straight - 0.05


def _texts(world) -> list[str]:  # type: ignore[no-untyped-def]
    from sim.world.picture import world_figure

    fig = world_figure(world)
    texts = []
    for ax in fig.axes:
        texts += [t.get_text() for t in ax.texts]
        legend = ax.get_legend()
        texts += [t.get_text() for t in legend.get_texts()] if legend is not None else []
    texts += [t.get_text() for legend in fig.legends for t in legend.get_texts()]
    return texts


def test_generate_and_show_draw_the_decoys(tmp_path: Path) -> None:
    out = tmp_path / "d.yaml"
    run = subprocess.run([sys.executable, "-m", "hillclimb.cli", "worlds", "generate", "--seed", "5",
                          "--family", "decoys", "-o", str(out), "--picture", str(tmp_path / "d.png")],
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    world = load_world_file(out)
    assert sum(not f.hill for f in world.ramps()) >= 1 and (tmp_path / "d.png").stat().st_size > 10_000
    texts = _texts(world)
    assert "decoy ramp (high end a dead end, not the hill)" in texts
    assert any(t.startswith("ramp-1 (hill)") for t in texts)
    assert any(t.startswith("decoy-1 (decoy)") for t in texts)
    assert any(t.startswith("dead end, ") for t in texts) and any(t.startswith("drop, ") for t in texts)
    # a one-ramp world's picture says nothing of hills or decoys
    single = " ".join(_texts(generate_world(seed=3, family="classic")))
    assert "decoy" not in single and "(hill)" not in single


def test_the_replay_marks_a_decoy() -> None:
    from hillclimb.replay.world_svg import world_layers

    svg, _ = world_layers(world_from_yaml(TWO_RAMPS))
    assert 'class="ramp-outline decoy"' in svg and 'class="dead-end"' in svg and 'class="drop"' in svg
    assert "a dead end, not the hill" in svg
