"""Choosing a direction on the grid (thesis 3.2.2, Figure 3.5) and the angle arithmetic it needs.

The candidate headings are the ``n`` **absolute** directions ``k · 360/n`` (k = 0 … n−1, degrees CCW
from the start heading) — the pseudo-code's ``startAngle`` is the start orientation, so headings stay
on one lattice and the trace can check that every Turn ends on one of them. The direction nearest the
blocked heading is skipped. Each ray visits ``reach = floor(SEARCH_DISTANCE / CELL_SIZE)`` cells,
one per step along its dominant axis (as the worked example of Figure 3.4 counts them, where the
diagonal NE ray sums four cells), and is scored

    sum of the cell values before the first −1 (or the whole reach)
    + highest grid value × (cells of the reach not summed)   — only when a −1 ended it.

With ``min_free > 0`` (the improved chart's ``RAY_MIN_FREE``) a ray is scored instead by the mean
visits of the cells it sums, scaled to the reach, ``floor(sum · reach / summed)``, when at least
``min_free`` cells run free before an obstacle, and ranks after every such ray otherwise (``2 · highest
· reach + cells missing``). The thesis penalty prices every ray that meets an obstacle at the highest
count per missing cell; late in a long search (highest 20 and more) that fences off an unvisited room
interior behind a few obstacle marks, and the robot shuttles along its own corridors
(docs/navigation.md, eighth round).

The lowest score wins. **Ties**: the candidate turning farthest away from the blocked heading
(``|wrap180(k·360/n − blocked)|`` largest; away from the wall, no wall hugging, thesis 1), then the
counter-clockwise one of a symmetric pair. Deviations from Figure 3.5 are listed in
``docs/navigation.md``.
"""

from __future__ import annotations

import math

from runtime.grid import DEG, OBSTACLE, NavigationGrid, x_major


def wrap180(a: float) -> float:
    """``a`` (degrees) wrapped into ``(-180, 180]``; exact (``fmod`` and ±360 are exact in binary64)."""
    r = math.fmod(a, 360.0)
    if r > 180.0:
        r -= 360.0
    elif r <= -180.0:
        r += 360.0
    return r


def turn_direction(target_deg: float, current_deg: float) -> int:
    """+1 (counter-clockwise) or −1 (clockwise): the shorter way from ``current`` to ``target``;
    exactly 180° away turns counter-clockwise, 0° away gives +1 (the turn is already done)."""
    return 1 if wrap180(target_deg - current_deg) >= 0.0 else -1


def direction_index(heading_deg: float, n: int) -> int:
    """Index ``k`` of the lattice direction ``k · 360/n`` nearest ``heading_deg`` (ties round up)."""
    step = 360.0 / n
    b = math.fmod(heading_deg, 360.0)
    if b < 0.0:
        b += 360.0
    k = int(math.floor(b / step + 0.5))
    return k - n if k >= n else k


def is_lattice_heading(heading_deg: float, n: int, *, tolerance_deg: float = 1e-6) -> bool:
    """Whether ``heading_deg`` is (within ``tolerance_deg``) one of the ``n`` directions."""
    k = direction_index(heading_deg, n)
    return math.fabs(wrap180(heading_deg - k * (360.0 / n))) <= tolerance_deg


def ray_score(grid: NavigationGrid, x: float, y: float, heading_deg: float, reach: int, highest: int,
              min_free: int = 0) -> int:
    """Score of one ray from ``(x, y)`` (Figure 3.5's inner loop, intent as in 3.2.2; ``min_free`` > 0:
    the mean rule of the module docstring).

    Step ``i = 1 … reach`` reads ``(x ± i, y + i · slope)`` (x-major) or ``(x + i · slope, y ± i)``;
    offsets are computed as ``i · slope`` (never accumulated, so no rounding drift). Off-grid reads
    are −1.
    """
    a = heading_deg * DEG
    c = math.cos(a)
    s = math.sin(a)
    total = 0
    summed = 0
    if x_major(heading_deg):
        sx = 1.0 if c > 0.0 else -1.0
        slope = s / math.fabs(c)
        for i in range(1, reach + 1):
            v = grid.read(x + i * sx, y + i * slope)
            if v == OBSTACLE:
                break
            total += v
            summed += 1
    else:
        sy = 1.0 if s > 0.0 else -1.0
        slope = c / math.fabs(s)
        for i in range(1, reach + 1):
            v = grid.read(x + i * slope, y + i * sy)
            if v == OBSTACLE:
                break
            total += v
            summed += 1
    if min_free > 0:
        if summed < min_free:
            return 2 * highest * reach + (reach - summed)
        return (total * reach) // summed
    if summed < reach:
        total += highest * (reach - summed)
    return total


def choose_heading(grid: NavigationGrid, x: float, y: float, blocked_heading_deg: float, *,
                   n_directions: int, reach: int, min_free: int = 0) -> float:
    """The new heading (degrees in ``(-180, 180]``, one of the ``n_directions``) from ``(x, y)``.

    :param grid: the robot's grid.
    :param x: robot x, cells.
    :param y: robot y, cells.
    :param blocked_heading_deg: heading that was just blocked; its nearest direction is skipped.
    :param n_directions: number of directions (``N_DIRECTIONS``, ≥ 2: with one direction there is
        nothing left once the blocked one is skipped).
    :param reach: cells per ray (``floor(SEARCH_DISTANCE / CELL_SIZE)``).
    :param min_free: ``RAY_MIN_FREE`` (0: Figure 3.5's score; see :func:`ray_score`).
    """
    step = 360.0 / n_directions
    skipped = direction_index(blocked_heading_deg, n_directions)
    highest = grid.highest()
    best_k = -1
    best_score = 0
    best_away = 0.0
    for k in range(n_directions):
        if k == skipped:
            continue
        heading = k * step
        score = ray_score(grid, x, y, heading, reach, highest, min_free)
        away = wrap180(heading - blocked_heading_deg)
        if best_k < 0 or score < best_score:
            better = True
        elif score > best_score:
            better = False
        elif math.fabs(away) != math.fabs(best_away):
            better = math.fabs(away) > math.fabs(best_away)
        else:
            better = away > best_away
        if better:
            best_k, best_score, best_away = k, score, away
    return wrap180(best_k * step)
