"""The geometry ``benchmarks/search_anatomy.py`` measures a search by (the README's ninth-round figures
rest on it): distance to the hill's low edge, distance in front of it, angle off up the ramp."""

from __future__ import annotations

import importlib.util
import math
from pathlib import Path

import numpy as np

from sim.world.generate import generate_world

_PATH = Path(__file__).resolve().parent.parent / "benchmarks" / "search_anatomy.py"
_SPEC = importlib.util.spec_from_file_location("search_anatomy", _PATH)
assert _SPEC is not None and _SPEC.loader is not None
anatomy = importlib.util.module_from_spec(_SPEC)
_SPEC.loader.exec_module(anatomy)


def test_foot_geometry_in_front_beside_and_on_the_board() -> None:
    world = generate_world(seed=2007, family="mixed")  # a board without cross tilt: its low edge is square
    hill = world.hill()
    assert hill is not None
    up = math.atan2(hill.e_u[1], hill.e_u[0])
    e_up = np.array([math.cos(up), math.sin(up)])
    side = np.array(hill.e_v[:2]) / np.hypot(*hill.e_v[:2])
    foot = hill.foot()[:2]
    poses = np.array([
        [*(foot - 0.30 * e_up), 0.0, up, 0.0],                # 0.30 m in front, facing up the ramp
        [*(foot - 0.30 * e_up), 0.0, up + math.pi, 0.0],      # the same place, facing away
        [*(foot + 0.50 * e_up), 0.0, up, 0.0],                # on the board, behind the low edge
        [*(foot + (hill.width / 2 + 0.4) * side - 0.1 * e_up), 0.0, up, 0.0],  # beside the board
    ])
    dist, front, off_up = anatomy.foot_distances(world, poses)
    assert math.isclose(front[0], 0.30, abs_tol=1e-6) and math.isclose(dist[0], 0.30, abs_tol=1e-6)
    assert off_up[0] < 1e-9 and math.isclose(off_up[1], math.pi, abs_tol=1e-9)
    assert np.isnan(front[2]) and math.isclose(dist[2], 0.50, abs_tol=1e-6)
    assert np.isnan(front[3]) and dist[3] > 0.4


def test_board_distance_zero_on_the_board_and_metres_outside() -> None:
    world = generate_world(seed=2007, family="mixed")
    hill = world.hill()
    assert hill is not None
    up = np.array(hill.e_u[:2]) / np.hypot(*hill.e_u[:2])
    foot = hill.foot()[:2]
    poses = np.array([[*(foot + 0.5 * up), 0.0, 0.0, 0.0], [*(foot - 0.3 * up), 0.0, 0.0, 0.0]])
    on, before = anatomy.board_distance(world, poses)
    assert on == 0.0 and math.isclose(before, 0.3, abs_tol=1e-6)
