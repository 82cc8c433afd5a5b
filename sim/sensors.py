"""Sensor models: fill one :data:`~sim.interface.INPUTS_DTYPE` record from the robot state.

* **Wall IR** — a ray from the CyberSim mount (−0.04, 0.00), i.e. 4 cm left of the centre, 45°
  forward-right, range 4 m, against the ``IR`` segments of the robot's surface (walls, blocks, and
  ramps seen from the floor, see :mod:`sim.scene`). With ``g`` the distance along the ray beyond the
  body rim (the ray leaves the body 0.191 m from its mount):

      wallSignal = round(4095 · (k / (k + g))²),  k = :data:`IR_K` = 0.075 m;  0 beyond 4 m.

  An obstacle touching the body where the ray leaves it reads 4095. A wall straight ahead at a bumper
  gap ``b`` gives ``g = 0.042 + √2·b``: 1668 when touching the bumper, ≈ 500 at
  b = 7 cm (the thesis's "obstacle close" threshold), ≈ 150 at b = 19 cm (the default boolean
  ``wall`` threshold, ``SimConfig.wall_threshold``). The ``thesis`` fault profile scales ``g`` by a
  slowly varying log-normal factor (thesis 4.4: the detection distance "varies significantly"; see
  :mod:`sim.faults`).
* **Cliff sensors** (left, front-left, front-right, right) — depth ``d`` of the ground below the
  sensor point relative to the robot's surface (off a ramp's side or top edge: the ramp's height
  there; elsewhere 0). ``cliff* = d > cliff_depth``; signal = ``round(1500 · max(0, 1 − d / 0.05))``
  (1500 on the ground, falling to 0 at 5 cm of drop).
* **Wheel drops** — left, right wheel and caster contact points, same depth test with
  ``wheel_drop_depth``; the ``thesis`` profile misses a dropped wheel with some probability.
* **Bumpers** — from the contact directions, see :func:`sim.contacts.touch_scan`; the ``thesis``
  profile fires a random bumper now and then while an obstacle is close behind (thesis 4.4).
* **Accelerometer** — specific force in the body frame, in g: x forward, y left, z up. Gravity's
  projection (on a plane tilted by θ, x² + y² = sin²θ for every heading) plus the robot's own
  acceleration: wheel acceleration along x, centripetal v·ω along y, and a collision's deceleration
  for ``contact_decel_time`` (see :mod:`sim.contacts`); plus Gaussian noise of the fault profile.
* **Buttons** — ``play``/``advance`` held during the press intervals of ``SimConfig``.
* **Odometry** — ``distance``/``angle``: mm / deg since the last tick from the wheels' actual
  motion (forward component of the displacement, rotation from the wheel difference), reported as
  differences of the rounded running totals so sums never drift. ``netDistance``/``netAngle``:
  ``thesis`` = Σ|distance| and the running angle wrapped to −180…180; ``lab`` = signed sums.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numba import njit

from sim.config import C_BOTH, C_CLIFF, C_ODO, C_TBOTH, C_WDROP, C_WTHR
from sim.contacts import ray_cast, touch_scan
from sim.kinematics import (
    S_ACCF,
    S_IMPF,
    S_IMPL,
    S_IMPT,
    S_NETD,
    S_OMEGA,
    S_REPA,
    S_REPD,
    S_SURF,
    S_U,
    S_V,
    S_VLIN,
    plane_height,
)
from sim.robot import GRAVITY, WALL_SENSOR_RANGE, wall_ray_body_exit
from sim.scene import R_LEN, R_WID
from sim.terrain import bumps as terrain_bumps
from sim.terrain import depth as terrain_depth
from sim.terrain import has_terrain
from sim.terrain import ray as terrain_ray

IR_K = 0.075
RAY_EXIT = wall_ray_body_exit()
CLIFF_F = np.array([0.07, 0.15, 0.15, 0.07])
CLIFF_L = np.array([0.14, 0.04, -0.04, -0.14])
WHEEL_F = np.array([0.0, 0.0, 0.13])
WHEEL_L = np.array([0.12, -0.12, 0.0])
# fault vector columns (FaultProfile.as_array)
F_ACC, F_ACCZ, F_BUMP, F_BUMPR, F_WALL, F_WDROP = range(6)


@njit(cache=True)
def drop_depth(surf: int, ramps: np.ndarray, u: float, v: float) -> float:
    """How far the ground below surface point (u, v) lies below the robot's surface."""
    if surf == 0:
        return 0.0
    ramp = ramps[surf - 1]
    if u <= ramp[R_LEN] and 0.0 <= v <= ramp[R_WID]:
        return 0.0
    return plane_height(ramp, u, v)


@njit(cache=True)
def wall_signal(gap: float) -> int:
    if gap < 0.0:
        gap = 0.0
    return int(math.floor(4095.0 * (IR_K / (IR_K + gap)) ** 2 + 0.5))


@njit(cache=True, inline="always")
def cliff_signal(depth: float) -> int:
    """The cliff sensor's analog signal over ground ``depth`` m below the robot's surface (1500 on it,
    falling to 0 at 5 cm)."""
    return int(math.floor(1500.0 * max(0.0, 1.0 - max(0.0, depth) / 0.05) + 0.5))


@njit(cache=True, inline="always")
def _probes(r: Any, surf: int, terrain: bool, px: float, py: float, c: float, s: float, cfg: np.ndarray,
            pose: np.ndarray, ramps: np.ndarray, missed: bool) -> None:
    """The cliff signals and flags and the wheel-drop flags of record ``r`` from the depths below the
    seven probe points (a ramp, or mesh terrain, under the robot)."""
    for k in range(4):
        fk, lk = CLIFF_F[k], CLIFF_L[k]
        qx, qy = px + c * fk - s * lk, py + s * fk + c * lk
        d = terrain_depth(cfg, pose, qx, qy) if terrain else drop_depth(surf, ramps, qx, qy)
        sig = cliff_signal(d)
        flag = 1 if d > cfg[C_CLIFF] else 0
        if k == 0:
            r["cliffLeft"], r["cliffLeftSignal"] = flag, sig
        elif k == 1:
            r["cliffFrontLeft"], r["cliffFrontLeftSignal"] = flag, sig
        elif k == 2:
            r["cliffFrontRight"], r["cliffFrontRightSignal"] = flag, sig
        else:
            r["cliffRight"], r["cliffRightSignal"] = flag, sig
    for k in range(3):
        fk, lk = WHEEL_F[k], WHEEL_L[k]
        qx, qy = px + c * fk - s * lk, py + s * fk + c * lk
        d = terrain_depth(cfg, pose, qx, qy) if terrain else drop_depth(surf, ramps, qx, qy)
        flag = 1 if d > cfg[C_WDROP] and not missed else 0
        if k == 0:
            r["wheeldropLeft"] = flag
        elif k == 1:
            r["wheeldropRight"] = flag
        else:
            r["wheeldropCaster"] = flag


@njit(cache=True, inline="always")
def sense(state: np.ndarray, pose: np.ndarray, segs: np.ndarray, bounds: np.ndarray, index: np.ndarray,
          ramps: np.ndarray, cfg: np.ndarray, faults: np.ndarray, noise: np.ndarray, rec: np.ndarray, i: int,
          play: int, advance: int, c: float, s: float) -> None:
    """Fill ``rec[i]`` from robot state row ``state`` and its 3-D frame ``pose`` (see ``frame``);
    ``c``, ``s``: cosine and sine of the heading (from ``frame``)."""
    surf = int(state[S_SURF])
    px, py = state[S_U], state[S_V]
    r = rec[i]
    # wall IR: mount 4 cm left of centre, ray 45° forward-right
    ox, oy = px - s * 0.04, py + c * 0.04
    dx, dy = (c + s) * 0.7071067811865476, (s - c) * 0.7071067811865476
    t = ray_cast(ox, oy, dx, dy, segs, bounds[surf, 1], bounds[surf, 3], WALL_SENSOR_RANGE, index,
                 2 * surf + 1)
    terrain = has_terrain(cfg) and surf == 0  # mesh terrain under the robot (sim.terrain)
    if terrain:
        t = min(t, terrain_ray(cfg, pose, WALL_SENSOR_RANGE))
    signal = 0
    if t <= WALL_SENSOR_RANGE:
        gap = (t - RAY_EXIT) * math.exp(faults[F_WALL] * noise[3])
        signal = wall_signal(gap)
    r["wallSignal"] = signal
    r["wall"] = 1 if signal > cfg[C_WTHR] else 0
    # bumpers
    left, right, behind = touch_scan(px, py, c, s, segs, bounds[surf, 0], bounds[surf, 2], cfg[C_BOTH],
                                     cfg[C_TBOTH], faults[F_BUMPR], index, 2 * surf)
    if terrain:
        t_left, t_right = terrain_bumps(cfg, px, py, c, s, cfg[C_BOTH])
        left, right = left or t_left, right or t_right
    if behind and noise[4] < faults[F_BUMP]:
        if noise[5] < 0.5:
            left = True
        else:
            right = True
    r["bumpLeft"] = 1 if left else 0
    r["bumpRight"] = 1 if right else 0
    # cliff sensors and wheel drops
    missed = noise[6] < faults[F_WDROP]
    if surf == 0 and not terrain:
        # on the flat floor every probe reads depth 0 (drop_depth): the same values without the
        # seven probe points (most robot-ticks; ~10 ns of the sensors)
        sig = cliff_signal(0.0)
        flag = 1 if cfg[C_CLIFF] < 0.0 else 0
        r["cliffLeft"], r["cliffLeftSignal"] = flag, sig
        r["cliffFrontLeft"], r["cliffFrontLeftSignal"] = flag, sig
        r["cliffFrontRight"], r["cliffFrontRightSignal"] = flag, sig
        r["cliffRight"], r["cliffRightSignal"] = flag, sig
        flag = 1 if cfg[C_WDROP] < 0.0 and not missed else 0
        r["wheeldropLeft"], r["wheeldropRight"], r["wheeldropCaster"] = flag, flag, flag
    else:
        _probes(r, surf, terrain, px, py, c, s, cfg, pose, ramps, missed)
    # accelerometer: (own acceleration + g·z) in the body frame, in g
    af = state[S_ACCF]
    al = state[S_VLIN] * state[S_OMEGA]
    if state[S_IMPT] > 0.0:
        af += state[S_IMPF]
        al += state[S_IMPL]
    r["accelX"] = (af + GRAVITY * pose[1, 2]) / GRAVITY + faults[F_ACC] * noise[0]
    r["accelY"] = (al + GRAVITY * pose[2, 2]) / GRAVITY + faults[F_ACC] * noise[1]
    r["accelZ"] = pose[3, 2] + faults[F_ACCZ] * noise[2]
    # buttons and odometry (S_REPD / S_REPA already hold this tick's rounded totals)
    r["play"] = play
    r["advance"] = advance
    if cfg[C_ODO] == 0:
        r["netDistance"] = int(state[S_NETD])
        a = state[S_REPA]
        r["netAngle"] = int(a - 360.0 * math.floor((a + 180.0) / 360.0))
    else:
        r["netDistance"] = int(state[S_REPD])
        r["netAngle"] = int(state[S_REPA])
