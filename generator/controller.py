"""A built C controller (``libstatechart.so``) driven through :class:`sim.interface.Controller`.

All ``n`` controller instances live in one numpy buffer (``hc_controller_size()`` bytes each). A step
either hands the simulator's inputs records straight to ``hc_step_batch`` (fast path: the records have
the C layout), or encodes them as Open Interface group-6 frames and runs every robot through
``hc_simulation_step`` — the code path of the CyberSim DLL entry — so the stream parser is exercised in
every mission (``via_stream``, the default for single missions).
"""

from __future__ import annotations

import ctypes
import functools
from pathlib import Path
from typing import Any

import numpy as np

from generator.c_layout import OUTPUTS_DTYPE
from generator.oi_stream import FRAME_SIZE, STATUS_MESSAGES, StreamError, encode_group6_batch
from hillclimb.errors import BuildError, GenerationError, SimulationError
from sim.interface import INPUTS_DTYPE

_P = ctypes.c_void_p
_I32 = ctypes.c_int32
#: (name, restype, argtypes) of the platform entry points CController and the tests call
_SIGNATURES: tuple[tuple[str, Any, tuple[Any, ...]], ...] = (
    ("hc_controller_size", _I32, ()),
    ("hc_controller_alignment", _I32, ()),
    ("hc_init_batch", None, (_P, _I32)),
    ("hc_step_batch", _I32, (_P, _P, _P, _P, _I32)),
    ("hc_stream_step_batch", _I32, (_P, _P, _P, _P, _P, _P, _I32)),
    ("hc_simulation_step", _I32, (_P, _I32, _I32, _P, _I32, _P, _I32, _P, _P, _P)),
    ("hc_decode_stream", _I32, (_P, _I32, _P)),
    ("hc_static_reset", None, ()),
    ("hc_state_count", _I32, ()),
    ("hc_state_name", ctypes.c_char_p, (_I32,)),
    ("hc_transition_count", _I32, ()),
    ("hc_transition_name", ctypes.c_char_p, (_I32,)),
    ("irobotNavigationStatechartSimulation", _I32, (_I32, _I32, _P, _I32, _P, _I32, _P, _P)),
)


@functools.cache
def load_library(path: Path) -> ctypes.CDLL:
    """Load a built controller library and declare the signatures of its entry points.

    :raises BuildError: the file is not a loadable library or lacks an entry point.
    """
    try:
        lib = ctypes.CDLL(str(path))
    except OSError as exc:
        raise BuildError(f"cannot load controller library: {exc}", file=path) from None
    for name, restype, argtypes in _SIGNATURES:
        try:
            func = getattr(lib, name)
        except AttributeError:
            raise BuildError(f"library does not export {name}", file=path) from None
        func.restype = restype
        func.argtypes = list(argtypes)
    return lib


def _names(lib: ctypes.CDLL, count: str, name: str) -> list[str]:
    names = []
    for i in range(getattr(lib, count)()):
        raw = getattr(lib, name)(i)
        names.append(raw.decode() if raw is not None else f"#{i}")
    return names


class CController:
    """``n`` instances of a C controller core, stepped in lockstep (implements
    :class:`sim.interface.Controller`).

    :param n: number of robots.
    :param library: a library built by :func:`generator.build.build`.
    :param via_stream: send every robot's inputs as an Open Interface frame through
        ``hc_simulation_step`` (default: only when ``n == 1``); otherwise call ``hc_step_batch``.
    """

    def __init__(self, n: int, *, library: Path, via_stream: bool | None = None) -> None:
        if n < 1:
            raise SimulationError(f"need at least one robot, got n={n}", field="n")
        self.n = n
        self.via_stream = (n == 1) if via_stream is None else via_stream
        self.library = load_library(Path(library).resolve())
        size, align = self.library.hc_controller_size(), self.library.hc_controller_alignment()
        # one buffer for all instances, its start aligned for the struct (size is a multiple of align)
        self._raw = np.zeros(n * size + align, dtype=np.uint8)
        start = (-self._raw.ctypes.data) % align
        self.instances = self._raw[start:start + n * size]
        self.outputs = np.zeros(n, dtype=OUTPUTS_DTYPE)
        self._status = np.zeros(n, dtype=np.int32)
        self._stepped = False
        self.state_names = _names(self.library, "hc_state_count", "hc_state_name")
        self.transition_names = _names(self.library, "hc_transition_count", "hc_transition_name")
        self.library.hc_init_batch(self.instances.ctypes.data, n)

    def step(self, inputs: np.ndarray, active: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """One control period for every active robot; returns ``(left, right)`` wheel speeds (mm/s)."""
        if inputs.dtype != INPUTS_DTYPE or inputs.shape != (self.n,):
            raise SimulationError(f"inputs must be ({self.n},) records of INPUTS_DTYPE, got "
                                  f"{inputs.shape} of {inputs.dtype}", field="inputs")
        records = np.ascontiguousarray(inputs)
        mask = np.ascontiguousarray(active, dtype=np.uint8)
        if mask.shape != (self.n,):
            raise SimulationError(f"active must have shape ({self.n},), got {mask.shape}", field="active")
        cs, out = self.instances.ctypes.data, self.outputs.ctypes.data
        if self.via_stream:
            frames = np.ascontiguousarray(encode_group6_batch(records))
            assert frames.shape == (self.n, FRAME_SIZE)
            code = self.library.hc_stream_step_batch(cs, records.ctypes.data, frames.ctypes.data,
                                                     mask.ctypes.data, out, self._status.ctypes.data, self.n)
            if code != 0:
                robot = int(np.flatnonzero(self._status)[0])
                raise StreamError(f"robot {robot}: C parser rejected the frame: "
                                  f"{STATUS_MESSAGES.get(code, code)}", code=int(code))
        else:
            self.library.hc_step_batch(cs, records.ctypes.data, mask.ctypes.data, out, self.n)
        self._stepped = True
        return self.outputs["leftWheelSpeed"].copy(), self.outputs["rightWheelSpeed"].copy()

    def phases(self) -> np.ndarray:
        """``(n,)`` int8 phase per robot, as the core reported it at the last step."""
        return self.outputs["phase"].astype(np.int8)

    def _label(self, ids: np.ndarray, names: list[str]) -> list[str]:
        return [names[i] if 0 <= i < len(names) else f"#{i}" for i in ids]

    def states(self) -> list[str]:
        """Per robot, the active leaf states (sorted, joined by ``+``) after the last step."""
        if not self._stepped:
            return [""] * self.n
        return ["+".join(sorted(self._label(row["active"][: row["nActive"]], self.state_names)))
                for row in self.outputs]

    def fired(self) -> list[str]:
        """Per robot, the transitions of the last step (``source->target``) joined by ``;``."""
        if not self._stepped:
            return [""] * self.n
        return [";".join(self._label(row["fired"][: row["nFired"]], self.transition_names))
                for row in self.outputs]


def from_chart(chart: Any, *, n: int, params: dict[str, str] | None = None, contracts: bool = False,
               seed: int = 0, via_stream: bool | None = None) -> CController:
    """Generate C from ``chart``, build it and load it: the ``create_controller("c", ...)`` entry.

    The core is generated into a temporary folder on every call (cheap); the build is cached by the
    hash of the generated sources (:func:`generator.build.build`), so the same chart with the same
    ``params`` compiles once. ``contracts`` is accepted for the common signature: contracts are checked
    by sismic, the generated C carries none. ``seed`` is unused (the controller is deterministic).

    :raises GenerationError: the generator core is not available or cannot translate the chart.
    :raises BuildError: the compiler is missing or fails.
    """
    import tempfile

    from generator.build import build

    try:
        from generator.generate import generate
    except ModuleNotFoundError as exc:
        raise GenerationError(f"the C generator core is not available ({exc})", field="controller") from None
    if chart is None:
        from runtime.sismic_controller import DEFAULT_CHART

        chart = DEFAULT_CHART
    with tempfile.TemporaryDirectory(prefix="hillclimb-c-") as tmp:
        generate(chart, Path(tmp), params={k: str(v) for k, v in (params or {}).items()})
        library = build(Path(tmp))
    return CController(n, library=library, via_stream=via_stream)
