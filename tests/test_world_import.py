"""CyberSim import: the thesis environments' numbers, the committed built-ins, malformed XML and STL."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from conftest import cybersim_file
from shapely.geometry import Polygon

from hillclimb.errors import WorldError
from sim.world.builtin import builtin_world_path
from sim.world.cybersim import import_cybersim
from sim.world.format import load_world_file
from sim.world.mesh import mesh_solids
from sim.world.stl import read_stl, write_binary_stl


def _face_edge_heights(world):  # type: ignore[no-untyped-def]
    (face,) = world.ramps()
    return face, sorted(float(face.point(face.length, v)[2]) for v in (0.0, face.width))


@pytest.mark.parametrize("name", ["nhc1", "nhc3"])
def test_thesis_environment_numbers(name: str) -> None:
    world, warnings = import_cybersim(cybersim_file(name))
    assert warnings == []
    assert world.arena == (0.0, 0.0, 6.4, 6.4)  # SPEC §5: 6.4 m × 6.4 m
    walls = [s for s in world.solids if s.name.startswith("wall")]
    assert len(walls) == 4  # the perimeter ring cut into four rectangles
    for wall in walls:
        assert wall.height == pytest.approx(0.31, abs=0.001)  # 0.309677 in the STL
        x0, y0, x1, y1 = Polygon(wall.footprint).bounds
        assert min(x1 - x0, y1 - y0) == pytest.approx(0.10323, abs=1e-5)
    assert all(Polygon(s.footprint).is_valid and not Polygon(s.footprint).interiors for s in world.solids)
    assert len(world.solids) == 16
    assert sorted({s.height for s in world.solids}) == [0.207057, 0.27871, 0.309677, 0.474839, 0.557419]
    face, edge = _face_edge_heights(world)
    assert math.degrees(face.tilt) == pytest.approx(11.17, abs=0.05)
    # the board is slightly rolled: its top edge runs from 0.484 m to 0.516 m (mean 0.50 m)
    assert edge == pytest.approx([0.4837, 0.5159], abs=0.001)
    assert face.length == 4.0 and face.width == 1.5
    assert face.floor_u() == pytest.approx(1.40, abs=0.01)  # the low end sinks into the floor
    (support,) = world.blocks()
    assert support.name == "Support_O2" and support.size == (0.3, 0.3, 0.2)
    rel = np.asarray(support.position) - np.asarray(face.origin)
    assert 0 < rel @ np.asarray(face.e_u) < face.length and 0 < rel @ np.asarray(face.e_v) < face.width
    gap = ((support.corners() - np.asarray(face.origin)) @ np.asarray(face.normal)).min()
    assert 0.0 < gap < 0.08  # lies (floating slightly) on the ramp


def test_start_poses_differ_between_nhc1_and_nhc3() -> None:
    one, _ = import_cybersim(cybersim_file("nhc1"))
    three, _ = import_cybersim(cybersim_file("nhc3"))
    # nhc1: axis z, angle 0 → body +y forward = world +y (90°)
    assert (one.start.x, one.start.y, math.degrees(one.start.heading)) == (2.79142, 0.918, 90.0)
    # nhc3: axis −z, angle 1.5708 → forward = world +x (0°)
    assert (three.start.x, three.start.y, math.degrees(three.start.heading)) == (0.70984, 4.29016, 0.0)
    assert one.boxes[0].position != three.boxes[0].position  # slightly different ramp poses


def test_obstacle_front_confirms_forward_axis() -> None:
    world, warnings = import_cybersim(cybersim_file("obstacle-front"))
    (box,) = world.boxes
    assert box.role == "block" and box.size == (2.0, 0.1, 0.2)
    ahead = np.array([math.cos(world.start.heading), math.sin(world.start.heading)])
    to_box = np.array(box.position[:2]) - (world.start.x, world.start.y)
    assert to_box @ ahead == pytest.approx(0.5)  # the obstacle is straight in front, 0.5 m away
    assert any("flat ground" in w for w in warnings)
    assert world.solids == () and world.arena == (2.0, 0.3, 8.0, 5.1)


def test_south_ramp_left() -> None:
    world, _ = import_cybersim(cybersim_file("south-ramp-left"))
    assert math.degrees(world.start.heading) == pytest.approx(130.0)  # 0.69813 rad CCW + 90°
    (face,) = world.ramps()
    assert math.degrees(face.tilt) == pytest.approx(10.0, abs=0.01)


@pytest.mark.parametrize("name", ["nhc1", "nhc3", "obstacle-front", "south-ramp-left"])
def test_committed_builtin_equals_fresh_import(name: str) -> None:
    fresh, _ = import_cybersim(cybersim_file(name), name=name)
    assert load_world_file(builtin_world_path(name)) == fresh


# -- synthetic files: no reference data needed --------------------------------------------------------

_OBJ = """<Object><Name>{name}</Name><Class>NI_Robotics_Simulator.lvlib:{cls}.lvclass</Class>
<Cluster><Name>{base}</Name>
<String><Name>ID</Name><Val>{ident}</Val></String>
<Cluster><Name>Position</Name><SGL><Name>X</Name><Val>{x}</Val></SGL><SGL><Name>Y</Name><Val>{y}</Val></SGL>
<SGL><Name>Z</Name><Val>{z}</Val></SGL></Cluster>
<Cluster><Name>Rotation</Name><Cluster><Name>Axis</Name><SGL><Name>X</Name><Val>0</Val></SGL>
<SGL><Name>Y</Name><Val>0</Val></SGL><SGL><Name>Z</Name><Val>1</Val></SGL></Cluster>
<SGL><Name>Angle</Name><Val>{angle}</Val></SGL></Cluster>
<Path><Name>Model File (.stl)</Name><Val>{stl}</Val></Path>
<Boolean><Name>Kinematic</Name><Val>{kin}</Val></Boolean>
</Cluster>{extra}</Object>"""


def _env(tmp_path: Path, *, obstacles: str = "", stl: str = "", robot_x: str = "1.0") -> Path:
    plane = _OBJ.format(
        name="Environment",
        cls="3D_Physics_Plane",
        base="3D_Physics_Base.lvclass",
        ident="Flat Ground",
        x=0,
        y=0,
        z=0,
        angle=0,
        stl=stl,
        kin=1,
        extra="",
    )
    robot = _OBJ.format(
        name="Robot",
        cls="ODESimulator_iRobot_Create",
        base="ODESimulator_Base_Robot.lvclass",
        ident="iRobot Create_R0",
        x=robot_x,
        y=1.0,
        z=0.1,
        angle="1.57080",
        stl="",
        kin=0,
        extra="",
    )
    text = (
        f"<?xml version='1.0' standalone='yes' ?>\n<LVData xmlns=\"http://www.ni.com/LVData\">\n"
        f"<Object><Name>SimEngine out</Name><Class>X.lvlib:ODESimulator_Engine.lvclass</Class>\n"
        f"<Cluster><Name>ODESimulator_Engine.lvclass</Name>\n{plane}\n"
        f"<Array><Name>Robots</Name>{robot}</Array>\n<Array><Name>Obstacles</Name>{obstacles}</Array>\n"
        f"</Cluster></Object></LVData>\n"
    )
    path = tmp_path / "Environment - test.xml"
    path.write_text(text)
    return path


def _box(
    ident: str,
    *,
    x: float,
    y: float,
    z: float,
    size: tuple[str, str, str],
    kin: int = 1,
    cls: str = "3D_Physics_Box",
) -> str:
    lengths = "".join(
        f"<SGL><Name>Length {a}</Name><Val>{v}</Val></SGL>" for a, v in zip("XYZ", size, strict=True)
    )
    return _OBJ.format(
        name="Base.lvclass",
        cls=cls,
        base="3D_Physics_Base.lvclass",
        ident=ident,
        x=x,
        y=y,
        z=z,
        angle=0,
        stl="",
        kin=kin,
        extra=f"<Cluster><Name>{cls}.lvclass</Name>{lengths}</Cluster>",
    )


def test_synthetic_flat_ground_with_boxes_and_unknown_class(tmp_path: Path) -> None:
    obstacles = (
        _box("B1", x=2, y=2, z=0.1, size=("0.5", "0.5", "0.2"))
        + _box("B2", x=3, y=2, z=0.1, size=("0.5", "0.5", "0.2"), kin=0)
        + _box("C1", x=3, y=3, z=0.1, size=("0.5", "0.5", "0.2"), cls="3D_Physics_Capsule")
    )
    world, warnings = import_cybersim(_env(tmp_path, obstacles=obstacles))
    assert world.name == "test" and [b.name for b in world.boxes] == ["B1", "B2"]
    assert all(b.role == "block" for b in world.boxes)
    assert world.start.heading == pytest.approx(math.pi)  # +90° about z: forward +y → −x
    assert any("B2" in w and "Kinematic = 0" in w for w in warnings)
    assert any("3D_Physics_Capsule" in w and "ignored" in w for w in warnings)


def test_malformed_xml_names_the_line(tmp_path: Path) -> None:
    path = _env(tmp_path)
    lines = path.read_text().splitlines()
    path.write_text("\n".join(lines[:7]) + "\n<SGL><Val>oops</SGL>\n" + "\n".join(lines[7:]))
    with pytest.raises(WorldError) as info:
        import_cybersim(path)
    assert info.value.location.line == 8 and "malformed XML" in info.value.message


def test_bad_number_names_element_and_line(tmp_path: Path) -> None:
    path = _env(tmp_path, robot_x="1,5")
    with pytest.raises(WorldError) as info:
        import_cybersim(path)
    assert info.value.location.field == "iRobot Create_R0.Position.X"
    assert (
        info.value.location.line is not None
        and "1,5" in path.read_text().splitlines()[info.value.location.line - 1]
    )


def test_missing_stl_and_bad_stl(tmp_path: Path) -> None:
    with pytest.raises(WorldError, match="not found"):
        import_cybersim(_env(tmp_path, stl=r"Environment - testRSC\stl\robot scene.stl"))
    stl = tmp_path / "Environment - testRSC" / "stl" / "robot scene.stl"
    stl.parent.mkdir(parents=True)
    stl.write_text("solid 0\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 x 0\n")
    with pytest.raises(WorldError) as info:
        import_cybersim(_env(tmp_path, stl=r"Environment - testRSC\stl\robot scene.stl"))
    assert info.value.location.file == str(stl) and info.value.location.line == 5


def _cuboid(x0: float, y0: float, x1: float, y1: float, h: float) -> np.ndarray:
    """Closed box mesh, outward winding."""
    p = np.array(
        [
            [x0, y0, 0],
            [x1, y0, 0],
            [x1, y1, 0],
            [x0, y1, 0],
            [x0, y0, h],
            [x1, y0, h],
            [x1, y1, h],
            [x0, y1, h],
        ],
        dtype=float,
    )
    faces = [
        (0, 2, 1),
        (0, 3, 2),
        (4, 5, 6),
        (4, 6, 7),
        (0, 1, 5),
        (0, 5, 4),
        (1, 2, 6),
        (1, 6, 5),
        (2, 3, 7),
        (2, 7, 6),
        (3, 0, 4),
        (3, 4, 7),
    ]
    return p[np.array(faces)]


def test_stl_ascii_binary_and_scene_solids(tmp_path: Path) -> None:
    # a 4 × 3 m ring wall 0.1 m thick and 0.3 m high, plus a 0.4 m block with a hollow too small for the robot
    ring = [
        _cuboid(0, 0, 4, 0.1, 0.3),
        _cuboid(0, 2.9, 4, 3, 0.3),
        _cuboid(0, 0.1, 0.1, 2.9, 0.3),
        _cuboid(3.9, 0.1, 4, 2.9, 0.3),
    ]
    hollow = [
        _cuboid(1, 1, 1.5, 1.05, 0.4),
        _cuboid(1, 1.15, 1.5, 1.2, 0.4),
        _cuboid(1, 1.05, 1.05, 1.15, 0.4),
        _cuboid(1.45, 1.05, 1.5, 1.15, 0.4),
    ]
    tris = np.concatenate(ring + hollow)
    binary = tmp_path / "scene.stl"
    write_binary_stl(binary, tris)
    assert np.allclose(read_stl(binary), tris, atol=1e-6)
    ascii_path = tmp_path / "ascii.stl"
    body = "".join(
        "facet normal 0 0 0\nouter loop\n"
        + "".join(f"vertex {x} {y} {z}\n" for x, y, z in t)
        + "endloop\nendfacet\n"
        for t in tris
    )
    ascii_path.write_text(f"solid s\n{body}endsolid s\n")
    assert np.array_equal(read_stl(ascii_path), tris)
    solids, warnings = mesh_solids(tris)
    assert warnings == []
    walls = [s for s in solids if s.name.startswith("wall")]
    assert len(walls) == 4 and all(len(s.footprint) == 4 for s in walls)
    assert sum(Polygon(s.footprint).area for s in walls) == pytest.approx(4 * 3 - 3.8 * 2.8)
    (block,) = [s for s in solids if s.name.startswith("block")]
    assert block.height == 0.4 and Polygon(block.footprint).area == pytest.approx(0.5 * 0.2)  # hollow filled


def test_truncated_binary_stl(tmp_path: Path) -> None:
    path = tmp_path / "t.stl"
    write_binary_stl(path, _cuboid(0, 0, 1, 1, 1))
    path.write_bytes(path.read_bytes()[:-30])
    with pytest.raises(WorldError, match="truncated"):
        read_stl(path)
