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
import hashlib
from pathlib import Path
from typing import Any

import numpy as np
from numba import njit

from generator.c_layout import OUTPUTS_DTYPE
from generator.oi_stream import STATUS_MESSAGES, FrameEncoder, StreamError, encode_frames
from hillclimb.errors import BuildError, GenerationError, SimulationError
from sim.borrow import borrowed
from sim.engine import Simulator, advance, advance_inlined
from sim.interface import INPUTS_DTYPE
from statecharts.loader import load_chart
from statecharts.model import ChartModel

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


_U = ctypes.c_size_t
#: the batch entries as numba calls them: pointers passed as addresses (same registers as pointers)
_BATCH_PROTO = ctypes.CFUNCTYPE(_I32, _U, _U, _U, _U, _I32)
_STREAM_PROTO = ctypes.CFUNCTYPE(_I32, _U, _U, _U, _U, _U, _U, _I32)


@functools.cache
def _kernel_entries(path: Path) -> tuple[Any, Any]:
    """``hc_step_batch`` and ``hc_stream_step_batch`` of a loaded library as numba-callable functions."""
    lib = load_library(path)
    address = ctypes.cast(lib.hc_step_batch, ctypes.c_void_p).value
    stream = ctypes.cast(lib.hc_stream_step_batch, ctypes.c_void_p).value
    if address is None or stream is None:
        raise BuildError("library lacks hc_step_batch / hc_stream_step_batch", file=path)
    return _BATCH_PROTO(address), _STREAM_PROTO(stream)


@njit(cache=True)
def _batch_loop(step: Any, cs: int, rec_p: int, mask_p: int, out_p: int, n: int, left: np.ndarray,
                right: np.ndarray, phases: np.ndarray, states: np.ndarray, active: np.ndarray,
                segs: np.ndarray, bounds: np.ndarray, index: np.ndarray, ramps: np.ndarray, cfg: np.ndarray,
                worlds: np.ndarray, world_of: np.ndarray, faults: np.ndarray, noise: np.ndarray, row0: int,
                rec: np.ndarray, presses: np.ndarray, tick0: int, pose: np.ndarray, row_step: int,
                ticks: int) -> tuple[int, int, int]:
    """``ticks`` control periods of ``hc_step_batch`` then the simulator (see Simulator.step_many);
    like :meth:`CController.step`, the batch entry's status is not checked (it only rejects nulls).
    The arrays are borrowed (sim.borrow: the caller holds them), so the call of ``advance`` per tick
    makes no reference counting (it was 34 atomic updates per tick, ~2 % of a generated-world batch)."""
    states, active, left, right = borrowed(states), borrowed(active), borrowed(left), borrowed(right)
    phases, noise, rec, pose = borrowed(phases), borrowed(noise), borrowed(rec), borrowed(pose)
    segs, bounds, index, ramps = borrowed(segs), borrowed(bounds), borrowed(index), borrowed(ramps)
    cfg, worlds, faults, presses = borrowed(cfg), borrowed(worlds), borrowed(faults), borrowed(presses)
    world_of = borrowed(world_of)
    running = 0
    for k in range(ticks):
        step(cs, rec_p, mask_p, out_p, n)
        running = advance(states, active, left, right, phases, segs, bounds, index, ramps, cfg, worlds,
                          world_of, faults, noise, row0 + k * row_step, rec, presses, tick0 + k, pose)
        if running == 0:
            return k + 1, 0, 0
    return ticks, running, 0


@njit(cache=True)
def _stream_loop(step: Any, cs: int, rec_p: int, frames_p: int, mask_p: int, out_p: int, status_p: int,
                 n: int, records: np.ndarray, frames: np.ndarray, left: np.ndarray, right: np.ndarray,
                 phases: np.ndarray, states: np.ndarray, active: np.ndarray, segs: np.ndarray,
                 bounds: np.ndarray,
                 index: np.ndarray, ramps: np.ndarray, cfg: np.ndarray, worlds: np.ndarray,
                 world_of: np.ndarray, faults: np.ndarray, noise: np.ndarray, row0: int, rec: np.ndarray,
                 presses: np.ndarray, tick0: int, pose: np.ndarray, row_step: int,
                 ticks: int) -> tuple[int, int, int]:
    """As :func:`_batch_loop` through Open Interface frames and ``hc_stream_step_batch``; stops before
    advancing a tick whose frame the C parser rejected. The arrays are borrowed (sim.borrow: the
    caller holds them), so the calls and row views inside make no reference counting. ``advance`` is
    inlined (sim.engine.advance_inlined): this loop runs single missions, where the call's ~110 ns
    was a sixth of a tick (a batch pays it once for all robots, so _batch_loop keeps the call and
    its shorter compile)."""
    records, frames = borrowed(records), borrowed(frames)
    states, active, left, right = borrowed(states), borrowed(active), borrowed(left), borrowed(right)
    phases, noise, rec, pose = borrowed(phases), borrowed(noise), borrowed(rec), borrowed(pose)
    segs, bounds, index, ramps = borrowed(segs), borrowed(bounds), borrowed(index), borrowed(ramps)
    cfg, worlds, faults, presses = borrowed(cfg), borrowed(worlds), borrowed(faults), borrowed(presses)
    world_of = borrowed(world_of)
    running = 0
    for k in range(ticks):
        encode_frames(records, frames)
        code = step(cs, rec_p, frames_p, mask_p, out_p, status_p, n)
        if code != 0:
            return k, running, code
        running = advance_inlined(states, active, left, right, phases, segs, bounds, index, ramps, cfg,
                                  worlds, world_of, faults, noise, row0 + k * row_step, rec, presses,
                                  tick0 + k, pose)
        if running == 0:
            return k + 1, 0, 0
    return ticks, running, 0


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
        #: the ``--param`` overrides the core was generated with (recorded in traces, as sismic's)
        self.params: dict[str, str] = {}
        self.via_stream = (n == 1) if via_stream is None else via_stream
        self.library = load_library(Path(library).resolve())
        size, align = self.library.hc_controller_size(), self.library.hc_controller_alignment()
        # one buffer for all instances, its start aligned for the struct (size is a multiple of align)
        self._raw = np.zeros(n * size + align, dtype=np.uint8)
        start = (-self._raw.ctypes.data) % align
        self.instances = self._raw[start:start + n * size]
        self.outputs = np.zeros(n, dtype=OUTPUTS_DTYPE)
        # field views of the output records, made once (the buffer never moves)
        self._left, self._right = self.outputs["leftWheelSpeed"], self.outputs["rightWheelSpeed"]
        self._phase = self.outputs["phase"]
        self._status = np.zeros(n, dtype=np.int32)
        self._stepped = False
        self.state_names = _names(self.library, "hc_state_count", "hc_state_name")
        self.transition_names = _names(self.library, "hc_transition_count", "hc_transition_name")
        self.library.hc_init_batch(self.instances.ctypes.data, n)
        # the caller's buffers the prepared C call reads (see _bind); rebound when they change
        self._bound: tuple[np.ndarray, np.ndarray] | None = None
        self._keep: tuple[np.ndarray, np.ndarray] | None = None
        self._call: Any = None
        self._args: tuple[ctypes.c_void_p | int, ...] = ()
        self._encoder: FrameEncoder | None = None
        # the numba-callable batch entries, looked up on the first closed-loop step (a Path-keyed
        # cache lookup per call cost ~10 % of a single mission's CPU)
        self._entries: tuple[Any, Any] | None = None

    def _bind(self, inputs: np.ndarray, active: np.ndarray) -> bool:
        """Prepare the C call with pointers to ``inputs`` and ``active`` (the simulator refills the same
        buffers every tick, so the ctypes arguments are built once, not per tick). Returns ``False``
        when the buffers cannot be read in place (they are then converted on every step)."""
        if inputs.dtype != INPUTS_DTYPE or inputs.shape != (self.n,):
            raise SimulationError(f"inputs must be ({self.n},) records of INPUTS_DTYPE, got "
                                  f"{inputs.shape} of {inputs.dtype}", field="inputs")
        if np.shape(active) != (self.n,):
            raise SimulationError(f"active must have shape ({self.n},), got {np.shape(active)}",
                                  field="active")
        in_place = (inputs.flags.c_contiguous and isinstance(active, np.ndarray)
                    and active.dtype in (np.bool_, np.uint8) and active.flags.c_contiguous)
        records = inputs if in_place else np.ascontiguousarray(inputs)
        mask = active if in_place else np.ascontiguousarray(active, dtype=np.uint8)
        ptr = ctypes.c_void_p
        cs, out = ptr(self.instances.ctypes.data), ptr(self.outputs.ctypes.data)
        rec_p, mask_p = ptr(records.ctypes.data), ptr(mask.ctypes.data)
        if self.via_stream:
            self._encoder = FrameEncoder(records)
            self._call = self.library.hc_stream_step_batch
            self._args = (cs, rec_p, ptr(self._encoder.frames.ctypes.data), mask_p, out,
                          ptr(self._status.ctypes.data), self.n)
        else:
            self._call = self.library.hc_step_batch
            self._args = (cs, rec_p, mask_p, out, self.n)
        # the pointers must outlive the call; converted copies are redone on the next step
        self._keep = (records, mask)
        self._bound = (inputs, active) if in_place else None
        return in_place

    def step(self, inputs: np.ndarray, active: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """One control period for every active robot; returns ``(left, right)`` wheel speeds (mm/s)."""
        bound = self._bound
        if bound is None or bound[0] is not inputs or bound[1] is not active:
            self._bind(inputs, active)
        if self.via_stream:
            assert self._encoder is not None
            self._encoder.encode()
            code = self._call(*self._args)
            if code != 0:
                robot = int(np.flatnonzero(self._status)[0])
                raise StreamError(f"robot {robot}: C parser rejected the frame: "
                                  f"{STATUS_MESSAGES.get(code, code)}", code=int(code))
        else:
            self._call(*self._args)
        self._stepped = True
        return self._left.copy(), self._right.copy()

    def step_closed_loop(self, sim: Simulator) -> None:
        """Advance ``sim`` by one or more control periods with this controller, the C core called from
        the simulator's numba loop (no Python per tick); the ticks are exactly those of alternating
        :meth:`step` and ``sim.step`` (:func:`sim.mission.run_missions` uses this when not recording).

        :raises StreamError: the C parser rejected a frame (``sim`` stays at that tick).
        """
        bound = self._bound  # bound once: the simulator refills the same buffers (as in step)
        rebind = bound is None or bound[0] is not sim.inputs or bound[1] is not sim.active
        if rebind and not self._bind(sim.inputs, sim.active):  # not readable in place: one tick plainly
            left, right = self.step(sim.inputs, sim.active)
            sim.step(left, right, self.phases())
            return
        if self._entries is None:
            self._entries = _kernel_entries(Path(self.library._name))
        batch, stream = self._entries
        cs, rec_p = self.instances.ctypes.data, sim.inputs.ctypes.data
        mask_p, out_p = sim.active.ctypes.data, self.outputs.ctypes.data
        commands = (self._left, self._right, self._phase)
        self._stepped = True
        if not self.via_stream:
            sim.step_many(_batch_loop, (batch, cs, rec_p, mask_p, out_p, self.n, *commands))
            return
        assert self._encoder is not None
        frames_p, status_p = self._encoder.frames.ctypes.data, self._status.ctypes.data
        code = sim.step_many(_stream_loop, (stream, cs, rec_p, frames_p, mask_p, out_p, status_p, self.n,
                                            *self._encoder.kernel_args, *commands))
        if code != 0:
            robot = int(np.flatnonzero(self._status)[0])
            raise StreamError(f"robot {robot}: C parser rejected the frame: "
                              f"{STATUS_MESSAGES.get(code, code)}", code=int(code))

    def phases(self) -> np.ndarray:
        """``(n,)`` int8 phase per robot, as the core reported it at the last step."""
        return self._phase.copy()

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


#: per process: (chart path, params) -> (the chart's files as the loader read them, their digest, library)
_BUILT: dict[tuple[str, tuple[tuple[str, str], ...]], tuple[tuple[Path, ...], str, Path]] = {}


def files_digest(files: tuple[Path, ...]) -> str | None:
    """sha256 over the bytes of ``files``, or ``None`` when one cannot be read (then nothing is reused
    and loading reports the error)."""
    digest = hashlib.sha256()
    for file in files:
        try:
            digest.update(str(file).encode() + b"\0" + file.read_bytes() + b"\0")
        except OSError:
            return None
    return digest.hexdigest()


def _chart_files(model: ChartModel) -> tuple[Path, ...]:
    """The YAML files a loaded chart came from: its own and every included one (the loader's record)."""
    names = {model.source} | {s.file for s in model.states.values()}
    return tuple(sorted(Path(n).resolve() for n in names if n))


def from_chart(chart: Any, *, n: int, params: dict[str, str] | None = None, contracts: bool = False,
               seed: int = 0, via_stream: bool | None = None) -> CController:
    """Generate C from ``chart``, build it and load it: the ``create_controller("c", ...)`` entry.

    The build is cached by the hash of the generated sources (:func:`generator.build.build`), so the
    same chart with the same ``params`` compiles once; and per process by the chart's path and
    ``params`` while the files the loader read for it (its own and its includes') are unchanged, so a
    sweep's worker loads and generates a chart once, not per task (issue 9: that was 0.16 s per
    generated world). ``contracts`` is accepted for the common signature: contracts are checked by
    sismic, the generated C carries none. ``seed`` is unused (the controller is deterministic).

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
    overrides = {k: str(v) for k, v in (params or {}).items()}
    given_model = isinstance(chart, ChartModel)
    key = None if given_model else (str(Path(chart).resolve()), tuple(sorted(overrides.items())))
    known = _BUILT.get(key) if key else None
    if known is not None and files_digest(known[0]) == known[1] and known[2].is_file():
        library = known[2]
    else:
        model = chart if given_model else load_chart(chart, params=overrides)
        with tempfile.TemporaryDirectory(prefix="hillclimb-c-") as tmp:
            # a model given with params: generate's own error (params apply when loading)
            generate(model, Path(tmp), params=overrides if given_model else None)
            library = build(Path(tmp))
        if key is not None:
            files = _chart_files(model)
            digest = files_digest(files)
            if digest is not None:
                _BUILT[key] = (files, digest, library)
    controller = CController(n, library=library, via_stream=via_stream)
    controller.params = overrides
    return controller
