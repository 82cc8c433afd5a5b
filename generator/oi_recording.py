"""Recorded CyberSim calls: the arguments of ``irobotNavigationStatechartSimulation`` tick by tick.

A recording is what CyberSim hands the DLL in one mission — the 56-byte Open Interface group-6 frame,
``netDistance``/``netAngle`` and the three accelerometer axes (SPEC §4) — taken from a closed-loop
mission of a C controller (:func:`record_mission`; the frames are the ones the stream path of
:class:`generator.controller.CController` parses in that mission). Replaying it into any build of the
controller (:func:`replay_library` for a ``.so`` through ctypes, :mod:`generator.wine` for a DLL under
Wine) must give the same return codes and wheel speeds byte for byte. Malformed calls (bad checksum,
wrong size, NULL pointers) are recordings too (:func:`malformed_calls`), so the parser's return codes are
compared on every platform as well.

File format (little-endian, what ``generator/wine/oi_replay.c`` reads): the magic ``HCOIREC1``, then
:data:`TICK_DTYPE` records of 104 bytes. Outputs: ``HCOIOUT1``, then :data:`RESULT_DTYPE` records.
"""

from __future__ import annotations

import ctypes
from pathlib import Path
from typing import Any

import numpy as np

from generator.oi_stream import FRAME_SIZE, encode_group6_batch
from hillclimb.errors import HillclimbError
from sim.interface import INPUTS_DTYPE
from sim.mission import MissionResult, run_missions
from sim.world.model import StartPose, World

MAGIC_IN = b"HCOIREC1"
MAGIC_OUT = b"HCOIOUT1"
#: bits of ``nulls``: which pointer argument of the call is NULL
NULL_STREAM, NULL_ACCEL, NULL_RIGHT, NULL_LEFT = 1, 2, 4, 8
#: what the wheel-speed outputs hold before each call (a value the entry did not write shows as this)
UNTOUCHED_RIGHT, UNTOUCHED_LEFT = 0x1234, -0x1234

TICK_DTYPE = np.dtype([("accel", "<f8", (3,)), ("netDistance", "<i4"), ("netAngle", "<i4"),
                       ("sensorStreamSize", "<i4"), ("accelAxesSize", "<i4"), ("nulls", "<u4"),
                       ("reserved", "<u4"), ("frame", "u1", (FRAME_SIZE,))])
assert TICK_DTYPE.itemsize == 104 and TICK_DTYPE.fields is not None and TICK_DTYPE.fields["frame"][1] == 48
RESULT_DTYPE = np.dtype([("code", "<i4"), ("right", "<i2"), ("left", "<i2")])


def ticks_from_inputs(inputs: np.ndarray) -> np.ndarray:
    """The well-formed calls CyberSim makes for ``(t,)`` INPUTS_DTYPE records (one robot's ticks)."""
    rec = np.ascontiguousarray(np.asarray(inputs).reshape(-1))
    if rec.dtype != INPUTS_DTYPE:
        raise HillclimbError(f"expected INPUTS_DTYPE records, got {rec.dtype}", field="inputs")
    ticks = np.zeros(rec.shape[0], dtype=TICK_DTYPE)
    ticks["frame"] = encode_group6_batch(rec)
    ticks["netDistance"], ticks["netAngle"] = rec["netDistance"], rec["netAngle"]
    ticks["accel"] = np.stack([rec["accelX"], rec["accelY"], rec["accelZ"]], axis=1)
    ticks["sensorStreamSize"], ticks["accelAxesSize"] = FRAME_SIZE, 3
    return ticks


class _Recording:
    """Wraps a one-robot controller: keeps every tick's inputs and wheel commands. It has no
    ``step_closed_loop``, so :func:`sim.mission.run_missions` calls :meth:`step` once per tick."""

    def __init__(self, inner: Any) -> None:
        self.inner, self.n = inner, inner.n
        self.inputs: list[np.ndarray] = []
        self.wheels: list[tuple[int, int]] = []

    def step(self, inputs: np.ndarray, active: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        self.inputs.append(inputs.copy())
        left, right = self.inner.step(inputs, active)
        self.wheels.append((int(right[0]), int(left[0])))
        return left, right

    def phases(self) -> np.ndarray:
        return np.asarray(self.inner.phases())

    def states(self) -> list[str]:
        return list(self.inner.states())

    def fired(self) -> list[str]:
        return list(self.inner.fired())


def record_mission(world: World, controller: Any, *, seed: int, faults: str = "thesis",
                   max_time: float = 3600.0,
                   start_pose: StartPose | None = None) -> tuple[np.ndarray, np.ndarray, MissionResult]:
    """Run one closed-loop mission of a one-robot C controller (stream path) and record its calls.

    :returns: ``(ticks, commands, result)``: the :data:`TICK_DTYPE` calls, the :data:`RESULT_DTYPE` wheel
        commands the controller gave in the mission (code 0), and the mission's result.
    """
    if getattr(controller, "n", None) != 1:
        raise HillclimbError("record_mission records one robot; build the controller with n=1",
                             field="controller")
    wrapper = _Recording(controller)
    [result] = run_missions(world, wrapper, seeds=[seed], faults=faults, max_time=max_time,
                            start_poses=None if start_pose is None else [start_pose])
    if not wrapper.inputs:
        raise HillclimbError("the mission ended before the first tick", field="mission")
    ticks = ticks_from_inputs(np.concatenate(wrapper.inputs))
    commands = np.zeros(len(wrapper.wheels), dtype=RESULT_DTYPE)
    commands["right"], commands["left"] = zip(*wrapper.wheels, strict=True)
    return ticks, commands, result


def malformed_calls(good: np.void) -> np.ndarray:
    """Calls the entry must refuse, each followed by the well-formed call ``good`` (a tick of a
    recording, so the controller carries on): a bad checksum, a changed data byte, bad header, count and
    packet id, sizes 0/55/57/-1/2^31-1, NULL stream, accelerometer and wheel pointers, and
    ``accelAxesSize`` 2/4/0/-3 (SPEC §4's status codes 1..6)."""
    base = np.asarray(good, dtype=TICK_DTYPE).reshape(()).copy()
    frame = base["frame"].copy()
    calls: list[np.ndarray] = []

    def call(*, bad_frame: np.ndarray | None = None, **fields: int) -> None:
        tick = base.copy()
        if bad_frame is not None:
            tick["frame"] = bad_frame
        for name, value in fields.items():
            tick[name] = value
        calls.extend([tick, base.copy()])

    for at in (55, 10, 0, 1, 2):  # checksum, a data byte, header, count, packet id
        bad = frame.copy()
        bad[at] = (int(bad[at]) + 1) % 256
        call(bad_frame=bad)
    for size in (0, 55, 57, -1, 2**31 - 1):
        call(sensorStreamSize=size)
    for nulls in (NULL_STREAM, NULL_ACCEL, NULL_RIGHT, NULL_LEFT, NULL_STREAM | NULL_LEFT):
        call(nulls=nulls)
    for axes in (2, 4, 0, -3):
        call(accelAxesSize=axes)
    return np.array(calls, dtype=TICK_DTYPE)


#: the status codes of :func:`malformed_calls`'s bad calls, in order (hc_platform.h)
MALFORMED_CODES = (6, 6, 3, 4, 5, 2, 2, 2, 2, 2, 1, 1, 1, 1, 1, 1, 1, 1, 1)


def write_ticks(path: Path, ticks: np.ndarray) -> Path:
    """Write a recording file (the magic, then the ticks)."""
    Path(path).write_bytes(MAGIC_IN + np.ascontiguousarray(ticks, dtype=TICK_DTYPE).tobytes())
    return Path(path)


def read_ticks(path: Path) -> np.ndarray:
    """:raises HillclimbError: the file is not a whole recording."""
    return _read(Path(path), MAGIC_IN, TICK_DTYPE)


def read_results(path: Path) -> np.ndarray:
    """The :data:`RESULT_DTYPE` rows an ``oi_replay.exe`` run wrote."""
    return _read(Path(path), MAGIC_OUT, RESULT_DTYPE)


def _read(path: Path, magic: bytes, dtype: np.dtype[Any]) -> np.ndarray:
    data = path.read_bytes()
    if not data.startswith(magic):
        raise HillclimbError(f"not a stream recording file (expected magic {magic.decode()})", file=path)
    body = data[len(magic):]
    if len(body) % dtype.itemsize:
        raise HillclimbError(f"{len(body)} bytes after the magic is not a whole number of "
                             f"{dtype.itemsize}-byte records", file=path)
    return np.frombuffer(body, dtype=dtype).copy()


def replay_library(library: ctypes.CDLL, ticks: np.ndarray) -> np.ndarray:
    """Call ``irobotNavigationStatechartSimulation`` of a loaded ``.so`` (see
    :func:`generator.controller.load_library`) once per tick, from a reset static instance, exactly as
    ``oi_replay.exe`` calls the DLL; returns the :data:`RESULT_DTYPE` rows."""
    entry = library.irobotNavigationStatechartSimulation
    library.hc_static_reset()
    ticks = np.ascontiguousarray(ticks, dtype=TICK_DTYPE)
    out = np.zeros(ticks.shape[0], dtype=RESULT_DTYPE)
    right, left = ctypes.c_int16(), ctypes.c_int16()
    accel = (ctypes.c_double * 3)()
    frame = (ctypes.c_uint8 * FRAME_SIZE)()
    p_right, p_left = ctypes.addressof(right), ctypes.addressof(left)
    p_accel, p_frame = ctypes.addressof(accel), ctypes.addressof(frame)
    for i, tick in enumerate(ticks):
        nulls = int(tick["nulls"])
        ctypes.memmove(frame, tick["frame"].tobytes(), FRAME_SIZE)
        accel[0], accel[1], accel[2] = (float(v) for v in tick["accel"])
        right.value, left.value = UNTOUCHED_RIGHT, UNTOUCHED_LEFT
        code = entry(int(tick["netDistance"]), int(tick["netAngle"]),
                     None if nulls & NULL_STREAM else p_frame, int(tick["sensorStreamSize"]),
                     None if nulls & NULL_ACCEL else p_accel, int(tick["accelAxesSize"]),
                     None if nulls & NULL_RIGHT else p_right, None if nulls & NULL_LEFT else p_left)
        out[i] = (code, right.value, left.value)
    return out
