"""The world model every part of the simulator reads.

Frame: world x/y horizontal in metres, z up, floor at z = 0 (CyberSim's frame). Headings are radians,
counter-clockwise from world +x, and give the direction of the robot's *forward* axis (body +y in
CyberSim's body frame).

A world is a floor inside an arena rectangle, static **solids** (vertical prisms standing on the
floor: walls, blocks — what an STL scene holds), and oriented **boxes** (CyberSim ``3D_Physics_Box``
objects). A box with ``role: ramp`` is a tilted board whose top face can be driven on; a box with
``role: block`` is an obstacle (lying on the floor, or on a ramp).
Exactly one ramp is **the hill** (the one the mission is about, issue 11 item 3); any others are
decoys, dead ends whose top cannot be reached or must not be taken for the hill. A world's only ramp is
its hill; with several, exactly one says ``hill=True`` (:func:`hill_problem`).
A world may also carry drivable mesh **terrain** (:class:`~sim.terrain.Terrain`, a height field):
then the floor is that ground instead of the plane z = 0.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass, field, replace
from typing import Literal

import numpy as np
from shapely.geometry import Point, Polygon

from sim.robot import BODY_RADIUS
from sim.terrain import Terrain

#: what a box is for: a drivable tilted board or an obstacle.
BoxRole = Literal["ramp", "block"]


def vector3(values: Iterable[float]) -> tuple[float, float, float]:
    """Three coordinates (a numpy array or any iterable) as a tuple of Python floats."""
    x, y, z = (float(c) for c in values)
    return (x, y, z)


@dataclass(frozen=True)
class Solid:
    """A vertical prism from the floor up to ``height``: a wall or a block of the static scene.

    :param footprint: simple polygon, counter-clockwise, world metres.
    """

    name: str
    footprint: tuple[tuple[float, float], ...]
    height: float


@dataclass(frozen=True)
class Box:
    """An oriented box: centre ``position``, rotation of ``angle`` radians about unit ``axis``, edge
    lengths ``size`` along its local x, y, z axes (CyberSim's ``Length X/Y/Z``)."""

    name: str
    position: tuple[float, float, float]
    axis: tuple[float, float, float]
    angle: float
    size: tuple[float, float, float]
    role: BoxRole = "block"
    #: a ramp: the hill (True) or a decoy (False); None = not said (the only ramp of a world is its hill)
    hill: bool | None = None

    def rotation(self) -> np.ndarray:
        """3×3 rotation matrix (Rodrigues) from box-local to world."""
        ax = np.asarray(self.axis, dtype=float)
        norm = float(np.linalg.norm(ax))
        if norm == 0.0 or self.angle == 0.0:
            return np.eye(3)
        kx, ky, kz = ax / norm
        k = np.array([[0.0, -kz, ky], [kz, 0.0, -kx], [-ky, kx, 0.0]])
        return np.eye(3) + math.sin(self.angle) * k + (1.0 - math.cos(self.angle)) * (k @ k)

    def corners(self) -> np.ndarray:
        """The 8 corners in world coordinates, shape (8, 3)."""
        half = np.asarray(self.size, dtype=float) / 2.0
        signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], dtype=float)
        return (signs * half) @ self.rotation().T + np.asarray(self.position, dtype=float)

    def top_face(self) -> RampFace:
        """The face whose outward normal points most upward, as a plane patch."""
        rot = self.rotation()
        half = np.asarray(self.size, dtype=float) / 2.0
        # the local axis whose world image has the largest |z| is the face normal
        k = int(np.argmax(np.abs(rot[2, :])))
        sign = 1.0 if rot[2, k] > 0 else -1.0
        normal = sign * rot[:, k]
        centre = np.asarray(self.position, dtype=float) + normal * half[k]
        i, j = [a for a in range(3) if a != k]
        a_dir, b_dir = rot[:, i], rot[:, j]
        # e_u: the in-face axis pointing most uphill; e_v completes a right-handed (e_u, e_v, normal)
        up_a, up_b = a_dir[2], b_dir[2]
        if abs(up_a) >= abs(up_b):
            e_u, length = a_dir * (1.0 if up_a >= 0 else -1.0), 2 * half[i]
            e_v_raw, width = b_dir, 2 * half[j]
        else:
            e_u, length = b_dir * (1.0 if up_b >= 0 else -1.0), 2 * half[j]
            e_v_raw, width = a_dir, 2 * half[i]
        e_v = np.cross(normal, e_u)
        e_v /= np.linalg.norm(e_v)
        del e_v_raw
        origin = centre - e_u * (length / 2.0) - e_v * (width / 2.0)
        return RampFace(
            name=self.name,
            origin=vector3(origin),
            e_u=vector3(e_u),
            e_v=vector3(e_v),
            normal=vector3(normal),
            length=float(length),
            width=float(width),
        )


@dataclass(frozen=True)
class RampFace:
    """The drivable top face of a ramp board: the rectangle ``origin + u·e_u + v·e_v`` for
    ``0 ≤ u ≤ length``, ``0 ≤ v ≤ width``. ``e_u`` points up the slope; the edge ``u = 0`` is the low
    end (where the board meets the floor), ``u = length`` the top edge (a drop)."""

    name: str
    origin: tuple[float, float, float]
    e_u: tuple[float, float, float]
    e_v: tuple[float, float, float]
    normal: tuple[float, float, float]
    length: float
    width: float
    #: the hill of its world (True) or a decoy ramp (False); see :meth:`World.ramps`
    hill: bool = True

    @property
    def tilt(self) -> float:
        """Slope angle in radians (angle between the face normal and world z)."""
        return math.acos(max(-1.0, min(1.0, self.normal[2])))

    def point(self, u: float, v: float) -> np.ndarray:
        """World point of face coordinates (u, v)."""
        return np.asarray(self.origin) + u * np.asarray(self.e_u) + v * np.asarray(self.e_v)

    def corners(self) -> np.ndarray:
        """World corners (4, 3): low-left, low-right, top-right, top-left (u, v order)."""
        return np.array([self.point(0, 0), self.point(0, self.width), self.point(self.length, self.width),
                         self.point(self.length, 0)])

    @property
    def top_height(self) -> float:
        """Height of the top edge above the floor, metres."""
        return float(self.point(self.length, 0)[2])

    def floor_u(self, v: float | None = None) -> float:
        """Face coordinate ``u`` where the line ``v`` (default: the centre line) of the face meets the
        floor (z = 0), clipped to ``[0, length]``: the CyberSim board's low end sinks into the floor, so
        the drivable ramp starts here. 0 when the low end is above the floor."""
        v = self.width / 2.0 if v is None else v
        z0 = self.origin[2] + v * self.e_v[2]
        if self.e_u[2] <= 0.0:
            return 0.0
        return float(min(self.length, max(0.0, -z0 / self.e_u[2])))

    def foot(self) -> np.ndarray:
        """World point (3,) where the centre line of the face meets the floor: the foot of the ramp."""
        return self.point(self.floor_u(), self.width / 2.0)


@dataclass(frozen=True)
class StartPose:
    """Robot start: centre (x, y) on the floor and heading (radians, CCW from world +x)."""

    x: float
    y: float
    heading: float


@dataclass(frozen=True)
class World:
    """A complete world. ``arena`` is (xmin, ymin, xmax, ymax) of the floor, metres."""

    name: str
    arena: tuple[float, float, float, float]
    start: StartPose
    solids: tuple[Solid, ...] = ()
    boxes: tuple[Box, ...] = ()
    source: str | None = None
    notes: tuple[str, ...] = field(default=())
    #: drivable mesh terrain (a height field, :mod:`sim.terrain`), or None: a flat floor
    terrain: Terrain | None = None

    def ramps(self) -> tuple[RampFace, ...]:
        """The top faces of the ramp boards, in box order, each marked the hill or a decoy (a world's
        only ramp is its hill unless it says otherwise)."""
        boards = [b for b in self.boxes if b.role == "ramp"]
        return tuple(replace(b.top_face(), hill=is_hill(b, len(boards))) for b in boards)

    def hill(self) -> RampFace | None:
        """The hill ramp's top face (None: the world has no ramp, or no ramp is its hill)."""
        return next((f for f in self.ramps() if f.hill), None)

    def blocks(self) -> tuple[Box, ...]:
        return tuple(b for b in self.boxes if b.role == "block")


def is_hill(board: Box, n_ramps: int) -> bool:
    """Whether ramp ``board`` of a world with ``n_ramps`` ramps is its hill: as it says, else only if it
    is the world's only ramp."""
    return board.hill if board.hill is not None else n_ramps == 1


def start_problem(start: StartPose, solids: Iterable[Solid]) -> str | None:
    """What is wrong with a start pose among the world's ``solids``, or None: the robot's body (radius
    ``sim.robot.BODY_RADIUS``) must stand clear of every solid. A centre inside a block is a robot that
    cannot be there (the wall IR, for one, assumes it starts outside every solid, sim/scene.py); a body
    overlapping one would be pushed out on the first step, a jump no wheel made."""
    centre = Point(start.x, start.y)
    for solid in solids:
        footprint = Polygon(solid.footprint)
        if footprint.contains(centre):
            return f"the start ({start.x:g}, {start.y:g}) is inside solid {solid.name!r}"
        gap = footprint.distance(centre)
        if gap < BODY_RADIUS:
            return (f"the robot's body (radius {BODY_RADIUS:g} m) at the start ({start.x:g}, {start.y:g}) "
                    f"overlaps solid {solid.name!r} ({gap:.3f} m from its centre)")
    return None


def hill_problem(boxes: Iterable[Box]) -> tuple[int, str] | None:
    """What is wrong with the hill/decoy marks of a world's ``boxes``, as (index of the box to blame,
    message), or None. Rules: ``hill`` is for ramps only; a world's only ramp is its hill (it may not say
    ``hill: false``); a world with several ramps marks exactly one ``hill: true``."""
    boxes = list(boxes)
    ramps = [i for i, b in enumerate(boxes) if b.role == "ramp"]
    for i, b in enumerate(boxes):
        if b.role != "ramp" and b.hill is not None:
            return i, f"hill is only for ramps (box {b.name!r} is a {b.role})"
    if len(ramps) == 1:
        i = ramps[0]
        if boxes[i].hill is False:
            return i, (f"ramp {boxes[i].name!r} is the world's only ramp, so it is the hill: remove "
                       "hill: false (a world needs one hill)")
        return None
    if len(ramps) > 1:
        hills = [i for i in ramps if boxes[i].hill]
        names = ", ".join(repr(boxes[i].name) for i in ramps)
        if not hills:
            return ramps[0], (f"the world has {len(ramps)} ramps ({names}): exactly one must say "
                              "hill: true (the others are decoys, hill: false), found none")
        if len(hills) > 1:
            return hills[1], (f"the world has {len(ramps)} ramps ({names}): exactly one may say hill: "
                              f"true, found {len(hills)} ({', '.join(repr(boxes[i].name) for i in hills)})")
    return None
