"""Choosing a direction (thesis 3.2.2, Figure 3.5), including the worked example of Figure 3.4."""

from __future__ import annotations

import numpy as np
import pytest

from runtime.grid import NavigationGrid
from runtime.heading import (
    choose_heading,
    direction_index,
    is_lattice_heading,
    ray_score,
    turn_direction,
    wrap180,
)

# Figure 3.4, rows x = 0..8, columns y = 0..8; the robot is in cell (4, 4) and faces SW.
FIGURE_3_4 = [
    [0, 0, 0, 1, 0, 0, 0, 0, 1],
    [0, 0, 2, 0, 0, 0, 0, 1, 0],
    [0, 1, 1, 0, 0, 0, 1, 0, 0],
    [1, 1, 1, 0, 0, 1, 0, 0, 0],
    [0, 0, -1, 0, 1, 0, 0, 0, 0],
    [0, 0, 0, -1, 0, 0, 0, 0, 0],
    [0, 0, 0, 0, 0, 0, 0, 0, 0],
    [0, 0, 0, 0, 0, 0, 0, 0, 0],
    [0, 0, 0, 0, 0, 0, 0, 0, 0],
]
# In the figure "bottom" (S) is +x and "right" (E) is +y; in our frame heading 0° is +x and 90° is +y.
COMPASS = {"S": 0.0, "SE": 45.0, "E": 90.0, "NE": 135.0, "N": 180.0, "NW": -135.0, "W": -90.0, "SW": -45.0}


def figure_grid() -> NavigationGrid:
    g = NavigationGrid(cells=9, cell_size=350.0)  # 9 cells: (0, 0) lies in cell (4, 4)
    g.values[:, :] = np.array(FIGURE_3_4, dtype=np.int32)
    return g


def test_figure_3_4_sums() -> None:
    g = figure_grid()
    assert g.highest() == 2
    expected = {"S": 0, "N": 0, "E": 0, "SE": 0, "NW": 1, "NE": 4, "W": 6}  # thesis 3.2.2
    got = {name: ray_score(g, 0.0, 0.0, COMPASS[name], 4, g.highest()) for name in expected}
    assert got == expected


def test_figure_3_4_choice_skips_blocked_and_breaks_tie_away_from_it() -> None:
    g = figure_grid()
    # S, SE, E, N all score 0; farthest from SW (-45°): E (+135°) and N (-135°, |135|) → CCW one, E.
    assert choose_heading(g, 0.0, 0.0, COMPASS["SW"], n_directions=8, reach=4) == 90.0
    # The blocked SW ray itself would score 0 + 2·4 = 8; it is skipped anyway.
    assert ray_score(g, 0.0, 0.0, COMPASS["SW"], 4, 2) == 8


def test_lowest_sum_wins_over_tie_rule() -> None:
    g = NavigationGrid(cells=9, cell_size=350.0)
    g.values[:, :] = 1
    g.values[4, 5:9] = 0  # only the E ray (+y) is unexplored
    assert choose_heading(g, 0.0, 0.0, 0.0, n_directions=8, reach=4) == 90.0
    g.values[4, 6] = -1  # now E scores 0 + 1·3 = 3 (highest 1, three cells not reached) vs 4 elsewhere
    assert ray_score(g, 0.0, 0.0, 90.0, 4, g.highest()) == 3
    assert choose_heading(g, 0.0, 0.0, 0.0, n_directions=8, reach=4) == 90.0


def test_grid_edge_counts_as_obstacle() -> None:
    g = NavigationGrid(cells=9, cell_size=350.0)
    g.values[:, :] = 1
    # from x = 3 (cell 7) towards +x: cell 8 (value 1), then off the grid: 1 + 1·3 = 4
    assert ray_score(g, 3.0, 0.0, 0.0, 4, 1) == 4
    # towards -x all four cells are on the grid: 4
    assert ray_score(g, 3.0, 0.0, 180.0, 4, 1) == 4


def test_choice_is_a_lattice_heading_for_each_thesis_angle_size() -> None:
    g = NavigationGrid(cells=41, cell_size=350.0)
    g.mark_track(0.0, 0.0, 0.0, 3000.0)
    for n in (8, 12, 18, 24, 72):
        h = choose_heading(g, 3.0, 0.0, 0.0, n_directions=n, reach=14)
        assert is_lattice_heading(h, n)
        assert direction_index(h, n) != 0  # never the blocked one


@pytest.mark.parametrize(
    ("a", "w"), [(0.0, 0.0), (180.0, 180.0), (-180.0, 180.0), (190.0, -170.0), (-190.0, 170.0),
                 (540.0, 180.0), (-725.0, -5.0), (359.5, -0.5)],
)
def test_wrap180(a: float, w: float) -> None:
    assert wrap180(a) == w


def test_turn_direction_and_direction_index() -> None:
    assert turn_direction(90.0, 0.0) == 1
    assert turn_direction(-90.0, 0.0) == -1
    assert turn_direction(-170.0, 170.0) == 1  # across ±180 the short way is CCW
    assert turn_direction(180.0, 0.0) == 1
    assert direction_index(-45.0, 8) == 7
    assert direction_index(350.0, 18) == 0  # 350 rounds to 360 = direction 0
    assert direction_index(9.9, 18) == 0 and direction_index(10.0, 18) == 1
    assert is_lattice_heading(-160.0, 18) and not is_lattice_heading(-161.0, 18)
