"""Drivable mesh terrain: a height field sampled from the upward facets of a scene mesh (issue 9 item 7).

CyberSim's "Ramps and hills" scene (``SD6 Playground.stl``, SPEC §5) builds hills, curved ramps and a
raised platform from sloped facets. They are modelled as one **height field**: heights ``z`` at the
nodes of a regular grid (``origin``, ``cell``; rows along y), bilinear in between, so a tilted plane is
reproduced exactly (its gradient is the plane's, whatever the cell).

What the robot meets on it (the kernels below, called from hooks in :mod:`sim.engine`,
:mod:`sim.sensors` and :mod:`sim.referee` when the world has terrain):

* **Pose** — the body rests on its three contacts (left and right drive wheel, front caster, SPEC §3)
  on the terrain; a contact whose ground lies more than ``wheel_drop_depth`` below the tangent plane at
  the centre hangs (its wheel-drop switch fires) and does not tilt the body. z and tilt follow, so the
  accelerometer reads gravity projected on the body frame: on a plane tilted θ, ax² + ay² = sin²θ.
* **Traction** — a drive wheel cannot drive up ground rising more steeply than :data:`MAX_SLOPE_DEG`
  along its path (:func:`wheel_grip`): it spins in place and the robot pivots about it (both: it does
  not advance); down or across such ground it drives freely. The wall test alone let a robot
  climb any slope that steepens gradually enough for the bumper to clear each bend (seed 3 of
  ``cybersim-terrain-thesis`` drove onto a 21.9° mound side, of ``-improved`` onto a 38° one, and
  both froze there). It does not slide: braked rubber wheels hold it up to the drop limit (see
  :data:`DROP_SLOPE_DEG`).
* **Walls** — ground rising outward more steeply than :data:`MAX_SLOPE_DEG` above the body's ground
  clearance (``SimConfig.body_clearance``) at its rim (radius 0.165 m), relative to the plane the body
  stands in at the start of a move (:func:`resolve_terrain`), blocks the body (the motion is cut back
  to the contact and slides along it), fires the bumper
  on that side and counts as a collision (accelerometer deceleration, :mod:`sim.contacts`). Vertical
  faces of the mesh become such slopes across one cell, so every step higher than ``cell·tan(limit)``
  is a wall from below.
* **Drops** — seen from above the same steep ground falls away: the cliff sensors read the depth of
  the ground below the body plane; the centre of mass over the face of a drop (ground steeper than
  :data:`DROP_SLOPE_DEG`) is a fall. Ground between the two limits can be driven down, not up.
* **Wall IR** — the ray (mount 4 cm left, 45° forward-right, at ``wall_sensor_height`` above the body
  plane) is marched over the height field, so rising terrain ahead lights it as a ramp's foot does.

Slope limit: 20°. The issue gives the Create's ~15–20°; the geometry bounds it near there too — the
body rim overhangs the front caster by 0.165 − 0.13 = 3.5 cm at the 15 mm ground clearance
(``SimConfig.body_clearance``), so a slope steeper than atan(15/35) ≈ 23° meets the bumper before the
caster climbs it. Overhangs (a solid above the floor with open space under it): the height field keeps
only the top surface, so the space below an overhang is solid — the robot cannot drive under it.

The terrain reaches the kernels appended to the settings vector (``cfg[C_SIZE:]``, layout ``T_*``), so
no kernel signature changes and worlds without terrain (an empty block) run exactly as before. After
the heights come two coarse grids of :data:`RAY_BLOCK`-cell blocks — highest node, may-be-steep flag —
that let the IR ray and the rim and bumper tests skip work without changing any result
(:data:`BLOCK_SKIP`).
"""

from __future__ import annotations

import hashlib
import math
from dataclasses import dataclass, field

import numpy as np
from numba import njit

from hillclimb.errors import WorldError
from sim.config import C_SIZE, C_WDROP
from sim.robot import BODY_RADIUS

#: steepest slope the Create climbs (see the module docstring), degrees
MAX_SLOPE_DEG = 20.0
#: ground steeper than this under the centre of mass is the face of a drop (a fall), degrees: far
#: steeper than anything drivable, and what a vertical step of more than one cell's width (2 cm)
#: becomes in the height field. Below it the robot does not slide: that takes a static friction
#: coefficient μ ≥ tan 45° = 1 for the braked drive wheels, the top of dry rubber's usual 0.5–1.0
#: (not known for CyberSim's ODE material); with μ = 0.5 it would slide on ground above 26.6°
DROP_SLOPE_DEG = 45.0
#: default grid spacing of imported terrain, m (well below the 8 cm between the front cliff sensors)
CELL = 0.02
#: ground tilted at least this much is a hill for the referee (``on a ramp``), degrees
HILL_TILT_DEG = 5.0
#: heights this close to the ground level are the ground (float32 noise of the mesh), m
GROUND_SNAP = 1e-4
#: largest terrain grid accepted (nodes per side): 4096 × 4096 float64 = 128 MiB
MAX_NODES = 4096
#: points on the body rim tested against steep ground (15° apart: 4.3 cm at the rim)
RIM_POINTS = 24
CONTACT_SLOP = 0.001

# terrain block of the settings vector, offsets from C_SIZE
T_X0, T_Y0, T_CELL, T_NX, T_NY, T_TAN, T_SENSOR, T_HILL, T_CLEAR, T_DROP, T_BNX, T_BNY = range(12)
T_HEAD = 12
#: cells per side of a block of the coarse maximum grid the IR ray skips over (after the heights)
RAY_BLOCK = 16
#: the kernels skip blocks (the ray those it passes above, the rim and bumper tests those without
#: ground steeper than the limit); False fills the block grids so nothing is skipped — the same results
#: bit for bit, slower (tests/test_terrain_cybersim.py compares the two)
BLOCK_SKIP = True

_RIM_C = np.cos(np.arange(RIM_POINTS) * (2.0 * math.pi / RIM_POINTS))
_RIM_S = np.sin(np.arange(RIM_POINTS) * (2.0 * math.pi / RIM_POINTS))
# contact points in body (forward, left): left wheel, right wheel, caster (sim.robot.WHEEL_POINTS)
_WHEEL_HALF = 0.12
_CASTER = 0.13


@dataclass(frozen=True)
class Terrain:
    """A height field: ``heights[j, i]`` is the ground height (m, above the floor z = 0) at
    ``(origin[0] + i·cell, origin[1] + j·cell)``."""

    origin: tuple[float, float]
    cell: float
    heights: np.ndarray = field(compare=False, repr=False)
    max_slope_deg: float = MAX_SLOPE_DEG
    #: sha256 of the float64 heights: two terrains are equal when their grids are
    digest: str = ""

    def __post_init__(self) -> None:
        h = np.ascontiguousarray(self.heights, dtype=np.float64)
        object.__setattr__(self, "heights", h)
        object.__setattr__(self, "digest", hashlib.sha256(h.tobytes()).hexdigest()[:16])

    @property
    def extent(self) -> tuple[float, float, float, float]:
        """(xmin, ymin, xmax, ymax) of the grid."""
        ny, nx = self.heights.shape
        x0, y0 = self.origin
        return (x0, y0, x0 + (nx - 1) * self.cell, y0 + (ny - 1) * self.cell)

    def slopes_deg(self) -> np.ndarray:
        """Steepest slope of each cell, degrees, shape ``(ny − 1, nx − 1)`` (largest edge gradient)."""
        h = self.heights
        gx = np.abs(np.diff(h, axis=1)) / self.cell
        gy = np.abs(np.diff(h, axis=0)) / self.cell
        g = np.maximum(np.maximum(gx[:-1], gx[1:]), np.maximum(gy[:, :-1], gy[:, 1:]))
        return np.degrees(np.arctan(g))

    def kernel_block(self, wall_sensor_height: float, body_clearance: float) -> np.ndarray:
        """The block appended to the kernel settings vector (layout ``T_*``)."""
        ny, nx = self.heights.shape
        head = np.zeros(T_HEAD)
        head[[T_X0, T_Y0, T_CELL, T_NX, T_NY]] = [self.origin[0], self.origin[1], self.cell, nx, ny]
        head[T_TAN] = math.tan(math.radians(self.max_slope_deg))
        head[T_SENSOR] = wall_sensor_height
        head[T_HILL] = math.sin(math.radians(HILL_TILT_DEG)) ** 2
        head[T_CLEAR] = body_clearance
        head[T_DROP] = math.tan(math.radians(DROP_SLOPE_DEG))
        blocks, steep = self.block_max(), self.block_steep()
        head[T_BNY], head[T_BNX] = blocks.shape
        if not BLOCK_SKIP:  # no block is passed above, every block may be steep: nothing is skipped
            blocks, steep = np.full_like(blocks, np.inf), np.ones_like(steep)
        return np.concatenate([head, self.heights.ravel(), blocks.ravel(), steep.ravel()])

    def block_steep(self) -> np.ndarray:
        """1.0 for each :data:`RAY_BLOCK`-cell block with a cell whose bilinear gradient may exceed the
        slope limit (an edge gradient above tan(limit)/√2: each gradient component inside a cell lies
        between those of two opposite edges, so its length is at most √2 times the steepest edge's),
        else 0.0: walls, drops and bumpers are only looked for near such blocks. The gradients are the
        kernels' own differences (no round trip through degrees), the bound lowered by 1e-9 for their
        rounding."""
        ny, nx = self.heights.shape
        h = self.heights
        limit = math.tan(math.radians(self.max_slope_deg)) / math.sqrt(2.0) * (1.0 - 1e-9)
        gx = np.abs(np.diff(h, axis=1)) / self.cell
        gy = np.abs(np.diff(h, axis=0)) / self.cell
        g = np.maximum(np.maximum(gx[:-1], gx[1:]), np.maximum(gy[:, :-1], gy[:, 1:])) > limit
        bny, bnx = -(-(ny - 1) // RAY_BLOCK), -(-(nx - 1) // RAY_BLOCK)
        out = np.zeros((bny, bnx))
        for j in range(bny):
            for i in range(bnx):
                cells = g[j * RAY_BLOCK:(j + 1) * RAY_BLOCK, i * RAY_BLOCK:(i + 1) * RAY_BLOCK]
                out[j, i] = float(cells.any())
        return out

    def block_max(self) -> np.ndarray:
        """Highest node of each :data:`RAY_BLOCK` × :data:`RAY_BLOCK`-cell block (its border nodes
        included), shape ``(ceil((ny − 1) / B), ceil((nx − 1) / B))``: the ray skips blocks it passes
        above."""
        ny, nx = self.heights.shape
        bny, bnx = -(-(ny - 1) // RAY_BLOCK), -(-(nx - 1) // RAY_BLOCK)
        out = np.empty((bny, bnx))
        for j in range(bny):
            for i in range(bnx):
                out[j, i] = self.heights[j * RAY_BLOCK:(j + 1) * RAY_BLOCK + 1,
                                         i * RAY_BLOCK:(i + 1) * RAY_BLOCK + 1].max()
        return out


def check_heights(heights: object, *, origin: tuple[float, float], cell: float, max_slope_deg: float,
                  file: str | None = None, field_name: str = "terrain") -> Terrain:
    """Validate a loaded height grid; :class:`WorldError` names the file and field on bad input (the
    array is field ``heights`` of ``file``; ``field_name`` prefixes the scalar settings)."""
    if not (math.isfinite(cell) and cell > 0):
        raise WorldError(f"cell must be a positive number of metres, found {cell!r}", file=file,
                         field=f"{field_name}.cell")
    if not (math.isfinite(max_slope_deg) and 0 < max_slope_deg < 90):
        raise WorldError(f"max_slope_deg must be between 0 and 90, found {max_slope_deg!r}", file=file,
                         field=f"{field_name}.max_slope_deg")
    arr = np.asarray(heights)
    if arr.ndim != 2 or min(arr.shape) < 2 or max(arr.shape) > MAX_NODES:
        raise WorldError(f"heights must be a 2-D grid of 2…{MAX_NODES} nodes per side, found shape "
                         f"{arr.shape}", file=file, field="heights")
    if not np.issubdtype(arr.dtype, np.floating) and not np.issubdtype(arr.dtype, np.integer):
        raise WorldError(f"heights must be numbers, found dtype {arr.dtype}", file=file,
                         field="heights")
    bad = ~np.isfinite(arr)
    if bad.any():
        j, i = (int(v) for v in np.argwhere(bad)[0])
        raise WorldError(f"heights must be finite, found {arr[j, i]} at row {j}, column {i} "
                         f"({int(bad.sum())} such nodes)", file=file, field="heights")
    return Terrain(origin=origin, cell=float(cell), heights=arr.astype(np.float64),
                   max_slope_deg=float(max_slope_deg))


# --- building from a mesh -------------------------------------------------------------------------


def rasterize(triangles: np.ndarray, origin: tuple[float, float], cell: float, shape: tuple[int, int]) -> \
        tuple[np.ndarray, int]:
    """Top surface of the upward facets of ``triangles`` (n, 3, 3) at the grid nodes: the highest facet
    over each node (NaN where none is). Returns heights ``(ny, nx)`` and the facet count used."""
    ny, nx = shape
    heights = np.full(shape, np.nan)
    cross = np.cross(triangles[:, 1] - triangles[:, 0], triangles[:, 2] - triangles[:, 0])
    up = cross[:, 2] > 1e-12 * np.maximum(1.0, np.linalg.norm(cross, axis=1))
    x0, y0 = origin
    for a, b, c in triangles[up]:
        lo = np.floor((np.minimum(np.minimum(a, b), c)[:2] - (x0, y0)) / cell - 1e-9).astype(int)
        hi = np.ceil((np.maximum(np.maximum(a, b), c)[:2] - (x0, y0)) / cell + 1e-9).astype(int)
        i0, j0 = max(lo[0], 0), max(lo[1], 0)
        i1, j1 = min(hi[0], nx - 1), min(hi[1], ny - 1)
        if i1 < i0 or j1 < j0:
            continue
        xs = x0 + cell * np.arange(i0, i1 + 1)
        ys = y0 + cell * np.arange(j0, j1 + 1)
        px, py = np.meshgrid(xs, ys)
        den = (b[1] - c[1]) * (a[0] - c[0]) + (c[0] - b[0]) * (a[1] - c[1])
        l1 = ((b[1] - c[1]) * (px - c[0]) + (c[0] - b[0]) * (py - c[1])) / den
        l2 = ((c[1] - a[1]) * (px - c[0]) + (a[0] - c[0]) * (py - c[1])) / den
        l3 = 1.0 - l1 - l2
        tol = -1e-9  # nodes on a shared edge belong to both facets: no cracks
        inside = (l1 >= tol) & (l2 >= tol) & (l3 >= tol)
        z = l1 * a[2] + l2 * b[2] + l3 * c[2]
        sub = heights[j0:j1 + 1, i0:i1 + 1]
        sub[inside] = np.fmax(sub[inside], z[inside])
    return heights, int(up.sum())


def ground_level(triangles: np.ndarray) -> float:
    """Height of the largest horizontal upward area of the mesh (the ground the scene stands on)."""
    cross = np.cross(triangles[:, 1] - triangles[:, 0], triangles[:, 2] - triangles[:, 0])
    norm = np.linalg.norm(cross, axis=1)
    flat = cross[:, 2] > 0.999 * np.maximum(norm, 1e-300)
    if not flat.any():
        return 0.0
    z = np.round(triangles[flat, :, 2].mean(axis=1), 3)
    area = 0.5 * norm[flat]
    levels, inverse = np.unique(z, return_inverse=True)
    best = int(np.argmax(np.bincount(inverse, weights=area)))
    exact = triangles[flat, :, 2].mean(axis=1)[inverse == best]
    return float(np.average(exact, weights=area[inverse == best]))


def terrain_from_mesh(triangles: np.ndarray, *, cell: float = CELL, max_slope_deg: float = MAX_SLOPE_DEG,
                      bounds: tuple[float, float, float, float] | None = None) -> tuple[Terrain, float,
                                                                                        list[str]]:
    """Height field of a scene mesh (world metres). The ground (largest horizontal area) becomes
    z = 0. Returns the terrain, the ground height that was subtracted, and warnings."""
    warnings: list[str] = []
    xy = triangles[:, :, :2].reshape(-1, 2)
    x0, y0, x1, y1 = bounds or (float(xy[:, 0].min()), float(xy[:, 1].min()), float(xy[:, 0].max()),
                                float(xy[:, 1].max()))
    x0, y0 = round(x0, 6) + 0.0, round(y0, 6) + 0.0  # the STL's float noise (1e-12) is not geometry
    nx = int(math.ceil((x1 - x0) / cell - 1e-9)) + 1
    ny = int(math.ceil((y1 - y0) / cell - 1e-9)) + 1
    if max(nx, ny) > MAX_NODES:
        raise WorldError(f"terrain grid of {nx} × {ny} nodes at {cell:g} m exceeds {MAX_NODES} per side; "
                         "use a coarser cell", field="terrain.cell")
    heights, used = rasterize(triangles, (x0, y0), cell, (ny, nx))
    base = ground_level(triangles)
    missing = np.isnan(heights)
    if missing.any():
        warnings.append(f"{int(missing.sum())} terrain node(s) under no upward facet are at the mesh's "
                        "floor z = 0")
        heights[missing] = 0.0
    heights = heights - base + 0.0
    # the STL's float32 vertices scatter the ground by ~2e-5 m: that is the floor, exactly level
    heights[np.abs(heights) < GROUND_SNAP] = 0.0
    cross = np.cross(triangles[:, 1] - triangles[:, 0], triangles[:, 2] - triangles[:, 0])
    down = cross[:, 2] < -1e-3 * np.linalg.norm(cross, axis=1)
    high = triangles[:, :, 2].min(axis=1) > base + 0.005
    if (down & high).any():
        warnings.append(f"{int((down & high).sum())} downward facet(s) above the ground (overhang "
                        "undersides): the height field keeps the top surface, the space below is solid")
    terrain = Terrain(origin=(x0, y0), cell=cell, heights=heights, max_slope_deg=max_slope_deg)
    steep = terrain.slopes_deg() > max_slope_deg
    warnings.append(f"terrain: {used} upward facets sampled on a {nx} × {ny} grid ({cell:g} m); ground "
                    f"at z = {base:g} m in the mesh is z = 0; {100 * steep.mean():.1f} % of the cells "
                    f"are steeper than {max_slope_deg:g}° (walls from below, drops from above)")
    return terrain, base, warnings


# --- kernels (numba; the terrain block starts at cfg[C_SIZE]) -------------------------------------


@njit(cache=True)
def has_terrain(cfg: np.ndarray) -> bool:
    return cfg.shape[0] > C_SIZE


@njit(cache=True)
def sample(cfg: np.ndarray, x: float, y: float) -> tuple[float, float, float]:
    """Bilinear height and its gradient (dz/dx, dz/dy) at (x, y); clamped to the grid."""
    b = C_SIZE
    cell = cfg[b + T_CELL]
    nx, ny = int(cfg[b + T_NX]), int(cfg[b + T_NY])
    fx = min(max((x - cfg[b + T_X0]) / cell, 0.0), nx - 1.0)
    fy = min(max((y - cfg[b + T_Y0]) / cell, 0.0), ny - 1.0)
    i = min(int(fx), nx - 2)
    j = min(int(fy), ny - 2)
    tx, ty = fx - i, fy - j
    k = b + T_HEAD + j * nx + i
    h00, h10, h01, h11 = cfg[k], cfg[k + 1], cfg[k + nx], cfg[k + nx + 1]
    h = (h00 * (1.0 - tx) + h10 * tx) * (1.0 - ty) + (h01 * (1.0 - tx) + h11 * tx) * ty
    gx = ((h10 - h00) * (1.0 - ty) + (h11 - h01) * ty) / cell
    gy = ((h01 - h00) * (1.0 - tx) + (h11 - h10) * tx) / cell
    return h, gx, gy


@njit(cache=True)
def support(cfg: np.ndarray, x: float, y: float, c: float, s: float, wdrop: float) -> tuple[
        float, float, float]:
    """The body plane on its three contacts at centre (x, y), heading (c, s): centre height z and the
    slopes along forward (a) and left (b). A contact more than ``wdrop`` below the tangent plane at
    the centre hangs and is taken on that plane (it does not tilt the body)."""
    h, gx, gy = sample(cfg, x, y)
    # left wheel (0, +w), right wheel (0, −w), caster (+f, 0) in body (forward, left)
    lx, ly = -s * _WHEEL_HALF, c * _WHEEL_HALF
    hl = sample(cfg, x + lx, y + ly)[0]
    el = h + gx * lx + gy * ly
    hl = el if hl < el - wdrop else hl
    hr = sample(cfg, x - lx, y - ly)[0]
    er = h - gx * lx - gy * ly
    hr = er if hr < er - wdrop else hr
    cx, cy = c * _CASTER, s * _CASTER
    hc = sample(cfg, x + cx, y + cy)[0]
    ec = h + gx * cx + gy * cy
    hc = ec if hc < ec - wdrop else hc
    z = 0.5 * (hl + hr)
    return z, (hc - z) / _CASTER, (hl - hr) / (2.0 * _WHEEL_HALF)


@njit(cache=True)
def terrain_frame(cfg: np.ndarray, x: float, y: float, c: float, s: float, wdrop: float,
                  out: np.ndarray) -> None:
    """The 3-D pose on the terrain into ``out`` (4, 3): position, forward, left, up (as
    :func:`sim.kinematics.frame`)."""
    z, a, b = support(cfg, x, y, c, s, wdrop)
    dzdx, dzdy = a * c - b * s, a * s + b * c
    inv = 1.0 / math.sqrt(1.0 + dzdx * dzdx + dzdy * dzdy)
    nx, ny, nz = -dzdx * inv, -dzdy * inv, inv
    fi = 1.0 / math.sqrt(1.0 + a * a)
    fx, fy, fz = c * fi, s * fi, a * fi
    out[0, 0], out[0, 1], out[0, 2] = x, y, z
    out[1, 0], out[1, 1], out[1, 2] = fx, fy, fz
    out[2, 0], out[2, 1], out[2, 2] = ny * fz - nz * fy, nz * fx - nx * fz, nx * fy - ny * fx
    out[3, 0], out[3, 1], out[3, 2] = nx, ny, nz


@njit(cache=True)
def depth(cfg: np.ndarray, pose: np.ndarray, x: float, y: float) -> float:
    """How far the ground at (x, y) lies below the body plane of ``pose`` (a cliff sensor's drop)."""
    n = pose[3]
    plane = pose[0, 2] - (n[0] * (x - pose[0, 0]) + n[1] * (y - pose[0, 1])) / n[2]
    return plane - sample(cfg, x, y)[0]


@njit(cache=True)
def travel_factor(cfg: np.ndarray, x: float, y: float, c: float, s: float) -> float:
    """Horizontal share of a distance driven along the ground at (x, y) heading (c, s)."""
    _h, gx, gy = sample(cfg, x, y)
    q = gx * c + gy * s
    return 1.0 / math.sqrt(1.0 + q * q)


@njit(cache=True)
def wheel_grip(cfg: np.ndarray, x: float, y: float, h: float, sl: float, sr: float) -> tuple[float, float]:
    """The travels ``sl``, ``sr`` (m) of the left and right drive wheels of a robot at centre (x, y),
    heading ``h``, that their ground lets them drive: a wheel whose ground rises along its direction of
    travel more steeply than the traction limit (:data:`MAX_SLOPE_DEG`) spins in place (travel 0), as a
    wheel over a drop does (sim.engine), and the robot pivots about it; down or across such ground it
    drives freely."""
    c, s = math.cos(h), math.sin(h)
    lx, ly = -s * _WHEEL_HALF, c * _WHEEL_HALF
    t = cfg[C_SIZE + T_TAN]
    _hl, gxl, gyl = sample(cfg, x + lx, y + ly)
    rise = gxl * c + gyl * s  # grade of the ground under the wheel along the heading
    if (rise if sl >= 0.0 else -rise) > t:
        sl = 0.0
    _hr, gxr, gyr = sample(cfg, x - lx, y - ly)
    rise = gxr * c + gyr * s
    if (rise if sr >= 0.0 else -rise) > t:
        sr = 0.0
    return sl, sr


@njit(cache=True)
def over_drop(cfg: np.ndarray, x: float, y: float) -> bool:
    """Ground at (x, y) steeper than :data:`DROP_SLOPE_DEG`: the face of a drop (the centre of mass
    there falls)."""
    _h, gx, gy = sample(cfg, x, y)
    t = cfg[C_SIZE + T_DROP]
    return gx * gx + gy * gy > t * t


@njit(cache=True)
def _rim_hit(cfg: np.ndarray, px: float, py: float, reach: float, k: int, zc: float, gxc: float,
             gyc: float) -> bool:
    """Rim point ``k`` at ``reach`` from the centre (px, py) touches a wall: the ground there rises
    outward (along the rim point's direction) more steeply than the limit and is higher than the body's
    ground clearance above the body plane (height ``zc`` at the centre, gradient (gxc, gyc), see
    :func:`body_plane`) — where the bumper's lower edge meets it. A drop seen from above is steep too,
    but lies below the plane. Only ground rising outward is a face the rim runs into: steep ground
    falling away outward that lies above the plane is ground the body stands over where the terrain
    bends up under it (the foot of a slope behind a robot that has driven onto it), and steep ground
    running obliquely past the rim rises less than the limit in the rim's direction — a support and a
    flank the rim slides along, not walls. Both blocked every move of robots that then froze
    (cybersim-terrain-thesis seeds 3 and 33)."""
    b = C_SIZE
    ux, uy = _RIM_C[k], _RIM_S[k]
    h, gx, gy = sample(cfg, px + reach * ux, py + reach * uy)
    return gx * ux + gy * uy > cfg[b + T_TAN] and h - zc - reach * (gxc * ux + gyc * uy) > cfg[b + T_CLEAR]


@njit(cache=True)
def near_steep(cfg: np.ndarray, px: float, py: float, reach: float) -> bool:
    """Some cell within ``reach`` of (px, py) (its bounding square) may be steeper than the limit
    (:meth:`Terrain.block_steep`); False means no wall, drop or bumper contact there."""
    b = C_SIZE
    cell = cfg[b + T_CELL]
    nx, ny = int(cfg[b + T_NX]), int(cfg[b + T_NY])
    bnx, bny = int(cfg[b + T_BNX]), int(cfg[b + T_BNY])
    base = b + T_HEAD + nx * ny + bnx * bny
    i0 = min(max(int((px - reach - cfg[b + T_X0]) / cell) - 1, 0), nx - 2) // RAY_BLOCK
    i1 = min(max(int((px + reach - cfg[b + T_X0]) / cell) + 1, 0), nx - 2) // RAY_BLOCK
    j0 = min(max(int((py - reach - cfg[b + T_Y0]) / cell) - 1, 0), ny - 2) // RAY_BLOCK
    j1 = min(max(int((py + reach - cfg[b + T_Y0]) / cell) + 1, 0), ny - 2) // RAY_BLOCK
    for j in range(j0, j1 + 1):
        for i in range(i0, i1 + 1):
            if cfg[base + j * bnx + i] > 0.0:
                return True
    return False


@njit(cache=True)
def body_plane(cfg: np.ndarray, px: float, py: float, c: float, s: float) -> tuple[float, float, float]:
    """The body plane of :func:`support` (the pose's: contacts hanging more than ``wheel_drop_depth``
    do not tilt it) as centre height and world gradient (dz/dx, dz/dy)."""
    z, a, b = support(cfg, px, py, c, s, cfg[C_WDROP])
    return z, a * c - b * s, a * s + b * c


@njit(cache=True)
def rim_contacts(cfg: np.ndarray, px: float, py: float, reach: float, zc: float, gxc: float,
               gyc: float) -> tuple[int, float, float]:
    """Rim points at ``reach`` from (px, py) touching a wall with the body plane of height ``zc`` at
    (px, py) and gradient (gxc, gyc): their number and the sum of their directions."""
    count, sx, sy = 0, 0.0, 0.0
    if not near_steep(cfg, px, py, reach):
        return count, sx, sy
    for k in range(RIM_POINTS):
        if _rim_hit(cfg, px, py, reach, k, zc, gxc, gyc):
            count += 1
            sx += _RIM_C[k]
            sy += _RIM_S[k]
    return count, sx, sy


@njit(cache=True)
def resolve_terrain(cfg: np.ndarray, x0: float, y0: float, x1: float, y1: float, c: float, s: float,
                    contact: bool, approach: float, nx: float, ny: float) -> tuple[bool, float, float, float,
                                                                                  float, float]:
    """Stop a sub-step's move (x0, y0) → (x1, y1), heading (c, s) (already resolved against the
    segments) at walls, sliding along them; the same tuple as :func:`sim.contacts.resolve_xy`.

    The rim is tested with the body plane the robot stands in at the start of the move, carried along
    with it: what blocks is ground rising above the body clearance relative to its current support.
    (With the plane of each tested position, a caster re-landing a millimetre on — the plane tilting
    by 2° — made ground the rim had been clear of a wall, and froze the robot: cybersim-terrain-thesis
    seed 27.)"""
    if over_drop(cfg, x1, y1):  # the centre of mass goes over a drop: nothing holds the body (it falls)
        return contact, approach, nx, ny, x1, y1
    if not near_steep(cfg, x1, y1, BODY_RADIUS + CONTACT_SLOP):
        return contact, approach, nx, ny, x1, y1
    z0, gx0, gy0 = body_plane(cfg, x0, y0, c, s)
    mx, my = x1 - x0, y1 - y0
    dz1 = gx0 * mx + gy0 * my  # the plane's height at the end of the move, relative to its start
    count, sx, sy = rim_contacts(cfg, x1, y1, BODY_RADIUS, z0 + dz1, gx0, gy0)
    if count == 0:
        near = rim_contacts(cfg, x1, y1, BODY_RADIUS + CONTACT_SLOP, z0 + dz1, gx0, gy0)[0]
        return contact or near > 0, approach, nx, ny, x1, y1
    norm = math.sqrt(sx * sx + sy * sy)
    if norm < 1e-9:  # contacts all round: push back against the motion
        mnorm = math.sqrt(mx * mx + my * my)
        if mnorm < 1e-15:
            return True, approach, nx, ny, x1, y1
        tnx, tny = -mx / mnorm, -my / mnorm
    else:
        tnx, tny = -sx / norm, -sy / norm
    along = mx * tnx + my * tny
    if along >= 0.0:  # moving away from it
        return True, approach, nx, ny, x1, y1
    # the last free fraction of the move (bisection: 1/256 of a sub-step)
    lo, hi = 0.0, 1.0
    for _ in range(8):
        mid = 0.5 * (lo + hi)
        if rim_contacts(cfg, x0 + mid * mx, y0 + mid * my, BODY_RADIUS, z0 + mid * dz1, gx0, gy0)[0] > 0:
            hi = mid
        else:
            lo = mid
    px, py = x0 + lo * mx, y0 + lo * my
    # slide the rest along the contact
    rx, ry = (1.0 - lo) * mx, (1.0 - lo) * my
    rn = rx * tnx + ry * tny
    qx, qy = px + rx - rn * tnx, py + ry - rn * tny
    # from a free position the slide must stay free; a body already touching at the start (lo = 0: it
    # got there on ground that bends under it, or turning) slides along the contact, its motion into it
    # removed. Requiring it to come free at once froze robots backing along rising ground beside them
    # (cybersim-terrain-thesis seeds 19, 22)
    zp = z0 + gx0 * (px - x0) + gy0 * (py - y0)
    zq = z0 + gx0 * (qx - x0) + gy0 * (qy - y0)
    if lo == 0.0 and rim_contacts(cfg, px, py, BODY_RADIUS, zp, gx0, gy0)[0] > 0 or \
            rim_contacts(cfg, qx, qy, BODY_RADIUS, zq, gx0, gy0)[0] == 0:
        px, py = qx, qy
    if -along > approach:
        approach, nx, ny = -along, tnx, tny
    return True, approach, nx, ny, px, py


@njit(cache=True)
def bumps(cfg: np.ndarray, px: float, py: float, c: float, s: float, both_cone: float) -> tuple[bool, bool]:
    """Bumpers pressed by steep rising ground touching the front half of the body: within
    ``CONTACT_SLOP`` of the rim, or touching it if the body moved that much forward — the test
    :func:`resolve_terrain` blocks a forward move with, so that a robot held by the ground ahead feels it
    (the rim points of the two tests sample different cells, and a wall classed by its cell's gradient
    blocked a robot whose bumpers stayed open: cybersim-terrain-thesis seed 18 drove at it for 70 s)."""
    left, right = False, False
    reach = BODY_RADIUS + CONTACT_SLOP
    if not near_steep(cfg, px, py, reach):
        return left, right
    zc, gxc, gyc = body_plane(cfg, px, py, c, s)
    qx, qy = px + CONTACT_SLOP * c, py + CONTACT_SLOP * s
    zq = zc + CONTACT_SLOP * (gxc * c + gyc * s)
    for k in range(RIM_POINTS):
        ux, uy = _RIM_C[k], _RIM_S[k]
        if (_rim_hit(cfg, px, py, reach, k, zc, gxc, gyc)
                or _rim_hit(cfg, qx, qy, BODY_RADIUS, k, zq, gxc, gyc)):
            beta = math.atan2(-s * ux + c * uy, c * ux + s * uy)
            if abs(beta) <= both_cone:
                left, right = True, True
            elif abs(beta) <= 0.5 * math.pi:
                if beta > 0:
                    left = True
                else:
                    right = True
    return left, right


@njit(cache=True)
def ray(cfg: np.ndarray, pose: np.ndarray, max_range: float) -> float:
    """Distance along the wall IR ray (mount 4 cm left of the centre at the sensor height above the
    body plane, 45° forward-right in that plane) to where it meets the ground, or ``inf``."""
    b = C_SIZE
    hs = cfg[b + T_SENSOR]
    ox = pose[0, 0] + 0.04 * pose[2, 0] + hs * pose[3, 0]
    oy = pose[0, 1] + 0.04 * pose[2, 1] + hs * pose[3, 1]
    oz = pose[0, 2] + 0.04 * pose[2, 2] + hs * pose[3, 2]
    r = 0.7071067811865476
    dx = (pose[1, 0] - pose[2, 0]) * r
    dy = (pose[1, 1] - pose[2, 1]) * r
    dz = (pose[1, 2] - pose[2, 2]) * r
    nx, ny = int(cfg[b + T_NX]), int(cfg[b + T_NY])
    bnx = int(cfg[b + T_BNX])
    blocks = b + T_HEAD + nx * ny
    step = cfg[b + T_CELL]  # one cell per step; the crossing is interpolated linearly below
    prev = oz - sample(cfg, ox, oy)[0]
    t = 0.0
    t_prev, skipped = 0.0, False
    while t < max_range:
        t_prev = t
        t += step
        px, py, pz = ox + t * dx, oy + t * dy, oz + t * dz
        # a sample above the highest node of its cell's block (a bilinear value can round an ulp above
        # its nodes: 1e-9 m margin) has a positive gap: it is not taken. The samples stay where the
        # march without skips puts them, so the result is the same bit for bit
        bi, bj = _block_of(cfg, px, py)
        if bi >= 0 and pz > cfg[blocks + bj * bnx + bi] + 1e-9:
            skipped = True
            continue
        gap = pz - sample(cfg, px, py)[0]
        if gap <= 0.0:
            if skipped:  # the previous sample's gap, as the march without skips computed it
                prev = oz + t_prev * dz - sample(cfg, ox + t_prev * dx, oy + t_prev * dy)[0]
            hit = t - step * gap / (gap - prev) if prev > 0.0 else t
            return hit if hit <= max_range else math.inf
        prev, skipped = gap, False
    return math.inf


@njit(cache=True)
def _block_of(cfg: np.ndarray, x: float, y: float) -> tuple[int, int]:
    """The block of the cell :func:`sample` interpolates in at (x, y), or (−1, −1) off the grid (where
    sample() clamps)."""
    b = C_SIZE
    cell = cfg[b + T_CELL]
    nx, ny = int(cfg[b + T_NX]), int(cfg[b + T_NY])
    fx = (x - cfg[b + T_X0]) / cell
    fy = (y - cfg[b + T_Y0]) / cell
    if not (0.0 <= fx < nx - 1.0 and 0.0 <= fy < ny - 1.0):
        return -1, -1
    return int(fx) // RAY_BLOCK, int(fy) // RAY_BLOCK


@njit(cache=True)
def tilt_sin2(cfg: np.ndarray, x: float, y: float, c: float, s: float, wdrop: float) -> float:
    """sin² of the body's tilt on the terrain at (x, y), heading (c, s)."""
    _z, a, b = support(cfg, x, y, c, s, wdrop)
    g2 = a * a + b * b  # |∇z|², the same in body and world axes
    return g2 / (1.0 + g2)


@njit(cache=True)
def on_hill(cfg: np.ndarray, x: float, y: float, c: float, s: float, wdrop: float) -> bool:
    """The referee's hill: ground tilted at least :data:`HILL_TILT_DEG` under the body."""
    return tilt_sin2(cfg, x, y, c, s, wdrop) >= cfg[C_SIZE + T_HILL]
