"""sim.pcg64 steps NumPy's PCG64 inline: the same 64-bit words, doubles and ziggurat normals as NumPy's
Generator, value for value, including the ziggurat's rare tail (issue 9: the noise stream must not
change)."""

from __future__ import annotations

import numpy as np
from numba import njit

from sim.pcg64 import next_double, standard_normal, state_row, step
from sim.pcg64 import ziggurat_nor_r as ZIGGURAT_R


@njit(cache=True)
def _draw(p: np.ndarray, kind: int, n: int) -> np.ndarray:
    out = np.empty(n)
    words = np.empty(n, dtype=np.uint64)
    hi, lo = p[0], p[1]
    for t in range(n):
        if kind == 0:
            hi, lo, words[t] = step(hi, lo, p[2], p[3])
        elif kind == 1:
            hi, lo, out[t] = next_double(hi, lo, p[2], p[3])
        else:
            hi, lo, out[t] = standard_normal(hi, lo, p[2], p[3])
    p[0], p[1] = hi, lo
    return words if kind == 0 else out.view(np.uint64)


def _rng(seed: int) -> np.random.Generator:
    return np.random.default_rng(np.random.SeedSequence([seed, 0xFA]))


def test_raw_words_doubles_and_state_hand_over_match_numpy() -> None:
    for seed in (0, 7, 2**32 - 1):
        rng = _rng(seed)
        p = state_row(rng)
        assert np.array_equal(_draw(p, 0, 5000), rng.bit_generator.random_raw(5000))
        assert np.array_equal(_draw(p, 1, 5000).view(np.float64), rng.random(5000))
        assert np.array_equal(p, state_row(rng))  # both generators stand at the same word


def test_standard_normals_match_numpy_including_the_ziggurat_tail() -> None:
    rng = _rng(11)
    p = state_row(rng)
    mine = _draw(p, 2, 300_000).view(np.float64)
    numpy = rng.standard_normal(300_000)
    assert np.array_equal(mine, numpy)
    # values beyond the base strip's edge come only from the tail branch (idx 0); ~80 expected here
    assert int((np.abs(mine) > ZIGGURAT_R).sum()) > 20
    assert np.array_equal(p, state_row(rng))


def test_refills_of_changing_size_continue_the_same_stream() -> None:
    """The engine draws more blocks per refill as robots finish (NoiseSource.refill ``blocks``) and
    skips finished robots: a running robot's numbers stay those of one-block refills."""
    from sim.faults import BLOCK, FaultProfile, NoiseSource

    a = FaultProfile.named("thesis").wall_correlation(0.015)
    one = NoiseSource([4, 8], enabled=True, wall_corr=a)
    grown = NoiseSource([4, 8], enabled=True, wall_corr=a)
    alive = np.array([False, True])
    grown.refill(alive, blocks=3)
    for b in range(3):
        one.refill()
        assert np.array_equal(grown.block[1, b * BLOCK:(b + 1) * BLOCK], one.block[1])
    assert grown.size == 3 * BLOCK
