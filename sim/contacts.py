"""Body contacts against obstacle segments, and the wall IR ray cast (numba kernels).

The body is a disc of radius 0.165 m in the plane of its surface. After each sub-step the disc is
projected out of every ``COLLIDE`` segment along the contact normal (closest point to centre), which
also removes the velocity component into the obstacle, so the robot slides along walls. A contact
that was not there the step before counts as a **collision**; its approach speed ``v_n`` (normal
component of the robot's velocity) is stopped over ``contact_decel_time`` seconds, which the
accelerometer shows as ``v_n / contact_decel_time`` along the normal for that long (thesis 4.3: at
100 mm/s drive speed, the 50 mm/s "Test for Hill" collision reads as tilt).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from sim.robot import BODY_RADIUS
from sim.scene import ONE_SIDED
from sim.spatial import G_HEAD, G_NX, G_NY, G_START, GUARD, disc_slot, near_parallel, ray_cells

#: distance within which a contact persists, m
CONTACT_SLOP = 0.001
#: a bumper is pressed only by a real contact (the body was pushed out to exactly its radius), so a
#: bump always comes with the collision's deceleration (thesis 4.3)
BUMP_SLOP = 1e-6


@njit(cache=True)
def closest(px: float, py: float, seg: np.ndarray) -> tuple[float, float, float]:
    """Closest point (cx, cy) of segment row ``seg`` to (px, py), and the distance."""
    ax, ay, dx, dy = seg[1], seg[2], seg[8], seg[9]
    t = ((px - ax) * dx + (py - ay) * dy) * seg[10]
    t = min(1.0, max(0.0, t))
    cx, cy = ax + t * dx, ay + t * dy
    return cx, cy, math.hypot(px - cx, py - cy)


@njit(cache=True, inline="always")
def closest_k(px: float, py: float, segs: np.ndarray, k: int) -> tuple[float, float, float]:
    """:func:`closest` for row ``k`` of ``segs``, indexed in place (a row view costs reference counting)."""
    ax, ay, dx, dy = segs[k, 1], segs[k, 2], segs[k, 8], segs[k, 9]
    t = ((px - ax) * dx + (py - ay) * dy) * segs[k, 10]
    t = min(1.0, max(0.0, t))
    cx, cy = ax + t * dx, ay + t * dy
    return cx, cy, math.hypot(px - cx, py - cy)


@njit(cache=True)
def resolve(state_xy: np.ndarray, segs: np.ndarray, lo: int, hi: int, mx: float, my: float,
            index: np.ndarray, g: int) -> tuple[bool, float, float, float]:
    """Push the disc at ``state_xy`` (2,) out of the segments ``lo:hi`` (all ``COLLIDE``); a second
    pass when the first pushed (corners). See :func:`resolve_xy`.

    :param mx: the sub-step's motion vector (before resolution), to get the approach speed.
    :returns: (in contact, approach distance along the deepest normal, normal x, normal y).
    """
    contact, best, nbx, nby, px, py = resolve_xy(state_xy[0], state_xy[1], segs, lo, hi, mx, my, index, g)
    state_xy[0], state_xy[1] = px, py
    return contact, best, nbx, nby


@njit(cache=True, inline="always")
def resolve_xy(px: float, py: float, segs: np.ndarray, lo: int, hi: int, mx: float, my: float,
               index: np.ndarray, g: int) -> tuple[bool, float, float, float, float, float]:
    """:func:`resolve` on the scalar centre (``px``, ``py``), without an array (no allocation per
    sub-step); also returns the resolved centre. ``index``, ``g``: the spatial index and grid of
    ``segs[lo:hi]`` (:mod:`sim.spatial`; the same result as visiting every row)."""
    a, b, listed = disc_slot(index, g, px, py, BODY_RADIUS + CONTACT_SLOP)
    if listed:
        contact, best, nbx, nby, qx, qy, kept = _push_out(px, py, segs, a, b, True, index, mx, my)
        if kept:
            return contact, best, nbx, nby, qx, qy
    contact, best, nbx, nby, qx, qy, kept = _push_out(px, py, segs, lo, hi, False, index, mx, my)
    return contact, best, nbx, nby, qx, qy


@njit(cache=True, inline="always")
def _push_out(px: float, py: float, segs: np.ndarray, a: int, b: int, listed: bool, index: np.ndarray,
              mx: float, my: float) -> tuple[bool, float, float, float, float, float, bool]:
    """The push-out of :func:`resolve_xy` over rows ``a:b`` (or the rows listed at ``index[a:b]``);
    the last value is False when a listed pass moved the centre more than ``GUARD`` (the cell's list
    may then miss a segment: the caller starts again over every row)."""
    contact = False
    best, nbx, nby = 0.0, 0.0, 0.0
    reach = BODY_RADIUS + CONTACT_SLOP
    x0, y0 = px, py
    for _ in range(2):
        pushed = False
        for j in range(a, b):
            k = int(index[j]) if listed else j
            # cheap rejection by the segment's bounding box
            if (px + reach < segs[k, 11] or px - reach > segs[k, 12] or py + reach < segs[k, 13]
                    or py - reach > segs[k, 14]):
                continue
            cx, cy, d = closest_k(px, py, segs, k)
            if d < reach:
                contact = True
            if d < BODY_RADIUS:
                if d > 1e-12:
                    nx, ny = (px - cx) / d, (py - cy) / d
                else:  # centre on the segment: push along the segment's left normal
                    ln = math.hypot(segs[k, 8], segs[k, 9])
                    nx, ny = -segs[k, 9] / ln, segs[k, 8] / ln
                px = cx + nx * BODY_RADIUS
                py = cy + ny * BODY_RADIUS
                if listed and (abs(px - x0) > GUARD or abs(py - y0) > GUARD):
                    return contact, best, nbx, nby, px, py, False
                pushed = True
                approach = -(mx * nx + my * ny)
                if approach > best:
                    best, nbx, nby = approach, nx, ny
        if not pushed:
            break
    return contact, best, nbx, nby, px, py, True


@njit(cache=True)
def clear_of(px: float, py: float, segs: np.ndarray, lo: int, hi: int, index: np.ndarray, g: int) -> bool:
    """Whether the body disc at (px, py) overlaps none of the ``COLLIDE`` segments ``lo:hi`` (a
    contact exactly at the radius, as :func:`resolve_xy` leaves it, counts as clear)."""
    a, b, listed = disc_slot(index, g, px, py, BODY_RADIUS)
    for j in range(a, b):
        k = int(index[j]) if listed else j
        if (px + BODY_RADIUS < segs[k, 11] or px - BODY_RADIUS > segs[k, 12] or py + BODY_RADIUS < segs[k, 13]
                or py - BODY_RADIUS > segs[k, 14]):
            continue
        if closest_k(px, py, segs, k)[2] < BODY_RADIUS - 1e-9:
            return False
    return True


#: bounding-box culling margin of the ray cast, m, and the smallest |d × e| it is applied to: a hit
#: needs the computed t ∈ [0, L] and s ∈ [0, 1]; for |d × e| ≥ RAY_CULL_DEN their rounding error
#: (≈ 4 ε |w| |e| / |d × e|) is far below the margin for any world under a kilometre, so a segment
#: whose box is more than the margin away from the box of the ray's remaining reach cannot be hit
RAY_CULL_MARGIN = 1e-3
RAY_CULL_DEN = 1e-6


@njit(cache=True, inline="always")
def ray_cast(ox: float, oy: float, dx: float, dy: float, segs: np.ndarray, lo: int, hi: int,
             max_range: float, index: np.ndarray, g: int) -> float:
    """Distance along the unit ray (o, d) to the nearest segment of ``lo:hi`` (all ``IR``), or ``inf``.
    Walks the cells of grid ``g`` of the spatial index the ray crosses (:mod:`sim.spatial`), the
    same result as :func:`ray_scan` over every row; a ray nearly parallel to a segment scans."""
    if hi <= lo:
        return math.inf
    if index[1 + g * G_HEAD + G_NX] == 0 or near_parallel(index, g, dx, dy):  # no grid, or parallel
        return ray_scan(ox, oy, dx, dy, segs, lo, hi, max_range)
    t0, t1, i, j, si, sj, tx, ty, ddx, ddy = ray_cells(index, g, ox, oy, dx, dy, max_range)
    best = math.inf
    if t0 > t1:
        return best  # the ray misses the grid, which covers every segment's box with a margin
    h = 1 + g * G_HEAD
    nx, ny = int(index[h + G_NX]), int(index[h + G_NY])
    starts = int(index[h + G_START])
    while True:
        c = starts + j * nx + i
        for q in range(int(index[c]), int(index[c + 1])):
            t = _ray_hit(ox, oy, dx, dy, segs, int(index[q]), max_range)
            if t < best:
                best = t
        t_exit = min(tx, ty)
        # every hit nearer than best lies in a cell crossed so far; past the ray's end nothing counts
        if best < t_exit or t_exit >= t1:
            return best
        if tx < ty:
            i += si
            tx += ddx
            if i < 0 or i >= nx:
                return best
        else:
            j += sj
            ty += ddy
            if j < 0 or j >= ny:
                return best


@njit(cache=True, inline="always")
def _ray_hit(ox: float, oy: float, dx: float, dy: float, segs: np.ndarray, k: int, max_range: float) -> float:
    """The ray's distance to row ``k`` (the tests of :func:`ray_scan`), or ``inf``."""
    if segs[k, 5] >= ONE_SIDED and dx * segs[k, 6] + dy * segs[k, 7] >= 0:
        return math.inf
    ex, ey = segs[k, 8], segs[k, 9]
    den = dx * ey - dy * ex
    if abs(den) < 1e-12:
        return math.inf
    wx, wy = segs[k, 1] - ox, segs[k, 2] - oy
    t = (wx * ey - wy * ex) / den
    if t < 0.0 or t > max_range:
        return math.inf
    s = (wx * dy - wy * dx) / den
    if 0.0 <= s <= 1.0:
        return t
    return math.inf


@njit(cache=True)
def ray_scan(ox: float, oy: float, dx: float, dy: float, segs: np.ndarray, lo: int, hi: int,
             max_range: float) -> float:
    """:func:`ray_cast` visiting every row of ``lo:hi`` (each culled by its bounding box)."""
    best = math.inf
    # box of the ray's reach min(best, max_range), widened by the margin; shrinks with each hit
    reach = max_range
    bx0, bx1 = min(ox, ox + dx * reach) - RAY_CULL_MARGIN, max(ox, ox + dx * reach) + RAY_CULL_MARGIN
    by0, by1 = min(oy, oy + dy * reach) - RAY_CULL_MARGIN, max(oy, oy + dy * reach) + RAY_CULL_MARGIN
    for k in range(lo, hi):
        ex, ey = segs[k, 8], segs[k, 9]
        den = dx * ey - dy * ex
        if (segs[k, 12] < bx0 or segs[k, 11] > bx1 or segs[k, 14] < by0 or segs[k, 13] > by1) \
                and abs(den) >= RAY_CULL_DEN:
            continue  # out of reach (see RAY_CULL_MARGIN): t ≥ best, t > max_range or s ∉ [0, 1]
        # every test is a pure skip, so their order does not matter
        if segs[k, 5] >= ONE_SIDED and dx * segs[k, 6] + dy * segs[k, 7] >= 0:
            continue
        if abs(den) < 1e-12:
            continue
        wx, wy = segs[k, 1] - ox, segs[k, 2] - oy
        t = (wx * ey - wy * ex) / den
        if t < 0.0 or t >= best or t > max_range:
            continue
        s = (wx * dy - wy * dx) / den
        if 0.0 <= s <= 1.0:
            best = t
            reach = t
            bx0, bx1 = min(ox, ox + dx * reach) - RAY_CULL_MARGIN, max(ox, ox + dx * reach) + RAY_CULL_MARGIN
            by0, by1 = min(oy, oy + dy * reach) - RAY_CULL_MARGIN, max(oy, oy + dy * reach) + RAY_CULL_MARGIN
    return best


@njit(cache=True, inline="always")
def touch_scan(px: float, py: float, c: float, s: float, segs: np.ndarray, lo: int, hi: int,
               both_cone: float, both_tan: float, behind_range: float, index: np.ndarray,
               g: int) -> tuple[bool, bool, bool]:
    """Bumpers from the contact directions (front half only; both within ``both_cone`` of straight
    ahead), and whether an obstacle is within ``behind_range`` of the rear half (thesis 4.4).
    Segments ``lo:hi`` are all ``COLLIDE``. ``both_tan``: tan(both_cone), or NaN (every direction
    then from its atan2)."""
    left = False
    right = False
    behind = False
    reach = BODY_RADIUS + max(BUMP_SLOP, behind_range)
    a, b, listed = disc_slot(index, g, px, py, reach)
    # the classification without atan2 where it is certain: relative margins (1e-9 on the cone's
    # tangent, 1e-6 from ±90°) far above atan2's and these products' rounding, and |fx| > 1e-100 (no
    # subnormal products); atan2 decides the rest, as it did every contact
    below, above = both_tan * (1.0 - 1e-9), both_tan * (1.0 + 1e-9)
    for j in range(a, b):
        k = int(index[j]) if listed else j
        if (px + reach < segs[k, 11] or px - reach > segs[k, 12] or py + reach < segs[k, 13]
                or py - reach > segs[k, 14]):
            continue
        cx, cy, d = closest_k(px, py, segs, k)
        if d > reach:
            continue
        rx, ry = cx - px, cy - py
        fx, fy = c * rx + s * ry, -s * rx + c * ry  # the contact in the body frame (x forward)
        ay = abs(fy)
        if fx < -1e-100 and -fx >= 1e-6 * ay:  # beyond 90° from forward
            if d < BODY_RADIUS + behind_range:
                behind = True
            continue
        if fx > 1e-100:
            if d >= BODY_RADIUS + BUMP_SLOP:
                if fx >= 1e-6 * ay:
                    continue  # within 90° of forward, too far for a bumper
            elif ay <= fx * below:  # within the cone
                left = True
                right = True
                continue
            elif ay >= fx * above and fx >= 1e-6 * ay:  # outside the cone, within 90°
                if fy > 0.0:
                    left = True
                else:
                    right = True
                continue
        beta = math.atan2(fy, fx)  # contact direction, CCW from forward
        if abs(beta) > 0.5 * math.pi:
            if d < BODY_RADIUS + behind_range:
                behind = True
        elif d < BODY_RADIUS + BUMP_SLOP:
            if abs(beta) <= both_cone:
                left = True
                right = True
            elif beta > 0:
                left = True
            else:
                right = True
    return left, right, behind
