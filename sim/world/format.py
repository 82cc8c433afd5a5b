"""The project's world file format, ``hillclimb-world/1`` (YAML, validated by ``schema.json``).

Units: **metres** for every length and position, **degrees** for every angle (``heading_deg``,
``angle_deg``). Frame: x, y horizontal, z up, floor at z = 0 (CyberSim's frame, :mod:`sim.world.model`).

.. code-block:: yaml

    format: hillclimb-world/1
    name: nhc1
    source: 'CyberSim: Environment - Navigation and Hill Climb 1.xml'   # optional
    notes: [free text, ...]                                              # optional
    arena: {xmin: 0.0, ymin: 0.0, xmax: 6.4, ymax: 6.4}    # the floor rectangle
    start: {x: 2.79142, y: 0.918, heading_deg: 90.0}       # robot centre; forward axis, CCW from +x
    solids:                                                # prisms from the floor up to height
    - {name: wall-1, height: 0.309677, footprint: [[0.0, 0.0], [6.4, 0.0], [6.4, 0.1], [0.0, 0.1]]}
    boxes:                                                 # CyberSim 3D_Physics_Box objects
    - {name: Board_O1, role: ramp, position: [x, y, z], axis: [x, y, z], angle_deg: 23.26,
       size: [1.5, 4.0, 0.01]}                             # centre, rotation axis+angle, edge lengths
    - {name: decoy, role: ramp, hill: false, ...}          # several ramps: exactly one says hill: true

    terrain: {file: rh.terrain.npz, origin: [0.0, 0.0], cell: 0.02, shape: [1025, 1025],
              max_slope_deg: 20.0, digest: 0123456789abcdef}       # optional mesh terrain

``terrain`` (optional) is a height field (:mod:`sim.terrain`) kept in a numpy ``.npz`` file beside the
world file (array ``heights``, ``shape`` = rows along y × columns along x, metres); ``digest`` is the
first 16 hex digits of the sha256 of its float64 bytes, so a stale or foreign file is refused.
:func:`save_world` writes it as ``<world file stem>.terrain.npz``.

A footprint is a simple polygon (either orientation is accepted; it is stored counter-clockwise). Box
``role`` is ``ramp`` (a drivable tilted board) or ``block`` (an obstacle). Solids may overlap. A ramp's
optional ``hill`` says whether it is the hill (``true``) or a decoy (``false``, a dead end): a world's
only ramp is its hill; a world with several ramps marks exactly one ``hill: true`` (issue 11 item 3).

Every error is a :class:`WorldError` naming the file, the line and the field path (e.g.
``boxes[0].size[2]``). Saving then loading gives an equal :class:`World`: angles are written as the
shortest decimal whose conversion back to radians is exact (an angle made by
``math.radians`` always has one; :func:`representable_angle` snaps any other angle to the nearest such).
"""

from __future__ import annotations

import io
import json
import math
from functools import cache
from pathlib import Path
from typing import Any, cast

import jsonschema
import numpy as np
from ruamel.yaml import YAML
from ruamel.yaml.comments import CommentedMap, CommentedSeq
from ruamel.yaml.error import MarkedYAMLError, YAMLError
from shapely.geometry import Polygon

from hillclimb.errors import WorldError
from sim.terrain import Terrain, check_heights
from sim.world.model import Box, BoxRole, Solid, StartPose, World, hill_problem, start_problem, vector3

FORMAT = "hillclimb-world/1"
HEADER = f"""\
hillclimb world file, format {FORMAT} (see sim/world/format.py)
Units: metres for lengths and positions, degrees for angles. Frame: x, y horizontal, z up, floor z = 0.
arena: the floor rectangle. start: robot centre and heading_deg, the direction of its forward axis,
  counter-clockwise from +x. solids: vertical prisms from the floor up to `height` over the simple
  polygon `footprint` (walls, blocks). boxes: centre `position`, rotation of `angle_deg` about `axis`,
  edge lengths `size` along the box's local x, y, z; role ramp = drivable tilted board, block = obstacle."""


@cache
def world_schema() -> dict[str, Any]:
    """The JSON schema of the format (``sim/world/schema.json``)."""
    return json.loads((Path(__file__).with_name("schema.json")).read_text(encoding="utf-8"))


@cache
def _validator() -> jsonschema.Draft202012Validator:
    return jsonschema.Draft202012Validator(world_schema())


def exact_degrees(radians: float) -> float:
    """The shortest decimal number of degrees ``d`` with ``math.radians(d) == radians`` (exact round trip)."""
    deg = math.degrees(radians)
    for digits in range(0, 17):
        cand = round(deg, digits)
        if math.radians(cand) == radians:
            return cand + 0.0
    if math.radians(deg) == radians:
        return deg
    up = down = deg
    for _ in range(64):
        up, down = math.nextafter(up, math.inf), math.nextafter(down, -math.inf)
        for cand in (up, down):
            if math.radians(cand) == radians:
                return cand
    # degrees are coarser than radians near some values (ulp(d)·π/180 > ulp(r)): no decimal maps back
    # exactly, loading gives the neighbouring float; :func:`representable_angle` avoids this.
    return deg


def representable_angle(radians: float) -> float:
    """The angle nearest to ``radians`` that the format stores exactly (for generated worlds)."""
    return math.radians(exact_degrees(radians))


def world_to_yaml(world: World, *, terrain_file: str | None = None) -> str:
    """The world as YAML text, with the units header; ``terrain_file`` names the terrain's ``.npz``
    (relative to the world file, required when the world has terrain)."""
    doc = CommentedMap()
    doc["format"] = FORMAT
    doc["name"] = world.name
    doc["source"] = world.source
    if world.notes:
        doc["notes"] = list(world.notes)
    xmin, ymin, xmax, ymax = world.arena
    doc["arena"] = _flow_map(xmin=float(xmin), ymin=float(ymin), xmax=float(xmax), ymax=float(ymax))
    doc["start"] = _flow_map(
        x=float(world.start.x), y=float(world.start.y), heading_deg=exact_degrees(world.start.heading)
    )
    doc["solids"] = [
        CommentedMap(
            name=s.name,
            height=float(s.height),
            footprint=[_flow_seq([float(x), float(y)]) for x, y in s.footprint],
        )
        for s in world.solids
    ]
    doc["boxes"] = [_box_map(b) for b in world.boxes]
    if world.terrain is not None:
        if terrain_file is None:
            raise WorldError("a world with terrain needs the name of its .npz file", field="terrain.file")
        t = world.terrain
        doc["terrain"] = _flow_map(file=terrain_file, origin=_flow_seq([float(c) for c in t.origin]),
                                   cell=float(t.cell), shape=_flow_seq(list(t.heights.shape)),
                                   max_slope_deg=float(t.max_slope_deg), digest=t.digest)
    doc.yaml_set_start_comment(HEADER)
    yaml = YAML()
    yaml.width = 4096  # never wrap: one value per line keeps error line numbers meaningful
    out = io.StringIO()
    yaml.dump(doc, out)
    return out.getvalue()


def save_world(world: World, path: str | Path) -> None:
    """Write ``world`` to ``path`` in the project format (its terrain beside it, see the module doc)."""
    terrain_file = None
    try:
        if world.terrain is not None:
            terrain_file = Path(path).with_suffix("").name + ".terrain.npz"
            with open(Path(path).with_name(terrain_file), "wb") as fh:
                np.savez_compressed(fh, heights=world.terrain.heights)
        text = world_to_yaml(world, terrain_file=terrain_file)
        Path(path).write_text(text, encoding="utf-8")
    except OSError as exc:
        raise WorldError(f"cannot write world file: {exc.strerror}", file=path) from None


def load_world_file(path: str | Path) -> World:
    """Read and validate a world file.

    :raises WorldError: unreadable file, YAML syntax error, schema violation or inconsistent values;
        the error names the file, line and field path.
    """
    try:
        text = Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        reason = getattr(exc, "strerror", None) or str(exc)
        raise WorldError(f"cannot read world file: {reason}", file=path) from None
    return world_from_yaml(text, file=str(path))


def world_from_yaml(text: str, *, file: str | None = None) -> World:
    """Parse world YAML text; ``file`` is only used in error messages."""
    try:
        data = YAML().load(text)
    except MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line = mark.line + 1 if mark is not None else None
        raise WorldError(f"YAML syntax error: {exc.problem or exc.context}", file=file, line=line) from None
    except YAMLError as exc:
        raise WorldError(f"YAML error: {exc}", file=file) from None
    except RecursionError:  # ruamel.yaml composes recursively (issue 12: no traceback on any input)
        raise WorldError("YAML nested too deeply to parse", file=file) from None
    if data is None:
        raise WorldError(f"world file is empty; expected a mapping with format: {FORMAT}", file=file, line=1)
    _validate(data, file)
    return _build(data, file)


def _terrain(data: Any, file: str | None) -> Terrain | None:
    entry = data.get("terrain")
    if entry is None:
        return None
    base = Path(file).parent if file is not None else Path(".")
    npz = base / str(entry["file"])
    where = f"{npz}"
    try:
        with np.load(npz, allow_pickle=False) as archive:
            if "heights" not in archive.files:
                found = ", ".join(archive.files) or "none"
                raise WorldError(f"terrain file has no array 'heights' (found: {found})", file=where,
                                 field="heights")
            heights = archive["heights"]
    except WorldError:
        raise
    except FileNotFoundError:
        raise _fail(f"terrain file {npz} not found", data, ["terrain", "file"], file) from None
    except (OSError, ValueError, EOFError) as exc:
        raise WorldError(f"not a numpy .npz terrain file ({exc})", file=where) from None
    origin = (_num(data, ["terrain", "origin", 0], file), _num(data, ["terrain", "origin", 1], file))
    terrain = check_heights(heights, origin=origin, cell=_num(data, ["terrain", "cell"], file),
                            max_slope_deg=_num(data, ["terrain", "max_slope_deg"], file), file=where)
    shape = tuple(int(n) for n in entry["shape"])
    if terrain.heights.shape != shape:
        rows, cols = terrain.heights.shape
        raise _fail(f"terrain file {npz.name} holds a {rows} × {cols} grid, the world file says "
                    f"{shape[0]} × {shape[1]}", data, ["terrain", "shape"], file)
    if terrain.digest != str(entry["digest"]):
        raise _fail(f"terrain file {npz.name} does not match the world file (digest {terrain.digest}, "
                    f"expected {entry['digest']}): it was changed or belongs to another world", data,
                    ["terrain", "digest"], file)
    return terrain


def _flow_map(**items: Any) -> CommentedMap:
    m = CommentedMap(items)
    m.fa.set_flow_style()
    return m


def _flow_seq(items: list[Any]) -> CommentedSeq:
    s = CommentedSeq(items)
    s.fa.set_flow_style()
    return s


def _box_map(b: Box) -> CommentedMap:
    m = CommentedMap()
    m["name"] = b.name
    m["role"] = b.role
    m["position"] = _flow_seq([float(c) for c in b.position])
    m["axis"] = _flow_seq([float(c) for c in b.axis])
    m["angle_deg"] = exact_degrees(b.angle)
    m["size"] = _flow_seq([float(c) for c in b.size])
    if b.hill is not None:
        m["hill"] = bool(b.hill)
    return m


def _line_of(data: Any, path: list[str | int]) -> int | None:
    """1-based line of the node at ``path`` (or of the deepest existing parent)."""
    node, line = data, getattr(getattr(data, "lc", None), "line", None)
    for key in path:
        lc = getattr(node, "lc", None)
        try:
            if isinstance(node, dict) and key in node:
                line = lc.key(key)[0] if lc is not None else line
            elif isinstance(node, list) and isinstance(key, int) and 0 <= key < len(node):
                line = lc.item(key)[0] if lc is not None else line
            else:
                break
        except (KeyError, TypeError, AttributeError):
            break
        node = node[key]
    return None if line is None else line + 1


def _field(path: list[str | int]) -> str:
    out = ""
    for key in path:
        out += f"[{key}]" if isinstance(key, int) else (f".{key}" if out else str(key))
    return out


def _fail(message: str, data: Any, path: list[str | int], file: str | None) -> WorldError:
    return WorldError(message, file=file, line=_line_of(data, path), field=_field(path) or None)


def _validate(data: Any, file: str | None) -> None:
    validator = _validator()
    errors = list(validator.iter_errors(data))
    if not errors:
        return

    def where(err: jsonschema.ValidationError) -> tuple[int, int]:
        return (_line_of(data, list(err.absolute_path)) or 0, -len(err.absolute_path))

    err = min(errors, key=where)
    path = list(err.absolute_path)
    if err.validator == "additionalProperties" and isinstance(err.instance, dict):
        allowed = set(err.schema.get("properties", {}))
        extra = [k for k in err.instance if k not in allowed]
        raise _fail(
            f"unknown key {extra[0]!r}; allowed keys: {', '.join(sorted(allowed))}",
            data,
            [*path, extra[0]],
            file,
        )
    if err.validator == "const" and path == ["format"]:
        raise _fail(f"expected format: {FORMAT}, found {err.instance!r}", data, path, file)
    if err.validator == "required":
        raise _fail(err.message.replace("is a required property", "is required"), data, path, file)
    if err.validator == "type" and not path:
        raise _fail(f"a world file is a mapping with format: {FORMAT}", data, path, file)
    raise _fail(f"{err.message} (expected {_expected(err)})", data, path, file)


def _expected(err: jsonschema.ValidationError) -> str:
    schema = err.schema
    if "type" in schema:
        kind = schema["type"]
        return " or ".join(kind) if isinstance(kind, list) else kind
    if "enum" in schema:
        return "one of " + ", ".join(map(str, schema["enum"]))
    return f"{err.validator} {err.validator_value}"


def _num(data: Any, path: list[str | int], file: str | None) -> float:
    node: Any = data
    for key in path:
        node = node[key]
    try:
        value = float(node)
    except OverflowError:  # an integer of 400 digits (issue 12: huge numbers are one clear error)
        value = math.inf
    if not math.isfinite(value):
        raise _fail(f"expected a finite number, found {node!r}", data, path, file)
    return value


def _build(data: Any, file: str | None) -> World:
    xmin, ymin, xmax, ymax = (_num(data, ["arena", k], file) for k in ("xmin", "ymin", "xmax", "ymax"))
    arena = (xmin, ymin, xmax, ymax)
    if arena[2] <= arena[0]:
        raise _fail("arena xmax must be greater than xmin", data, ["arena", "xmax"], file)
    if arena[3] <= arena[1]:
        raise _fail("arena ymax must be greater than ymin", data, ["arena", "ymax"], file)
    x, y = _num(data, ["start", "x"], file), _num(data, ["start", "y"], file)
    heading = math.radians(_num(data, ["start", "heading_deg"], file))
    for key, val, lo, hi in (("x", x, arena[0], arena[2]), ("y", y, arena[1], arena[3])):
        if not lo <= val <= hi:
            raise _fail(
                f"start {key} = {val:g} is outside the arena ({lo:g}…{hi:g})", data, ["start", key], file
            )
    names: dict[str, list[str | int]] = {}
    solids = []
    for i, s in enumerate(data.get("solids") or []):
        pts = [
            (
                _num(data, ["solids", i, "footprint", j, 0], file),
                _num(data, ["solids", i, "footprint", j, 1], file),
            )
            for j in range(len(s["footprint"]))
        ]
        poly = Polygon(pts)
        if not poly.is_valid or poly.area <= 0.0:
            raise _fail(
                "footprint must be a simple polygon with non-zero area (no self-intersection)",
                data,
                ["solids", i, "footprint"],
                file,
            )
        if poly.exterior.is_ccw is False:
            pts = pts[::-1]
        _unique(str(s["name"]), ["solids", i, "name"], names, data, file)
        solids.append(
            Solid(name=str(s["name"]), footprint=tuple(pts), height=_num(data, ["solids", i, "height"], file))
        )
    boxes = []
    for i, b in enumerate(data.get("boxes") or []):
        vec = {
            k: vector3(_num(data, ["boxes", i, k, j], file) for j in range(3))
            for k in ("position", "axis", "size")
        }
        if not any(vec["axis"]):
            raise _fail("rotation axis must not be the zero vector", data, ["boxes", i, "axis"], file)
        _unique(str(b["name"]), ["boxes", i, "name"], names, data, file)
        boxes.append(
            Box(
                name=str(b["name"]),
                position=vec["position"],
                axis=vec["axis"],
                angle=math.radians(_num(data, ["boxes", i, "angle_deg"], file)),
                size=vec["size"],
                role=cast(BoxRole, str(b["role"])),  # the schema's enum admits only the BoxRole values
                hill=None if b.get("hill") is None else bool(b["hill"]),
            )
        )
    problem = hill_problem(boxes)
    if problem is not None:
        raise _fail(problem[1], data, ["boxes", problem[0], "hill"], file)
    blocked = start_problem(StartPose(x=x, y=y, heading=heading), solids)
    if blocked is not None:
        raise _fail(blocked, data, ["start"], file)
    return World(
        name=str(data["name"]),
        arena=arena,
        start=StartPose(x=x, y=y, heading=heading),
        solids=tuple(solids),
        boxes=tuple(boxes),
        source=None if data.get("source") is None else str(data["source"]),
        notes=tuple(str(n) for n in data.get("notes") or ()),
        terrain=_terrain(data, file),
    )


def _unique(
    name: str, path: list[str | int], names: dict[str, list[str | int]], data: Any, file: str | None
) -> None:
    if name in names:
        raise _fail(f"duplicate name {name!r} (first used at {_field(names[name])})", data, path, file)
    names[name] = path
