"""Back-to-back equivalence of the interpreted (sismic) and the generated (C) controller (SPEC §1, §7).

Both controllers are stepped **in lockstep on the same simulator inputs**: :class:`Lockstep` is one
:class:`sim.interface.Controller` that hands every tick's inputs records to the reference (sismic) and to
the candidate (C), drives the robot with the reference's wheel speeds, and compares after every step

- the active configuration (leaf states, sorted, joined by ``+``),
- both wheel speeds,
- the phase the referee reads.

The first difference stops the mission and is reported with the tick, the time, the inputs the tick
saw, both configurations before and after the step, both outputs and the reference's variables — a
:class:`Divergence`. Since the simulator is deterministic, a mission without divergence means the two
controllers would also have produced the identical closed-loop trace.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from hillclimb.errors import SimulationError
from sim.config import SimConfig
from sim.interface import Controller


@dataclass(frozen=True)
class EquivalenceCase:
    """One mission: a world (built-in name, world file, or ``generated:SEED``), a fault profile, a seed."""

    world: str
    faults: str = "clean"
    seed: int = 1

    def label(self) -> str:
        return f"{self.world} / {self.faults} / seed {self.seed}"


@dataclass
class Divergence:
    """The first tick where the two controllers differ (robot ``robot`` of the batch)."""

    robot: int
    tick: int
    time: float
    what: str
    inputs: dict[str, Any]
    before: tuple[str, str]
    after: tuple[str, str]
    wheels: tuple[tuple[int, int], tuple[int, int]]
    phases: tuple[int, int]
    fired: tuple[str, str]
    variables: dict[str, Any] = field(default_factory=dict)

    def describe(self) -> str:
        """A multi-line human-readable report."""
        changed = {k: v for k, v in self.inputs.items() if v not in (0, 0.0)}
        lines = [
            f"first divergence at tick {self.tick} (t = {self.time:.3f} s), robot {self.robot}: {self.what}",
            f"  inputs (non-zero): {changed}",
            f"  configuration before: sismic {self.before[0]!r}   C {self.before[1]!r}",
            f"  configuration after:  sismic {self.after[0]!r}   C {self.after[1]!r}",
            f"  wheels (left, right): sismic {self.wheels[0]}   C {self.wheels[1]}",
            f"  phase:                sismic {self.phases[0]}   C {self.phases[1]}",
            f"  fired:                sismic {self.fired[0]!r}   C {self.fired[1]!r}",
        ]
        if self.variables:
            lines.append(f"  sismic variables: {self.variables}")
        return "\n".join(lines)


class Diverged(Exception):
    """Raised inside the mission loop to stop it at the first divergence."""


class Lockstep:
    """Reference and candidate controller stepped on the same inputs (implements ``Controller``).

    :param reference: drives the robot (sismic).
    :param candidate: must agree on every tick (C).
    :param stop: raise :class:`Diverged` at the first divergence (ends the mission).
    """

    def __init__(self, reference: Controller, candidate: Controller, *, stop: bool = True,
                 period_s: float = 0.015) -> None:
        if reference.n != candidate.n:
            raise SimulationError(f"reference drives {reference.n} robots, candidate {candidate.n}",
                                  field="n")
        self.n = reference.n
        self.reference, self.candidate = reference, candidate
        self.stop = stop
        self.period_s = period_s
        self.tick = 0
        self.compared = np.zeros(self.n, dtype=np.int64)
        self.divergence: Divergence | None = None
        #: per robot, ``(tick, configuration)`` each time the configuration changed (what the mission covered)
        self.changes: list[list[tuple[int, str]]] = [[(0, label)] for label in reference.states()]
        self.params = getattr(reference, "params", None)
        self._before = (list(reference.states()), list(candidate.states()))

    def step(self, inputs: np.ndarray, active: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        left, right = self.reference.step(inputs, active)
        c_left, c_right = self.candidate.step(inputs, active)
        states, c_states = self.reference.states(), self.candidate.states()
        phases, c_phases = self.reference.phases(), self.candidate.phases()
        self.tick += 1
        for i in np.flatnonzero(active):
            what = []
            if states[i] != c_states[i]:
                what.append("active configuration")
            if (int(left[i]), int(right[i])) != (int(c_left[i]), int(c_right[i])):
                what.append("wheel speeds")
            if int(phases[i]) != int(c_phases[i]):
                what.append("phase")
            if what and self.divergence is None:
                self.divergence = self._divergence(int(i), inputs, what, states, c_states, (left, right),
                                                   (c_left, c_right), phases, c_phases)
                if self.stop:
                    raise Diverged(self.divergence.describe())
            self.compared[i] += 1
            if states[i] != self._before[0][i]:
                self.changes[i].append((self.tick, states[i]))
        self._before = (list(states), list(c_states))
        return left, right

    def _divergence(self, i: int, inputs: np.ndarray, what: list[str], states: list[str], c_states: list[str],
                    wheels: tuple[np.ndarray, np.ndarray], c_wheels: tuple[np.ndarray, np.ndarray],
                    phases: np.ndarray, c_phases: np.ndarray) -> Divergence:
        record = inputs[i]
        values = {name: record[name].item() for name in inputs.dtype.names or ()}
        context = getattr(self.reference, "context", None)
        variables: dict[str, Any] = {}
        if callable(context):
            variables = {k: v for k, v in context(i).items()
                         if k.islower() and isinstance(v, (bool, int, float)) and k not in values}
        return Divergence(
            robot=i, tick=self.tick, time=self.tick * self.period_s, what=" and ".join(what), inputs=values,
            before=(self._before[0][i], self._before[1][i]), after=(states[i], c_states[i]),
            wheels=((int(wheels[0][i]), int(wheels[1][i])), (int(c_wheels[0][i]), int(c_wheels[1][i]))),
            phases=(int(phases[i]), int(c_phases[i])),
            fired=(self.reference.fired()[i], self.candidate.fired()[i]), variables=variables)

    def phases(self) -> np.ndarray:
        return self.reference.phases()

    def states(self) -> list[str]:
        return self.reference.states()

    def fired(self) -> list[str]:
        return self.reference.fired()


@dataclass
class EquivalenceReport:
    """Result of one case: ticks compared, the mission outcome, the first divergence if any."""

    case: EquivalenceCase
    ticks: int
    outcome: str
    divergence: Divergence | None
    changes: tuple[tuple[int, str], ...] = ()

    @property
    def visited(self) -> frozenset[str]:
        """Every configuration the mission went through."""
        return frozenset(label for _tick, label in self.changes)

    @property
    def equivalent(self) -> bool:
        return self.divergence is None

    def summary(self) -> str:
        verdict = "identical" if self.equivalent else f"DIVERGED at tick {self.divergence.tick}"  # type: ignore[union-attr]
        return (f"{self.case.label():40s} {self.ticks:8d} ticks {len(self.visited):3d} configurations  "
                f"{self.outcome:10s} {verdict}")

    def divergence_text(self) -> str:
        return f"{self.case.label()}\n{self.divergence.describe()}" if self.divergence else ""


def load_case_world(name: str) -> Any:
    """A built-in world or world file, or ``generated:SEED`` for :func:`sim.world.generate.generate_world`."""
    if name.startswith("generated:"):
        from sim.world.generate import generate_world

        seed_text = name.split(":", 1)[1]
        if not seed_text.isdigit():
            raise SimulationError(f"expected generated:SEED with an integer seed, got {name!r}",
                                  field="world")
        return generate_world(seed=int(seed_text))
    from sim.world.builtin import load_world

    return load_world(name)


#: play presses of an equivalence mission (s): start, then a pause and a resume, so the pause region and
#: the deep history are compared too (SPEC §2 "Pause")
PLAY_PRESSES = (0.5, 60.0, 65.0)


def run_case(case: EquivalenceCase, *, chart: Path | None = None, params: Mapping[str, str] | None = None,
             max_time: float = 600.0, candidate: Callable[[], Controller] | None = None,
             config: SimConfig | None = None) -> EquivalenceReport:
    """Run one mission with sismic driving and C in lockstep.

    :param candidate: builds the controller to compare (default: the generated C controller of ``chart``).
    :param config: simulator settings (default: :data:`PLAY_PRESSES`, everything else default).
    """
    from runtime.sismic_controller import SismicController
    from sim.controllers import create_controller
    from sim.mission import run_missions

    config = config or SimConfig(play_presses=PLAY_PRESSES)
    world = load_case_world(case.world)
    reference = SismicController(1, chart=chart, params=dict(params or {}), period_s=config.dt)
    other = candidate() if candidate is not None else create_controller(
        "c", n=1, chart=chart, params=dict(params or {}), seed=case.seed)
    lockstep = Lockstep(reference, other, period_s=config.dt)
    result = run_missions(world, lockstep, seeds=[case.seed], config=config, faults=case.faults,
                          max_time=max_time)[0]
    if lockstep.divergence is None and result.outcome == "error":
        raise SimulationError(f"{case.label()}: the mission failed: {result.detail}", field="equivalence")
    return EquivalenceReport(case=case, ticks=int(lockstep.compared[0]), outcome=result.outcome,
                             divergence=lockstep.divergence, changes=tuple(lockstep.changes[0]))


def run_cases(cases: Sequence[EquivalenceCase], *, chart: Path | None = None,
              params: Mapping[str, str] | None = None, max_time: float = 600.0,
              progress: Callable[[EquivalenceReport], None] | None = None) -> list[EquivalenceReport]:
    """:func:`run_case` for every case, in order (``progress`` is called after each)."""
    if not (math.isfinite(max_time) and max_time > 0):
        raise SimulationError(f"max_time must be a positive number of seconds, got {max_time}",
                              field="max_time")
    reports = []
    for case in cases:
        report = run_case(case, chart=chart, params=params, max_time=max_time)
        reports.append(report)
        if progress is not None:
            progress(report)
    return reports
