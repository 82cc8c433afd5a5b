"""A uniform-grid spatial index over the scene's obstacle segments (issue 9, "Speed of the step").

Every body contact, bumper scan and floor-clearance test used to visit every segment of the robot's
surface (each rejected by its bounding box), and the wall IR ray every IR segment: ~80 segments per
test in NHC1, three to five tests per tick. The index is built once per scene (:func:`build_index`):
per surface and kind (bodies: ``COLLIDE`` rows, the ray: ``IR`` rows, :attr:`sim.scene.Scene.seg_bounds`)
a grid of :data:`CELL` cells over the segments' bounding boxes, each cell listing — in ascending row
order — every segment whose bounding box, widened by the grid's ``margin``, overlaps the cell.

Results are bit-identical to the full scans (tests/test_sim_reference.py):

* a disc test at centre p with reach r ≤ margin − :data:`GUARD` looks only at the cell of p: every
  segment the full scan would not reject by its box (box within r of p) is listed there, in the same
  order, so even the order-dependent push-out of :func:`sim.contacts.resolve_xy` is unchanged; when
  a push moves the centre more than :data:`GUARD` from p the test starts again as a full scan;
* the ray walks the cells it crosses (Amanatides & Woo) until the nearest hit so far is before the
  next cell; nearly parallel segments (``|d × e| <`` :data:`sim.contacts.RAY_CULL_DEN`, which the
  full scan never culls) make it a full scan.

Layout: one float64 array (integers stored exactly), so the kernels take one more argument:
``index[0]`` = number of grids, then :data:`G_HEAD` values per grid (``G_*``), then per grid the
``nx·ny + 1`` cell starts (absolute positions in ``index``), then the segment rows of the cells.
Grid ``g = 2·surface + kind`` (kind 0: bodies, 1: ray).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

#: cell side, m: a few body radii, so a cell lists only the walls near it
CELL = 0.25
#: cell side of the ray's grids, m (a 4 m ray crosses a few of them)
RAY_CELL = 0.5
#: fewer rows than this are scanned, not indexed. It was 48 while every kernel call paid reference
#: counting (generated worlds, ~40 floor rows, ran 9 % slower indexed); since the kernels borrow their
#: arrays (sim.borrow) the index wins there too: 539 → 459 ns per robot-tick in a batch of 64 generated
#: worlds (benchmarks/step_profile.py --generated)
MIN_ROWS = 8
#: widening of every listed box beyond the margin, m (far above the rounding of the cell arithmetic)
SLACK = 1e-6
#: how far a pushed body may move from the point its cell was looked up for, m
GUARD = 0.02
#: columns of a segment row (sim.scene): bounding box xmin, xmax, ymin, ymax
_XMIN, _XMAX, _YMIN, _YMAX = 11, 12, 13, 14
#: segment direction (end − start)
_EX, _EY = 8, 9

G_X0, G_Y0, G_INV, G_NX, G_NY, G_START, G_MARGIN, G_CELL, G_LO, G_HI, G_PAR, G_ANGLES, G_BINS = range(13)
G_HEAD = 13
#: bins of the nearly-parallel pre-test over the pseudo-angles [0, 2) (see :func:`near_parallel`)
PAR_BINS = 1024
#: the ray cast's nearly-parallel bound (sim.contacts.RAY_CULL_DEN), with room for |d| ≠ 1 by rounding
_PARALLEL = 1.01e-6
BODY, RAY = 0, 1


def _grid(segs: np.ndarray, rows: range, margin: float,
          cell: float) -> tuple[list[float], np.ndarray, np.ndarray]:
    """Header (start offsets still 0) and the cells of one grid (none below MIN_ROWS rows): per cell
    the end of its rows in ``listed`` (cell ``c``'s rows are ``listed[ends[c - 1]:ends[c]]``)."""
    empty = np.zeros(0, dtype=np.int64)
    if len(rows) < MIN_ROWS:
        return [0.0, 0.0, 1.0 / cell, 0, 0, 0, margin, cell, rows.start, rows.stop, 0.0, 0, 0], empty, empty
    box = segs[rows.start:rows.stop]
    x0 = float(box[:, _XMIN].min()) - margin
    y0 = float(box[:, _YMIN].min()) - margin
    nx = int(math.floor((float(box[:, _XMAX].max()) + margin - x0) / cell)) + 1
    ny = int(math.floor((float(box[:, _YMAX].max()) + margin - y0) / cell)) + 1
    # cells whose square overlaps the box widened by the margin and SLACK (against rounding in the
    # cell arithmetic: a superset only adds segments the exact tests reject)
    wide = margin + SLACK
    i0s = np.clip(np.floor((box[:, _XMIN] - wide - x0) / cell).astype(np.int64), 0, nx - 1)
    i1s = np.clip(np.floor((box[:, _XMAX] + wide - x0) / cell).astype(np.int64), 0, nx - 1)
    j0s = np.clip(np.floor((box[:, _YMIN] - wide - y0) / cell).astype(np.int64), 0, ny - 1)
    j1s = np.clip(np.floor((box[:, _YMAX] + wide - y0) / cell).astype(np.int64), 0, ny - 1)
    ends, listed = _fill_cells(rows.start, nx * ny, nx, i0s, i1s, j0s, j1s)
    return [x0, y0, 1.0 / cell, nx, ny, 0, margin, cell, rows.start, rows.stop, 0.0, 0, 0], ends, listed


@njit(cache=True)
def _fill_cells(first: int, cells: int, nx: int, i0s: np.ndarray, i1s: np.ndarray, j0s: np.ndarray,
                j1s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Every row ``first + k`` listed in each cell its box spans (``i0s[k]..i1s[k]`` by
    ``j0s[k]..j1s[k]``), in ascending row order: the cells' ends and rows as :func:`_grid` returns
    them (counted first, then filled: a Python list per cell made building NHC1's index take 3 ms,
    ~70 ns per tick of a one-robot mission)."""
    counts = np.zeros(cells, dtype=np.int64)
    for k in range(i0s.shape[0]):
        for j in range(j0s[k], j1s[k] + 1):
            for i in range(i0s[k], i1s[k] + 1):
                counts[j * nx + i] += 1
    ends = np.cumsum(counts)
    at = ends - counts
    listed = np.empty(ends[-1] if cells > 0 else 0, dtype=np.int64)
    for k in range(i0s.shape[0]):
        for j in range(j0s[k], j1s[k] + 1):
            for i in range(i0s[k], i1s[k] + 1):
                listed[at[j * nx + i]] = first + k
                at[j * nx + i] += 1
    return ends, listed


def _directions(segs: np.ndarray, rows: range) -> tuple[float, list[float]]:
    """The ray's nearly-parallel window (radians) and the sorted directions of ``rows`` in [0, π):
    a ray within the window of a segment's direction has ``|d × e| <`` RAY_CULL_DEN possibly."""
    if len(rows) == 0:
        return 0.0, []
    e = segs[rows.start:rows.stop, _EX:_EY + 1]
    shortest = float(np.hypot(e[:, 0], e[:, 1]).min())
    window = 2.0 if shortest <= _PARALLEL else math.asin(_PARALLEL / shortest) * 1.01 + 1e-12
    return window, sorted(pseudo_angle(x, y) for x, y in e.tolist())


def _parallel_bins(window: float, angles: list[float]) -> np.ndarray:
    """1 for every pseudo-angle bin some direction of ``angles`` is within ``window`` of (a superset:
    widened by half a bin and a margin far above rounding), else 0: a ray in a 0 bin is within the
    window of no segment, so :func:`near_parallel` answers False without the binary search."""
    width = 2.0 / PAR_BINS
    if window >= 1.0:
        return np.ones(PAR_BINS)
    return _near_bins(np.asarray(angles, dtype=np.float64), width, window + 0.5 * width + 1e-9)


@njit(cache=True)
def _near_bins(angles: np.ndarray, width: float, bound: float) -> np.ndarray:
    """Per bin, 1.0 when some angle's circular gap to the bin's centre is below ``bound`` (the
    (bins × angles) table of gaps in NumPy took 1.5 ms for NHC1's floor)."""
    out = np.zeros(PAR_BINS)
    for b in range(PAR_BINS):
        centre = (b + 0.5) * width
        for a in angles:
            gap = abs(a - centre)
            if min(gap, 2.0 - gap) < bound:
                out[b] = 1.0
                break
    return out


def build_index(segs: np.ndarray, bounds: np.ndarray, body_reach: float) -> np.ndarray:
    """The index of a compiled scene (``segments``, ``seg_bounds``); ``body_reach``: the largest reach
    of a disc test (body radius plus the longest slop or spurious-bump range)."""
    n_grids = 2 * bounds.shape[0]
    heads: list[list[float]] = []
    all_cells: list[tuple[np.ndarray, np.ndarray]] = []
    all_angles: list[list[float]] = []
    all_bins: list[np.ndarray] = []
    for s in range(bounds.shape[0]):
        lo, ir_lo, coll_hi, hi = (int(v) for v in bounds[s])
        for kind, rows, margin, cell in ((BODY, range(lo, coll_hi), body_reach + GUARD, CELL),
                                         (RAY, range(ir_lo, hi), 1e-3, RAY_CELL)):
            head, ends, listed = _grid(segs, rows, margin, cell)
            window, angles = _directions(segs, rows) if kind == RAY else (0.0, [])
            head[G_PAR] = window
            heads.append(head)
            all_cells.append((ends, listed))
            all_angles.append(angles)
            all_bins.append(_parallel_bins(window, angles) if kind == RAY and angles else np.zeros(0))
    # the layout of the module doc: counts, headers, angles and bins, cell starts, the cells' rows
    at = 1 + n_grids * G_HEAD
    for g, angles in enumerate(all_angles):
        heads[g][G_ANGLES] = float(at)
        at += len(angles)
        heads[g][G_BINS] = float(at)
        at += len(all_bins[g])
    item = at + sum(len(ends) + 1 for ends, _ in all_cells)  # where the first cell's rows go
    parts: list[np.ndarray] = [np.zeros(0)]  # the headers, once their cell starts are known
    for g, angles in enumerate(all_angles):
        parts += [np.asarray(angles, dtype=np.float64), all_bins[g]]
    for g, (ends, _) in enumerate(all_cells):
        heads[g][G_START] = float(at)
        parts.append(np.concatenate([[float(item)], item + ends.astype(np.float64)]))
        at += len(ends) + 1
        item += int(ends[-1]) if len(ends) else 0
    parts[0] = np.array([float(n_grids)] + [float(v) for head in heads for v in head])
    parts += [listed.astype(np.float64) for _, listed in all_cells]
    index = np.concatenate(parts)
    assert len(index) == item
    return index


@njit(cache=True, inline="always")
def disc_slot(index: np.ndarray, g: int, px: float, py: float, reach: float) -> tuple[int, int, bool]:
    """Where the rows a disc test at (px, py) with ``reach`` must visit are: ``(first, last, listed)``
    — positions in ``index`` holding row numbers when ``listed``, else the row range itself (the
    reach exceeds the grid's margin, or the grid is empty)."""
    h = 1 + g * G_HEAD
    nx, ny = int(index[h + G_NX]), int(index[h + G_NY])
    if reach + GUARD > index[h + G_MARGIN] or nx == 0:
        return int(index[h + G_LO]), int(index[h + G_HI]), False
    fi = (px - index[h + G_X0]) * index[h + G_INV]
    fj = (py - index[h + G_Y0]) * index[h + G_INV]
    if not (0.0 <= fi < nx and 0.0 <= fj < ny):
        return 0, 0, True  # farther than the margin from every segment's box
    c = int(index[h + G_START]) + int(fj) * nx + int(fi)
    return int(index[c]), int(index[c + 1]), True


@njit(cache=True, inline="always")
def pseudo_angle(x: float, y: float) -> float:
    """A monotone stand-in for the direction of (x, y) modulo π, in [0, 2), without trigonometry
    (the "diamond angle"): it changes at most as fast as the angle, so a window in radians is a
    window at least as wide here."""
    if y < 0.0 or (y == 0.0 and x < 0.0):
        x, y = -x, -y
    d = abs(x) + y
    if d == 0.0:
        return 0.0
    return y / d if x >= 0.0 else 2.0 - y / d


@njit(cache=True, inline="always")
def near_parallel(index: np.ndarray, g: int, dx: float, dy: float) -> bool:
    """Whether the ray direction (dx, dy) is within the nearly-parallel window of a segment of grid
    ``g`` (binary search over the sorted pseudo-angles)."""
    h = 1 + g * G_HEAD
    n = int(index[h + G_HI]) - int(index[h + G_LO])
    if n == 0:
        return False
    window = index[h + G_PAR]
    if window >= 1.0:
        return True
    phi = pseudo_angle(dx, dy)
    if index[int(index[h + G_BINS]) + min(PAR_BINS - 1, int(phi * (0.5 * PAR_BINS)))] == 0.0:
        return False  # no segment direction near this bin (the binary search would find none)
    a0 = int(index[h + G_ANGLES])
    lo, hi = 0, n
    while lo < hi:  # first direction ≥ phi
        mid = (lo + hi) // 2
        if index[a0 + mid] < phi:
            lo = mid + 1
        else:
            hi = mid
    for k in (lo - 1, lo):
        gap = abs(index[a0 + (k % n)] - phi)
        if min(gap, 2.0 - gap) < window:
            return True
    return False


@njit(cache=True, inline="always")
def ray_cells(index: np.ndarray, g: int, ox: float, oy: float, dx: float, dy: float,
              max_range: float) -> tuple[float, float, int, int, int, int, float, float, float, float]:
    """The start of a grid walk along the ray (Amanatides & Woo): ``t0, t1`` (the part of
    ``[0, max_range]`` inside the grid; t0 > t1 when it misses), start cell ``i, j``, steps
    ``si, sj``, the ``t`` of the next x and y cell border and the ``t`` per cell along x and y."""
    h = 1 + g * G_HEAD
    nx, ny = int(index[h + G_NX]), int(index[h + G_NY])
    cell, inv = index[h + G_CELL], index[h + G_INV]
    x0, y0 = index[h + G_X0], index[h + G_Y0]
    x1, y1 = x0 + nx * cell, y0 + ny * cell
    # one division per axis, then products: every value here only picks cells and their borders, whose
    # rounding (a few ulps, the same order as the divisions had) the grid's margin covers
    rx = 1.0 / dx if dx != 0.0 else 0.0
    ry = 1.0 / dy if dy != 0.0 else 0.0
    t0, t1 = 0.0, max_range
    if dx != 0.0:
        ta, tb = (x0 - ox) * rx, (x1 - ox) * rx
        t0, t1 = max(t0, min(ta, tb)), min(t1, max(ta, tb))
    elif not x0 <= ox <= x1:
        t1 = -1.0
    if dy != 0.0:
        ta, tb = (y0 - oy) * ry, (y1 - oy) * ry
        t0, t1 = max(t0, min(ta, tb)), min(t1, max(ta, tb))
    elif not y0 <= oy <= y1:
        t1 = -1.0
    px, py = ox + t0 * dx, oy + t0 * dy
    i = min(nx - 1, max(0, int(math.floor((px - x0) * inv))))
    j = min(ny - 1, max(0, int(math.floor((py - y0) * inv))))
    si = 1 if dx > 0.0 else -1
    sj = 1 if dy > 0.0 else -1
    if dx != 0.0:
        tx = (x0 + (i + (1 if dx > 0.0 else 0)) * cell - ox) * rx
        ddx = cell * abs(rx)
    else:
        tx, ddx = math.inf, math.inf
    if dy != 0.0:
        ty = (y0 + (j + (1 if dy > 0.0 else 0)) * cell - oy) * ry
        ddy = cell * abs(ry)
    else:
        ty, ddy = math.inf, math.inf
    return t0, t1, i, j, si, sj, tx, ty, ddx, ddy
