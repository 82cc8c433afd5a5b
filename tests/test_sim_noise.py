"""The noise blocks drawn and filtered in numba (sim.faults.draw_block, wall_filter) are bit for bit
what NumPy's Generator calls and scipy's lfilter gave before they replaced them (issue 9, "Speed of
the step": the noise must not change)."""

from __future__ import annotations

import math

import numpy as np
from scipy.signal import lfilter

from sim.faults import BLOCK, CHANNELS, FaultProfile, NoiseSource


def test_noise_blocks_are_numpy_draws_and_lfilter_bit_for_bit() -> None:
    profile = FaultProfile.named("thesis")
    a = profile.wall_correlation(0.015)
    seeds = list(range(40))
    noise = NoiseSource(seeds, enabled=True, wall_corr=a)
    rngs = [np.random.default_rng(np.random.SeedSequence([s, 0xFA])) for s in seeds]
    state = np.zeros((len(seeds), 1))
    for block in range(6):  # the first block starts the process, the others carry its state
        if block:
            noise.refill()
        e = np.zeros((len(seeds), BLOCK, CHANNELS))
        for i, rng in enumerate(rngs):
            e[i, :, :4] = rng.standard_normal((BLOCK, 4))
            e[i, :, 4:] = rng.random((BLOCK, 3))
        if block == 0:
            e[:, 0, 3] /= math.sqrt(1.0 - a * a)
        e[:, :, 3], state = lfilter([math.sqrt(1.0 - a * a)], [1.0, -a], e[:, :, 3], axis=1, zi=state)
        assert np.array_equal(noise.block, e)


def test_several_blocks_per_refill_are_the_same_stream() -> None:
    """A refill of 3 blocks holds exactly the numbers of 3 one-block refills, filter state included."""
    a = FaultProfile.named("thesis").wall_correlation(0.015)
    seeds = [3, 9, 27]
    one = NoiseSource(seeds, enabled=True, wall_corr=a)
    three = NoiseSource(seeds, enabled=True, wall_corr=a, blocks=3)
    for refill in range(2):
        if refill:
            three.refill()
        for b in range(3):
            if refill or b:
                one.refill()
            assert np.array_equal(three.block[:, b * BLOCK:(b + 1) * BLOCK], one.block)
