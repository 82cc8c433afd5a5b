"""The built-in bounce controller: a vectorised random-bounce search (the simulator's reference
load, and a controller that needs no statechart).

Per robot: **drive** forward at 200 mm/s; on a bump or any cliff sensor, **backup** 0.1 m (by the
odometer ``distance``; at most 100 control periods, in case something behind blocks it), then
**turn** in place by a seeded-random angle (45…180°, random side), then drive again. The phase is
always PHASE_SEARCH. One numba kernel steps the whole batch.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numba import njit

from sim.interface import PHASE_SEARCH

DRIVE, BACKUP, TURN = 0, 1, 2
STATE_NAMES = ("drive", "backup", "turn")
FIRED_NAMES = ("", "drive->backup", "backup->turn", "turn->drive")
DRIVE_SPEED = 200
TURN_SPEED = 150
BACKUP_MM = 100.0
BACKUP_MAX_TICKS = 100
POOL = 64


@njit(cache=True)
def _step(rec: np.ndarray, active: np.ndarray, mode: np.ndarray, progress: np.ndarray, ticks: np.ndarray,
          target: np.ndarray, fired: np.ndarray, pool: np.ndarray, used: np.ndarray, left: np.ndarray,
          right: np.ndarray) -> int:
    """Advance every active robot; returns the largest pool index used (for refills)."""
    top = 0
    for i in range(mode.shape[0]):
        fired[i] = 0
        if not active[i]:
            continue
        r = rec[i]
        m = mode[i]
        if m == DRIVE:
            hit = r["bumpLeft"] or r["bumpRight"]
            cliff = r["cliffLeft"] or r["cliffFrontLeft"] or r["cliffFrontRight"] or r["cliffRight"]
            if hit or cliff:
                mode[i], progress[i], ticks[i], fired[i] = BACKUP, 0.0, 0, 1
        elif m == BACKUP:
            progress[i] += abs(r["distance"])
            ticks[i] += 1
            if progress[i] >= BACKUP_MM or ticks[i] >= BACKUP_MAX_TICKS:
                mode[i], progress[i], fired[i] = TURN, 0.0, 2
                target[i] = pool[i, used[i]]
                used[i] += 1
        else:
            progress[i] += r["angle"]
            if abs(progress[i]) >= abs(target[i]):
                mode[i], fired[i] = DRIVE, 3
        m = mode[i]
        if m == DRIVE:
            left[i], right[i] = DRIVE_SPEED, DRIVE_SPEED
        elif m == BACKUP:
            left[i], right[i] = -DRIVE_SPEED, -DRIVE_SPEED
        elif target[i] >= 0:
            left[i], right[i] = -TURN_SPEED, TURN_SPEED
        else:
            left[i], right[i] = TURN_SPEED, -TURN_SPEED
        top = max(top, used[i])
    return top


class BounceController:
    """A batch of ``n`` bounce controllers; robot ``i`` draws its turns from ``seeds[i]``
    (default ``seed + i``)."""

    def __init__(self, n: int, *, seed: int = 0, seeds: Sequence[int] | None = None) -> None:
        self.n = int(n)
        self.mode = np.zeros(self.n, dtype=np.int64)
        self.progress = np.zeros(self.n)
        self.ticks = np.zeros(self.n, dtype=np.int64)
        self.target = np.zeros(self.n)
        self._fired = np.zeros(self.n, dtype=np.int64)
        self.left = np.zeros(self.n, dtype=np.int16)
        self.right = np.zeros(self.n, dtype=np.int16)
        self._phases = np.full(self.n, PHASE_SEARCH, dtype=np.int8)
        self.reseed(list(seeds) if seeds is not None else [seed + i for i in range(self.n)])

    def reseed(self, seeds: Sequence[int]) -> None:
        """Restart every robot in **drive** with its own seed (the mission runner calls this)."""
        self._rngs = [np.random.default_rng(np.random.SeedSequence([int(s) & 0xFFFFFFFF, 0xB0]))
                      for s in seeds]
        self.pool = np.zeros((self.n, POOL))
        self.used = np.zeros(self.n, dtype=np.int64)
        for i in range(self.n):
            self._draw(i)
        self.mode[:] = DRIVE
        self.progress[:] = 0.0

    def _draw(self, i: int) -> None:
        rng = self._rngs[i]
        self.pool[i] = rng.uniform(45.0, 180.0, POOL) * rng.choice([-1.0, 1.0], POOL)
        self.used[i] = 0

    def step(self, inputs: np.ndarray, active: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        top = _step(inputs, active, self.mode, self.progress, self.ticks, self.target, self._fired, self.pool,
                    self.used, self.left, self.right)
        if top >= POOL - 1:
            for i in np.nonzero(self.used >= POOL - 1)[0]:
                self._draw(int(i))
        return self.left, self.right

    def phases(self) -> np.ndarray:
        return self._phases

    def states(self) -> list[str]:
        return [STATE_NAMES[m] for m in self.mode]

    def fired(self) -> list[str]:
        return [FIRED_NAMES[f] for f in self._fired]
