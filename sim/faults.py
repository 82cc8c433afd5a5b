"""Sensor fault profiles (thesis 4.4), seeded per robot.

The thesis observed in CyberSim: bumpers that fire with no obstacle ahead but one close *behind*,
a wall IR sensor whose detection distance "varies significantly", wheel-drop sensors that sometimes
miss a wheel in the air, and a noisy accelerometer (3.2.3: "the z variable seems to be very noisy").

Each robot draws its own random numbers from ``numpy.random.default_rng(SeedSequence([seed, 0xFA]))``
in blocks of :data:`BLOCK` ticks, so a robot's noise depends only on its seed, never on the batch.
Per tick and robot the engine reads :data:`CHANNELS` numbers: three standard normals for the
accelerometer, one normal for the IR range factor, and three uniforms (spurious bump, which bumper,
missed wheel drop).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from hillclimb.errors import SimulationError

BLOCK = 256
CHANNELS = 7


@dataclass(frozen=True)
class FaultProfile:
    """Rates and magnitudes of the simulated sensor faults (all zero = ``clean``).

    :param accel_noise_sd: Gaussian noise on accelerometer x and y, g.
    :param accel_z_noise_sd: Gaussian noise on accelerometer z, g.
    :param spurious_bump_rate: per-tick probability of a false bumper reading while an obstacle is
        within ``spurious_bump_range`` behind the robot (rear half of the body).
    :param spurious_bump_range: gap between the body and an obstacle behind that triggers it, m.
    :param wall_range_sd: per-tick log-normal spread of the wall IR's apparent distance (0.25 ≈ ±25 %).
    :param missed_wheeldrop_rate: per-tick probability that a wheel in the air reads as on the ground.
    """

    name: str = "clean"
    accel_noise_sd: float = 0.0
    accel_z_noise_sd: float = 0.0
    spurious_bump_rate: float = 0.0
    spurious_bump_range: float = 0.05
    wall_range_sd: float = 0.0
    missed_wheeldrop_rate: float = 0.0

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            if f.name == "name":
                continue
            value = getattr(self, f.name)
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) \
                    or value < 0:
                raise SimulationError(f"expected a non-negative number, got {value!r}",
                                      field=f"faults.{f.name}")
        for name in ("spurious_bump_rate", "missed_wheeldrop_rate"):
            if getattr(self, name) > 1:
                raise SimulationError("a probability is at most 1", field=f"faults.{name}")

    @classmethod
    def named(cls, name: str) -> FaultProfile:
        """The built-in profiles: ``clean`` (no faults, no noise) and ``thesis`` (thesis 4.4)."""
        if name == "clean":
            return cls()
        if name == "thesis":
            return cls(name="thesis", accel_noise_sd=0.01, accel_z_noise_sd=0.03, spurious_bump_rate=0.05,
                       spurious_bump_range=0.05, wall_range_sd=0.25, missed_wheeldrop_rate=0.1)
        raise SimulationError(f"unknown fault profile {name!r} (known: clean, thesis)", field="faults")

    @property
    def is_clean(self) -> bool:
        return all(getattr(self, f.name) == 0 for f in dataclasses.fields(self)
                   if f.name not in ("name", "spurious_bump_range"))

    def to_dict(self) -> dict[str, float | str]:
        return dataclasses.asdict(self)

    def as_array(self) -> np.ndarray:
        """The rates in the order the kernels read them."""
        return np.array([self.accel_noise_sd, self.accel_z_noise_sd, self.spurious_bump_rate,
                         self.spurious_bump_range, self.wall_range_sd, self.missed_wheeldrop_rate])


def resolve(faults: FaultProfile | str) -> FaultProfile:
    """A profile from a profile or its name."""
    return faults if isinstance(faults, FaultProfile) else FaultProfile.named(faults)


class NoiseSource:
    """Per-robot random blocks: ``block`` is ``(n, BLOCK, CHANNELS)``; refilled when used up."""

    def __init__(self, seeds: list[int], *, enabled: bool) -> None:
        self.enabled = enabled
        self._rngs = [np.random.default_rng(np.random.SeedSequence([int(s) & 0xFFFFFFFF, 0xFA]))
                      for s in seeds]
        # a clean profile reads one zero row forever (rates are zero, so zeros change nothing)
        self.block = np.zeros((len(seeds), BLOCK if enabled else 1, CHANNELS))
        self.row = BLOCK
        self.refill()

    def refill(self) -> None:
        """Draw the next block for every robot (always for all, so each robot's stream is fixed)."""
        if not self.enabled:
            self.row = 0
            return
        for i, rng in enumerate(self._rngs):
            self.block[i, :, :4] = rng.standard_normal((BLOCK, 4))
            self.block[i, :, 4:] = rng.random((BLOCK, 3))
        self.row = 0

    def take(self) -> int:
        """The row index to use this tick (refilling first when the block is used up)."""
        if not self.enabled:
            return 0
        if self.row >= BLOCK:
            self.refill()
        row = self.row
        self.row += 1
        return row
