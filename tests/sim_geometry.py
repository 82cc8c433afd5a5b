"""Geometric checks of recorded traces against the world (shared by the simulator tests, no tests here):
body overlaps with solids taller than the board under the robot, and per-tick displacement."""

from __future__ import annotations

import numpy as np

from sim.config import SimConfig
from sim.robot import BODY_RADIUS
from sim.scene import R_EU, R_EV, R_INV, R_ORIGIN, compile_scene
from sim.trace import Trace
from sim.world.model import World


def _nearest_on_polygon(p: np.ndarray, poly: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """For points ``p`` (N, 2): signed distance to the polygon's boundary (negative inside) and the
    nearest boundary point (N, 2)."""
    best = np.full(len(p), np.inf)
    nearest = np.zeros_like(p)
    inside = np.zeros(len(p), dtype=bool)
    for i in range(len(poly)):
        a, b = poly[i], poly[(i + 1) % len(poly)]
        e = b - a
        den = float(e @ e)
        t = np.zeros(len(p)) if den == 0 else np.clip((p - a) @ e / den, 0.0, 1.0)
        q = a + t[:, None] * e
        d = np.hypot(*(p - q).T)
        closer = d < best
        best[closer], nearest[closer] = d[closer], q[closer]
        if a[1] != b[1]:
            cross = ((a[1] > p[:, 1]) != (b[1] > p[:, 1])) & (
                p[:, 0] < a[0] + (p[:, 1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1]))
            inside ^= cross
    return np.where(inside, -best, best), nearest


def overlaps(trace: Trace, world: World, config: SimConfig | None = None, *, tol: float = 1e-6) -> list[int]:
    """Ticks where the body overlaps a floor solid that stands taller than the board under the robot.

    On the floor: distance in the floor plane. On a ramp: in face coordinates (the body is a disc in the
    face plane; the solid's walls meet the plane at the face points above their floor points), with the
    board's height at the solid's nearest boundary point.
    """
    config = config or SimConfig()
    scene = compile_scene(world, config)
    solids = [(np.asarray(s.footprint, dtype=float), float(s.height)) for s in world.solids
              if s.height > config.body_clearance]
    surf = trace.pose[:, 4].astype(int)
    bad = np.zeros(len(trace), dtype=bool)
    for poly, top in solids:
        floor = surf == 0
        d, _ = _nearest_on_polygon(trace.pose[floor, :2], poly)
        bad[np.nonzero(floor)[0][d < BODY_RADIUS - tol]] = True
        for r, ramp in enumerate(scene.ramps):
            on = surf == r + 1
            if not on.any():
                continue
            to_uv = np.array(ramp[R_INV:R_INV + 4]).reshape(2, 2)
            uv_points = (trace.pose[on, :2] - ramp[R_ORIGIN:R_ORIGIN + 2]) @ to_uv.T
            uv_poly = (poly - ramp[R_ORIGIN:R_ORIGIN + 2]) @ to_uv.T
            d, q = _nearest_on_polygon(uv_points, uv_poly)
            board = ramp[R_ORIGIN + 2] + q[:, 0] * ramp[R_EU + 2] + q[:, 1] * ramp[R_EV + 2]
            hit = (d < BODY_RADIUS - tol) & (top > board + config.body_clearance)
            bad[np.nonzero(on)[0][hit]] = True
    return np.nonzero(bad)[0].tolist()


def max_step_excess(trace: Trace, config: SimConfig | None = None) -> float:
    """Largest horizontal displacement of the centre in one tick beyond what the wheels allow: the
    fastest wheel speed commanded so far times the control period (wheels never exceed their command:
    they follow it under an acceleration limit)."""
    dt = (config or SimConfig()).dt
    commanded = np.maximum(np.abs(trace.left.astype(float)), np.abs(trace.right.astype(float)))
    fastest = np.maximum.accumulate(commanded)
    step = np.hypot(*np.diff(trace.pose[:, :2], axis=0).T)
    allowed = fastest[:-1] / 1000.0 * dt
    return float(np.max(step - allowed)) if len(step) else 0.0
