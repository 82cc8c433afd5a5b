"""Borrowed arrays: the simulator's kernels without reference counting (issue 9, "Speed of the step").

Every row view (``states[i]``) and every call of a kernel with array arguments makes numba update the
array's reference count — an atomic add and subtract on memory shared by the whole batch. Measured in
a numba loop over 256 state rows: a call of :func:`sim.engine.wheels_on_ground` that returns at once
cost 41 ns, 11 ns on borrowed arrays; a robot-tick made about fifteen such calls, so the counting cost
more than the physics (``benchmarks/step_profile.py``: the whole control period 608 → 361 ns).
:func:`borrowed` returns the same array (same data, shape and strides) with no owner (numba's
``meminfo`` null): numba skips the counting for it and for every view of it.

It is only correct for an array the caller keeps alive for the whole kernel, and the result must
not escape the kernel (never returned or stored): the top-level kernels (:func:`sim.engine.advance`,
:func:`sim.engine.initialize`) borrow their arguments, which their Python caller holds. It changes
no value, only memory management, so the results stay bit-identical (tests/test_sim_reference.py).

The intrinsic builds numba's array structure (``numba.core`` internals: ``make_array``, the
``meminfo`` and ``parent`` fields), hence the upper bound on numba in ``pyproject.toml``.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, cast

import numpy as np
from numba import config, types
from numba.core import cgutils
from numba.extending import intrinsic


def _borrowed_python(array: Any) -> Any:
    """``NUMBA_DISABLE_JIT=1``: plain Python has no reference counting to skip."""
    return array


@intrinsic
def _borrowed(typingctx: Any, array: Any) -> Any:
    if not isinstance(array, types.Array):
        return None

    def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
        src = context.make_array(array)(context, builder, value=args[0])
        out = context.make_array(array)(context, builder)
        for name in ("data", "shape", "strides", "itemsize", "nitems"):
            setattr(out, name, getattr(src, name))
        out.meminfo = cgutils.get_null_value(out.meminfo.type)  # no owner: no reference counting
        out.parent = cgutils.get_null_value(out.parent.type)
        return out._getvalue()

    return array(array), codegen


#: inside a kernel, ``borrowed(a)`` is ``a`` without reference counting (see the module docstring)
borrowed = cast(Callable[[np.ndarray], np.ndarray],
                _borrowed_python if getattr(config, "DISABLE_JIT", 0) else _borrowed)
