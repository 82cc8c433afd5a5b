"""Random solvable worlds, for running the thesis's experiments in many environments (thesis §6.1).

A world is a room with CyberSim-like perimeter walls (0.31 m high, SPEC §5), random blocks, one ramp
(a thin board with a random pose, length, width and slope of 9–15°, its low edge on the floor and its
top edge ending in a drop), optionally a box lying on the ramp, and a start pose on the floor clear of
everything. *Solvable* means the robot disc can drive from the start to the foot of the ramp: checked
by a flood fill over an occupancy grid whose obstacles are inflated by the robot radius. An attempt that
fails is retried with the next derived seed (``SeedSequence([seed, attempt])``), so the same seed always
gives the same world.
"""

from __future__ import annotations

import math
import zlib
from dataclasses import replace
from typing import Any

import numpy as np
import shapely
from scipy import ndimage
from scipy.spatial.transform import Rotation
from shapely.geometry import Point, Polygon, box
from shapely.ops import unary_union

from hillclimb.errors import WorldError
from sim.world.format import representable_angle
from sim.world.mesh import footprint_tuple
from sim.world.model import Box, RampFace, Solid, StartPose, World, vector3

ROBOT_RADIUS = 0.165  # SPEC §3
WALL_HEIGHT = 0.31  # SPEC §5
WALL_THICKNESS = 0.103226  # as in the CyberSim NHC scenes
BOARD_THICKNESS = 0.01  # Board_O1
GRID_STEP = 0.04  # occupancy grid cell (m), well below the robot radius
MAX_ATTEMPTS = 200
_DROP_CLEARANCE = 0.4  # free floor beyond the top edge, so it ends in a drop rather than on a wall
_APPROACH = 0.6  # free floor in front of the foot


def generate_world(
    *,
    seed: int,
    room: tuple[float, float] = (6.4, 6.4),
    n_blocks: int = 4,
    box_on_ramp: bool | None = None,
    slope_deg: tuple[float, float] = (9.0, 15.0),
    name: str | None = None,
    family: str | None = None,
) -> World:
    """A random solvable world; the same arguments always give the same world.

    :param room: inner width (x) and depth (y) of the room including its walls, metres (≥ 2).
    :param n_blocks: number of blocks placed (fewer when the room is too crowded to fit them).
    :param box_on_ramp: put a 0.3 × 0.3 × 0.2 m box on the ramp (``None``: decided by the seed).
    :param slope_deg: range the ramp slope is drawn from.
    :param family: a kind of :mod:`sim.world.family` (or ``mixed``): room, blocks, doorways and boxes on
        the ramp come from its recipe, and ``room``/``n_blocks``/``box_on_ramp`` are ignored.
    :raises WorldError: the arguments are out of range, or no solvable layout was found.
    """
    if family is not None:
        return _family_world(seed, family, slope_deg, name)
    width, depth = (float(v) for v in room)
    if not (2.0 <= width <= 100.0 and 2.0 <= depth <= 100.0):
        raise WorldError(f"room must be 2…100 m on each side, got {width:g} × {depth:g}", field="room")
    if n_blocks < 0:
        raise WorldError(f"n_blocks must be ≥ 0, got {n_blocks}", field="n_blocks")
    if not 1.0 <= slope_deg[0] <= slope_deg[1] <= 30.0:
        raise WorldError(f"slope range must lie within 1…30°, got {slope_deg}", field="slope_deg")
    for attempt in range(MAX_ATTEMPTS):
        rng = np.random.default_rng(np.random.SeedSequence([seed & 0xFFFFFFFFFFFFFFFF, attempt]))
        world = _attempt(
            rng,
            width,
            depth,
            n_blocks,
            box_on_ramp,
            slope_deg,
            name or f"random-{seed}",
            f"generate_world(seed={seed}, room=({width:g}, {depth:g}), "
            f"n_blocks={n_blocks}, box_on_ramp={box_on_ramp}); attempt {attempt}",
        )
        if world is not None and reaches_ramp_foot(world):
            return world
    raise WorldError(
        f"no solvable world found in {MAX_ATTEMPTS} attempts (room too small or too crowded?)", field="seed"
    )


def reaches_ramp_foot(world: World, *, step: float = GRID_STEP) -> bool:
    """Whether the robot disc can drive on the floor from the start to the foot of the hill ramp."""
    hill = world.hill()
    if hill is None:
        return False
    free, origin = free_space(world, step=step)
    labels, _ = ndimage.label(free)
    start = _cell((world.start.x, world.start.y), origin, step, free.shape)
    goal = _cell(approach_point(hill), origin, step, free.shape)
    if start is None or goal is None or not free[start] or not free[goal]:
        return False
    return bool(labels[start] == labels[goal])


def free_space(
    world: World, *, step: float = GRID_STEP, extra: shapely.Geometry | None = None
) -> tuple[np.ndarray, tuple[float, float]]:
    """Boolean grid (iy, ix) of robot-centre positions clear of every obstacle (solids, boxes, ramp
    boards: the robot may only enter a ramp at its foot; ``extra``) and of the arena edge; and the grid
    origin."""
    xmin, ymin, xmax, ymax = world.arena
    xs = np.arange(xmin + step / 2, xmax, step)
    ys = np.arange(ymin + step / 2, ymax, step)
    gx, gy = np.meshgrid(xs, ys)
    obstacles = obstacle_union(world) if extra is None else unary_union([obstacle_union(world), extra])
    blocked = obstacles.buffer(ROBOT_RADIUS)
    inside = box(xmin, ymin, xmax, ymax).buffer(-ROBOT_RADIUS)
    free = shapely.contains_xy(inside, gx, gy) & ~shapely.contains_xy(blocked, gx, gy)
    return free, (xmin, ymin)


def obstacle_union(world: World) -> shapely.Geometry:
    """Footprint of everything the robot cannot drive through on the floor."""
    parts = [Polygon(s.footprint) for s in world.solids]
    parts += [shapely.convex_hull(shapely.MultiPoint(b.corners()[:, :2])) for b in world.boxes]
    return unary_union(parts)


def approach_point(face: RampFace) -> tuple[float, float]:
    """A floor point just in front of the ramp's foot, on its centre line."""
    foot = face.foot()
    e = np.asarray(face.e_u[:2]) / np.linalg.norm(face.e_u[:2])
    p = foot[:2] - (ROBOT_RADIUS + 2 * GRID_STEP) * e
    return float(p[0]), float(p[1])


def _cell(
    p: tuple[float, float], origin: tuple[float, float], step: float, shape: tuple[int, ...]
) -> tuple[int, int] | None:
    ix, iy = int((p[0] - origin[0]) // step), int((p[1] - origin[1]) // step)
    return (iy, ix) if 0 <= iy < shape[0] and 0 <= ix < shape[1] else None


def _walls(width: float, depth: float) -> list[Solid]:
    t = WALL_THICKNESS
    rects = [
        (0, 0, width, t),
        (width - t, t, width, depth - t),
        (0, depth - t, width, depth),
        (0, t, t, depth - t),
    ]
    return [Solid(f"wall-{i + 1}", footprint_tuple(box(*r)), WALL_HEIGHT) for i, r in enumerate(rects)]


def _ramp(
    rng: np.random.Generator, interior: Polygon, width: float, depth: float, slope_deg: tuple[float, float]
) -> tuple[Box, Polygon] | None:
    size = min(width, depth)
    length_max = min(4.0, 0.55 * size)
    board_w_max = min(1.5, 0.35 * size)
    for _ in range(200):
        length = float(rng.uniform(0.6 * length_max, length_max))
        board_w = float(rng.uniform(min(0.8, board_w_max), board_w_max))
        slope = math.radians(float(rng.uniform(*slope_deg)))
        yaw = float(rng.uniform(-math.pi, math.pi))
        foot = np.array([rng.uniform(0, width), rng.uniform(0, depth), 0.0])
        board = _board("ramp", foot, yaw, slope, length, board_w)
        face = board.top_face()
        footprint = Polygon(face.corners()[:, :2])
        ehat = np.asarray(face.e_u[:2]) / np.linalg.norm(face.e_u[:2])
        zone = unary_union(
            [
                footprint,
                shapely.affinity.translate(footprint, *(ehat * _DROP_CLEARANCE)),
                shapely.affinity.translate(footprint, *(-ehat * _APPROACH)),
            ]
        ).convex_hull
        if interior.contains(zone):
            return board, zone
    return None


def _board(name: str, foot: np.ndarray, yaw: float, slope: float, length: float, board_w: float,
           hill: bool | None = None) -> Box:
    """A thin ramp board whose low edge's centre is ``foot`` on the floor, rising along ``yaw`` (the
    direction its local y axis points, rotated from +y) at ``slope`` radians."""
    rot = Rotation.from_euler("ZX", [yaw, slope])  # intrinsic: yaw, then tilt about the local x axis
    mat = rot.as_matrix()
    e_u, normal = mat[:, 1], mat[:, 2]
    centre = foot + e_u * (length / 2) - normal * (BOARD_THICKNESS / 2)
    rotvec = rot.as_rotvec()
    angle = float(np.linalg.norm(rotvec))
    axis = vector3(rotvec / angle)
    angle = representable_angle(angle)  # so that save → load gives an equal world
    return Box(name, vector3(centre), axis, angle, (board_w, length, BOARD_THICKNESS), "ramp", hill)


def _attempt(
    rng: np.random.Generator,
    width: float,
    depth: float,
    n_blocks: int,
    box_on_ramp: bool | None,
    slope_deg: tuple[float, float],
    name: str,
    source: str,
) -> World | None:
    room = _room_and_ramp(rng, width, depth, slope_deg)
    if room is None:
        return None
    solids, interior, ramp, keep_clear = room
    boxes = [ramp]
    with_box = bool(rng.random() < 0.5) if box_on_ramp is None else box_on_ramp
    if with_box:
        boxes.append(_box_on(ramp, rng))
    taken: list[Polygon] = [keep_clear]
    for k in range(n_blocks):
        for _ in range(60):
            bw, bd = float(rng.uniform(0.2, 0.9)), float(rng.uniform(0.1, 0.6))
            cx, cy = float(rng.uniform(0, width)), float(rng.uniform(0, depth))
            rect = shapely.affinity.rotate(
                box(cx - bw / 2, cy - bd / 2, cx + bw / 2, cy + bd / 2),
                float(rng.uniform(0, 180)),
                origin=(cx, cy),
            )
            if interior.contains(rect) and not any(rect.buffer(0.1).intersects(t) for t in taken):
                height = round(float(rng.uniform(0.15, 0.5)), 3)
                solids.append(Solid(f"block-{k + 1}", footprint_tuple(rect), height))
                taken.append(rect)
                break
    return _finish(rng, interior, solids, boxes, name, source, (width, depth), ())


def _room_and_ramp(
    rng: np.random.Generator, width: float, depth: float, slope_deg: tuple[float, float]
) -> tuple[list[Solid], Polygon, Box, Polygon] | None:
    """The perimeter walls, the room's interior, the ramp ``ramp-1`` and the floor around it that must
    stay clear (approach and drop); ``None`` when no ramp fits."""
    solids = _walls(width, depth)
    interior = box(WALL_THICKNESS, WALL_THICKNESS, width - WALL_THICKNESS, depth - WALL_THICKNESS)
    placed = _ramp(rng, interior.buffer(-0.05), width, depth, slope_deg)
    if placed is None:
        return None
    board, keep_clear = placed
    ramp = Box("ramp-1", board.position, board.axis, board.angle, board.size, "ramp")
    return solids, interior, ramp, keep_clear


def _box_on(ramp: Box, rng: np.random.Generator) -> Box:
    """A 0.3 × 0.3 × 0.2 m box lying on the ramp's surface (like CyberSim's Support_O2)."""
    face = ramp.top_face()
    size = (0.3, 0.3, 0.2)
    u = float(rng.uniform(0.35, 0.8)) * face.length
    v = float(rng.uniform(0.3, 0.7)) * face.width
    ramp_rot = Rotation.from_rotvec(np.asarray(ramp.axis) * ramp.angle)
    rot = ramp_rot * Rotation.from_euler("z", float(rng.uniform(0, math.pi / 2)))
    centre = face.point(u, v) + np.asarray(face.normal) * (size[2] / 2)
    rotvec = rot.as_rotvec()
    angle = float(np.linalg.norm(rotvec))
    return Box(
        "box-on-ramp",
        vector3(centre),
        vector3(rotvec / angle),
        representable_angle(angle),
        size,
        "block",
    )


def _start(
    rng: np.random.Generator, interior: Polygon, solids: list[Solid], boxes: list[Box]
) -> StartPose | None:
    blocked = unary_union(
        [Polygon(s.footprint) for s in solids]
        + [shapely.convex_hull(shapely.MultiPoint(b.corners()[:, :2])) for b in boxes]
    )
    x0, y0, x1, y1 = interior.bounds
    for _ in range(200):
        x, y = float(rng.uniform(x0, x1)), float(rng.uniform(y0, y1))
        disc = Point(x, y).buffer(ROBOT_RADIUS + 0.1)
        if interior.contains(disc) and not disc.intersects(blocked):
            heading = math.radians(round(float(rng.uniform(-180.0, 180.0)), 1))
            return StartPose(x=round(x, 4), y=round(y, 4), heading=heading)
    return None


# --- the world family (sim.world.family) -----------------------------------------------------------------


def _family_world(seed: int, family: str, slope_deg: tuple[float, float], name: str | None) -> World:
    from sim.world.family import FAMILY_NAMES, kind_for

    if family not in FAMILY_NAMES:
        raise WorldError(f"unknown world family {family!r}; expected one of {', '.join(FAMILY_NAMES)}",
                         field="family")
    if not 1.0 <= slope_deg[0] <= slope_deg[1] <= 30.0:
        raise WorldError(f"slope range must lie within 1…30°, got {slope_deg}", field="slope_deg")
    kind = kind_for(seed, family)
    for attempt in range(MAX_ATTEMPTS):
        # the kind's name in the seed: kinds built from the same seed are independent worlds
        rng = np.random.default_rng(
            np.random.SeedSequence([seed & 0xFFFFFFFFFFFFFFFF, attempt, zlib.crc32(kind.name.encode())])
        )
        source = f"generate_world(seed={seed}, family={family!r}): kind {kind.name}; attempt {attempt}"
        world = _family_attempt(rng, kind, slope_deg, name or f"{kind.name}-{seed}", source)
        if world is not None and reaches_ramp_foot(world) and ramp_top_reachable(world) \
                and decoy_feet_reachable(world):
            return world
    raise WorldError(f"no solvable {kind.name} world found in {MAX_ATTEMPTS} attempts", field="seed")


def _family_attempt(
    rng: np.random.Generator, kind: Any, slope_deg: tuple[float, float], name: str, source: str
) -> World | None:
    width = round(float(rng.uniform(*kind.room)), 2)
    depth = round(float(rng.uniform(*kind.room)), 2)
    room = _room_and_ramp(rng, width, depth, slope_deg)
    if room is None:
        return None
    solids, interior, ramp, keep_clear = room
    boxes = [ramp]
    n_boxes = int(rng.integers(kind.boxes_on_ramp[0], kind.boxes_on_ramp[1] + 1))
    on_ramp: list[Polygon] = []
    for k in range(n_boxes):
        for _ in range(30):
            candidate = _box_on(ramp, rng)
            hull = shapely.convex_hull(shapely.MultiPoint(candidate.corners()[:, :2]))
            if not any(hull.buffer(0.1).intersects(h) for h in on_ramp):
                boxes.append(Box(f"box-on-ramp-{k + 1}", candidate.position, candidate.axis,
                                 candidate.angle, candidate.size, "block"))
                on_ramp.append(hull)
                break
    taken: list[Polygon] = [keep_clear]
    decoy_notes: list[str] = []
    n_decoys = int(rng.integers(kind.decoys[0], kind.decoys[1] + 1))
    if n_decoys:
        boxes[0] = replace(ramp, hill=True)  # several ramps: the hill says so (sim.world.model)
    for k in range(n_decoys):
        placed = _decoy(rng, interior, taken, width, depth, slope_deg, k + 1)
        if placed is None:
            return None  # a decoys world without its decoys would be another kind: try again
        board, backstop, zone = placed
        boxes.append(board)
        solids.append(backstop)
        taken.append(zone)
        face = board.top_face()
        decoy_notes.append(
            f"decoy {board.name} (a dead end): slope {math.degrees(face.tilt):.2f}°, length "
            f"{face.length:.2f} m, width {face.width:.2f} m, its {face.top_height:.3f} m high end against "
            f"{backstop.name} ({backstop.height:.3f} m tall)"
        )
    n_partitions = int(rng.integers(kind.partitions[0], kind.partitions[1] + 1))
    for k in range(n_partitions):
        for _ in range(60):
            walls = _partition(rng, interior, kind.doorway, f"partition-{k + 1}")
            clash = any(Polygon(w.footprint).buffer(0.05).intersects(t) for w in walls for t in taken)
            if walls and not clash:
                solids.extend(walls)
                taken.extend(Polygon(w.footprint) for w in walls)
                break
    n_blocks = int(rng.integers(kind.blocks[0], kind.blocks[1] + 1))
    for k in range(n_blocks):
        for _ in range(60):
            long_side = float(rng.uniform(*kind.block_size))
            short_side = long_side * float(rng.uniform(0.2, 0.7))
            cx, cy = float(rng.uniform(0, width)), float(rng.uniform(0, depth))
            rect = shapely.affinity.rotate(
                box(cx - long_side / 2, cy - short_side / 2, cx + long_side / 2, cy + short_side / 2),
                float(rng.uniform(0, 180)),
                origin=(cx, cy),
            )
            # 0.45 m between blocks: a block never closes a doorway or a corridor on its own
            if interior.contains(rect) and not any(rect.buffer(0.45).intersects(t) for t in taken):
                height = round(float(rng.uniform(*kind.block_height)), 3)
                solids.append(Solid(f"block-{k + 1}", footprint_tuple(rect), height))
                taken.append(rect)
                break
    return _finish(rng, interior, solids, boxes, name, source, (width, depth),
                   (f"kind {kind.name}: {kind.description}", *decoy_notes), boxes_note=True)


#: a decoy's backstop: how far it reaches beyond the board's top edge (m), how much wider than the board
#: on each side (m), and how much higher than the top edge (m)
_BACKSTOP_DEPTH = (0.3, 0.5)
_BACKSTOP_MARGIN = 0.15
_BACKSTOP_RISE = (0.15, 0.3)


def _decoy(
    rng: np.random.Generator, interior: Polygon, taken: list[Polygon], width: float, depth: float,
    slope_deg: tuple[float, float], k: int,
) -> tuple[Box, Solid, Polygon] | None:
    """A dead-end ramp ``decoy-k``: a board like the hill's (same slope range, 0.8–2.5 m long, 0.7–1.2 m
    wide) whose high end abuts a tall block ``backstop-k``; with the floor zone that must stay clear (the
    board, its backstop and the approach to its foot), which overlaps none of ``taken``. ``None`` when
    none fits."""
    size = min(width, depth)
    for _ in range(200):
        length = float(rng.uniform(0.8, min(2.5, 0.4 * size)))
        board_w = float(rng.uniform(0.7, 1.2))
        slope = math.radians(float(rng.uniform(*slope_deg)))
        yaw = float(rng.uniform(-math.pi, math.pi))
        foot = np.array([rng.uniform(0, width), rng.uniform(0, depth), 0.0])
        reach = float(rng.uniform(*_BACKSTOP_DEPTH))
        rise = float(rng.uniform(*_BACKSTOP_RISE))
        board = _board(f"decoy-{k}", foot, yaw, slope, length, board_w, hill=False)
        face = board.top_face()
        ehat = np.asarray(face.e_u[:2]) / np.linalg.norm(face.e_u[:2])
        near = [face.point(face.length, -_BACKSTOP_MARGIN)[:2],
                face.point(face.length, face.width + _BACKSTOP_MARGIN)[:2]]
        stop = Polygon([near[0], near[1], near[1] + ehat * reach, near[0] + ehat * reach])
        footprint = Polygon(face.corners()[:, :2])
        zone = unary_union(
            [footprint, stop, shapely.affinity.translate(footprint, *(-ehat * _APPROACH))]
        ).convex_hull
        if interior.contains(zone) and not any(zone.buffer(0.1).intersects(t) for t in taken):
            backstop = Solid(f"backstop-{k}", footprint_tuple(stop), round(face.top_height + rise, 3))
            return board, backstop, zone
    return None


def decoy_feet_reachable(world: World, *, step: float = GRID_STEP) -> bool:
    """Whether the robot disc can drive on the floor from the start to the foot of every decoy ramp."""
    decoys = [f for f in world.ramps() if not f.hill]
    if not decoys:
        return True
    free, origin = free_space(world, step=step)
    labels, _ = ndimage.label(free)
    start = _cell((world.start.x, world.start.y), origin, step, free.shape)
    if start is None or not free[start]:
        return False
    for face in decoys:
        goal = _cell(approach_point(face), origin, step, free.shape)
        if goal is None or not free[goal] or labels[goal] != labels[start]:
            return False
    return True


def _finish(
    rng: np.random.Generator,
    interior: Polygon,
    solids: list[Solid],
    boxes: list[Box],
    name: str,
    source: str,
    room: tuple[float, float],
    notes: tuple[str, ...],
    *,
    boxes_note: bool = False,
) -> World | None:
    """The world of an attempt once its obstacles are placed: a clear start pose (``None`` when there is
    none) and the notes describing the ramp (``boxes[0]``)."""
    start = _start(rng, interior, solids, boxes)
    if start is None:
        return None
    face = boxes[0].top_face()
    ramp_note = (
        f"ramp ramp-1: slope {math.degrees(face.tilt):.2f}°, length {face.length:.2f} m, width "
        f"{face.width:.2f} m, top edge {face.top_height:.3f} m high"
        + (f", {sum(b.role == 'block' for b in boxes)} box(es) on it" if boxes_note else "")
    )
    return World(
        name=name,
        arena=(0.0, 0.0, room[0], room[1]),
        start=start,
        solids=tuple(solids),
        boxes=tuple(boxes),
        source=source,
        notes=(*notes, ramp_note),
    )


def _partition(
    rng: np.random.Generator, interior: Polygon, doorway: tuple[float, float], name: str
) -> list[Solid]:
    """An interior wall across the room (parallel to x or y) with one doorway: two wall solids."""
    x0, y0, x1, y1 = interior.bounds
    t = WALL_THICKNESS
    gap = float(rng.uniform(*doorway))
    along_x = bool(rng.random() < 0.5)
    lo, hi = (x0, x1) if along_x else (y0, y1)
    across_lo, across_hi = (y0, y1) if along_x else (x0, x1)
    at = float(rng.uniform(across_lo + 1.2, across_hi - 1.2)) if across_hi - across_lo > 2.4 else None
    if at is None or hi - lo < gap + 1.0:
        return []
    door = float(rng.uniform(lo + 0.3, hi - 0.3 - gap))
    pieces = [(lo, door), (door + gap, hi)]
    walls = []
    for i, (a, b) in enumerate(pieces):
        if b - a < 0.05:
            continue
        rect = box(a, at - t / 2, b, at + t / 2) if along_x else box(at - t / 2, a, at + t / 2, b)
        walls.append(Solid(f"{name}{'ab'[i]}", footprint_tuple(rect), WALL_HEIGHT))
    return walls


def ramp_top_reachable(world: World, *, step: float = GRID_STEP, radius: float = ROBOT_RADIUS) -> bool:
    """Whether the robot disc can drive up the hill ramp from its foot to its top edge between the boxes
    lying on it (in the ramp's own face coordinates; the disc must stay on the board). ``radius`` is
    the disc's (a larger one asks for clearance: :func:`sim.world.limits.ramp_clearance`)."""
    face = world.hill()
    if face is None:
        return False
    u0 = face.floor_u()
    us = np.arange(u0 + step / 2, face.length, step)
    vs = np.arange(step / 2, face.width, step)
    if len(vs) == 0 or len(us) == 0:
        return False
    gu, gv = np.meshgrid(us, vs, indexing="ij")
    board = box(u0, 0.0, face.length, face.width).buffer(-radius)
    origin = np.asarray(face.origin)
    e_u, e_v = np.asarray(face.e_u), np.asarray(face.e_v)
    hulls = []
    for b in world.blocks():
        rel = b.corners() - origin
        pts = np.column_stack([rel @ e_u, rel @ e_v])
        hulls.append(shapely.convex_hull(shapely.MultiPoint(pts)))
    blocked = unary_union(hulls).buffer(radius) if hulls else Polygon()
    free = shapely.contains_xy(board, gu, gv) & ~shapely.contains_xy(blocked, gu, gv)
    labels, _ = ndimage.label(free)
    low = set(labels[: max(1, int(0.4 / step)), :].ravel()) - {0}
    top = set(labels[-max(1, int(0.4 / step)):, :].ravel()) - {0}
    return bool(low & top)
