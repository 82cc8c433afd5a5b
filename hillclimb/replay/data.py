"""Trace → the replay page's data: exact per-tick arrays (compressed) and the discrete timeline.

"Decimate drawing, not data" (issue 13): every tick of the trace goes into the page, so the robot,
the readouts and the highlighted state are exact at any time, also for a 7 200 s mission (480 000
ticks). The arrays are quantised (pose to 0.1 mm / 0.1 mrad, tilt to 1e-7 g²; wheel speeds and
sensor values are integers already), delta-coded and zlib-compressed; the browser inflates them
with its built-in ``DecompressionStream`` (no library, works from ``file://``). Only the *drawing* is
decimated: the trajectory is simplified per phase run (``shapely``), the time plots are drawn as
min/max envelopes per pixel column in the page.

States and transitions are kept exactly as run-length lists (tick of every state change, tick of every
fired transition), so every transition of the trace is on the timeline and in the transition list.
"""

from __future__ import annotations

import base64
import zlib
from dataclasses import dataclass
from typing import Any

import numpy as np
from shapely.geometry import LineString

from sim.interface import PHASE_CLIMB, PHASE_DONE
from sim.trace import Trace

#: drawing phases of the trajectory, in legend order.
PHASES = ("search", "climb", "descent", "paused", "done")
#: the climb machine's way down (thesis 3.3, Figure 3.7): Turn Down and what follows it.
DESCENT_STATES = frozenset(
    {"Turn Down", "Drive Down", "Down Avoid Backup", "Down Avoid Turn", "Down Avoid Drive"}
)
#: the lab template's pause states (controller.yaml): the robot stands still, the mission is held.
PAUSE_STATES = frozenset({"Paused", "Paused Held", "Paused Ready", "Resuming"})
#: trajectory simplification tolerance (m): far below the 0.165 m body radius, invisible on screen.
SIMPLIFY_TOLERANCE = 0.003
#: bit of each boolean input in the packed ``bits`` array (order = legend order in the page).
BITS = (
    "bumpLeft", "bumpRight", "cliffLeft", "cliffFrontLeft", "cliffFrontRight", "cliffRight",
    "wheeldropLeft", "wheeldropRight", "wheeldropCaster", "wall", "play",
)
#: events marked on the world and the timeline: (kind, inputs that raise it on a rising edge).
EVENTS = (
    ("bump", ("bumpLeft", "bumpRight")),
    ("cliff", ("cliffLeft", "cliffFrontLeft", "cliffFrontRight", "cliffRight")),
    ("wheeldrop", ("wheeldropLeft", "wheeldropRight", "wheeldropCaster")),
)


@dataclass(frozen=True)
class Timeline:
    """The discrete part of a trace: state runs, fired transitions and phase runs, all exact."""

    state_start: list[int]
    state_index: list[int]
    fired_tick: list[int]
    fired_index: list[int]
    phase_start: list[int]
    phase_index: list[int]


def tick_phases(trace: Trace) -> np.ndarray:
    """Per tick the index into :data:`PHASES`: the simulator's phase, refined by the active state
    into *descent* (climb machine on its way down) and *paused* (lab template pause)."""
    phase = np.zeros(len(trace), dtype=np.int8)
    phase[trace.phase == PHASE_CLIMB] = PHASES.index("climb")
    phase[trace.phase == PHASE_DONE] = PHASES.index("done")
    descent = np.array([bool(set(label.split("+")) & DESCENT_STATES) for label in trace.state_labels])
    paused = np.array([bool(set(label.split("+")) & PAUSE_STATES) for label in trace.state_labels])
    if len(trace.state_labels):
        phase[descent[trace.state] & (trace.phase == PHASE_CLIMB)] = PHASES.index("descent")
        phase[paused[trace.state]] = PHASES.index("paused")
    return phase


def _runs(values: np.ndarray) -> tuple[list[int], list[int]]:
    """Start tick and value of every run of equal values."""
    if not len(values):
        return [], []
    starts = np.concatenate(([0], np.nonzero(np.diff(values))[0] + 1))
    return starts.tolist(), values[starts].astype(int).tolist()


def timeline(trace: Trace, phases: np.ndarray) -> Timeline:
    state_start, state_index = _runs(trace.state)
    empty = trace.fired_labels.index("") if "" in trace.fired_labels else -1
    ticks = np.nonzero(trace.fired != empty)[0]
    phase_start, phase_index = _runs(phases)
    return Timeline(state_start, state_index, ticks.tolist(), trace.fired[ticks].astype(int).tolist(),
                    phase_start, phase_index)


def _packed(array: np.ndarray) -> dict[str, str]:
    """One little-endian typed array, zlib-compressed and base64-encoded for the page."""
    kind = {"i4": "Int32Array", "i2": "Int16Array", "u2": "Uint16Array", "f4": "Float32Array"}
    dtype = array.dtype.newbyteorder("<")
    data = np.ascontiguousarray(array, dtype=dtype).tobytes()
    return {"type": kind[array.dtype.str[1:]], "delta": "0",
            "data": base64.b64encode(zlib.compress(data, 9)).decode("ascii")}


def _delta(values: np.ndarray, scale: float) -> dict[str, str]:
    """Quantise to ``1/scale`` and delta-code as int32 (the page sums them back)."""
    q = np.round(np.asarray(values, dtype=float) * scale).astype(np.int64)
    d = np.diff(q, prepend=np.int64(0)).astype(np.int32)
    out = _packed(d)
    out["delta"] = "1"
    out["scale"] = repr(scale)
    return out


def tick_arrays(trace: Trace) -> dict[str, dict[str, str]]:
    """Every tick's pose, the inputs the chart reads and the wheel outputs, packed for the page."""
    inputs = trace.inputs
    bits = np.zeros(len(trace), dtype=np.uint16)
    for k, name in enumerate(BITS):
        bits |= (inputs[name].astype(np.uint16) & 1) << k
    tilt = inputs["accelX"] ** 2 + inputs["accelY"] ** 2  # thesis 3.2.3: hill when >= 0.02
    heading = np.unwrap(trace.pose[:, 3]) if len(trace) else trace.pose[:, 3]
    return {
        "x": _delta(trace.pose[:, 0], 1e4),
        "y": _delta(trace.pose[:, 1], 1e4),
        "heading": _delta(heading, 1e4),
        "z": _delta(trace.pose[:, 2], 1e4),
        # 1e-7 g², five orders below the threshold: a noisy accelerometer (fault profile "thesis")
        # delta-codes to about half the bytes of float32
        "tilt": _delta(tilt, 1e7),
        "wallSignal": _delta(inputs["wallSignal"], 1.0),
        "left": _packed(trace.left.astype(np.int16)),
        "right": _packed(trace.right.astype(np.int16)),
        "bits": _packed(bits),
    }


def trajectory_paths(trace: Trace, phases: np.ndarray) -> list[dict[str, Any]]:
    """The trajectory as one simplified SVG path per phase run (drawing only; the data stays exact).

    Consecutive runs share their boundary point so the line has no gaps."""
    xy = trace.xy()
    starts, values = _runs(phases)
    out: list[dict[str, Any]] = []
    for i, (start, value) in enumerate(zip(starts, values, strict=True)):
        end = starts[i + 1] + 1 if i + 1 < len(starts) else len(trace)
        seg = xy[start:end]
        if len(seg) >= 2:
            seg = np.asarray(LineString(seg).simplify(SIMPLIFY_TOLERANCE, preserve_topology=False).coords)
        d = "M" + " L".join(f"{x:.3f} {y:.3f}" for x, y in seg)
        out.append({"phase": PHASES[value], "d": d, "start": start, "end": end - 1})
    return out


def events(trace: Trace, phases: np.ndarray | None = None) -> list[dict[str, Any]]:
    """Rising edges of the bumpers, cliff sensors and wheel drops (what the controller felt: a
    fault profile's spurious bump is indistinguishable here from a real one), and the start of every
    pause after the first (the lab template starts paused)."""
    out: list[dict[str, Any]] = []
    xy = trace.xy()
    if phases is not None:
        starts, values = _runs(phases)
        for start, value in zip(starts, values, strict=True):
            if start > 0 and PHASES[value] == "paused":
                out.append({"kind": "pause", "tick": start, "x": round(float(xy[start, 0]), 4),
                            "y": round(float(xy[start, 1]), 4), "what": "play pressed"})
    for kind, names in EVENTS:
        on = np.zeros(len(trace), dtype=bool)
        for name in names:
            on |= trace.inputs[name].astype(bool)
        rising = np.nonzero(on & ~np.concatenate(([False], on[:-1])))[0]
        for k in rising:
            which = [n for n in names if trace.inputs[n][k]]
            out.append({"kind": kind, "tick": int(k), "x": round(float(xy[k, 0]), 4),
                        "y": round(float(xy[k, 1]), 4), "what": ", ".join(which)})
    out.sort(key=lambda e: e["tick"])
    return out
