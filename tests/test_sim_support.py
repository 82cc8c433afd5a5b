"""Worlds built in code and small controllers shared by the simulator tests (no tests here)."""

from __future__ import annotations

import math

import numpy as np

from sim.controllers import ScriptedController
from sim.interface import PHASE_SEARCH
from sim.world.model import Box, Solid, StartPose, World

#: the CyberSim ramp's slope (SPEC §3)
TILT = math.radians(11.17)
RAMP_FOOT_X = 1.0
RAMP_LENGTH = 2.0
RAMP_WIDTH = 1.5
RAMP_THICKNESS = 0.01
ORIGIN = StartPose(0.0, 0.0, 0.0)
BEFORE_RAMP = StartPose(0.5, 0.0, 0.0)


def open_world(start: StartPose = ORIGIN) -> World:
    return World(name="open", arena=(-5.0, -5.0, 5.0, 5.0), start=start)


def wall_world(start: StartPose = ORIGIN, *, wall_x: float = 1.0) -> World:
    """A wall whose face is the line x = wall_x (0.2 m thick, 0.3 m high)."""
    face = ((wall_x, -3.0), (wall_x + 0.2, -3.0), (wall_x + 0.2, 3.0), (wall_x, 3.0))
    wall = Solid(name="wall", footprint=face, height=0.3)
    return World(name="wall", arena=(-5.0, -5.0, 5.0, 5.0), start=start, solids=(wall,))


def ramp_box(*, foot_x: float = RAMP_FOOT_X, tilt: float = TILT) -> Box:
    """A board rising along +x whose top face meets the floor at x = foot_x, centred on y = 0."""
    angle = -tilt  # rotation about +y by -tilt maps local +x to (cos, 0, sin)
    c, s = math.cos(angle), math.sin(angle)
    rot = np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])
    low_top = rot @ np.array([-RAMP_LENGTH / 2, 0.0, RAMP_THICKNESS / 2])
    centre = np.array([foot_x, 0.0, 0.0]) - low_top
    return Box(name="ramp", position=tuple(float(c) for c in centre), axis=(0.0, 1.0, 0.0), angle=angle,
               size=(RAMP_LENGTH, RAMP_WIDTH, RAMP_THICKNESS), role="ramp")


def ramp_world(start: StartPose = BEFORE_RAMP, *, tilt: float = TILT) -> World:
    return World(name="ramp", arena=(-5.0, -5.0, 5.0, 5.0), start=start, boxes=(ramp_box(tilt=tilt),))


def ramp_point(u: float, v: float, *, tilt: float = TILT) -> tuple[float, float]:
    """Floor x, y below the ramp face point (u up the slope from the foot, v across from the centre)."""
    return RAMP_FOOT_X + u * math.cos(tilt), v


def script(*segments: tuple[float, int, int, int], n: int = 1, dt: float = 0.015) -> ScriptedController:
    return ScriptedController(list(segments), n=n, dt=dt)


def drive(speed: int, seconds: float = 1e9, *, phase: int = PHASE_SEARCH) -> tuple[float, int, int, int]:
    return (seconds, speed, speed, phase)
