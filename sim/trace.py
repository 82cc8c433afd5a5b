"""Mission traces: every control period of one robot, and the file format they are saved in.

A trace has one row per controller step ``k`` (time ``k · dt``): the robot's pose when the inputs
were sensed, the inputs record the controller saw, the wheel speeds it answered, the active state
label and fired transitions after its step, and its phase.

File format (``.npz``, zip-compressed numpy arrays, readable with ``numpy.load(path,
allow_pickle=False)``):

==================  ===============  =============================================================
member              dtype / shape    meaning
==================  ===============  =============================================================
``format``          str scalar       ``"hillclimb-trace"``
``version``         int scalar       1
``metadata``        str scalar       JSON object: world, seed, controller, params, faults, config,
                                     outcome, and whatever the runner adds
``time``            f8 (T,)          seconds
``pose``            f8 (T, 5)        world x, y, z (m), heading (rad, CCW from +x, of the forward
                                     axis' horizontal projection), surface id (0 floor, 1+r ramp r)
``inputs``          (T,) record      :data:`sim.interface.INPUTS_DTYPE`, field names as in C
``left``, ``right`` i2 (T,)          wheel speeds answered, mm/s
``phase``           i1 (T,)          PHASE_SEARCH / PHASE_CLIMB / PHASE_DONE
``state``           i4 (T,)          index into ``state_labels``
``fired``           i4 (T,)          index into ``fired_labels`` (label "" = nothing fired)
``state_labels``    str (S,)         labels in order of first appearance
``fired_labels``    str (F,)         labels in order of first appearance
==================  ===============  =============================================================
"""

from __future__ import annotations

import json
import zipfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from hillclimb.errors import TraceError
from sim.interface import INPUTS_DTYPE

FORMAT = "hillclimb-trace"
VERSION = 1
MEMBERS = ("time", "pose", "inputs", "left", "right", "phase", "state", "fired", "state_labels",
           "fired_labels")


@dataclass
class Trace:
    """One robot's mission, tick by tick (see the module docstring for the fields)."""

    time: np.ndarray
    pose: np.ndarray
    inputs: np.ndarray
    left: np.ndarray
    right: np.ndarray
    phase: np.ndarray
    state: np.ndarray
    fired: np.ndarray
    state_labels: list[str]
    fired_labels: list[str]
    metadata: dict[str, Any] = field(default_factory=dict)

    def __len__(self) -> int:
        return int(self.time.shape[0])

    def xy(self) -> np.ndarray:
        """``(T, 2)`` world x, y of the robot centre."""
        return self.pose[:, :2]

    def states(self) -> list[str]:
        """The state label of every tick."""
        return [self.state_labels[k] for k in self.state]

    def transitions(self) -> list[str]:
        """The fired transitions of every tick (``""`` when none)."""
        return [self.fired_labels[k] for k in self.fired]

    def _repr_html_(self) -> str:
        """Jupyter: the mission replay page (issue 13). Built by :mod:`hillclimb.replay`, imported
        only here and only when a notebook asks, so the simulator keeps knowing nothing of charts."""
        from hillclimb.replay.notebook import trace_frame

        return trace_frame(self)

    def save(self, path: str | Path) -> Path:
        """Write the trace as a compressed ``.npz`` (the suffix is added if missing)."""
        path = Path(path)
        if path.suffix != ".npz":
            path = path.with_suffix(path.suffix + ".npz")
        path.parent.mkdir(parents=True, exist_ok=True)
        np.savez_compressed(
            path, format=np.array(FORMAT), version=np.array(VERSION),
            metadata=np.array(json.dumps(self.metadata, sort_keys=True, default=str)),
            time=self.time, pose=self.pose, inputs=self.inputs, left=self.left, right=self.right,
            phase=self.phase, state=self.state, fired=self.fired,
            state_labels=np.array(self.state_labels, dtype=str),
            fired_labels=np.array(self.fired_labels, dtype=str))
        return path

    @classmethod
    def load(cls, path: str | Path) -> Trace:
        """Read a trace written by :meth:`save`; anything else raises :class:`TraceError`."""
        path = Path(path)
        try:
            with np.load(path, allow_pickle=False) as data:
                if str(data["format"]) != FORMAT:
                    raise TraceError(f"not a hillclimb trace (format {str(data['format'])!r})", file=path)
                if int(data["version"]) != VERSION:
                    raise TraceError(f"unsupported trace version {int(data['version'])}", file=path,
                                     field="version")
                arrays = {name: data[name] for name in MEMBERS}
                metadata = json.loads(str(data["metadata"]))
        except TraceError:
            raise
        except FileNotFoundError as exc:
            raise TraceError("no such file", file=path) from exc
        except KeyError as exc:
            raise TraceError(f"missing member {exc.args[0]!r}", file=path) from exc
        except (OSError, ValueError, zipfile.BadZipFile, json.JSONDecodeError) as exc:
            raise TraceError(f"cannot read trace: {exc}", file=path) from exc
        if arrays["inputs"].dtype != INPUTS_DTYPE:
            raise TraceError("inputs do not have the INPUTS_DTYPE fields", file=path, field="inputs")
        n = len(arrays["time"])
        for name in ("pose", "inputs", "left", "right", "phase", "state", "fired"):
            if len(arrays[name]) != n:
                raise TraceError(f"member {name!r} has {len(arrays[name])} rows, expected {n}", file=path,
                                 field=name)
        labels: dict[str, Any] = {k: [str(s) for s in arrays.pop(k)]
                                  for k in ("state_labels", "fired_labels")}
        for name, key in (("state", "state_labels"), ("fired", "fired_labels")):
            if n and (arrays[name].min() < 0 or arrays[name].max() >= len(labels[key])):
                raise TraceError(f"{name} index outside {key}", file=path, field=name)
        return cls(metadata=metadata, **arrays, **labels)


class Recorder:
    """Growing per-tick buffers for a batch of ``n`` robots (doubling capacity)."""

    def __init__(self, n: int, *, capacity: int = 1024) -> None:
        self.n = n
        self.rows = np.zeros(n, dtype=np.int64)
        self.k = 0
        self._labels: dict[str, int] = {"": 0}
        self.buf: dict[str, np.ndarray] = {}
        self._alloc(capacity)

    def _alloc(self, cap: int) -> None:
        new = {
            "time": np.zeros(cap), "pose": np.zeros((cap, self.n, 5)),
            "inputs": np.zeros((cap, self.n), dtype=INPUTS_DTYPE),
            "left": np.zeros((cap, self.n), np.int16), "right": np.zeros((cap, self.n), np.int16),
            "phase": np.zeros((cap, self.n), np.int8), "state": np.zeros((cap, self.n), np.int32),
            "fired": np.zeros((cap, self.n), np.int32),
        }
        if self.buf:
            for key, arr in self.buf.items():
                new[key][: self.k] = arr[: self.k]
        self.buf = new
        self.cap = cap

    def _codes(self, labels: list[str]) -> list[int]:
        table = self._labels
        return [table.setdefault(s, len(table)) for s in labels]

    def append(self, time: float, pose: np.ndarray, inputs: np.ndarray, left: np.ndarray, right: np.ndarray,
               phases: np.ndarray, states: list[str], fired: list[str], active: np.ndarray) -> None:
        """Record one controller step for the robots in ``active``."""
        if self.k == self.cap:
            self._alloc(2 * self.cap)
        b, k = self.buf, self.k
        b["time"][k] = time
        b["pose"][k] = pose
        b["inputs"][k] = inputs
        b["left"][k], b["right"][k], b["phase"][k] = left, right, phases
        b["state"][k] = self._codes(states)
        b["fired"][k] = self._codes(fired)
        self.rows[active] += 1
        self.k += 1

    def trace(self, i: int, metadata: dict[str, Any]) -> Trace:
        """Robot ``i``'s trace (its rows are the first ``rows[i]`` ticks: a run never resumes)."""
        m = int(self.rows[i])
        names = {v: s for s, v in self._labels.items()}
        out: dict[str, Any] = {key: np.ascontiguousarray(arr[:m, i]) if arr.ndim > 1 else arr[:m].copy()
                               for key, arr in self.buf.items()}
        for key, lab in (("state", "state_labels"), ("fired", "fired_labels")):
            codes = out[key]
            uniq, first = np.unique(codes, return_index=True)
            order = uniq[np.argsort(first)]
            lookup = np.zeros(len(self._labels), dtype=np.int32)
            lookup[order] = np.arange(len(order), dtype=np.int32)
            out[key] = lookup[codes]
            out[lab] = [names[int(c)] for c in order]
        return Trace(metadata=metadata, **out)
