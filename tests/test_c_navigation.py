"""The C navigation functions (generator/c/navigation.c) equal the Python runtime bit for bit.

One small test library (the platform layer + the fixture core, which carries navigation.c like every
build) is built with generator/build.py; hypothesis draws grids, positions, headings and parameters
and every result is compared with ``==`` (floats) and ``np.array_equal`` (grids after marking).
"""

from __future__ import annotations

import ctypes
import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from generator.build import build
from generator.c_layout import assemble
from runtime.heading import direction_index, ray_score, turn_direction, wrap180
from runtime.navigation import Navigation

FIXTURE_CORE = Path(__file__).parent / "fixtures" / "c"
_D, _I, _P = ctypes.c_double, ctypes.c_int32, ctypes.c_void_p


class NavStruct(ctypes.Structure):
    """``hc_nav_t`` (natural alignment, as in navigation.h)."""

    _fields_ = [("cells", _I), ("n_directions", _I), ("reach", _I), ("max_track_steps", _I),
                ("cell_size", _D), ("offset", _D), ("obstacle_cells", _D), ("hill_threshold", _D),
                ("ray_min_free", _I)]


_SIGNATURES = {
    "hc_nav_setup": (_I, [_P, _I, _D, _I, _D, _D, _D]),
    "hc_nav_set_ray_min_free": (_I, [_P, _I]),
    "hc_nav_index": (_I, [_P, _D]),
    "hc_nav_read": (_I, [_P, _P, _D, _D]),
    "hc_nav_highest": (_I, [_P, _P]),
    "hc_nav_mark_track": (_I, [_P, _P, _D, _D, _D, _D]),
    "hc_nav_mark_obstacle": (_I, [_P, _P, _D, _D, _D]),
    "hc_nav_choose_heading": (_D, [_P, _P, _D, _D, _D]),
    "hc_nav_hill_detected": (_I, [_P, _D, _D]),
    "hc_nav_advance_x": (_D, [_P, _D, _D, _D]),
    "hc_nav_advance_y": (_D, [_P, _D, _D, _D]),
    "hc_nav_wrap180": (_D, [_D]),
    "hc_nav_turn_direction": (_I, [_D, _D]),
    "hc_nav_is_grid_heading": (_I, [_P, _D]),
    "hc_nav_direction_index": (_I, [_D, _I]),
    "hc_nav_ray_score": (ctypes.c_int64, [_P, _P, _D, _D, _D, _I, _I]),
}


@pytest.fixture(scope="module", params=["gcc", "clang"])
def lib(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory) -> ctypes.CDLL:
    """The test library, built by gcc and by clang (both must match the Python)."""
    src = assemble(FIXTURE_CORE, tmp_path_factory.mktemp("navlib"))
    library = ctypes.CDLL(str(build(src, cc=request.param, cache_dir=tmp_path_factory.mktemp("cache"))))
    for name, (restype, argtypes) in _SIGNATURES.items():
        func = getattr(library, name)
        func.restype, func.argtypes = restype, argtypes
    return library


class CNav:
    """One C navigation instance mirroring a :class:`Navigation` (same parameters, own grid array)."""

    def __init__(self, lib: ctypes.CDLL, nav: Navigation, *, search_distance: float,
                 obstacle_distance: float) -> None:
        self.lib = lib
        self.nav = NavStruct()
        cells = nav.grid.cells
        code = lib.hc_nav_setup(ctypes.byref(self.nav), cells, nav.cell_size, nav.n_directions,
                                search_distance, obstacle_distance, nav.hill_threshold)
        assert code == 0
        assert lib.hc_nav_set_ray_min_free(ctypes.byref(self.nav), nav.ray_min_free) == 0
        self.grid = nav.grid.values.copy()  # C-order int32 [ix, iy]: the layout of the C array
        self.p = ctypes.byref(self.nav)

    @property
    def g(self) -> int:
        return self.grid.ctypes.data


finite = st.floats(min_value=-1e4, max_value=1e4, allow_nan=False, allow_infinity=False)
headings = st.one_of(st.floats(min_value=-1080.0, max_value=1080.0, allow_nan=False),
                     st.sampled_from([0.0, -0.0, 45.0, -45.0, 90.0, 135.0, 180.0, -180.0, 225.0, 270.0, 360.0,
                                      1e-300, -1e-20, 44.99999999999999, 45.00000000000001]))


@st.composite
def scenarios(draw: st.DrawFn) -> tuple[Navigation, float, float]:
    """A navigation instance with random parameters and a random grid (obstacles, visits, saturation)."""
    cells = draw(st.integers(min_value=1, max_value=31))
    cell_size = draw(st.sampled_from([100.0, 250.0, 350.0, 500.0, 750.0, 333.3]))
    search = draw(st.sampled_from([0.0, 1000.0, 5000.0, 12345.6]))
    obstacle = draw(st.sampled_from([0.0, 200.0, 350.0, -120.0]))
    nav = Navigation(grid_cells=cells, cell_size=cell_size, n_directions=draw(st.integers(2, 72)),
                     search_distance=search, obstacle_distance=obstacle,
                     hill_threshold=draw(st.sampled_from([0.02, 0.0, 0.0375])),
                     ray_min_free=draw(st.sampled_from([0, 0, 1, 2, 3, 5, 40])))
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    values = rng.integers(0, draw(st.sampled_from([1, 5, 50])), size=(cells, cells), dtype=np.int32)
    values[rng.random((cells, cells)) < draw(st.sampled_from([0.0, 0.1, 0.4]))] = -1
    if draw(st.booleans()):
        values[rng.integers(cells), rng.integers(cells)] = 2147483647  # the saturation sentinel
    nav.grid.values[...] = values
    return nav, search, obstacle


def positions(nav: Navigation) -> st.SearchStrategy[float]:
    half = nav.grid.cells * 0.5
    return st.one_of(st.floats(min_value=-half - 3.0, max_value=half + 3.0, allow_nan=False),
                     st.sampled_from([0.0, -0.0, half, -half, half - 1e-12, -half - 1e-12]))


SETTINGS = settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@SETTINGS
@given(data=st.data())
def test_choose_heading_and_ray_scores_match(lib: ctypes.CDLL, data: st.DataObject) -> None:
    nav, search, obstacle = data.draw(scenarios())
    c = CNav(lib, nav, search_distance=search, obstacle_distance=obstacle)
    assert (c.nav.reach, c.nav.offset) == (nav.reach, nav.grid.offset)
    assert c.nav.obstacle_cells == nav.obstacle_cells
    x, y = data.draw(positions(nav)), data.draw(positions(nav))
    blocked = data.draw(headings)
    assert lib.hc_nav_choose_heading(c.p, c.g, x, y, blocked) == nav.choose_heading(x, y, blocked)
    assert lib.hc_nav_highest(c.p, c.g) == nav.grid.highest()
    heading = data.draw(headings)
    assert lib.hc_nav_ray_score(c.p, c.g, x, y, heading, nav.reach, nav.grid.highest()) == \
        ray_score(nav.grid, x, y, heading, nav.reach, nav.grid.highest(), nav.ray_min_free)
    assert lib.hc_nav_read(c.p, c.g, x, y) == nav.grid.read(x, y)
    assert lib.hc_nav_index(c.p, x) == nav.grid.index(x)


@SETTINGS
@given(data=st.data())
def test_marking_leaves_identical_grids(lib: ctypes.CDLL, data: st.DataObject) -> None:
    nav, search, obstacle = data.draw(scenarios())
    c = CNav(lib, nav, search_distance=search, obstacle_distance=obstacle)
    for _ in range(data.draw(st.integers(1, 4))):
        x, y, h = data.draw(positions(nav)), data.draw(positions(nav)), data.draw(headings)
        if data.draw(st.booleans()):
            d = data.draw(st.one_of(finite, st.sampled_from([0.0, -0.0, 350.0, 1e9])))
            assert lib.hc_nav_mark_track(c.p, c.g, x, y, h, d) == nav.mark_track(x, y, h, d)
        else:
            assert bool(lib.hc_nav_mark_obstacle(c.p, c.g, x, y, h)) is nav.mark_obstacle(x, y, h)
        assert np.array_equal(c.grid, nav.grid.values)


@SETTINGS
@given(data=st.data())
def test_scalar_functions_match(lib: ctypes.CDLL, data: st.DataObject) -> None:
    nav, search, obstacle = data.draw(scenarios())
    c = CNav(lib, nav, search_distance=search, obstacle_distance=obstacle)
    a, b = data.draw(headings), data.draw(headings)
    x, d = data.draw(finite), data.draw(finite)
    ax, ay = data.draw(st.floats(-2.0, 2.0)), data.draw(st.floats(-2.0, 2.0))
    assert lib.hc_nav_wrap180(a) == wrap180(a)
    assert math.copysign(1.0, lib.hc_nav_wrap180(a)) == math.copysign(1.0, wrap180(a))  # -0.0 kept
    assert lib.hc_nav_turn_direction(a, b) == turn_direction(a, b)
    assert lib.hc_nav_direction_index(a, nav.n_directions) == direction_index(a, nav.n_directions)
    assert bool(lib.hc_nav_is_grid_heading(c.p, a)) is nav.is_grid_heading(a)
    assert lib.hc_nav_advance_x(c.p, x, a, d) == nav.advance_x(x, a, d)
    assert lib.hc_nav_advance_y(c.p, x, a, d) == nav.advance_y(x, a, d)
    assert bool(lib.hc_nav_hill_detected(c.p, ax, ay)) is nav.hill_detected(ax, ay)


def test_off_grid_is_an_obstacle_and_never_written(lib: ctypes.CDLL) -> None:
    nav = Navigation(grid_cells=5, cell_size=100.0)
    c = CNav(lib, nav, search_distance=5000.0, obstacle_distance=200.0)
    guard = np.full(5 * 5 + 10, 7, dtype=np.int32)  # 5 sentinel cells on each side of the grid
    grid = guard[5:-5]
    grid[:] = 0
    # a 10 m track from the centre runs off the grid at cell 4: 3 cells marked, nothing beyond
    assert lib.hc_nav_mark_track(c.p, grid.ctypes.data, 0.0, 0.0, 0.0, 10000.0) == 3
    assert lib.hc_nav_mark_obstacle(c.p, grid.ctypes.data, 2.4, 0.0, 0.0) == 0
    assert lib.hc_nav_read(c.p, grid.ctypes.data, 2.5, 0.0) == -1
    assert lib.hc_nav_read(c.p, grid.ctypes.data, math.nan, 0.0) == -1
    assert np.array_equal(guard[:5], [7] * 5) and np.array_equal(guard[-5:], [7] * 5)
    assert grid.reshape(5, 5)[2:, 2].tolist() == [1, 1, 1]


def test_setup_rejects_what_the_python_rejects(lib: ctypes.CDLL) -> None:
    nav = NavStruct()
    assert lib.hc_nav_setup(ctypes.byref(nav), 0, 350.0, 18, 5000.0, 200.0, 0.02) == 1
    assert lib.hc_nav_setup(ctypes.byref(nav), 11, 0.0, 18, 5000.0, 200.0, 0.02) == 1
    assert lib.hc_nav_setup(ctypes.byref(nav), 11, 350.0, 1, 5000.0, 200.0, 0.02) == 2
    assert lib.hc_nav_setup(ctypes.byref(nav), 11, 350.0, 18, -5000.0, 200.0, 0.02) == 3
    assert nav.cells == 0  # a failed setup leaves an empty grid: reads are obstacles, no writes
    assert lib.hc_nav_setup(ctypes.byref(nav), 161, 350.0, 18, 5000.0, 200.0, 0.02) == 0
    assert (nav.cells, nav.reach, nav.max_track_steps, nav.offset) == (161, 14, 644, 80.5)
    assert nav.ray_min_free == 0  # the thesis's ray score unless a chart declares RAY_MIN_FREE
    assert lib.hc_nav_set_ray_min_free(ctypes.byref(nav), -1) == 3
    assert lib.hc_nav_set_ray_min_free(ctypes.byref(nav), 1000001) == 3
    assert lib.hc_nav_set_ray_min_free(ctypes.byref(nav), 3) == 0 and nav.ray_min_free == 3


def test_wall_east_visits_north_turns_south_west(lib: ctypes.CDLL) -> None:
    """Hand-worked: reach 4; east ray 0 + 3·3 (wall at i = 2, highest 3) = 9, north 4·3 = 12, the rays
    135°, 180°, -135°, -90° all score 0; the tie goes to the one farthest from the blocked 0°: 180°."""
    nav = Navigation(grid_cells=21, cell_size=350.0, n_directions=8, search_distance=1400.0)
    nav.grid.values[12, :] = -1
    nav.grid.values[10, 11:15] = 3
    c = CNav(lib, nav, search_distance=1400.0, obstacle_distance=200.0)
    assert nav.choose_heading(0.0, 0.0, 0.0) == 180.0
    assert lib.hc_nav_choose_heading(c.p, c.g, 0.0, 0.0, 0.0) == 180.0
    assert lib.hc_nav_ray_score(c.p, c.g, 0.0, 0.0, 0.0, 4, 3) == 9
    assert lib.hc_nav_ray_score(c.p, c.g, 0.0, 0.0, 90.0, 4, 3) == 12


def test_ray_min_free_reaches_the_room_the_obstacle_penalty_fences_off(lib: ctypes.CDLL) -> None:
    """Hand-worked, reach 6, highest 20: east runs 2 unvisited cells into an obstacle mark (thesis:
    0 + 20 * 4 = 80), north along a corridor visited 5 times per cell (30). Figure 3.5 takes the corridor;
    with RAY_MIN_FREE 2 east scores its free cells' mean, 0, and wins; with RAY_MIN_FREE 3 east is too
    short and ranks after every free ray (2 * 20 * 6 + 4 = 244)."""
    for min_free, east, north, chosen in ((0, 80, 30, 90.0), (2, 0, 30, 0.0), (3, 244, 30, 90.0)):
        nav = Navigation(grid_cells=21, cell_size=350.0, n_directions=4, search_distance=2100.0,
                         ray_min_free=min_free)
        g = nav.grid.values
        g[:, :] = 20  # every other ray crosses well-visited ground
        g[11:13, 10] = 0
        g[13, 10] = -1
        g[10, 11:17] = 5
        c = CNav(lib, nav, search_distance=2100.0, obstacle_distance=200.0)
        assert ray_score(nav.grid, 0.0, 0.0, 0.0, 6, 20, min_free) == east
        assert lib.hc_nav_ray_score(c.p, c.g, 0.0, 0.0, 0.0, 6, 20) == east
        assert lib.hc_nav_ray_score(c.p, c.g, 0.0, 0.0, 90.0, 6, 20) == north
        assert nav.choose_heading(0.0, 0.0, 180.0) == chosen
        assert lib.hc_nav_choose_heading(c.p, c.g, 0.0, 0.0, 180.0) == chosen


def test_ray_min_free_mean_does_not_overflow(lib: ctypes.CDLL) -> None:
    """sum * reach leaves int64 here (4 500 saturated cells * 2^31 * 10^6 > 9.2e18, a 4 501-cell grid):
    the C splits the division, the Python's ints are exact, and both give the same score."""
    nav = Navigation(grid_cells=4501, cell_size=350.0, ray_min_free=3)
    nav.grid.values[1:, 2250] = 2147483647  # from the west edge's cell (x = -2250) east: 4 500 cells
    c = CNav(lib, nav, search_distance=5000.0, obstacle_distance=200.0)
    expected = ray_score(nav.grid, -2250.0, 0.0, 0.0, 1000000, 2147483647, 3)
    assert 4500 * 2147483647 * 1000000 > 2**63 and expected == 2147483647 * 1000000
    assert lib.hc_nav_ray_score(c.p, c.g, -2250.0, 0.0, 0.0, 1000000, 2147483647) == expected
