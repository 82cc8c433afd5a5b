"""NumPy's ``PCG64`` bit generator and its standard normal and uniform draws, inline in numba kernels
(issue 9, "Speed of the step": the noise stream must stay NumPy's Generator stream value for value).

The fault noise (:mod:`sim.faults`) is ``numpy.random.default_rng(seed)``'s stream. numba's own
Generator support runs NumPy's distribution algorithms but reaches the bit generator through a function
pointer per 64-bit word, and a kernel cannot take a list of Generators, so every robot's block was a
separate call from Python: 84 ns per robot-tick of the 256-robot NHC1 batch
(``benchmarks/step_profile.py``). Here the generator state is four ``uint64`` words per robot in an
array and the step is inline:

* PCG64 (O'Neill's PCG XSL RR 128/64, NumPy's ``pcg64.h``): ``state = state · M + inc`` modulo 2¹²⁸,
  then the output ``rotr64(high ^ low, state >> 122)`` of the *new* state. The 128-bit multiply is
  LLVM's ``i128`` arithmetic (:func:`_step`), exact like NumPy's (native or emulated) one;
* ``next_double`` = ``(next_uint64 >> 11) · 2⁻⁵³`` (NumPy's ``pcg64_next_double``);
* the standard normal is NumPy's ziggurat (``random_standard_normal`` in ``distributions.c``), the same
  operations in the same order as numba's translation of it (its tables, from
  ``numba.np.random._constants``, hence the upper bound on numba in ``pyproject.toml``).

Same integers, same float operations, so the same values (``tests/test_sim_noise.py`` compares whole
blocks with NumPy's Generator; ``tests/test_sim_pcg64.py`` the raw words, the ziggurat's rare
branches and the state hand-over).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, cast

import numpy as np
from llvmlite import ir
from numba import config, njit, types
from numba.extending import intrinsic
from numba.np.random._constants import fi_double, ki_double, wi_double, ziggurat_nor_inv_r, ziggurat_nor_r

#: PCG's default 128-bit multiplier (NumPy's PCG_DEFAULT_MULTIPLIER_128)
MULTIPLIER = (0x2360ED051FC65DA4 << 64) | 0x4385DF649FCCF645
#: columns of a generator state row: state high and low word, increment high and low word
P_HI, P_LO, P_INC_HI, P_INC_LO = range(4)
_MASK64 = (1 << 64) - 1


def state_row(rng: np.random.Generator) -> np.ndarray:
    """The four ``uint64`` words of ``rng``'s PCG64 state (its next draw is the row's next draw)."""
    st = rng.bit_generator.state
    if st["bit_generator"] != "PCG64":
        raise ValueError(f"expected a PCG64 generator, got {st['bit_generator']}")
    s, inc = int(st["state"]["state"]), int(st["state"]["inc"])
    return np.array([s >> 64, s & _MASK64, inc >> 64, inc & _MASK64], dtype=np.uint64)


def _step_python(hi: Any, lo: Any, inc_hi: Any, inc_lo: Any) -> tuple[Any, Any, Any]:
    """``NUMBA_DISABLE_JIT=1``: the step in Python integers."""
    s = (((int(hi) << 64) | int(lo)) * MULTIPLIER + ((int(inc_hi) << 64) | int(inc_lo))) & ((1 << 128) - 1)
    h, low = s >> 64, s & _MASK64
    x, rot = h ^ low, h >> 58
    out = ((x >> rot) | (x << ((64 - rot) & 63))) & _MASK64
    return np.uint64(h), np.uint64(low), np.uint64(out)


@intrinsic
def _step_llvm(typingctx: Any, hi: Any, lo: Any, inc_hi: Any, inc_lo: Any) -> Any:
    u64 = types.uint64
    if not all(a == u64 for a in (hi, lo, inc_hi, inc_lo)):
        return None

    def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
        i64, i128 = ir.IntType(64), ir.IntType(128)
        sixty_four = ir.Constant(i128, 64)

        def wide(high: Any, low: Any) -> Any:
            return builder.or_(builder.shl(builder.zext(high, i128), sixty_four), builder.zext(low, i128))

        state = builder.add(builder.mul(wide(args[0], args[1]), ir.Constant(i128, MULTIPLIER)),
                            wide(args[2], args[3]))
        new_hi = builder.trunc(builder.lshr(state, sixty_four), i64)
        new_lo = builder.trunc(state, i64)
        # XSL RR: rotate (high ^ low) right by the top 6 bits (LLVM turns this into one rotate)
        x = builder.xor(new_hi, new_lo)
        rot = builder.lshr(new_hi, ir.Constant(i64, 58))
        back = builder.and_(builder.sub(ir.Constant(i64, 64), rot), ir.Constant(i64, 63))
        out = builder.or_(builder.lshr(x, rot), builder.shl(x, back))
        return context.make_tuple(builder, signature.return_type, [new_hi, new_lo, out])

    return types.UniTuple(u64, 3)(u64, u64, u64, u64), codegen


#: ``(hi, lo, word) = step(hi, lo, inc_hi, inc_lo)``: one PCG64 step (all ``uint64``) and its output word
step = cast(Callable[[Any, Any, Any, Any], tuple[Any, Any, Any]],
            _step_python if getattr(config, "DISABLE_JIT", 0) else _step_llvm)

_M = np.uint64(0xFF)
_M52 = np.uint64(0x000FFFFFFFFFFFFF)
_ONE = np.uint64(1)
_EIGHT = np.uint64(8)
_ELEVEN = np.uint64(11)
_DOUBLE = 1.0 / 9007199254740992.0


@njit(cache=True, inline="always")
def next_double(hi: np.uint64, lo: np.uint64, inc_hi: np.uint64,
                inc_lo: np.uint64) -> tuple[np.uint64, np.uint64, float]:
    """NumPy's ``next_double``: the new state words and the value (state passed by value, so it stays
    in registers: a kernel call with array arguments costs reference counting, sim.borrow)."""
    hi, lo, out = step(hi, lo, inc_hi, inc_lo)
    return hi, lo, float(out >> _ELEVEN) * _DOUBLE


@njit(cache=True)
def _normal_tail(hi: np.uint64, lo: np.uint64, inc_hi: np.uint64, inc_lo: np.uint64, idx: int,
                 rabs: np.uint64, x: float) -> tuple[np.uint64, np.uint64, bool, float]:
    """The ziggurat's slow part (about 1 draw in 100): the base strip's tail or a wedge test; returns
    the state, whether a value was accepted, and the value."""
    if idx == 0:
        while True:
            hi, lo, u = next_double(hi, lo, inc_hi, inc_lo)
            xx = -ziggurat_nor_inv_r * np.log1p(-u)
            hi, lo, u = next_double(hi, lo, inc_hi, inc_lo)
            yy = -np.log1p(-u)
            if yy + yy > xx * xx:
                if (rabs >> _EIGHT) & _ONE:
                    return hi, lo, True, -(ziggurat_nor_r + xx)
                return hi, lo, True, ziggurat_nor_r + xx
    hi, lo, u = next_double(hi, lo, inc_hi, inc_lo)
    if (fi_double[idx - 1] - fi_double[idx]) * u + fi_double[idx] < np.exp(-0.5 * x * x):
        return hi, lo, True, x
    return hi, lo, False, 0.0


@njit(cache=True, inline="always")
def standard_normal(hi: np.uint64, lo: np.uint64, inc_hi: np.uint64,
                    inc_lo: np.uint64) -> tuple[np.uint64, np.uint64, float]:
    """NumPy's ``Generator.standard_normal()`` (ziggurat, see the module doc): the new state words and
    the value; the fast path (99 % of the draws) inline."""
    while True:
        hi, lo, r = step(hi, lo, inc_hi, inc_lo)
        idx = int(r & _M)
        r >>= _EIGHT
        sign = r & _ONE
        rabs = (r >> _ONE) & _M52
        x = rabs * wi_double[idx]
        if sign & _ONE:
            x = -x
        if rabs < ki_double[idx]:
            return hi, lo, x
        hi, lo, done, value = _normal_tail(hi, lo, inc_hi, inc_lo, idx, rabs, x)
        if done:
            return hi, lo, value
