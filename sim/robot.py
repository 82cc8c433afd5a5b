"""Geometry and constants of the simulated iRobot Create (SPEC §3, CyberSim's robot model).

CyberSim's body frame is +x right, +y forward. The simulator works in (forward, left) body
coordinates instead, so every CyberSim point ``(x, y)`` becomes ``(forward, left) = (y, -x)`` here.
"""

from __future__ import annotations

import math

#: body cylinder (SPEC §3)
BODY_RADIUS = 0.165
BODY_HEIGHT = 0.08
BODY_MASS = 2.0
#: wheels at CyberSim x = ±0.12
WHEEL_TRACK = 0.24
WHEEL_RADIUS = 0.0317
MAX_WHEEL_SPEED_MM = 500.0
GRAVITY = 9.80665


def cybersim_point(x: float, y: float) -> tuple[float, float]:
    """CyberSim body point (+x right, +y forward) as (forward, left)."""
    return (y, -x)


#: cliff sensors, CyberSim (x, y): left, front-left, front-right, right (SPEC §3) -> (forward, left)
CLIFF_SENSORS: tuple[tuple[float, float], ...] = tuple(
    cybersim_point(x, y) for x, y in ((-0.14, 0.07), (-0.04, 0.15), (0.04, 0.15), (0.14, 0.07))
)
#: wheel contact points: left, right (CyberSim x = -0.12 / +0.12), caster (front, on the body rim)
WHEEL_POINTS: tuple[tuple[float, float], ...] = (
    cybersim_point(-WHEEL_TRACK / 2, 0.0), cybersim_point(WHEEL_TRACK / 2, 0.0), (0.13, 0.0),
)
#: wall IR sensor mount, CyberSim (-0.04, 0.00), looking 45° forward-right
WALL_SENSOR = cybersim_point(-0.04, 0.0)
WALL_SENSOR_DIRECTION = (math.cos(math.radians(-45.0)), math.sin(math.radians(-45.0)))
WALL_SENSOR_RANGE = 4.0


def wall_ray_body_exit() -> float:
    """Distance along the wall IR ray from its mount to the body rim (the IR curve starts there)."""
    mf, ml = WALL_SENSOR
    df, dl = WALL_SENSOR_DIRECTION
    b = mf * df + ml * dl
    c = mf * mf + ml * ml - BODY_RADIUS * BODY_RADIUS
    return -b + math.sqrt(b * b - c)
