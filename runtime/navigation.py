"""The navigation functions a chart may call (chart convention 4), bound to one robot's grid.

:data:`NAVIGATION_FUNCTIONS` is the registry (name → :class:`FunctionSignature`) read by the loader's
subset check and by the C generator. :class:`Navigation` holds one controller instance's grid and the
parameters **bound at instance creation** (``GRID_CELLS``, ``CELL_SIZE``, ``N_DIRECTIONS``,
``SEARCH_DISTANCE``, ``OBSTACLE_DISTANCE``, ``HILL_THRESHOLD`` and, when a chart declares it,
``RAY_MIN_FREE``: read from the chart's declarations, so ``--param`` overrides reach them);
:meth:`Navigation.functions` gives the callables to put into the sismic context. The C port makes these
parameters compile-time constants of the generated file.

All arithmetic is plain Python floats and :mod:`math` in the documented order (see
``runtime/grid.py``), so a C port against the same libm matches bit for bit.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass

from hillclimb.errors import ChartError
from runtime.grid import DEG, NavigationGrid, x_major
from runtime.heading import choose_heading, is_lattice_heading, turn_direction, wrap180
from statecharts.analysis.translatable import RAY_MIN_FREE_MAX

ArgType = str  # "int" | "float" | "bool" (chart types, convention 2)


@dataclass(frozen=True)
class FunctionSignature:
    """Signature of one navigation function as charts and the C generator see it.

    :ivar name: the name charts call.
    :ivar args: ``(argument name, type)`` pairs, types ``int``/``float``/``bool``.
    :ivar returns: result type.
    :ivar doc: one-paragraph description (what the C port must do).
    :ivar pure: no side effect (the grid is not written): the C may evaluate such a call twice.
    """

    name: str
    args: tuple[tuple[str, ArgType], ...]
    returns: ArgType
    doc: str
    pure: bool = True


#: the functions that write the grid (a chart must not have them evaluated twice, see the C rules).
_WRITES_GRID = ("mark_track", "mark_obstacle")


def _sig(name: str, args: str, returns: ArgType, doc: str) -> FunctionSignature:
    pairs = tuple((a.split(":")[0].strip(), a.split(":")[1].strip()) for a in args.split(",") if a.strip())
    return FunctionSignature(name, pairs, returns, doc, pure=name not in _WRITES_GRID)


NAVIGATION_FUNCTIONS: dict[str, FunctionSignature] = {
    s.name: s
    for s in (
        _sig("mark_track", "x0: float, y0: float, heading_deg: float, distance_mm: float", "int",
             "Increment the grid cells of the straight track of |distance_mm| from (x0, y0) at heading_deg, "
             "never over -1 (thesis 3.2.1, Figure 3.2); returns the number of cells incremented."),
        _sig("mark_obstacle", "x: float, y: float, heading_deg: float", "bool",
             "Set to -1 the cell a ray along heading_deg reads at OBSTACLE_DISTANCE mm: step "
             "max(1, round(OBSTACLE_DISTANCE * |dominant component| / CELL_SIZE)) from the centre of the "
             "robot's cell (the apparent obstacle position, thesis 3.2.1); False when it is off the grid."),
        _sig("choose_heading", "x: float, y: float, blocked_heading_deg: float", "float",
             "The heading (deg in (-180, 180], one of N_DIRECTIONS) with the lowest ray score from the "
             "centre of the robot's cell, "
             "skipping the direction nearest blocked_heading_deg (thesis 3.2.2, Figure 3.5; with "
             "RAY_MIN_FREE > 0 a ray is scored by the mean visits of its free cells, runtime/heading.py)."),
        _sig("hill_detected", "ax: float, ay: float", "bool",
             "ax*ax + ay*ay >= HILL_THRESHOLD (thesis 3.2.3)."),
        _sig("advance_x", "x: float, heading_deg: float, distance_mm: float", "float",
             "Dead reckoning: x + (distance_mm / CELL_SIZE) * cos(heading_deg * pi/180), cells."),
        _sig("advance_y", "y: float, heading_deg: float, distance_mm: float", "float",
             "Dead reckoning: y + (distance_mm / CELL_SIZE) * sin(heading_deg * pi/180), cells."),
        _sig("wrap180", "a: float", "float", "a (deg) wrapped into (-180, 180] with fmod."),
        _sig("turn_direction", "target_deg: float, current_deg: float", "int",
             "+1 (CCW) or -1 (CW): the shorter way from current to target; +1 when exactly 180 or 0 away."),
        _sig("is_grid_heading", "heading_deg: float", "bool",
             "Whether heading_deg is one of the N_DIRECTIONS directions k*360/N (within 1e-6 deg)."),
    )
}

#: chart parameters the navigation functions are bound to, with the type each must have.
BOUND_PARAMETERS: dict[str, type] = {
    "GRID_CELLS": int, "CELL_SIZE": float, "N_DIRECTIONS": int, "SEARCH_DISTANCE": float,
    "OBSTACLE_DISTANCE": float, "HILL_THRESHOLD": float,
}
#: bound parameters a chart may leave out (absent: Navigation's default, the thesis's rule).
OPTIONAL_PARAMETERS = ("RAY_MIN_FREE",)


#: parameters each navigation function reads (the pure angle helpers read none).
REQUIRED_PARAMETERS: dict[str, tuple[str, ...]] = {
    "mark_track": ("GRID_CELLS", "CELL_SIZE"),
    "mark_obstacle": ("GRID_CELLS", "CELL_SIZE", "OBSTACLE_DISTANCE"),
    "choose_heading": ("GRID_CELLS", "CELL_SIZE", "N_DIRECTIONS", "SEARCH_DISTANCE"),
    "hill_detected": ("HILL_THRESHOLD",),
    "advance_x": ("CELL_SIZE",),
    "advance_y": ("CELL_SIZE",),
    "is_grid_heading": ("N_DIRECTIONS",),
}


class Navigation:
    """One controller instance's navigation state: its grid and bound parameters.

    :param grid_cells: ``GRID_CELLS``, cells per side.
    :param cell_size: ``CELL_SIZE``, mm.
    :param n_directions: ``N_DIRECTIONS`` (≥ 2).
    :param search_distance: ``SEARCH_DISTANCE``, mm (ray reach ``floor(SEARCH_DISTANCE / CELL_SIZE)``).
    :param obstacle_distance: ``OBSTACLE_DISTANCE``, mm from the robot centre to a detected obstacle.
    :param hill_threshold: ``HILL_THRESHOLD``, g².
    :param ray_min_free: ``RAY_MIN_FREE`` (optional in a chart; 0, Figure 3.5's ray score, when absent).
    """

    def __init__(self, *, grid_cells: int = 161, cell_size: float = 350.0, n_directions: int = 18,
                 search_distance: float = 5000.0, obstacle_distance: float = 200.0,
                 hill_threshold: float = 0.02, ray_min_free: int = 0) -> None:
        if n_directions < 2:
            raise ValueError(f"N_DIRECTIONS must be >= 2, got {n_directions}")
        if not 0 <= ray_min_free <= RAY_MIN_FREE_MAX:
            raise ValueError(f"RAY_MIN_FREE must be in [0, {RAY_MIN_FREE_MAX}], got {ray_min_free}")
        self.ray_min_free = int(ray_min_free)
        self.grid = NavigationGrid(cells=grid_cells, cell_size=cell_size)
        self.cell_size = float(cell_size)
        self.n_directions = int(n_directions)
        self.reach = int(math.floor(float(search_distance) / self.cell_size))
        self.obstacle_cells = float(obstacle_distance) / self.cell_size
        self.hill_threshold = float(hill_threshold)

    @classmethod
    def from_parameters(cls, values: Mapping[str, object], *, used: Iterable[str] | None = None,
                        source: str | None = None) -> Navigation:
        """Bind to the chart's parameter values (e.g. the sismic context after the preamble ran).

        :param values: parameter name → value.
        :param used: navigation functions the chart calls (default: all); only the parameters those
            need (:data:`REQUIRED_PARAMETERS`) must be present, the others keep the defaults of
            :class:`Navigation` and are never read.
        :raises ChartError: a needed parameter is missing or not a number.
        """
        functions = NAVIGATION_FUNCTIONS if used is None else used
        needed = {p for f in functions for p in REQUIRED_PARAMETERS.get(f, ())}
        got: dict[str, float | int] = {}
        for name, kind in BOUND_PARAMETERS.items():
            value = values.get(name)
            if value is None and name not in needed:
                continue
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise ChartError(f"navigation needs parameter {name} ({kind.__name__}) declared in the "
                                 "preamble", file=source, field=name)
            got[name] = kind(value)
        ray = values.get("RAY_MIN_FREE")
        if ray is not None:
            if isinstance(ray, bool) or not isinstance(ray, int) or not 0 <= ray <= RAY_MIN_FREE_MAX:
                raise ChartError(f"parameter RAY_MIN_FREE must be an int in [0, {RAY_MIN_FREE_MAX}], "
                                 f"got {ray!r}", file=source, field="RAY_MIN_FREE")
            got["RAY_MIN_FREE"] = ray
        keys = {"GRID_CELLS": "grid_cells", "CELL_SIZE": "cell_size", "N_DIRECTIONS": "n_directions",
                "SEARCH_DISTANCE": "search_distance", "OBSTACLE_DISTANCE": "obstacle_distance",
                "HILL_THRESHOLD": "hill_threshold", "RAY_MIN_FREE": "ray_min_free"}
        return cls(**{keys[k]: v for k, v in got.items()})  # type: ignore[arg-type]

    # -- the registry's functions ----------------------------------------------------------------
    def mark_track(self, x0: float, y0: float, heading_deg: float, distance_mm: float) -> int:
        """See :data:`NAVIGATION_FUNCTIONS` and :meth:`NavigationGrid.mark_track`."""
        return self.grid.mark_track(float(x0), float(y0), float(heading_deg), float(distance_mm))

    def mark_obstacle(self, x: float, y: float, heading_deg: float) -> bool:
        """Mark the apparent obstacle ``OBSTACLE_DISTANCE`` from the robot along ``heading_deg``, in
        the cell a ray in that direction reads (see :meth:`choose_heading`).

        From the centre of the robot's cell, step ``k = max(1, round(OBSTACLE_DISTANCE · |dominant
        component| / CELL_SIZE))`` along the heading's dominant axis (the other axis at ``k · slope``),
        as :func:`runtime.heading.ray_score` steps. A point 200 mm away can otherwise fall in the
        robot's own cell (which no ray reads) or in a cell next to the ray (docs/navigation.md).
        """
        h = float(heading_deg)
        a = h * DEG
        c = math.cos(a)
        s = math.sin(a)
        g = self.grid
        cx = g.cell_centre(float(x))
        cy = g.cell_centre(float(y))
        if x_major(h):
            k = max(1.0, math.floor(self.obstacle_cells * math.fabs(c) + 0.5))
            ox = cx + k * (1.0 if c > 0.0 else -1.0)
            oy = cy + k * (s / math.fabs(c))
        else:
            k = max(1.0, math.floor(self.obstacle_cells * math.fabs(s) + 0.5))
            ox = cx + k * (c / math.fabs(s))
            oy = cy + k * (1.0 if s > 0.0 else -1.0)
        return g.mark_obstacle(ox, oy)

    def choose_heading(self, x: float, y: float, blocked_heading_deg: float) -> float:
        """See :func:`runtime.heading.choose_heading`; the rays start at the centre of the robot's
        cell (:meth:`NavigationGrid.cell_centre`)."""
        g = self.grid
        return choose_heading(g, g.cell_centre(float(x)), g.cell_centre(float(y)),
                              float(blocked_heading_deg), n_directions=self.n_directions, reach=self.reach,
                              min_free=self.ray_min_free)

    def hill_detected(self, ax: float, ay: float) -> bool:
        """Thesis 3.2.3: the squared tilt ``ax² + ay²`` reaches the threshold (≈ 8.1° at 0.02)."""
        return ax * ax + ay * ay >= self.hill_threshold

    def advance_x(self, x: float, heading_deg: float, distance_mm: float) -> float:
        """Dead-reckoned x after ``distance_mm`` (negative: backwards) at ``heading_deg``."""
        return x + (distance_mm / self.cell_size) * math.cos(float(heading_deg) * DEG)

    def advance_y(self, y: float, heading_deg: float, distance_mm: float) -> float:
        """Dead-reckoned y after ``distance_mm`` (negative: backwards) at ``heading_deg``."""
        return y + (distance_mm / self.cell_size) * math.sin(float(heading_deg) * DEG)

    def is_grid_heading(self, heading_deg: float) -> bool:
        """Whether ``heading_deg`` is one of the ``N_DIRECTIONS`` directions."""
        return is_lattice_heading(float(heading_deg), self.n_directions)

    def functions(self) -> dict[str, Callable[..., object]]:
        """Name → bound callable for every entry of :data:`NAVIGATION_FUNCTIONS`."""
        out: dict[str, Callable[..., object]] = {
            "wrap180": lambda a: wrap180(float(a)),
            "turn_direction": lambda t, c: turn_direction(float(t), float(c)),
        }
        for name in NAVIGATION_FUNCTIONS:
            if name not in out:
                out[name] = getattr(self, name)
        return out
