"""A family of generated worlds beyond one ramp in a 6.4 m room (thesis §6.1: "experiments in many more
environments").

Each *kind* is a recipe for :func:`sim.world.generate.generate_world`'s layout: room size, how many and
how large the blocks are, interior walls with narrow doorways, how many boxes lie on the ramp. Every
world is checked solvable as before (the robot disc can drive on the floor from the start to the foot of
the ramp, through the doorways if there are any), and the same ``(seed, kind)`` always gives the same
world. ``mixed`` draws the kind from the seed, so a seed range covers the whole family.

``decoys`` worlds have two or three ramps: one is the hill (a free top edge ending in a drop, as in the
thesis), the others are **dead ends** — boards of the same slope range whose high end abuts a tall block
(a *backstop*, 0.15–0.30 m higher than the board's top edge, a little wider than the board), as a plank
leant against a crate: a robot driving up one meets the backstop with its bumper (the front cliff
sensors are 0.15 m ahead of the centre, the bumper 0.165 m) and never sees a drop, so the top cannot be
reached and the way on is back down (issue 11 item 3). The hill is checked as for every kind (foot and
top reachable); each decoy's foot must be reachable too (a decoy nobody can drive onto tests nothing),
and no decoy may stand in the hill's approach or drop zone.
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
    #: decoy ramps (dead ends against a backstop) besides the hill
    decoys: tuple[int, int] = (0, 0)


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
        WorldKind(
            "decoys",
            "7–12 m rooms with two or three ramps: one the hill, the others dead ends whose high end "
            "abuts a tall block",
            room=(7.0, 12.0),
            blocks=(2, 6),
            block_size=(0.2, 1.0),
            block_height=(0.15, 0.5),
            decoys=(1, 2),
        ),
    )
}
#: the kind is drawn from the seed
MIXED = "mixed"
FAMILY_NAMES: tuple[str, ...] = (*KINDS, MIXED)


def kind_for(seed: int, family: str) -> WorldKind:
    """The kind a seed of ``family`` builds (``mixed``: drawn from the seed, the same for every attempt;
    each of the kinds with probability 1/5, so decoy worlds are a fifth of a mixed range)."""
    if family != MIXED:
        return KINDS[family]
    rng = np.random.default_rng(np.random.SeedSequence([seed & 0xFFFFFFFFFFFFFFFF, 0x6B696E64]))
    names = sorted(KINDS)
    return KINDS[names[int(rng.integers(len(names)))]]
