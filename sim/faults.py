"""Sensor fault profiles (thesis 4.4), seeded per robot.

The ``thesis`` profile models each fault the thesis reports, at the rate its wording implies. It was
first built with every fault firing per 15 ms tick, which found the hill in 1 of 80 runs (C
controller, 40 mm/s, 40 jittered seeds in nhc1 and nhc3) where the thesis "managed to find the hill
in the majority of the experiments" (4.4). Each fault had its own way of breaking the controller:

* **Spurious bumps** — "there have been a number of occasions on which the control algorithm received
  a true value on one of its bumpers while there was no obstacle in front of it ... in all of these
  cases the robot did have an obstacle right behind it". A few occasions over the whole study make
  it a rare event: ``spurious_bump_rate`` = 2e-4 per tick (≈ one per 75 s spent within
  ``spurious_bump_range`` = 5 cm of an obstacle behind), one reading long. At 0.05 per tick it fired
  every 0.3 s; Bump Backup backs *towards* the obstacle behind, which kept it firing: ``stuck``.
* **Wall IR range** — "the distance at which this sensor detects obstacles seems to vary
  significantly": the apparent distance is scaled by ``exp(wall_range_sd · z)`` with ``z`` a
  unit-variance Gauss–Markov process of correlation time ``wall_range_time`` (10 s ≈ longer than one
  approach to a wall at 40 mm/s, so it is the *distance* that varies, from approach to approach).
  White noise per tick (the first version) made the boolean ``wall`` flicker near its threshold, so
  Test for Hill fell back to Drive at full speed into the wall: ``false_hill`` from the impact.
  An IR sensor reflects off the same surface at the same angle from one 15 ms sample to the next,
  so its error is correlated in time.
* **Wheel drops** — "the control algorithm did not always receive the correct value ... Luckily,
  this does not occur very often": ``missed_wheeldrop_rate`` = 2 % of the ticks with a wheel in the
  air read it as on the ground (the controllers do not read wheel drops; this only shows in traces).
* **Accelerometer** — 3.2.3: "the value of the z variable seems to be very noisy", which is why the
  thesis uses x² + y² instead: z gets 0.03 g, x and y a tenth of it, 0.003 g. The climb's up-direction
  search stops at the first reading that is not a new maximum (3.3.3), and while turning at 50 mm/s
  on the 11° ramp accelX changes by ≲ 0.0011 g per tick, so even this little noise often ends the
  search at once: the robot climbs in the direction it came in, and a diagonal entry (more common
  with the IR range varying) ends at a side edge — the thesis's climbs failed in several runs (the
  ``*`` of Tables 4.1–4.3). At 0.01 g (the first version) nearly every climb failed — which made
  0.003 g a value chosen for its outcome, not from a source. **Source: an estimate** (a tenth of
  z's); since issue 9 the climb's search smooths accelX and needs a 0.01 g drop, so it no longer
  hinges on single samples; ``hillclimb sweep sensitivity`` runs 0.003–0.02 g (README).

Each robot draws its own random numbers from ``numpy.random.default_rng(SeedSequence([seed, 0xFA]))``
in blocks of :data:`BLOCK` ticks, so a robot's noise depends only on its seed, never on the batch.
Per tick and robot the engine reads :data:`CHANNELS` numbers: three standard normals for the
accelerometer, the IR range process (unit variance, lag-one correlation ``wall_correlation(dt)``,
filtered on from a standard normal per tick), and three uniforms (spurious bump, which bumper,
missed wheel drop).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from hillclimb.errors import SimulationError
from sim.pcg64 import P_HI, P_INC_HI, P_INC_LO, P_LO, next_double, standard_normal, state_row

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
    :param wall_range_sd: log-normal spread of the wall IR's apparent distance (0.25 ≈ ±25 %).
    :param wall_range_time: correlation time of that spread, s (0 = independent every tick).
    :param missed_wheeldrop_rate: per-tick probability that a wheel in the air reads as on the ground.
    """

    name: str = "clean"
    accel_noise_sd: float = 0.0
    accel_z_noise_sd: float = 0.0
    spurious_bump_rate: float = 0.0
    spurious_bump_range: float = 0.05
    wall_range_sd: float = 0.0
    wall_range_time: float = 0.0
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
            # rates and their thesis quotes: see the module docstring
            return cls(name="thesis", accel_noise_sd=0.003, accel_z_noise_sd=0.03, spurious_bump_rate=2e-4,
                       spurious_bump_range=0.05, wall_range_sd=0.25, wall_range_time=10.0,
                       missed_wheeldrop_rate=0.02)
        raise SimulationError(f"unknown fault profile {name!r} (known: clean, thesis)", field="faults")

    @property
    def is_clean(self) -> bool:
        return all(getattr(self, f.name) == 0 for f in dataclasses.fields(self)
                   if f.name not in ("name", "spurious_bump_range", "wall_range_time"))

    def to_dict(self) -> dict[str, float | str]:
        return dataclasses.asdict(self)

    def wall_correlation(self, dt: float) -> float:
        """Lag-one correlation of the IR range process for control period ``dt`` (s)."""
        return math.exp(-dt / self.wall_range_time) if self.wall_range_time > 0 else 0.0

    def as_array(self) -> np.ndarray:
        """The rates in the order the kernels read them."""
        return np.array([self.accel_noise_sd, self.accel_z_noise_sd, self.spurious_bump_rate,
                         self.spurious_bump_range, self.wall_range_sd, self.missed_wheeldrop_rate])


def resolve(faults: FaultProfile | str) -> FaultProfile:
    """A profile from a profile or its name."""
    return faults if isinstance(faults, FaultProfile) else FaultProfile.named(faults)


class NoiseSource:
    """Per-robot random blocks: ``block`` is ``(n, blocks · BLOCK, CHANNELS)``; refilled when used up.

    :param wall_corr: lag-one correlation of channel 3 (0: a fresh standard normal every tick).
    :param blocks: how many :data:`BLOCK`-tick blocks one refill draws per robot, one after the other
        with the same calls (so the same numbers as refilling ``blocks`` times): more ticks per
        simulator call for small batches (issue 9: a single mission's Python round trip per block).
    """

    def __init__(self, seeds: list[int], *, enabled: bool, wall_corr: float = 0.0, blocks: int = 1) -> None:
        if not 0.0 <= wall_corr < 1.0:
            raise SimulationError(f"expected a correlation in [0, 1), got {wall_corr!r}", field="wall_corr")
        if isinstance(blocks, bool) or not isinstance(blocks, int) or blocks < 1:
            raise SimulationError(f"expected a positive number of blocks, got {blocks!r}", field="blocks")
        self.enabled = enabled
        self.wall_corr = wall_corr
        # filter state per robot; None until the first block (which starts the process stationary)
        self._wall_state: np.ndarray | None = None
        # each robot's numpy.random.default_rng stream, as PCG64 state words the kernels step (sim.pcg64)
        rngs = [np.random.default_rng(np.random.SeedSequence([int(s) & 0xFFFFFFFF, 0xFA])) for s in seeds]
        self.pcg = np.array([state_row(rng) for rng in rngs], dtype=np.uint64).reshape(len(seeds), 4)
        # a clean profile reads one zero row forever (rates are zero, so zeros change nothing)
        #: ticks of one refill
        self.size = BLOCK * blocks
        self.block = np.zeros((len(seeds), self.size if enabled else 1, CHANNELS))
        self.row = self.size
        self.refill()

    def refill(self, alive: np.ndarray | None = None, blocks: int | None = None) -> None:
        """Draw the next block for every robot, or for those ``alive`` marks (a finished robot reads
        no more noise; each robot's stream is its own, so skipping one changes no other's).
        ``blocks``: draw that many :data:`BLOCK`-tick blocks from now on (the same numbers as that
        many refills, see the class doc; the engine draws more per refill as fewer robots run)."""
        if not self.enabled:
            self.row = 0
            return
        if blocks is not None and blocks * BLOCK != self.size:
            self.size = BLOCK * blocks
            self.block = np.zeros((self.block.shape[0], self.size, CHANNELS))
        first = self._wall_state is None
        if self._wall_state is None:
            self._wall_state = np.zeros(self.block.shape[0])
        a = self.wall_corr
        everyone = np.ones(self.block.shape[0], dtype=np.bool_) if alive is None else alive
        refill_blocks(self.pcg, self.block, everyone, self._wall_state, a, math.sqrt(1.0 - a * a), first,
                      a > 0)
        self.row = 0

    def take(self, alive: np.ndarray | None = None, blocks: int | None = None) -> int:
        """The row index to use this tick (refilling first when the block is used up; ``alive``,
        ``blocks``: see :meth:`refill`)."""
        if not self.enabled:
            return 0
        if self.row >= self.size:
            self.refill(alive, blocks)
        row = self.row
        self.row += 1
        return row


@njit(cache=True)
def refill_blocks(pcg: np.ndarray, block: np.ndarray, alive: np.ndarray, state: np.ndarray, a: float,
                  b0: float, first: bool, filtered: bool) -> None:
    """Every ``alive`` robot's next blocks: per :data:`BLOCK` ticks ``rng.standard_normal((BLOCK, 4))``
    into channels 0–3, then ``rng.random((BLOCK, 3))`` into 4–6 — the same values in the same order as
    those Generator calls (:mod:`sim.pcg64`, robot ``i``'s generator state in ``pcg[i]``; one kernel
    call for the batch, where one call per robot from Python cost 84 ns per robot-tick).

    Then, when ``filtered``, channel 3 through the first-order filter, in place; ``state``: each
    robot's filter state, carried across blocks. ``first``: x[0] = e[0] (unit variance from the first
    tick). The same operations in the same order as ``scipy.signal.lfilter([b0], [1, -a], e,
    zi=state)`` (the filter this replaced; its direct form II transposed: y = z + b0·x, then
    z = x·0 − y·(−a)), so the noise is bit-identical — without lfilter's per-call cost."""
    minus_a = -a
    for i in range(block.shape[0]):
        if not alive[i]:
            continue
        hi, lo, inc_hi, inc_lo = pcg[i, P_HI], pcg[i, P_LO], pcg[i, P_INC_HI], pcg[i, P_INC_LO]
        for b in range(0, block.shape[1], BLOCK):
            for t in range(b, b + BLOCK):
                for k in range(4):
                    hi, lo, block[i, t, k] = standard_normal(hi, lo, inc_hi, inc_lo)
            for t in range(b, b + BLOCK):
                for k in range(4, CHANNELS):
                    hi, lo, block[i, t, k] = next_double(hi, lo, inc_hi, inc_lo)
        pcg[i, P_HI], pcg[i, P_LO] = hi, lo
        if filtered:
            if first:
                block[i, 0, 3] /= math.sqrt(1.0 - a * a)
            z = state[i]
            for t in range(block.shape[1]):
                x = block[i, t, 3]
                y = z + b0 * x
                z = x * 0.0 - y * minus_a
                block[i, t, 3] = y
            state[i] = z
