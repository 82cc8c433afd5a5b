"""Grid marking (thesis 3.2.1, Figure 3.2) against hand-worked cases."""

from __future__ import annotations

import math

import numpy as np
import pytest

from runtime.grid import NavigationGrid, x_major
from runtime.navigation import NAVIGATION_FUNCTIONS, Navigation

# 21 x 21 cells of 100 mm: the start (0, 0) is in the middle of cell (10, 10).
BASE_30 = {(10, 10), (11, 11), (12, 11), (13, 12), (14, 12), (15, 13)}
"""Heading 30°, 540 mm: x-major, 5.4·cos30 = 4.68 → steps i = 0..4 at y = i·tan30 = 0, .58, 1.15, 1.73, 2.31,
then the end cell: (4.68, 2.7) is in cell (15, 13)."""


def marked(grid: NavigationGrid) -> set[tuple[int, int]]:
    return {(int(i), int(j)) for i, j in zip(*np.nonzero(grid.values > 0), strict=True)}


def grid21() -> NavigationGrid:
    return NavigationGrid(cells=21, cell_size=100.0)


def test_start_is_centre_cell_and_index_uses_floor() -> None:
    g = grid21()
    assert g.index(0.0) == 10
    assert g.index(-0.49) == 10
    assert g.index(-0.51) == 9  # floor, not truncation towards zero
    assert g.index(10.49) == 20
    assert g.index(10.5) == -1
    assert g.index(-10.51) == -1
    assert g.index(math.nan) == -1 and g.index(math.inf) == -1


def test_straight_track_marks_start_to_end_cell() -> None:
    g = grid21()
    # 350 mm = 3.5 cells: i = 0, 1, 2, 3 (i < 3.5), then the end x = 3.5 in cell 14
    assert g.mark_track(0.0, 0.0, 0.0, 350.0) == 5
    assert marked(g) == {(10, 10), (11, 10), (12, 10), (13, 10), (14, 10)}
    g2 = grid21()
    assert g2.mark_track(0.0, 0.0, 0.0, 0.0) == 0  # no move, nothing marked
    # from the middle of cell 10 to the middle of cell 13: i = 0, 1, 2 and the end cell
    assert g2.mark_track(0.0, 0.0, 90.0, 300.0) == 4
    assert marked(g2) == {(10, 10), (10, 11), (10, 12), (10, 13)}
    g3 = grid21()
    # 30 mm inside the start cell: only the start cell; 80 mm from y = 0.3 ends in the next cell
    assert g3.mark_track(0.0, 0.0, 0.0, 30.0) == 1
    assert g3.mark_track(0.0, 0.3, 90.0, 80.0) == 2
    assert marked(g3) == {(10, 10), (10, 11)}


@pytest.mark.parametrize(
    ("heading", "transform"),
    [
        (30.0, lambda i, j: (i, j)),
        (60.0, lambda i, j: (j, i)),  # swap axes: y-major
        (120.0, lambda i, j: (20 - j, i)),
        (150.0, lambda i, j: (20 - i, j)),
        (-150.0, lambda i, j: (20 - i, 20 - j)),
        (-120.0, lambda i, j: (20 - j, 20 - i)),
        (-60.0, lambda i, j: (j, 20 - i)),
        (-30.0, lambda i, j: (i, 20 - j)),
    ],
)
def test_track_in_every_octant(heading: float, transform) -> None:
    g = grid21()
    assert g.mark_track(0.0, 0.0, heading, 540.0) == 6
    assert marked(g) == {transform(i, j) for i, j in BASE_30}


def test_dominant_axis_is_decided_in_degrees() -> None:
    assert x_major(0.0) and x_major(45.0) and x_major(-45.0) and x_major(135.0) and x_major(180.0)
    assert not x_major(45.5) and not x_major(90.0) and not x_major(-90.0) and not x_major(-134.0)
    assert x_major(405.0) and not x_major(-270.0)


def test_repeated_tracks_count_up_and_never_over_obstacle() -> None:
    g = grid21()
    g.mark_track(0.0, 0.0, 0.0, 350.0)
    g.mark_track(0.0, 0.0, 0.0, 350.0)
    assert g.values[12, 10] == 2
    assert g.mark_obstacle(2.0, 0.0)  # cell (12, 10)
    assert g.mark_track(0.0, 0.0, 0.0, 350.0) == 4
    assert g.values[12, 10] == -1
    assert g.values[11, 10] == 3
    assert g.highest() == 3


def test_off_grid_writes_dropped_and_reads_are_obstacles() -> None:
    g = grid21()
    before = g.values.copy()
    # from x = 8 (cell 18) forward 1000 mm: cells 18, 19, 20 on the grid, 21.. dropped
    assert g.mark_track(8.0, 0.0, 0.0, 1000.0) == 3
    assert g.values[18:21, 10].tolist() == [1, 1, 1]
    assert int((g.values != before).sum()) == 3
    assert not g.mark_obstacle(11.0, 0.0)
    assert g.read(11.0, 0.0) == -1
    assert g.read(-100.0, 3.0) == -1
    # a track far away from the grid changes nothing and terminates
    assert g.mark_track(1e6, -1e6, 45.0, 1e9) == 0


def test_navigation_binding_and_registry() -> None:
    nav = Navigation(grid_cells=21, cell_size=100.0, n_directions=8, search_distance=400.0,
                     obstacle_distance=200.0, hill_threshold=0.02)
    assert nav.reach == 4
    assert nav.mark_obstacle(0.0, 0.0, 90.0)  # 2 cells to the left of the start
    assert nav.grid.values[10, 12] == -1
    assert nav.hill_detected(0.1, 0.1)  # 0.02 exactly: >=
    assert not nav.hill_detected(0.1, 0.0999)
    assert nav.advance_x(1.0, 60.0, 200.0) == 1.0 + 2.0 * math.cos(60.0 * math.pi / 180.0)
    assert nav.advance_y(0.0, -90.0, 100.0) == -1.0
    assert set(nav.functions()) == set(NAVIGATION_FUNCTIONS)
    for sig in NAVIGATION_FUNCTIONS.values():
        assert sig.returns in ("int", "float", "bool")
        assert all(t in ("int", "float", "bool") for _n, t in sig.args)


def test_from_parameters_reports_a_missing_parameter() -> None:
    from hillclimb.errors import ChartError

    with pytest.raises(ChartError, match="CELL_SIZE"):
        Navigation.from_parameters({"GRID_CELLS": 11}, source="x.yaml")


def thesis_nav() -> Navigation:
    # thesis cells (350 mm = the robot's diameter), 21 cells, reach 4
    return Navigation(grid_cells=21, cell_size=350.0, n_directions=18, search_distance=1400.0,
                      obstacle_distance=200.0, hill_threshold=0.02)


def test_obstacle_in_the_robots_own_cell_is_marked_where_the_ray_reads() -> None:
    from runtime.heading import ray_score

    nav = thesis_nav()
    # 200 mm ahead of x = -0.4 is x = 0.17: still the robot's cell 10; step 1 of the ray is cell 11
    assert nav.mark_obstacle(-0.4, 0.3, 0.0)
    assert nav.grid.values[10, 10] == 0 and nav.grid.values[11, 10] == -1
    assert ray_score(nav.grid, 0.0, 0.0, 0.0, 4, 5) == 20  # blocked at once: 5 · 4
    # heading 20: from the cell centre (0, 0) step 1 is (1, tan 20 = 0.36) → cell (11, 10) again
    nav2 = thesis_nav()
    assert nav2.mark_obstacle(0.45, -0.45, 20.0)
    assert int((nav2.grid.values == -1).sum()) == 1 and nav2.grid.values[11, 10] == -1
    # 100 mm cells: 200 mm is 2 whole steps, k = round(2 · cos 30) = 2 → (2, 2 · tan 30 = 1.15)
    nav3 = Navigation(grid_cells=21, cell_size=100.0, obstacle_distance=200.0)
    assert nav3.mark_obstacle(0.3, 0.3, 30.0)
    assert nav3.grid.values[12, 11] == -1


def test_rays_start_at_the_centre_of_the_robots_cell() -> None:
    from runtime.heading import choose_heading

    nav = thesis_nav()
    rng = np.random.default_rng(3)
    nav.grid.values[:] = rng.integers(0, 6, size=(21, 21))
    nav.grid.values[11, 11] = -1
    for x, y in ((0.0, 0.45), (0.3, -0.2), (-0.49, 0.49)):
        for blocked in (0.0, 20.0, -100.0):
            assert nav.choose_heading(x, y, blocked) == choose_heading(
                nav.grid, 0.0, 0.0, blocked, n_directions=18, reach=4)
