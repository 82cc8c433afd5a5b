"""A family of generated worlds beyond one ramp in a 6.4 m room (thesis §6.1: "experiments in many more
environments").

Each *kind* is a recipe for :func:`sim.world.generate.generate_world`'s layout: room size, how many and
how large the blocks are, interior walls with narrow doorways, how many boxes lie on the ramp. Every
world is checked solvable as before (the robot disc can drive on the floor from the start to the foot of
the ramp, through the doorways if there are any), and the same ``(seed, kind)`` always gives the same
world. ``mixed`` draws the kind from the seed, so a seed range covers the whole family.

Several ramps (one the hill, the others dead ends) are not in the family yet: the referee would first
have to tell the hill from a decoy (see the README, "Worlds").
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class WorldKind:
    """The recipe of one kind of world; ranges are drawn uniformly from the world's seed."""

    name: str
    description: str
    #: room width and depth (m), each drawn from this range
    room: tuple[float, float]
    #: number of free-standing blocks
    blocks: tuple[int, int]
    #: longer side of a block footprint (m); the shorter side is 0.2–0.7 of it
    block_size: tuple[float, float]
    #: block heights (m)
    block_height: tuple[float, float]
    #: interior walls crossing the room, each with one doorway
    partitions: tuple[int, int] = (0, 0)
    #: doorway width (m); the robot is 0.33 m wide (SPEC §3)
    doorway: tuple[float, float] = (0.55, 0.9)
    #: boxes lying on the ramp (0.3 × 0.3 × 0.2 m, like CyberSim's Support_O2)
    boxes_on_ramp: tuple[int, int] = (0, 1)


KINDS: dict[str, WorldKind] = {
    k.name: k
    for k in (
        WorldKind(
            "classic",
            "the thesis's setting: a 6.4 m room, a few small blocks, one ramp (what `worlds generate` "
            "made before the family existed, with its block sizes)",
            room=(6.4, 6.4),
            blocks=(4, 4),
            block_size=(0.2, 0.9),
            block_height=(0.15, 0.5),
        ),
        WorldKind(
            "large",
            "rooms of 8–15 m with many and larger blocks",
            room=(8.0, 15.0),
            blocks=(6, 16),
            block_size=(0.3, 1.6),
            block_height=(0.15, 0.6),
        ),
        WorldKind(
            "passages",
            "7–12 m rooms split by one or two interior walls, each with one narrow doorway (0.45–0.7 m)",
            room=(7.0, 12.0),
            blocks=(2, 6),
            block_size=(0.2, 1.0),
            block_height=(0.15, 0.5),
            partitions=(1, 2),
            doorway=(0.45, 0.7),
        ),
        WorldKind(
            "cluttered-ramp",
            "6–9 m rooms whose ramp carries one to three boxes",
            room=(6.0, 9.0),
            blocks=(3, 8),
            block_size=(0.2, 1.0),
            block_height=(0.15, 0.5),
            boxes_on_ramp=(1, 3),
        ),
    )
}
#: the kind is drawn from the seed
MIXED = "mixed"
FAMILY_NAMES: tuple[str, ...] = (*KINDS, MIXED)


def kind_for(seed: int, family: str) -> WorldKind:
    """The kind a seed of ``family`` builds (``mixed``: drawn from the seed, the same for every attempt)."""
    if family != MIXED:
        return KINDS[family]
    rng = np.random.default_rng(np.random.SeedSequence([seed & 0xFFFFFFFFFFFFFFFF, 0x6B696E64]))
    names = sorted(KINDS)
    return KINDS[names[int(rng.integers(len(names)))]]
