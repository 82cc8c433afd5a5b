"""The search grid of thesis 3.2.1: where the robot has been, and where obstacles are.

Frame and units (documented in ``docs/navigation.md``):

- coordinates are ``float`` **cell units relative to the start**: ``x`` along the start heading,
  ``y`` to its left, so a heading ``h`` (degrees, counter-clockwise from the start heading, the
  ``netAngle`` convention of SPEC §3) moves by ``(cos h, sin h)``;
- the robot starts at the exact centre of a ``cells`` × ``cells`` grid: cell index
  ``floor(c + cells / 2)`` along each axis (the start lies in the middle of the centre cell for an
  odd ``cells``);
- a coordinate whose index falls outside ``[0, cells)`` is **off the grid**: reads there count as
  ``-1`` (an obstacle: the edge of the map stops a ray like a wall), writes there are dropped.

Bit-exactness with the C port: only plain Python floats and :mod:`math` functions, in the order
written here; every float → index conversion is ``int()`` of a value already checked to be in
``[0, cells)`` (so truncation equals floor, and NaN/inf can never reach a cast). numpy only holds the
values (``int32``, the C ``int32_t`` array).
"""

from __future__ import annotations

import math

import numpy as np

OBSTACLE = -1
"""Cell value of an obstacle (thesis 3.2.1)."""

DEG = math.pi / 180.0
"""Degrees → radians, always applied as ``h * DEG`` (one multiplication, same in C)."""

_INT32_MAX = 2147483647


def x_major(heading_deg: float) -> bool:
    """True when a track at ``heading_deg`` moves at least as much along x as along y.

    Decided in degrees (``fmod``/``fabs`` are exact), not by comparing ``|cos|`` and ``|sin|``: at
    45° those two differ in the last bit depending on the libm, the fold does not. Exactly 45° counts
    as x-major.
    """
    f = math.fmod(math.fabs(heading_deg), 180.0)
    if f > 90.0:
        f = 180.0 - f
    return f <= 45.0


class NavigationGrid:
    """One robot's grid (thesis 3.2.1).

    :param cells: cells per side (``GRID_CELLS``).
    :param cell_size: cell edge in mm (``CELL_SIZE``).
    """

    def __init__(self, *, cells: int, cell_size: float) -> None:
        if cells < 1 or cell_size <= 0:
            raise ValueError(f"grid needs cells >= 1 and cell_size > 0, got {cells}, {cell_size}")
        self.cells = int(cells)
        self.cell_size = float(cell_size)
        self.offset = self.cells * 0.5
        self.values = np.zeros((self.cells, self.cells), dtype=np.int32)
        #: safety cap on the cells one track walks (a track is at most a few arena widths long).
        self.max_track_steps = 4 * self.cells

    def reset(self) -> None:
        """Forget everything (a new mission)."""
        self.values.fill(0)

    def index(self, c: float) -> int:
        """Cell index of coordinate ``c``, or ``-1`` when it is off the grid (or not finite)."""
        f = c + self.offset
        if not (0.0 <= f < self.cells):
            return -1
        return int(f)

    def cell_centre(self, c: float) -> float:
        """Centre coordinate of the cell holding ``c`` (``c`` itself when off the grid).

        Rays start here (thesis Figure 3.5 indexes ``searchGrid[x + xOffset][y + yOffset]`` from the
        robot's cell), so step 1 reads the neighbouring cell whatever the position inside the cell.
        """
        ix = self.index(c)
        if ix < 0:
            return c
        return (ix + 0.5) - self.offset

    def read(self, x: float, y: float) -> int:
        """Value of the cell at ``(x, y)``; ``-1`` (obstacle) off the grid."""
        ix = self.index(x)
        iy = self.index(y)
        if ix < 0 or iy < 0:
            return OBSTACLE
        return int(self.values[ix, iy])

    def visit(self, x: float, y: float) -> bool:
        """Increment the cell at ``(x, y)`` unless it holds an obstacle (thesis 3.2.1: never over −1).

        :returns: whether a cell was incremented (False off the grid or on an obstacle).
        """
        ix = self.index(x)
        iy = self.index(y)
        if ix < 0 or iy < 0:
            return False
        v = int(self.values[ix, iy])
        if v == OBSTACLE or v >= _INT32_MAX:
            return False
        self.values[ix, iy] = v + 1
        return True

    def mark_track(self, x0: float, y0: float, heading_deg: float, distance_mm: float) -> int:
        """Increment the cells of the straight track from ``(x0, y0)`` (Figure 3.2).

        The track walks one cell per step along its dominant axis: step ``i`` (``i = 0, 1, …`` while
        ``i < distance · |component| / cell_size``) visits ``(x0 ± i, y0 + i · slope)`` (x-major) or
        ``(x0 + i · slope, y0 ± i)`` (y-major), with ``slope = sin/|cos|`` or ``cos/|sin|``.
        Each step lands in a different column (row), so no cell is counted twice by one track.
        Deviations from the pseudo-code (signs, ``tan(90-angle)``, floor) are listed in
        ``docs/navigation.md``.

        :param x0: start x, cells.
        :param y0: start y, cells.
        :param heading_deg: direction of motion, degrees CCW from the start heading (add 180 for a
            backward move).
        :param distance_mm: length of the track, mm (its absolute value is used).
        :returns: number of cells incremented.
        """
        a = heading_deg * DEG
        c = math.cos(a)
        s = math.sin(a)
        along = math.fabs(distance_mm) / self.cell_size
        marked = 0
        i = 0
        last_x = x0
        last_y = y0
        if x_major(heading_deg):
            steps = along * math.fabs(c)
            sx = 1.0 if c > 0.0 else -1.0
            slope = s / math.fabs(c)
            i = 0
            while i < steps and i < self.max_track_steps:
                if self.visit(x0 + i * sx, y0 + i * slope):
                    marked += 1
                i += 1
            last_x = x0 + (i - 1) * sx
            last_y = y0 + (i - 1) * slope
        else:
            steps = along * math.fabs(s)
            sy = 1.0 if s > 0.0 else -1.0
            slope = c / math.fabs(s)
            i = 0
            while i < steps and i < self.max_track_steps:
                if self.visit(x0 + i * slope, y0 + i * sy):
                    marked += 1
                i += 1
            last_x = x0 + (i - 1) * slope
            last_y = y0 + (i - 1) * sy
        # the cell where the track ends (3.2.1: "all cells between" start and end), when the steps
        # stopped short of it
        if i > 0:
            end_x = x0 + along * c
            end_y = y0 + along * s
            moved_on = self.index(end_x) != self.index(last_x) or self.index(end_y) != self.index(last_y)
            if moved_on and self.visit(end_x, end_y):
                marked += 1
        return marked

    def mark_obstacle(self, x: float, y: float) -> bool:
        """Set the cell at ``(x, y)`` to −1 (thesis 3.2.1). :returns: False when off the grid."""
        ix = self.index(x)
        iy = self.index(y)
        if ix < 0 or iy < 0:
            return False
        self.values[ix, iy] = OBSTACLE
        return True

    def highest(self) -> int:
        """Highest value in the grid, at least 0 (the −1 penalty weight of thesis 3.2.2)."""
        return max(int(self.values.max()), 0)
