"""The spatial index (sim.spatial) gives exactly the results of visiting every segment."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sim.config import SimConfig
from sim.contacts import ray_cast, ray_scan, resolve_xy, touch_scan
from sim.robot import BODY_RADIUS, WALL_SENSOR_RANGE
from sim.scene import compile_scene
from sim.spatial import build_index, near_parallel
from sim.world.builtin import load_world
from sim.world.generate import generate_world

WORLDS = [("nhc1", lambda: load_world("nhc1")), ("nhc3", lambda: load_world("nhc3")),
          ("generated-3", lambda: generate_world(seed=3))]


@pytest.mark.parametrize(("name", "make"), WORLDS, ids=[n for n, _ in WORLDS])
def test_grid_queries_equal_full_scans(name: str, make: object) -> None:
    world = make()  # type: ignore[operator]
    scene = compile_scene(world, SimConfig())
    segs, bounds = scene.segments, scene.seg_bounds
    index = build_index(segs, bounds, BODY_RADIUS + 0.05)
    scan = build_index(segs, bounds, -1.0)  # margin below any reach: every disc test visits every row
    rng = np.random.default_rng(7)
    x0, y0, x1, y1 = world.arena
    directions = [math.atan2(float(s[9]), float(s[8])) for s in segs]  # exactly parallel rays too
    hits = pushes = 0
    for surf in range(bounds.shape[0]):
        lo, ir_lo, coll_hi, hi = (int(v) for v in bounds[surf])
        box = segs[lo:hi] if hi > lo else segs
        bx0, bx1 = float(box[:, 11].min()) - 1.0, float(box[:, 12].max()) + 1.0
        by0, by1 = float(box[:, 13].min()) - 1.0, float(box[:, 14].max()) + 1.0
        if surf == 0:
            bx0, bx1, by0, by1 = x0 - 0.5, x1 + 0.5, y0 - 0.5, y1 + 0.5
        for k in range(2000):
            px, py = rng.uniform(bx0, bx1), rng.uniform(by0, by1)
            h = directions[k % len(directions)] if k % 5 == 0 else rng.uniform(-math.pi, math.pi)
            dx, dy = math.cos(h), math.sin(h)
            t = ray_scan(px, py, dx, dy, segs, ir_lo, hi, WALL_SENSOR_RANGE)
            assert ray_cast(px, py, dx, dy, segs, ir_lo, hi, WALL_SENSOR_RANGE, index, 2 * surf + 1) == t, \
                (surf, px, py, h)
            mx, my = 0.01 * dx, 0.01 * dy
            pushed = resolve_xy(px, py, segs, lo, coll_hi, mx, my, scan, 2 * surf)
            assert resolve_xy(px, py, segs, lo, coll_hi, mx, my, index, 2 * surf) == pushed
            hits += t < math.inf
            pushes += pushed[1] > 0
            cone = (0.3, math.tan(0.3))
            assert touch_scan(px, py, dx, dy, segs, lo, coll_hi, *cone, 0.05, index, 2 * surf) == \
                touch_scan(px, py, dx, dy, segs, lo, coll_hi, *cone, 0.05, scan, 2 * surf)
    assert hits > 1000 and pushes > 50  # the queries met walls, often


def test_nearly_parallel_rays_fall_back_to_the_scan() -> None:
    scene = compile_scene(load_world("nhc1"), SimConfig())
    index = build_index(scene.segments, scene.seg_bounds, BODY_RADIUS)
    e = scene.segments[int(scene.seg_bounds[0, 1])]
    n = math.hypot(float(e[8]), float(e[9]))
    assert near_parallel(index, 1, float(e[8]) / n, float(e[9]) / n)
    assert near_parallel(index, 1, -float(e[8]) / n, -float(e[9]) / n)  # the opposite direction too


@pytest.mark.parametrize(("name", "make"), WORLDS, ids=[n for n, _ in WORLDS])
def test_parallel_bins_never_change_the_answer(name: str, make: object) -> None:
    """The bin pre-test of near_parallel answers False only where the exact window test does: rays
    exactly along, just inside and just outside every segment's window, and random ones."""
    from sim.spatial import G_HEAD, G_HI, G_LO, G_PAR, pseudo_angle

    scene = compile_scene(make(), SimConfig())  # type: ignore[operator]
    segs, bounds = scene.segments, scene.seg_bounds
    index = build_index(segs, bounds, BODY_RADIUS + 0.05)
    rng = np.random.default_rng(3)
    flagged = 0
    for surf in range(bounds.shape[0]):
        g = 2 * surf + 1
        h = 1 + g * G_HEAD
        lo, hi, window = int(index[h + G_LO]), int(index[h + G_HI]), float(index[h + G_PAR])
        angles = [pseudo_angle(float(segs[k, 8]), float(segs[k, 9])) for k in range(lo, hi)]
        base = [math.atan2(float(segs[k, 9]), float(segs[k, 8])) for k in range(lo, hi)]
        tries = [b + d for b in base for d in (0.0, 0.5 * window, -0.5 * window, 2 * window, -2 * window)]
        tries += list(rng.uniform(-math.pi, math.pi, 3000))
        for a in tries:
            dx, dy = math.cos(a), math.sin(a)
            phi = pseudo_angle(dx, dy)
            exact = window >= 1.0 or any(min(abs(x - phi), 2.0 - abs(x - phi)) < window for x in angles)
            assert near_parallel(index, g, dx, dy) == exact, (surf, a)
            flagged += exact
    assert flagged > 0


@pytest.mark.parametrize(("name", "make"), WORLDS, ids=[n for n, _ in WORLDS])
def test_cells_list_the_rows_whose_widened_box_overlaps_them(name: str, make: object) -> None:
    """Each cell's rows, checked one box at a time against the cell's square (the listing is built
    by counting kernels; this is the plain definition, in ascending row order)."""
    from sim.spatial import G_CELL, G_HEAD, G_HI, G_LO, G_MARGIN, G_NX, G_NY, G_START, G_X0, G_Y0, SLACK

    scene = compile_scene(make(), SimConfig())  # type: ignore[operator]
    segs = scene.segments
    index = build_index(segs, scene.seg_bounds, BODY_RADIUS + 0.05)
    listed = 0
    for g in range(int(index[0])):
        h = 1 + g * G_HEAD
        nx, ny, start = int(index[h + G_NX]), int(index[h + G_NY]), int(index[h + G_START])
        rows = range(int(index[h + G_LO]), int(index[h + G_HI]))
        x0, y0, cell, wide = index[h + G_X0], index[h + G_Y0], index[h + G_CELL], index[h + G_MARGIN] + SLACK
        for c in range(nx * ny):
            i, j = c % nx, c // nx
            got = index[int(index[start + c]):int(index[start + c + 1])].astype(int).tolist()
            want = [k for k in rows
                    if min(nx - 1, max(0, math.floor((segs[k, 11] - wide - x0) / cell))) <= i
                    <= min(nx - 1, max(0, math.floor((segs[k, 12] + wide - x0) / cell)))
                    and min(ny - 1, max(0, math.floor((segs[k, 13] - wide - y0) / cell))) <= j
                    <= min(ny - 1, max(0, math.floor((segs[k, 14] + wide - y0) / cell)))]
            assert got == want, (g, c)
            listed += len(got)
    assert listed > 100


@pytest.mark.parametrize(("name", "make"), WORLDS, ids=[n for n, _ in WORLDS])
def test_bumper_directions_without_atan2_are_atan2s(name: str, make: object) -> None:
    """touch_scan's classification by products (with tan(cone)) equals the one by atan2 alone (a NaN
    tangent): contacts at and just around the cone's edge, ±90° and straight ahead or behind, at a
    bumper's distance and within the rear range."""
    scene = compile_scene(make(), SimConfig())  # type: ignore[operator]
    segs, bounds = scene.segments, scene.seg_bounds
    index = build_index(segs, bounds, BODY_RADIUS + 0.05)
    lo, _, coll_hi, _ = (int(v) for v in bounds[0])
    cone = math.radians(SimConfig().bump_both_deg)
    rng = np.random.default_rng(5)
    edges = [0.0, cone, 0.5 * math.pi, math.pi]
    betas = [sign * (e + f * e + d) for e in edges for sign in (1.0, -1.0)
             for f in (0.0, 1e-12, -1e-12, 1e-9, -1e-9, 1e-7, -1e-7) for d in (0.0, 1e-15, -1e-15)]
    seen = set()
    for _ in range(300):
        k = int(rng.integers(lo, coll_hi))
        ax, ay, ex, ey = (float(v) for v in segs[k, [1, 2, 8, 9]])
        length = math.hypot(ex, ey)
        a = rng.uniform(0.05, 0.95)
        side = 1.0 if rng.random() < 0.5 else -1.0
        nx, ny = -side * ey / length, side * ex / length
        for dist in (BODY_RADIUS, BODY_RADIUS + 5e-7, BODY_RADIUS + 0.03, BODY_RADIUS + 0.049):
            px, py = ax + a * ex + dist * nx, ay + a * ey + dist * ny
            toward = math.atan2(-ny, -nx)  # the contact's direction from the centre
            for beta in [*betas, *rng.uniform(-math.pi, math.pi, 10)]:
                h = toward - beta
                c, s = math.cos(h), math.sin(h)
                fast = touch_scan(px, py, c, s, segs, lo, coll_hi, cone, math.tan(cone), 0.05, index, 0)
                assert fast == touch_scan(px, py, c, s, segs, lo, coll_hi, cone, math.nan, 0.05, index, 0), \
                    (k, dist, beta)
                seen.add(fast)
    assert len(seen) >= 4  # both, left, right, behind and none all occurred
