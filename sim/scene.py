"""Compile a :class:`~sim.world.model.World` into the flat numpy arrays the kernels read.

Surfaces: id 0 is the floor (coordinates: world x, y); id ``1 + r`` is the top face of ramp ``r``
(coordinates: face u up the slope, v across, see :class:`~sim.world.model.RampFace`).

``segments`` (M, :data:`SEG_COLS`) rows ``surface, x0, y0, x1, y1, flags, nx, ny, ex, ey, 1/|e|²,
xmin, xmax, ymin, ymax`` in that surface's coordinates (``e`` = end − start, then the bounding box).
Flags: :data:`COLLIDE` (blocks the body), :data:`IR` (seen by the wall sensor), :data:`ONE_SIDED`
(the wall sensor sees it only along rays running against the normal ``(nx, ny)``). A solid's edges are
one-sided with the outward normal: the ray starts outside every solid, so its nearest hit is always an
edge met from outside, and the others are rejected before the ray test's divisions
(``tests/test_sim_ray_sides.py``). What goes in:

* floor: solid footprint edges and floor blocks (their top above the ground clearance), the arena
  bounds, and for each ramp its raised side edges and top end (walls where higher than the body's
  ground clearance, IR-visible where higher than the wall sensor), a non-enterable low end, and the
  line across the ramp where its surface reaches the sensor height (so approaching the foot of a ramp
  lights the wall sensor — what sends the thesis controller into Test for Hill, 3.2.4);
* ramp: boxes lying on it (projected into face coordinates); every floor obstacle and the arena
  bounds where they stand taller than the board there (:func:`_solids_on_ramp`); and the same
  sensor-height line seen from below: while the robot straddles the foot of a real ramp it is pitched
  less than the slope, so its IR ray still meets the slope ahead. The ramp's side and top edges are
  drops, not walls.

``ramps`` (R, :data:`RAMP_COLS`): origin, e_u, e_v, normal, length, width, u_entry (at v = 0: where
the surface emerges from the floor), the inverse of the xy part of ``[e_u e_v]`` (floor point -> face
u, v), whether the low end can be driven onto (step ≤ ``max_step``), du/dv of the low end (a board
tilted across meets the floor along a line that is not square to the slope), and whether the ramp is the
world's hill (1) or a decoy (0): only the hill's top counts for the referee (issue 11 item 3).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from hillclimb.errors import WorldError
from sim.config import SimConfig
from sim.robot import BODY_RADIUS
from sim.world.model import Box, RampFace, World, hill_problem

COLLIDE = 1
IR = 2
ONE_SIDED = 4
SEG_COLS = 15
RAMP_COLS = 22
# ramp columns
R_ORIGIN, R_EU, R_EV, R_N, R_LEN, R_WID, R_UENTRY, R_INV, R_ENTER = 0, 3, 6, 9, 12, 13, 14, 15, 19
R_USLOPE, R_HILL = 20, 21


def convex_hull(points: np.ndarray) -> list[tuple[float, float]]:
    """Counter-clockwise convex hull of 2-D points (monotone chain)."""
    pts = sorted({(round(float(x), 12), round(float(y), 12)) for x, y in points})
    if len(pts) <= 2:
        return pts

    def cross(o: tuple[float, float], a: tuple[float, float], b: tuple[float, float]) -> float:
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower: list[tuple[float, float]] = []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    upper: list[tuple[float, float]] = []
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return lower[:-1] + upper[:-1]


def _height(face: RampFace, u: float, v: float | None = None) -> float:
    """Height above the floor of the face at slope coordinate u, across it at v (default: its centre line)."""
    return float(face.point(u, face.width / 2 if v is None else v)[2])


def _u_at_height(face: RampFace, h: float, lo: float, v: float | None = None) -> float:
    """Slope coordinate where the surface reaches height h along the line across at v (default: the
    centre line), clipped to [lo, length]."""
    rise = face.e_u[2]
    if rise <= 1e-12:
        return face.length if _height(face, 0.0, v) < h else lo
    return min(face.length, max(lo, (h - _height(face, 0.0, v)) / rise))


@dataclass
class Scene:
    """The compiled world: ``segments``, ``ramps``, the arena and the source world."""

    world: World
    segments: np.ndarray
    ramps: np.ndarray
    faces: tuple[RampFace, ...]
    #: per surface s: ``lo, ir_lo, coll_hi, hi``; rows ``lo:hi`` are the surface's, sorted
    #: collide-only, collide+IR, IR-only, so bodies test ``lo:coll_hi`` and the IR ray ``ir_lo:hi``
    seg_bounds: np.ndarray
    #: footprints of the floor obstacles (solids, floor blocks), for start-pose checks
    floor_polygons: tuple[tuple[tuple[float, float], ...], ...] = ()

    @property
    def n_surfaces(self) -> int:
        return 1 + len(self.faces)

    def floor_clearance(self, x: float, y: float) -> float:
        """Distance from the floor point (x, y) to the nearest floor obstacle segment or ramp
        footprint; negative outside the arena, inside an obstacle or near a ramp footprint."""
        x0, y0, x1, y1 = self.world.arena
        if not (x0 < x < x1 and y0 < y < y1) or any(_inside(x, y, poly) for poly in self.floor_polygons):
            return -1.0
        best = math.inf
        for s in self.segments:
            if s[0] != 0 or not int(s[5]) & COLLIDE:
                continue
            ax, ay, bx, by = s[1:5]
            dx, dy = bx - ax, by - ay
            den = dx * dx + dy * dy
            t = 0.0 if den == 0 else max(0.0, min(1.0, ((x - ax) * dx + (y - ay) * dy) / den))
            best = min(best, math.hypot(x - ax - t * dx, y - ay - t * dy))
        for r in self.ramps:
            u, v = floor_to_face(r, x, y)
            if -BODY_RADIUS < u < r[R_LEN] + BODY_RADIUS and -BODY_RADIUS < v < r[R_WID] + BODY_RADIUS:
                best = min(best, -1.0)
        return best


def _inside(x: float, y: float, poly: tuple[tuple[float, float], ...]) -> bool:
    """Even-odd point-in-polygon test."""
    inside = False
    for (ax, ay), (bx, by) in zip(poly, poly[1:] + poly[:1], strict=True):
        if (ay > y) != (by > y) and x < ax + (y - ay) * (bx - ax) / (by - ay):
            inside = not inside
    return inside


def floor_to_face(ramp: np.ndarray, x: float, y: float) -> tuple[float, float]:
    """Face coordinates (u, v) of the face point above/below the floor point (x, y)."""
    dx, dy = x - ramp[R_ORIGIN], y - ramp[R_ORIGIN + 1]
    inv = ramp[R_INV:R_INV + 4]
    return inv[0] * dx + inv[1] * dy, inv[2] * dx + inv[3] * dy


def _ramp_row(face: RampFace, config: SimConfig) -> np.ndarray:
    row = np.zeros(RAMP_COLS)
    row[R_ORIGIN:R_ORIGIN + 3] = face.origin
    row[R_EU:R_EU + 3] = face.e_u
    row[R_EV:R_EV + 3] = face.e_v
    row[R_N:R_N + 3] = face.normal
    row[R_LEN], row[R_WID] = face.length, face.width
    # the low end is where the face meets the floor: a line across that is not square to the slope
    # when the board is also tilted across (NHC1/3: 1.2 deg, 1.6 cm over half the width; issue 9 item 8)
    u0 = _u_at_height(face, 0.0, 0.0, 0.0)
    u1 = _u_at_height(face, 0.0, 0.0, face.width)
    row[R_UENTRY], row[R_USLOPE] = u0, (u1 - u0) / face.width
    mat = np.array([[face.e_u[0], face.e_v[0]], [face.e_u[1], face.e_v[1]]])
    row[R_INV:R_INV + 4] = np.linalg.inv(mat).ravel()
    step = max(_height(face, u0, 0.0), _height(face, u1, face.width))
    row[R_ENTER] = 1.0 if step <= config.max_step + 1e-9 else 0.0
    row[R_HILL] = 1.0 if face.hill else 0.0
    return row


def _block_surface(box: Box, faces: tuple[RampFace, ...], ramps: np.ndarray) -> int:
    """0 for a box on the floor, 1 + r for a box lying on ramp r."""
    corners = box.corners()
    bottom = float(corners[:, 2].min())
    for r, face in enumerate(faces):
        u, v = floor_to_face(ramps[r], box.position[0], box.position[1])
        if 0 <= u <= face.length and 0 <= v <= face.width and bottom > 0.005 \
                and bottom > _height(face, u) - 0.05:
            return 1 + r
    return 0


def _solids_on_ramp(ramp: np.ndarray, solids: list[tuple[list[tuple[float, float]], float]],
                    config: SimConfig) -> list[tuple[tuple[float, float], tuple[float, float], int]]:
    """Edges of floor obstacles (footprint, top height) as walls of a robot on ``ramp``, in face
    coordinates (issue 9 item 2: a ramp robot passed through a 0.475 m block reaching into the low part
    of NHC1's board). A vertical wall of the footprint meets the face plane at the face point above its
    floor point, so each footprint edge maps to a straight face segment; it blocks the body where the
    obstacle's top is more than ``body_clearance`` above the board there, and is seen by the wall
    sensor where it is more than ``wall_sensor_height`` above (the board height is linear along the
    edge, so each is one clipped piece). Only edges within a body radius of the face are kept, since
    the centre of a ramp robot is always on its face."""
    reach = BODY_RADIUS + 0.05
    u_lo = min(ramp[R_UENTRY], ramp[R_UENTRY] + ramp[R_USLOPE] * ramp[R_WID]) - reach
    u_hi = ramp[R_LEN] + reach
    v_lo, v_hi = -reach, ramp[R_WID] + reach
    out: list[tuple[tuple[float, float], tuple[float, float], int]] = []
    for pts, top in solids:
        uv = [floor_to_face(ramp, x, y) for x, y in pts]
        for i, a in enumerate(uv):
            b = uv[(i + 1) % len(uv)]
            if max(a[0], b[0]) < u_lo or min(a[0], b[0]) > u_hi or max(a[1], b[1]) < v_lo \
                    or min(a[1], b[1]) > v_hi:
                continue
            ha = ramp[R_ORIGIN + 2] + a[0] * ramp[R_EU + 2] + a[1] * ramp[R_EV + 2]
            hb = ramp[R_ORIGIN + 2] + b[0] * ramp[R_EU + 2] + b[1] * ramp[R_EV + 2]
            pieces = []
            for margin, flag in ((config.body_clearance, COLLIDE), (config.wall_sensor_height, IR)):
                # t in [0, 1] where ha + t (hb - ha) < top - margin
                limit = top - margin
                if ha < limit and hb < limit:
                    t0, t1 = 0.0, 1.0
                elif ha >= limit and hb >= limit:
                    continue
                else:
                    t = (limit - ha) / (hb - ha)
                    t0, t1 = (0.0, t) if ha < limit else (t, 1.0)
                pieces.append((t0, t1, flag))
            if len(pieces) == 2 and pieces[0][:2] == pieces[1][:2]:
                pieces = [(pieces[0][0], pieces[0][1], COLLIDE | IR)]
            for t0, t1, flag in pieces:
                p0 = (a[0] + t0 * (b[0] - a[0]), a[1] + t0 * (b[1] - a[1]))
                p1 = (a[0] + t1 * (b[0] - a[0]), a[1] + t1 * (b[1] - a[1]))
                out.append((p0, p1, flag))
    return out


def compile_scene(world: World, config: SimConfig) -> Scene:
    """Build the kernel arrays for ``world`` under ``config``'s clearances and sensor height.

    :raises WorldError: the world's ramps do not mark exactly one hill
        (:func:`~sim.world.model.hill_problem`).
    """
    problem = hill_problem(world.boxes)
    if problem is not None:
        raise WorldError(f"world {world.name!r}: {problem[1]}", field=f"boxes[{problem[0]}].hill")
    faces = world.ramps()
    ramps = np.array([_ramp_row(f, config) for f in faces]).reshape(-1, RAMP_COLS)
    rows: list[tuple[float, ...]] = []

    def add(surface: int, a: tuple[float, float], b: tuple[float, float], flags: int,
            normal: tuple[float, float] = (0.0, 0.0)) -> None:
        if math.hypot(b[0] - a[0], b[1] - a[1]) > 1e-9:
            rows.append((float(surface), a[0], a[1], b[0], b[1], float(flags), normal[0], normal[1]))

    floor_polygons: list[tuple[tuple[float, float], ...]] = []
    #: floor obstacles with their top height, also walls for robots on a ramp (issue 9 item 2)
    floor_solids: list[tuple[list[tuple[float, float]], float]] = []

    def polygon(surface: int, pts: list[tuple[float, float]], top: float = math.inf) -> None:
        if surface == 0:
            floor_polygons.append(tuple(pts))
            floor_solids.append((pts, top))
        # a solid's edges are one-sided for the wall sensor, normal outward: the ray starts outside every
        # solid (the body is pushed out of them), so it enters a solid before it can leave one and the
        # nearest hit is always an edge met from outside; the ray's test rejects the others without its
        # divisions (6–10 % of a ray in NHC1, benchmarks/ray_sides.py). A footprint without area stays
        # two-sided.
        area = sum(a[0] * b[1] - b[0] * a[1] for a, b in zip(pts, pts[1:] + pts[:1], strict=True))
        for i, p in enumerate(pts):
            q = pts[(i + 1) % len(pts)]
            length = math.hypot(q[0] - p[0], q[1] - p[1])
            if area == 0.0 or length <= 1e-9:
                add(surface, p, q, COLLIDE | IR)
                continue
            out = (q[1] - p[1], p[0] - q[0]) if area > 0.0 else (p[1] - q[1], q[0] - p[0])
            add(surface, p, q, COLLIDE | IR | ONE_SIDED, (out[0] / length, out[1] / length))

    for solid in world.solids:
        if solid.height > config.body_clearance:
            polygon(0, [(float(x), float(y)) for x, y in solid.footprint], float(solid.height))
    for box in world.blocks():
        surface = _block_surface(box, faces, ramps)
        corners = box.corners()
        if surface == 0:
            if corners[:, 2].max() > config.body_clearance:
                polygon(0, convex_hull(corners[:, :2]), float(corners[:, 2].max()))
        else:
            face = faces[surface - 1]
            rel = corners - np.asarray(face.origin)
            uv = np.stack([rel @ np.asarray(face.e_u), rel @ np.asarray(face.e_v)], 1)
            polygon(surface, convex_hull(uv))
    x0, y0, x1, y1 = world.arena
    arena = [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]
    for i, p in enumerate(arena):
        add(0, p, arena[(i + 1) % 4], COLLIDE | IR)
    floor_solids.append((arena, math.inf))
    for r in range(len(faces)):
        for a, b, kind in _solids_on_ramp(ramps[r], floor_solids, config):
            add(1 + r, a, b, kind)
    for r, face in enumerate(faces):
        row = ramps[r]
        length, width = face.length, face.width
        # lines across the face where it reaches a height: (u at v = 0, u at v = width)
        u_entry = (row[R_UENTRY], row[R_UENTRY] + row[R_USLOPE] * width)
        u_clear = tuple(_u_at_height(face, config.body_clearance, u_entry[k], v)
                        for k, v in enumerate((0.0, width)))
        u_seen = tuple(_u_at_height(face, config.wall_sensor_height, u_entry[k], v)
                       for k, v in enumerate((0.0, width)))

        def xy(u: float, v: float, _face: RampFace = face) -> tuple[float, float]:
            p = _face.point(u, v)
            return float(p[0]), float(p[1])

        for k, v in enumerate((0.0, width)):
            add(0, xy(u_clear[k], v), xy(length, v), COLLIDE)
            add(0, xy(u_seen[k], v), xy(length, v), IR)
        if _height(face, length) > config.body_clearance:
            add(0, xy(length, 0.0), xy(length, width), COLLIDE)
        if _height(face, length) > config.wall_sensor_height:
            add(0, xy(length, 0.0), xy(length, width), IR)
        if not row[R_ENTER]:
            add(0, xy(u_entry[0], 0.0), xy(u_entry[1], width), COLLIDE | IR)
        if min(u_seen) < length:
            down = -np.asarray(face.e_u[:2]) / max(1e-12, float(np.hypot(*face.e_u[:2])))
            add(0, xy(u_seen[0], 0.0), xy(u_seen[1], width), IR | ONE_SIDED, (float(down[0]), float(down[1])))
            du = u_seen[1] - u_seen[0]
            add(1 + r, (u_seen[0], 0.0), (u_seen[1], width), IR | ONE_SIDED,
                (-width / math.hypot(width, du), du / math.hypot(width, du)))
    base = np.array(rows, dtype=np.float64).reshape(-1, 8)
    flags = base[:, 5].astype(int)
    group = np.where(flags & COLLIDE, np.where(flags & IR, 1, 0), 2)
    order = np.lexsort((group, base[:, 0]))
    base, group = base[order], group[order]
    segments = np.zeros((len(base), SEG_COLS))
    segments[:, :8] = base
    ex, ey = base[:, 3] - base[:, 1], base[:, 4] - base[:, 2]
    segments[:, 8], segments[:, 9] = ex, ey
    segments[:, 10] = 1.0 / np.maximum(ex * ex + ey * ey, 1e-300)
    segments[:, 11] = np.minimum(base[:, 1], base[:, 3])
    segments[:, 12] = np.maximum(base[:, 1], base[:, 3])
    segments[:, 13] = np.minimum(base[:, 2], base[:, 4])
    segments[:, 14] = np.maximum(base[:, 2], base[:, 4])
    bounds = np.zeros((len(faces) + 1, 4), dtype=np.int64)
    for s in range(len(faces) + 1):
        lo, hi = np.searchsorted(base[:, 0], [s - 0.5, s + 0.5])
        g = group[lo:hi]
        bounds[s] = (lo, lo + int((g == 0).sum()), lo + int((g <= 1).sum()), hi)
    return Scene(world=world, segments=segments, ramps=np.ascontiguousarray(ramps), faces=faces,
                 seg_bounds=bounds, floor_polygons=tuple(floor_polygons))
