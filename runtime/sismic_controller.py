"""The thesis controller interpreted by sismic, behind the simulator's :class:`sim.interface.Controller`.

One sismic :class:`~sismic.interpreter.Interpreter` per robot runs the chart loaded with the project's
loader (:func:`statecharts.loader.load_chart` composes ``include`` and applies ``--param`` overrides,
:func:`statecharts.to_sismic.to_sismic` hands it to sismic). Each robot's context also holds ``math``
and the navigation functions bound to that robot's own grid (:class:`runtime.navigation.Navigation`,
parameters read from the chart's declarations).

Per control period and robot: the inputs record fields the chart reads are copied into the context
as Python scalars (flags as 0/1 ints), then **one** ``execute_once()`` runs one sismic macro step
(sismic's own semantics: eventless transitions, inner-first, priorities), and the wheel speeds are read
back from ``leftWheelSpeed``/``rightWheelSpeed``. sismic's initialisation step (entering the initial
configuration, where no guard is evaluated) runs in the constructor, so the first :meth:`step` is the
first macro step that sees inputs.

Speed: guard evaluation goes through :class:`_FastEvaluator`, a :class:`~sismic.code.PythonEvaluator`
that reuses one exposed-names dict per transition instead of building lambdas and dicts for every
guard (same code, same results); everything else is sismic's own interpreter.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path
from types import SimpleNamespace
from typing import Any

import numpy as np
from sismic.code import PythonEvaluator
from sismic.exceptions import CodeEvaluationError, ContractError
from sismic.interpreter import Interpreter
from sismic.model import Event, Transition

from hillclimb.errors import SimulationError
from runtime.navigation import Navigation
from sim.interface import INPUTS_DTYPE, PHASE_CLIMB, PHASE_DONE, PHASE_SEARCH
from statecharts.loader import load_chart
from statecharts.to_sismic import to_sismic, transition_labels

MATH = SimpleNamespace(**{name: getattr(math, name) for name in (
    "sqrt", "sin", "cos", "tan", "atan2", "fabs", "floor", "ceil", "fmod", "radians", "degrees", "hypot",
    "pi")})
"""``math`` as charts see it (convention 4). A namespace, not the module: sismic's contract checking
shallow-copies every context value (``__old__``), and a module cannot be copied."""

DEFAULT_CHART = Path(__file__).resolve().parent.parent / "statecharts" / "charts" / "controller.yaml"
"""The composed thesis controller (search → climb → Done, with play/pause)."""


class _FastEvaluator(PythonEvaluator):
    """sismic's Python evaluator with the per-guard allocations removed.

    ``evaluate_guard`` of the base class builds two lambdas and two dicts for every guard it
    evaluates; here each transition gets its exposed-names dict once (its ``after``/``idle`` read the
    interpreter's time when called, as in sismic) and only ``event``/``time`` are refreshed.
    """

    def __init__(self, interpreter: Any = None, *, initial_context: Mapping[str, Any] | None = None) -> None:
        super().__init__(interpreter, initial_context=initial_context)
        self._guard_globals: dict[int, tuple[dict[str, Any], Any]] = {}

    def evaluate_guard(self, transition: Transition, event: Event | None = None) -> bool:
        entry = self._guard_globals.get(id(transition))
        if entry is None:
            entry = self._prepare(transition)
        exposed, code = entry
        exposed["event"] = event
        exposed["time"] = self._interpreter.time
        try:
            return bool(eval(code, exposed, self._context))
        except Exception as exc:  # same reporting as PythonEvaluator._evaluate_code
            from sismic.exceptions import CodeEvaluationError

            raise CodeEvaluationError(f"'{exc}' occurred while evaluating '{transition.guard}'") from exc

    def _prepare(self, transition: Transition) -> tuple[dict[str, Any], Any]:
        interp = self._interpreter
        source = transition.source
        exposed: dict[str, Any] = {
            "active": lambda s: s in interp._configuration,
            "time": interp.time,
            "after": lambda seconds: interp.time - seconds >= interp._entry_time[source],
            "idle": lambda seconds: interp.time - seconds >= interp._idle_time[source],
            "event": None,
        }
        code = compile(transition.guard, "<string>", "eval")
        entry = (exposed, code)
        self._guard_globals[id(transition)] = entry
        return entry


class SismicController:
    """A batch of ``n`` thesis controllers, each its own sismic interpreter and grid.

    :param n: number of robots.
    :param chart: chart YAML (default :data:`DEFAULT_CHART`).
    :param params: ``--param`` overrides ``{NAME: VALUE-string}``.
    :param contracts: check sismic contracts (``Interpreter(ignore_contract=not contracts)``); a
        violated contract raises sismic's ``ContractError`` from :meth:`step`, or, after
        :meth:`record_violations` (what :func:`sim.mission.run_missions` calls), is recorded in
        :attr:`violations` and stops only that robot.
    :param seed: accepted for the common controller signature; the chart is deterministic.
    :param period_s: control period, s (sismic's clock advances by it each step, for ``after``/``idle``).
    :param climb_state: state whose activity means the climb phase (chart convention 6).
    :param done_state: state whose activity means the done phase.
    :param search_state: state whose activity (after a climb) means the search phase again: a
        controller may leave a dead end (a decoy ramp, issue 11 item 3) and search on; while neither is
        active (paused) the phase stays what it was.
    :raises ChartError: the chart is malformed or lacks a navigation parameter it needs.
    :raises ParameterError: a bad override.
    """

    def __init__(self, n: int, *, chart: Path | str | None = None, params: Mapping[str, str] | None = None,
                 contracts: bool = False, seed: int = 0, period_s: float = 0.015,
                 climb_state: str = "Climb", done_state: str = "Done", search_state: str = "Search") -> None:
        self.n = int(n)
        self.seed = seed
        self.params = dict(params or {})
        self.period_s = float(period_s)
        self.model = load_chart(chart if chart is not None else DEFAULT_CHART, params=dict(params or {}))
        #: code as sismic runs it → the chart's text, so messages quote what the author wrote
        self.sources: dict[str, str] = {}
        self.statechart = to_sismic(self.model, sources=self.sources)
        self._labels = transition_labels(self.model, self.statechart)  # trace labels, with ordinals
        self._climb, self._done, self._search = climb_state, done_state, search_state
        self._fields = [f for f in INPUTS_DTYPE.names or () if f in self.model.inputs_used]
        zeros = dict.fromkeys(INPUTS_DTYPE.names or (), 0)
        #: robot → description of the contract it violated (issue 12 item 4); that robot is not stepped
        #: again, and :func:`sim.mission.run_missions` ends its run as ``contract_violation``
        self.violations: dict[int, str] = {}
        self._record = False
        self._initial_errors: list[ContractError] = []  # raised by the first step() unless recording
        self.interpreters: list[Interpreter] = []
        self.contexts: list[dict[str, Any]] = []
        self.navigation: list[Navigation] = []
        for _ in range(self.n):
            interp = Interpreter(self.statechart, evaluator_klass=_FastEvaluator,
                                 ignore_contract=not contracts, initial_context={"math": MATH})
            ctx = interp._evaluator._context  # the dict sismic evaluates in (interp.context: read-only)
            nav = Navigation.from_parameters(ctx, used=self.model.navigation_used, source=self.model.source)
            ctx.update(nav.functions())
            ctx.update(zeros)
            self._execute(interp, len(self.interpreters), 0.0)  # initialisation: the initial configuration
            self.interpreters.append(interp)
            self.contexts.append(ctx)
            self.navigation.append(nav)
        self._ticks = 0
        self._left = np.zeros(self.n, dtype=np.int16)
        self._right = np.zeros(self.n, dtype=np.int16)
        self._phase = np.full(self.n, PHASE_SEARCH, dtype=np.int8)
        self._fired = [""] * self.n
        self._states: list[str | None] = [None] * self.n
        for i in range(self.n):
            self._read_outputs(i)
            self._update_phase(i)

    # -- Controller protocol ---------------------------------------------------------------------
    def step(self, inputs: np.ndarray, active: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """One control period: copy inputs, one sismic macro step per active robot, read the wheels."""
        self._ticks += 1
        now = self._ticks * self.period_s
        rows = inputs[self._fields].tolist() if self._fields else [()] * self.n
        names = self._fields
        for i in range(self.n):
            if self._initial_errors and not self._record:
                raise self._initial_errors[0]
            if not active[i] or i in self.violations:
                continue
            interp = self.interpreters[i]
            ctx = self.contexts[i]
            ctx.update(zip(names, rows[i], strict=True))
            interp.clock._time = now  # SimulatedClock: monotonic by construction here
            macro = self._execute(interp, i, now)
            if macro is None:
                self._fired[i] = ""
                continue
            self._fired[i] = ";".join(self._labels[id(s.transition)]
                                      for s in macro.steps if s.transition is not None)
            self._states[i] = None
            self._read_outputs(i)
            self._update_phase(i, entered=[name for s in macro.steps for name in s.entered_states])
        return self._left.copy(), self._right.copy()

    def phases(self) -> np.ndarray:
        """Phase per robot (sticky: a pause during the climb stays in the climb phase)."""
        return self._phase

    def states(self) -> list[str]:
        """Active leaf states per robot, sorted, joined by ``+``."""
        out = []
        for i, interp in enumerate(self.interpreters):
            label = self._states[i]
            if label is None:
                label = "+".join(sorted(self.statechart.leaf_for(list(interp._configuration))))
                self._states[i] = label
            out.append(label)
        return out

    def fired(self) -> list[str]:
        """Transitions of the last macro step per robot, their trace labels (``source->target``,
        ``#n`` when several share source and target) joined by ``;``."""
        return list(self._fired)

    def record_violations(self) -> None:
        """From now on a violated contract is recorded in :attr:`violations` (that robot is no longer
        stepped) instead of raised: the mission runner's way to make it the run's outcome."""
        self._record = True

    # -- helpers ---------------------------------------------------------------------------------
    def _execute(self, interp: Interpreter, i: int, now: float) -> Any:
        """One sismic macro step of robot ``i``. A violated contract is raised, or (recording, and
        always during initialisation) recorded in :attr:`violations` with state or transition, time
        and condition; chart code that fails at run time (``x = 1 / n`` with ``n == 0``) is a
        :class:`SimulationError` naming the time, the active states and the code."""
        try:
            return interp.execute_once()
        except ContractError as exc:
            initialising = len(self.interpreters) < self.n
            if not (self._record or initialising):
                raise
            if initialising:
                self._initial_errors.append(exc)
            self.violations[i] = describe_violation(exc, now, self.sources)
            return None
        except CodeEvaluationError as exc:
            active = "+".join(sorted(self.statechart.leaf_for(list(interp._configuration)))) or "-"
            message = str(exc)
            for written, text in self.sources.items():
                message = message.replace(f"'{written}'", f"'{text}'")
            raise SimulationError(
                f"chart code failed at t = {now:.3f} s (robot {i}, active: {active}): {message}",
                file=self.model.source,
            ) from None

    def _read_outputs(self, i: int) -> None:
        ctx = self.contexts[i]
        self._left[i] = int(ctx.get("leftWheelSpeed", 0))
        self._right[i] = int(ctx.get("rightWheelSpeed", 0))

    def _update_phase(self, i: int, *, entered: list[str] | None = None) -> None:
        config = self.interpreters[i]._configuration
        # a final Done at the root of a chart ends sismic's configuration: count its entry too
        if self._done in config or (entered is not None and self._done in entered):
            self._phase[i] = PHASE_DONE
        elif self._climb in config and self._phase[i] < PHASE_CLIMB:
            self._phase[i] = PHASE_CLIMB
        elif self._search in config and self._climb not in config and self._phase[i] == PHASE_CLIMB:
            self._phase[i] = PHASE_SEARCH  # back from the climb machine (a dead end): searching again

    def context(self, i: int) -> Mapping[str, Any]:
        """Robot ``i``'s sismic context (variables, parameters, last inputs) for inspection."""
        return self.contexts[i]


def describe_violation(exc: ContractError, now: float, sources: Mapping[str, str] | None = None) -> str:
    """``invariant 'x >= 0' of state Drive violated at t = 1.230 s`` for a sismic ContractError
    (``sources``: code as sismic ran it → the chart's own text, quoted instead)."""
    kind = {"PreconditionError": "precondition", "PostconditionError": "postcondition",
            "InvariantError": "invariant"}.get(type(exc).__name__, "contract")
    obj = exc.obj
    if isinstance(obj, Transition):
        where = f"transition {obj.source}->{obj.target or ''}"
    else:
        where = f"state {getattr(obj, 'name', obj)}"
    condition = str(exc.condition).strip()
    condition = (sources or {}).get(condition, condition)
    return f"{kind} {condition!r} of {where} violated at t = {now:.3f} s"
