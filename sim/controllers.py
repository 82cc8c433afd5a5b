"""The controller registry: build a batch controller by kind.

``bounce`` is built in (:mod:`sim.bounce`); ``sismic`` (sismic interpreting a YAML statechart) and
``c`` (the generated C controller) live in other packages and are imported only when asked for.
"""

from __future__ import annotations

import importlib
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from hillclimb.errors import SimulationError
from sim.bounce import BounceController
from sim.interface import PHASE_SEARCH, Controller

#: kind -> "module:Class" of the implementations outside this package
EXTERNAL = {
    "sismic": "runtime.sismic_controller:SismicController",
    "c": "generator.controller:from_chart",
}
KINDS = ("bounce", *EXTERNAL)


def create_controller(kind: str, *, n: int, chart: Path | None = None, params: dict[str, str] | None = None,
                      contracts: bool = False, seed: int = 0) -> Controller:
    """A batch of ``n`` controllers of ``kind`` (``bounce``, ``sismic`` or ``c``).

    :param chart: the statechart YAML (sismic / c).
    :param params: parameter overrides ``NAME -> VALUE`` (sismic / c).
    :param contracts: check the chart's contracts while running (sismic).
    :param seed: base seed (bounce: robot i uses ``seed + i`` until the runner reseeds it).
    """
    if isinstance(n, bool) or not isinstance(n, int) or n < 1:
        raise SimulationError(f"expected a positive number of robots, got {n!r}", field="n")
    if kind == "bounce":
        if params:
            raise SimulationError(f"the bounce controller takes no parameters, got {', '.join(params)}",
                                  field="params")
        return BounceController(n, seed=seed)
    if kind not in EXTERNAL:
        raise SimulationError(f"unknown controller kind {kind!r} (known: {', '.join(KINDS)})",
                              field="controller")
    module_name, class_name = EXTERNAL[kind].split(":")
    try:
        module = importlib.import_module(module_name)
    except ModuleNotFoundError as exc:
        raise SimulationError(f"controller kind {kind!r} is not available ({exc})",
                              field="controller") from exc
    cls: Any = getattr(module, class_name)
    return cls(n=n, chart=chart, params=params, contracts=contracts, seed=seed)


class ScriptedController:
    """Open-loop wheel commands for tests and demonstrations: ``segments`` of
    ``(duration s, left mm/s, right mm/s, phase)`` played in order (the last one holds), the same
    for every robot of the batch. States are labelled ``segment-<index>``."""

    def __init__(self, segments: Sequence[tuple[float, int, int, int]], *, n: int = 1,
                 dt: float = 0.015) -> None:
        if not segments:
            raise SimulationError("a script needs at least one segment", field="segments")
        self.n = n
        ends = np.cumsum([round(d / dt) for d, _l, _r, _p in segments])
        self._ends = ends
        self._segments = list(segments)
        self.tick = 0
        self._index = 0
        self._prev = 0
        self.left = np.zeros(n, dtype=np.int16)
        self.right = np.zeros(n, dtype=np.int16)
        self._phases = np.full(n, PHASE_SEARCH, dtype=np.int8)

    def step(self, inputs: np.ndarray, active: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        self._prev = self._index
        while self._index < len(self._segments) - 1 and self.tick >= self._ends[self._index]:
            self._index += 1
        _d, left, right, phase = self._segments[self._index]
        self.left[:], self.right[:], self._phases[:] = left, right, phase
        self.tick += 1
        return self.left, self.right

    def phases(self) -> np.ndarray:
        return self._phases

    def states(self) -> list[str]:
        return [f"segment-{self._index}"] * self.n

    def fired(self) -> list[str]:
        label = f"segment-{self._prev}->segment-{self._index}" if self._index != self._prev else ""
        return [label] * self.n
