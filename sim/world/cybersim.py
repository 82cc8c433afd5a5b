"""Import a CyberSim environment (LabVIEW ``LVData`` XML + the STL scene it names) as a :class:`World`.

What is read (SPEC §5):

* ``3D_Physics_Plane`` — the floor. With a ``Model File (.stl)`` (a relative *Windows* path beside the
  XML, ``Foo RSC\\stl\\robot scene.stl``) the mesh is the static scene: its x/y bounds are the arena, its
  blocks and walls become :class:`Solid` prisms (:mod:`sim.world.mesh`). Without a model file (the
  "Flat Ground" of the small test scenes) the floor is unbounded in CyberSim; the arena is then the
  bounding box of everything in the scene padded by :data:`FLAT_GROUND_MARGIN` (with a warning).
* A scene mesh with sloped upward facets (hills, curved ramps: "Ramps and hills") becomes drivable
  **terrain** instead — one height field of the whole mesh (:mod:`sim.terrain`; its ground level is
  z = 0, boxes are shifted with it) — rather than prisms.
* ``3D_Physics_Box`` obstacles — :class:`Box`. A thin tilted board whose low end reaches the floor is a
  ``ramp`` (the hill, ``Board_O1``), everything else a ``block``. CyberSim boxes with ``Kinematic = 0``
  are dynamic bodies the robot could push; the simulator has no movable boxes, so they are imported as
  fixed blocks and a warning says so.
* ``3D_Physics_Cylinder`` / ``3D_Physics_Sphere`` obstacles — upright prisms of a 24-gon (warning).
* ``ODESimulator_iRobot_Create`` — the start pose. Heading: the robot's forward axis is body +y (SPEC §3),
  so heading = direction of ``R·(0, 1, 0)``. Check: in "obstacle front" the robot (angle 0) sits at
  (5, 2.5) and the 2 m × 0.1 m wall is at (5, 3), i.e. straight along +y — in front of it. So angle 0
  means heading 90°; NHC 1 starts facing +y (towards the hill), NHC 3 (axis −z, 90°) faces +x.

Unknown object classes produce a warning, never an error. Angles are SGL radians printed with 5
decimals, so the start heading is rounded to 0.01° (the data is not more precise than ±0.0003°).
"""

from __future__ import annotations

import math
from pathlib import Path, PureWindowsPath

import numpy as np
from shapely.geometry import Point

from hillclimb.errors import WorldError
from sim.terrain import Terrain, terrain_from_mesh
from sim.world.lvdata import LVDocument, Node
from sim.world.mesh import FLOOR_TOLERANCE, footprint_tuple, mesh_solids
from sim.world.model import Box, Solid, StartPose, World, start_problem
from sim.world.stl import facet_normals, read_stl

#: margin (m) around the scene's objects when the floor is CyberSim's unbounded flat ground.
FLAT_GROUND_MARGIN = 2.0
#: a box is a ramp board when its thinnest edge is at most this (m) …
RAMP_MAX_THICKNESS = 0.05
#: … its top face is tilted within this range (degrees) …
RAMP_TILT_RANGE = (2.0, 30.0)
#: … and its low end is at most this high above the floor (m).
RAMP_FOOT_TOLERANCE = 0.02
_POLYGON_SIDES = 24
#: an upward facet is sloped (terrain) when its normal's z is in (SLOPED_MIN_NZ, FLAT_MIN_NZ] (as mesh.py)
SLOPED_MIN_NZ, FLAT_MIN_NZ = 0.01, 0.999


def import_cybersim(xml_path: str | Path, *, name: str | None = None) -> tuple[World, list[str]]:
    """Convert one CyberSim environment file into a world.

    :param xml_path: the ``Environment - ….xml`` file.
    :param name: world name (default: the file name without ``Environment - `` and ``.xml``).
    :returns: the world and the list of warnings (things approximated or ignored).
    :raises WorldError: the XML, or the STL it names, is missing or malformed (names file, line, element).
    """
    doc = LVDocument(xml_path)
    warnings: list[str] = []
    engine = _engine(doc)
    solids: list[Solid] = []
    boxes: list[Box] = []
    starts: list[tuple[StartPose, str, int | None]] = []  # pose, robot, its line
    mesh_bounds: list[np.ndarray] = []
    terrains: list[tuple[Terrain, float]] = []
    for obj in engine.elements("Object"):
        cls = obj.lv_class
        if cls == "3D_Physics_Plane":
            solids.extend(_plane(doc, obj, mesh_bounds, warnings, terrains))
        elif cls != "ODESimulator_Event":
            warnings.append(f"line {obj.line}: engine object of class {cls!r} ignored")
    robots = engine.child("Robots")
    for obj in robots.elements("Object") if robots is not None else []:
        if obj.lv_class == "ODESimulator_iRobot_Create":
            starts.append((*_robot(doc, obj, warnings), obj.line))
        else:
            warnings.append(
                f"line {obj.line}: robot of class {obj.lv_class!r} ignored (only the iRobot "
                "Create is simulated)"
            )
    obstacles = engine.child("Obstacles")
    for obj in obstacles.elements("Object") if obstacles is not None else []:
        _obstacle(doc, obj, boxes, solids, warnings)
    if not starts:
        raise WorldError(
            "no ODESimulator_iRobot_Create robot in the environment: the start pose is unknown",
            file=doc.path,
            line=engine.line,
            field="Robots",
        )
    if len(starts) > 1:
        warnings.append(f"{len(starts)} robots; the first ({starts[0][1]}) gives the start pose")
    start = starts[0][0]
    blocked = start_problem(start, solids)
    if blocked is not None:
        raise WorldError(blocked, file=doc.path, line=starts[0][2], field="Robots")
    terrain = None
    if terrains:
        if len(terrains) > 1:
            warnings.append(f"{len(terrains)} terrain meshes; only the first is used")
        terrain, base = terrains[0]
        if base != 0.0:  # the terrain's ground is the floor z = 0: boxes move with it
            boxes = [Box(b.name, (b.position[0], b.position[1], b.position[2] - base), b.axis, b.angle,
                         b.size, b.role) for b in boxes]
    arena = _arena(mesh_bounds, boxes, solids, start, warnings)
    notes = _ramp_notes(boxes)
    stem = doc.path.name.removesuffix(".xml")
    return World(
        name=name or stem.removeprefix("Environment - "),
        arena=arena,
        start=start,
        solids=tuple(solids),
        boxes=tuple(boxes),
        source=f"CyberSim: {doc.path.name}",
        notes=tuple(notes),
        terrain=terrain,
    ), warnings


def _engine(doc: LVDocument) -> Node:
    for obj in doc.root.elements("Object"):
        if obj.lv_class == "ODESimulator_Engine":
            clusters = obj.elements("Cluster")
            if clusters:
                return clusters[0]
            raise WorldError("ODESimulator_Engine object has no Cluster", file=doc.path, line=obj.line)
    raise WorldError(
        "not a CyberSim environment: no Object of class ODESimulator_Engine under <LVData>",
        file=doc.path,
        line=doc.root.line,
    )


def _base(doc: LVDocument, obj: Node, cluster: str) -> tuple[Node, str]:
    base = obj.child(cluster)
    if base is None:
        raise WorldError(f"{obj.lv_class} object has no {cluster!r} cluster", file=doc.path, line=obj.line)
    ident = doc.text(base, "ID", where=cluster, default="") or f"{obj.lv_class}@{obj.line}"
    return base, ident


def _plane(doc: LVDocument, obj: Node, mesh_bounds: list[np.ndarray], warnings: list[str],
           terrains: list[tuple[Terrain, float]]) -> list[Solid]:
    base, ident = _base(doc, obj, "3D_Physics_Base.lvclass")
    pos = doc.vector(base, "Position", where=ident)
    axis, angle = doc.rotation(base, where=ident)
    model = doc.text(base, "Model File (.stl)", where=ident, default="")
    if not model:
        if abs(pos[2]) > 1e-6:
            warnings.append(f"plane {ident!r} is at z = {pos[2]:g}; the floor is taken at z = 0")
        return []
    el = base.child("Model File (.stl)")
    stl_path = scene_file(doc, model, line=el.line if el else base.line, field=f"{ident}.Model File (.stl)")
    tris = read_stl(stl_path)
    if len(tris) == 0:
        raise WorldError("STL scene has no facets", file=stl_path)
    rot = Box("plane", pos, axis, angle, (1.0, 1.0, 1.0)).rotation()
    tris = tris @ rot.T + np.asarray(pos)
    mesh_bounds.append(tris.reshape(-1, 3).min(axis=0)[:2])
    mesh_bounds.append(tris.reshape(-1, 3).max(axis=0)[:2])
    if _is_terrain(tris):
        terrain, ground, more = terrain_from_mesh(tris)
        warnings.extend(f"{stl_path.name}: {w}" for w in more)
        terrains.append((terrain, ground))
        return []
    solids, more = mesh_solids(tris)
    warnings.extend(f"{stl_path.name}: {w}" for w in more)
    return list(solids)


def scene_file(doc: LVDocument, written: str, *, line: int, field: str) -> Path:
    """The file a scene path of the XML names, inside the environment's folder only (issue 12 item 3).

    CyberSim writes a relative Windows path beside the XML (``Foo RSC\\stl\\scene.stl``). Refused,
    before anything is opened: absolute paths and drives (``/etc/x``, ``C:\\x``, ``\\\\host\\x``),
    ``..`` components, and a path whose real location (symlinks followed) leaves the folder. The
    error names the path as written, never anything read from the file.
    """
    folder = doc.path.parent
    windows = PureWindowsPath(written)
    parts = [part for part in windows.parts if part not in ("", ".")]
    if windows.drive or windows.root or written.startswith("/") or ".." in parts or "\x00" in written:
        raise WorldError(
            f"scene path {written[:200]!r} must be relative to the environment's folder, without '..'",
            file=doc.path,
            line=line,
            field=field,
        )
    target = folder.joinpath(*parts)
    try:
        real, inside = target.resolve(), folder.resolve()
        found = real.is_file()
    except (OSError, ValueError) as exc:
        reason = exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc)
        raise WorldError(f"cannot look up scene {written[:200]!r}: {reason}", file=doc.path, line=line,
                         field=field) from None
    if not real.is_relative_to(inside):
        raise WorldError(
            f"scene path {written[:200]!r} leads outside the environment's folder (through a link)",
            file=doc.path,
            line=line,
            field=field,
        )
    if not found:
        raise WorldError(
            f"STL scene {written[:200]!r} not found (looked for {target})",
            file=doc.path,
            line=line,
            field=field,
        )
    return target


def _is_terrain(tris: np.ndarray) -> bool:
    """The mesh has sloped upward facets above the floor (hills, curved ramps), not only flat tops."""
    nz = facet_normals(tris)[:, 2]
    zmax = tris[:, :, 2].max(axis=1)
    return bool(((nz > SLOPED_MIN_NZ) & (nz <= FLAT_MIN_NZ) & (zmax > FLOOR_TOLERANCE)).any())


def _robot(doc: LVDocument, obj: Node, warnings: list[str]) -> tuple[StartPose, str]:
    base, ident = _base(doc, obj, "ODESimulator_Base_Robot.lvclass")
    x, y, _z = doc.vector(base, "Position", where=ident)
    axis, angle = doc.rotation(base, where=ident)
    if math.hypot(*axis) == 0.0 and angle != 0.0:
        raise WorldError(
            "rotation axis is zero", file=doc.path, line=base.line, field=f"{ident}.Rotation.Axis"
        )
    rot = Box("robot", (x, y, 0.0), axis, angle, (1.0, 1.0, 1.0)).rotation()
    if rot[2, 2] < math.cos(math.radians(1.0)):
        warnings.append(
            f"robot {ident!r} starts tilted by {math.degrees(math.acos(rot[2, 2])):.1f}°; only its "
            "heading is used"
        )
    forward = rot[:, 1]  # body +y is forward (SPEC §3)
    heading_deg = round(math.degrees(math.atan2(forward[1], forward[0])), 2) + 0.0
    if heading_deg <= -180.0:  # headings are in (−180°, 180°]
        heading_deg += 360.0
    return StartPose(x=x, y=y, heading=math.radians(heading_deg)), ident


def _obstacle(doc: LVDocument, obj: Node, boxes: list[Box], solids: list[Solid], warnings: list[str]) -> None:
    cls = obj.lv_class
    if cls not in ("3D_Physics_Box", "3D_Physics_Cylinder", "3D_Physics_Sphere"):
        warnings.append(f"line {obj.line}: obstacle of class {cls!r} ignored (unknown class)")
        return
    base, ident = _base(doc, obj, "3D_Physics_Base.lvclass")
    pos = doc.vector(base, "Position", where=ident)
    axis, angle = doc.rotation(base, where=ident)
    if math.hypot(*axis) == 0.0:
        raise WorldError(
            "rotation axis is zero", file=doc.path, line=base.line, field=f"{ident}.Rotation.Axis"
        )
    if not doc.flag(base, "Kinematic", where=ident):
        warnings.append(
            f"{ident}: dynamic body (Kinematic = 0) imported as fixed — the simulator has no "
            "movable obstacles"
        )
    shape = doc.require(obj, f"{cls}.lvclass", where=ident)
    if cls == "3D_Physics_Box":
        size = tuple(doc.number(shape, f"Length {a}", where=ident) for a in "XYZ")
        if min(size) <= 0.0:
            raise WorldError(
                f"box lengths must be positive, found {size}",
                file=doc.path,
                line=shape.line,
                field=f"{ident}.Length",
            )
        box = Box(ident, pos, axis, angle, size, "block")  # type: ignore[arg-type]
        boxes.append(Box(ident, pos, axis, angle, size, _box_role(box, warnings)))  # type: ignore[arg-type]
        return
    radius = doc.number(shape, "Radius", where=ident)
    rot = Box(ident, pos, axis, angle, (1.0, 1.0, 1.0)).rotation()
    top = pos[2] + (radius if cls == "3D_Physics_Sphere" else doc.number(shape, "Height", where=ident) / 2)
    if cls == "3D_Physics_Cylinder" and abs(rot[2, 2]) < math.cos(math.radians(5.0)):
        warnings.append(f"{ident}: cylinder not upright, ignored")
        return
    if radius <= 0.0 or top <= 0.0:
        warnings.append(f"{ident}: {cls} with radius {radius:g} and top {top:g} m ignored")
        return
    poly = Point(pos[0], pos[1]).buffer(radius, quad_segs=_POLYGON_SIDES // 4)
    solids.append(Solid(ident, footprint_tuple(poly), round(top, 6)))
    warnings.append(f"{ident}: {cls} approximated by an upright {_POLYGON_SIDES}-sided prism")


def _box_role(box: Box, warnings: list[str]) -> str:
    dims = sorted(box.size)
    face = box.top_face()
    tilt = math.degrees(face.tilt)
    if (
        dims[0] > RAMP_MAX_THICKNESS
        or dims[0] > 0.1 * dims[1]
        or not RAMP_TILT_RANGE[0] <= tilt <= RAMP_TILT_RANGE[1]
    ):
        return "block"
    low = min(face.point(0.0, 0.0)[2], face.point(0.0, face.width)[2])
    if low > RAMP_FOOT_TOLERANCE:
        warnings.append(
            f"{box.name}: tilted board ({tilt:.2f}°) whose low end is {low:.3f} m above the floor "
            "imported as a block, not a ramp"
        )
        return "block"
    return "ramp"


def _arena(
    mesh_bounds: list[np.ndarray],
    boxes: list[Box],
    solids: list[Solid],
    start: StartPose,
    warnings: list[str],
) -> tuple[float, float, float, float]:
    if mesh_bounds:
        lo = np.min(mesh_bounds, axis=0)
        hi = np.max(mesh_bounds, axis=0)
        return (
            round(float(lo[0]), 6),
            round(float(lo[1]), 6),
            round(float(hi[0]), 6),
            round(float(hi[1]), 6),
        )
    pts = [np.array([[start.x - 0.165, start.y - 0.165], [start.x + 0.165, start.y + 0.165]])]
    pts += [b.corners()[:, :2] for b in boxes]
    pts += [np.asarray(s.footprint) for s in solids]
    allp = np.vstack(pts)
    lo = np.floor((allp.min(axis=0) - FLAT_GROUND_MARGIN) * 10) / 10
    hi = np.ceil((allp.max(axis=0) + FLAT_GROUND_MARGIN) * 10) / 10
    warnings.append(
        f"flat ground without a scene mesh is unbounded in CyberSim; arena set to the objects' "
        f"bounding box plus {FLAT_GROUND_MARGIN:g} m: x {lo[0]:g}…{hi[0]:g}, y {lo[1]:g}…{hi[1]:g}"
    )
    return (float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1]))


def _ramp_notes(boxes: list[Box]) -> list[str]:
    notes: list[str] = []
    ramps = [b for b in boxes if b.role == "ramp"]
    for ramp in ramps:
        f = ramp.top_face()
        top = [f.point(f.length, 0.0)[2], f.point(f.length, f.width)[2]]
        notes.append(
            f"ramp {ramp.name}: tilt {math.degrees(f.tilt):.2f}°, top edge {min(top):.3f}–{max(top):.3f} m "
            f"high, meets the floor {f.floor_u():.2f} m up the board (length {f.length:g} m)"
        )
        for blk in boxes:
            if blk.role != "block":
                continue
            rel = np.asarray(blk.position) - np.asarray(f.origin)
            u, v = float(rel @ np.asarray(f.e_u)), float(rel @ np.asarray(f.e_v))
            if 0.0 <= u <= f.length and 0.0 <= v <= f.width:
                gap = float(((blk.corners() - np.asarray(f.origin)) @ np.asarray(f.normal)).min())
                notes.append(
                    f"block {blk.name} lies on ramp {ramp.name} at u = {u:.2f} m, v = {v:.2f} m "
                    f"(lowest corner {gap:.3f} m above the ramp surface)"
                )
    return notes
